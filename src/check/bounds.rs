//! Reference goldens: a golden blessed by the CPU reference comes with two more images,
//! the lowest and the highest 8-bit codes a correct GPU frame may have at each pixel, from
//! what the reference knows of the pixel (docs/ci.md, "Reference goldens"):
//! - an interior pixel is the exact colour within the bound the GPU paths are measured to
//!   keep there (`max_error`, linear, as the conformance test holds them to);
//! - a pixel near a shadow's edge is anywhere between its colour with the lights whose
//!   edge it is taken off and with them on (a shadow map and its filter put the edge
//!   within a few texels of the traced one; the colour is linear in the light let through);
//! - a silhouette, MSAA-edge, crease or lighting-discontinuity pixel, and one whose
//!   colour a texture's level of detail decides, is anywhere within the range of its 3x3
//!   neighbourhood (a sample's coverage, a level, may go either way on another renderer).
//!
//! The check then counts the pixels beyond the bounds by more than its tolerance.

use std::path::{Path, PathBuf};

use glam::DVec3;
use image::RgbImage;

use crate::image::{encode_channel, Encoding};
use crate::render::{ColorRange, ReferenceImage};
use crate::{Error, Result};

/// The codes a frame may have at each pixel, low and high (per channel, low <= high).
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    pub low: RgbImage,
    pub high: RgbImage,
}

/// The files of a reference golden's bounds beside the golden `frame_NNNN.png`:
/// `frame_NNNN.low.png` and `frame_NNNN.high.png`.
pub fn files(golden: &Path) -> [PathBuf; 2] {
    ["low", "high"].map(|which| golden.with_extension(format!("{which}.png")))
}

impl Bounds {
    /// The bounds of `reference`; `max_error` is the bound of every pixel about its own
    /// range, linear.
    pub fn of_reference(reference: &ReferenceImage, max_error: f64, encoding: Encoding) -> Self {
        let mut own: Vec<ColorRange> =
            reference.pixels.iter().map(|&c| ColorRange { low: c, high: c }).collect();
        for &(i, r) in &reference.ranges {
            own[i] = union(own[i], r);
        }
        let wide = discontinuous(reference);
        let (w, h) = (reference.width, reference.height);
        let (mut low, mut high) = (RgbImage::new(w, h), RgbImage::new(w, h));
        let codes = |v: DVec3| image::Rgb(v.to_array().map(|c| encode_channel(c as f32, encoding)));
        for (i, range) in own.iter().enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let mut range = *range;
            if wide[i] {
                for (nx, ny) in neighbours(x, y, w, h) {
                    range = union(range, own[(ny * w + nx) as usize]);
                }
            }
            low.put_pixel(x, y, codes(range.low - DVec3::splat(max_error)));
            high.put_pixel(x, y, codes(range.high + DVec3::splat(max_error)));
        }
        Bounds { low, high }
    }

    /// A reference golden's bounds, when `golden_path` has them; an error when only one of
    /// the two is there or they are not `size`, the golden's.
    pub fn read(golden_path: &Path, size: (u32, u32)) -> Result<Option<Bounds>> {
        let files = files(golden_path);
        let bytes = files.each_ref().map(|f| std::fs::read(f).ok());
        let [Some(low), Some(high)] = bytes else {
            return match files.iter().find(|f| f.exists()) {
                None => Ok(None),
                Some(_) => Err(Error::User(format!(
                    "{}: a reference golden needs both {} and {}; bless it again",
                    golden_path.display(),
                    files[0].display(),
                    files[1].display()
                ))),
            };
        };
        let (low, high) = (decode(&low, &files[0])?, decode(&high, &files[1])?);
        if low.dimensions() != size || high.dimensions() != size {
            return Err(Error::User(format!(
                "{}: its bounds are not the golden's size ({}x{}); bless it again",
                golden_path.display(),
                size.0,
                size.1
            )));
        }
        Ok(Some(Bounds { low, high }))
    }

    /// How far code `value` of channel `c` at (x, y) lies beyond the bounds (0 within).
    pub fn beyond(&self, x: u32, y: u32, c: usize, value: u8) -> u8 {
        let (low, high) = (self.low.get_pixel(x, y).0[c], self.high.get_pixel(x, y).0[c]);
        low.saturating_sub(value).max(value.saturating_sub(high))
    }
}

