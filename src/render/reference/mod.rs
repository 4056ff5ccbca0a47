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

mod exact;
mod occluders;
mod reach;
pub mod shading;

use glam::{DMat4, DVec2, DVec3, DVec4};
use rayon::prelude::*;

use crate::image::ImageF32;
use crate::scene::frame::{FrameState, LightState};
use crate::scene::transform::normal_matrix;
use crate::scene::Scene;
use shading::{safe_normalize, Surfel};

/// What the samples of a pixel see.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// No triangle: the background.
    Background,
    /// One triangle of one object (the index in `FrameState::objects`).
    Surface { object: u32, triangle: u32 },
    /// Several surfaces, or a surface and the background (a silhouette within the pixel).
    Mixed,
}

/// A reference render: linear colours in f64 and what each pixel shows.
#[derive(Clone, Debug)]
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<DVec3>,
    pub coverage: Vec<Coverage>,
    /// Pixels shaded within a hair of a discontinuity of the lighting model (the specular
    /// gate at N.L = 0, a hard cone's edge), where f32 may land on the other side.
    pub near_discontinuity: Vec<bool>,
    /// Pixels where a texture's level of detail decides the colour: the reference's
    /// analytic footprint chose a level (or a blend) that the GPU's own estimate from its
    /// 2x2-pixel differences may choose otherwise (docs/accuracy.md).
    pub lod_dependent: Vec<bool>,
    /// Pixels near the edge of a shadow: within a few shadow-map texels of a point whose
    /// traced shadow differs, where the GPU's map may decide otherwise (docs/accuracy.md).
    pub shadow_edge: Vec<bool>,
    /// Pixels where some light's traced shadow falls (a sample's surfel is shadowed).
    pub shadowed: Vec<bool>,
    /// For each pixel another correct renderer may colour otherwise (by index, ascending),
    /// the colours between which it may: near a shadow's edge, with the lights whose edge
    /// it is off, and on, in each sample near one; where a sample's coverage is contested
    /// (a triangle within [`COVERAGE_MARGIN`] of it, or within a hair of its depth), with
    /// that triangle's colour instead; where a texture's level decides, at the levels it
    /// may sample. Coverage and levels only from [`ReferenceRenderer::render_knowing`].
    pub ranges: Vec<(usize, ColorRange)>,
}

/// Two colours, per channel low and high (the low one is no brighter in any channel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorRange {
    pub low: DVec3,
    pub high: DVec3,
}

impl ColorRange {
    /// The range widened to hold `c`.
    pub fn with(self, c: DVec3) -> Self {
        ColorRange { low: self.low.min(c), high: self.high.max(c) }
    }
}

impl ReferenceImage {
    pub fn to_f32(&self) -> ImageF32 {
        ImageF32 {
            width: self.width,
            height: self.height,
            pixels: self.pixels.iter().map(|p| p.as_vec3().to_array()).collect(),
        }
    }
}

/// Sample positions within a pixel: its centre, or the standard 4x MSAA pattern
/// (Vulkan / D3D), which is what the GPU uses for `samples: 4`.
fn sample_offsets(samples: u32) -> &'static [(f64, f64)] {
    if samples >= 4 {
        &[(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)]
    } else {
        &[(0.5, 0.5)]
    }
}

/// A vertex after the vertex stage: clip position, and its barycentric coordinates in the
/// original (unclipped) triangle.
#[derive(Clone, Copy, Debug)]
struct ClipVertex {
    clip: DVec4,
    bary: DVec3,
}

/// A triangle ready to rasterize.
#[derive(Clone, Copy, Debug)]
struct ScreenTriangle {
    object: u32,
    triangle: u32,
    /// Screen positions (pixels, y down).
    screen: [DVec2; 3],
    /// NDC depth of each vertex.
    depth: [f64; 3],
    /// 1 / w of each vertex.
    inv_w: [f64; 3],
    bary: [DVec3; 3],
}

/// A world-space triangle, for shading.
struct WorldTriangle {
    position: [DVec3; 3],
    normal: [DVec3; 3],
    /// Vertex colours (white where the mesh has none).
    color: [DVec3; 3],
    /// Texture coordinates ((0, 0) where the mesh has none).
    uv: [DVec2; 3],
}

/// Whether a world-space triangle of an object with model matrix `model` shows its front
/// to the eye: counter-clockwise seen from the eye, or clockwise where the model mirrors
/// (glTF's rule; the GPU's `front_facing` the same way, docs/shading-notes.md).
fn faces_eye(world: &WorldTriangle, eye: DVec3, model: &DMat4) -> bool {
    let [p0, p1, p2] = world.position;
    let ccw = (p1 - p0).cross(p2 - p0).dot(eye - p0) > 0.0;
    ccw != (model.determinant() < 0.0)
}

/// The fragment that won a sample: which triangle and where in it.
#[derive(Clone, Copy, Debug)]
struct Fragment {
    depth: f64,
    index: u32,
    /// The sample lies within [`COVERAGE_MARGIN`] inside one of the triangle's edges.
    near_edge: bool,
    /// How fast the depth changes across the screen there, per pixel.
    slope: f32,
}

impl Fragment {
    /// How near in depth `other` must be for another renderer to order the two otherwise:
    /// its f32 depth, and each one's depth over the distance its edges may move.
    fn ties(&self, other: &Fragment) -> f64 {
        DEPTH_MARGIN + COVERAGE_MARGIN * (self.slope + other.slope) as f64
    }
}

/// Clips a polygon against the plane `dot(plane, clip) >= 0`, interpolating linearly in
/// clip space (where clipping is exact).
fn clip_polygon(polygon: &[ClipVertex], plane: DVec4) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for i in 0..polygon.len() {
        let a = polygon[i];
        let b = polygon[(i + 1) % polygon.len()];
        let (da, db) = (plane.dot(a.clip), plane.dot(b.clip));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            out.push(ClipVertex {
                clip: a.clip + (b.clip - a.clip) * t,
                bary: a.bary + (b.bary - a.bary) * t,
            });
        }
    }
    out
}

/// Whether a pixel centre exactly on edge `a -> b` belongs to the triangle: the top-left
/// rule. `inward` is the edge's normal pointing into the triangle (y down): left edges have
/// the interior to their right (`inward.x > 0`), top edges are horizontal with the interior
/// below (`inward.y > 0`).
fn owns_edge(inward: DVec2) -> bool {
    inward.x > 0.0 || (inward.x == 0.0 && inward.y > 0.0)
}

