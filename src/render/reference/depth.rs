//! The depth test, and what it leaves contested: fragments of a sample so near the nearest
//! one in depth (or so near their edges) that another correct renderer may let them win.

/// The fragment that won a sample: which triangle and where in it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fragment {
    pub(super) depth: f64,
    pub(super) index: u32,
    /// The sample lies within [`COVERAGE_MARGIN`] inside one of the triangle's edges.
    pub(super) near_edge: bool,
    /// How fast the depth changes across the screen there, per pixel.
    pub(super) slope: f32,
}

impl Fragment {
    /// How near in depth `other` must be for another renderer to order the two otherwise:
    /// its f32 depth, and each one's depth over the distance its edges may move.
    pub(super) fn ties(&self, other: &Fragment) -> f64 {
        DEPTH_MARGIN + COVERAGE_MARGIN * (self.slope + other.slope) as f64
    }
}

/// How near (in pixels) a sample may lie outside a triangle for another rasterizer to
/// count it in: Vulkan lets a GPU snap vertices to 1/16 of a pixel (4 bits of subpixel
/// precision), which moves an edge by up to 1/32; twice that, for the GPU's f32
/// transform besides.
pub(super) const COVERAGE_MARGIN: f64 = 1.0 / 16.0;
/// How near in depth (of [0, 1]) two fragments of a sample may be for another renderer's
/// f32 depth to order them otherwise, besides their edges' movement
/// ([`Fragment::ties`]).
pub(super) const DEPTH_MARGIN: f64 = 2e-6;

/// The depth test of `fragment` against sample `at`'s nearest fragment (`slot`) and the
/// nearest behind it that covers it beyond doubt (`behind`, none when the render does not
/// keep it); a fragment that ties with the nearest ([`Fragment::ties`]), in front or
/// behind, goes to `contested` at `at`.
pub(super) fn depth_test(
    fragment: Fragment,
    slot: &mut Option<Fragment>,
    behind: Option<&mut Option<Fragment>>,
    at: usize,
    contested: &mut Vec<(usize, Fragment)>,
) {
    let Some(behind) = behind else {
        // The reference was not asked what another rasterizer may show: the plain test.
        if slot.is_none_or(|f| fragment.depth < f.depth) {
            *slot = Some(fragment);
        }
        return;
    };
    match *slot {
        Some(f) if fragment.depth >= f.depth => {
            if fragment.depth - f.depth < f.ties(&fragment) {
                contested.push((at, fragment));
            }
            if !fragment.near_edge && behind.is_none_or(|b| fragment.depth < b.depth) {
                *behind = Some(fragment);
            }
        }
        previous => {
            if let Some(f) = previous {
                if f.depth - fragment.depth < f.ties(&fragment) {
                    contested.push((at, f));
                }
                if !f.near_edge {
                    *behind = Some(f);
                }
            }
            *slot = Some(fragment);
        }
    }
}
