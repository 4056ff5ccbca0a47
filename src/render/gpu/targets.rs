//! The render targets of one image size: colour (and its multisampled twin), depth, the
//! exact front pre-pass's indices, and the two readback buffers.

use super::formats::{ColorTarget, DEPTH_FORMAT, EXACT_FRONT_FORMAT};
use super::layouts::Layouts;
use super::readback;

/// The render targets of one image size.
pub struct Targets {
    pub width: u32,
    pub height: u32,
    /// Multisampled colour, when `samples > 1`.
    pub msaa: Option<wgpu::TextureView>,
    /// Single-sampled colour: rendered into, or resolved into. Read back from.
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    pub depth: wgpu::TextureView,
    /// Two, so one frame can be read back while the next renders into the other.
    pub readback: [wgpu::Buffer; 2],
    pub bytes_per_pixel: u32,
    /// The exact front pre-pass's target, made the first time a frame draws the pre-pass
    /// ([`Targets::ensure_exact_front`]), and the bind group the exact shading stages read
    /// it through (until then a 1x1 texture they do not read).
    pub exact_front: Option<wgpu::TextureView>,
    pub exact_front_group: wgpu::BindGroup,
}

/// An `R32Uint` texture of `size` for the exact front pre-pass, and its bind group.
fn exact_front_target(
    device: &wgpu::Device,
    layouts: &Layouts,
    (width, height): (u32, u32),
) -> (wgpu::TextureView, wgpu::BindGroup) {
    let view = device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("exact front target"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: EXACT_FRONT_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&Default::default());
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("exact front bind group"),
        layout: &layouts.exact_front,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&view),
        }],
    });
    (view, group)
}

impl Targets {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        (width, height): (u32, u32),
        target: ColorTarget,
        samples: u32,
    ) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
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
        let format = target.format();
        let color = texture("colour target", 1, format, attachment | wgpu::TextureUsages::COPY_SRC);
        let msaa = (samples > 1)
            .then(|| texture("msaa colour target", samples, format, attachment))
            .map(|t| t.create_view(&Default::default()));
        let depth = texture("depth target", samples, DEPTH_FORMAT, attachment)
            .create_view(&Default::default());
        let bytes_per_pixel = target.bytes_per_pixel();
        let readback = [0, 1].map(|_| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: readback::padded_bytes_per_row(width, bytes_per_pixel) as u64 * height as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        });
        let color_view = color.create_view(&Default::default());
        let (_, exact_front_group) = exact_front_target(device, layouts, (1, 1));
        Self {
            width,
            height,
            msaa,
            color,
            color_view,
            depth,
            readback,
            bytes_per_pixel,
            exact_front: None,
            exact_front_group,
        }
    }

    /// Makes the exact front pre-pass's target, unless it is made already.
    pub fn ensure_exact_front(&mut self, device: &wgpu::Device, layouts: &Layouts) {
        if self.exact_front.is_none() {
            let (view, group) = exact_front_target(device, layouts, (self.width, self.height));
            self.exact_front = Some(view);
            self.exact_front_group = group;
        }
    }
}