fn edge(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

/// How many triangles the reference rasterizes of `part` of `mesh`: none of an exact
/// surface's proxy.
fn triangles_of(mesh: &crate::scene::Mesh, part: crate::scene::Part) -> u32 {
    if mesh.quadric.is_some() {
        0
    } else {
        part.triangle_count(mesh) as u32
    }
}

/// The camera's rays: from the eye through a screen point (pixels, y down).
struct Rays {
    eye: DVec3,
    view_proj: DMat4,
    inverse: DMat4,
    size: DVec2,
}

/// How far from a sample (in pixels) the reference looks for a change in what its ray
/// meets: far more than the GPU's f32 ray is off by, far less than a pixel.
const GRAZING_PIXELS: f64 = 1.0 / 128.0;

impl Rays {
    /// Whether the rays a hair from screen point `p` meet `e` otherwise than the ray through
    /// `p`: one misses where it hits (a silhouette the ray grazes), or meets it with another
    /// normal (the rim between a cylinder's side and cap). There f32 may land on the other
    /// side, so the sample counts as near a discontinuity (docs/accuracy.md).
    fn grazing(&self, e: &exact::Exact, p: DVec2) -> bool {
        let here = self.hit(e, p).map(|h| h.hit.normal);
        [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)].iter().any(|&(dx, dy)| {
            let there = self.hit(e, p + GRAZING_PIXELS * DVec2::new(dx, dy)).map(|h| h.hit.normal);
            match (here, there) {
                (Some(a), Some(b)) => a.dot(b) < 1.0 - 1e-3,
                (a, b) => a.is_some() != b.is_some(),
            }
        })
    }

    fn hit(&self, e: &exact::Exact, p: DVec2) -> Option<exact::ExactHit> {
        e.hit(self.eye, self.through(p), &self.view_proj)
    }

    /// The world point on the near plane that screen point `p`'s ray passes through.
    fn through(&self, p: DVec2) -> DVec3 {
        let ndc = DVec3::new(2.0 * p.x / self.size.x - 1.0, 1.0 - 2.0 * p.y / self.size.y, 0.0);
        self.inverse.project_point3(ndc)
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
        Self::render_as(scene, frame, false)
    }

    /// [`Self::render`], also saying what another correct renderer may show instead
    /// ([`ReferenceImage::ranges`] of coverage and texture levels as well as shadows), at
    /// some cost in time and memory: what a reference golden's bounds are made of.
    pub fn render_knowing(scene: &Scene, frame: &FrameState) -> ReferenceImage {
        Self::render_as(scene, frame, true)
    }

    fn render_as(scene: &Scene, frame: &FrameState, know: bool) -> ReferenceImage {
        let (width, height) = (scene.settings.width, scene.settings.height);
        let aspect = width as f64 / height as f64;
        let view_proj = frame.camera.projection(aspect) * frame.camera.view();
        let (world, screen) = vertex_stage(scene, frame, &view_proj, (width, height));
        let first_triangle = first_triangles(scene, frame);
        let (w, h) = (width as usize, height as usize);
        let exact = exact::exact_objects(scene, frame, &view_proj, (w, h));
        let shadows = Shadows::new(scene, frame, aspect, (&world, &first_triangle), &exact);
        let rays = Rays {
            eye: frame.camera.position,
            view_proj,
            inverse: view_proj.inverse(),
            size: DVec2::new(width as f64, height as f64),
        };
        let offsets = sample_offsets(scene.settings.samples);
        let cutouts = Cutouts { scene, frame, world: &world, first_triangle: &first_triangle };
        let rasterized =
            nearest_fragments(&screen, (&exact, &cutouts), &rays, offsets, (w, h), know);
        // Shading: once per pixel and triangle seen, at the pixel centre (as MSAA does).
        let shading = PixelShading {
            scene,
            frame,
            screen: &screen,
            world: &world,
            first_triangle: &first_triangle,
            shadows: &shadows,
            exact: &exact,
            rays: &rays,
            offsets,
            rasterized: &rasterized,
            know,
            samples: offsets.len(),
            width: w,
        };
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

/// The vertex stage: every mesh triangle in world space (in object order), and its
/// clipped pieces on screen. Exact quadrics are ray cast, not rasterized: they have none.
fn vertex_stage(
    scene: &Scene,
    frame: &FrameState,
    view_proj: &DMat4,
    size: (u32, u32),
) -> (Vec<WorldTriangle>, Vec<ScreenTriangle>) {
    let mut world: Vec<WorldTriangle> = Vec::new();
    let mut screen: Vec<ScreenTriangle> = Vec::new();
    for (object_index, object) in frame.objects.iter().enumerate() {
        let mesh = frame.mesh(&scene.meshes, object.mesh);
        if mesh.quadric.is_some() {
            continue;
        }
        let normals = normal_matrix(&object.model);
        let position = |i: u32| {
            object.model.transform_point3(DVec3::from(mesh.positions[i as usize].map(f64::from)))
        };
        let normal = |i: u32| {
            let n = DVec3::from(mesh.normals[i as usize].map(f64::from));
            safe_normalize(normals * n, DVec3::ZERO)
        };
        let color = |i: u32| DVec3::from(mesh.color(i as usize).map(f64::from));
        let uv = |i: u32| DVec2::from(mesh.uv(i as usize).map(f64::from));
        // Triangle ids count from the object's part (the world triangles hold each
        // object's own in order).
        for (t, tri) in mesh.indices[object.part.indices(mesh)].chunks_exact(3).enumerate() {
            let p = [position(tri[0]), position(tri[1]), position(tri[2])];
            world.push(WorldTriangle {
                position: p,
                normal: [normal(tri[0]), normal(tri[1]), normal(tri[2])],
                color: [color(tri[0]), color(tri[1]), color(tri[2])],
                uv: [uv(tri[0]), uv(tri[1]), uv(tri[2])],
            });
            let id = (object_index as u32, t as u32);
            screen.extend(clipped_on_screen(p, view_proj, size, id));
        }
    }
    (world, screen)
}

/// Triangle `p` (world space) clipped to the near and far planes and put on screen: the
/// fan of screen triangles of what is left. `id` is its object and triangle index.
fn clipped_on_screen(
    p: [DVec3; 3],
    view_proj: &DMat4,
    (width, height): (u32, u32),
    (object, triangle): (u32, u32),
) -> Vec<ScreenTriangle> {
    let corners = [DVec3::X, DVec3::Y, DVec3::Z];
    let polygon: Vec<ClipVertex> = (0..3)
        .map(|k| ClipVertex { clip: *view_proj * p[k].extend(1.0), bary: corners[k] })
        .collect();
    // Near: z >= 0; far: z <= w.
    let polygon = clip_polygon(&polygon, DVec4::new(0.0, 0.0, 1.0, 0.0));
    let polygon = clip_polygon(&polygon, DVec4::new(0.0, 0.0, -1.0, 1.0));
    if polygon.len() < 3 {
        return Vec::new();
    }
    let to_screen = |v: &ClipVertex| {
        let inv_w = 1.0 / v.clip.w;
        let ndc = v.clip.truncate() * inv_w;
        let s = DVec2::new((ndc.x + 1.0) * 0.5 * width as f64, (1.0 - ndc.y) * 0.5 * height as f64);
        (s, ndc.z, inv_w)
    };
    let first = to_screen(&polygon[0]);
    (1..polygon.len() - 1)
        .map(|k| {
            let (b, c) = (to_screen(&polygon[k]), to_screen(&polygon[k + 1]));
            ScreenTriangle {
                object,
                triangle,
                screen: [first.0, b.0, c.0],
                depth: [first.1, b.1, c.1],
                inv_w: [first.2, b.2, c.2],
                bary: [polygon[0].bary, polygon[k].bary, polygon[k + 1].bary],
            }
        })
        .collect()
}

/// Each object's first triangle in the world triangles, which hold every object's
/// triangles in order.
fn first_triangles(scene: &Scene, frame: &FrameState) -> Vec<u32> {
    let mut first_triangle = Vec::with_capacity(frame.objects.len());
    let mut count = 0u32;
    for object in &frame.objects {
        first_triangle.push(count);
        count += triangles_of(frame.mesh(&scene.meshes, object.mesh), object.part);
    }
    first_triangle
}

/// The nearest fragment of every sample: the screen triangles rasterized and the exact
/// objects ray cast, in bands of rows, one band per task (each band tests every
/// triangle's bounding box against its rows).
fn nearest_fragments(
    screen: &[ScreenTriangle],
    (exact, cutouts): (&[exact::Exact], &Cutouts),
    rays: &Rays,
    offsets: &[(f64, f64)],
    (w, h): (usize, usize),
    know: bool,
) -> Rasterized {
    let samples = offsets.len();
    let band_rows = (h / (rayon::current_num_threads() * 4)).max(1);
    let mut fragments: Vec<Option<Fragment>> = vec![None; w * h * samples];
    // Back faces of single-sided materials, decided once, not in every band.
    let culled: Vec<bool> = screen.iter().map(|t| cutouts.culled(t)).collect();
    let mut near_cutoff = vec![false; w * h];
    // What another rasterizer may show instead: kept only when asked for (`know`).
    let chunk = band_rows * w * samples;
    let mut behind: Vec<Option<Fragment>> = vec![None; if know { w * h * samples } else { 0 }];
    let mut behind_bands: Vec<&mut [Option<Fragment>]> = behind.chunks_mut(chunk).collect();
    behind_bands.resize_with(fragments.len().div_ceil(chunk), || &mut []);
    let bands = fragments
        .par_chunks_mut(chunk)
        .zip(behind_bands.into_par_iter())
        .zip(near_cutoff.par_chunks_mut(band_rows * w));
    let contested = bands.enumerate().map(|(band, ((out, behind), near))| {
        let y0 = band * band_rows;
        let rows = out.len() / (w * samples);
        let mut contested = Vec::new();
        for (i, tri) in screen.iter().enumerate() {
            if culled[i] {
                continue;
            }
            let target = Target {
                y0,
                rows,
                width: w,
                offsets,
                out: &mut *out,
                behind: &mut *behind,
                near_cutoff: &mut *near,
                contested: &mut contested,
            };
            rasterize(tri, i as u32, cutouts, target);
        }
        for (k, e) in exact.iter().enumerate() {
            let index = (screen.len() + k) as u32;
            for y in e.y.0.max(y0)..e.y.1.min(y0 + rows) {
                for x in e.x.0..e.x.1 {
                    for (s, &(ox, oy)) in offsets.iter().enumerate() {
                        let Some(hit) = rays.hit(e, DVec2::new(x as f64 + ox, y as f64 + oy))
                        else {
                            continue;
                        };
                        let at = ((y - y0) * w + x) * samples + s;
                        let fragment =
                            Fragment { depth: hit.depth, index, near_edge: false, slope: 0.0 };
                        let slots = (&mut out[at], behind.get_mut(at));
                        depth_test(fragment, slots, (at, &mut contested));
                    }
                }
            }
        }
        let start = y0 * w * samples;
        contested.into_iter().map(|(at, f)| (start + at, f)).collect::<Vec<_>>()
    });
    let mut contested: Vec<(usize, Fragment)> = contested.flatten().collect();
    contested.sort_unstable_by_key(|&(at, f)| (at, f.index));
    Rasterized { fragments, behind, near_cutoff, contested }
}

/// The samples' nearest fragments, and what else another rasterizer may let win them.
struct Rasterized {
    fragments: Vec<Option<Fragment>>,
    /// By sample: the nearest fragment behind the nearest one that covers it beyond doubt.
    behind: Vec<Option<Fragment>>,
    /// Pixels where a cut-out's alpha is within a hair of its cutoff.
    near_cutoff: Vec<bool>,
    /// By sample (ascending): fragments just outside their triangle, or within a hair of
    /// the nearest one's depth, and not behind it by more (see [`COVERAGE_MARGIN`]); some
    /// may be behind the nearest by the time it is known.
    contested: Vec<(usize, Fragment)>,
}

/// How near its cutoff a cut-out's alpha counts as on its edge, where the GPU's f16 texels
/// and its own level of detail may decide otherwise.
const CUTOFF_MARGIN: f64 = 0.02;

/// Materials with `alpha_cutoff`: whether a triangle is there at a pixel, decided as the
/// GPU's discard decides, once per pixel at its centre, from the diffuse map's alpha.
struct Cutouts<'a> {
    scene: &'a Scene,
    frame: &'a FrameState,
    world: &'a [WorldTriangle],
    first_triangle: &'a [u32],
}

impl Cutouts<'_> {
    /// Whether the triangle is not drawn at all: a back face of a single-sided material.
    fn culled(&self, tri: &ScreenTriangle) -> bool {
        let object = &self.frame.objects[tri.object as usize];
        if self.scene.materials[object.material].sides != crate::scene::Sides::Front {
            return false;
        }
        let world = &self.world[(self.first_triangle[tri.object as usize] + tri.triangle) as usize];
        !faces_eye(world, self.frame.camera.position, &object.model)
    }

    /// `None` when the triangle's material cuts nothing out; else whether the triangle is
    /// there at screen point `centre`, and whether its alpha is within a hair of the cutoff.
    fn test(&self, tri: &ScreenTriangle, centre: DVec2) -> Option<(bool, bool)> {
        let object = &self.frame.objects[tri.object as usize];
        let m = &self.scene.materials[object.material];
        let cutoff = m.alpha_cutoff?;
        let alpha = match m.diffuse_map {
            None => 1.0,
            Some(t) => {
                let world =
                    &self.world[(self.first_triangle[tri.object as usize] + tri.triangle) as usize];
                let (b, bx, by) = barycentrics(tri, centre);
                let uv_of = |b: DVec3| world.uv[0] * b.x + world.uv[1] * b.y + world.uv[2] * b.z;
                let st = m.map_uv(uv_of(b));
                let (dx, dy) = (m.map_uv_vector(uv_of(bx)), m.map_uv_vector(uv_of(by)));
                self.scene.textures[t].sample_filtered(st, (dx, dy), m.wrap, m.filter).alpha
            }
        };
        Some((alpha >= cutoff, (alpha - cutoff).abs() < CUTOFF_MARGIN))
    }
}

