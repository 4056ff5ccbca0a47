//! The formats a frame is rendered in (colour and depth), and how a read-back row of each
//! colour format becomes linear float pixels.

/// What the colour target holds: float (the default, exact), or the 8-bit codes of the
/// file, encoded on the GPU.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    #[default]
    Float,
    Unorm8 {
        srgb: bool,
    },
}

/// The colour target a frame is rendered into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorTarget {
    /// `Rgba32Float`: one sample, full f32 (what accuracy is measured on).
    Float32,
    /// `Rgba32Uint` holding the bits of the f32 colour, where the adapter cannot render to
    /// `Rgba32Float` (wgpu's GL backend): one sample, the same f32 values.
    Float32Bits,
    /// `Rgba16Float`, multisampled and resolved (multisampled `Rgba32Float` is optional in
    /// WebGPU; `Rgba16Float` is not).
    Float16Msaa,
    /// 8 bits a channel, encoded by the GPU as the PNG will be (`Rgba8UnormSrgb` for sRGB,
    /// `Rgba8Unorm` for linear): a quarter of the readback, at the cost of the float
    /// values (`footlight bench` measures the trade; `--verify` and EXR need float).
    Unorm8 { srgb: bool },
}

impl ColorTarget {
    /// The target for `samples` samples on `adapter`.
    pub fn choose(adapter: &wgpu::Adapter, samples: u32, precision: Precision) -> Self {
        if let Precision::Unorm8 { srgb } = precision {
            return ColorTarget::Unorm8 { srgb };
        }
        if samples > 1 {
            return ColorTarget::Float16Msaa;
        }
        let features = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba32Float);
        if features.allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT) {
            ColorTarget::Float32
        } else {
            ColorTarget::Float32Bits
        }
    }

    pub fn format(self) -> wgpu::TextureFormat {
        match self {
            ColorTarget::Float32 => wgpu::TextureFormat::Rgba32Float,
            ColorTarget::Float32Bits => wgpu::TextureFormat::Rgba32Uint,
            ColorTarget::Float16Msaa => wgpu::TextureFormat::Rgba16Float,
            ColorTarget::Unorm8 { srgb: true } => wgpu::TextureFormat::Rgba8UnormSrgb,
            ColorTarget::Unorm8 { srgb: false } => wgpu::TextureFormat::Rgba8Unorm,
        }
    }

    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            ColorTarget::Float16Msaa => 8,
            ColorTarget::Unorm8 { .. } => 4,
            _ => 16,
        }
    }
}

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The exact front pre-pass's target: an exact object's index per pixel.
pub const EXACT_FRONT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;

/// RGBA float rows (32-bit, or its bits in u32, or 16-bit) to RGB f32 pixels.
#[cfg(test)]
fn decode_pixels(rows: &[u8], target: ColorTarget) -> Vec<[f32; 3]> {
    let mut pixels = Vec::new();
    decode_pixels_into(rows, target, &mut pixels);
    pixels
}

/// [`decode_pixels`], appending to `pixels`.
pub fn decode_pixels_into(rows: &[u8], target: ColorTarget, pixels: &mut Vec<[f32; 3]>) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::ImageF32;

    #[test]
    fn eight_bit_targets_decode_to_values_that_encode_to_the_same_codes() {
        for (srgb, encoding) in
            [(true, crate::image::Encoding::Srgb), (false, crate::image::Encoding::Linear)]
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
}
