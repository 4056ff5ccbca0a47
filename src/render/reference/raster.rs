//! Rasterizing and coverage: each screen triangle into the samples of the rows of a band
//! (the top-left rule, a cut-out's alpha test, back faces of single-sided materials), the
//! exact quadrics ray cast into the same samples, each sample keeping its nearest fragment.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use super::context::{Knowledge, SceneFrame};
use super::depth::{depth_test, Fragment, COVERAGE_MARGIN};
use super::exact::{Exact, Rays};
use super::geometry::{barycentrics, edge, faces_eye, ScreenTriangle, Size, Triangles};

/// Whether a pixel centre exactly on edge `a -> b` belongs to the triangle: the top-left
/// rule. `inward` is the edge's normal pointing into the triangle (y down): left edges have
/// the interior to their right (`inward.x > 0`), top edges are horizontal with the interior
/// below (`inward.y > 0`).
pub(super) fn owns_edge(inward: DVec2) -> bool {
    inward.x > 0.0 || (inward.x == 0.0 && inward.y > 0.0)
}

/// The nearest fragment of every sample: the screen triangles rasterized and the exact
/// objects ray cast, in bands of rows, one band per task (each band tests every
/// triangle's bounding box against its rows).
pub(super) fn nearest_fragments<K: Knowledge>(
    screen: &[ScreenTriangle],
    exact: &[Exact],
    cutouts: &Cutouts,
    rays: &Rays,
    offsets: &[(f64, f64)],
    size: Size,
) -> Rasterized {
    let (w, h) = (size.width, size.height);
    let samples = offsets.len();
    let band_rows = (h / (rayon::current_num_threads() * 4)).max(1);
    let mut fragments: Vec<Option<Fragment>> = vec![None; w * h * samples];
    // Back faces of single-sided materials, decided once, not in every band.
    let culled: Vec<bool> = screen.iter().map(|t| cutouts.culled(t)).collect();
    let mut near_cutoff = vec![false; w * h];
    // What another rasterizer may show instead: kept only by the knowing render.
    let chunk = band_rows * w * samples;
    let mut behind: Vec<Option<Fragment>> = vec![None; if K::KEEPS { w * h * samples } else { 0 }];
    let mut behind_bands: Vec<&mut [Option<Fragment>]> = behind.chunks_mut(chunk).collect();
    behind_bands.resize_with(fragments.len().div_ceil(chunk), || &mut []);
    let bands = fragments
        .par_chunks_mut(chunk)
        .zip(behind_bands.into_par_iter())
        .zip(near_cutoff.par_chunks_mut(band_rows * w));
    let contested = bands.enumerate().map(|(band, ((out, behind), near))| {
        let y0 = band * band_rows;
        let rows = out.len() / (w * samples);
        let mut contested = Vec::new();
        for (i, tri) in screen.iter().enumerate() {
            if culled[i] {
                continue;
            }
            let target = Target {
                y0,
                rows,
                width: w,
                offsets,
                out: &mut *out,
                behind: &mut *behind,
                near_cutoff: &mut *near,
                contested: &mut contested,
            };
            rasterize::<K>(tri, i as u32, cutouts, target);
        }
        for (k, e) in exact.iter().enumerate() {
            let index = (screen.len() + k) as u32;
            for y in e.y.0.max(y0)..e.y.1.min(y0 + rows) {
                for x in e.x.0..e.x.1 {
                    for (s, &(ox, oy)) in offsets.iter().enumerate() {
                        let Some(hit) = rays.hit(e, DVec2::new(x as f64 + ox, y as f64 + oy))
                        else {
                            continue;
                        };
                        let at = ((y - y0) * w + x) * samples + s;
                        let fragment =
                            Fragment { depth: hit.depth, index, near_edge: false, slope: 0.0 };
                        depth_test(fragment, &mut out[at], behind.get_mut(at), at, &mut contested);
                    }
                }
            }
        }
        let start = y0 * w * samples;
        contested.into_iter().map(|(at, f)| (start + at, f)).collect::<Vec<_>>()
    });
    let mut contested: Vec<(usize, Fragment)> = contested.flatten().collect();
    contested.sort_unstable_by_key(|&(at, f)| (at, f.index));
    Rasterized { fragments, behind, near_cutoff, contested }
}

