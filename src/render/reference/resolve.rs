//! The pixel resolve: each pixel's samples shaded (a triangle once a pixel at its centre,
//! an exact surface at each sample) and averaged into its colour, with what it shows and,
//! for the knowing render, the range of colours another correct renderer may give it.

use std::marker::PhantomData;

use glam::{DVec2, DVec3};

use super::context::{Knowledge, SceneFrame};
use super::depth::{Fragment, COVERAGE_MARGIN};
use super::exact::{Exact, Rays};
use super::geometry::{edge, ScreenTriangle, Triangles};
use super::image::{ColorRange, Coverage};
use super::lod::Footprint;
use super::raster::Rasterized;
use super::shading::{safe_normalize, Surfel};
use super::shadows::Shadows;
use super::surfels::{shade_at, shade_surfel, Face, Shaded};
use crate::scene::normal_matrix;
use crate::scene::Material;

/// One pixel of a reference render.
pub(super) struct Resolved {
    pub(super) color: DVec3,
    pub(super) coverage: Coverage,
    pub(super) near_discontinuity: bool,
    pub(super) lod_dependent: bool,
    pub(super) shadow_edge: bool,
    pub(super) shadowed: bool,
    /// Boxed: most pixels have none, and a render holds every pixel's.
    pub(super) range: Option<Box<ColorRange>>,
}

/// What shading a pixel needs: the rasterized fragments and the triangles they came from;
/// `K`, whether to find what another renderer may show instead (coverage, texture levels).
pub(super) struct PixelShading<'a, K: Knowledge> {
    pub(super) at: SceneFrame<'a>,
    pub(super) triangles: Triangles<'a>,
    pub(super) screen: &'a [ScreenTriangle],
    pub(super) shadows: &'a Shadows,
    pub(super) exact: &'a [Exact],
    pub(super) rays: &'a Rays,
    pub(super) offsets: &'a [(f64, f64)],
    pub(super) rasterized: &'a Rasterized,
    pub(super) width: usize,
    pub(super) knowledge: PhantomData<K>,
}

/// Where a sample is shaded: its pixel's centre (a triangle, shaded once a pixel, as MSAA
/// does) and its own point (an exact object, shaded at each sample).
#[derive(Clone, Copy)]
pub(super) struct SamplePoint {
    pub(super) centre: DVec2,
    pub(super) point: DVec2,
}

/// What a pixel's samples found: their colours summed (and the sums of their shadow
/// ranges, a colour standing for its own range where it has none), and the flags of
/// every surfel shaded.
#[derive(Default)]
pub(super) struct Samples {
    /// The last sample's colour.
    pub(super) last: DVec3,
    pub(super) sum: DVec3,
    pub(super) low: DVec3,
    pub(super) high: DVec3,
    pub(super) ranged: bool,
    pub(super) near: bool,
    pub(super) lod: bool,
    pub(super) shadow_edge: bool,
    pub(super) shadowed: bool,
}

impl Samples {
    /// A sample of a newly shaded surfel.
    pub(super) fn add(&mut self, s: &Shaded) {
        self.near |= s.near_discontinuity;
        self.lod |= s.lod_dependent;
        self.shadow_edge |= s.shadow_edge;
        self.shadowed |= s.shadowed;
        self.add_color(s.color, s.range);
    }

    /// A sample's colour (of a surfel already counted, or of the background).
    pub(super) fn add_color(&mut self, color: DVec3, range: Option<ColorRange>) {
        let r = range.unwrap_or(ColorRange { low: color, high: color });
        self.last = color;
        self.sum += color;
        self.low += r.low;
        self.high += r.high;
        self.ranged |= range.is_some();
    }

    /// The last sample may be `low` below its colour and `high` above (per channel).
    pub(super) fn widen(&mut self, low: DVec3, high: DVec3) {
        if low != DVec3::ZERO || high != DVec3::ZERO {
            self.low += low;
            self.high += high;
            self.ranged = true;
        }
    }

