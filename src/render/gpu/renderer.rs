//! [`GpuRenderer`]: uploads a scene's meshes and materials once, then renders frames
//! offscreen into a float target and reads them back. Nothing is created on the GPU per
//! frame: pipelines, buffers, bind groups and textures are made once and reused. Each
//! frame, the host chooses what to draw ([`FrameChoices`]: culling, order, the exact
//! proxies, the exact front pre-pass), writes what changed, and records the passes.

use std::ops::Range;
use std::sync::{mpsc, Arc};

use glam::DMat4;

use super::cache::PipelineSet;
use super::context::{check_image_size, GpuContext};
use super::culling::{
    bounding_sphere, facing_runs, frustum_planes, overlap_share, quad_rect, screen_rect,
    sphere_in_frustum, sphere_quad, tile_lists,
};
use super::formats::{decode_pixels_into, ColorTarget, Precision};
use super::gpu_types::{
    camera_relative, in_shader_order, FrameRaw, GizmoVertexRaw, LightRaw, ObjectRaw, ShadowViewRaw,
    VertexRaw,
};
use super::key::PipelineKey;
use super::passes::{FrameDraw, Gizmos};
use super::readback;
use super::resources::{self, GpuMesh, GpuTexture, SceneBuffers};
use super::shadows::{self, Casters, ShadowMaps};
use super::targets::Targets;
use crate::image::ImageF32;
use crate::render::shadow_views::shadow_views;
use crate::render::{Hidden, ShaderSource, Skips};
use crate::scene::{FrameState, LightType, ObjectState, Quadric, Scene};
use crate::{Error, Result};

/// The least [`overlap_share`] of the exact objects' screen rectangles, times the scene's
/// light count, at which a frame draws the exact front pre-pass: what it saves is the
/// lighting of hidden exact fragments, what it costs is a second draw of every exact proxy
/// with the ray alone. Chosen by measurement (docs/performance.md, "Exact spheres and
/// cylinders": the break-even measured near 5.6).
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

/// `FOOTLIGHT_EXACT_PROXY=box`, read once: exact spheres drawn as their box instead of
/// their screen-space quad (how docs/performance.md, "Exact spheres and cylinders",
/// measures one against the other).
fn boxes_for_spheres() -> bool {
    static BOX: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *BOX.get_or_init(|| std::env::var("FOOTLIGHT_EXACT_PROXY").is_ok_and(|v| v == "box"))
}

