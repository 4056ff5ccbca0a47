//! The wgpu renderer: uploads a scene's meshes and materials once, then renders frames
//! offscreen into a float target and reads them back. Nothing is created per frame:
//! pipeline, buffers, bind groups and textures are made once and reused.

mod cache;
pub mod context;
pub mod culling;
pub mod gpu_types;
mod passes;
pub mod pipeline;
pub mod readback;
mod resources;
mod shadows;

use std::sync::mpsc;

use glam::DMat4;

use cache::{PipelineKey, PipelineSet};
pub use context::{BackendChoice, GpuContext};
use culling::{
    facing_runs, frustum_planes, overlap_share, quad_rect, screen_rect, sphere_in_frustum,
    sphere_quad,
};
pub use culling::{light_reach, tile_lists};
use gpu_types::{camera_relative, in_shader_order, FrameRaw, LightRaw, ObjectRaw};
use pipeline::ColorTarget;
pub use pipeline::Precision;
use resources::{check_image_size, GpuMesh, GpuTexture, SceneBuffers, Targets};

use crate::image::ImageF32;
use crate::scene::frame::{FrameState, LightType};
use crate::scene::quadric::Quadric;
use crate::scene::Scene;
use crate::{Error, Result};

pub use crate::shader::ShaderSource;

/// The least [`culling::overlap_share`] of the exact objects' screen rectangles, times
/// the scene's light count, at which a frame draws the exact front pre-pass: what it saves
/// is the lighting of hidden exact fragments, what it costs is a second draw of every
/// exact proxy with the ray alone. Chosen by measurement (docs/performance.md, "Exact
/// spheres and cylinders": the break-even measured near 5.6).
const EXACT_FRONT_WORTH: f64 = 8.0;

/// `FOOTLIGHT_EXACT_FRONT=always` or `never`, read once: the exact front pre-pass
/// wherever exact objects overlap at all, or nowhere, instead of where it pays (how
/// docs/performance.md measures it).
fn exact_front_override() -> Option<bool> {
    static CHOICE: std::sync::OnceLock<Option<bool>> = std::sync::OnceLock::new();
    *CHOICE.get_or_init(|| match std::env::var("FOOTLIGHT_EXACT_FRONT").as_deref() {
        Ok("always") => Some(true),
        Ok("never") => Some(false),
        _ => None,
    })
}

/// How fragments that end up hidden behind others are kept from being shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hidden {
    /// Draw in the scene's order; the depth test discards hidden fragments only after
    /// nearer ones were drawn, so far objects drawn first are shaded for nothing.
    Unsorted,
    /// Draw whole objects nearest first, so the early depth test rejects most hidden
    /// fragments before shading.
    FrontToBack,
    /// Draw depth alone first, then shade only the fragment that won each pixel.
    DepthPrepass,
}

/// The work the renderer leaves out because the frame does not need it. Each is exact: it
/// changes no pixel (or, where the order of floating-point operations differs, at most an
/// 8-bit code; docs/performance.md says which). [`Skips::none`] is `--no-skip`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Skips {
    /// Build the pipeline for the scene's light counts and for whether any material has
    /// a specular colour (override constants), instead of a generic pipeline.
    pub specialize: bool,
    /// Leave out objects whose bounding sphere lies outside the view frustum.
    pub cull: bool,
    pub hidden: Hidden,
    /// Light culling, the one approximate skip: a point or spot light is evaluated only in
    /// the 16x16-pixel tiles its reach touches, the reach being where it adds less than
    /// this much to any channel (linear, for material colours up to 1). `None`: off, the
    /// default (docs/performance.md measures its gain and its error).
    pub light_cutoff: Option<f64>,
    /// Draw the shadow maps again only when their views or a caster changed (otherwise
    /// every frame).
    pub shadow_maps: bool,
    /// The exact front pre-pass, where exact objects are drawn at one sample a pixel: an
    /// exact fragment hidden by another exact object is not shaded.
    pub exact_front: bool,
}

