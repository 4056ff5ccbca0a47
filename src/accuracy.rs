//! How GPU frames are compared with the reference (docs/accuracy.md): on interior
//! pixels, whose 3x3 neighbourhood in the reference shows one continuous surface; edge
//! pixels (silhouettes, creases, depth discontinuities) are counted and reported apart.

use std::fmt;

use glam::DVec3;

use crate::image::Encoding;
use crate::image::{encode_channel, ImageF32};
use crate::render::{Coverage, ReferenceImage};
use crate::scene::{FrameState, Scene};

/// Thresholds a comparison must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Largest absolute difference on interior pixels, linear float.
    pub max_error: f64,
    /// Largest share of interior pixels allowed to differ by more than one 8-bit code.
    pub max_code_share: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self { max_error: 1e-3, max_code_share: 0.001 }
    }
}

/// Error figures of one comparison (or a sum of them).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Figures {
    pub interior: usize,
    pub max_error: f64,
    /// Sum of squared channel errors over interior pixels (for the RMSE).
    squared_error: f64,
    /// Interior pixels with any 8-bit channel different.
    pub codes_differ: usize,
    /// Interior pixels with an 8-bit channel more than one code off.
    pub codes_differ_by_more_than_one: usize,
    pub edge: usize,
    /// Edge pixels with an 8-bit channel more than one code off.
    pub edge_differ: usize,
    /// Pixels where a texture's level of detail decides the colour, which the GPU estimates
    /// its own way (otherwise interior).
    pub lod: usize,
    /// Those with an 8-bit channel more than one code off.
    pub lod_differ: usize,
    /// Pixels near a shadow's edge, where the GPU's shadow map may put the edge elsewhere
    /// than the traced shadow rays do (otherwise interior).
    pub shadow_edge: usize,
    /// Those with an 8-bit channel more than one code off: the shadow disagreements.
    pub shadow_edge_differ: usize,
    /// Interior pixels in a traced shadow (their colour is checked with the interior's).
    pub shadowed: usize,
    /// Those more than one code off: inside a shadow, the GPU lit them (or shaded them
    /// otherwise wrong).
    pub shadowed_differ: usize,
    /// Pixels of the image under test with a NaN or infinite channel.
    pub non_finite: usize,
}

impl Figures {
    pub fn rmse(&self) -> f64 {
        if self.interior == 0 {
            0.0
        } else {
            (self.squared_error / (self.interior * 3) as f64).sqrt()
        }
    }

    pub fn code_share(&self) -> f64 {
        if self.interior == 0 {
            0.0
        } else {
            self.codes_differ_by_more_than_one as f64 / self.interior as f64
        }
    }

    pub fn add(&mut self, other: &Figures) {
        self.interior += other.interior;
        self.max_error = self.max_error.max(other.max_error);
        self.squared_error += other.squared_error;
        self.codes_differ += other.codes_differ;
        self.codes_differ_by_more_than_one += other.codes_differ_by_more_than_one;
        self.edge += other.edge;
        self.edge_differ += other.edge_differ;
        self.lod += other.lod;
        self.lod_differ += other.lod_differ;
        self.shadow_edge += other.shadow_edge;
        self.shadow_edge_differ += other.shadow_edge_differ;
        self.shadowed += other.shadowed;
        self.shadowed_differ += other.shadowed_differ;
        self.non_finite += other.non_finite;
    }

    /// `Err` with what was exceeded.
    pub fn check(&self, t: &Tolerances) -> Result<(), String> {
        let mut failures = Vec::new();
        if self.non_finite > 0 {
            failures.push(format!("{} pixels are NaN or infinite", self.non_finite));
        }
        if self.max_error > t.max_error || self.max_error.is_nan() {
            failures.push(format!(
                "max error {:.3e} is above {:.3e} (--max-error)",
                self.max_error, t.max_error
            ));
        }
        if self.code_share() > t.max_code_share {
            failures.push(format!(
                "{:.3}% of interior pixels are more than one 8-bit code off, above {:.3}% \
                 (--max-code-share)",
                self.code_share() * 100.0,
                t.max_code_share * 100.0
            ));
        }
        if failures.is_empty() {
            Ok(())
        } else {
            Err(failures.join("; "))
        }
    }
}

