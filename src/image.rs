//! Linear float images, as renderers produce them, and their 8-bit encodings.

use crate::scene::Encoding;

/// A linear RGB image in 32-bit float, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageF32 {
    pub width: u32,
    pub height: u32,
    /// `width * height` pixels, row by row, RGB.
    pub pixels: Vec<[f32; 3]>,
}

impl ImageF32 {
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height, pixels: vec![[0.0; 3]; width as usize * height as usize] }
    }

    pub fn pixel(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// How many pixels have a NaN or infinite channel.
    pub fn non_finite_count(&self) -> usize {
        self.pixels.iter().filter(|p| p.iter().any(|c| !c.is_finite())).count()
    }

    /// The 8-bit RGB encoding: clamp to [0, 1], apply the transfer function, round to
    /// nearest (shading.md, "Output encoding"). A non-finite channel (which the renderers
    /// never produce) encodes as 0.
    pub fn to_rgb8(&self, encoding: Encoding) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 3);
        for p in &self.pixels {
            for &c in p {
                out.push(encode_channel(c, encoding));
            }
        }
        out
    }
}

/// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
pub fn srgb_from_linear(c: f64) -> f64 {
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse of [`srgb_from_linear`].
pub fn linear_from_srgb(v: f64) -> f64 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// A linear value clamped to [0, 1] and put through the encoding's transfer function
/// (a non-finite value, which the renderers never produce, becomes 0).
fn encoded(c: f32, encoding: Encoding) -> f64 {
    let c = if c.is_finite() { (c as f64).clamp(0.0, 1.0) } else { 0.0 };
    match encoding {
        Encoding::Srgb => srgb_from_linear(c),
        Encoding::Linear => c,
    }
}

/// A 16-bit code value: clamp, transfer function, round to nearest.
pub fn encode_channel16(c: f32, encoding: Encoding) -> u16 {
    (encoded(c, encoding) * 65535.0).round() as u16
}

/// An 8-bit code value: clamp, transfer function, round to nearest.
pub fn encode_channel(c: f32, encoding: Encoding) -> u8 {
    (encoded(c, encoding) * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_matches_the_standard_at_known_points() {
        // Reference values from the IEC 61966-2-1 formula: 0.5 linear is 187.5 -> 188,
        // 0.2140 linear is 127.5 in sRGB code values -> 128.
        assert_eq!(encode_channel(0.0, Encoding::Srgb), 0);
        assert_eq!(encode_channel(1.0, Encoding::Srgb), 255);
        assert_eq!(encode_channel(0.5, Encoding::Srgb), 188);
        assert_eq!(encode_channel(0.0031308, Encoding::Srgb), 10);
        assert_eq!(encode_channel(0.5, Encoding::Linear), 128);
        assert_eq!(encode_channel(0.2, Encoding::Linear), 51);
    }

    #[test]
    fn encoding_clamps_out_of_range_values_and_never_passes_nan() {
        assert_eq!(encode_channel(7.5, Encoding::Srgb), 255);
        assert_eq!(encode_channel(-1.0, Encoding::Linear), 0);
        assert_eq!(encode_channel(f32::NAN, Encoding::Srgb), 0);
        assert_eq!(encode_channel(f32::INFINITY, Encoding::Srgb), 0);
    }
}
