//! Recording a frame's passes: the exact front pre-pass, the depth pre-pass, the shading
//! pass with the light gizmos over it, and the copy of the colour target into a readback
//! buffer. What to draw was chosen before ([`FrameDraw`]); nothing here decides it.

use std::ops::Range;

use super::cache::PipelineSet;
use super::formats::ColorTarget;
use super::key::is_cylinder;
use super::pipeline::{ByKind, ExactFront, GizmoPipelines, Pipelines};
use super::readback;
use super::resources::{part_range, GpuMesh, SceneBuffers};
use super::targets::Targets;
use crate::scene::FrameState;

/// What a frame's passes draw with: the scene's uploads and pipelines, and what was chosen
/// for this frame.
pub struct FrameDraw<'a> {
    pub frame: &'a FrameState,
    pub pipelines: &'a PipelineSet,
    pub buffers: &'a SceneBuffers,
    pub meshes: &'a [GpuMesh],
    /// The objects to draw, in the order to draw them.
    pub draws: &'a [usize],
    /// For each object of the frame that is an exact quadric, the runs of its proxy's
    /// indices to draw (`culling::facing_runs`, or a sphere's quad); None: the whole mesh.
    pub proxy_runs: &'a [Option<Vec<Range<u32>>>],
    /// Whether this frame draws the exact front pre-pass.
    pub exact_front: bool,
}

/// The light gizmos of a frame: their pipelines and vertices.
pub struct Gizmos<'a> {
    pub pipelines: &'a GizmoPipelines,
    pub buffer: &'a wgpu::Buffer,
    pub vertices: u32,
}

