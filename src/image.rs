//! Linear float images, as renderers produce them, and their 8-bit encodings.

/// How linear colours become 8-bit values (docs/shading-notes.md, "Images"). A scene's
/// settings choose one; it belongs here, with the images it encodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// IEC 61966-2-1 transfer function, then quantization.
    #[default]
    Srgb,
    /// Quantization of the clamped linear value, as a classic OpenGL program shows it.
    Linear,
}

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
    /// nearest (docs/shading-notes.md, "Images"). A non-finite channel (which the renderers
    /// never produce) encodes as 0. Table-driven ([`CodeTable`]), with the same codes as
    /// [`encode_channel`] for every f32.
    pub fn to_rgb8(&self, encoding: Encoding) -> Vec<u8> {
        let table = CodeTable::of(encoding);
        let channels: &[f32] = bytemuck::cast_slice(&self.pixels);
        channels.iter().map(|&c| table.code(c)).collect()
    }
}

/// The correctly rounded 8-bit encoding of an f32 by table: for each code k, the smallest f32 that
/// [`encode_channel`] maps to k or above. The encoding is monotonic in the value, so the
/// code of c is the number of thresholds at or below it; positive floats order like their
/// bits, so that is a search over 255 integers instead of an f64 `powf` per channel.
pub struct CodeTable {
    /// `thresholds[k - 1]`: the bits of the smallest f32 whose code is k (k = 1..=255).
    thresholds: [u32; 255],
    /// For each bucket of the top bits of a value in [2^-20, 1] (the last bucket holds
    /// 1.0 alone), one word: the code of the bucket's first value in the low 8 bits, and
    /// above them the offset within the bucket where the next code starts (the bucket's
    /// width when it starts past the bucket). No bucket holds two thresholds (the codes are
    /// far wider than a bucket; checked when it is built), so a value's code is the first
    /// plus whether its offset reaches the next. One load a channel.
    words: Vec<u32>,
}

/// Bits of f32 below which no code is above 0 for either encoding (2^-20, far below the
/// first threshold, ~1.5e-4 linear for sRGB), and the shift that makes buckets of them.
const TABLE_FLOOR: u32 = 0x3580_0000;
const TABLE_SHIFT: u32 = 14;
const ONE_BITS: u32 = 0x3F80_0000;