/// Where [`rasterize`] writes: the samples of rows `y0 .. y0 + rows`, and which of their
/// pixels are on a cut-out's edge.
struct Target<'a> {
    y0: usize,
    rows: usize,
    width: usize,
    offsets: &'a [(f64, f64)],
    out: &'a mut [Option<Fragment>],
    /// The nearest fragment behind each sample's nearest that covers it beyond doubt (not
    /// within [`COVERAGE_MARGIN`] of an edge): what it shows where another rasterizer
    /// moves a surface's edge off it.
    behind: &'a mut [Option<Fragment>],
    near_cutoff: &'a mut [bool],
    /// Fragments another rasterizer may let win their sample (by index in `out`): see
    /// [`COVERAGE_MARGIN`] and [`DEPTH_MARGIN`].
    contested: &'a mut Vec<(usize, Fragment)>,
}

/// How near (in pixels) a sample may lie outside a triangle for another rasterizer to
/// count it in: Vulkan lets a GPU snap vertices to 1/16 of a pixel (4 bits of subpixel
/// precision), which moves an edge by up to 1/32; twice that, for the GPU's f32
/// transform besides.
const COVERAGE_MARGIN: f64 = 1.0 / 16.0;
/// How near in depth (of [0, 1]) two fragments of a sample may be for another renderer's
/// f32 depth to order them otherwise, besides their edges' movement
/// ([`Fragment::ties`]).
const DEPTH_MARGIN: f64 = 2e-6;

