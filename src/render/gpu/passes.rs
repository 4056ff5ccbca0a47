//! Recording a frame's passes: the optional depth pre-pass, the shading pass with the light
//! gizmos over it, and the copy of the colour target into a readback buffer.

use super::culling::facing_runs;
use super::gpu_types::camera_relative;
use super::pipeline::{ByKind, ColorTarget, Pipelines};
use super::resources::Targets;
use super::{readback, GpuRenderer};
use crate::scene::FrameState;
use crate::{Error, Result};

impl GpuRenderer {
    /// The frame's commands: its passes over the objects `draws` (in that order) and the
    /// readback into buffer `slot`.
    pub(super) fn record(
        &mut self,
        frame: &FrameState,
        draws: &[usize],
        gizmo_vertices: u32,
        slot: usize,
    ) -> Result<wgpu::CommandEncoder> {
        let mut encoder = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame encoder"),
        });
        if self.shadows.active() {
            self.shadow_passes(&mut encoder, frame);
        }
        let targets = self.targets.as_ref().ok_or_else(|| Error::Gpu("no render target".into()))?;
        let main = &self.pipelines.main;
        let front =
            main.exact_front.as_ref().and_then(|f| f.built()).filter(|_| self.exact_front_now);
        if let (Some(front), Some(view)) = (front, &targets.exact_front) {
            self.exact_front_pass(&mut encoder, targets, view, &front.prepass, frame, draws);
        }
        if let Some(prepass) = &main.prepass {
            let mut pass = depth_only_pass(&mut encoder, &targets.depth, "depth pre-pass");
            self.draw_objects(&mut pass, frame, draws, prepass, false);
        }
        self.shading_pass(&mut encoder, targets, main, frame, draws, gizmo_vertices);
        copy_to_readback(&mut encoder, targets, slot);
        Ok(encoder)
    }

    /// The shadow maps of the frame, unless they already show it: every object that casts,
    /// culled by nothing (a caster outside the view still casts into it).
    fn shadow_passes(&mut self, encoder: &mut wgpu::CommandEncoder, frame: &FrameState) {
        let (raws, resolutions) = std::mem::take(&mut self.shadow_views);
        let casters: Vec<usize> =
            (0..frame.objects.len()).filter(|&i| frame.objects[i].casts_shadows).collect();
        // What the maps show: the views, and each caster's mesh and camera-relative model.
        let mut key: Vec<u8> = bytemuck::cast_slice(&raws).to_vec();
        // Without the skip, a key that never matches: one more than the frame's index bytes.
        if !self.skips.shadow_maps {
            key.extend_from_slice(&self.shadow_frames.to_le_bytes());
            self.shadow_frames += 1;
        }
        let stride = self.buffers.object_stride as usize;
        for &i in &casters {
            key.extend_from_slice(&(frame.objects[i].mesh as u64).to_le_bytes());
            key.extend_from_slice(&self.uploaded_objects[i * stride..(i + 1) * stride]);
        }
        let (meshes, buffers) = (&self.meshes, &self.buffers);
        self.shadows.record(
            &self.ctx.queue,
            encoder,
            &raws,
            &resolutions,
            key,
            |pass, pipelines, view_proj| {
                let mut current = None;
                let eye = frame.camera.position;
                for &i in &casters {
                    let object = &frame.objects[i];
                    let mesh = &meshes[object.mesh];
                    let kind = mesh.source.quadric.map(is_cylinder);
                    if kind != current {
                        pass.set_pipeline(match kind.and_then(|c| pipelines.exact.get(c)) {
                            Some(exact) => exact,
                            None => &pipelines.mesh,
                        });
                        current = kind;
                    }
                    let offset = (i as u64 * buffers.object_stride) as u32;
                    pass.set_bind_group(1, &buffers.object_bind_group, &[offset]);
                    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                    pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                    // An exact caster's proxy: the triangles facing the light.
                    if mesh.source.quadric.is_some() {
                        let to_clip = *view_proj * camera_relative(&object.model, eye);
                        for run in facing_runs(&mesh.source, &to_clip) {
                            pass.draw_indexed(run, 0, 0..1);
                        }
                    } else {
                        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
                    }
                }
            },
        );
        self.shadow_views = (raws, resolutions);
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
        frame: &FrameState,
        draws: &[usize],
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
        for &i in draws {
            let object = &frame.objects[i];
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
            self.draw_object(&mut pass, frame, i);
        }
    }

    /// The shading pass: cleared to the background (kept depth after a pre-pass), every
    /// object with its material's pipeline, then the light gizmos.
    fn shading_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        main: &Pipelines,
        frame: &FrameState,
        draws: &[usize],
        gizmo_vertices: u32,
    ) {
        let (view, resolve_target) = match &targets.msaa {
            Some(msaa) => (msaa, Some(&targets.color_view)),
            None => (&targets.color_view, None),
        };
        let clear = clear_color(self.pipelines.key.target, frame.background);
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
        self.draw_objects(&mut pass, frame, draws, &main.shade, true);
        if let (Some(gizmos), Some(buffer)) = (&self.pipelines.gizmos, &self.gizmo_buffer) {
            if gizmo_vertices > 0 {
                pass.set_vertex_buffer(0, buffer.slice(..));
                for pipeline in [&gizmos.hidden, &gizmos.visible] {
                    pass.set_pipeline(pipeline);
                    pass.draw(0..gizmo_vertices, 0..1);
                }
            }
        }
    }

    /// Draws the objects `draws`. `shading`: each with its material's pipeline (its own
    /// shader's, or `pipeline`); else (the pre-pass) all with `pipeline`, which only writes
    /// depth.
    fn draw_objects(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FrameState,
        draws: &[usize],
        pipeline: &wgpu::RenderPipeline,
        shading: bool,
    ) {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.buffers.frame_bind_group, &[]);
        // The pipeline set: a material's own (its index), or the main one, and for exact
        // quadrics which kind (false: sphere, true: cylinder).
        let mut current: (Option<usize>, Option<bool>) = (None, None);
        for &i in draws {
            let object = &frame.objects[i];
            let mesh = &self.meshes[object.mesh];
            let exact = mesh.source.quadric.map(is_cylinder);
            if exact.is_some() && !shading {
                continue; // exact surfaces write their depth in the shading pass
            }
            if shading {
                let own = (self.pipelines.for_material(object.material), exact);
                if own != current {
                    let set =
                        own.0.map_or(&self.pipelines.main, |k| &self.pipelines.materials[k].1);
                    // After the exact front pre-pass, the exact stages that read it.
                    let front = set
                        .exact_front
                        .as_ref()
                        .and_then(|f| f.built())
                        .filter(|_| self.exact_front_now);
                    let exact_set = front.map_or(&set.exact, |f| &f.shade);
                    pass.set_pipeline(match exact.and_then(|c| exact_set.get(c)) {
                        Some(exact) => exact,
                        None if own.0.is_some() => &set.shade,
                        None => pipeline,
                    });
                    current = own;
                }
            }
            self.draw_object(pass, frame, i);
        }
    }

    /// Draws object `i` of `frame` with the pipeline set: its material's and its own
    /// uniforms, its mesh, and for an exact object its proxy's runs.
    fn draw_object(&self, pass: &mut wgpu::RenderPass<'_>, frame: &FrameState, i: usize) {
        let object = &frame.objects[i];
        let mesh = &self.meshes[object.mesh];
        let material_offset = (object.material as u64 * self.buffers.material_stride) as u32;
        let object_offset = (i as u64 * self.buffers.object_stride) as u32;
        let group =
            &self.buffers.material_bind_groups[self.buffers.material_group[object.material]];
        pass.set_bind_group(1, group, &[material_offset]);
        pass.set_bind_group(2, &self.buffers.object_bind_group, &[object_offset]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        if let Some(extras) = &mesh.extras {
            pass.set_vertex_buffer(1, extras.slice(..));
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        // An exact object's proxy: the triangles that face the eye (or its sphere's quad),
        // so each of its pixels is ray-cast once.
        match &self.proxy_runs[i] {
            Some(runs) => runs.iter().for_each(|r| pass.draw_indexed(r.clone(), 0, 0..1)),
            None => pass.draw_indexed(0..mesh.index_count, 0, 0..1),
        }
    }
}

/// A pass that writes depth alone into `view`, cleared to 0 (reverse depth: the far end):
/// the depth pre-pass's and each shadow map's.
pub(super) fn depth_only_pass<'e>(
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

/// Which exact pipeline draws `q`: false for a sphere, true for a cylinder.
fn is_cylinder(q: crate::scene::Quadric) -> bool {
    matches!(q, crate::scene::Quadric::Cylinder { .. })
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