impl FrameDraw<'_> {
    /// The frame's passes over `draws` into `targets`, and the readback into buffer `slot`;
    /// the shadow passes are recorded before, by the caller.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        gizmos: Option<Gizmos<'_>>,
        slot: usize,
    ) {
        let main = &self.pipelines.main;
        if let (Some(front), Some(view)) = (self.front_of(main), &targets.exact_front) {
            self.exact_front_pass(encoder, targets, view, &front.prepass);
        }
        if let Some(prepass) = &main.prepass {
            let mut pass = depth_only_pass(encoder, &targets.depth, "depth pre-pass");
            self.draw_objects(&mut pass, prepass, false);
        }
        self.shading_pass(encoder, targets, main, gizmos);
        copy_to_readback(encoder, targets, slot);
    }

    /// The exact front pre-pass's pipelines of `set`, when this frame draws it.
    fn front_of<'p>(&self, set: &'p Pipelines) -> Option<&'p ExactFront> {
        set.exact_front.as_ref().and_then(|f| f.built()).filter(|_| self.exact_front)
    }

    /// The exact front pre-pass: the exact objects of `draws` (in that order) with the ray
    /// alone, each pixel's nearest hit writing its object's index into `view` (cleared to
    /// `u32::MAX`, no object) and its depth into the depth target, which the shading
    /// pass clears again.
    fn exact_front_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        view: &wgpu::TextureView,
        pipelines: &ByKind,
    ) {
        let none = u32::MAX as f64;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("exact front pre-pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r: none, g: none, b: none, a: none }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.buffers.frame_bind_group, &[]);
        let mut current = None;
        for &i in self.draws {
            let object = &self.frame.objects[i];
            let mesh = &self.meshes[object.mesh];
            let (Some(kind), Some(_)) = (mesh.source.quadric.map(is_cylinder), &self.proxy_runs[i])
            else {
                continue;
            };
            if current != Some(kind) {
                let Some(pipeline) = pipelines.get(kind) else { continue };
                pass.set_pipeline(pipeline);
                current = Some(kind);
            }
            self.draw_object(&mut pass, i);
        }
    }

    /// The shading pass: cleared to the background (kept depth after a pre-pass), every
    /// object with its material's pipeline, then the light gizmos.
    fn shading_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        main: &Pipelines,
        gizmos: Option<Gizmos<'_>>,
    ) {
        let (view, resolve_target) = match &targets.msaa {
            Some(msaa) => (msaa, Some(&targets.color_view)),
            None => (&targets.color_view, None),
        };
        let clear = clear_color(self.pipelines.key.target, self.frame.background);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("phong pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: match main.prepass {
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
        // The exact stages' group 3: the pre-pass's indices (read only with it on).
        pass.set_bind_group(3, &targets.exact_front_group, &[]);
        self.draw_objects(&mut pass, &main.shade, true);
        if let Some(gizmos) = gizmos.filter(|g| g.vertices > 0) {
            pass.set_vertex_buffer(0, gizmos.buffer.slice(..));
            for pipeline in [&gizmos.pipelines.hidden, &gizmos.pipelines.visible] {
                pass.set_pipeline(pipeline);
                pass.draw(0..gizmos.vertices, 0..1);
            }
        }
    }

    /// Draws the objects `draws`. `shading`: each with its material's pipeline (its own
    /// shader's, or `pipeline`); else (the pre-pass) all with `pipeline`, which only writes
    /// depth.
    fn draw_objects(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        shading: bool,
    ) {
        let pipelines = self.pipelines;
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.buffers.frame_bind_group, &[]);
        // The pipeline set: a material's own (its index), or the main one, and for exact
        // quadrics which kind (false: sphere, true: cylinder).
        let mut current: (Option<usize>, Option<bool>) = (None, None);
        for &i in self.draws {
            let object = &self.frame.objects[i];
            let mesh = &self.meshes[object.mesh];
            let exact = mesh.source.quadric.map(is_cylinder);
            if exact.is_some() && !shading {
                continue; // exact surfaces write their depth in the shading pass
            }
            if shading {
                let own = (pipelines.for_material(object.material), exact);
                if own != current {
                    let set = own.0.map_or(&pipelines.main, |k| &pipelines.materials[k].1);
                    // After the exact front pre-pass, the exact stages that read it.
                    let exact_set = self.front_of(set).map_or(&set.exact, |f| &f.shade);
                    pass.set_pipeline(match exact.and_then(|c| exact_set.get(c)) {
                        Some(exact) => exact,
                        None if own.0.is_some() => &set.shade,
                        None => pipeline,
                    });
                    current = own;
                }
            }
            self.draw_object(pass, i);
        }
    }

    /// Draws object `i` of the frame with the pipeline set: its material's and its own
    /// uniforms, its mesh, and for an exact object its proxy's runs.
    fn draw_object(&self, pass: &mut wgpu::RenderPass<'_>, i: usize) {
        let object = &self.frame.objects[i];
        let mesh = &self.meshes[object.mesh];
        let buffers = self.buffers;
        let material_offset = (object.material as u64 * buffers.material_stride) as u32;
        let object_offset = (i as u64 * buffers.object_stride) as u32;
        let group = &buffers.material_bind_groups[buffers.material_group[object.material]];
        pass.set_bind_group(1, group, &[material_offset]);
        pass.set_bind_group(2, &buffers.object_bind_group, &[object_offset]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        if let Some(extras) = &mesh.extras {
            pass.set_vertex_buffer(1, extras.slice(..));
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        // An exact object's proxy: the triangles that face the eye (or its sphere's quad),
        // so each of its pixels is ray-cast once.
        match &self.proxy_runs[i] {
            Some(runs) => runs.iter().for_each(|r| pass.draw_indexed(r.clone(), 0, 0..1)),
            None => pass.draw_indexed(part_range(object.part, mesh.index_count), 0, 0..1),
        }
    }
}

/// A pass that writes depth alone into `view`, cleared to 0 (reverse depth: the far end):
/// the depth pre-pass's and each shadow map's.
pub fn depth_only_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    label: &str,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Copies the colour target into readback buffer `slot`, rows padded as wgpu asks.
fn copy_to_readback(encoder: &mut wgpu::CommandEncoder, targets: &Targets, slot: usize) {
    let (width, height) = (targets.width, targets.height);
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
                bytes_per_row: Some(readback::padded_bytes_per_row(width, targets.bytes_per_pixel)),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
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