/// A frame's traced shadows: its shadow-casting triangles, and each casting light's views
/// (whose texel sizes say how far from a shadow's edge the GPU may disagree).
struct Shadows {
    occluders: occluders::Occluders,
    /// The exact objects that cast shadows.
    exact: Vec<exact::Exact>,
    /// For each light of the frame, its shadow maps' views when it casts.
    views: Vec<Option<crate::render::shadow_views::LightShadow>>,
    /// The lights that can reach each point (all of them but where many have a range).
    reach: reach::Reach,
}

/// How far from a point whose traced shadow differs a pixel counts as a shadow edge: the
/// filter's reach (2 texels for PCF: bilinear taps a texel apart; half a texel hard), plus the light's biases, in texels
/// of its map, spread by 1 / N.L (at most 1 / [`MIN_STRETCH`]) where the map falls
/// obliquely.
const EDGE_TEXELS: f64 = 2.0;
/// The smallest N.L the edge margin is spread by: a map's texel on a receiver grazed at
/// angle `a` is `1 / sin(a)` texels long.
const MIN_STRETCH: f64 = 0.05;
/// Below this `|face normal . L|`, a surfel counts as on its shadow terminator.
const TERMINATOR: f64 = 0.02;

impl Shadows {
    fn new(
        scene: &Scene,
        frame: &FrameState,
        aspect: f64,
        (world, first_triangle): (&[WorldTriangle], &[u32]),
        exact: &[exact::Exact],
    ) -> Self {
        let casting = crate::render::shadow_views::shadow_views(scene, frame, aspect);
        let mut views = vec![None; frame.lights.len()];
        let mut items = Vec::new();
        if !casting.is_empty() {
            for (i, object) in frame.objects.iter().enumerate() {
                if !object.casts_shadows {
                    continue;
                }
                let first = first_triangle[i];
                let count = triangles_of(frame.mesh(&scene.meshes, object.mesh), object.part);
                for key in first..first + count {
                    items.push((key, world[key as usize].position));
                }
            }
        }
        for light in casting {
            let index = light.light;
            views[index] = Some(light);
        }
        let any_casting = views.iter().any(Option::is_some);
        let casting_exact = exact
            .iter()
            .filter(|e| any_casting && frame.objects[e.object as usize].casts_shadows)
            .cloned()
            .collect();
        let occluders = occluders::Occluders::new(items);
        Shadows { occluders, exact: casting_exact, views, reach: reach::Reach::new(&frame.lights) }
    }

    /// Whether the traced shadow ray from `p` (on triangle `key`) to `light` is blocked.
    fn blocked(&self, light: &LightState, p: DVec3, key: u32) -> bool {
        let Some((l, distance)) = shading::to_light(light, p) else { return false };
        let t_min = 1e-9 * (1.0 + p.abs().max_element());
        let t_max = distance * (1.0 - 1e-12);
        self.occluders.blocked(p, l, t_min, t_max, key)
            || self.exact.iter().any(|e| e.blocks(p, l, t_min, t_max))
    }

    /// For each light, how much of it reaches the surfel (1 or 0), the lights whose
    /// shadow's edge the surfel is near (ascending), and whether any light's shadow falls
    /// on it.
    /// `face` is the unit normal of the surfel's triangle: where it faces away from a light
    /// that the interpolated normal faces, the triangle shadows its own surfel (the
    /// "shadow terminator" of a faceted surface), which no shadow map resolves, so that is an
    /// edge too.
    fn visibility(
        &self,
        lights: &[LightState],
        s: &Surfel,
        face: DVec3,
        key: u32,
    ) -> (Vec<f64>, Vec<u32>, bool) {
        let mut visible = vec![1.0; lights.len()];
        let (mut edges, mut shadowed) = (Vec::new(), false);
        for &i in self.reach.at(s.position) {
            let (i, light) = (i as usize, &lights[i as usize]);
            let Some(shadow) = &self.views[i] else { continue };
            let Some((l, _)) = shading::to_light(light, s.position) else { continue };
            let n_dot_l = s.normal.dot(l);
            if n_dot_l <= 0.0 {
                continue; // no direct light to take away
            }
            let here = self.blocked(light, s.position, key);
            visible[i] = if here { 0.0 } else { 1.0 };
            shadowed |= here;
            if face.dot(l).abs() < TERMINATOR || face.dot(l) * n_dot_l < 0.0 {
                edges.push(i as u32);
                continue;
            }
            // The ring of points around the surfel, in its tangent plane, at the distance
            // the map may be off by.
            let view = shadow.view_for(s.position, light.position);
            let settings = shadow.settings;
            let texels = EDGE_TEXELS + settings.constant_bias + settings.slope();
            let radius = texels * view.texel_at(s.position) / n_dot_l.max(MIN_STRETCH);
            let u = s.normal.any_orthonormal_vector();
            let v = s.normal.cross(u);
            let near_edge = (0..8).any(|k| {
                let angle = k as f64 * std::f64::consts::FRAC_PI_4;
                let q = s.position + radius * (angle.cos() * u + angle.sin() * v);
                self.blocked(light, q, key) != here
            });
            if near_edge {
                edges.push(i as u32);
            }
        }
        (visible, edges, shadowed)
    }
}

/// One pixel of a reference render.
struct Resolved {
    color: DVec3,
    coverage: Coverage,
    near_discontinuity: bool,
    lod_dependent: bool,
    shadow_edge: bool,
    shadowed: bool,
    /// Boxed: most pixels have none, and a render holds every pixel's.
    range: Option<Box<ColorRange>>,
}

/// What one surfel's shading found besides its colour.
#[derive(Clone, Copy, Default)]
struct Shaded {
    color: DVec3,
    near_discontinuity: bool,
    lod_dependent: bool,
    shadow_edge: bool,
    shadowed: bool,
    /// The colours another correct renderer may give the surfel, where it may give
    /// another: near a shadow's edge, from the lights whose edge it is taken off to them
    /// on; where a texture's level decides, at the other levels it may sample.
    range: Option<ColorRange>,
}

/// What shading a pixel needs: the rasterized fragments and the triangles they came from.
struct PixelShading<'a> {
    scene: &'a Scene,
    frame: &'a FrameState,
    screen: &'a [ScreenTriangle],
    world: &'a [WorldTriangle],
    /// Index in `world` of each object's first triangle.
    first_triangle: &'a [u32],
    shadows: &'a Shadows,
    exact: &'a [exact::Exact],
    rays: &'a Rays,
    offsets: &'a [(f64, f64)],
    rasterized: &'a Rasterized,
    /// Whether to find what another renderer may show instead (coverage, texture levels).
    know: bool,
    samples: usize,
    width: usize,
}

/// What a pixel's samples found: their colours summed (and the sums of their shadow
/// ranges, a colour standing for its own range where it has none), and the flags of
/// every surfel shaded.
#[derive(Default)]
struct Samples {
    /// The last sample's colour.
    last: DVec3,
    sum: DVec3,
    low: DVec3,
    high: DVec3,
    ranged: bool,
    near: bool,
    lod: bool,
    shadow_edge: bool,
    shadowed: bool,
}