/// A frame submitted to the GPU whose pixels are still to be read back.
pub struct PendingFrame {
    slot: usize,
    width: u32,
    height: u32,
    submission: wgpu::SubmissionIndex,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

/// What the host chose for one frame before recording it.
#[derive(Default)]
struct FrameChoices {
    /// The objects to draw, in the order to draw them (after culling).
    draws: Vec<usize>,
    /// For each object of the frame that is an exact quadric, the runs of its proxy's
    /// indices to draw (`culling::facing_runs`, or a sphere's quad); None: the whole mesh.
    proxy_runs: Vec<Option<Vec<Range<u32>>>>,
    /// For each exact object of the frame, the screen rectangle around its proxy (None:
    /// off screen, not exact, or the pre-pass is not possible).
    exact_rects: Vec<Option<[f64; 4]>>,
    /// Whether this frame draws the exact front pre-pass (`exact_front_pays`).
    exact_front: bool,
    /// How many exact spheres had a screen-space quad (`culling::sphere_quad`).
    sphere_quads: usize,
    /// The frame's shadow views in the atlas, and each one's resolution.
    shadow_views: Vec<ShadowViewRaw>,
    shadow_resolutions: Vec<u32>,
}

impl FrameChoices {
    /// Empty, keeping the allocations for the next frame.
    fn clear(&mut self) {
        self.draws.clear();
        self.proxy_runs.clear();
        self.exact_rects.clear();
        self.exact_front = false;
        self.sphere_quads = 0;
        self.shadow_views.clear();
        self.shadow_resolutions.clear();
    }
}

pub struct GpuRenderer {
    ctx: GpuContext,
    pipelines: PipelineSet,
    /// The light gizmos' vertices, made per frame (grown when a frame needs more).
    gizmo_buffer: Option<wgpu::Buffer>,
    skips: Skips,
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
    shadows: ShadowMaps,
    /// Frames whose shadow maps were drawn with the skip off (`--no-skip=shadows`).
    shadow_frames: u64,
    /// What the last frame drew.
    last: FrameChoices,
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
        let shadows = ShadowMaps::new(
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
            shadows.bindings(),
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
            next_slot: 0,
            meshes,
            textures,
            buffers,
            targets: None,
            uploaded_objects: Vec::new(),
            uploaded_lights: Vec::new(),
            shadows,
            shadow_frames: 0,
            last: FrameChoices::default(),
        })
    }

    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// Whether frames evaluate point and spot lights per 16x16-pixel tile (light culling:
    /// lights with a range, or `--light-cutoff`).
    pub fn culls_lights(&self) -> bool {
        self.pipelines.key.features.tiled
    }

    /// How many objects the last frame drew: those the frustum culling kept.
    pub fn drawn_objects(&self) -> usize {
        self.last.draws.len()
    }

    /// Which exact shading pipelines the renderer built: the spheres', the cylinders'
    /// (one for each kind the scene has, and none for the others).
    pub fn exact_pipelines_built(&self) -> [bool; 2] {
        [false, true].map(|cylinder| self.pipelines.main.exact.get(cylinder).is_some())
    }

    /// Whether the last frame drew the exact front pre-pass (docs/performance.md, "Exact
    /// spheres and cylinders").
    pub fn drew_exact_front(&self) -> bool {
        self.last.exact_front
    }

    /// How many exact spheres of the last frame were to be drawn as their screen-space
    /// quad rather than their box, culled or not (docs/shading-notes.md, "Exact spheres and
    /// cylinders").
    pub fn sphere_quads(&self) -> usize {
        self.last.sphere_quads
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
        let mut choices = std::mem::take(&mut self.last);
        choices.clear();
        self.upload_posed(frame);
        self.upload_frame(scene, frame, &view_proj, size, &mut choices)?;
        let gizmo_vertices = self.upload_gizmos(frame, &view_proj);
        choices.draws = self.draw_list(frame, &view_proj);
        choices.exact_front = self.exact_front_pays(&choices);
        if choices.exact_front {
            let (device, layouts) = (&self.ctx.device, &self.pipelines.layouts);
            if let Some(targets) = self.targets.as_mut() {
                targets.ensure_exact_front(device, layouts);
            }
        }
        let slot = self.next_slot;
        let encoder = self.record(frame, &choices, gizmo_vertices, slot);
        self.last = choices;
        let encoder = encoder?;
        let submission = self.ctx.queue.submit(Some(encoder.finish()));
        let targets = self.targets.as_ref().ok_or_else(|| Error::Gpu("no render target".into()))?;
        let (sender, mapped) = mpsc::channel();
        targets.readback[slot].slice(..).map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        self.next_slot = 1 - slot;
        Ok(PendingFrame { slot, width: size.0, height: size.1, submission, mapped })
    }

    /// Writes the vertices of the frame's posed meshes (skins, morph targets) whose pose
    /// differs from what their buffer holds, and their new bounds.
    fn upload_posed(&mut self, frame: &FrameState) {
        for (id, posed) in &frame.posed {
            let Some(gpu) = self.meshes.get_mut(*id) else { continue };
            let same = gpu.posed.as_ref().is_some_and(|held| {
                Arc::ptr_eq(held, posed)
                    || (held.positions == posed.positions && held.normals == posed.normals)
            });
            if same {
                continue;
            }
            let vertices = VertexRaw::of_mesh(posed);
            self.ctx.queue.write_buffer(&gpu.vertices, 0, bytemuck::cast_slice(&vertices));
            gpu.bounds = bounding_sphere(posed);
            gpu.posed = Some(Arc::clone(posed));
            gpu.pose_version += 1;
        }
    }

    /// Writes what the frame's shaders read: the frame uniform, the lights (in the
    /// shader's order) and the objects, each only when it changed, and the light tiles.
    fn upload_frame(
        &mut self,
        scene: &Scene,
        frame: &FrameState,
        view_proj: &DMat4,
        size: (u32, u32),
        choices: &mut FrameChoices,
    ) -> Result<()> {
        let lights = self.frame_lights(scene, frame, size, choices)?;
        let frame_raw = self.frame_uniform(frame, view_proj, size)?;
        let object_bytes = self.object_bytes(frame, view_proj, choices);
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

    /// The frame's lights in the shader's order, each casting one with its shadow views in
    /// the atlas (laid out into `choices`).
    fn frame_lights(
        &self,
        scene: &Scene,
        frame: &FrameState,
        size: (u32, u32),
        choices: &mut FrameChoices,
    ) -> Result<Vec<LightRaw>> {
        let eye = frame.camera.position;
        let mut lights: Vec<LightRaw> =
            in_shader_order(&frame.lights).map(|l| LightRaw::from_state(l, eye)).collect();
        if !self.shadows.active() {
            return Ok(lights);
        }
        shadows::check_casters(frame, &self.pipelines.key.features.shadows)?;
        let aspect = size.0 as f64 / size.1 as f64;
        let views = shadow_views(scene, frame, aspect);
        let (first, raws) = self.shadows.layout(frame, &views)?;
        for (raw, i) in lights.iter_mut().zip(shadows::shader_order_indices(frame)) {
            if let Some(settings) = frame.lights[i].shadow {
                (raw.shadow_view, raw.shadow_faces) = first[i];
                raw.shadow_constant = settings.constant_bias as f32;
                raw.shadow_slope = settings.slope() as f32;
            }
        }
        choices.shadow_resolutions = views
            .iter()
            .flat_map(|v| std::iter::repeat_n(v.settings.resolution, v.views.len()))
            .collect();
        choices.shadow_views = raws;
        Ok(lights)
    }

    /// The frame uniform, with the light tiles written when light culling is on.
    fn frame_uniform(
        &self,
        frame: &FrameState,
        view_proj: &DMat4,
        size: (u32, u32),
    ) -> Result<FrameRaw> {
        let counts = self.pipelines.key.light_counts;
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
        if self.pipelines.key.features.tiled {
            frame_raw.tiles_x = self.upload_tiles(frame, size, self.skips.light_cutoff)?;
        }
        Ok(frame_raw)
    }

    /// Every object's uniform, one per stride, with its exact proxy chosen (into
    /// `choices`).
    fn object_bytes(
        &self,
        frame: &FrameState,
        view_proj: &DMat4,
        choices: &mut FrameChoices,
    ) -> Vec<u8> {
        let stride = self.buffers.object_stride as usize;
        let mut bytes = vec![0u8; stride * frame.objects.len()];
        let front_possible = self.exact_front_possible();
        let eye = frame.camera.position;
        for (i, object) in frame.objects.iter().enumerate() {
            let quadric = self.meshes[object.mesh].source.quadric;
            let mut raw = ObjectRaw::from_object(&object.model, eye, quadric);
            let (runs, rect) = match quadric {
                None => (None, None),
                Some(q) => {
                    // Its index for the exact front pre-pass (exact in f32 to 2^24; the
                    // pre-pass is off for more objects).
                    raw.quadric[3] = i as f32;
                    let to_clip = to_clip(view_proj, object, eye);
                    let (runs, rect, quad) =
                        self.exact_proxy(object, q, &to_clip, &mut raw, front_possible);
                    choices.sphere_quads += usize::from(quad);
                    (Some(runs), rect)
                }
            };
            choices.proxy_runs.push(runs);
            choices.exact_rects.push(rect);
            bytes[i * stride..i * stride + size_of::<ObjectRaw>()]
                .copy_from_slice(bytemuck::bytes_of(&raw));
        }
        bytes
    }

    /// An exact object's proxy: its sphere's quad (whose corners go into `raw`), or its
    /// box's faces facing the eye; and, when the pre-pass is possible, its screen rectangle
    /// (the quad's where there is one, else the box's). The last is whether it is the quad.
    fn exact_proxy(
        &self,
        object: &ObjectState,
        quadric: Quadric,
        to_clip: &DMat4,
        raw: &mut ObjectRaw,
        front_possible: bool,
    ) -> (Vec<Range<u32>>, Option<[f64; 4]>, bool) {
        let source = &self.meshes[object.mesh].source;
        let quad = match quadric {
            Quadric::Sphere { radius } if self.quads_for_spheres() => {
                sphere_quad(source, to_clip, radius)
            }
            _ => None,
        };
        let rect = match &quad {
            _ if !front_possible => None,
            Some(corners) => quad_rect(corners, to_clip),
            None => screen_rect(source, to_clip),
        };
        match quad {
            Some(corners) => {
                raw.quad = corners.map(|c| c.as_vec3().extend(1.0).to_array());
                raw.quadric[2] = 1.0;
                (std::iter::once(0..6).collect(), rect, true)
            }
            None => (facing_runs(source, to_clip), rect, false),
        }
    }

    /// Whether exact spheres are drawn as their screen-space quad, or as their box: where
    /// the shader has the quad, unless `FOOTLIGHT_EXACT_PROXY=box` asks for the box.
    fn quads_for_spheres(&self) -> bool {
        self.pipelines.main.sphere_quads && !boxes_for_spheres()
    }

    /// Writes the per-tile light lists of the frame's point and spot lights; returns the
    /// number of tiles in a row.
    fn upload_tiles(
        &self,
        frame: &FrameState,
        size: (u32, u32),
        cutoff: Option<f64>,
    ) -> Result<u32> {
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
            return Err(Error::User(format!(
                "light culling: this frame's light lists take {} bytes, more than the {} bytes \
                 the device binds at {}x{}; give the lights shorter ranges, render smaller, or \
                 turn the cull off (--no-skip=lights, no --light-cutoff)",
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

    /// Writes the frame's light gizmos (when the scene shows them) to the gizmo buffer, in
    /// clip space; returns how many vertices.
    fn upload_gizmos(&mut self, frame: &FrameState, view_proj: &DMat4) -> u32 {
        if self.pipelines.gizmos.is_none() {
            return 0;
        }
        let eye = frame.camera.position;
        let raw: Vec<GizmoVertexRaw> = crate::render::gizmos::gizmo_lines(frame)
            .iter()
            .map(|v| GizmoVertexRaw {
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
    fn exact_front_pays(&self, choices: &FrameChoices) -> bool {
        if !self.exact_front_possible() {
            return false;
        }
        let lights = self.pipelines.key.light_counts.total() as f64;
        let rects: Vec<[f64; 4]> =
            choices.draws.iter().filter_map(|&i| choices.exact_rects[i]).collect();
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

    /// The frame's commands: the shadow passes, then its passes over the objects chosen
    /// (in their order) and the readback into buffer `slot`.
    fn record(
        &mut self,
        frame: &FrameState,
        choices: &FrameChoices,
        gizmo_vertices: u32,
        slot: usize,
    ) -> Result<wgpu::CommandEncoder> {
        let mut encoder = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame encoder"),
        });
        if self.shadows.active() {
            self.shadow_passes(&mut encoder, frame, choices);
        }
        let targets = self.targets.as_ref().ok_or_else(|| Error::Gpu("no render target".into()))?;
        let gizmos = match (&self.pipelines.gizmos, &self.gizmo_buffer) {
            (Some(pipelines), Some(buffer)) => {
                Some(Gizmos { pipelines, buffer, vertices: gizmo_vertices })
            }
            _ => None,
        };
        let draw = FrameDraw {
            frame,
            pipelines: &self.pipelines,
            buffers: &self.buffers,
            meshes: &self.meshes,
            draws: &choices.draws,
            proxy_runs: &choices.proxy_runs,
            exact_front: choices.exact_front,
        };
        draw.record(&mut encoder, targets, gizmos, slot);
        Ok(encoder)
    }

    /// The shadow maps of the frame, unless they already show it: every object that casts,
    /// culled by nothing (a caster outside the view still casts into it).
    fn shadow_passes(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &FrameState,
        choices: &FrameChoices,
    ) {
        let casters: Vec<usize> =
            (0..frame.objects.len()).filter(|&i| frame.objects[i].casts_shadows).collect();
        // What the maps show: the views, and each caster's mesh and camera-relative model.
        let mut key: Vec<u8> = bytemuck::cast_slice(&choices.shadow_views).to_vec();
        // Without the skip, a key that never matches: one more than the frame's index bytes.
        if !self.skips.shadow_maps {
            key.extend_from_slice(&self.shadow_frames.to_le_bytes());
            self.shadow_frames += 1;
        }
        let stride = self.buffers.object_stride as usize;
        for &i in &casters {
            let mesh = frame.objects[i].mesh;
            key.extend_from_slice(&(mesh as u64).to_le_bytes());
            key.extend_from_slice(&self.meshes[mesh].pose_version.to_le_bytes());
            key.extend_from_slice(&self.uploaded_objects[i * stride..(i + 1) * stride]);
        }
        let casters =
            Casters { frame, objects: &casters, meshes: &self.meshes, buffers: &self.buffers };
        self.shadows.record(
            &self.ctx.queue,
            encoder,
            &choices.shadow_views,
            &choices.shadow_resolutions,
            key,
            |pass, pipelines, view_proj| casters.draw(pass, pipelines, view_proj),
        );
    }
}

/// The clip-space transform of an object's proxy: the camera-relative view-projection
/// times its camera-relative model.
fn to_clip(view_proj: &DMat4, object: &ObjectState, eye: glam::DVec3) -> DMat4 {
    *view_proj * camera_relative(&object.model, eye)
}
