//! Where a golden image has edges: the pixels on which two renderers most often disagree
//! by design (a silhouette's coverage, an MSAA edge, a shadow's edge, a texel boundary),
//! found as Skia Gold's inexact matching finds them, with a Sobel filter. `footlight check
//! --max-edge-pixels` counts a difference there apart from one in a flat region, with a
//! budget of its own (docs/ci.md, "Edges").

/// The Sobel gradient magnitude of the golden's luma (8-bit codes) at or above which a
/// pixel is on an edge: a step of 12 codes between two flat regions gives 48.
pub const EDGE_GRADIENT: f64 = 48.0;

/// For each pixel of `golden` (row by row), whether it lies on an edge or next to one:
/// the Sobel magnitude of its luma at least [`EDGE_GRADIENT`] there or at one of its eight
/// neighbours (a 1-pixel shift of an edge moves it onto its neighbours). The image's
/// border pixels take their missing neighbours from the nearest row or column.
pub fn edge_mask(golden: &image::RgbImage) -> Vec<bool> {
    let (w, h) = (golden.width() as i64, golden.height() as i64);
    let luma: Vec<f64> = golden
        .pixels()
        .map(|p| 0.2126 * p.0[0] as f64 + 0.7152 * p.0[1] as f64 + 0.0722 * p.0[2] as f64)
        .collect();
    let at = |x: i64, y: i64| luma[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize];
    let mut strong = vec![false; luma.len()];
    for y in 0..h {
        for x in 0..w {
            let gx = at(x + 1, y - 1) + 2.0 * at(x + 1, y) + at(x + 1, y + 1)
                - at(x - 1, y - 1)
                - 2.0 * at(x - 1, y)
                - at(x - 1, y + 1);
            let gy = at(x - 1, y + 1) + 2.0 * at(x, y + 1) + at(x + 1, y + 1)
                - at(x - 1, y - 1)
                - 2.0 * at(x, y - 1)
                - at(x + 1, y - 1);
            strong[(y * w + x) as usize] = gx.hypot(gy) >= EDGE_GRADIENT;
        }
    }
    let mut mask = vec![false; luma.len()];
    for y in 0..h {
        for x in 0..w {
            let near = (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    (0..w).contains(&nx) && (0..h).contains(&ny) && strong[(ny * w + nx) as usize]
                })
            });
            mask[(y * w + x) as usize] = near;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_is_an_edge_two_pixels_wide_on_each_side_and_flat_regions_are_not() {
        // Left half 40, right half 200, at x = 8 of 16.
        let golden =
            image::RgbImage::from_fn(16, 4, |x, _| image::Rgb([if x < 8 { 40 } else { 200 }; 3]));
        let mask = edge_mask(&golden);
        let row: Vec<bool> = (0..16).map(|x| mask[x]).collect();
        // Sobel is strong at x = 7 and 8; dilated: 6 to 9.
        let expected: Vec<bool> = (0..16).map(|x| (6..=9).contains(&x)).collect();
        assert_eq!(row, expected);
        let flat = image::RgbImage::from_pixel(8, 8, image::Rgb([90, 90, 90]));
        assert!(edge_mask(&flat).iter().all(|&e| !e));
        // A gentle gradient (2 codes a pixel) is no edge either.
        let ramp = image::RgbImage::from_fn(32, 4, |x, _| image::Rgb([(2 * x) as u8; 3]));
        assert!(edge_mask(&ramp).iter().all(|&e| !e));
    }
}
