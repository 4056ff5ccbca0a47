//! What a scene uploads once: its meshes, textures, materials, and the buffers its frames
//! write (objects, lights, light tiles).

use std::sync::Arc;

use wgpu::util::DeviceExt;

use super::context::{size_error, GpuContext};
use super::culling::{bounding_sphere, TILE};
use super::gpu_types::{FrameRaw, LightRaw, MaterialRaw, ObjectRaw, VertexExtraRaw, VertexRaw};
use super::key::LightBinding;
use super::layouts::Layouts;
use crate::scene::{Filter, Filters, NodeKind, Scene, Texture, Wrap, Wraps};
use crate::scene::{Mesh, Part};
use crate::Result;

/// One mesh's buffers.
#[derive(Clone)]
pub struct GpuMesh {
    /// The mesh these buffers hold, so a rebuilt renderer can keep buffers whose mesh did
    /// not change.
    pub source: Arc<Mesh>,
    /// A sphere holding every vertex, in the mesh's own coordinates: (centre, radius).
    pub bounds: (glam::DVec3, f64),
    pub vertices: wgpu::Buffer,
    /// uv and colour, when the scene has a pipeline that reads them.
    pub extras: Option<wgpu::Buffer>,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    /// For a mesh that skins or morph targets pose each frame: the pose its vertex buffer
    /// holds (none yet: the base shape), and how many poses were written, so the shadow
    /// maps know when their casters moved.
    pub posed: Option<Arc<Mesh>>,
    pub pose_version: u64,
}

/// The indices a draw of `part` takes from a mesh of `index_count` indices.
pub fn part_range(part: Part, index_count: u32) -> std::ops::Range<u32> {
    match part {
        Part::Whole => 0..index_count,
        Part::Run { first, count } => 3 * first..3 * (first + count),
    }
}

/// The buffers of every mesh of `scene`, reusing those of `previous` whose mesh is the
/// same (and has the same vertex streams). The vertex buffers of posed meshes (skins,
/// morph targets) are the renderer's own, written each frame a pose changes.
pub fn upload_meshes(
    device: &wgpu::Device,
    scene: &Scene,
    needs_extras: bool,
    previous: &[GpuMesh],
) -> Vec<GpuMesh> {
    let kept = |mesh: &Arc<Mesh>| {
        previous.iter().find(|m| {
            (Arc::ptr_eq(&m.source, mesh) || m.source == *mesh)
                && m.extras.is_some() == needs_extras
                && m.posed.is_none()
        })
    };
    let posed: Vec<bool> =
        (0..scene.meshes.len()).map(|id| scene.deformed.iter().any(|d| d.mesh == id)).collect();
    let buffer = |label: String, contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&label),
            contents,
            usage,
        })
    };
    let vertex = wgpu::BufferUsages::VERTEX;
    scene
        .meshes
        .iter()
        .enumerate()
        .map(|(id, mesh)| {
            if let Some(kept) = kept(mesh).filter(|_| !posed[id]) {
                return kept.clone();
            }
            let vertex_usage = match posed[id] {
                true => vertex | wgpu::BufferUsages::COPY_DST,
                false => vertex,
            };
            let extras = needs_extras.then(|| {
                let extras = VertexExtraRaw::of_mesh(mesh);
                buffer(
                    format!("{} uv and colours", mesh.name),
                    bytemuck::cast_slice(&extras),
                    vertex,
                )
            });
            let vertices = VertexRaw::of_mesh(mesh);
            GpuMesh {
                source: mesh.clone(),
                bounds: bounding_sphere(mesh),
                vertices: buffer(
                    format!("{} vertices", mesh.name),
                    bytemuck::cast_slice(&vertices),
                    vertex_usage,
                ),
                extras,
                indices: buffer(
                    format!("{} indices", mesh.name),
                    bytemuck::cast_slice(&mesh.indices),
                    wgpu::BufferUsages::INDEX,
                ),
                index_count: mesh.indices.len() as u32,
                posed: posed[id].then(|| mesh.clone()),
                pose_version: 0,
            }
        })
        .collect()
}