    pub(super) fn resolve(self, coverage: Coverage, samples: usize) -> Resolved {
        let n = samples as f64;
        Resolved {
            color: self.sum / n,
            coverage,
            near_discontinuity: self.near,
            lod_dependent: self.lod,
            shadow_edge: self.shadow_edge,
            shadowed: self.shadowed,
            range: self
                .ranged
                .then(|| Box::new(ColorRange { low: self.low / n, high: self.high / n })),
        }
    }
}

impl<K: Knowledge> PixelShading<'_, K> {
    /// Pixel `p`'s colour (the mean of its samples), what it shows, whether a surfel it
    /// shades is near a discontinuity of the lighting, and whether a texture's level of
    /// detail decides it.
    pub(super) fn pixel(&self, p: usize) -> Resolved {
        let centre = DVec2::new((p % self.width) as f64 + 0.5, (p / self.width) as f64 + 0.5);
        let mut shaded: Vec<(u32, Shaded)> = Vec::new();
        let mut first: Option<Coverage> = None;
        let mut mixed = false;
        let mut found = Samples { near: self.rasterized.near_cutoff[p], ..Default::default() };
        let corner = centre - DVec2::splat(0.5);
        let samples = self.offsets.len();
        let range = p * samples..(p + 1) * samples;
        let fragments = self.rasterized.fragments[range.clone()].iter();
        for ((fragment, &(ox, oy)), at) in fragments.zip(self.offsets).zip(range) {
            let seen = match fragment {
                None => {
                    found.add_color(self.at.frame.background, None);
                    Coverage::Background
                }
                // An exact surface is shaded at each sample (as the GPU's sample-rate
                // shading of it does).
                Some(f) if f.index as usize >= self.screen.len() => {
                    let e = &self.exact[f.index as usize - self.screen.len()];
                    let point = corner + DVec2::new(ox, oy);
                    found.near |= self.rays.grazing(e, point);
                    found.add(&self.shade_exact(e, point));
                    Coverage::Surface { object: e.object, triangle: 0 }
                }
                Some(f) => {
                    let tri = &self.screen[f.index as usize];
                    match self.surfel(f.index, centre, &mut shaded) {
                        (s, true) => found.add(&s),
                        (s, false) => found.add_color(s.color, s.range),
                    }
                    Coverage::Surface { object: tri.object, triangle: tri.triangle }
                }
            };
            let color = found.last;
            if K::KEEPS {
                let point = SamplePoint { centre, point: corner + DVec2::new(ox, oy) };
                let (low, high) = self.contested(at, fragment, color, point, &mut shaded);
                found.widen(low, high);
            }
            mixed |= first.is_some_and(|f| f != seen);
            first.get_or_insert(seen);
        }
        let coverage = if mixed { Coverage::Mixed } else { first.unwrap_or(Coverage::Background) };
        found.resolve(coverage, samples)
    }

    /// How far below and above `color` (per channel, at most 0 and at least 0) sample `at`
    /// may be on another rasterizer: it may let a contested triangle win the sample, and
    /// where the sample lies just inside its nearest triangle's edge with no triangle just
    /// beyond it (a silhouette), show what is behind. Triangles are shaded at the pixel's
    /// `centre` (as the nearest is), exact objects at the sample's `point`; `shaded`
    /// caches the triangles' surfels.
    pub(super) fn contested(
        &self,
        at: usize,
        winner: &Option<Fragment>,
        color: DVec3,
        sample: SamplePoint,
        shaded: &mut Vec<(u32, Shaded)>,
    ) -> (DVec3, DVec3) {
        let all = &self.rasterized.contested;
        let first = all.partition_point(|&(i, _)| i < at);
        let mut others: Vec<Option<Fragment>> = all[first..]
            .iter()
            .take_while(|&&(i, _)| i == at)
            .filter(|(_, f)| {
                winner.is_none_or(|w| w.index != f.index && f.depth < w.depth + w.ties(f))
            })
            .map(|&(_, f)| Some(f))
            .collect();
        if winner.is_some_and(|w| w.near_edge && self.open_edge_near(w, &others, sample.point)) {
            others.push(self.rasterized.behind[at]);
        }
        let (mut low, mut high) = (DVec3::ZERO, DVec3::ZERO);
        for other in others {
            let other = self.color_of(other, sample, shaded);
            low = low.min(other - color);
            high = high.max(other - color);
        }
        (low, high)
    }

    /// Whether `point` lies within [`COVERAGE_MARGIN`] of an edge that only one of the
    /// triangles there (`winner` and the contested `others`) has: the edge of the surface
    /// (a silhouette), beyond which lies what is behind, not another triangle of it.
    pub(super) fn open_edge_near(
        &self,
        winner: Fragment,
        others: &[Option<Fragment>],
        point: DVec2,
    ) -> bool {
        let there: Vec<[DVec2; 3]> = std::iter::once(winner)
            .chain(others.iter().flatten().copied())
            .filter_map(|f| self.screen.get(f.index as usize).map(|t| t.screen))
            .collect();
        there.iter().enumerate().any(|(i, &[a, b, c])| {
            [(a, b), (b, c), (c, a)].into_iter().any(|(p, q)| {
                let near = edge(p, q, point).abs() < COVERAGE_MARGIN * (q - p).length();
                let shared = there
                    .iter()
                    .enumerate()
                    .any(|(j, t)| j != i && t.contains(&p) && t.contains(&q));
                near && !shared
            })
        })
    }

    /// The colour of `fragment` at a sample: the background for none, a triangle's shaded
    /// at `centre` (cached in `shaded`), an exact object's at the sample's `point`.
    pub(super) fn color_of(
        &self,
        fragment: Option<Fragment>,
        sample: SamplePoint,
        shaded: &mut Vec<(u32, Shaded)>,
    ) -> DVec3 {
        let Some(f) = fragment else { return self.at.frame.background };
        if f.index as usize >= self.screen.len() {
            return self
                .shade_exact(&self.exact[f.index as usize - self.screen.len()], sample.point)
                .color;
        }
        self.surfel(f.index, sample.centre, shaded).0.color
    }

    /// Screen triangle `index` shaded at the pixel's `centre`, once a pixel: from `shaded`
    /// when it is there (false), else shaded now and kept there (true).
    pub(super) fn surfel(
        &self,
        index: u32,
        centre: DVec2,
        shaded: &mut Vec<(u32, Shaded)>,
    ) -> (Shaded, bool) {
        let tri = &self.screen[index as usize];
        let key = self.triangles.key(tri.object, tri.triangle);
        if let Some(&(_, s)) = shaded.iter().find(|(k, _)| *k == key) {
            return (s, false);
        }
        let s = shade_at::<K>(self.at, self.triangles, tri, centre, self.shadows);
        shaded.push((key, s));
        (s, true)
    }

    /// Shades exact object `e` where the ray through screen point `p` meets it.
    pub(super) fn shade_exact(&self, e: &Exact, p: DVec2) -> Shaded {
        let SceneFrame { scene, frame } = self.at;
        let Some(hit) = self.rays.hit(e, p) else {
            return Shaded { color: frame.background, ..Default::default() };
        };
        let object = &frame.objects[e.object as usize];
        let material = &scene.materials[object.material];
        let normal = safe_normalize(normal_matrix(&e.model) * hit.hit.normal, DVec3::Y);
        let view = safe_normalize(self.rays.eye - hit.position, normal);
        let surfel = Surfel { position: hit.position, normal, view };
        // No vertex colours on an exact surface: white, as on a mesh without them.
        let white;
        let material = if material.vertex_colors {
            white = Material { diffuse: DVec3::ONE, ..material.clone() };
            &white
        } else {
            material
        };
        // The maps, over the pixel's footprint on the true surface.
        let maps = || {
            let (du_dx, du_dy) = e.uv_footprint(self.rays.eye, |q| self.rays.through(q), p, &hit);
            (hit.hit.uv, Footprint { du_dx, du_dy })
        };
        // The true surface is its own face: a shadow terminator only where N.L is 0.
        let face = Face { normal, key: u32::MAX };
        shade_surfel::<K>(self.at, material, &surfel, face, self.shadows, maps)
    }
}
