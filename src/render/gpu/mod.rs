//! The wgpu renderer: uploads a scene's meshes and materials once, then renders frames
//! offscreen into a float target and reads them back. Nothing is created per frame:
//! pipeline, buffers, bind groups and textures are made once and reused.

pub mod context;
pub mod gpu_types;
pub mod pipeline;
pub mod readback;

use std::sync::{mpsc, Arc};

use glam::DMat4;
use wgpu::util::DeviceExt;

pub use context::{BackendChoice, GpuContext};
use gpu_types::{FrameRaw, LightRaw, MaterialRaw, ObjectRaw, VertexExtraRaw, VertexRaw};
pub use pipeline::Precision;
use pipeline::{
    ColorTarget, Layouts, LightBinding, LightCounts, Pipelines, ShaderFeatures, DEPTH_FORMAT,
};

use crate::image::ImageF32;
use crate::scene::frame::{FrameState, LightType};
use crate::scene::mesh::Mesh;
use crate::scene::{NodeKind, Scene};
use crate::{Error, Result};

pub use crate::shader::ShaderSource;

#[derive(Clone)]
struct GpuMesh {
    /// The mesh these buffers hold, so a rebuilt renderer can keep buffers whose mesh did
    /// not change.
    source: Arc<Mesh>,
    /// A sphere holding every vertex, in the mesh's own coordinates: (centre, radius).
    bounds: (glam::DVec3, f64),
    vertices: wgpu::Buffer,
    /// uv and colour, when the scene has a pipeline that reads them.
    extras: Option<wgpu::Buffer>,
    indices: wgpu::Buffer,
    index_count: u32,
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
}

impl Default for Skips {
    fn default() -> Self {
        Self { specialize: true, cull: true, hidden: Hidden::FrontToBack, light_cutoff: None }
    }
}

impl Skips {
    /// No skip at all: the baseline each skip's gain is measured against.
    pub fn none() -> Self {
        Self { specialize: false, cull: false, hidden: Hidden::Unsorted, light_cutoff: None }
    }
}

/// Side of a light-culling tile, in pixels (the shader's TILE_SIZE).
const TILE: u32 = 16;

/// The distance beyond which `light` adds less than `cutoff` to any channel of a surface
/// whose material colours are at most 1: where `max(La + Ld + Ls) / (kc + kl d + kq d^2)`
/// falls to `cutoff`. Zero when it never reaches the cutoff; infinite without attenuation.
pub fn light_reach(light: &crate::scene::frame::LightState, cutoff: f64) -> f64 {
    let intensity = (light.ambient + light.diffuse + light.specular).max_element();
    let (kc, kl, kq) = (light.attenuation.x, light.attenuation.y, light.attenuation.z);
    let q = intensity / cutoff.max(f64::MIN_POSITIVE);
    if q <= kc {
        return 0.0;
    }
    if kq > 0.0 {
        (-kl + (kl * kl + 4.0 * kq * (q - kc)).sqrt()) / (2.0 * kq)
    } else if kl > 0.0 {
        (q - kc) / kl
    } else {
        f64::INFINITY
    }
}