/// The samples' nearest fragments, and what else another rasterizer may let win them.
pub(super) struct Rasterized {
    pub(super) fragments: Vec<Option<Fragment>>,
    /// By sample: the nearest fragment behind the nearest one that covers it beyond doubt.
    pub(super) behind: Vec<Option<Fragment>>,
    /// Pixels where a cut-out's alpha is within a hair of its cutoff.
    pub(super) near_cutoff: Vec<bool>,
    /// By sample (ascending): fragments just outside their triangle, or within a hair of
    /// the nearest one's depth, and not behind it by more (see [`COVERAGE_MARGIN`]); some
    /// may be behind the nearest by the time it is known.
    pub(super) contested: Vec<(usize, Fragment)>,
}

/// How near its cutoff a cut-out's alpha counts as on its edge, where the GPU's f16 texels
/// and its own level of detail may decide otherwise.
pub(super) const CUTOFF_MARGIN: f64 = 0.02;

/// Materials with `alpha_cutoff`: whether a triangle is there at a pixel, decided as the
/// GPU's discard decides, once per pixel at its centre, from the diffuse map's alpha.
pub(super) struct Cutouts<'a> {
    pub(super) at: SceneFrame<'a>,
    pub(super) triangles: Triangles<'a>,
}

impl Cutouts<'_> {
    /// Whether the triangle is not drawn at all: a back face of a single-sided material.
    pub(super) fn culled(&self, tri: &ScreenTriangle) -> bool {
        let SceneFrame { scene, frame } = self.at;
        let object = &frame.objects[tri.object as usize];
        if scene.materials[object.material].sides != crate::scene::Sides::Front {
            return false;
        }
        !faces_eye(self.triangles.of(tri), frame.camera.position, &object.model)
    }

    /// `None` when the triangle's material cuts nothing out; else whether the triangle is
    /// there at screen point `centre`, and whether its alpha is within a hair of the cutoff.
    pub(super) fn test(&self, tri: &ScreenTriangle, centre: DVec2) -> Option<(bool, bool)> {
        let SceneFrame { scene, frame } = self.at;
        let object = &frame.objects[tri.object as usize];
        let m = &scene.materials[object.material];
        let cutoff = m.alpha_cutoff?;
        let alpha = match m.diffuse_map {
            None => 1.0,
            Some(t) => {
                let world = self.triangles.of(tri);
                let (b, bx, by) = barycentrics(tri, centre);
                let uv_of = |b: DVec3| world.uv[0] * b.x + world.uv[1] * b.y + world.uv[2] * b.z;
                let st = m.map_uv(uv_of(b));
                let (dx, dy) = (m.map_uv_vector(uv_of(bx)), m.map_uv_vector(uv_of(by)));
                scene.textures[t].sample_filtered(st, (dx, dy), m.wrap, m.filter).alpha
            }
        };
        Some((alpha >= cutoff, (alpha - cutoff).abs() < CUTOFF_MARGIN))
    }
}

/// Where [`rasterize`] writes: the samples of rows `y0 .. y0 + rows`, and which of their
/// pixels are on a cut-out's edge.
pub(super) struct Target<'a> {
    pub(super) y0: usize,
    pub(super) rows: usize,
    pub(super) width: usize,
    pub(super) offsets: &'a [(f64, f64)],
    pub(super) out: &'a mut [Option<Fragment>],
    /// The nearest fragment behind each sample's nearest that covers it beyond doubt (not
    /// within [`COVERAGE_MARGIN`] of an edge): what it shows where another rasterizer
    /// moves a surface's edge off it.
    pub(super) behind: &'a mut [Option<Fragment>],
    pub(super) near_cutoff: &'a mut [bool],
    /// Fragments another rasterizer may let win their sample (by index in `out`): see
    /// [`COVERAGE_MARGIN`] and `depth::DEPTH_MARGIN`.
    pub(super) contested: &'a mut Vec<(usize, Fragment)>,
}

