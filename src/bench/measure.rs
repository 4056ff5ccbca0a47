//! One scene at one quality: its frames rendered and timed on the GPU, and compared with
//! the high-quality reference.

use std::time::Instant;

use super::sweep::{with_shadows, Quality, Tessellation};
use crate::image::{Encoding, ImageF32};
use crate::render::{
    GpuContext, GpuRenderer, Precision, ReferenceImage, ReferenceRenderer, ShaderSource, Skips,
};
use crate::scene::{FrameState, Scene};
use crate::Result;

/// What one scene at one quality measured.
#[derive(Clone, Debug)]
pub struct Point {
    pub scene: String,
    pub quality: Quality,
    /// Median over the frames, render and read back (and averaging down).
    pub ms_per_frame: f64,
    /// RMS difference from the reference, 8-bit codes, over all frames' pixels.
    pub rmse: f64,
    /// Largest channel difference from the reference, 8-bit codes.
    pub max: u8,
    pub triangles: usize,
    /// On the shadow axis: the share of the surface's pixels (at 1x, against the reference
    /// with traced shadows at the same size) more than a code off in the interior or on the
    /// other side of a shadow's edge.
    pub shadow_disagree: Option<f64>,
    pub pareto: bool,
}

/// The CPU reference's quality: exact surfaces, 4x4 supersampling.
pub const REFERENCE_SUPERSAMPLE: u32 = 4;

/// The mean of each `factor` x `factor` block: a box filter down to the base size.
pub fn downsample(image: &ImageF32, factor: u32) -> ImageF32 {
    if factor == 1 {
        return image.clone();
    }
    let (w, h) = (image.width / factor, image.height / factor);
    let mut pixels = Vec::with_capacity((w * h) as usize);
    let n = (factor * factor) as f64;
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f64; 3];
            for dy in 0..factor {
                let row = ((y * factor + dy) * image.width) as usize;
                for dx in 0..factor {
                    let p = image.pixels[row + (x * factor + dx) as usize];
                    for c in 0..3 {
                        sum[c] += p[c] as f64;
                    }
                }
            }
            pixels.push(sum.map(|s| (s / n) as f32));
        }
    }
    ImageF32 { width: w, height: h, pixels }
}

/// (sum of squared code differences, largest difference) between two 8-bit images.
fn code_error(a: &[u8], b: &[u8]) -> (f64, u8) {
    a.iter().zip(b).fold((0.0, 0), |(sq, max), (&x, &y)| {
        let d = x.abs_diff(y);
        (sq + (d as f64).powi(2), max.max(d))
    })
}

/// Marks the Pareto front of each scene: a point is on it when no other point of the
/// scene is at least as fast and at least as accurate, and better in one of them.
pub fn mark_pareto(points: &mut [Point]) {
    for i in 0..points.len() {
        let p = &points[i];
        let dominated = points.iter().any(|q| {
            q.scene == p.scene
                && q.ms_per_frame <= p.ms_per_frame
                && q.rmse <= p.rmse
                && (q.ms_per_frame < p.ms_per_frame || q.rmse < p.rmse)
        });
        points[i].pareto = !dominated;
    }
}

/// What one scene's points are compared with: the reference's 8-bit codes of each frame
/// (exact surfaces, 4x4 supersampling), and with shadow-casting lights the reference at
/// the frame's own size and tessellation too, what the shadow axis is compared with pixel
/// for pixel (docs/accuracy.md, "Shadows").
pub struct References {
    codes: Vec<Vec<u8>>,
    shadows: Vec<(ReferenceImage, FrameState)>,
}