impl Default for Skips {
    fn default() -> Self {
        Self {
            specialize: true,
            cull: true,
            hidden: Hidden::FrontToBack,
            light_cutoff: None,
            shadow_maps: true,
            exact_front: true,
        }
    }
}

impl Skips {
    /// No skip at all: the baseline each skip's gain is measured against.
    pub fn none() -> Self {
        Self {
            specialize: false,
            cull: false,
            hidden: Hidden::Unsorted,
            light_cutoff: None,
            shadow_maps: false,
            exact_front: false,
        }
    }
}

/// A frame submitted to the GPU whose pixels are still to be read back.
pub struct PendingFrame {
    slot: usize,
    width: u32,
    height: u32,
    submission: wgpu::SubmissionIndex,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

pub struct GpuRenderer {
    ctx: GpuContext,
    pipelines: PipelineSet,
    /// The light gizmos' vertices, made per frame (grown when a frame needs more).
    gizmo_buffer: Option<wgpu::Buffer>,
    skips: Skips,
    /// How many objects the last frame drew (after culling).
    drawn: usize,
    /// How many exact spheres of the last frame had a screen-space quad
    /// (`culling::sphere_quad`).
    sphere_quads: usize,
    /// The readback buffer the next frame goes to.
    next_slot: usize,
    meshes: Vec<GpuMesh>,
    /// The scene's textures, and the white one that stands for a missing map.
    textures: (Vec<GpuTexture>, wgpu::TextureView),
    buffers: SceneBuffers,
    targets: Option<Targets>,
    /// What was last written to the object and light buffers, so unchanged data is not
    /// uploaded again.
    uploaded_objects: Vec<u8>,
    uploaded_lights: Vec<u8>,
    /// For each object of the frame that is an exact quadric, the runs of its proxy's
    /// indices that face the eye (`culling::facing_runs`); None: the whole mesh.
    proxy_runs: Vec<Option<Vec<std::ops::Range<u32>>>>,
    /// For each exact object of the frame, the screen rectangle around its proxy (None:
    /// off screen, or not exact).
    exact_rects: Vec<Option<[f64; 4]>>,
    /// Whether this frame draws the exact front pre-pass (`exact_front_pays`).
    exact_front_now: bool,
    shadows: shadows::ShadowMaps,
    /// The frame's shadow views in the atlas, and each one's resolution (set by
    /// `upload_frame`, read when recording).
    shadow_views: (Vec<gpu_types::ShadowViewRaw>, Vec<u32>),
    /// Frames whose shadow maps were drawn with the skip off (`--no-skip=shadows`).
    shadow_frames: u64,
}

impl GpuRenderer {
    /// Uploads `scene` (meshes, materials) and builds the pipeline from `shader`.
    pub fn new(ctx: GpuContext, scene: &Scene, shader: &ShaderSource) -> Result<Self> {
        Self::build(ctx, scene, shader, Skips::default(), Precision::Float, None)
    }

    /// [`GpuRenderer::new`] with the skips chosen (`--no-skip` measures without them).
    pub fn with_skips(
        ctx: GpuContext,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
    ) -> Result<Self> {
        Self::build(ctx, scene, shader, skips, Precision::Float, None)
    }

    /// [`GpuRenderer::with_skips`] rendering into an 8-bit target (`footlight bench`
    /// measures what that costs in error and saves in time).
    pub fn with_precision(
        ctx: GpuContext,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
        precision: Precision,
    ) -> Result<Self> {
        Self::build(ctx, scene, shader, skips, precision, None)
    }

    /// A renderer for a changed scene or shader on the same device, keeping what did not
    /// change: the pipeline when the shader and the features it is specialized for are the
    /// same, and the buffers of every mesh whose data is the same. `self` is untouched, so
    /// on error the caller still has a working renderer.
    pub fn rebuild(&self, scene: &Scene, shader: &ShaderSource) -> Result<Self> {
        let precision = match self.pipelines.key.target {
            ColorTarget::Unorm8 { srgb } => Precision::Unorm8 { srgb },
            _ => Precision::Float,
        };
        Self::build(self.ctx.clone(), scene, shader, self.skips, precision, Some(self))
    }