impl Samples {
    /// A sample of a newly shaded surfel.
    fn add(&mut self, s: &Shaded) {
        self.near |= s.near_discontinuity;
        self.lod |= s.lod_dependent;
        self.shadow_edge |= s.shadow_edge;
        self.shadowed |= s.shadowed;
        self.add_color(s.color, s.range);
    }

    /// A sample's colour (of a surfel already counted, or of the background).
    fn add_color(&mut self, color: DVec3, range: Option<ColorRange>) {
        let r = range.unwrap_or(ColorRange { low: color, high: color });
        self.last = color;
        self.sum += color;
        self.low += r.low;
        self.high += r.high;
        self.ranged |= range.is_some();
    }

    /// The last sample may be `low` below its colour and `high` above (per channel).
    fn widen(&mut self, low: DVec3, high: DVec3) {
        if low != DVec3::ZERO || high != DVec3::ZERO {
            self.low += low;
            self.high += high;
            self.ranged = true;
        }
    }

    fn resolve(self, coverage: Coverage, samples: usize) -> Resolved {
        let n = samples as f64;
        Resolved {
            color: self.sum / n,
            coverage,
            near_discontinuity: self.near,
            lod_dependent: self.lod,
            shadow_edge: self.shadow_edge,
            shadowed: self.shadowed,
            range: self
                .ranged
                .then(|| Box::new(ColorRange { low: self.low / n, high: self.high / n })),
        }
    }
}

impl PixelShading<'_> {
    /// Pixel `p`'s colour (the mean of its samples), what it shows, whether a surfel it
    /// shades is near a discontinuity of the lighting, and whether a texture's level of
    /// detail decides it.
    fn pixel(&self, p: usize) -> Resolved {
        let centre = DVec2::new((p % self.width) as f64 + 0.5, (p / self.width) as f64 + 0.5);
        let mut shaded: Vec<(u32, Shaded)> = Vec::new();
        let mut first: Option<Coverage> = None;
        let mut mixed = false;
        let mut found = Samples { near: self.rasterized.near_cutoff[p], ..Default::default() };
        let corner = centre - DVec2::splat(0.5);
        let range = p * self.samples..(p + 1) * self.samples;
        let fragments = self.rasterized.fragments[range.clone()].iter();
        for ((fragment, &(ox, oy)), at) in fragments.zip(self.offsets).zip(range) {
            let seen = match fragment {
                None => {
                    found.add_color(self.frame.background, None);
                    Coverage::Background
                }
                // An exact surface is shaded at each sample (as the GPU's sample-rate
                // shading of it does).
                Some(f) if f.index as usize >= self.screen.len() => {
                    let e = &self.exact[f.index as usize - self.screen.len()];
                    let point = corner + DVec2::new(ox, oy);
                    found.near |= self.rays.grazing(e, point);
                    found.add(&self.shade_exact(e, point));
                    Coverage::Surface { object: e.object, triangle: 0 }
                }
                Some(f) => {
                    let tri = &self.screen[f.index as usize];
                    match self.surfel(f.index, centre, &mut shaded) {
                        (s, true) => found.add(&s),
                        (s, false) => found.add_color(s.color, s.range),
                    }
                    Coverage::Surface { object: tri.object, triangle: tri.triangle }
                }
            };
            let color = found.last;
            if self.know {
                let point = corner + DVec2::new(ox, oy);
                let (low, high) =
                    self.contested((at, fragment), color, (centre, point), &mut shaded);
                found.widen(low, high);
            }
            mixed |= first.is_some_and(|f| f != seen);
            first.get_or_insert(seen);
        }
        let coverage = if mixed { Coverage::Mixed } else { first.unwrap_or(Coverage::Background) };
        found.resolve(coverage, self.samples)
    }

    /// How far below and above `color` (per channel, at most 0 and at least 0) sample `at`
    /// may be on another rasterizer: it may let a contested triangle win the sample, and
    /// where the sample lies just inside its nearest triangle's edge with no triangle just
    /// beyond it (a silhouette), show what is behind. Triangles are shaded at the pixel's
    /// `centre` (as the nearest is), exact objects at the sample's `point`; `shaded`
    /// caches the triangles' surfels.
    fn contested(
        &self,
        (at, winner): (usize, &Option<Fragment>),
        color: DVec3,
        (centre, point): (DVec2, DVec2),
        shaded: &mut Vec<(u32, Shaded)>,
    ) -> (DVec3, DVec3) {
        let all = &self.rasterized.contested;
        let first = all.partition_point(|&(i, _)| i < at);
        let mut others: Vec<Option<Fragment>> = all[first..]
            .iter()
            .take_while(|&&(i, _)| i == at)
            .filter(|(_, f)| {
                winner.is_none_or(|w| w.index != f.index && f.depth < w.depth + w.ties(f))
            })
            .map(|&(_, f)| Some(f))
            .collect();
        if winner.is_some_and(|w| w.near_edge && self.open_edge_near(w, &others, point)) {
            others.push(self.rasterized.behind[at]);
        }
        let (mut low, mut high) = (DVec3::ZERO, DVec3::ZERO);
        for other in others {
            let other = self.color_of(other, (centre, point), shaded);
            low = low.min(other - color);
            high = high.max(other - color);
        }
        (low, high)
    }

    /// Whether `point` lies within [`COVERAGE_MARGIN`] of an edge that only one of the
    /// triangles there (`winner` and the contested `others`) has: the edge of the surface
    /// (a silhouette), beyond which lies what is behind, not another triangle of it.
    fn open_edge_near(&self, winner: Fragment, others: &[Option<Fragment>], point: DVec2) -> bool {
        let there: Vec<[DVec2; 3]> = std::iter::once(winner)
            .chain(others.iter().flatten().copied())
            .filter_map(|f| self.screen.get(f.index as usize).map(|t| t.screen))
            .collect();
        there.iter().enumerate().any(|(i, &[a, b, c])| {
            [(a, b), (b, c), (c, a)].into_iter().any(|(p, q)| {
                let near = edge(p, q, point).abs() < COVERAGE_MARGIN * (q - p).length();
                let shared = there
                    .iter()
                    .enumerate()
                    .any(|(j, t)| j != i && t.contains(&p) && t.contains(&q));
                near && !shared
            })
        })
    }

    /// The colour of `fragment` at a sample: the background for none, a triangle's shaded
    /// at `centre` (cached in `shaded`), an exact object's at the sample's `point`.
    fn color_of(
        &self,
        fragment: Option<Fragment>,
        (centre, point): (DVec2, DVec2),
        shaded: &mut Vec<(u32, Shaded)>,
    ) -> DVec3 {
        let Some(f) = fragment else { return self.frame.background };
        if f.index as usize >= self.screen.len() {
            return self
                .shade_exact(&self.exact[f.index as usize - self.screen.len()], point)
                .color;
        }
        self.surfel(f.index, centre, shaded).0.color
    }

    /// Screen triangle `index` shaded at the pixel's `centre`, once a pixel: from `shaded`
    /// when it is there (false), else shaded now and kept there (true).
    fn surfel(&self, index: u32, centre: DVec2, shaded: &mut Vec<(u32, Shaded)>) -> (Shaded, bool) {
        let tri = &self.screen[index as usize];
        let key = self.first_triangle[tri.object as usize] + tri.triangle;
        if let Some(&(_, s)) = shaded.iter().find(|(k, _)| *k == key) {
            return (s, false);
        }
        let s = self.shade(tri, key, centre);
        shaded.push((key, s));
        (s, true)
    }

    /// Shades exact object `e` where the ray through screen point `p` meets it.
    fn shade_exact(&self, e: &exact::Exact, p: DVec2) -> Shaded {
        let Some(hit) = self.rays.hit(e, p) else {
            return Shaded { color: self.frame.background, ..Default::default() };
        };
        let object = &self.frame.objects[e.object as usize];
        let material = &self.scene.materials[object.material];
        let normal = safe_normalize(normal_matrix(&e.model) * hit.hit.normal, DVec3::Y);
        let view = safe_normalize(self.rays.eye - hit.position, normal);
        let surfel = Surfel { position: hit.position, normal, view };
        // No vertex colours on an exact surface: white, as on a mesh without them.
        let white;
        let material = if material.vertex_colors {
            white = crate::scene::Material { diffuse: DVec3::ONE, ..material.clone() };
            &white
        } else {
            material
        };
        // The maps, over the pixel's footprint on the true surface.
        let mapped;
        let (mut levels, mut texel_edge) = (None, false);
        let material = if material.is_textured() {
            let (dx, dy) = e.uv_footprint(self.rays.eye, |q| self.rays.through(q), p, &hit);
            let maps = (&self.scene.textures[..], self.know);
            (mapped, levels, texel_edge) = textured(material, maps, hit.hit.uv, dx, dy);
            &mapped
        } else {
            material
        };
        // The true surface is its own face: a shadow terminator only where N.L is 0.
        let lit = (&self.frame.lights[..], self.frame.ambient, self.shadows);
        let mut shaded = lighting(lit, (material, levels.as_deref()), &surfel, (normal, u32::MAX));
        shaded.near_discontinuity |= texel_edge;
        shaded
    }

    fn shade(&self, tri: &ScreenTriangle, key: u32, centre: DVec2) -> Shaded {
        let object = &self.frame.objects[tri.object as usize];
        shade_at(
            tri,
            (key, &self.world[key as usize]),
            centre,
            &self.scene.materials[object.material],
            (self.scene, self.frame, self.know),
            self.shadows,
        )
    }
}