impl References {
    /// The references of `scene`'s frames `indices`, at its size.
    pub fn of(scene: &Scene, indices: &[u32], casts: bool) -> Result<Self> {
        let mut reference_scene = scene.clone();
        reference_scene.make_exact();
        reference_scene.settings.width = scene.settings.width * REFERENCE_SUPERSAMPLE;
        reference_scene.settings.height = scene.settings.height * REFERENCE_SUPERSAMPLE;
        reference_scene.settings.samples = 1;
        ReferenceRenderer::check_size(&reference_scene)?;
        let codes = indices
            .iter()
            .map(|&i| {
                let state = reference_scene.frame(i)?;
                let image = ReferenceRenderer::render(&reference_scene, &state).to_f32();
                Ok(downsample(&image, REFERENCE_SUPERSAMPLE).to_rgb8(Encoding::Srgb))
            })
            .collect::<Result<_>>()?;
        let shadows = match casts {
            true => indices
                .iter()
                .map(|&i| {
                    let state = scene.frame(i)?;
                    Ok((ReferenceRenderer::render(scene, &state), state))
                })
                .collect::<Result<_>>()?,
            false => Vec::new(),
        };
        Ok(Self { codes, shadows })
    }
}

/// `scene` as `quality` draws it: its curved primitives tessellated (or exact), its
/// shadow maps, its size and samples.
fn scene_at(scene: &Scene, quality: Quality) -> Scene {
    let mut s = scene.clone();
    match quality.tessellation {
        Tessellation::Times(factor) => s.retessellate(factor),
        Tessellation::Exact => s.make_exact(),
    }
    if let Some(shadows) = quality.shadows {
        with_shadows(&mut s, shadows);
    }
    s.settings.width = scene.settings.width * quality.supersample;
    s.settings.height = scene.settings.height * quality.supersample;
    s.settings.samples = quality.msaa;
    s
}

/// `scene`'s frames `indices` at `quality` on the GPU: each timed (render, read back,
/// averaged down), and compared with the references.
pub fn measure(
    ctx: &GpuContext,
    scene: &Scene,
    name: &str,
    quality: Quality,
    indices: &[u32],
    references: &References,
) -> Result<Point> {
    let s = scene_at(scene, quality);
    let skips = Skips {
        light_cutoff: quality.light_cutoff,
        light_ranges: quality.light_lists,
        ..Skips::default()
    };
    let precision = match quality.eight_bit {
        true => Precision::Unorm8 { srgb: true },
        false => Precision::Float,
    };
    let shader = ShaderSource::builtin();
    let mut renderer = GpuRenderer::with_precision(ctx.clone(), &s, &shader, skips, precision)?;
    // One frame first: the driver compiles shader variants on first use.
    renderer.render(&s, &s.frame(indices[0])?)?;
    let mut times = Vec::new();
    let (mut squares, mut max) = (0.0, 0u8);
    let mut shadow_figures = crate::accuracy::Figures::default();
    for (k, &i) in indices.iter().enumerate() {
        let state = s.frame(i)?;
        let t = Instant::now();
        let rendered = renderer.render(&s, &state)?;
        let image = downsample(&rendered, quality.supersample);
        times.push(t.elapsed().as_secs_f64() * 1e3);
        let (sq, m) = code_error(&image.to_rgb8(Encoding::Srgb), &references.codes[k]);
        squares += sq;
        max = max.max(m);
        if quality.shadows.is_some() {
            let (reference, state) = &references.shadows[k];
            shadow_figures
                .add(&crate::accuracy::against_reference(&rendered, reference, &s, state));
        }
    }
    // Pixels on the other side of a shadow's edge (or interior pixels off), as a share of
    // the surface's pixels.
    let shadow_disagree = quality.shadows.map(|_| {
        let f = &shadow_figures;
        (f.shadow_edge_differ + f.codes_differ_by_more_than_one) as f64
            / (f.interior + f.shadow_edge).max(1) as f64
    });
    times.sort_by(f64::total_cmp);
    let (width, height) = (scene.settings.width as u64, scene.settings.height as u64);
    let samples = (indices.len() as u64 * width * height * 3) as f64;
    let triangles =
        s.frame(0)?.objects.iter().map(|o| o.part.triangle_count(&s.meshes[o.mesh])).sum();
    Ok(Point {
        scene: name.to_string(),
        quality,
        ms_per_frame: times[times.len() / 2],
        rmse: (squares / samples).sqrt(),
        max,
        triangles,
        shadow_disagree,
        pareto: false,
    })
}
