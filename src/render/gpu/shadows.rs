//! Shadow maps on the GPU (docs/shading-notes.md, "Shadows"): one depth atlas of layers,
//! one layer per view of each shadow-casting light (six for a point light's cube), sized
//! for the scene's lights when the renderer is built, rendered from the depth-only shadow
//! pipeline, and rendered again only when what they show changed.

use glam::DMat4;

use super::culling::facing_runs;
use super::formats::DEPTH_FORMAT;
use super::gpu_types::{camera_relative, ShadowPassRaw, ShadowViewRaw, LIGHT_ORDER};
use super::key::{is_cylinder, ExactKinds, ShadowMasks};
use super::passes::depth_only_pass;
use super::pipeline::{create_shadow_pipeline, ShadowPipelines};
use super::resources::{part_range, GpuMesh, SceneBuffers, ShadowBindings};
use crate::render::shadow_views::{LightShadow, MAX_SPOT_CONE};
use crate::scene::FrameState;
use crate::scene::LightType;
use crate::scene::{LightParams, NodeKind, Scene};
use crate::{Error, Result};

/// Bytes between two views' matrices in the pass uniform (the dynamic-offset alignment).
const PASS_STRIDE: u64 = 256;
/// One view's bytes in the pass uniform.
const PASS_SIZE: usize = std::mem::size_of::<ShadowPassRaw>();

/// Each light's first view and view count, and the views as the shader reads them.
pub type AtlasLayout = (Vec<(u32, u32)>, Vec<ShadowViewRaw>);

pub struct ShadowMaps {
    /// Texels along each side of every layer: the largest resolution asked for.
    pub side: u32,
    pub array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
    pub views_buffer: wgpu::Buffer,
    pass_buffer: wgpu::Buffer,
    pass_group: wgpu::BindGroup,
    /// The depth-only pipelines; none when no light casts.
    pipeline: Option<ShadowPipelines>,
    /// Bilinear depth comparisons (the hard filter reads at texel centres).
    pub sampler: wgpu::Sampler,
    /// What the maps hold now (the views and the casters' transforms), so unchanged maps
    /// are not rendered again.
    drawn: Vec<u8>,
}

/// The layers `scene`'s shadow-casting lights can need: one for a directional light or a
/// spot whose cone stays within [`MAX_SPOT_CONE`], six for the others.
fn layers_needed(scene: &Scene) -> (u32, u32) {
    let mut layers = 0;
    let mut side = 1;
    for node in &scene.nodes {
        let NodeKind::Light(light) = &node.kind else { continue };
        if !light.cast_shadows {
            continue;
        }
        side = side.max(light.shadow.resolution);
        layers += match &light.kind {
            LightParams::Directional => 1,
            LightParams::Spot { outer, .. }
                if !outer.is_animated() && outer.base <= MAX_SPOT_CONE =>
            {
                1
            }
            _ => 6,
        };
    }
    (layers, side)
}

impl ShadowMaps {
    /// The maps of `scene`'s shadowing lights, and pipelines for meshes and for the
    /// `exact` quadric kinds it has.
    pub fn new(
        device: &wgpu::Device,
        scene: &Scene,
        object_layout: &wgpu::BindGroupLayout,
        exact: ExactKinds,
    ) -> Result<Self> {
        let (needed, side) = layers_needed(scene);
        // wgpu's GL backend picks a texture's kind from its size: one layer makes a plain
        // 2D texture, a multiple of six square layers a cube map, and either reads as
        // nothing through the array view the shader samples. So at least two layers, and
        // never a multiple of six.
        let layers = needed.max(2);
        let layers = if layers % 6 == 0 { layers + 1 } else { layers };
        let limits = device.limits();
        if side > limits.max_texture_dimension_2d || layers > limits.max_texture_array_layers {
            return Err(Error::User(format!(
                "the scene's shadow maps need {layers} layers of {side}x{side}; this adapter \
                 allows {} layers of at most {}: lower shadow_resolution or cast from fewer \
                 lights",
                limits.max_texture_array_layers, limits.max_texture_dimension_2d
            )));
        }
        let (array_view, layer_views) = atlas(device, side, layers, needed);
        let views_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow views"),
            size: (size_of::<ShadowViewRaw>() as u64) * layers as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let (pass_layout, pass_buffer, pass_group) = pass_uniform(device, layers);
        let pipeline = (needed > 0)
            .then(|| create_shadow_pipeline(device, &pass_layout, object_layout, exact));
        Ok(Self {
            side,
            array_view,
            layer_views,
            views_buffer,
            pass_buffer,
            pass_group,
            pipeline,
            sampler: comparison_sampler(device),
            drawn: Vec::new(),
        })
    }