/// The in-image pixels of the 3x3 window around (x, y), itself included.
fn neighbours(x: u32, y: u32, w: u32, h: u32) -> impl Iterator<Item = (u32, u32)> {
    let rows = y.saturating_sub(1)..=(y + 1).min(h - 1);
    rows.flat_map(move |ny| (x.saturating_sub(1)..=(x + 1).min(w - 1)).map(move |nx| (nx, ny)))
}

/// The pixels whose window holds a discontinuity of the lighting (the specular gate at
/// N.L = 0, a hard cone's edge, a toon band's or edge's threshold), where another
/// renderer's f32 may land on the other side. Coverage needs no window: the reference
/// follows it sample by sample (its contested samples and what is behind them).
fn discontinuous(reference: &ReferenceImage) -> Vec<bool> {
    let (w, h) = (reference.width, reference.height);
    (0..reference.pixels.len())
        .map(|i| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            neighbours(x, y, w, h)
                .any(|(nx, ny)| reference.near_discontinuity[(ny * w + nx) as usize])
        })
        .collect()
}

/// A PNG's pixels as 8-bit RGB (a golden, its bounds, a rendered frame); `what` names it
/// in the error.
pub fn decode(bytes: &[u8], what: &Path) -> Result<RgbImage> {
    image::load_from_memory(bytes)
        .map(|i| i.to_rgb8())
        .map_err(|e| Error::User(format!("{}: cannot read the PNG: {e}", what.display())))
}

/// The smallest range holding both, per channel.
fn union(a: ColorRange, b: ColorRange) -> ColorRange {
    ColorRange { low: a.low.min(b.low).min(b.high), high: a.high.max(b.high).max(b.low) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Coverage;

    fn reference(pixels: Vec<DVec3>, width: u32) -> ReferenceImage {
        let n = pixels.len();
        ReferenceImage {
            width,
            height: (n as u32) / width,
            pixels,
            coverage: vec![Coverage::Background; n],
            near_discontinuity: vec![false; n],
            lod_dependent: vec![false; n],
            shadow_edge: vec![false; n],
            shadowed: vec![false; n],
            ranges: Vec::new(),
        }
    }

    fn bounds(r: &ReferenceImage, max_error: f64) -> Bounds {
        Bounds::of_reference(r, max_error, Encoding::Linear)
    }

    #[test]
    fn pixels_keep_the_measured_bound_and_lighting_discontinuities_their_window() {
        // A row: dark, dark, bright, bright; the third pixel near a discontinuity of the
        // lighting (so its neighbours see one too).
        let dark = DVec3::splat(0.1);
        let bright = DVec3::splat(0.8);
        let mut r = reference(vec![dark, dark, bright, bright], 4);
        r.near_discontinuity[2] = true;
        let b = bounds(&r, 1e-3);
        // 0.1 linear is code 25.5: 0.099 and 0.101 round to 25 and 26.
        assert_eq!(b.low.get_pixel(0, 0).0, [25; 3]);
        assert_eq!(b.high.get_pixel(0, 0).0, [26; 3]);
        // The discontinuity's pixel may be anything from its dark neighbour to itself.
        assert_eq!(b.low.get_pixel(2, 0).0, [25; 3]);
        assert_eq!(b.high.get_pixel(2, 0).0, [204; 3]);
        assert_eq!(b.beyond(2, 0, 1, 100), 0);
        assert_eq!(b.beyond(3, 0, 1, 100), 104);
        assert_eq!(b.beyond(0, 0, 0, 20), 5);
    }

    #[test]
    fn a_contested_or_shadowed_pixel_spans_its_own_range() {
        let mut r = reference(vec![DVec3::splat(0.2); 2], 2);
        let range = ColorRange { low: DVec3::splat(0.05), high: DVec3::splat(0.6) };
        r.ranges = vec![(1, range)];
        let b = bounds(&r, 0.0);
        assert_eq!((b.low.get_pixel(1, 0).0, b.high.get_pixel(1, 0).0), ([13; 3], [153; 3]));
        assert_eq!((b.low.get_pixel(0, 0).0, b.high.get_pixel(0, 0).0), ([51; 3], [51; 3]));
    }

    #[test]
    fn the_bounds_lie_beside_the_golden() {
        let [low, high] = files(Path::new("g/scene/frame_0003.png"));
        assert_eq!(low, Path::new("g/scene/frame_0003.low.png"));
        assert_eq!(high, Path::new("g/scene/frame_0003.high.png"));
    }
}