    fn build(
        ctx: GpuContext,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
        precision: Precision,
        previous: Option<&GpuRenderer>,
    ) -> Result<Self> {
        check_image_size(&ctx, scene)?;
        let key = PipelineKey::for_scene(&ctx, scene, shader, skips, precision)?;
        let device = &ctx.device;
        let pipelines = PipelineSet::build(device, scene, key, previous.map(|p| &p.pipelines))?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let needs_extras = pipelines.key.features.vertex_extras || !scene.shaders.is_empty();
        let kept = previous.map_or(&[][..], |p| &p.meshes);
        let meshes = resources::upload_meshes(device, scene, needs_extras, kept);
        let tiled_lights = pipelines.key.features.tiled.then(|| pipelines.key.light_counts.local());
        let textures =
            resources::upload_textures(&ctx, scene, previous.map_or(&[][..], |p| &p.textures.0));
        let shadows = shadows::ShadowMaps::new(
            device,
            scene,
            &pipelines.layouts.object,
            pipelines.key.features.exact,
        )?;
        let buffers = SceneBuffers::new(
            &ctx,
            scene,
            &pipelines.layouts,
            pipelines.key.light_binding,
            tiled_lights,
            &textures,
            &shadows,
        )?;
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::Gpu(format!("uploading the scene failed: {e}")));
        }
        ctx.check_errors("uploading the scene")?;
        Ok(Self {
            ctx,
            pipelines,
            gizmo_buffer: None,
            skips,
            drawn: 0,
            next_slot: 0,
            meshes,
            textures,
            buffers,
            targets: None,
            uploaded_objects: Vec::new(),
            proxy_runs: Vec::new(),
            exact_rects: Vec::new(),
            exact_front_now: false,
            sphere_quads: 0,
            uploaded_lights: Vec::new(),
            shadows,
            shadow_views: (Vec::new(), Vec::new()),
            shadow_frames: 0,
        })
    }

    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// How many objects the last frame drew: those the frustum culling kept.
    pub fn drawn_objects(&self) -> usize {
        self.drawn
    }

    /// Which exact shading pipelines the renderer built: the spheres', the cylinders'
    /// (one for each kind the scene has, and none for the others).
    pub fn exact_pipelines_built(&self) -> [bool; 2] {
        [false, true].map(|cylinder| self.pipelines.main.exact.get(cylinder).is_some())
    }

    /// Whether the last frame drew the exact front pre-pass (docs/performance.md, "Exact
    /// spheres and cylinders").
    pub fn drew_exact_front(&self) -> bool {
        self.exact_front_now
    }

    /// How many exact spheres of the last frame were to be drawn as their screen-space
    /// quad rather than their box, culled or not (docs/shading-notes.md, "Exact spheres and
    /// cylinders").
    pub fn sphere_quads(&self) -> usize {
        self.sphere_quads
    }

    /// Whether building this renderer (or its last `set_shader`) compiled a pipeline,
    /// rather than keeping the one it had.
    pub fn compiled_pipeline(&self) -> bool {
        self.pipelines.compiled
    }

    /// Rebuilds the pipeline from new shader text; on error the old pipeline stays.
    pub fn set_shader(&mut self, shader: &ShaderSource) -> Result<()> {
        self.pipelines = self.pipelines.with_shader(&self.ctx.device, shader)?;
        Ok(())
    }

    /// Renders one frame at `width` x `height` and returns its linear float pixels.
    pub fn render(&mut self, scene: &Scene, frame: &FrameState) -> Result<ImageF32> {
        let pending = self.submit(scene, frame)?;
        self.finish(pending)
    }

    /// Records and submits one frame, and asks for its readback, without waiting: the
    /// caller can prepare and submit the next frame (which reads back into the other
    /// buffer) before [`GpuRenderer::finish`] waits for this one. At most one frame may be
    /// pending when the next is submitted.
    pub fn submit(&mut self, scene: &Scene, frame: &FrameState) -> Result<PendingFrame> {
        let size = (scene.settings.width, scene.settings.height);
        if self.targets.as_ref().is_none_or(|t| (t.width, t.height) != size) {
            let (key, layouts) = (&self.pipelines.key, &self.pipelines.layouts);
            self.targets =
                Some(Targets::new(&self.ctx.device, layouts, size, key.target, key.samples));
        }
        // The view without its translation: positions are already camera-relative.
        let view = DMat4::from_quat(frame.camera.rotation.inverse());
        let aspect = size.0 as f64 / size.1 as f64;
        let view_proj = frame.camera.projection_reverse_z(aspect) * view;
        self.upload_frame(scene, frame, &view_proj, size)?;
        let gizmo_vertices = self.upload_gizmos(frame, &view_proj);
        let draws = self.draw_list(frame, &view_proj);
        self.drawn = draws.len();
        self.exact_front_now = self.exact_front_pays(&draws);
        if self.exact_front_now {
            let (device, layouts) = (&self.ctx.device, &self.pipelines.layouts);
            if let Some(targets) = self.targets.as_mut() {
                targets.ensure_exact_front(device, layouts);
            }
        }
        let slot = self.next_slot;
        let encoder = self.record(frame, &draws, gizmo_vertices, slot)?;
        let submission = self.ctx.queue.submit(Some(encoder.finish()));
        let targets = self.targets.as_ref().ok_or_else(|| Error::Gpu("no render target".into()))?;
        let (sender, mapped) = mpsc::channel();
        targets.readback[slot].slice(..).map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        self.next_slot = 1 - slot;
        Ok(PendingFrame { slot, width: size.0, height: size.1, submission, mapped })
    }

    /// Writes what the frame's shaders read: the frame uniform, the lights (in the
    /// shader's order) and the objects, each only when it changed, and the light tiles.
    fn upload_frame(
        &mut self,
        scene: &Scene,
        frame: &FrameState,
        view_proj: &DMat4,
        size: (u32, u32),
    ) -> Result<()> {
        let eye = frame.camera.position;
        let counts = self.pipelines.key.light_counts;
        let mut lights: Vec<LightRaw> =
            in_shader_order(&frame.lights).map(|l| LightRaw::from_state(l, eye)).collect();
        if self.shadows.active() {
            shadows::check_casters(frame, &self.pipelines.key.features.shadows)?;
            let aspect = size.0 as f64 / size.1 as f64;
            let views = crate::render::shadow::shadow_views(scene, frame, aspect);
            let (first, raws) = self.shadows.layout(frame, &views)?;
            for (raw, i) in lights.iter_mut().zip(shadows::shader_order_indices(frame)) {
                if let Some(settings) = frame.lights[i].shadow {
                    (raw.shadow_view, raw.shadow_faces) = first[i];
                    raw.shadow_constant = settings.constant_bias as f32;
                    raw.shadow_slope = settings.slope() as f32;
                }
            }
            let resolutions = views
                .iter()
                .flat_map(|v| std::iter::repeat_n(v.settings.resolution, v.views.len()))
                .collect();
            self.shadow_views = (raws, resolutions);
        }
        let mut frame_raw = FrameRaw {
            view_proj: view_proj.as_mat4().to_cols_array_2d(),
            _reserved: [0.0; 3],
            directional_count: counts.directional,
            scene_ambient: frame.ambient.as_vec3().to_array(),
            point_count: counts.point,
            spot_count: counts.spot,
            time: frame.time as f32,
            tiles_x: 0,
            _pad: 0,
        };
        if let (true, Some(cutoff)) = (self.pipelines.key.features.tiled, self.skips.light_cutoff) {
            frame_raw.tiles_x = self.upload_tiles(frame, size, cutoff)?;
        }
        let stride = self.buffers.object_stride as usize;
        let mut object_bytes = vec![0u8; stride * frame.objects.len()];
        self.proxy_runs.clear();
        self.exact_rects.clear();
        let front_possible = self.exact_front_possible();
        self.sphere_quads = 0;
        for (i, object) in frame.objects.iter().enumerate() {
            let source = &self.meshes[object.mesh].source;
            let quadric = source.quadric;
            let mut raw = ObjectRaw::from_object(&object.model, eye, quadric);
            // An exact object's proxy: its sphere's quad, or its box's faces facing the eye;
            // and for the exact front pre-pass, its screen rectangle and its index (exact
            // in f32 to 2^24; the pre-pass is off for more objects).
            let (runs, rect) = match quadric {
                None => (None, None),
                Some(q) => {
                    raw.quadric[3] = i as f32;
                    let to_clip = *view_proj * camera_relative(&object.model, eye);
                    let quad = match q {
                        Quadric::Sphere { radius } if self.quads_for_spheres() => {
                            sphere_quad(source, &to_clip, radius)
                        }
                        _ => None,
                    };
                    // The quad's rectangle where there is one, else the box's.
                    let rect = match &quad {
                        _ if !front_possible => None,
                        Some(corners) => quad_rect(corners, &to_clip),
                        None => screen_rect(source, &to_clip),
                    };
                    let runs = if let Some(corners) = quad {
                        raw.quad = corners.map(|c| c.as_vec3().extend(1.0).to_array());
                        raw.quadric[2] = 1.0;
                        self.sphere_quads += 1;
                        std::iter::once(0..6).collect()
                    } else {
                        facing_runs(source, &to_clip)
                    };
                    (Some(runs), rect)
                }
            };
            self.proxy_runs.push(runs);
            self.exact_rects.push(rect);
            object_bytes[i * stride..i * stride + size_of::<ObjectRaw>()]
                .copy_from_slice(bytemuck::bytes_of(&raw));
        }
        let queue = &self.ctx.queue;
        queue.write_buffer(&self.buffers.frame_buffer, 0, bytemuck::bytes_of(&frame_raw));
        let light_bytes: &[u8] = bytemuck::cast_slice(&lights);
        if !light_bytes.is_empty() && light_bytes != self.uploaded_lights {
            queue.write_buffer(&self.buffers.light_buffer, 0, light_bytes);
            self.uploaded_lights = light_bytes.to_vec();
        }
        if !object_bytes.is_empty() && object_bytes != self.uploaded_objects {
            queue.write_buffer(&self.buffers.object_buffer, 0, &object_bytes);
            self.uploaded_objects = object_bytes;
        }
        Ok(())
    }

    /// Whether exact spheres are drawn as their screen-space quad, or as their box: where
    /// the shader has the quad, unless `FOOTLIGHT_EXACT_PROXY=box` asks for the box (how
    /// docs/performance.md, "Exact spheres and cylinders", measures one against the other).
    fn quads_for_spheres(&self) -> bool {
        static BOX: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        let boxes =
            *BOX.get_or_init(|| std::env::var("FOOTLIGHT_EXACT_PROXY").is_ok_and(|v| v == "box"));
        self.pipelines.main.sphere_quads && !boxes
    }

    /// Writes the per-tile light lists of the frame's point and spot lights; returns the
    /// number of tiles in a row.
    fn upload_tiles(&self, frame: &FrameState, size: (u32, u32), cutoff: f64) -> Result<u32> {
        // The local lights follow the directional ones in the light array.
        let first_local = self.pipelines.key.light_counts.directional;
        let local: Vec<_> = in_shader_order(&frame.lights)
            .filter(|l| l.kind != LightType::Directional)
            .enumerate()
            .map(|(k, l)| (first_local + k as u32, l))
            .collect();
        let (tiles_x, lists) = tile_lists(&local, &frame.camera, size, cutoff);
        let bytes: &[u8] = bytemuck::cast_slice(&lists);
        let buffer = &self.buffers.tile_buffer;
        if bytes.len() as u64 > buffer.size() {
            return Err(Error::Gpu(format!(
                "light culling: {} bytes of light lists do not fit the {}-byte buffer made for \
                 {}x{}",
                bytes.len(),
                buffer.size(),
                size.0,
                size.1
            )));
        }
        self.ctx.queue.write_buffer(buffer, 0, bytes);
        Ok(tiles_x)
    }

    /// Waits for a submitted frame and returns its linear float pixels.
    pub fn finish(&mut self, pending: PendingFrame) -> Result<ImageF32> {
        let PendingFrame { slot, width, height, submission, mapped } = pending;
        self.ctx
            .device
            .poll(wgpu::PollType::Wait { submission_index: Some(submission), timeout: None })
            .map_err(|e| Error::Gpu(format!("waiting for the frame failed: {e}")))?;
        self.ctx.check_errors("rendering the frame")?;
        mapped
            .recv()
            .map_err(|_| Error::Gpu("the frame's readback never finished".into()))?
            .map_err(|e| Error::Gpu(format!("reading the frame back failed: {e}")))?;
        let targets = self.targets.as_ref().ok_or_else(|| Error::Gpu("no render target".into()))?;
        let buffer = &targets.readback[slot];
        let pixels = {
            let view = buffer
                .slice(..)
                .get_mapped_range()
                .map_err(|e| Error::Gpu(format!("reading the frame back failed: {e}")))?;
            let stride = readback::padded_bytes_per_row(width, targets.bytes_per_pixel) as usize;
            let row = (width * targets.bytes_per_pixel) as usize;
            // Straight from the padded rows, in one pass (no tightly packed copy first).
            let mut pixels = Vec::with_capacity(width as usize * height as usize);
            for line in view.chunks(stride).take(height as usize) {
                decode_pixels_into(&line[..row], self.pipelines.key.target, &mut pixels);
            }
            pixels
        };
        buffer.unmap();
        Ok(ImageF32 { width, height, pixels })
    }
}