    /// What the frame bind group reads of the maps.
    pub fn bindings(&self) -> ShadowBindings<'_> {
        ShadowBindings { views: &self.views_buffer, maps: &self.array_view, sampler: &self.sampler }
    }

    pub fn active(&self) -> bool {
        self.pipeline.is_some()
    }

    /// Lays out `shadows` (the frame's, from [`crate::render::shadow_views::shadow_views`]) in the
    /// atlas: each light's first view and view count (indexed like `frame.lights`), and the
    /// views as the shader reads them, camera-relative.
    pub fn layout(&self, frame: &FrameState, shadows: &[LightShadow]) -> Result<AtlasLayout> {
        let eye = DMat4::from_translation(frame.camera.position);
        let mut first = vec![(0, 0); frame.lights.len()];
        let mut raws = Vec::new();
        for shadow in shadows {
            first[shadow.light] = (raws.len() as u32, shadow.views.len() as u32);
            let scale = (shadow.settings.resolution as f64 / self.side as f64) as f32;
            for view in &shadow.views {
                raws.push(ShadowViewRaw {
                    view_proj: (view.view_proj * eye).as_mat4().to_cols_array_2d(),
                    texel: view.texel as f32,
                    perspective: if view.perspective { 1.0 } else { 0.0 },
                    scale,
                    layer: raws.len() as u32,
                });
            }
        }
        if raws.len() > self.layer_views.len() {
            return Err(Error::User(format!(
                "this frame's shadow-casting lights need {} shadow-map layers, and the scene \
                 made {} when it was built (a light set to cast shadows, or a spot cone \
                 widened past {MAX_SPOT_CONE} degrees, inside update()); set cast_shadows \
                 when the script runs",
                raws.len(),
                self.layer_views.len()
            )));
        }
        Ok((first, raws))
    }

    /// Writes the views and records the shadow passes of a frame, unless the maps already
    /// show exactly this (`key`: the views and the casters' transforms). `draw` records
    /// the casters into each view's pass, given the view's camera-relative view-projection.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        raws: &[ShadowViewRaw],
        resolutions: &[u32],
        key: Vec<u8>,
        mut draw: impl FnMut(&mut wgpu::RenderPass<'_>, &ShadowPipelines, &DMat4),
    ) {
        let Some(pipeline) = &self.pipeline else { return };
        if raws.is_empty() || key == self.drawn {
            return;
        }
        queue.write_buffer(&self.views_buffer, 0, bytemuck::cast_slice(raws));
        let mut pass_bytes = vec![0u8; PASS_STRIDE as usize * raws.len()];
        for (i, raw) in raws.iter().enumerate() {
            let inverse = glam::Mat4::from_cols_array_2d(&raw.view_proj).as_dmat4().inverse();
            let pass = ShadowPassRaw {
                view_proj: raw.view_proj,
                eye: view_eye(&inverse, raw.perspective > 0.5),
                inverse_view_proj: inverse.as_mat4().to_cols_array_2d(),
                resolution: resolutions[i] as f32,
                _pad: [0.0; 3],
            };
            let at = i * PASS_STRIDE as usize;
            pass_bytes[at..at + PASS_SIZE].copy_from_slice(bytemuck::bytes_of(&pass));
        }
        queue.write_buffer(&self.pass_buffer, 0, &pass_bytes);
        for (i, resolution) in resolutions.iter().enumerate() {
            let mut pass = depth_only_pass(encoder, &self.layer_views[i], "shadow pass");
            let r = *resolution as f32;
            pass.set_viewport(0.0, 0.0, r, r, 0.0, 1.0);
            pass.set_pipeline(&pipeline.mesh);
            pass.set_bind_group(0, &self.pass_group, &[(i as u64 * PASS_STRIDE) as u32]);
            draw(
                &mut pass,
                pipeline,
                &glam::Mat4::from_cols_array_2d(&raws[i].view_proj).as_dmat4(),
            );
        }
        self.drawn = key;
    }
}

/// The atlas of `layers` layers of `side` x `side` texels: its view as an array (what the
/// shading reads) and a view of each of the first `needed` layers (what a pass draws).
fn atlas(
    device: &wgpu::Device,
    side: u32,
    layers: u32,
    needed: u32,
) -> (wgpu::TextureView, Vec<wgpu::TextureView>) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shadow maps"),
        size: wgpu::Extent3d { width: side, height: side, depth_or_array_layers: layers },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let array_view = texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    let layer_views = (0..needed)
        .map(|layer| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            })
        })
        .collect();
    (array_view, layer_views)
}