/// One texture of the scene on the GPU: its mip levels as uploaded.
#[derive(Clone)]
pub struct GpuTexture {
    /// The texture these texels are, so a rebuilt renderer keeps an unchanged one.
    pub source: Arc<Texture>,
    pub view: wgpu::TextureView,
}

/// The scene's textures (each file once, shared by every material that uses it), reusing
/// those of `previous` whose texels are the same, and a 1x1 white texture that stands for
/// a map a material does not have (sampling it gives exactly 1).
pub fn upload_textures(
    ctx: &GpuContext,
    scene: &Scene,
    previous: &[GpuTexture],
) -> (Vec<GpuTexture>, wgpu::TextureView) {
    let white = Texture::from_linear("white".into(), 1, 1, vec![[1.0; 3]]);
    let textures = scene
        .textures
        .iter()
        .map(|texture| {
            let kept =
                previous.iter().find(|t| Arc::ptr_eq(&t.source, texture) || *t.source == **texture);
            kept.cloned().unwrap_or_else(|| GpuTexture {
                source: texture.clone(),
                view: upload_texture(ctx, texture),
            })
        })
        .collect();
    (textures, upload_texture(ctx, &white))
}

/// Every mip level of `texture` in an `Rgba16Float` texture: the f16 texels both renderers
/// sample (docs/shading-notes.md, "Textures"), filtered by the GPU in linear light.
fn upload_texture(ctx: &GpuContext, texture: &Texture) -> wgpu::TextureView {
    let base = &texture.levels[0];
    let gpu = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&texture.path.display().to_string()),
        size: wgpu::Extent3d { width: base.width, height: base.height, depth_or_array_layers: 1 },
        mip_level_count: texture.levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (mip, level) in texture.levels.iter().enumerate() {
        ctx.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &gpu,
                mip_level: mip as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&level.texels),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(level.width * 8),
                rows_per_image: Some(level.height),
            },
            wgpu::Extent3d { width: level.width, height: level.height, depth_or_array_layers: 1 },
        );
    }
    gpu.create_view(&Default::default())
}

/// The maps a material reads and how: what one material bind group holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct MapSet {
    diffuse: Option<usize>,
    specular: Option<usize>,
    emissive: Option<usize>,
    metal_rough: Option<usize>,
    /// How it is sampled: the wraps and filters.
    sampling: (Wraps, Filters),
}

/// What the frame bind group reads of the shadow maps: the views, the atlas, its
/// comparison sampler.
pub struct ShadowBindings<'a> {
    pub views: &'a wgpu::Buffer,
    pub maps: &'a wgpu::TextureView,
    pub sampler: &'a wgpu::Sampler,
}

/// The buffers and bind groups the frames of one scene write and read.
pub struct SceneBuffers {
    /// One per distinct set of maps (all untextured materials share the first).
    pub material_bind_groups: Vec<wgpu::BindGroup>,
    /// For each material, its bind group.
    pub material_group: Vec<usize>,
    /// Bytes between two materials (the device's uniform offset alignment).
    pub material_stride: u64,
    pub object_buffer: wgpu::Buffer,
    pub object_bind_group: wgpu::BindGroup,
    pub object_stride: u64,
    pub frame_buffer: wgpu::Buffer,
    pub light_buffer: wgpu::Buffer,
    /// The per-tile light lists (light culling); a placeholder without it.
    pub tile_buffer: wgpu::Buffer,
    pub frame_bind_group: wgpu::BindGroup,
}

