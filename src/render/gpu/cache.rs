//! The pipelines a scene draws with, each kept by its [`PipelineKey`]: a rebuilt renderer
//! (watch) keeps each pipeline whose key did not change instead of compiling it again.

use std::sync::Arc;

use super::key::PipelineKey;
use super::layouts::Layouts;
use super::pipeline::{self, GizmoPipelines, Pipelines};
use crate::scene::Scene;
use crate::shader::ShaderSource;
use crate::Result;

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
