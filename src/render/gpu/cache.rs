//! The pipelines a scene draws with, keyed by everything they are built from: a rebuilt
//! renderer (watch) keeps each pipeline whose key did not change instead of compiling it
//! again.

use std::sync::Arc;

use super::pipeline::{
    self, ColorTarget, GizmoPipelines, Layouts, LightBinding, LightCounts, Pipelines, Precision,
    ShaderFeatures, ShadowMasks,
};
use super::resources::size_error;
use super::{GpuContext, Hidden, Skips};
use crate::scene::frame::LightType;
use crate::scene::{MaterialShader, NodeKind, Scene};
use crate::shader::ShaderSource;
use crate::Result;

/// Everything a pipeline is built from: equal keys give the same pipeline.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct PipelineKey {
    pub shader: ShaderSource,
    /// A material's own shader, compiled with `shader` (docs/shaders.md).
    pub material_shader: Option<MaterialShader>,
    pub samples: u32,
    pub target: ColorTarget,
    pub light_counts: LightCounts,
    pub light_binding: LightBinding,
    pub features: ShaderFeatures,
    pub hidden: Hidden,
}

impl PipelineKey {
    /// The main pipeline's key for `scene`: its target (checked for MSAA support), its
    /// light counts and binding, and the features it is specialized for.
    pub fn for_scene(
        ctx: &GpuContext,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
        precision: Precision,
    ) -> Result<Self> {
        let settings = &scene.settings;
        let samples = settings.samples;
        let precision = match precision {
            // The codes of the scene's encoding.
            Precision::Unorm8 { .. } => {
                Precision::Unorm8 { srgb: settings.encoding == crate::image::Encoding::Srgb }
            }
            p => p,
        };
        let target = ColorTarget::choose(&ctx.adapter, samples, precision);
        if samples > 1 {
            let flags = ctx.adapter.get_texture_format_features(target.format()).flags;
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
        let light_binding =
            LightBinding::choose(light_counts.total(), &ctx.device.limits(), &shader.text);
        let materials = &scene.materials;
        let features = ShaderFeatures {
            tiled: skips.light_cutoff.is_some() && light_counts.local() > 0,
            vertex_extras: materials.iter().any(|m| m.vertex_colors || m.is_textured()),
            vertex_colors: materials.iter().any(|m| m.vertex_colors),
            diffuse_maps: materials.iter().any(|m| m.diffuse_map.is_some()),
            specular_maps: materials.iter().any(|m| m.specular_map.is_some()),
            specialized: skips.specialize,
            has_specular: !skips.specialize
                || materials.iter().any(|m| m.specular != glam::DVec3::ZERO),
            has_toon: !skips.specialize || materials.iter().any(|m| m.toon().is_some()),
            shadows: shadow_masks(scene)?,
            exact: pipeline::ExactKinds::of(scene.meshes.iter().filter_map(|m| m.quadric)),
            // Indices exact in f32.
            exact_front: skips.exact_front && samples == 1 && scene.nodes.len() < 1 << 24,
        };
        Ok(Self {
            shader: shader.clone(),
            material_shader: None,
            samples,
            target,
            light_counts,
            light_binding,
            features,
            hidden: skips.hidden,
        })
    }

    /// The key of a material's own shader's pipeline: this one, with that shader spliced in.
    fn with_material(&self, material: &MaterialShader) -> Self {
        Self { material_shader: Some(material.clone()), ..self.clone() }
    }
}

/// The scene's lights by type; fixed for a scene (lights are made by the script).
fn light_counts(scene: &Scene) -> LightCounts {
    let mut counts = LightCounts::default();
    for node in &scene.nodes {
        if let NodeKind::Light(light) = &node.kind {
            match light.kind.light_type() {
                LightType::Directional => counts.directional += 1,
                LightType::Point => counts.point += 1,
                LightType::Spot => counts.spot += 1,
            }
        }
    }
    counts
}

/// Which of the scene's lights cast shadows (a light's index among those of its type, in
/// the scene's order, which is the light array's).
fn shadow_masks(scene: &Scene) -> Result<ShadowMasks> {
    let mut masks = ShadowMasks::default();
    let mut seen = [0u32; 3];
    for node in &scene.nodes {
        let NodeKind::Light(light) = &node.kind else { continue };
        let t = super::gpu_types::LIGHT_ORDER
            .iter()
            .position(|&k| k == light.kind.light_type())
            .unwrap_or(0);
        let k = seen[t];
        seen[t] += 1;
        if !light.cast_shadows {
            continue;
        }
        if k >= 32 {
            return Err(crate::Error::located(
                node.loc.clone(),
                format!(
                    "{}: only the first 32 lights of each type can cast shadows; this is \
                     number {}",
                    light.type_name(),
                    k + 1
                ),
            ));
        }
        masks.shadowed[t] |= 1 << k;
        if light.shadow.filter == crate::scene::ShadowFilter::Pcf {
            masks.soft[t] |= 1 << k;
        }
    }
    Ok(masks)
}

/// The pipelines of one scene: the main one, one per material shader, the light gizmos'.
#[derive(Clone)]
pub(super) struct PipelineSet {
    pub layouts: Layouts,
    pub main: Pipelines,
    pub key: PipelineKey,
    /// One per custom material shader of the scene, in the scene's order.
    pub materials: Vec<(PipelineKey, Pipelines)>,
    /// For each material, the index of its own shader's pipeline.
    pub material_shader: Vec<Option<usize>>,
    /// The light gizmos' pipelines, when the scene shows its lights.
    pub gizmos: Option<Arc<GizmoPipelines>>,
    /// Whether making this set compiled a pipeline (false: all were kept).
    pub compiled: bool,
}

impl PipelineSet {
    /// The pipelines for `key` and the scene's material shaders, taking from `previous`
    /// every one whose key is unchanged.
    pub fn build(
        device: &wgpu::Device,
        scene: &Scene,
        key: PipelineKey,
        previous: Option<&PipelineSet>,
    ) -> Result<Self> {
        let same_layouts = previous.filter(|p| p.key.light_binding == key.light_binding);
        let layouts = match same_layouts {
            Some(p) => p.layouts.clone(),
            None => Layouts::new(device, key.light_binding),
        };
        let kept_main = previous.filter(|p| p.key == key).map(|p| p.main.clone());
        let mut compiled = kept_main.is_none();
        let main = match kept_main {
            Some(main) => main,
            None => pipeline::create_pipeline(device, &layouts, &key)?,
        };
        let mut materials = Vec::with_capacity(scene.shaders.len());
        for material in &scene.shaders {
            let key = key.with_material(material);
            let kept = same_layouts.and_then(|p| p.materials.iter().find(|(k, _)| *k == key));
            let pipelines = match kept {
                Some((_, pipelines)) => pipelines.clone(),
                None => {
                    compiled = true;
                    pipeline::create_pipeline(device, &layouts, &key)?
                }
            };
            materials.push((key, pipelines));
        }
        let gizmos = scene.settings.show_lights.then(|| {
            let kept = previous
                .filter(|p| p.key.samples == key.samples && p.key.target == key.target)
                .and_then(|p| p.gizmos.clone());
            kept.unwrap_or_else(|| {
                Arc::new(pipeline::create_gizmo_pipelines(device, key.samples, key.target))
            })
        });
        Ok(Self {
            layouts,
            main,
            key,
            materials,
            material_shader: scene.materials.iter().map(|m| m.shader).collect(),
            gizmos,
            compiled,
        })
    }

    /// The same pipelines built from new shader text; every material shader is compiled
    /// with the main one again. Nothing changes on error.
    pub fn with_shader(&self, device: &wgpu::Device, shader: &ShaderSource) -> Result<Self> {
        let key = PipelineKey { shader: shader.clone(), ..self.key.clone() };
        if key == self.key {
            return Ok(Self { compiled: false, ..self.clone() });
        }
        let main = pipeline::create_pipeline(device, &self.layouts, &key)?;
        let mut materials = Vec::with_capacity(self.materials.len());
        for (old, _) in &self.materials {
            let key = PipelineKey { material_shader: old.material_shader.clone(), ..key.clone() };
            let pipelines = pipeline::create_pipeline(device, &self.layouts, &key)?;
            materials.push((key, pipelines));
        }
        Ok(Self { main, key, materials, compiled: true, ..self.clone() })
    }

    /// The pipeline that shades material `material`: its own shader's, or the main one.
    pub fn for_material(&self, material: usize) -> Option<usize> {
        self.material_shader.get(material).copied().flatten()
    }
}
