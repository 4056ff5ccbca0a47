//! The work a renderer leaves out because a frame does not need it (`--no-skip` turns
//! each off), and how hidden fragments are kept from being shaded.

/// How fragments that end up hidden behind others are kept from being shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hidden {
    /// Draw in the scene's order; the depth test discards hidden fragments only after
    /// nearer ones were drawn, so far objects drawn first are shaded for nothing.
    Unsorted,
    /// Draw whole objects nearest first, so the early depth test rejects most hidden
    /// fragments before shading.
    FrontToBack,
    /// Draw depth alone first, then shade only the fragment that won each pixel.
    DepthPrepass,
}

/// The work the renderer leaves out because the frame does not need it. Each is lossless:
/// it changes no pixel (or, where the order of floating-point operations differs, at most
/// an 8-bit code; docs/performance.md says which), but light culling (`light_cutoff`), the
/// one approximate skip, which is off by default. [`Skips::none`] is `--no-skip`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Skips {
    /// Build the pipeline for the scene's light counts and for whether any material has
    /// a specular colour (override constants), instead of a generic pipeline.
    pub specialize: bool,
    /// Leave out objects whose bounding sphere lies outside the view frustum.
    pub cull: bool,
    pub hidden: Hidden,
    /// Light culling, the one approximate skip: a point or spot light is evaluated only in
    /// the 16x16-pixel tiles its reach touches, the reach being where it adds less than
    /// this much to any channel (linear, for material colours up to 1). `None`: off, the
    /// default (docs/performance.md measures its gain and its error).
    pub light_cutoff: Option<f64>,
    /// Draw the shadow maps again only when their views or a caster changed (otherwise
    /// every frame).
    pub shadow_maps: bool,
    /// The exact front pre-pass, where exact objects are drawn at one sample a pixel: an
    /// exact fragment hidden by another exact object is not shaded.
    pub exact_front: bool,
    /// Lights with a `range` evaluated only in the 16x16-pixel tiles their range reaches
    /// (exact: their window is 0 beyond it), once a scene has enough of them to pay
    /// ([`RANGED_TILES_FROM`]).
    pub light_ranges: bool,
}

/// Ranged point and spot lights a scene needs before their per-tile lists are built
/// (fewer are cheaper evaluated everywhere; docs/performance.md, "Light range").
pub const RANGED_TILES_FROM: usize = 32;

/// How many point and spot lights of `scene` have a range.
pub fn ranged_lights(scene: &crate::scene::Scene) -> usize {
    scene
        .nodes
        .iter()
        .filter(|n| match &n.kind {
            crate::scene::NodeKind::Light(l) => {
                l.range.is_some() && !matches!(l.kind, crate::scene::LightParams::Directional)
            }
            _ => false,
        })
        .count()
}

impl Default for Skips {
    fn default() -> Self {
        Self {
            specialize: true,
            cull: true,
            hidden: Hidden::FrontToBack,
            light_cutoff: None,
            shadow_maps: true,
            exact_front: true,
            light_ranges: true,
        }
    }
}

impl Skips {
    /// No skip at all: the baseline each skip's gain is measured against.
    pub fn none() -> Self {
        Self {
            specialize: false,
            cull: false,
            hidden: Hidden::Unsorted,
            light_cutoff: None,
            shadow_maps: false,
            exact_front: false,
            light_ranges: false,
        }
    }
}
