//! What a frame can leave out, decided on the host and pure (unit-tested without a
//! device): objects outside the view frustum, the lights each 16x16-pixel tile need not
//! evaluate (light culling, `--light-cutoff`), and the faces of an exact object's proxy box
//! that the eye does not see.

use std::ops::Range;

use glam::{DMat4, DVec3, DVec4};

use crate::scene::Mesh;
use crate::scene::{CameraState, LightState};

/// Side of a light-culling tile, in pixels (the shader's TILE_SIZE).
pub const TILE: u32 = 16;

/// The distance beyond which `light` adds nothing: its range (widened by a part in ten
/// thousand, so f32 distances at the edge cannot reach past it), or with a `cutoff`, where
/// it adds less than that ([`cutoff_reach`]), whichever is nearer. Infinite for a light
/// without a range when no cutoff is given.
pub fn light_reach(light: &LightState, cutoff: Option<f64>) -> f64 {
    let range = light.range.map_or(f64::INFINITY, |r| r * (1.0 + 1e-4));
    range.min(cutoff.map_or(f64::INFINITY, |c| cutoff_reach(light, c)))
}

/// The distance beyond which `light` adds less than `cutoff` to any channel of a surface
/// whose material colours are at most 1: where `max(La + Ld + Ls) / (kc + kl d + kq d^2)`
/// falls to `cutoff`. Zero when it never reaches the cutoff; infinite without attenuation.
pub fn cutoff_reach(light: &LightState, cutoff: f64) -> f64 {
    let intensity = (light.ambient + light.diffuse + light.specular).max_element();
    let (kc, kl, kq) = (light.attenuation.x, light.attenuation.y, light.attenuation.z);
    let q = intensity / cutoff.max(f64::MIN_POSITIVE);
    if q <= kc {
        return 0.0;
    }
    if kq > 0.0 {
        (-kl + (kl * kl + 4.0 * kq * (q - kc)).sqrt()) / (2.0 * kq)
    } else if kl > 0.0 {
        (q - kc) / kl
    } else {
        f64::INFINITY
    }
}

/// The per-tile light lists of a frame, as the shader reads them: `[offset, count]` for
/// each tile (row by row), then the lists. `local` holds the point and spot lights with
/// their index in the light array, ascending. A light is in a tile's list when the screen
/// rectangle of the box around its reach sphere covers the tile (conservative).
pub fn tile_lists(
    local: &[(u32, &LightState)],
    camera: &CameraState,
    (width, height): (u32, u32),
    cutoff: Option<f64>,
) -> (u32, Vec<u32>) {
    let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); (tiles_x * tiles_y) as usize];
    let projection = camera.projection_reverse_z(width as f64 / height as f64);
    let to_view = camera.rotation.inverse();
    for &(index, light) in local {
        let reach = light_reach(light, cutoff);
        if reach <= 0.0 {
            continue;
        }
        let full = (0, tiles_x - 1, 0, tiles_y - 1);
        let rect = if reach.is_finite() {
            let centre = to_view * (light.position - camera.position);
            let corners: Vec<DVec3> = (0..8)
                .map(|k| {
                    let sign = |bit: u32| if k & bit == 0 { -1.0 } else { 1.0 };
                    centre + DVec3::new(sign(1), sign(2), sign(4)) * reach
                })
                .collect();
            if corners.iter().all(|c| c.z >= -camera.near) {
                continue; // Wholly behind the near plane.
            }
            if corners.iter().any(|c| c.z > -camera.near) {
                full
            } else {
                let (mut x0, mut x1, mut y0, mut y1) =
                    (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
                for c in &corners {
                    let clip = projection * c.extend(1.0);
                    let x = (clip.x / clip.w * 0.5 + 0.5) * width as f64;
                    let y = (0.5 - clip.y / clip.w * 0.5) * height as f64;
                    (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                }
                if x1 < 0.0 || y1 < 0.0 || x0 >= width as f64 || y0 >= height as f64 {
                    continue; // Off screen.
                }
                let tile = |v: f64, n: u32| ((v.max(0.0) / TILE as f64) as u32).min(n - 1);
                (tile(x0, tiles_x), tile(x1, tiles_x), tile(y0, tiles_y), tile(y1, tiles_y))
            }
        } else {
            full
        };
        for ty in rect.2..=rect.3 {
            for tx in rect.0..=rect.1 {
                lists[(ty * tiles_x + tx) as usize].push(index);
            }
        }
    }
    let mut flat = Vec::with_capacity(lists.len() * 2 + lists.iter().map(Vec::len).sum::<usize>());
    let mut offset = (lists.len() * 2) as u32;
    for list in &lists {
        flat.extend([offset, list.len() as u32]);
        offset += list.len() as u32;
    }
    for list in lists {
        flat.extend(list);
    }
    (tiles_x, flat)
}

/// A sphere holding every vertex of `mesh`: the centre of its bounding box, and the
/// distance to the farthest vertex (slightly widened so f32 rounding cannot cut a vertex).
pub fn bounding_sphere(mesh: &Mesh) -> (DVec3, f64) {
    let points = mesh.positions.iter().map(|p| DVec3::from(p.map(f64::from)));
    let (lo, hi) = points
        .clone()
        .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        });
    if !lo.is_finite() {
        return (DVec3::ZERO, 0.0);
    }
    let centre = (lo + hi) * 0.5;
    let radius = points.map(|p| p.distance(centre)).fold(0.0, f64::max);
    (centre, radius * (1.0 + 1e-6) + 1e-9)
}

