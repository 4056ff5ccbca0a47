//! The bind group layouts of the fixed convention: group 0 frame + lights, 1 material,
//! 2 object, 3 the exact front pre-pass's indices.

use std::num::NonZeroU64;

use super::gpu_types::{FrameRaw, MaterialRaw, ObjectRaw, ShadowViewRaw};
use super::key::LightBinding;

/// Bind group layouts: 0 frame + lights (+ light tiles, shadow views, shadow maps and
/// their comparison sampler), 1 material (its uniform with a dynamic offset, its
/// diffuse and specular maps, their sampler), 2 object (dynamic offsets).
#[derive(Clone)]
pub struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub material: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
    /// Group 3 of the exact shading pipelines: the exact front pre-pass's indices.
    pub exact_front: wgpu::BindGroupLayout,
}

fn uniform_entry(binding: u32, size: usize, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: NonZeroU64::new(size as u64),
        },
        count: None,
    }
}

/// An entry the fragment stage alone reads.
fn fragment_entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty,
        count: None,
    }
}

/// A read-only storage buffer of at least `size` bytes.
fn storage(size: u64) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only: true },
        has_dynamic_offset: false,
        min_binding_size: NonZeroU64::new(size),
    }
}

/// A texture, not multisampled.
fn texture(
    sample_type: wgpu::TextureSampleType,
    view_dimension: wgpu::TextureViewDimension,
) -> wgpu::BindingType {
    wgpu::BindingType::Texture { sample_type, view_dimension, multisampled: false }
}

impl Layouts {
    pub fn new(device: &wgpu::Device, lights: LightBinding) -> Self {
        let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let d2 = wgpu::TextureViewDimension::D2;
        let frame = layout(
            "frame + lights layout",
            &[
                uniform_entry(0, size_of::<FrameRaw>(), false),
                fragment_entry(1, lights.binding_type()),
                // The light tiles.
                fragment_entry(2, storage(8)),
                fragment_entry(3, storage(size_of::<ShadowViewRaw>() as u64)),
                fragment_entry(
                    4,
                    texture(wgpu::TextureSampleType::Depth, wgpu::TextureViewDimension::D2Array),
                ),
                fragment_entry(5, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison)),
            ],
        );
        let map = texture(wgpu::TextureSampleType::Float { filterable: true }, d2);
        let material = layout(
            "material layout",
            &[
                uniform_entry(0, size_of::<MaterialRaw>(), true),
                fragment_entry(1, map),
                fragment_entry(2, map),
                fragment_entry(3, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
                fragment_entry(4, map),
                fragment_entry(5, map),
            ],
        );
        let object = layout("object layout", &[uniform_entry(0, size_of::<ObjectRaw>(), true)]);
        let exact_front = layout(
            "exact front layout",
            &[fragment_entry(0, texture(wgpu::TextureSampleType::Uint, d2))],
        );
        Self { frame, material, object, exact_front }
    }
}