/// Rasterizes one triangle into the samples of `target`'s rows, where its cut-out (if its
/// material has one) leaves it.
pub(super) fn rasterize<K: Knowledge>(
    tri: &ScreenTriangle,
    index: u32,
    cutouts: &Cutouts,
    target: Target,
) {
    let Target { y0, rows, width, offsets, out, behind, near_cutoff, contested } = target;
    let [a, b, c] = tri.screen;
    let area = edge(a, b, c);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    // Order the corners so the interior has positive edge functions.
    let (b, c, order) = if area > 0.0 { (b, c, [0, 1, 2]) } else { (c, b, [0, 2, 1]) };
    let area = area.abs();
    let min = a.min(b).min(c);
    let max = a.max(b).max(c);
    let x_start = (min.x - 1.0).floor().max(0.0) as usize;
    let x_end = ((max.x + 1.0).ceil().max(0.0) as usize).min(width);
    let y_start = ((min.y - 1.0).floor().max(y0 as f64) as usize).max(y0);
    let y_end = ((max.y + 1.0).ceil().max(0.0) as usize).min(y0 + rows);
    if x_start >= x_end || y_start >= y_end {
        return;
    }
    let inward = |p: DVec2, q: DVec2| DVec2::new(-(q.y - p.y), q.x - p.x);
    let owns = [owns_edge(inward(b, c)), owns_edge(inward(c, a)), owns_edge(inward(a, b))];
    // An edge function is the distance from the edge times the edge's length.
    let margin =
        [(c - b).length(), (a - c).length(), (b - a).length()].map(|l| -COVERAGE_MARGIN * l);
    // Depth is affine on screen: its gradient from the edge functions' (constant) ones.
    let depth_at = |p: DVec2| {
        let e = [edge(b, c, p), edge(c, a, p), edge(a, b, p)];
        (0..3).map(|k| e[k] / area * tri.depth[order[k]]).sum::<f64>()
    };
    // (Only for the reference's knowledge, kept with `behind`.)
    let slope = match K::KEEPS {
        false => DVec2::ZERO,
        true => DVec2::new(depth_at(a + DVec2::X), depth_at(a + DVec2::Y)) - depth_at(a),
    };
    let slope = slope.length() as f32;
    let samples = offsets.len();
    for y in y_start..y_end {
        for x in x_start..x_end {
            // The cut-out's test, made at the pixel's first covered sample.
            let mut cut: Option<Option<(bool, bool)>> = None;
            for (s, &(ox, oy)) in offsets.iter().enumerate() {
                let p = DVec2::new(x as f64 + ox, y as f64 + oy);
                // e0 is opposite corner a, e1 opposite b, e2 opposite c.
                let e = [edge(b, c, p), edge(c, a, p), edge(a, b, p)];
                let inside = !e.iter().zip(owns).any(|(&e, own)| e < 0.0 || (e == 0.0 && !own));
                if e.iter().zip(margin).any(|(&e, m)| e < m) || (!inside && !K::KEEPS) {
                    continue;
                }
                let near_edge = e.iter().zip(margin).any(|(&e, m)| e < -m);
                let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                if let Some((there, near)) = *cut.get_or_insert_with(|| cutouts.test(tri, centre)) {
                    near_cutoff[(y - y0) * width + x] |= near && inside;
                    if !there {
                        continue;
                    }
                }
                let l = [e[0] / area, e[1] / area, e[2] / area];
                // Back to the triangle's own corner order for its per-vertex data.
                let mut lambda = [0.0; 3];
                for k in 0..3 {
                    lambda[order[k]] = l[k];
                }
                let depth: f64 = (0..3).map(|k| lambda[k] * tri.depth[k]).sum();
                let at = ((y - y0) * width + x) * samples + s;
                let fragment = Fragment { depth, index, near_edge, slope };
                if inside {
                    depth_test(fragment, &mut out[at], behind.get_mut(at), at, contested);
                } else if K::KEEPS {
                    // Just outside: another rasterizer may count it in, if nothing nearer is.
                    contested.push((at, fragment));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::context::Knowing;
    use super::*;
    use crate::scene::Scene;

    fn tri(points: [(f64, f64); 3]) -> ScreenTriangle {
        ScreenTriangle {
            object: 0,
            triangle: 0,
            screen: points.map(|(x, y)| DVec2::new(x, y)),
            depth: [0.5; 3],
            inv_w: [1.0; 3],
            bary: [DVec3::X, DVec3::Y, DVec3::Z],
        }
    }

    fn coverage(t: &ScreenTriangle, w: usize, h: usize) -> Vec<bool> {
        rasterized(t, w, h).0
    }

    /// Which pixels `t` covers, and which it contests.
    fn rasterized(t: &ScreenTriangle, w: usize, h: usize) -> (Vec<bool>, Vec<usize>) {
        // One object of an opaque material: no cut-out.
        let mut scene = Scene::new("t.rhai".into());
        scene.meshes.push(std::sync::Arc::new(crate::scene::Mesh::cube(1.0)));
        scene.materials.push(crate::scene::Material::default());
        scene.nodes.push(crate::scene::Node {
            name: "cube".into(),
            loc: crate::SourceLoc::file_only(std::path::Path::new("t.rhai")),
            parent: None,
            transform: Default::default(),
            kind: crate::scene::NodeKind::Object { mesh: 0, material: 0, part: Default::default() },
            casts_shadows: true,
        });
        let frame = scene.frame(0).unwrap();
        let at = SceneFrame { scene: &scene, frame: &frame };
        let cutouts = Cutouts { at, triangles: Triangles { world: &[], first: &[0] } };
        let (mut out, mut near) = (vec![None; w * h], vec![false; w * h]);
        let (mut contested, mut behind) = (Vec::new(), vec![None; w * h]);
        let target = Target {
            y0: 0,
            rows: h,
            width: w,
            offsets: &[(0.5, 0.5)],
            out: &mut out,
            behind: &mut behind,
            near_cutoff: &mut near,
            contested: &mut contested,
        };
        rasterize::<Knowing>(t, 0, &cutouts, target);
        (out.iter().map(Option::is_some).collect(), contested.iter().map(|c| c.0).collect())
    }

    #[test]
    fn a_sample_within_the_margin_outside_a_triangle_is_contested() {
        // The right edge of the triangle at x = 2.5 - d: the centre of pixel (2, 1) is d
        // outside it.
        for (d, contested) in [(1.0 / 32.0, true), (1.0 / 8.0, false)] {
            let t = tri([(0.0, 0.0), (2.5 - d, 0.0), (2.5 - d, 4.0)]);
            let (covered, others) = rasterized(&t, 4, 4);
            assert!(!covered[4 + 2], "the centre is outside by {d}");
            assert_eq!(others.contains(&(4 + 2)), contested, "outside by {d}");
            assert!(covered[4 + 1] && !others.contains(&(4 + 1)), "a pixel well inside");
        }
    }

    #[test]
    fn pixels_on_a_shared_edge_belong_to_exactly_one_triangle() {
        // A 4x4 square split along its diagonal, which passes through pixel centres... and
        // along its vertical and horizontal edges at pixel centres too.
        let (w, h) = (6, 6);
        for (first, second) in [
            ([(0.5, 0.5), (4.5, 0.5), (4.5, 4.5)], [(0.5, 0.5), (4.5, 4.5), (0.5, 4.5)]),
            ([(0.5, 0.5), (4.5, 4.5), (4.5, 0.5)], [(0.5, 0.5), (0.5, 4.5), (4.5, 4.5)]),
        ] {
            let a = coverage(&tri(first), w, h);
            let b = coverage(&tri(second), w, h);
            for i in 0..w * h {
                assert!(!(a[i] && b[i]), "pixel {i} drawn twice");
            }
            // Inside the square's interior (away from its outer edges) every pixel is drawn.
            for y in 1..4 {
                for x in 1..4 {
                    assert!(a[y * w + x] || b[y * w + x], "pixel {x},{y} missed");
                }
            }
        }
    }

    #[test]
    fn top_left_rule_keeps_the_top_and_left_edges() {
        // A rectangle exactly on pixel centres: columns 1..=3 and rows 1..=3 centres lie on
        // or inside; the right and bottom edges (x = 3.5, y = 3.5) are not owned.
        let (w, h) = (6, 6);
        let a = coverage(&tri([(1.5, 1.5), (3.5, 1.5), (3.5, 3.5)]), w, h);
        let b = coverage(&tri([(1.5, 1.5), (3.5, 3.5), (1.5, 3.5)]), w, h);
        let drawn: Vec<(usize, usize)> =
            (0..w * h).filter(|&i| a[i] || b[i]).map(|i| (i % w, i / w)).collect();
        assert_eq!(drawn, [(1, 1), (2, 1), (1, 2), (2, 2)]);
    }
}