impl SceneBuffers {
    /// Makes them for `scene`: materials written once, the rest sized for the scene's
    /// objects, lights and (with light culling, `tiled_lights` of them) tiles.
    pub fn new(
        ctx: &GpuContext,
        scene: &Scene,
        layouts: &Layouts,
        light_binding: LightBinding,
        tiled_lights: Option<usize>,
        textures: &(Vec<GpuTexture>, wgpu::TextureView),
        shadows: ShadowBindings<'_>,
    ) -> Result<Self> {
        let device = &ctx.device;
        let align = device.limits().min_uniform_buffer_offset_alignment as u64;
        let (material_bind_groups, material_group, material_stride) =
            materials(device, scene, layouts, align, textures);
        let (object_buffer, object_bind_group, object_stride) =
            objects(ctx, scene, layouts, align)?;
        let light_buffer = lights(ctx, scene, light_binding)?;
        let tile_buffer = tiles(ctx, scene, tiled_lights)?;
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: size_of::<FrameRaw>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame bind group"),
            layout: &layouts.frame,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: tile_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: shadows.views.as_entire_binding() },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(shadows.maps),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::Sampler(shadows.sampler),
                },
            ],
        });
        Ok(Self {
            material_bind_groups,
            material_group,
            material_stride,
            object_buffer,
            object_bind_group,
            object_stride,
            frame_buffer,
            light_buffer,
            tile_buffer,
            frame_bind_group,
        })
    }
}

/// Every material of the scene, one per `align`ed slot, read with a dynamic offset, and a
/// bind group for each distinct set of maps (with the sampler of its wraps and filters).
fn materials(
    device: &wgpu::Device,
    scene: &Scene,
    layouts: &Layouts,
    align: u64,
    (textures, white): &(Vec<GpuTexture>, wgpu::TextureView),
) -> (Vec<wgpu::BindGroup>, Vec<usize>, u64) {
    let stride = align_to(size_of::<MaterialRaw>() as u64, align);
    let mut bytes = vec![0u8; (stride as usize) * scene.materials.len().max(1)];
    for (i, m) in scene.materials.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size_of::<MaterialRaw>()]
            .copy_from_slice(bytemuck::bytes_of(&MaterialRaw::from_material(m)));
    }
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("materials"),
        contents: &bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let (sets, material_group) = map_sets(scene);
    let samplers = samplers(device, &sets);
    let view = |map: Option<usize>| map.map_or(white, |i| &textures[i].view);
    let groups = sets
        .iter()
        .map(|set| {
            let (_, sampler) =
                samplers.iter().find(|(w, _)| *w == set.sampling).expect("made above");
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("material bind group"),
                layout: &layouts.material,
                entries: &[
                    buffer_entry(0, &buffer, size_of::<MaterialRaw>()),
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(view(set.diffuse)),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::TextureView(view(set.specular)),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::Sampler(sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: wgpu::BindingResource::TextureView(view(set.emissive)),
                    },
                    wgpu::BindGroupEntry {
                        binding: 5,
                        resource: wgpu::BindingResource::TextureView(view(set.metal_rough)),
                    },
                ],
            })
        })
        .collect();
    (groups, material_group, stride)
}

/// The distinct sets of maps of the scene's materials (the first: none), and each
/// material's set.
fn map_sets(scene: &Scene) -> (Vec<MapSet>, Vec<usize>) {
    let untextured = MapSet {
        diffuse: None,
        specular: None,
        emissive: None,
        metal_rough: None,
        sampling: (Wraps::default(), Filters::default()),
    };
    let mut sets = vec![untextured];
    let material_group: Vec<usize> = scene
        .materials
        .iter()
        .map(|m| {
            let set = match m.is_textured() {
                true => MapSet {
                    diffuse: m.diffuse_map,
                    specular: m.specular_map,
                    emissive: m.emissive_map,
                    metal_rough: m.metal_rough.map(|mr| mr.map),
                    sampling: (m.wrap, m.filter),
                },
                false => untextured,
            };
            sets.iter().position(|s| *s == set).unwrap_or_else(|| {
                sets.push(set);
                sets.len() - 1
            })
        })
        .collect();
    (sets, material_group)
}