impl fmt::Display for Figures {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "interior {} px: max error {:.2e}, RMSE {:.2e}, 8-bit differ {} (by >1: {}); \
             edge {} px, {} differ by >1; NaN/Inf {}",
            self.interior,
            self.max_error,
            self.rmse(),
            self.codes_differ,
            self.codes_differ_by_more_than_one,
            self.edge,
            self.edge_differ,
            self.non_finite
        )?;
        if self.lod > 0 {
            write!(
                f,
                "; texture level of detail {} px, {} differ by >1",
                self.lod, self.lod_differ
            )?;
        }
        if self.shadow_edge > 0 || self.shadowed > 0 {
            write!(
                f,
                "; shadows: {} interior px shadowed ({} differ by >1), shadow edge {} px, {} \
                 differ by >1",
                self.shadowed, self.shadowed_differ, self.shadow_edge, self.shadow_edge_differ
            )?;
        }
        Ok(())
    }
}

/// Whether two triangles of one mesh share an edge (two vertex indices, so the normals of
/// that edge too).
fn share_edge(indices: &[u32], a: u32, b: u32) -> bool {
    let ta = &indices[a as usize * 3..a as usize * 3 + 3];
    let tb = &indices[b as usize * 3..b as usize * 3 + 3];
    ta.iter().filter(|i| tb.contains(i)).count() >= 2
}

/// Interior pixels of a reference render: every in-image neighbour of the 3x3 window shows
/// the background like the centre, or the same triangle, or a triangle of the same object
/// sharing an edge with the centre's; and the pixel is not within a hair of a
/// discontinuity of the lighting (those count as edge pixels too).
pub fn interior_mask(reference: &ReferenceImage, scene: &Scene, frame: &FrameState) -> Vec<bool> {
    let (w, h) = (reference.width as i64, reference.height as i64);
    let continuous = |centre: Coverage, other: Coverage| match (centre, other) {
        (Coverage::Background, Coverage::Background) => true,
        (
            Coverage::Surface { object, triangle },
            Coverage::Surface { object: o2, triangle: t2 },
        ) => {
            object == o2 && {
                let object = &frame.objects[object as usize];
                let mesh = frame.mesh(&scene.meshes, object.mesh);
                triangle == t2 || share_edge(&mesh.indices[object.part.indices(mesh)], triangle, t2)
            }
        }
        _ => false,
    };
    let mut mask = vec![false; reference.coverage.len()];
    for y in 0..h {
        for x in 0..w {
            let centre = reference.coverage[(y * w + x) as usize];
            let mut ok =
                centre != Coverage::Mixed && !reference.near_discontinuity[(y * w + x) as usize];
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if ok && nx >= 0 && ny >= 0 && nx < w && ny < h {
                        ok = continuous(centre, reference.coverage[(ny * w + nx) as usize]);
                    }
                }
            }
            mask[(y * w + x) as usize] = ok;
        }
    }
    mask
}

/// How a pixel is counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelClass {
    Interior,
    Edge,
    /// Interior, but a texture's level of detail decides its colour.
    Lod,
    /// Interior, but near a shadow's edge.
    ShadowEdge,
    /// Interior and in a traced shadow (counted as interior too).
    Shadowed,
}

/// Each pixel's class: edge where [`interior_mask`] says so, level of detail where the
/// reference says a texture's level decides it, shadow edge where it says the exact
/// shadow changes nearby, interior otherwise (shadowed or not).
pub fn pixel_classes(
    reference: &ReferenceImage,
    scene: &Scene,
    frame: &FrameState,
) -> Vec<PixelClass> {
    let mask = interior_mask(reference, scene, frame);
    (0..mask.len())
        .map(|i| {
            if !mask[i] {
                PixelClass::Edge
            } else if reference.lod_dependent[i] {
                PixelClass::Lod
            } else if reference.shadow_edge[i] {
                PixelClass::ShadowEdge
            } else if reference.shadowed[i] {
                PixelClass::Shadowed
            } else {
                PixelClass::Interior
            }
        })
        .collect()
}