/// The per-tile light lists of a frame, as the shader reads them: `[offset, count]` for
/// each tile (row by row), then the lists. `local` holds the point and spot lights with
/// their index in the light array, ascending. A light is in a tile's list when the screen
/// rectangle of the box around its reach sphere covers the tile (conservative).
pub fn tile_lists(
    local: &[(u32, &crate::scene::frame::LightState)],
    camera: &crate::scene::frame::CameraState,
    (width, height): (u32, u32),
    cutoff: f64,
) -> (u32, Vec<u32>) {
    let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); (tiles_x * tiles_y) as usize];
    let projection = camera.projection_reverse_z(width as f64 / height as f64);
    let to_view = camera.rotation.inverse();
    for &(index, light) in local {
        let reach = light_reach(light, cutoff);
        if reach <= 0.0 {
            continue;
        }
        let full = (0, tiles_x - 1, 0, tiles_y - 1);
        let rect = if reach.is_finite() {
            let centre = to_view * (light.position - camera.position);
            let corners: Vec<glam::DVec3> = (0..8)
                .map(|k| {
                    let sign = |bit: u32| if k & bit == 0 { -1.0 } else { 1.0 };
                    centre + glam::DVec3::new(sign(1), sign(2), sign(4)) * reach
                })
                .collect();
            if corners.iter().all(|c| c.z >= -camera.near) {
                continue; // Wholly behind the near plane.
            }
            if corners.iter().any(|c| c.z > -camera.near) {
                full
            } else {
                let (mut x0, mut x1, mut y0, mut y1) =
                    (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
                for c in &corners {
                    let clip = projection * c.extend(1.0);
                    let x = (clip.x / clip.w * 0.5 + 0.5) * width as f64;
                    let y = (0.5 - clip.y / clip.w * 0.5) * height as f64;
                    (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                }
                if x1 < 0.0 || y1 < 0.0 || x0 >= width as f64 || y0 >= height as f64 {
                    continue; // Off screen.
                }
                let tile = |v: f64, n: u32| ((v.max(0.0) / TILE as f64) as u32).min(n - 1);
                (tile(x0, tiles_x), tile(x1, tiles_x), tile(y0, tiles_y), tile(y1, tiles_y))
            }
        } else {
            full
        };
        for ty in rect.2..=rect.3 {
            for tx in rect.0..=rect.1 {
                lists[(ty * tiles_x + tx) as usize].push(index);
            }
        }
    }
    let mut flat = Vec::with_capacity(lists.len() * 2 + lists.iter().map(Vec::len).sum::<usize>());
    let mut offset = (lists.len() * 2) as u32;
    for list in &lists {
        flat.extend([offset, list.len() as u32]);
        offset += list.len() as u32;
    }
    for list in lists {
        flat.extend(list);
    }
    (tiles_x, flat)
}

/// Everything a pipeline is built from: equal keys give the same pipeline, so a rebuilt
/// renderer keeps it instead of compiling again.
#[derive(Clone, Debug, PartialEq)]
struct PipelineKey {
    shader: ShaderSource,
    /// A material's own shader, compiled with `shader` (docs/shaders.md).
    material_shader: Option<crate::scene::MaterialShader>,
    samples: u32,
    target: ColorTarget,
    light_counts: LightCounts,
    light_binding: LightBinding,
    features: ShaderFeatures,
    hidden: Hidden,
}

/// A frame submitted to the GPU whose pixels are still to be read back.
pub struct PendingFrame {
    slot: usize,
    width: u32,
    height: u32,
    submission: wgpu::SubmissionIndex,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

/// The render targets of one image size.
struct Targets {
    width: u32,
    height: u32,
    /// Multisampled colour, when `samples > 1`.
    msaa: Option<wgpu::TextureView>,
    /// Single-sampled colour: rendered into, or resolved into. Read back from.
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    /// Two, so one frame can be read back while the next renders into the other.
    readback: [wgpu::Buffer; 2],
    bytes_per_pixel: u32,
}

fn align_to(size: u64, alignment: u64) -> u64 {
    size.div_ceil(alignment) * alignment
}

pub struct GpuRenderer {
    ctx: GpuContext,
    layouts: Layouts,
    pipeline: Pipelines,
    pipeline_key: PipelineKey,
    /// One pipeline per custom material shader of the scene, in the scene's order.
    material_pipelines: Vec<(PipelineKey, Pipelines)>,
    /// For each material, the index of its own shader's pipeline.
    material_shader: Vec<Option<usize>>,
    /// The light gizmos' pipelines, when the scene shows its lights.
    gizmos: Option<Arc<pipeline::GizmoPipelines>>,
    /// Their vertices, made per frame (grown when a frame needs more).
    gizmo_buffer: Option<wgpu::Buffer>,
    skips: Skips,
    /// Whether this renderer compiled its pipeline (false: it kept its predecessor's).
    compiled: bool,
    /// How many objects the last frame drew (after culling).
    drawn: usize,
    /// The readback buffer the next frame goes to.
    next_slot: usize,
    meshes: Vec<GpuMesh>,
    material_bind_group: wgpu::BindGroup,
    material_stride: u64,
    object_buffer: wgpu::Buffer,
    object_bind_group: wgpu::BindGroup,
    object_stride: u64,
    frame_buffer: wgpu::Buffer,
    light_buffer: wgpu::Buffer,
    /// The per-tile light lists (light culling); a placeholder without it.
    tile_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    targets: Option<Targets>,
    /// What was last written to the object and light buffers, so unchanged data is not
    /// uploaded again.
    uploaded_objects: Vec<u8>,
    uploaded_lights: Vec<u8>,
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
        let precision = match self.pipeline_key.target {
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
        let device = &ctx.device;
        let limits = device.limits();
        let settings = &scene.settings;
        check_image_size(&ctx, scene)?;
        let samples = settings.samples;
        let precision = match precision {
            // The codes of the scene's encoding.
            Precision::Unorm8 { .. } => {
                Precision::Unorm8 { srgb: settings.encoding == crate::scene::Encoding::Srgb }
            }
            p => p,
        };
        let target = ColorTarget::choose(&ctx.adapter, samples, precision);
        if samples > 1 {
            let features = ctx.adapter.get_texture_format_features(target.format());
            let flags = features.flags;
            if !flags.sample_count_supported(samples)
                || !flags.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
            {
                return Err(size_error(
                    scene,
                    format!(
                        "settings: samples: {samples} (MSAA) is not supported by {}",
                        ctx.describe()
                    ),
                ));
            }
        }
        let light_counts = light_counts(scene);
        let light_count =
            (light_counts.directional + light_counts.point + light_counts.spot) as usize;
        let light_binding = LightBinding::choose(light_count, &limits, &shader.text);
        let local_lights = (light_counts.point + light_counts.spot) as usize;
        let tiled = skips.light_cutoff.is_some() && local_lights > 0;
        let features = ShaderFeatures {
            tiled,
            vertex_extras: scene.materials.iter().any(|m| m.vertex_colors),
            specialized: skips.specialize,
            has_specular: !skips.specialize
                || scene.materials.iter().any(|m| m.specular != glam::DVec3::ZERO),
            has_toon: !skips.specialize || scene.materials.iter().any(|m| m.toon().is_some()),
        };
        let pipeline_key = PipelineKey {
            shader: shader.clone(),
            material_shader: None,
            samples,
            target,
            light_counts,
            light_binding,
            features,
            hidden: skips.hidden,
        };
        let mut compiled = !previous.is_some_and(|p| p.pipeline_key == pipeline_key);
        let (layouts, pipeline) = match previous {
            Some(p) if p.pipeline_key == pipeline_key => (p.layouts.clone(), p.pipeline.clone()),
            _ => {
                let layouts = match previous {
                    Some(p) if p.pipeline_key.light_binding == light_binding => p.layouts.clone(),
                    _ => Layouts::new(device, light_binding),
                };
                let pipeline = pipeline::create_pipeline(device, &layouts, &pipeline_key)?;
                (layouts, pipeline)
            }
        };
        let same_layouts = previous.is_some_and(|p| p.pipeline_key.light_binding == light_binding);
        let mut material_pipelines = Vec::with_capacity(scene.shaders.len());
        for material_shader in &scene.shaders {
            let key = PipelineKey {
                material_shader: Some(material_shader.clone()),
                ..pipeline_key.clone()
            };
            let kept = previous
                .filter(|_| same_layouts)
                .and_then(|p| p.material_pipelines.iter().find(|(k, _)| *k == key));
            let pipelines = match kept {
                Some((_, pipelines)) => pipelines.clone(),
                None => {
                    compiled = true;
                    pipeline::create_pipeline(device, &layouts, &key)?
                }
            };
            material_pipelines.push((key, pipelines));
        }
        let material_shader = scene.materials.iter().map(|m| m.shader).collect();
        let gizmos = settings.show_lights.then(|| match previous {
            Some(p) if p.pipeline_key.samples == samples && p.pipeline_key.target == target => {
                p.gizmos.clone()
            }
            _ => None,
        });
        let gizmos = gizmos.map(|kept| {
            kept.unwrap_or_else(|| {
                Arc::new(pipeline::create_gizmo_pipelines(device, samples, target))
            })
        });

        let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let needs_extras = features.vertex_extras || !scene.shaders.is_empty();
        let kept = |mesh: &Arc<Mesh>| {
            let previous = previous?;
            previous.meshes.iter().find(|m| {
                (Arc::ptr_eq(&m.source, mesh) || m.source == *mesh)
                    && m.extras.is_some() == needs_extras
            })
        };
        let meshes = scene
            .meshes
            .iter()
            .map(|mesh| {
                if let Some(kept) = kept(mesh) {
                    return kept.clone();
                }
                let vertices = VertexRaw::of_mesh(mesh);
                let extras = needs_extras.then(|| {
                    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(&format!("{} uv and colours", mesh.name)),
                        contents: bytemuck::cast_slice(&VertexExtraRaw::of_mesh(mesh)),
                        usage: wgpu::BufferUsages::VERTEX,
                    })
                });
                GpuMesh {
                    source: mesh.clone(),
                    bounds: bounding_sphere(mesh),
                    vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(&format!("{} vertices", mesh.name)),
                        contents: bytemuck::cast_slice(&vertices),
                        usage: wgpu::BufferUsages::VERTEX,
                    }),
                    extras,
                    indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(&format!("{} indices", mesh.name)),
                        contents: bytemuck::cast_slice(&mesh.indices),
                        usage: wgpu::BufferUsages::INDEX,
                    }),
                    index_count: mesh.indices.len() as u32,
                }
            })
            .collect();

        let uniform_align = limits.min_uniform_buffer_offset_alignment as u64;
        let material_stride = align_to(size_of::<MaterialRaw>() as u64, uniform_align);
        let mut material_bytes =
            vec![0u8; (material_stride as usize) * scene.materials.len().max(1)];
        for (i, m) in scene.materials.iter().enumerate() {
            let raw = MaterialRaw::from_material(m);
            let at = i * material_stride as usize;
            material_bytes[at..at + size_of::<MaterialRaw>()]
                .copy_from_slice(bytemuck::bytes_of(&raw));
        }
        let material_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("materials"),
            contents: &material_bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let material_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("materials bind group"),
            layout: &layouts.material,
            entries: &[buffer_entry(0, &material_buffer, size_of::<MaterialRaw>())],
        });

        let object_count =
            scene.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Object { .. })).count();
        let object_stride = align_to(size_of::<ObjectRaw>() as u64, uniform_align);
        let object_size = object_stride * object_count.max(1) as u64;
        if object_size > limits.max_buffer_size {
            return Err(size_error(
                scene,
                format!(
                    "the scene has {object_count} objects, more than {} fits in one buffer",
                    limits.max_buffer_size / object_stride
                ),
            ));
        }
        let object_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("objects"),
            size: object_size,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let object_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("objects bind group"),
            layout: &layouts.object,
            entries: &[buffer_entry(0, &object_buffer, size_of::<ObjectRaw>())],
        });

        let light_count =
            scene.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Light(_))).count();
        let light_size = (size_of::<LightRaw>() * light_count.max(1)) as u64;
        if light_size > limits.max_storage_buffer_binding_size {
            return Err(size_error(
                scene,
                format!(
                    "the scene has {light_count} lights; {} allows at most {}",
                    ctx.describe(),
                    limits.max_storage_buffer_binding_size as usize / size_of::<LightRaw>()
                ),
            ));
        }
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: size_of::<FrameRaw>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let light_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lights"),
            size: light_size,
            usage: light_binding.buffer_usage() | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // The tile lists at their largest: every local light in every tile.
        let tiles = (settings.width.div_ceil(TILE) * settings.height.div_ceil(TILE)) as u64;
        let tile_words = if tiled { tiles * (2 + local_lights as u64) } else { 2 };
        let tile_size = tile_words * 4;
        if tile_size > limits.max_storage_buffer_binding_size {
            return Err(size_error(
                scene,
                format!(
                    "light culling: {local_lights} lights over {tiles} tiles need {tile_size} \
                     bytes of light lists, more than {} allows; use fewer lights or no \
                     --light-cutoff",
                    ctx.describe()
                ),
            ));
        }
        let tile_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("light tiles"),
            size: tile_size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame bind group"),
            layout: &layouts.frame,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: tile_buffer.as_entire_binding() },
            ],
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::Gpu(format!("uploading the scene failed: {e}")));
        }
        ctx.check_errors("uploading the scene")?;
        Ok(Self {
            ctx,
            layouts,
            pipeline,
            pipeline_key,
            material_pipelines,
            material_shader,
            gizmos,
            gizmo_buffer: None,
            skips,
            compiled,
            drawn: 0,
            next_slot: 0,
            meshes,
            material_bind_group,
            material_stride,
            object_buffer,
            object_bind_group,
            object_stride,
            frame_buffer,
            light_buffer,
            tile_buffer,
            frame_bind_group,
            targets: None,
            uploaded_objects: Vec::new(),
            uploaded_lights: Vec::new(),
        })
    }

    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// How many objects the last frame drew: those the frustum culling kept.
    pub fn drawn_objects(&self) -> usize {
        self.drawn
    }

    /// Whether building this renderer (or its last `set_shader`) compiled a pipeline,
    /// rather than keeping the one it had.
    pub fn compiled_pipeline(&self) -> bool {
        self.compiled
    }

    /// Rebuilds the pipeline from new shader text; on error the old pipeline stays.
    pub fn set_shader(&mut self, shader: &ShaderSource) -> Result<()> {
        let key = PipelineKey { shader: shader.clone(), ..self.pipeline_key.clone() };
        self.compiled = key != self.pipeline_key;
        if self.compiled {
            let device = &self.ctx.device;
            let main = pipeline::create_pipeline(device, &self.layouts, &key)?;
            // Every material shader is compiled with the main one.
            let mut materials = Vec::with_capacity(self.material_pipelines.len());
            for (old, _) in &self.material_pipelines {
                let key =
                    PipelineKey { material_shader: old.material_shader.clone(), ..key.clone() };
                let pipelines = pipeline::create_pipeline(device, &self.layouts, &key)?;
                materials.push((key, pipelines));
            }
            self.pipeline = main;
            self.pipeline_key = key;
            self.material_pipelines = materials;
        }
        Ok(())
    }

    /// Makes the render targets for `width` x `height`, unless they exist already.
    fn ensure_targets(&mut self, width: u32, height: u32) {
        if self.targets.as_ref().is_some_and(|t| t.width == width && t.height == height) {
            return;
        }
        let device = &self.ctx.device;
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let format = self.pipeline_key.target.format();
        let texture = |label, samples, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let color = texture("colour target", 1, format, attachment | wgpu::TextureUsages::COPY_SRC);
        let msaa = (self.pipeline_key.samples > 1)
            .then(|| texture("msaa colour target", self.pipeline_key.samples, format, attachment))
            .map(|t| t.create_view(&Default::default()));
        let depth = texture("depth target", self.pipeline_key.samples, DEPTH_FORMAT, attachment)
            .create_view(&Default::default());
        let bytes_per_pixel = self.pipeline_key.target.bytes_per_pixel();
        let readback = [0, 1].map(|_| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: readback::padded_bytes_per_row(width, bytes_per_pixel) as u64 * height as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        });
        let color_view = color.create_view(&Default::default());
        self.targets = Some(Targets {
            width,
            height,
            msaa,
            color,
            color_view,
            depth,
            readback,
            bytes_per_pixel,
        });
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
        let (width, height) = (scene.settings.width, scene.settings.height);
        self.ensure_targets(width, height);
        let slot = self.next_slot;
        let eye = frame.camera.position;
        let aspect = width as f64 / height as f64;
        // The view without its translation: positions are already camera-relative.
        let view = DMat4::from_quat(frame.camera.rotation.inverse());
        let view_proj = frame.camera.projection_reverse_z(aspect) * view;

        let mut lights: Vec<LightRaw> = Vec::with_capacity(frame.lights.len());
        let mut counts = [0u32; 3];
        for (slot, kind) in
            [LightType::Directional, LightType::Point, LightType::Spot].iter().enumerate()
        {
            for light in frame.lights.iter().filter(|l| l.kind == *kind) {
                lights.push(LightRaw::from_state(light, eye));
                counts[slot] += 1;
            }
        }
        let frame_raw = FrameRaw {
            view_proj: view_proj.as_mat4().to_cols_array_2d(),
            camera_position: [0.0; 3],
            directional_count: counts[0],
            scene_ambient: frame.ambient.as_vec3().to_array(),
            point_count: counts[1],
            spot_count: counts[2],
            time: frame.time as f32,
            tiles_x: 0,
            _pad: 0,
        };
        let mut frame_raw = frame_raw;
        if let (true, Some(cutoff)) = (self.pipeline_key.features.tiled, self.skips.light_cutoff) {
            let first_local = counts[0];
            let local: Vec<(u32, &crate::scene::frame::LightState)> =
                [LightType::Point, LightType::Spot]
                    .iter()
                    .flat_map(|kind| frame.lights.iter().filter(move |l| l.kind == *kind))
                    .enumerate()
                    .map(|(k, l)| (first_local + k as u32, l))
                    .collect();
            let (tiles_x, lists) = tile_lists(&local, &frame.camera, (width, height), cutoff);
            let bytes: &[u8] = bytemuck::cast_slice(&lists);
            if bytes.len() as u64 > self.tile_buffer.size() {
                return Err(Error::Gpu(format!(
                    "light culling: {} bytes of light lists do not fit the {}-byte buffer made \
                     for {}x{}",
                    bytes.len(),
                    self.tile_buffer.size(),
                    width,
                    height
                )));
            }
            self.ctx.queue.write_buffer(&self.tile_buffer, 0, bytes);
            frame_raw.tiles_x = tiles_x;
        }
        let gizmo_vertices = self.upload_gizmos(frame, &view_proj);
        let mut object_bytes = vec![0u8; self.object_stride as usize * frame.objects.len()];
        for (i, object) in frame.objects.iter().enumerate() {
            let raw = ObjectRaw::from_model(&object.model, eye);
            let at = i * self.object_stride as usize;
            object_bytes[at..at + size_of::<ObjectRaw>()].copy_from_slice(bytemuck::bytes_of(&raw));
        }
        let queue = &self.ctx.queue;
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&frame_raw));
        let light_bytes: &[u8] = bytemuck::cast_slice(&lights);
        if !light_bytes.is_empty() && light_bytes != self.uploaded_lights {
            queue.write_buffer(&self.light_buffer, 0, light_bytes);
            self.uploaded_lights = light_bytes.to_vec();
        }
        if !object_bytes.is_empty() && object_bytes != self.uploaded_objects {
            queue.write_buffer(&self.object_buffer, 0, &object_bytes);
            self.uploaded_objects = object_bytes;
        }

        let draws = self.draw_list(frame, &view_proj);
        self.drawn = draws.len();
        let background = frame.background;
        let targets = self.targets.as_ref().ok_or_else(|| Error::Gpu("no render target".into()))?;
        let device = &self.ctx.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame encoder"),
        });
        // `shading`: each object with its material's pipeline; else (the pre-pass) all with
        // `pipeline`, which only writes depth.
        let draw = |pass: &mut wgpu::RenderPass<'_>, pipeline: &wgpu::RenderPipeline, shading| {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.frame_bind_group, &[]);
            let mut current: Option<usize> = None;
            for &i in &draws {
                let object = &frame.objects[i];
                if shading {
                    let own = self.material_shader.get(object.material).copied().flatten();
                    if own != current {
                        pass.set_pipeline(match own {
                            Some(k) => &self.material_pipelines[k].1.shade,
                            None => pipeline,
                        });
                        current = own;
                    }
                }
                let mesh = &self.meshes[object.mesh];
                let material_offset = (object.material as u64 * self.material_stride) as u32;
                let object_offset = (i as u64 * self.object_stride) as u32;
                pass.set_bind_group(1, &self.material_bind_group, &[material_offset]);
                pass.set_bind_group(2, &self.object_bind_group, &[object_offset]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                if let Some(extras) = &mesh.extras {
                    pass.set_vertex_buffer(1, extras.slice(..));
                }
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
            }
        };
        if let Some(prepass) = &self.pipeline.prepass {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("depth pre-pass"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            draw(&mut pass, prepass, false);
        }
        {
            let (view, resolve_target) = match &targets.msaa {
                Some(msaa) => (msaa, Some(&targets.color_view)),
                None => (&targets.color_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("phong pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear_color(
                            self.pipeline_key.target,
                            background,
                        )),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: match self.pipeline.prepass {
                            Some(_) => wgpu::LoadOp::Load,
                            None => wgpu::LoadOp::Clear(0.0),
                        },
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            draw(&mut pass, &self.pipeline.shade, true);
            if let (Some(gizmos), Some(buffer)) = (&self.gizmos, &self.gizmo_buffer) {
                if gizmo_vertices > 0 {
                    pass.set_vertex_buffer(0, buffer.slice(..));
                    for pipeline in [&gizmos.hidden, &gizmos.visible] {
                        pass.set_pipeline(pipeline);
                        pass.draw(0..gizmo_vertices, 0..1);
                    }
                }
            }
        }
        let bytes_per_row = readback::padded_bytes_per_row(width, targets.bytes_per_pixel);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &targets.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &targets.readback[slot],
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        let submission = queue.submit(Some(encoder.finish()));

        let (sender, mapped) = mpsc::channel();
        targets.readback[slot].slice(..).map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        self.next_slot = 1 - slot;
        Ok(PendingFrame { slot, width, height, submission, mapped })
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
                decode_pixels_into(&line[..row], self.pipeline_key.target, &mut pixels);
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
        if self.gizmos.is_none() {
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

/// A sphere holding every vertex of `mesh`: the centre of its bounding box, and the
/// distance to the farthest vertex (slightly widened so f32 rounding cannot cut a vertex).
fn bounding_sphere(mesh: &Mesh) -> (glam::DVec3, f64) {
    let points = mesh.positions.iter().map(|p| glam::DVec3::from(p.map(f64::from)));
    let (lo, hi) = points.clone().fold(
        (glam::DVec3::splat(f64::INFINITY), glam::DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    );
    if !lo.is_finite() {
        return (glam::DVec3::ZERO, 0.0);
    }
    let centre = (lo + hi) * 0.5;
    let radius = points.map(|p| p.distance(centre)).fold(0.0, f64::max);
    (centre, radius * (1.0 + 1e-6) + 1e-9)
}

/// The six planes of a frustum, from its view-projection matrix (Gribb and Hartmann), for
/// reverse-Z clip space: inside means `-w <= x, y <= w` and `0 <= z <= w`. Each plane is
/// `(n, d)` with `n . p + d >= 0` inside, `n` of unit length.
fn frustum_planes(view_proj: &DMat4) -> [glam::DVec4; 6] {
    let m = view_proj.transpose();
    let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
    [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| {
        let length = p.truncate().length();
        if length > 0.0 {
            p / length
        } else {
            p
        }
    })
}

/// Whether a sphere reaches into the frustum (conservative: a sphere near a corner can be
/// kept although it is outside, never the other way round).
fn sphere_in_frustum(planes: &[glam::DVec4; 6], centre: glam::DVec3, radius: f64) -> bool {
    planes.iter().all(|p| p.truncate().dot(centre) + p.w >= -radius)
}

/// The clear value of the colour target: the background, or its f32 bits for the integer
/// target (integer clear values are taken as integers; f64 holds every u32 exactly).
fn clear_color(target: ColorTarget, background: glam::DVec3) -> wgpu::Color {
    let c = background.as_vec3();
    match target {
        ColorTarget::Float32Bits => {
            let bits = |v: f32| v.to_bits() as f64;
            wgpu::Color { r: bits(c.x), g: bits(c.y), b: bits(c.z), a: bits(1.0) }
        }
        _ => wgpu::Color { r: c.x as f64, g: c.y as f64, b: c.z as f64, a: 1.0 },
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

fn buffer_entry(binding: u32, buffer: &wgpu::Buffer, size: usize) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer,
            offset: 0,
            size: wgpu::BufferSize::new(size as u64),
        }),
    }
}

/// The scene's lights by type; fixed for a scene (lights are made by the script).
fn light_counts(scene: &Scene) -> LightCounts {
    let mut counts = LightCounts::default();
    for node in &scene.nodes {
        if let NodeKind::Light(light) = &node.kind {
            match light.kind {
                crate::scene::LightKind::Directional => counts.directional += 1,
                crate::scene::LightKind::Point { .. } => counts.point += 1,
                crate::scene::LightKind::Spot { .. } => counts.spot += 1,
            }
        }
    }
    counts
}

/// An error about the scene's size, at the `settings` call when there is one.
fn size_error(scene: &Scene, message: String) -> Error {
    match &scene.settings.loc {
        Some(loc) => Error::located(loc.clone(), message),
        None => Error::Other(format!("{}: {message}", scene.script.display())),
    }
}

fn check_image_size(ctx: &GpuContext, scene: &Scene) -> Result<()> {
    let limits = ctx.device.limits();
    let s = &scene.settings;
    let max = limits.max_texture_dimension_2d;
    if s.width > max || s.height > max {
        return Err(size_error(
            scene,
            format!(
                "settings: {}x{} is larger than {} allows ({max} pixels a side); use a smaller \
                 width and height",
                s.width,
                s.height,
                ctx.describe()
            ),
        ));
    }
    let bytes_per_pixel = if s.samples > 1 { 8 } else { 16 };
    let readback =
        readback::padded_bytes_per_row(s.width, bytes_per_pixel) as u64 * s.height as u64;
    if readback > limits.max_buffer_size {
        return Err(size_error(
            scene,
            format!(
                "settings: a {}x{} frame needs a {readback}-byte readback buffer, more than {} \
                 allows ({} bytes)",
                s.width,
                s.height,
                ctx.describe(),
                limits.max_buffer_size
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// At the origin, looking down -Z, 90 degrees vertically.
    fn camera_at_origin() -> crate::scene::frame::CameraState {
        crate::scene::frame::CameraState {
            position: DVec3::ZERO,
            rotation: glam::DQuat::IDENTITY,
            fov_y: std::f64::consts::FRAC_PI_2,
            near: 0.1,
            far: 100.0,
        }
    }

    fn camera_at_origin_looking_down_z() -> DMat4 {
        // Reverse-Z perspective, square.
        camera_at_origin().projection_reverse_z(1.0)
    }

    #[test]
    fn frustum_culling_keeps_what_reaches_into_the_view_and_only_that() {
        let planes = frustum_planes(&camera_at_origin_looking_down_z());
        let inside = |c: DVec3, r: f64| sphere_in_frustum(&planes, c, r);
        assert!(inside(DVec3::new(0.0, 0.0, -5.0), 0.5), "straight ahead");
        assert!(!inside(DVec3::new(0.0, 0.0, 5.0), 0.5), "behind the camera");
        assert!(!inside(DVec3::new(0.0, 0.0, -200.0), 0.5), "beyond the far plane");
        // The side planes are at 45 degrees: x = -z at the edge.
        assert!(!inside(DVec3::new(7.0, 0.0, -5.0), 1.0), "beside the view");
        assert!(inside(DVec3::new(5.5, 0.0, -5.0), 1.0), "straddling the edge");
        assert!(inside(DVec3::new(0.0, 0.0, 0.5), 1.0), "around the camera");
    }

    fn point_light_at(position: DVec3) -> crate::scene::frame::LightState {
        crate::scene::frame::LightState {
            node: 0,
            kind: LightType::Point,
            position,
            direction: DVec3::NEG_Y,
            ambient: DVec3::ZERO,
            diffuse: DVec3::splat(0.8),
            specular: DVec3::splat(0.2),
            attenuation: DVec3::new(1.0, 0.0, 4.0),
            inner: 90.0,
            outer: 90.0,
        }
    }

    #[test]
    fn a_light_reaches_as_far_as_it_adds_the_cutoff() {
        let light = point_light_at(DVec3::ZERO);
        let reach = light_reach(&light, 0.01);
        // 1.0 / (1 + 4 d^2) = 0.01 at the reach.
        assert!((1.0 / (1.0 + 4.0 * reach * reach) - 0.01).abs() < 1e-12, "{reach}");
        assert_eq!(light_reach(&light, 2.0), 0.0, "never as bright as the cutoff");
        let no_fade = crate::scene::frame::LightState {
            attenuation: DVec3::new(1.0, 0.0, 0.0),
            ..light.clone()
        };
        assert_eq!(light_reach(&no_fade, 0.01), f64::INFINITY);
    }

    #[test]
    fn tile_lists_hold_a_light_only_where_its_reach_falls_on_screen() {
        let camera = camera_at_origin();
        let ahead = point_light_at(DVec3::new(0.0, 0.0, -30.0));
        let behind = point_light_at(DVec3::new(0.0, 0.0, 10.0));
        let (tiles_x, lists) = tile_lists(&[(3, &ahead), (4, &behind)], &camera, (64, 64), 0.01);
        assert_eq!(tiles_x, 4);
        let count = |tx: u32, ty: u32| lists[2 * (ty * 4 + tx) as usize + 1];
        let entries = |tx: u32, ty: u32| {
            let at = 2 * (ty * 4 + tx) as usize;
            let (offset, n) = (lists[at] as usize, lists[at + 1] as usize);
            lists[offset..offset + n].to_vec()
        };
        // Reach about 5 at distance 30 with a 90-degree view: the middle tiles only.
        assert_eq!(entries(1, 1), vec![3]);
        assert_eq!(entries(2, 2), vec![3]);
        assert_eq!(count(0, 0), 0);
        assert_eq!(count(3, 3), 0);
        assert!(!lists[32..].contains(&4), "the light behind the camera is in no list");
    }

    #[test]
    fn eight_bit_targets_decode_to_values_that_encode_to_the_same_codes() {
        for (srgb, encoding) in
            [(true, crate::scene::Encoding::Srgb), (false, crate::scene::Encoding::Linear)]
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

    #[test]
    fn the_bounding_sphere_holds_every_vertex() {
        let mut mesh = Mesh::sphere(0.7, 12, 6);
        for p in &mut mesh.positions {
            p[0] += 3.0;
        }
        let (centre, radius) = bounding_sphere(&mesh);
        assert!((centre - DVec3::new(3.0, 0.0, 0.0)).length() < 1e-6);
        assert!((0.7..0.71).contains(&radius), "{radius}");
        for p in &mesh.positions {
            assert!(DVec3::from(p.map(f64::from)).distance(centre) <= radius);
        }
        assert_eq!(bounding_sphere(&Mesh::default()), (DVec3::ZERO, 0.0));
    }
}