/// One sampler for each pair of wraps and filters the map sets use.
fn samplers(device: &wgpu::Device, sets: &[MapSet]) -> Vec<((Wraps, Filters), wgpu::Sampler)> {
    let mode = |wrap: Wrap| match wrap {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
    };
    let filter = |f: Filter| match f {
        Filter::Nearest => wgpu::FilterMode::Nearest,
        Filter::Linear => wgpu::FilterMode::Linear,
    };
    let sampler = |(wrap, filters): (Wraps, Filters)| {
        // No mipmapping: the nearest level with the level of detail clamped to 0.25, which
        // is level 0 and still minification (Vulkan's way to read level 0 alone with the
        // minification filter; a clamp to 0 would magnify everywhere).
        let (mipmap_filter, lod_max_clamp) = match filters.mipmap {
            None => (wgpu::MipmapFilterMode::Nearest, 0.25),
            Some(Filter::Nearest) => (wgpu::MipmapFilterMode::Nearest, 32.0),
            Some(Filter::Linear) => (wgpu::MipmapFilterMode::Linear, 32.0),
        };
        device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("texture sampler"),
            address_mode_u: mode(wrap.u),
            address_mode_v: mode(wrap.v),
            mag_filter: filter(filters.mag),
            min_filter: filter(filters.min),
            mipmap_filter,
            lod_max_clamp,
            ..Default::default()
        })
    };
    let mut samplers: Vec<((Wraps, Filters), wgpu::Sampler)> = Vec::new();
    for set in sets {
        if !samplers.iter().any(|(w, _)| *w == set.sampling) {
            samplers.push((set.sampling, sampler(set.sampling)));
        }
    }
    samplers
}

/// A slot per object, written each frame.
fn objects(
    ctx: &GpuContext,
    scene: &Scene,
    layouts: &Layouts,
    align: u64,
) -> Result<(wgpu::Buffer, wgpu::BindGroup, u64)> {
    let device = &ctx.device;
    let count = scene.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Object { .. })).count();
    let stride = align_to(size_of::<ObjectRaw>() as u64, align);
    let size = stride * count.max(1) as u64;
    let max = device.limits().max_buffer_size;
    if size > max {
        return Err(size_error(
            scene,
            format!("the scene has {count} objects, more than {} fits in one buffer", max / stride),
        ));
    }
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("objects"),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("objects bind group"),
        layout: &layouts.object,
        entries: &[buffer_entry(0, &buffer, size_of::<ObjectRaw>())],
    });
    Ok((buffer, group, stride))
}

/// The light array, as uniform or storage buffer.
fn lights(ctx: &GpuContext, scene: &Scene, binding: LightBinding) -> Result<wgpu::Buffer> {
    let count = scene.nodes.iter().filter(|n| matches!(n.kind, NodeKind::Light(_))).count();
    let size = (size_of::<LightRaw>() * count.max(1)) as u64;
    let max = ctx.device.limits().max_storage_buffer_binding_size;
    if size > max {
        return Err(size_error(
            scene,
            format!(
                "the scene has {count} lights; {} allows at most {}",
                ctx.describe(),
                max as usize / size_of::<LightRaw>()
            ),
        ));
    }
    Ok(ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("lights"),
        size,
        usage: binding.buffer_usage() | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    }))
}

/// The tile lists at their largest: every one of `tiled_lights` local lights in every tile
/// (a two-word placeholder without light culling), or as much as the device binds when that
/// is more: each light reaches a few tiles, so a frame's lists are far shorter, and a frame
/// whose lists do not fit is an error that says so (`GpuRenderer::upload_tiles`).
fn tiles(ctx: &GpuContext, scene: &Scene, tiled_lights: Option<usize>) -> Result<wgpu::Buffer> {
    let settings = &scene.settings;
    let tiles = (settings.width.div_ceil(TILE) * settings.height.div_ceil(TILE)) as u64;
    let words = tiled_lights.map_or(2, |n| tiles * (2 + n as u64));
    let bindable = ctx.device.limits().max_storage_buffer_binding_size / 4 * 4;
    let size = (words * 4).min(bindable);
    if tiled_lights.is_some() && size < tiles * 8 {
        return Err(size_error(
            scene,
            format!(
                "light culling: {tiles} tiles need more than the {bindable} bytes of light \
                 lists {} binds; render smaller, or turn the cull off (--no-skip=lights, no \
                 --light-cutoff)",
                ctx.describe()
            ),
        ));
    }
    Ok(ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("light tiles"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    }))
}

fn align_to(size: u64, alignment: u64) -> u64 {
    size.div_ceil(alignment) * alignment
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