/// The six planes of a frustum, from its view-projection matrix (Gribb and Hartmann), for
/// reverse-Z clip space: inside means `-w <= x, y <= w` and `0 <= z <= w`. Each plane is
/// `(n, d)` with `n . p + d >= 0` inside, `n` of unit length.
pub fn frustum_planes(view_proj: &DMat4) -> [DVec4; 6] {
    let m = view_proj.transpose();
    let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
    [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| {
        let length = p.truncate().length();
        if length > 0.0 {
            p / length
        } else {
            p
        }
    })
}

/// Whether a sphere reaches into the frustum (conservative: a sphere near a corner can be
/// kept although it is outside, never the other way round).
pub fn sphere_in_frustum(planes: &[DVec4; 6], centre: DVec3, radius: f64) -> bool {
    planes.iter().all(|p| p.truncate().dot(centre) + p.w >= -radius)
}

/// The triangles of an exact sphere's or cylinder's proxy box ([`Quadric::proxy`]) to draw
/// in the view `to_clip` (a view-projection times the object's model), as runs of
/// consecutive indices: those whose outer side faces the eye. Each pixel of the box is then
/// ray-cast once; drawn with both faces, it was ray-cast and shaded twice, and the back
/// face's fragment, meeting the same surface, lost the depth test. The test is in the
/// object's own coordinates (its triangles wind counter-clockwise from outside, as
/// [`Mesh::cube`]'s), against the eye taken from `to_clip`'s inverse, so mirroring models
/// and views, and orthographic views (an eye at infinity), need nothing of their own.
/// Edge-on triangles cover no pixel and are left out. The whole box where any corner is
/// not strictly beyond the near plane (reverse depth: clip z below w), that is the eye
/// within the box or the near plane cutting it, where its back faces show what the
/// clipped front ones do not, and where `to_clip` cannot be inverted.
///
/// [`Quadric::proxy`]: crate::scene::Quadric::proxy
pub fn facing_runs(proxy: &Mesh, to_clip: &DMat4) -> Vec<Range<u32>> {
    let whole = std::iter::once(0..proxy.indices.len() as u32).collect();
    let Some(inverse) = beyond_near_plane(proxy, to_clip) else {
        return whole;
    };
    let position = |i: u32| {
        let p = proxy.positions[i as usize];
        DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
    };
    // The eye: the point that projects to clip (0, 0, 1, 0). A finite one (perspective) as
    // a point (w = 1); at infinity (orthographic), the direction towards it (clip z, which
    // grows towards the eye with reverse depth, grows along it).
    let q = inverse * DVec4::Z;
    let eye =
        if q.w.abs() > 1e-12 * q.truncate().length() { q / q.w } else { q.truncate().extend(0.0) };
    let mut runs: Vec<Range<u32>> = Vec::new();
    for (k, triangle) in proxy.indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [0, 1, 2].map(|j| position(triangle[j]));
        let outward = (b - a).cross(c - a);
        if outward.dot(eye.truncate()) - outward.dot(a) * eye.w > 0.0 {
            let start = 3 * k as u32;
            match runs.last_mut() {
                Some(run) if run.end == start => run.end = start + 3,
                _ => runs.push(start..start + 3),
            }
        }
    }
    runs
}

