//! A reference render as the rest of footlight sees it: linear colours in f64 and what
//! each pixel shows, with the ranges another correct renderer may colour it in.

use glam::DVec3;

use crate::image::ImageF32;

/// What the samples of a pixel see.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// No triangle: the background.
    Background,
    /// One triangle of one object (the index in `FrameState::objects`).
    Surface { object: u32, triangle: u32 },
    /// Several surfaces, or a surface and the background (a silhouette within the pixel).
    Mixed,
}

/// A reference render: linear colours in f64 and what each pixel shows.
#[derive(Clone, Debug)]
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<DVec3>,
    pub coverage: Vec<Coverage>,
    /// Pixels shaded within a hair of a discontinuity of the lighting model (the specular
    /// gate at N.L = 0, a hard cone's edge), where f32 may land on the other side.
    pub near_discontinuity: Vec<bool>,
    /// Pixels where a texture's level of detail decides the colour: the reference's
    /// analytic footprint chose a level (or a blend) that the GPU's own estimate from its
    /// 2x2-pixel differences may choose otherwise (docs/accuracy.md).
    pub lod_dependent: Vec<bool>,
    /// Pixels near the edge of a shadow: within a few shadow-map texels of a point whose
    /// traced shadow differs, where the GPU's map may decide otherwise (docs/accuracy.md).
    pub shadow_edge: Vec<bool>,
    /// Pixels where some light's traced shadow falls (a sample's surfel is shadowed).
    pub shadowed: Vec<bool>,
    /// For each pixel another correct renderer may colour otherwise (by index, ascending),
    /// the colours between which it may: near a shadow's edge, with the lights whose edge
    /// it is off, and on, in each sample near one; where a sample's coverage is contested
    /// (a triangle within `depth::COVERAGE_MARGIN` of it, or within a hair of its depth),
    /// with
    /// that triangle's colour instead; where a texture's level decides, at the levels it
    /// may sample. Coverage and levels only from [`ReferenceRenderer::render_knowing`].
    pub ranges: Vec<(usize, ColorRange)>,
}

/// Two colours, per channel low and high (the low one is no brighter in any channel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorRange {
    pub low: DVec3,
    pub high: DVec3,
}

impl ColorRange {
    /// The range widened to hold `c`.
    pub fn with(self, c: DVec3) -> Self {
        ColorRange { low: self.low.min(c), high: self.high.max(c) }
    }
}

impl ReferenceImage {
    pub fn to_f32(&self) -> ImageF32 {
        ImageF32 {
            width: self.width,
            height: self.height,
            pixels: self.pixels.iter().map(|p| p.as_vec3().to_array()).collect(),
        }
    }
}
