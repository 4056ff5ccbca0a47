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

use crate::accuracy::PixelClass;
use crate::image::{encode_channel, Encoding};
use crate::render::{ColorRange, ReferenceImage};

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
    /// The bounds of `reference`, whose pixels `classes` classifies
    /// ([`crate::accuracy::pixel_classes`]); `max_error` is the interior bound, linear.
    pub fn of_reference(
        reference: &ReferenceImage,
        classes: &[PixelClass],
        max_error: f64,
        encoding: Encoding,
    ) -> Self {
        let mut own: Vec<ColorRange> =
            reference.pixels.iter().map(|&c| ColorRange { low: c, high: c }).collect();
        for &(i, r) in &reference.ranges {
            own[i] = union(own[i], r);
        }
        let (w, h) = (reference.width as i64, reference.height as i64);
        let range_at = |i: usize| match classes[i] {
            PixelClass::Edge => {
                let (x, y) = (i as i64 % w, i as i64 / w);
                let mut range = own[i];
                for ny in (y - 1).max(0)..=(y + 1).min(h - 1) {
                    for nx in (x - 1).max(0)..=(x + 1).min(w - 1) {
                        range = union(range, own[(ny * w + nx) as usize]);
                    }
                }
                range
            }
            PixelClass::Interior
            | PixelClass::Lod
            | PixelClass::ShadowEdge
            | PixelClass::Shadowed => own[i],
        };
        let codes = |v: DVec3| v.to_array().map(|c| encode_channel(c as f32, encoding));
        let (mut low, mut high) =
            (RgbImage::new(w as u32, h as u32), RgbImage::new(w as u32, h as u32));
        for i in 0..own.len() {
            let r = range_at(i);
            let (x, y) = ((i as i64 % w) as u32, (i as i64 / w) as u32);
            low.put_pixel(x, y, image::Rgb(codes(r.low - DVec3::splat(max_error))));
            high.put_pixel(x, y, image::Rgb(codes(r.high + DVec3::splat(max_error))));
        }
        Bounds { low, high }
    }

    /// How far code `value` of channel `c` at (x, y) lies beyond the bounds (0 within).
    pub fn beyond(&self, x: u32, y: u32, c: usize, value: u8) -> u8 {
        let (low, high) = (self.low.get_pixel(x, y).0[c], self.high.get_pixel(x, y).0[c]);
        low.saturating_sub(value).max(value.saturating_sub(high))
    }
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

    #[test]
    fn interior_pixels_keep_the_measured_bound_and_edges_their_neighbourhood() {
        // A row: dark, dark, bright, bright; the third pixel is an edge.
        let dark = DVec3::splat(0.1);
        let bright = DVec3::splat(0.8);
        let r = reference(vec![dark, dark, bright, bright], 4);
        use PixelClass::*;
        let b =
            Bounds::of_reference(&r, &[Interior, Interior, Edge, Interior], 1e-3, Encoding::Linear);
        // 0.1 linear is code 25.5: 0.099 and 0.101 round to 25 and 26.
        assert_eq!(b.low.get_pixel(0, 0).0, [25; 3]);
        assert_eq!(b.high.get_pixel(0, 0).0, [26; 3]);
        // The edge pixel may be anything from its dark neighbour to itself.
        assert_eq!(b.low.get_pixel(2, 0).0, [25; 3]);
        assert_eq!(b.high.get_pixel(2, 0).0, [204; 3]);
        assert_eq!(b.beyond(2, 0, 1, 100), 0);
        assert_eq!(b.beyond(3, 0, 1, 100), 104);
        assert_eq!(b.beyond(0, 0, 0, 20), 5);
    }

    #[test]
    fn a_shadow_edge_spans_its_lit_and_shadowed_colours() {
        let mut r = reference(vec![DVec3::splat(0.2); 2], 2);
        let range = ColorRange { low: DVec3::splat(0.05), high: DVec3::splat(0.6) };
        r.ranges = vec![(1, range)];
        use PixelClass::*;
        let b = Bounds::of_reference(&r, &[Interior, ShadowEdge], 0.0, Encoding::Linear);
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