/// `to_clip`'s inverse, where every vertex of `proxy` is strictly beyond the near plane
/// of that view (reverse depth: clip z below w) and the inverse is finite; else None. A
/// margin of a millionth of the depth range keeps f32 rasterization from clipping what f64
/// puts just beyond the plane.
fn beyond_near_plane(proxy: &Mesh, to_clip: &DMat4) -> Option<DMat4> {
    let inverse = to_clip.inverse();
    let beyond = proxy.positions.iter().all(|p| {
        let c = *to_clip * DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64).extend(1.0);
        c.w > 0.0 && c.z < c.w * (1.0 - 1e-6)
    });
    (inverse.is_finite() && beyond).then_some(inverse)
}

/// The screen-space quad around an exact sphere of `radius` (with its `proxy` box) in the
/// view `to_clip`: the smallest screen rectangle holding its projection (an ellipse, for any
/// model), from the planes through the eye tangent to it (the dual quadric), widened by
/// 1e-5 in normalized device coordinates for f32. Its corners are returned in the sphere's
/// own coordinates, on the plane of its centre's depth (parallel to the image), in the
/// order of a quad's two counter-clockwise triangles (0, 1, 2) and (0, 2, 3). None where
/// the box is not wholly beyond the near plane (the projection can be unbounded: the box's
/// faces are drawn there).
pub fn sphere_quad(proxy: &Mesh, to_clip: &DMat4, radius: f64) -> Option<[DVec3; 4]> {
    let inverse = beyond_near_plane(proxy, to_clip)?;
    if radius.is_nan() || radius <= 0.0 {
        return None;
    }
    // The plane x = a w of clip space is tangent to the sphere where its plane in the
    // sphere's coordinates, row_x - a row_w, lies at the radius from the centre:
    // (row_x - a row_w)^T D (row_x - a row_w) = 0, D = diag(1, 1, 1, -1 / r^2).
    let d = DVec4::new(1.0, 1.0, 1.0, -1.0 / (radius * radius));
    let dual = |i: usize, j: usize| (to_clip.row(i) * d).dot(to_clip.row(j));
    let bounds = |i: usize| {
        let (a, b, c) = (dual(3, 3), dual(i, 3), dual(i, i));
        let root = (b * b - a * c).sqrt();
        let (lo, hi) = ((b - root) / a, (b + root) / a);
        (lo.min(hi) - 1e-5, lo.max(hi) + 1e-5)
    };
    let ((x0, x1), (y0, y1)) = (bounds(0), bounds(1));
    let centre = to_clip.w_axis;
    let depth = (centre.z / centre.w).clamp(1e-6, 1.0 - 1e-6);
    let corner = |x: f64, y: f64| {
        let p = inverse * DVec4::new(x, y, depth, 1.0);
        p.truncate() / p.w
    };
    let corners = [corner(x0, y0), corner(x1, y0), corner(x1, y1), corner(x0, y1)];
    corners.iter().all(|c| c.is_finite()).then_some(corners)
}

/// The screen rectangle (normalized device coordinates, x0 y0 x1 y1, within [-1, 1]) that
/// holds the `proxy` box's projection in the view `to_clip`: the whole screen where the
/// box is not wholly beyond the near plane. None where it lies wholly off screen.
pub fn screen_rect(proxy: &Mesh, to_clip: &DMat4) -> Option<[f64; 4]> {
    let whole = [-1.0, -1.0, 1.0, 1.0];
    if beyond_near_plane(proxy, to_clip).is_none() {
        return Some(whole);
    }
    let mut rect = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    for p in &proxy.positions {
        let c = *to_clip * DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64).extend(1.0);
        let (x, y) = (c.x / c.w, c.y / c.w);
        rect = [rect[0].min(x), rect[1].min(y), rect[2].max(x), rect[3].max(y)];
    }
    clamp_to_screen(rect)
}

/// [`screen_rect`] for a sphere's quad (`sphere_quad`'s corners, beyond the near plane).
pub fn quad_rect(corners: &[DVec3; 4], to_clip: &DMat4) -> Option<[f64; 4]> {
    let mut rect = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    for p in corners {
        let c = *to_clip * p.extend(1.0);
        let (x, y) = (c.x / c.w, c.y / c.w);
        rect = [rect[0].min(x), rect[1].min(y), rect[2].max(x), rect[3].max(y)];
    }
    clamp_to_screen(rect)
}

