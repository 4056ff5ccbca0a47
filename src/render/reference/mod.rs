//! The CPU reference renderer: the same triangles, conventions and formulas as the GPU
//! path, in f64, written from the spec with no GPU code shared. It is the `cpu` backend,
//! the fallback when no adapter exists, and the oracle of every accuracy test.
//!
//! Conventions (docs/shading-notes.md): perspective projection with depth in [0, 1], pixel (x, y) has
//! its centre at (x + 0.5, y + 0.5), row 0 at the top, the top-left fill rule, no culling,
//! a strict less-than depth test (the first triangle drawn wins a tie), attributes
//! interpolated perspective-correctly. Triangles are clipped against the near and far
//! planes; the other planes need no clipping, since pixels outside the image are never
//! visited.
//!
//! A frame passes through the stages in this order, a file each:
//!
//! - `geometry`: the vertex stage (world and screen triangles, clipped to the near and far
//!   planes), the camera's rays, barycentrics;
//! - `raster`: rasterizing and coverage (the top-left rule, cut-outs, the samples'
//!   nearest fragments in bands of rows), with `exact` ray casting the exact quadrics;
//! - `depth`: the depth test, and the samples whose winner another renderer may order
//!   otherwise (contested);
//! - `shadows`: the traced shadows (`occluders`: the casters' BVH) and their edges;
//! - `lod`: texture level of detail, the maps sampled over a surfel's footprint;
//! - `surfels`: shading a surfel (its attributes, maps and lights; `shading`: the lighting
//!   model itself, `reach`: which lights can reach it);
//! - `resolve`: each pixel's samples shaded and resolved into its colour, coverage and
//!   ranges.
//!
//! What the knowing render keeps ([`ReferenceRenderer::render_knowing`]) is a type,
//! `context::Knowledge`, so the plain render is compiled without its work.

mod context;
mod depth;
mod exact;
mod geometry;
mod image;
mod lod;
mod occluders;
mod raster;
mod reach;
mod resolve;
pub mod shading;
mod shadows;
mod surfels;

use glam::DVec2;
use rayon::prelude::*;

use crate::scene::FrameState;
use crate::scene::Scene;
use context::{Knowing, Knowledge, Plain, SceneFrame};
use exact::Rays;
use geometry::{first_triangles, vertex_stage, Size, Triangles};
use raster::{nearest_fragments, Cutouts};
use resolve::{PixelShading, Resolved};
use shadows::Shadows;

pub use image::{ColorRange, Coverage, ReferenceImage};

/// Sample positions within a pixel: its centre, or the standard 4x MSAA pattern
/// (Vulkan / D3D), which is what the GPU uses for `samples: 4`.
fn sample_offsets(samples: u32) -> &'static [(f64, f64)] {
    if samples >= 4 {
        &[(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)]
    } else {
        &[(0.5, 0.5)]
    }
}

/// Most samples (pixels times samples per pixel) the reference renders: its buffers take
/// about 40 bytes a sample, so this keeps a frame near 2.5 GiB at most.
pub const MAX_SAMPLES: u64 = 64 << 20;

/// The renderer. Stateless: everything comes from the scene and the frame.
pub struct ReferenceRenderer;

impl ReferenceRenderer {
    /// An error when the reference cannot render the scene: frames too large, or a
    /// material with its own WGSL shader (which only a GPU runs).
    pub fn check_size(scene: &Scene) -> crate::Result<()> {
        if let Some(shader) = scene.shaders.first() {
            return Err(crate::Error::located(
                crate::SourceLoc::file_only(shader.path.as_path()),
                "a material uses this WGSL shader, which only a GPU runs: the CPU reference \
                 renderer (--backend cpu, --verify, footlight bench) cannot; render the scene \
                 on a GPU backend, without --verify",
            ));
        }
        let s = &scene.settings;
        let samples = s.width as u64 * s.height as u64 * sample_offsets(s.samples).len() as u64;
        if samples > MAX_SAMPLES {
            let message = format!(
                "{}x{} with {} sample(s) a pixel is too large for the CPU reference renderer \
                 (at most {MAX_SAMPLES} samples a frame); render smaller or on a GPU backend",
                s.width, s.height, s.samples
            );
            return Err(match &s.loc {
                Some(loc) => crate::Error::located(loc.clone(), format!("settings: {message}")),
                None => crate::Error::User(message),
            });
        }
        Ok(())
    }

    /// Renders `frame` of `scene` at the scene's size and sample count.
    pub fn render(scene: &Scene, frame: &FrameState) -> ReferenceImage {
        Self::render_as::<Plain>(SceneFrame { scene, frame })
    }

    /// [`Self::render`], also saying what another correct renderer may show instead
    /// ([`ReferenceImage::ranges`] of coverage and texture levels as well as shadows), at
    /// some cost in time and memory: what a reference golden's bounds are made of.
    pub fn render_knowing(scene: &Scene, frame: &FrameState) -> ReferenceImage {
        Self::render_as::<Knowing>(SceneFrame { scene, frame })
    }

    fn render_as<K: Knowledge>(at: SceneFrame) -> ReferenceImage {
        let SceneFrame { scene, frame } = at;
        let (width, height) = (scene.settings.width, scene.settings.height);
        let size = Size { width: width as usize, height: height as usize };
        let aspect = width as f64 / height as f64;
        let view_proj = frame.camera.projection(aspect) * frame.camera.view();
        let (world, screen) = vertex_stage(at, &view_proj, size);
        let first = first_triangles(at);
        let triangles = Triangles { world: &world, first: &first };
        let exact = exact::exact_objects(scene, frame, &view_proj, size);
        let shadows = Shadows::new(at, aspect, triangles, &exact);
        let rays = Rays {
            eye: frame.camera.position,
            view_proj,
            inverse: view_proj.inverse(),
            size: DVec2::new(width as f64, height as f64),
        };
        let offsets = sample_offsets(scene.settings.samples);
        let cutouts = Cutouts { at, triangles };
        let rasterized = nearest_fragments::<K>(&screen, &exact, &cutouts, &rays, offsets, size);
        // Shading: once per pixel and triangle seen, at the pixel centre (as MSAA does).
        let shading = PixelShading::<K> {
            at,
            triangles,
            screen: &screen,
            shadows: &shadows,
            exact: &exact,
            rays: &rays,
            offsets,
            rasterized: &rasterized,
            width: size.width,
            knowledge: std::marker::PhantomData,
        };
        let (w, h) = (size.width, size.height);
        let resolved: Vec<Resolved> =
            (0..w * h).into_par_iter().map(|p| shading.pixel(p)).collect();
        ReferenceImage {
            width,
            height,
            pixels: resolved.iter().map(|r| r.color).collect(),
            coverage: resolved.iter().map(|r| r.coverage).collect(),
            near_discontinuity: resolved.iter().map(|r| r.near_discontinuity).collect(),
            lod_dependent: resolved.iter().map(|r| r.lod_dependent).collect(),
            shadow_edge: resolved.iter().map(|r| r.shadow_edge).collect(),
            shadowed: resolved.iter().map(|r| r.shadowed).collect(),
            ranges: resolved
                .iter()
                .enumerate()
                .filter_map(|(i, r)| r.range.as_deref().map(|&range| (i, range)))
                .collect(),
        }
    }
}