/// Rasterizes one triangle into the samples of `target`'s rows, where its cut-out (if its
/// material has one) leaves it.
fn rasterize(tri: &ScreenTriangle, index: u32, cutouts: &Cutouts, target: Target) {
    let Target { y0, rows, width, offsets, out, behind, near_cutoff, contested } = target;
    let [a, b, c] = tri.screen;
    let area = edge(a, b, c);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    // Order the corners so the interior has positive edge functions.
    let (b, c, order) = if area > 0.0 { (b, c, [0, 1, 2]) } else { (c, b, [0, 2, 1]) };
    let area = area.abs();
    let min = a.min(b).min(c);
    let max = a.max(b).max(c);
    let x_start = (min.x - 1.0).floor().max(0.0) as usize;
    let x_end = ((max.x + 1.0).ceil().max(0.0) as usize).min(width);
    let y_start = ((min.y - 1.0).floor().max(y0 as f64) as usize).max(y0);
    let y_end = ((max.y + 1.0).ceil().max(0.0) as usize).min(y0 + rows);
    if x_start >= x_end || y_start >= y_end {
        return;
    }
    let inward = |p: DVec2, q: DVec2| DVec2::new(-(q.y - p.y), q.x - p.x);
    let owns = [owns_edge(inward(b, c)), owns_edge(inward(c, a)), owns_edge(inward(a, b))];
    // An edge function is the distance from the edge times the edge's length.
    let margin =
        [(c - b).length(), (a - c).length(), (b - a).length()].map(|l| -COVERAGE_MARGIN * l);
    // Depth is affine on screen: its gradient from the edge functions' (constant) ones.
    let depth_at = |p: DVec2| {
        let e = [edge(b, c, p), edge(c, a, p), edge(a, b, p)];
        (0..3).map(|k| e[k] / area * tri.depth[order[k]]).sum::<f64>()
    };
    // (Only for the reference's knowledge, kept with `behind`.)
    let slope = match behind.is_empty() {
        true => DVec2::ZERO,
        false => DVec2::new(depth_at(a + DVec2::X), depth_at(a + DVec2::Y)) - depth_at(a),
    };
    let slope = slope.length() as f32;
    let samples = offsets.len();
    for y in y_start..y_end {
        for x in x_start..x_end {
            // The cut-out's test, made at the pixel's first covered sample.
            let mut cut: Option<Option<(bool, bool)>> = None;
            for (s, &(ox, oy)) in offsets.iter().enumerate() {
                let p = DVec2::new(x as f64 + ox, y as f64 + oy);
                // e0 is opposite corner a, e1 opposite b, e2 opposite c.
                let e = [edge(b, c, p), edge(c, a, p), edge(a, b, p)];
                let inside = !e.iter().zip(owns).any(|(&e, own)| e < 0.0 || (e == 0.0 && !own));
                if e.iter().zip(margin).any(|(&e, m)| e < m) || (!inside && behind.is_empty()) {
                    continue;
                }
                let near_edge = e.iter().zip(margin).any(|(&e, m)| e < -m);
                let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                if let Some((there, near)) = *cut.get_or_insert_with(|| cutouts.test(tri, centre)) {
                    near_cutoff[(y - y0) * width + x] |= near && inside;
                    if !there {
                        continue;
                    }
                }
                let l = [e[0] / area, e[1] / area, e[2] / area];
                // Back to the triangle's own corner order for its per-vertex data.
                let mut lambda = [0.0; 3];
                for k in 0..3 {
                    lambda[order[k]] = l[k];
                }
                let depth: f64 = (0..3).map(|k| lambda[k] * tri.depth[k]).sum();
                let at = ((y - y0) * width + x) * samples + s;
                let fragment = Fragment { depth, index, near_edge, slope };
                if inside {
                    depth_test(fragment, (&mut out[at], behind.get_mut(at)), (at, contested));
                } else if !behind.is_empty() {
                    // Just outside: another rasterizer may count it in, if nothing nearer is.
                    contested.push((at, fragment));
                }
            }
        }
    }
}

/// The depth test of `fragment` against a sample's nearest and the nearest behind it that
/// covers it beyond doubt (`slot`, `behind`, none when not kept); a fragment that ties with the nearest ([`Fragment::ties`]), in
/// front or behind, is contested at sample `at`.
fn depth_test(
    fragment: Fragment,
    (slot, behind): (&mut Option<Fragment>, Option<&mut Option<Fragment>>),
    (at, contested): (usize, &mut Vec<(usize, Fragment)>),
) {
    let Some(behind) = behind else {
        // The reference was not asked what another rasterizer may show: the plain test.
        if slot.is_none_or(|f| fragment.depth < f.depth) {
            *slot = Some(fragment);
        }
        return;
    };
    match *slot {
        Some(f) if fragment.depth >= f.depth => {
            if fragment.depth - f.depth < f.ties(&fragment) {
                contested.push((at, fragment));
            }
            if !fragment.near_edge && behind.is_none_or(|b| fragment.depth < b.depth) {
                *behind = Some(fragment);
            }
        }
        previous => {
            if let Some(f) = previous {
                if f.depth - fragment.depth < f.ties(&fragment) {
                    contested.push((at, f));
                }
                if !f.near_edge {
                    *behind = Some(f);
                }
            }
            *slot = Some(fragment);
        }
    }
}