impl GpuRenderer {
    /// Writes the frame's light gizmos (when the scene shows them) to the gizmo buffer, in
    /// clip space; returns how many vertices.
    fn upload_gizmos(&mut self, frame: &FrameState, view_proj: &DMat4) -> u32 {
        if self.pipelines.gizmos.is_none() {
            return 0;
        }
        let eye = frame.camera.position;
        let raw: Vec<pipeline::GizmoVertexRaw> = crate::render::gizmos::gizmo_lines(frame)
            .iter()
            .map(|v| pipeline::GizmoVertexRaw {
                clip: (*view_proj * (v.position - eye).extend(1.0)).as_vec4().to_array(),
                color: v.color.as_vec3().to_array(),
            })
            .collect();
        let bytes: &[u8] = bytemuck::cast_slice(&raw);
        if bytes.is_empty() {
            return 0;
        }
        if self.gizmo_buffer.as_ref().is_none_or(|b| b.size() < bytes.len() as u64) {
            self.gizmo_buffer = Some(self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("light gizmos"),
                size: bytes.len() as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(buffer) = &self.gizmo_buffer {
            self.ctx.queue.write_buffer(buffer, 0, bytes);
        }
        raw.len() as u32
    }

    /// Whether a frame of this scene could draw the exact front pre-pass: its pipelines
    /// can be built, and the scene has enough lights (the overlap share is at most 1).
    fn exact_front_possible(&self) -> bool {
        let lights = self.pipelines.key.light_counts.total() as f64;
        self.pipelines.main.exact_front.is_some()
            && exact_front_override().unwrap_or(lights >= EXACT_FRONT_WORTH)
    }

    /// Whether the exact front pre-pass pays this frame: its pipelines are built, and the
    /// exact objects drawn overlap each other on screen enough, for the scene's number of
    /// lights, for the shading it saves to outweigh drawing them twice ([`EXACT_FRONT_WORTH`]).
    fn exact_front_pays(&self, draws: &[usize]) -> bool {
        if !self.exact_front_possible() {
            return false;
        }
        let lights = self.pipelines.key.light_counts.total() as f64;
        let rects: Vec<[f64; 4]> = draws.iter().filter_map(|&i| self.exact_rects[i]).collect();
        let share = overlap_share(&rects);
        let pays = match exact_front_override() {
            Some(always) => always && share > 0.0,
            None => share * lights >= EXACT_FRONT_WORTH,
        };
        // Built the first time it pays.
        pays && self
            .pipelines
            .main
            .exact_front
            .as_ref()
            .is_some_and(|f| f.get(&self.ctx.device).is_some())
    }

    /// The objects to draw, in the order to draw them: all, in the scene's order, without
    /// skips; else those whose bounding sphere reaches into the view frustum (`cull`),
    /// nearest first (`FrontToBack`). `view_proj` is camera-relative.
    fn draw_list(&self, frame: &FrameState, view_proj: &DMat4) -> Vec<usize> {
        let eye = frame.camera.position;
        let forward = frame.camera.rotation * glam::DVec3::NEG_Z;
        let planes = frustum_planes(view_proj);
        let mut draws: Vec<(usize, f64)> = Vec::with_capacity(frame.objects.len());
        for (i, object) in frame.objects.iter().enumerate() {
            let (centre, radius) = self.meshes[object.mesh].bounds;
            let m = &object.model;
            let centre = m.transform_point3(centre) - eye;
            let scale = [m.x_axis, m.y_axis, m.z_axis]
                .iter()
                .map(|c| c.truncate().length())
                .fold(0.0, f64::max);
            let radius = radius * scale;
            if self.skips.cull && !sphere_in_frustum(&planes, centre, radius) {
                continue;
            }
            draws.push((i, centre.dot(forward) - radius));
        }
        if self.skips.hidden == Hidden::FrontToBack {
            // Stable: objects at equal depth keep the scene's order.
            draws.sort_by(|a, b| a.1.total_cmp(&b.1));
        }
        draws.into_iter().map(|(i, _)| i).collect()
    }
}

/// RGBA float rows (32-bit, or its bits in u32, or 16-bit) to RGB f32 pixels.
#[cfg(test)]
fn decode_pixels(rows: &[u8], target: ColorTarget) -> Vec<[f32; 3]> {
    let mut pixels = Vec::new();
    decode_pixels_into(rows, target, &mut pixels);
    pixels
}

/// [`decode_pixels`], appending to `pixels`.
fn decode_pixels_into(rows: &[u8], target: ColorTarget, pixels: &mut Vec<[f32; 3]>) {
    match target {
        ColorTarget::Unorm8 { srgb } => {
            // Back to the linear values the codes stand for: encoding them again gives the
            // same codes.
            let table = unorm8_table(srgb);
            pixels.extend(
                rows.chunks_exact(4)
                    .map(|p| [table[p[0] as usize], table[p[1] as usize], table[p[2] as usize]]),
            );
        }
        ColorTarget::Float16Msaa => pixels.extend(rows.chunks_exact(8).map(|p| {
            let c: [u16; 4] = bytemuck::pod_read_unaligned(p);
            [0, 1, 2].map(|i| half::f16::from_bits(c[i]).to_f32())
        })),
        // f32, or its bits in u32: the same bytes.
        ColorTarget::Float32 | ColorTarget::Float32Bits => {
            pixels.extend(rows.chunks_exact(16).map(|p| {
                let c: [f32; 4] = bytemuck::pod_read_unaligned(p);
                [c[0], c[1], c[2]]
            }))
        }
    }
}

/// The linear value of each 8-bit code of a target.
fn unorm8_table(srgb: bool) -> &'static [f32; 256] {
    static TABLES: std::sync::OnceLock<[[f32; 256]; 2]> = std::sync::OnceLock::new();
    let tables = TABLES.get_or_init(|| {
        [false, true].map(|srgb| {
            std::array::from_fn(|c| {
                let v = c as f64 / 255.0;
                (if srgb { crate::image::linear_from_srgb(v) } else { v }) as f32
            })
        })
    });
    &tables[usize::from(srgb)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_bit_targets_decode_to_values_that_encode_to_the_same_codes() {
        for (srgb, encoding) in
            [(true, crate::image::Encoding::Srgb), (false, crate::image::Encoding::Linear)]
        {
            let rows: Vec<u8> = (0..=255u8).flat_map(|c| [c, c, c, 255]).collect();
            let pixels = decode_pixels(&rows, ColorTarget::Unorm8 { srgb });
            let image = ImageF32 { width: 256, height: 1, pixels };
            let codes = image.to_rgb8(encoding);
            for c in 0..=255u8 {
                assert_eq!(codes[3 * c as usize], c, "srgb {srgb}, code {c}");
            }
        }
    }
}