impl CodeTable {
    /// The table of `encoding`, built once.
    pub fn of(encoding: Encoding) -> &'static CodeTable {
        static SRGB: std::sync::OnceLock<CodeTable> = std::sync::OnceLock::new();
        static LINEAR: std::sync::OnceLock<CodeTable> = std::sync::OnceLock::new();
        match encoding {
            Encoding::Srgb => SRGB.get_or_init(|| CodeTable::new(Encoding::Srgb)),
            Encoding::Linear => LINEAR.get_or_init(|| CodeTable::new(Encoding::Linear)),
        }
    }

    fn new(encoding: Encoding) -> Self {
        let mut thresholds = [0u32; 255];
        for (k, threshold) in (1..=255u8).zip(thresholds.iter_mut()) {
            // The smallest bits in (0, 1.0] whose code is at least k: binary search, the
            // encoding being monotonic on non-negative floats.
            let (mut lo, mut hi) = (0u32, ONE_BITS);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if encode_channel(f32::from_bits(mid), encoding) >= k {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *threshold = lo;
        }
        assert!(thresholds[0] > TABLE_FLOOR, "the first code starts above the table's floor");
        let count = ((ONE_BITS - TABLE_FLOOR) >> TABLE_SHIFT) + 1;
        let width = 1u32 << TABLE_SHIFT;
        let words = (0..count)
            .map(|b| {
                let first = TABLE_FLOOR + (b << TABLE_SHIFT);
                let code = thresholds.partition_point(|&t| t <= first);
                let inside = thresholds.iter().filter(|&&t| t > first && t < first + width);
                assert!(inside.count() <= 1, "a bucket of the code table holds two thresholds");
                let next = thresholds.get(code).map_or(width, |&t| (t - first).min(width));
                code as u32 | next << 8
            })
            .collect();
        Self { thresholds, words }
    }

    /// The code of `c`: [`encode_channel`]'s, for every f32. Without branches (the image
    /// loops over millions of channels, and which side of 0 or 1 a value falls is not
    /// predictable): as a signed integer the bits order every float that is not NaN, so one
    /// clamp sends negative values and zero to the floor's bucket (code 0) and values from
    /// 1 up to the last (code 255); NaN and infinities are 0 by the formula's rule.
    #[inline]
    pub fn code(&self, c: f32) -> u8 {
        let bits = c.to_bits();
        let non_finite = bits & 0x7FFF_FFFF >= 0x7F80_0000;
        let clamped = (bits as i32).clamp(TABLE_FLOOR as i32, ONE_BITS as i32) as u32;
        let offset = clamped - TABLE_FLOOR;
        let word = self.words[(offset >> TABLE_SHIFT) as usize];
        let code = word as u8 + u8::from(offset & ((1 << TABLE_SHIFT) - 1) >= word >> 8);
        if non_finite {
            0
        } else {
            code
        }
    }

    /// The smallest f32 whose code is `k` (1..=255), for tests.
    pub fn threshold(&self, k: u8) -> f32 {
        f32::from_bits(self.thresholds[k as usize - 1])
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

    /// The table gives every f32 the code of the f64 formula: each threshold is the first
    /// value of its code and the float just below it has the code before, and the formula is
    /// monotonic, so between two thresholds every float has the same code in both; outside
    /// (0, 1) and for non-finite values both clamp.
    #[test]
    fn the_code_table_gives_every_float_the_code_of_the_formula() {
        for encoding in [Encoding::Srgb, Encoding::Linear] {
            let table = CodeTable::of(encoding);
            let mut previous = 0.0f32;
            for k in 1..=255u8 {
                let t = table.threshold(k);
                assert!(t > previous, "{encoding:?}: thresholds ascend at code {k}");
                assert_eq!(encode_channel(t, encoding), k, "{encoding:?} at {t:e}");
                assert_eq!(table.code(t), k, "{encoding:?} at {t:e}");
                let below = f32::from_bits(t.to_bits() - 1);
                assert_eq!(encode_channel(below, encoding), k - 1, "{encoding:?} at {below:e}");
                assert_eq!(table.code(below), k - 1, "{encoding:?} at {below:e}");
                previous = t;
            }
            // The formula is monotonic: sampled densely (every 64th float in (0, 1]).
            let mut last = 0;
            for bits in (0..=1.0f32.to_bits()).step_by(64) {
                let c = f32::from_bits(bits);
                let code = encode_channel(c, encoding);
                assert!(code >= last, "{encoding:?}: not monotonic at {c:e}");
                assert_eq!(table.code(c), code, "{encoding:?} at {c:e}");
                last = code;
            }
            for c in [
                f32::NAN,
                -f32::NAN,
                f32::INFINITY,
                f32::NEG_INFINITY,
                -0.0,
                0.0,
                -1.0,
                1.0,
                1.5,
                f32::MAX,
                f32::MIN_POSITIVE,
                1e-45,
            ] {
                assert_eq!(table.code(c), encode_channel(c, encoding), "{encoding:?} at {c:e}");
            }
            // Every sign, NaN payload and magnitude: a stride through all 2^32 bit patterns
            // (odd, so it visits every residue of the low bits).
            for bits in (0..=u32::MAX).step_by(4099) {
                let c = f32::from_bits(bits);
                assert_eq!(table.code(c), encode_channel(c, encoding), "{encoding:?} at {bits:#x}");
            }
        }
    }

    #[test]
    fn encoding_clamps_out_of_range_values_and_never_passes_nan() {
        assert_eq!(encode_channel(7.5, Encoding::Srgb), 255);
        assert_eq!(encode_channel(-1.0, Encoding::Linear), 0);
        assert_eq!(encode_channel(f32::NAN, Encoding::Srgb), 0);
        assert_eq!(encode_channel(f32::INFINITY, Encoding::Srgb), 0);
    }
}