/// How much a texture's level of detail may differ between the reference's analytic
/// footprint and the GPU's estimate before the two may sample different levels: levels of
/// detail within this of magnification (0) or of the last level count as deciding.
const LOD_MARGIN: f64 = 0.5;

/// Perspective-correct barycentrics of the original triangle at screen point `p`, and
/// their derivatives along x and y (the analytic footprint textures are filtered over).
fn barycentrics(tri: &ScreenTriangle, p: DVec2) -> (DVec3, DVec3, DVec3) {
    let [a, b, c] = tri.screen;
    let area = edge(a, b, c);
    let l = [edge(b, c, p) / area, edge(c, a, p) / area, edge(a, b, p) / area];
    // d edge(q, r, p) / dp = (-(r.y - q.y), r.x - q.x).
    let dl = |q: DVec2, r: DVec2| DVec2::new(-(r.y - q.y), r.x - q.x) / area;
    let dl = [dl(b, c), dl(c, a), dl(a, b)];
    let w = tri.inv_w;
    let n = tri.bary[0] * l[0] * w[0] + tri.bary[1] * l[1] * w[1] + tri.bary[2] * l[2] * w[2];
    let d = l[0] * w[0] + l[1] * w[1] + l[2] * w[2];
    let derivative = |axis: usize| {
        let dn = tri.bary[0] * dl[0][axis] * w[0]
            + tri.bary[1] * dl[1][axis] * w[1]
            + tri.bary[2] * dl[2][axis] * w[2];
        let dd = dl[0][axis] * w[0] + dl[1][axis] * w[1] + dl[2][axis] * w[2];
        (dn * d - n * dd) / (d * d)
    };
    (n / d, derivative(0), derivative(1))
}

/// `material` with its maps sampled at `uv` over the footprint `du_dx`, `du_dy`; and where a
/// texture's level of detail decides the colour (another renderer may choose another
/// level), the material at the levels it may choose instead ([`lod_shifts`]): none unless
/// `know` asks; and whether a nearest-filtered map was read at a texel's edge (another
/// renderer may read the texel beside).
fn textured(
    material: &crate::scene::Material,
    (textures, know): (&[std::sync::Arc<crate::scene::Texture>], bool),
    uv: DVec2,
    du_dx: DVec2,
    du_dy: DVec2,
) -> (crate::scene::Material, Option<Vec<crate::scene::Material>>, bool) {
    let (m, lod, texel_edge) = mapped(material, textures, uv, (du_dx, du_dy), 0.0);
    let others = lod.map(|lod| match know {
        true => lod_shifts(lod)
            .into_iter()
            .map(|shift| mapped(material, textures, uv, (du_dx, du_dy), shift).0)
            .collect(),
        false => Vec::new(),
    });
    (m, others, texel_edge)
}

/// The shifts of level of detail from the reference's `lod` that another renderer may
/// sample at: a level either way (a GPU estimates the footprint from 2x2-pixel
/// differences), and the whole levels between, where trilinear filtering's colour turns.
fn lod_shifts(lod: f64) -> Vec<f64> {
    let whole = ((lod - 1.0).ceil() as i64..=(lod + 1.0).floor() as i64).map(|k| k as f64 - lod);
    [-1.0, 1.0].into_iter().chain(whole).filter(|&s| s != 0.0).collect()
}

/// `material` with its maps applied at the surfel (docs/shading-notes.md, "Textures": the
/// diffuse map's colour multiplies ambient and diffuse, the specular map's the specular),
/// sampled over the footprint scaled by `2^shift` (`shift` levels of detail up); and the
/// level of detail of its first map whose level decides the colour, and whether a
/// nearest-filtered map was read at a texel's edge.
fn mapped(
    material: &crate::scene::Material,
    textures: &[std::sync::Arc<crate::scene::Texture>],
    uv: DVec2,
    (du_dx, du_dy): (DVec2, DVec2),
    shift: f64,
) -> (crate::scene::Material, Option<f64>, bool) {
    let mut m = material.clone();
    let st = m.map_uv(uv);
    let scale = shift.exp2();
    let (dx, dy) = (m.map_uv_vector(du_dx) * scale, m.map_uv_vector(du_dy) * scale);
    let mut deciding: Option<f64> = None;
    let mut texel_edge = false;
    let mut sample = |map: Option<usize>| {
        map.map(|i| {
            let texture = &textures[i];
            let s = texture.sample_filtered(st, (dx, dy), material.wrap, material.filter);
            texel_edge |= s.near_texel_edge;
            let last = (texture.levels.len() - 1) as f64;
            if s.lod > -LOD_MARGIN && s.lod < last + LOD_MARGIN && last > 0.0 {
                deciding.get_or_insert(s.lod);
            }
            s.color
        })
    };
    // A metallic-roughness map replaces the colours and exponent first (its texels as
    // stored: the texture is data).
    if let Some(mr) = material.metal_rough {
        let texel = sample(Some(mr.map)).unwrap_or(DVec3::ONE);
        mr.apply(&mut m, texel);
    }
    let (diffuse, specular) = (sample(material.diffuse_map), sample(material.specular_map));
    if let Some(t) = sample(material.emissive_map) {
        m.emissive *= t;
    }
    if let Some(t) = diffuse {
        m.ambient *= t;
        m.diffuse *= t;
    }
    if let Some(t) = specular {
        m.specular *= t;
    }
    (m, deciding, texel_edge)
}

/// Shades triangle `tri` at screen point `p` (perspective-correct attributes); also says
/// whether the surfel is near a discontinuity of the lighting, and whether a texture's
/// level of detail decides it.
fn shade_at(
    tri: &ScreenTriangle,
    (key, world): (u32, &WorldTriangle),
    p: DVec2,
    material: &crate::scene::Material,
    (scene, frame, know): (&Scene, &FrameState, bool),
    shadows: &Shadows,
) -> Shaded {
    let (lights, scene_ambient, eye) = (&frame.lights, frame.ambient, frame.camera.position);
    let (bary, bary_dx, bary_dy) = barycentrics(tri, p);
    let interpolate = |v: &[DVec3; 3]| v[0] * bary.x + v[1] * bary.y + v[2] * bary.z;
    let position = interpolate(&world.position);
    let [p0, p1, p2] = world.position;
    let face = safe_normalize((p1 - p0).cross(p2 - p0), DVec3::Y);
    let normal = safe_normalize(interpolate(&world.normal), face);
    // A double-sided material lights a back face with the flipped normal.
    let model = &frame.objects[tri.object as usize].model;
    let flip = material.sides == crate::scene::Sides::Two && !faces_eye(world, eye, model);
    let normal = if flip { -normal } else { normal };
    let view = safe_normalize(eye - position, normal);
    let surfel = Surfel { position, normal, view };
    // Vertex colours replace the diffuse colour, interpolated like the normal.
    let vertex_colored;
    let material = if material.vertex_colors {
        vertex_colored =
            crate::scene::Material { diffuse: interpolate(&world.color), ..material.clone() };
        &vertex_colored
    } else {
        material
    };
    let mapped;
    let (mut levels, mut texel_edge) = (None, false);
    let material = if material.is_textured() {
        let uv_of = |b: DVec3| world.uv[0] * b.x + world.uv[1] * b.y + world.uv[2] * b.z;
        let maps = (&scene.textures[..], know);
        (mapped, levels, texel_edge) =
            textured(material, maps, uv_of(bary), uv_of(bary_dx), uv_of(bary_dy));
        &mapped
    } else {
        material
    };
    let lit = (&lights[..], scene_ambient, shadows);
    let mut shaded = lighting(lit, (material, levels.as_deref()), &surfel, (face, key));
    shaded.near_discontinuity |= texel_edge;
    shaded
}

