//! What a frame can leave out, decided on the host and pure (unit-tested without a
//! device): objects outside the view frustum, and the lights each 16x16-pixel tile need not
//! evaluate (light culling, `--light-cutoff`).

use glam::{DMat4, DVec3, DVec4};

use crate::scene::frame::{CameraState, LightState};
use crate::scene::mesh::Mesh;

/// Side of a light-culling tile, in pixels (the shader's TILE_SIZE).
pub const TILE: u32 = 16;

/// The distance beyond which `light` adds less than `cutoff` to any channel of a surface
/// whose material colours are at most 1: where `max(La + Ld + Ls) / (kc + kl d + kq d^2)`
/// falls to `cutoff`. Zero when it never reaches the cutoff; infinite without attenuation.
pub fn light_reach(light: &LightState, cutoff: f64) -> f64 {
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
    cutoff: f64,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::frame::LightType;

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
        LightState {
            node: 0,
            kind: LightType::Point,
            position,
            direction: DVec3::NEG_Y,
            ambient: DVec3::ZERO,
            diffuse: DVec3::splat(0.8),
            specular: DVec3::splat(0.2),
            attenuation: DVec3::new(1.0, 0.0, 4.0),
            inner: std::f64::consts::FRAC_PI_2,
            outer: std::f64::consts::FRAC_PI_2,
            shadow: None,
        }
    }

    #[test]
    fn a_light_reaches_as_far_as_it_adds_the_cutoff() {
        let light = point_light_at(DVec3::ZERO);
        let reach = light_reach(&light, 0.01);
        // 1.0 / (1 + 4 d^2) = 0.01 at the reach.
        assert!((1.0 / (1.0 + 4.0 * reach * reach) - 0.01).abs() < 1e-12, "{reach}");
        assert_eq!(light_reach(&light, 2.0), 0.0, "never as bright as the cutoff");
        let no_fade = LightState { attenuation: DVec3::new(1.0, 0.0, 0.0), ..light.clone() };
        assert_eq!(light_reach(&no_fade, 0.01), f64::INFINITY);
    }

    #[test]
    fn tile_lists_hold_a_light_only_where_its_reach_falls_on_screen() {
        let camera = camera_at_origin();
        let ahead = point_light_at(DVec3::new(0.0, 0.0, -30.0));
        let behind = point_light_at(DVec3::new(0.0, 0.0, 10.0));
        let (tiles_x, lists) = tile_lists(&[(3, &ahead), (4, &behind)], &camera, (64, 64), 0.01);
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
}