/// `rect` within the screen; None where it lies outside it (or is not finite).
fn clamp_to_screen(rect: [f64; 4]) -> Option<[f64; 4]> {
    let clamped = [0, 1, 2, 3].map(|i| rect[i].clamp(-1.0, 1.0));
    let on_screen =
        rect.iter().all(|v| v.is_finite()) && clamped[0] < clamped[2] && clamped[1] < clamped[3];
    on_screen.then_some(clamped)
}

/// Cells a side of the grid [`overlap_share`] counts coverage on (2.5 pixels at 640).
const OVERLAP_GRID: usize = 256;

/// How much of what the rectangles `rects` cover (normalized device coordinates) is
/// covered more than once, as a share of their summed area: 0 where no two overlap,
/// towards 1 where many lie over each other. Counted on a 256x256 grid of the screen, each
/// rectangle taking the cells its area reaches into.
pub fn overlap_share(rects: &[[f64; 4]]) -> f64 {
    let n = OVERLAP_GRID;
    // The cells from the one holding the low edge to the one before the high edge's
    // boundary: a rectangle ending on a cell's boundary does not reach into it.
    let at = |v: f64| (v + 1.0) * 0.5 * n as f64;
    let low = |v: f64| (at(v).floor().max(0.0) as usize).min(n - 1);
    let high = |lo: usize, v: f64| ((at(v).ceil() - 1.0).max(0.0) as usize).clamp(lo, n - 1);
    let mut counts = vec![0u32; n * n];
    let mut total = 0u64;
    for r in rects {
        let (x0, y0) = (low(r[0]), low(r[1]));
        let (x1, y1) = (high(x0, r[2]), high(y0, r[3]));
        for y in y0..=y1 {
            for c in &mut counts[y * n + x0..=y * n + x1] {
                *c += 1;
            }
        }
        total += ((x1 - x0 + 1) * (y1 - y0 + 1)) as u64;
    }
    let covered = counts.iter().filter(|&&c| c > 0).count() as u64;
    if total == 0 {
        0.0
    } else {
        (total - covered) as f64 / total as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlap_share_counts_area_covered_more_than_once() {
        let left = [-1.0, -1.0, 0.0, 1.0];
        // Meeting on a cell's boundary, the left and right halves of the screen.
        let right = [0.0, -1.0, 1.0, 1.0];
        assert_eq!(overlap_share(&[]), 0.0);
        assert_eq!(overlap_share(&[left]), 0.0);
        assert_eq!(overlap_share(&[left, right]), 0.0, "side by side");
        // Two the same: half the summed area is covered a second time; three, two thirds.
        assert_eq!(overlap_share(&[left, left]), 0.5);
        assert!((overlap_share(&[left, left, left]) - 2.0 / 3.0).abs() < 1e-12);
        // A quarter of the screen within its left half: a quarter of the summed 3/4.
        let quarter = [-1.0, -1.0, 0.0, 0.0];
        assert!((overlap_share(&[left, quarter]) - 1.0 / 3.0).abs() < 1e-12);
        // Off the grid's cells: a sliver reaches into the one cell it touches.
        let sliver = [0.1, 0.1, 0.1 + 1e-9, 0.1 + 1e-9];
        assert_eq!(overlap_share(&[sliver, sliver]), 0.5);
    }

    #[test]
    fn a_screen_rect_holds_the_projected_box_and_is_the_screen_from_inside() {
        use crate::scene::Quadric;
        let proxy = Mesh::proxy(Quadric::Sphere { radius: 1.0 });
        let view = camera_at_origin_looking_down_z();
        // A unit sphere 5 ahead: its box's nearest face (z = -4) spans x in -1/4..1/4.
        let ahead = view * DMat4::from_translation(DVec3::new(0.0, 0.0, -5.0));
        let rect = screen_rect(&proxy, &ahead).unwrap();
        for (v, want) in rect.iter().zip([-0.25, -0.25, 0.25, 0.25]) {
            assert!((v - want).abs() < 1e-9, "{rect:?}");
        }
        assert_eq!(screen_rect(&proxy, &view), Some([-1.0, -1.0, 1.0, 1.0]), "the eye inside");
        let aside = view * DMat4::from_translation(DVec3::new(50.0, 0.0, -5.0));
        assert_eq!(screen_rect(&proxy, &aside), None, "off screen");
    }

    /// At the origin, looking down -Z, 90 degrees vertically.
    fn camera_at_origin() -> CameraState {
        CameraState {
            position: DVec3::ZERO,
            rotation: glam::DQuat::IDENTITY,
            fov_y: std::f64::consts::FRAC_PI_2,
            near: 0.1,
            far: 100.0,
        }
    }

    fn camera_at_origin_looking_down_z() -> DMat4 {
        // Reverse-Z perspective, square.
        camera_at_origin().projection_reverse_z(1.0)
    }

    #[test]
    fn frustum_culling_keeps_what_reaches_into_the_view_and_only_that() {
        let planes = frustum_planes(&camera_at_origin_looking_down_z());
        let inside = |c: DVec3, r: f64| sphere_in_frustum(&planes, c, r);
        assert!(inside(DVec3::new(0.0, 0.0, -5.0), 0.5), "straight ahead");
        assert!(!inside(DVec3::new(0.0, 0.0, 5.0), 0.5), "behind the camera");
        assert!(!inside(DVec3::new(0.0, 0.0, -200.0), 0.5), "beyond the far plane");
        // The side planes are at 45 degrees: x = -z at the edge.
        assert!(!inside(DVec3::new(7.0, 0.0, -5.0), 1.0), "beside the view");
        assert!(inside(DVec3::new(5.5, 0.0, -5.0), 1.0), "straddling the edge");
        assert!(inside(DVec3::new(0.0, 0.0, 0.5), 1.0), "around the camera");
    }

    fn point_light_at(position: DVec3) -> LightState {
        LightState::test_point(position)
    }

    #[test]
    fn a_light_reaches_as_far_as_it_adds_the_cutoff() {
        let light = point_light_at(DVec3::ZERO);
        let reach = light_reach(&light, Some(0.01));
        // 1.0 / (1 + 4 d^2) = 0.01 at the reach.
        assert!((1.0 / (1.0 + 4.0 * reach * reach) - 0.01).abs() < 1e-12, "{reach}");
        assert_eq!(light_reach(&light, Some(2.0)), 0.0, "never as bright as the cutoff");
        let no_fade = LightState { attenuation: DVec3::new(1.0, 0.0, 0.0), ..light.clone() };
        assert_eq!(light_reach(&no_fade, Some(0.01)), f64::INFINITY);
    }

    #[test]
    fn tile_lists_hold_a_light_only_where_its_reach_falls_on_screen() {
        let camera = camera_at_origin();
        let ahead = point_light_at(DVec3::new(0.0, 0.0, -30.0));
        let behind = point_light_at(DVec3::new(0.0, 0.0, 10.0));
        let (tiles_x, lists) =
            tile_lists(&[(3, &ahead), (4, &behind)], &camera, (64, 64), Some(0.01));
        assert_eq!(tiles_x, 4);
        let count = |tx: u32, ty: u32| lists[2 * (ty * 4 + tx) as usize + 1];
        let entries = |tx: u32, ty: u32| {
            let at = 2 * (ty * 4 + tx) as usize;
            let (offset, n) = (lists[at] as usize, lists[at + 1] as usize);
            lists[offset..offset + n].to_vec()
        };
        // Reach about 5 at distance 30 with a 90-degree view: the middle tiles only.
        assert_eq!(entries(1, 1), vec![3]);
        assert_eq!(entries(2, 2), vec![3]);
        assert_eq!(count(0, 0), 0);
        assert_eq!(count(3, 3), 0);
        assert!(!lists[32..].contains(&4), "the light behind the camera is in no list");
    }

    #[test]
    fn the_bounding_sphere_holds_every_vertex() {
        let mut mesh = Mesh::sphere(0.7, 12, 6);
        for p in &mut mesh.positions {
            p[0] += 3.0;
        }
        let (centre, radius) = bounding_sphere(&mesh);
        assert!((centre - DVec3::new(3.0, 0.0, 0.0)).length() < 1e-6);
        assert!((0.7..0.71).contains(&radius), "{radius}");
        for p in &mesh.positions {
            assert!(DVec3::from(p.map(f64::from)).distance(centre) <= radius);
        }
        assert_eq!(bounding_sphere(&Mesh::default()), (DVec3::ZERO, 0.0));
    }

    /// Where the ray from `eye` through `p` enters the box of half extents `h` (slab
    /// method): its parameter, 1 at `p` (None when it misses).
    fn entry(eye: DVec3, p: DVec3, h: DVec3) -> Option<f64> {
        let d = p - eye;
        let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
        for a in 0..3 {
            let (t0, t1) = ((-h[a] - eye[a]) / d[a], (h[a] - eye[a]) / d[a]);
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        (near <= far).then_some(near)
    }

    /// A model: any rotation, a non-uniform scale of 0.2 to 3 on each axis (mirrored or
    /// not), up to `spread` beside the view axis and 8 to 30 in front of the eye.
    fn any_model(spread: f64) -> impl proptest::strategy::Strategy<Value = DMat4> {
        use proptest::strategy::Strategy;
        let axis = (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0);
        let scale = (0.2f64..3.0, 0.2f64..3.0, 0.2f64..3.0);
        let at = (-spread..spread, -spread..spread, -30.0f64..-8.0);
        (axis, 0.0f64..6.3, scale, proptest::bool::ANY, at).prop_map(
            |(axis, angle, scale, mirror, at)| {
                let axis = DVec3::new(axis.0, axis.1, axis.2).normalize_or(DVec3::Y);
                let x = if mirror { -scale.0 } else { scale.0 };
                DMat4::from_scale_rotation_translation(
                    DVec3::new(x, scale.1, scale.2),
                    glam::DQuat::from_axis_angle(axis, angle),
                    DVec3::new(at.0, at.1, at.2),
                )
            },
        )
    }

    proptest::proptest! {
        /// A triangle of the proxy is drawn exactly where the eye sees it: its centroid is
        /// where the ray from the eye first enters the box (found by the slab method, not
        /// by winding), under rotations, non-uniform scales and mirrors, in perspective and
        /// orthographic views, mirroring or not.
        #[test]
        fn the_proxy_triangles_drawn_are_those_the_eye_sees(
            model in any_model(4.0),
            cylinder in proptest::bool::ANY,
            orthographic in proptest::bool::ANY,
            mirrored_view in proptest::bool::ANY,
        ) {
            use crate::scene::Quadric;
            let quadric = if cylinder {
                Quadric::Cylinder { radius: 0.7, height: 2.5 }
            } else {
                Quadric::Sphere { radius: 1.0 }
            };
            let proxy = Mesh::proxy(quadric);
            // The camera looks down -Z from the origin; an orthographic one sees along
            // parallel rays, from +Z. A mirroring view flips x on screen.
            let projection = if orthographic {
                DMat4::orthographic_rh(-10.0, 10.0, -10.0, 10.0, 100.0, 0.1)
            } else {
                camera_at_origin_looking_down_z()
            };
            let flip = DMat4::from_scale(DVec3::new(if mirrored_view { -1.0 } else { 1.0 }, 1.0, 1.0));
            let runs = facing_runs(&proxy, &(flip * projection * model));
            let drawn = |k: u32| runs.iter().any(|r| r.contains(&(3 * k)));
            let local = model.inverse();
            let eye = |p: DVec3| if orthographic {
                p + 1e3 * local.transform_vector3(DVec3::Z)
            } else {
                local.transform_point3(DVec3::ZERO)
            };
            // The box as the proxy's f32 corners have it.
            let h = quadric.half_extent().as_vec3().as_dvec3();
            for (k, t) in proxy.indices.chunks_exact(3).enumerate() {
                let centroid = t.iter().fold(DVec3::ZERO, |s, &i| {
                    let p = proxy.positions[i as usize];
                    s + DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / 3.0
                });
                let seen = entry(eye(centroid), centroid, h).is_some_and(|t| (t - 1.0).abs() < 1e-9);
                proptest::prop_assert_eq!(drawn(k as u32), seen, "triangle {}", k);
            }
        }
    }

    proptest::proptest! {
        /// An exact sphere's quad holds its whole projection and no more than the widening:
        /// its rectangle against the extremes of 4,000 points of the (rotated, scaled,
        /// mirrored) sphere's surface projected one by one, with its corners at the depth
        /// of the sphere's centre.
        #[test]
        fn a_sphere_quad_is_the_rectangle_around_its_projection(
            model in any_model(6.0),
        ) {
            use crate::scene::Quadric;
            let radius = 0.8;
            let proxy = Mesh::proxy(Quadric::Sphere { radius });
            let to_clip = camera_at_origin_looking_down_z() * model;
            let corners = sphere_quad(&proxy, &to_clip, radius).expect("in front of the eye");
            let ndc = |p: DVec3| {
                let c = to_clip * p.extend(1.0);
                c.truncate() / c.w
            };
            let quad: Vec<DVec3> = corners.iter().map(|&c| ndc(c)).collect();
            let centre = ndc(DVec3::ZERO);
            for c in &quad {
                proptest::prop_assert!((c.z - centre.z).abs() < 1e-9, "corner at the centre's depth");
            }
            let (lo, hi) = (quad[0], quad[2]);
            proptest::prop_assert!((quad[1].x - hi.x).abs() < 1e-9 && (quad[1].y - lo.y).abs() < 1e-9);
            proptest::prop_assert!((quad[3].x - lo.x).abs() < 1e-9 && (quad[3].y - hi.y).abs() < 1e-9);
            let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
            let n = 4000;
            for k in 0..n {
                // A Fibonacci lattice: evenly spread directions.
                let y = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
                let turn = k as f64 * 2.399963229728653;
                let ring = (1.0 - y * y).sqrt();
                let p = ndc(radius * DVec3::new(ring * turn.cos(), y, ring * turn.sin()));
                min = min.min(p);
                max = max.max(p);
            }
            // Inside: the widening is 1e-5; tight: the lattice's points are within about
            // 0.05 radians of the tangent points, a relative 1.3e-3 of the extent inwards.
            let extent = (max - min).truncate().max_element();
            for (edge, sample) in [(lo.x, min.x), (lo.y, min.y)] {
                proptest::prop_assert!(edge <= sample && sample - edge < 1e-5 + 2e-3 * extent);
            }
            for (edge, sample) in [(hi.x, max.x), (hi.y, max.y)] {
                proptest::prop_assert!(edge >= sample && edge - sample < 1e-5 + 2e-3 * extent);
            }
        }
    }

    #[test]
    fn no_sphere_quad_where_the_near_plane_cuts_the_box() {
        use crate::scene::Quadric;
        let proxy = Mesh::proxy(Quadric::Sphere { radius: 1.0 });
        let view = camera_at_origin_looking_down_z();
        let at = |z: f64| view * DMat4::from_translation(DVec3::new(0.0, 0.0, z));
        assert!(sphere_quad(&proxy, &at(0.0), 1.0).is_none(), "the eye at the centre");
        assert!(sphere_quad(&proxy, &at(-1.05), 1.0).is_none(), "the near plane cuts the box");
        assert!(sphere_quad(&proxy, &at(-5.0), 1.0).is_some());
    }

    #[test]
    fn the_whole_proxy_is_drawn_from_inside_it_and_where_the_near_plane_cuts_it() {
        use crate::scene::Quadric;
        let proxy = Mesh::proxy(Quadric::Sphere { radius: 1.0 });
        let all: Vec<Range<u32>> = std::iter::once(0..36).collect();
        let view = camera_at_origin_looking_down_z();
        let at = |z: f64| DMat4::from_translation(DVec3::new(0.0, 0.0, z));
        let runs = |model: DMat4| facing_runs(&proxy, &(view * model));
        assert_eq!(runs(at(0.0)), all, "the eye at the centre");
        assert_eq!(runs(at(-0.9)), all, "the eye inside, near the front");
        // The front face at z = -1.05 + 1 is 0.05 from the eye, nearer than the near plane.
        assert_eq!(runs(at(-1.05)), all, "the near plane cuts the box");
        // A sphere's quad is drawn as the proxy's first six indices (passes.rs), which
        // vs_exact reads as the quad's corners 0 to 3: the first face's two triangles.
        assert_eq!(proxy.indices[..6], [0, 1, 2, 0, 2, 3]);
        // Far enough: the front face (+Z, the fifth in Mesh::cube's order) alone.
        assert_eq!(runs(at(-5.0)), vec![24..30], "straight ahead");
    }
}