/// The light at a surfel (of triangle `key`, whose unit normal is `face`): its colour,
/// whether it is near a discontinuity of the lighting or a shadow's edge, and whether
/// it is in a shadow. Only the lights that can reach the surfel are visited. `levels`,
/// where a texture's level of detail decides the colour, is the material at the other
/// levels of its textures another renderer may sample (and none, where the reference is
/// not asked for them).
fn lighting(
    (lights, scene_ambient, shadows): (&[LightState], DVec3, &Shadows),
    (material, levels): (&crate::scene::Material, Option<&[crate::scene::Material]>),
    surfel: &Surfel,
    (face, key): (DVec3, u32),
) -> Shaded {
    let reaching = shadows.reach.at(surfel.position);
    let near = shading::near_edge(material, surfel)
        || reaching
            .iter()
            .any(|&i| shading::near_discontinuity(&lights[i as usize], material, surfel));
    let (visible, edges, shadowed) = shadows.visibility(lights, surfel, face, key);
    let shade = |v: &[f64], m| shading::shade(lights, reaching, v, scene_ambient, m, surfel);
    let color = shade(&visible, material);
    let mut range = ColorRange { low: color, high: color };
    // The colour is linear in each light's visibility, so whatever share of those lights a
    // GPU's (filtered) map lets through, its colour lies between these two.
    if !edges.is_empty() {
        let (mut off, mut on) = (visible.clone(), visible.clone());
        for &i in &edges {
            (off[i as usize], on[i as usize]) = (0.0, 1.0);
        }
        range = range.with(shade(&off, material)).with(shade(&on, material));
    }
    for other in levels.into_iter().flatten() {
        range = range.with(shade(&visible, other));
    }
    Shaded {
        color,
        near_discontinuity: near,
        lod_dependent: levels.is_some(),
        shadow_edge: !edges.is_empty(),
        shadowed,
        range: (range.low != color || range.high != color).then_some(range),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(points: [(f64, f64); 3]) -> ScreenTriangle {
        ScreenTriangle {
            object: 0,
            triangle: 0,
            screen: points.map(|(x, y)| DVec2::new(x, y)),
            depth: [0.5; 3],
            inv_w: [1.0; 3],
            bary: [DVec3::X, DVec3::Y, DVec3::Z],
        }
    }

    fn coverage(t: &ScreenTriangle, w: usize, h: usize) -> Vec<bool> {
        rasterized(t, w, h).0
    }

    /// Which pixels `t` covers, and which it contests.
    fn rasterized(t: &ScreenTriangle, w: usize, h: usize) -> (Vec<bool>, Vec<usize>) {
        // One object of an opaque material: no cut-out.
        let mut scene = Scene::new("t.rhai".into());
        scene.meshes.push(std::sync::Arc::new(crate::scene::Mesh::cube(1.0)));
        scene.materials.push(crate::scene::Material::default());
        scene.nodes.push(crate::scene::Node {
            name: "cube".into(),
            loc: crate::SourceLoc::file_only(std::path::Path::new("t.rhai")),
            parent: None,
            transform: Default::default(),
            kind: crate::scene::NodeKind::Object { mesh: 0, material: 0, part: Default::default() },
            casts_shadows: true,
        });
        let frame = scene.frame(0).unwrap();
        let cutouts = Cutouts { scene: &scene, frame: &frame, world: &[], first_triangle: &[0] };
        let (mut out, mut near) = (vec![None; w * h], vec![false; w * h]);
        let (mut contested, mut behind) = (Vec::new(), vec![None; w * h]);
        let target = Target {
            y0: 0,
            rows: h,
            width: w,
            offsets: &[(0.5, 0.5)],
            out: &mut out,
            behind: &mut behind,
            near_cutoff: &mut near,
            contested: &mut contested,
        };
        rasterize(t, 0, &cutouts, target);
        (out.iter().map(Option::is_some).collect(), contested.iter().map(|c| c.0).collect())
    }

    #[test]
    fn a_sample_within_the_margin_outside_a_triangle_is_contested() {
        // The right edge of the triangle at x = 2.5 - d: the centre of pixel (2, 1) is d
        // outside it.
        for (d, contested) in [(1.0 / 32.0, true), (1.0 / 8.0, false)] {
            let t = tri([(0.0, 0.0), (2.5 - d, 0.0), (2.5 - d, 4.0)]);
            let (covered, others) = rasterized(&t, 4, 4);
            assert!(!covered[4 + 2], "the centre is outside by {d}");
            assert_eq!(others.contains(&(4 + 2)), contested, "outside by {d}");
            assert!(covered[4 + 1] && !others.contains(&(4 + 1)), "a pixel well inside");
        }
    }

    #[test]
    fn pixels_on_a_shared_edge_belong_to_exactly_one_triangle() {
        // A 4x4 square split along its diagonal, which passes through pixel centres... and
        // along its vertical and horizontal edges at pixel centres too.
        let (w, h) = (6, 6);
        for (first, second) in [
            ([(0.5, 0.5), (4.5, 0.5), (4.5, 4.5)], [(0.5, 0.5), (4.5, 4.5), (0.5, 4.5)]),
            ([(0.5, 0.5), (4.5, 4.5), (4.5, 0.5)], [(0.5, 0.5), (0.5, 4.5), (4.5, 4.5)]),
        ] {
            let a = coverage(&tri(first), w, h);
            let b = coverage(&tri(second), w, h);
            for i in 0..w * h {
                assert!(!(a[i] && b[i]), "pixel {i} drawn twice");
            }
            // Inside the square's interior (away from its outer edges) every pixel is drawn.
            for y in 1..4 {
                for x in 1..4 {
                    assert!(a[y * w + x] || b[y * w + x], "pixel {x},{y} missed");
                }
            }
        }
    }

    #[test]
    fn top_left_rule_keeps_the_top_and_left_edges() {
        // A rectangle exactly on pixel centres: columns 1..=3 and rows 1..=3 centres lie on
        // or inside; the right and bottom edges (x = 3.5, y = 3.5) are not owned.
        let (w, h) = (6, 6);
        let a = coverage(&tri([(1.5, 1.5), (3.5, 1.5), (3.5, 3.5)]), w, h);
        let b = coverage(&tri([(1.5, 1.5), (3.5, 3.5), (1.5, 3.5)]), w, h);
        let drawn: Vec<(usize, usize)> =
            (0..w * h).filter(|&i| a[i] || b[i]).map(|i| (i % w, i / w)).collect();
        assert_eq!(drawn, [(1, 1), (2, 1), (1, 2), (2, 2)]);
    }
}