/// Compares `image` with `expected` pixel by pixel, each pixel counted by its class.
pub fn compare(
    image: &ImageF32,
    expected: &[DVec3],
    classes: &[PixelClass],
    encoding: Encoding,
) -> Figures {
    let mut f = Figures { non_finite: image.non_finite_count(), ..Default::default() };
    for ((got, want), &class) in image.pixels.iter().zip(expected).zip(classes) {
        let mut max_code = 0;
        let mut err: f64 = 0.0;
        let mut squared = 0.0;
        for c in 0..3 {
            let g = got[c] as f64;
            let d = if g.is_finite() { (g - want[c]).abs() } else { f64::INFINITY };
            err = err.max(d);
            squared += d * d;
            let code = |v: f64| encode_channel(v as f32, encoding) as i32;
            max_code = max_code.max((code(g) - code(want[c])).abs());
        }
        match class {
            PixelClass::Interior | PixelClass::Shadowed => {
                let shadowed = class == PixelClass::Shadowed;
                f.shadowed += usize::from(shadowed);
                f.shadowed_differ += usize::from(shadowed && max_code > 1);
                f.interior += 1;
                f.max_error = f.max_error.max(err);
                f.squared_error += squared;
                f.codes_differ += usize::from(max_code > 0);
                f.codes_differ_by_more_than_one += usize::from(max_code > 1);
            }
            PixelClass::Edge => {
                f.edge += 1;
                f.edge_differ += usize::from(max_code > 1);
            }
            PixelClass::Lod => {
                f.lod += 1;
                f.lod_differ += usize::from(max_code > 1);
            }
            PixelClass::ShadowEdge => {
                f.shadow_edge += 1;
                f.shadow_edge_differ += usize::from(max_code > 1);
            }
        }
    }
    f
}

/// A GPU frame against the reference render of the same frame.
pub fn against_reference(
    image: &ImageF32,
    reference: &ReferenceImage,
    scene: &Scene,
    frame: &FrameState,
) -> Figures {
    let classes = pixel_classes(reference, scene, frame);
    compare(image, &reference.pixels, &classes, scene.settings.encoding)
}

/// An amplified difference picture: `|a - b| * gain` per channel, in sRGB 8-bit.
pub fn difference_image(a: &ImageF32, b: &[DVec3], gain: f64) -> ImageF32 {
    ImageF32 {
        width: a.width,
        height: a.height,
        pixels: a
            .pixels
            .iter()
            .zip(b)
            .map(|(p, q)| {
                let d = (DVec3::from(p.map(f64::from)) - *q).abs() * gain;
                let d = if d.is_finite() { d } else { DVec3::ONE };
                d.as_vec3().to_array()
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_count_interior_and_edge_pixels_apart() {
        let image = ImageF32 {
            width: 3,
            height: 1,
            pixels: vec![[0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [1.0, 0.0, 0.0]],
        };
        let expected = [DVec3::splat(0.5), DVec3::new(0.5, 0.5, 0.5004), DVec3::ZERO];
        let f = compare(
            &image,
            &expected,
            &[PixelClass::Interior, PixelClass::Interior, PixelClass::Edge],
            Encoding::Linear,
        );
        assert_eq!((f.interior, f.edge, f.edge_differ), (2, 1, 1));
        assert!((f.max_error - 0.0004).abs() < 1e-6);
        assert_eq!(f.codes_differ_by_more_than_one, 0);
        assert!(f.check(&Tolerances::default()).is_ok());
        let strict = Tolerances { max_error: 1e-4, ..Default::default() };
        assert!(f.check(&strict).unwrap_err().contains("max error"));
    }

    #[test]
    fn non_finite_pixels_always_fail() {
        let image = ImageF32 { width: 1, height: 1, pixels: vec![[f32::NAN, 0.0, 0.0]] };
        let f = compare(&image, &[DVec3::ZERO], &[PixelClass::Interior], Encoding::Srgb);
        assert_eq!(f.non_finite, 1);
        assert!(f.check(&Tolerances { max_error: 1e9, max_code_share: 1.0 }).is_err());
    }
}