/// The shadow passes' uniform, one view's matrices every [`PASS_STRIDE`] bytes read with a
/// dynamic offset: its layout, buffer and bind group.
fn pass_uniform(
    device: &wgpu::Device,
    layers: u32,
) -> (wgpu::BindGroupLayout, wgpu::Buffer, wgpu::BindGroup) {
    let pass_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("shadow pass layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            // The fragment stage of exact quadrics reads the view's eye.
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(PASS_SIZE as u64),
            },
            count: None,
        }],
    });
    let pass_buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("shadow pass views"),
        size: PASS_STRIDE * layers as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let pass_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shadow pass bind group"),
        layout: &pass_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &pass_buffer,
                offset: 0,
                size: wgpu::BufferSize::new(PASS_SIZE as u64),
            }),
        }],
    });
    (pass_layout, pass_buffer, pass_group)
}

/// Bilinear depth comparisons (the hard filter reads at texel centres): lit where the
/// receiver is at least as near the light as the map's depth (reverse depth: nearer is
/// larger).
fn comparison_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("shadow sampler"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        compare: Some(wgpu::CompareFunction::GreaterEqual),
        ..Default::default()
    })
}

/// The objects of a frame that cast shadows, and what they are drawn with.
pub struct Casters<'a> {
    pub frame: &'a FrameState,
    /// Their indices in `frame.objects`: every object that casts, culled by nothing (a
    /// caster outside the view still casts into it).
    pub objects: &'a [usize],
    pub meshes: &'a [GpuMesh],
    pub buffers: &'a SceneBuffers,
}

impl Casters<'_> {
    /// Draws every caster into a shadow view's pass (whose pipeline is the meshes'), given
    /// the view's camera-relative view-projection.
    pub fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipelines: &ShadowPipelines,
        view_proj: &DMat4,
    ) {
        let mut current = None;
        let eye = self.frame.camera.position;
        for &i in self.objects {
            let object = &self.frame.objects[i];
            let mesh = &self.meshes[object.mesh];
            let kind = mesh.source.quadric.map(is_cylinder);
            if kind != current {
                pass.set_pipeline(match kind.and_then(|c| pipelines.exact.get(c)) {
                    Some(exact) => exact,
                    None => &pipelines.mesh,
                });
                current = kind;
            }
            let offset = (i as u64 * self.buffers.object_stride) as u32;
            pass.set_bind_group(1, &self.buffers.object_bind_group, &[offset]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            // An exact caster's proxy: the triangles facing the light.
            if mesh.source.quadric.is_some() {
                let to_clip = *view_proj * camera_relative(&object.model, eye);
                for run in facing_runs(&mesh.source, &to_clip) {
                    pass.draw_indexed(run, 0, 0..1);
                }
            } else {
                pass.draw_indexed(part_range(object.part, mesh.index_count), 0, 0..1);
            }
        }
    }
}

/// Where a view looks from, camera-relative, for the rays of exact quadrics: its centre of
/// projection (w = 1), or for an orthographic view the unit direction its depth falls
/// along, away from the light (w = 0). Taken from the inverse of the matrix the GPU uses:
/// the point that projects to clip (0, 0, 1, 0).
fn view_eye(inverse: &DMat4, perspective: bool) -> [f32; 4] {
    let q = *inverse * glam::DVec4::Z;
    if perspective && q.w != 0.0 {
        (q.truncate() / q.w).extend(1.0).as_vec4().to_array()
    } else {
        (-q.truncate().normalize_or_zero()).extend(0.0).as_vec4().to_array()
    }
}

/// The light array's order ([`LIGHT_ORDER`]) as indices into `frame.lights`.
pub fn shader_order_indices(frame: &FrameState) -> Vec<usize> {
    LIGHT_ORDER
        .iter()
        .flat_map(|kind| (0..frame.lights.len()).filter(move |&i| frame.lights[i].kind == *kind))
        .collect()
}

/// Whether the frame's shadow-casting lights are the ones the pipeline was built for.
pub fn check_casters(frame: &FrameState, masks: &ShadowMasks) -> Result<()> {
    let mut seen = [0u32; 3];
    for light in &frame.lights {
        let t = LIGHT_ORDER.iter().position(|&k| k == light.kind).unwrap_or(0);
        let k = seen[t];
        seen[t] += 1;
        let built = k < 32 && masks.shadowed[t] & (1 << k) != 0;
        if built != light.shadow.is_some() {
            let name = match light.kind {
                LightType::Directional => "directional_light",
                LightType::Point => "point_light",
                LightType::Spot => "spot_light",
            };
            return Err(Error::User(format!(
                "{name} number {} of its type changes cast_shadows inside update(); a light \
                 casts shadows in every frame or in none: set cast_shadows when the script runs",
                k + 1
            )));
        }
    }
    Ok(())
}
