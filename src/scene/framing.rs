//! Where a camera must stand to show a part of the scene whole: the world bounds of a node
//! and everything under it, and the camera position, target and clip planes that fit them
//! in the view (`camera(#{ frame: h })`, docs/scripting.md).

use std::sync::Arc;

use glam::{DMat4, DVec3};

use super::deform::Deformed;
use super::frame::world_matrices;
use super::node::{Node, NodeId, NodeKind};
use super::Mesh;

/// The world-space box (min, max) of the objects of `root` and its descendants at `time`
/// (a skinned or morphed mesh as it is posed then), or `None` when they hold no object
/// with vertices.
pub fn world_bounds(
    (nodes, meshes, deformed): (&[Node], &[Arc<Mesh>], &[Deformed]),
    root: NodeId,
    time: f64,
) -> Option<(DVec3, DVec3)> {
    let world = world_matrices(nodes, time);
    let under_root = |mut id: NodeId| loop {
        if id == root {
            return true;
        }
        match nodes[id].parent {
            Some(parent) => id = parent,
            None => return false,
        }
    };
    let mut bounds: Option<(DVec3, DVec3)> = None;
    for (id, node) in nodes.iter().enumerate() {
        let NodeKind::Object { mesh, .. } = node.kind else { continue };
        if !under_root(id) {
            continue;
        }
        let corners = match deformed.iter().find(|d| d.mesh == mesh) {
            Some(d) => {
                let model = if d.skin.is_some() { DMat4::IDENTITY } else { world[id] };
                mesh_corners(&d.pose(&meshes[mesh], &world, time), &model)
            }
            None => mesh_corners(&meshes[mesh], &world[id]),
        };
        for corner in corners.into_iter().flatten() {
            bounds = Some(match bounds {
                Some((lo, hi)) => (lo.min(corner), hi.max(corner)),
                None => (corner, corner),
            });
        }
    }
    bounds.filter(|(lo, hi)| lo.is_finite() && hi.is_finite())
}

/// The eight corners of a mesh's own box, in world space.
fn mesh_corners(mesh: &Mesh, world: &DMat4) -> Option<[DVec3; 8]> {
    let mut points =
        mesh.positions.iter().map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
    let first = points.next()?;
    let (lo, hi) = points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
    Some(std::array::from_fn(|k| {
        let pick = |axis: usize| if k >> axis & 1 == 0 { lo[axis] } else { hi[axis] };
        world.transform_point3(DVec3::new(pick(0), pick(1), pick(2)))
    }))
}

/// Where the camera goes to show a box whole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    pub position: DVec3,
    pub target: DVec3,
    pub near: f64,
    pub far: f64,
}

/// The view along `direction` (unit; `right` and `up` complete the camera's basis) with a
/// vertical field of view of `fov_y` degrees and the image's `aspect` (width / height)
/// that shows every corner of the box `(lo, hi)` with `margin` (0.05: 5%) to spare, looking
/// at its centre; near and far hug the box.
pub fn frame_box(
    (lo, hi): (DVec3, DVec3),
    (direction, right, up): (DVec3, DVec3, DVec3),
    fov_y: f64,
    aspect: f64,
    margin: f64,
) -> Framing {
    // A point or a flat box is framed as one a millimetre across (at least) on each axis.
    let pad = (DVec3::splat(1e-3) - (hi - lo)).max(DVec3::ZERO) / 2.0;
    let (lo, hi) = (lo - pad, hi + pad);
    let centre = (lo + hi) / 2.0;
    let tan_y = (fov_y.to_radians() / 2.0).tan() / (1.0 + margin);
    let tan_x = tan_y * aspect;
    let size = (hi - lo).length().max(1e-6);
    // Each corner, at depth `distance + z` in front of the camera, must lie inside the
    // view: |x| <= (distance + z) tan_x and |y| <= (distance + z) tan_y.
    let mut distance = size * 1e-3;
    let (mut nearest, mut farthest) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..8 {
        let pick = |axis: usize| if k >> axis & 1 == 0 { lo[axis] } else { hi[axis] };
        let q = DVec3::new(pick(0), pick(1), pick(2)) - centre;
        let (x, y, z) = (q.dot(right), q.dot(up), q.dot(direction));
        distance = distance.max(x.abs() / tan_x - z).max(y.abs() / tan_y - z);
        nearest = nearest.min(z);
        farthest = farthest.max(z);
    }
    // In front of the nearest corner too, with room for the near plane.
    distance = distance.max(-nearest + size * 1e-3);
    Framing {
        position: centre - direction * distance,
        target: centre,
        near: ((distance + nearest) * 0.9).max(size * 1e-6).max(1e-6),
        far: (distance + farthest) * 1.1 + size * 1e-6,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unit_cube_seen_from_the_front_fills_the_height_with_the_margin() {
        let cube = (DVec3::splat(-0.5), DVec3::splat(0.5));
        let basis = (DVec3::NEG_Z, DVec3::X, DVec3::Y);
        let f = frame_box(cube, basis, 90.0, 1.0, 0.0);
        // The front face (z = +0.5) is nearest: at depth d - 0.5 its half-height 0.5 needs
        // tan(45) (d - 0.5) >= 0.5, so d = 1.
        assert!((f.position - DVec3::new(0.0, 0.0, 1.0)).length() < 1e-12, "{f:?}");
        assert_eq!(f.target, DVec3::ZERO);
        assert!(f.near > 0.0 && f.near <= 0.5 && f.far >= 1.5, "{f:?}");
        // A wide image: the height still decides.
        let wide = frame_box(cube, basis, 90.0, 2.0, 0.0);
        assert!((wide.position.z - 1.0).abs() < 1e-12);
        // A narrow one: the width decides (tan_x = 0.5).
        let narrow = frame_box(cube, basis, 90.0, 0.5, 0.0);
        assert!((narrow.position.z - 1.5).abs() < 1e-12, "{narrow:?}");
    }

    #[test]
    fn a_flat_or_tiny_box_still_gets_a_camera_in_front_with_near_below_far() {
        for b in
            [(DVec3::ZERO, DVec3::ZERO), (DVec3::new(-1.0, 0.0, -1.0), DVec3::new(1.0, 0.0, 1.0))]
        {
            let f = frame_box(b, (DVec3::NEG_Z, DVec3::X, DVec3::Y), 45.0, 16.0 / 9.0, 0.05);
            assert!(f.position.is_finite() && f.position.z > 0.0, "{f:?}");
            assert!(f.near > 0.0 && f.near < f.far, "{f:?}");
        }
    }
}
