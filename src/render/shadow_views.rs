//! The views a frame's shadow maps are rendered from (docs/shading-notes.md, "Shadows"),
//! computed on the host in f64: the GPU renders and reads its maps through them, and the
//! reference uses their texel sizes to tell shadow edges from shadow interiors.
//!
//! - A directional light: one orthographic view along the light, fitted to the part of
//!   the scene's bounds the camera can see (across the light) and to all of it (along the
//!   light, so casters outside the view still cast), its origin snapped to whole texels.
//! - A spot light whose outer cone is at most [`MAX_SPOT_CONE`]: one perspective view over
//!   the cone.
//! - A point light, or a wider spot: six 90-degree views, one per cube face.
//!
//! Every view reaches [`BORDER`] texels past what it must cover, so the filter's taps stay
//! inside it. Depth is reversed like the camera's: 1 nearest the light, 0 farthest.

use glam::{DMat4, DVec3, DVec4};

use crate::scene::FrameState;
use crate::scene::LightType;
use crate::scene::{Scene, ShadowSettings};

/// Texels each view reaches beyond what it must cover (the PCF kernel's reach and more).
pub const BORDER: f64 = 2.0;
/// The widest spot cone (half-angle, degrees) drawn with one perspective map; wider cones
/// use the six faces of a point light.
pub const MAX_SPOT_CONE: f64 = 75.0;

/// One shadow-map view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowView {
    /// World to the map's clip space (reverse depth).
    pub view_proj: DMat4,
    /// The world size of one texel: at unit distance along the view axis for perspective
    /// views (multiply by the clip w), everywhere for orthographic ones.
    pub texel: f64,
    pub perspective: bool,
}

impl ShadowView {
    /// The world size of one texel of this view at `p`.
    pub fn texel_at(&self, p: DVec3) -> f64 {
        if self.perspective {
            self.texel * (self.view_proj * p.extend(1.0)).w.max(0.0)
        } else {
            self.texel
        }
    }
}

/// The shadow maps of one light of a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LightShadow {
    /// Index of the light in `FrameState::lights`.
    pub light: usize,
    pub settings: ShadowSettings,
    /// One view, or six cube faces in the order +X, -X, +Y, -Y, +Z, -Z.
    pub views: Vec<ShadowView>,
}

impl LightShadow {
    /// The view that covers `p`: the cube face of the largest component of `p - origin`
    /// (ties go to X before Y before Z), or the only view.
    pub fn view_for(&self, p: DVec3, origin: DVec3) -> &ShadowView {
        if self.views.len() == 6 {
            &self.views[cube_face(p - origin)]
        } else {
            &self.views[0]
        }
    }
}

/// The cube face a direction falls in, +X, -X, +Y, -Y, +Z, -Z as 0..6 (the shader's rule).
pub fn cube_face(d: DVec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x > 0.0 {
            0
        } else {
            1
        }
    } else if a.y >= a.z {
        if d.y > 0.0 {
            2
        } else {
            3
        }
    } else if d.z > 0.0 {
        4
    } else {
        5
    }
}

/// The axes and up vectors of the six cube faces.
const CUBE: [(DVec3, DVec3); 6] = [
    (DVec3::X, DVec3::NEG_Y),
    (DVec3::NEG_X, DVec3::NEG_Y),
    (DVec3::Y, DVec3::Z),
    (DVec3::NEG_Y, DVec3::NEG_Z),
    (DVec3::Z, DVec3::NEG_Y),
    (DVec3::NEG_Z, DVec3::NEG_Y),
];

/// The world-space corners of every object's bounding box.
fn object_corners(scene: &Scene, frame: &FrameState) -> Vec<DVec3> {
    let mut boxes: Vec<Option<(DVec3, DVec3)>> = vec![None; scene.meshes.len()];
    let mut corners = Vec::with_capacity(8 * frame.objects.len());
    for object in &frame.objects {
        let (lo, hi) = *boxes[object.mesh].get_or_insert_with(|| {
            let points = frame.mesh(&scene.meshes, object.mesh).positions.iter();
            points.fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
                let p = DVec3::from(p.map(f64::from));
                (lo.min(p), hi.max(p))
            })
        });
        if lo.x > hi.x {
            continue; // an empty mesh
        }
        for k in 0..8 {
            let pick = |bit: u32, a: f64, b: f64| if k & bit == 0 { a } else { b };
            let local = DVec3::new(pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z));
            corners.push(object.model.transform_point3(local));
        }
    }
    corners
}

/// The eight corners of the camera's view frustum, in world space.
fn frustum_corners(frame: &FrameState, aspect: f64) -> [DVec3; 8] {
    let camera = &frame.camera;
    let inverse = (camera.projection(aspect) * camera.view()).inverse();
    std::array::from_fn(|k| {
        let pick = |bit: usize, a: f64, b: f64| if k & bit == 0 { a } else { b };
        let ndc = DVec4::new(pick(1, -1.0, 1.0), pick(2, -1.0, 1.0), pick(4, 0.0, 1.0), 1.0);
        let p = inverse * ndc;
        p.truncate() / p.w
    })
}

fn bounds(points: impl Iterator<Item = DVec3>) -> (DVec3, DVec3) {
    points.fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)))
}

/// An up vector not parallel to `forward`.
fn up_for(forward: DVec3) -> DVec3 {
    if forward.y.abs() < 0.99 {
        DVec3::Y
    } else {
        DVec3::X
    }
}

/// The shadow views of every shadow-casting light of `frame`, in the order of
/// `frame.lights`; none when the scene has no objects.
pub fn shadow_views(scene: &Scene, frame: &FrameState, aspect: f64) -> Vec<LightShadow> {
    if frame.lights.iter().all(|l| l.shadow.is_none()) {
        return Vec::new();
    }
    let corners = object_corners(scene, frame);
    if corners.is_empty() {
        return Vec::new();
    }
    let mut out = Vec::new();
    for (index, light) in frame.lights.iter().enumerate() {
        let Some(settings) = light.shadow else { continue };
        let res = settings.resolution as f64;
        let views = match light.kind {
            LightType::Directional => {
                vec![directional(light.direction, &corners, frame, aspect, res)]
            }
            LightType::Spot if light.outer <= MAX_SPOT_CONE.to_radians() => {
                let half = (light.outer.tan() * (res / 2.0 + BORDER) / (res / 2.0)).atan();
                vec![perspective(light.position, light.direction, 2.0 * half, &corners, res)]
            }
            LightType::Point | LightType::Spot => {
                let half = ((res / 2.0 + BORDER) / (res / 2.0)).atan();
                CUBE.iter()
                    .map(|&(axis, _)| perspective(light.position, axis, 2.0 * half, &corners, res))
                    .collect()
            }
        };
        out.push(LightShadow { light: index, settings, views });
    }
    out
}

fn directional(
    direction: DVec3,
    corners: &[DVec3],
    frame: &FrameState,
    aspect: f64,
    res: f64,
) -> ShadowView {
    let view = DMat4::look_to_rh(DVec3::ZERO, direction, up_for(direction));
    let (lo, hi) = bounds(corners.iter().map(|&p| view.transform_point3(p)));
    // Across the light: the scene's bounds where the camera can see them.
    let (flo, fhi) =
        bounds(frustum_corners(frame, aspect).iter().map(|&p| view.transform_point3(p)));
    let (x0, x1) = (lo.x.max(flo.x), hi.x.min(fhi.x));
    let (y0, y1) = (lo.y.max(flo.y), hi.y.min(fhi.y));
    let (x0, x1, y0, y1) =
        if x0 < x1 && y0 < y1 { (x0, x1, y0, y1) } else { (lo.x, hi.x, lo.y, hi.y) };
    let side = (x1 - x0).max(y1 - y0).max(1e-9);
    let texel = side / (res - 2.0 * BORDER);
    let side = texel * res;
    // The centre snapped to whole texels, so a moving camera does not make edges crawl.
    let snap = |c: f64| (c / texel).round() * texel;
    let (cx, cy) = (snap((x0 + x1) / 2.0), snap((y0 + y1) / 2.0));
    // Along the light: everything, with a margin (the view looks down -Z).
    let margin = (hi.z - lo.z).max(side) * 0.01;
    let (near, far) = (-hi.z - margin, -lo.z + margin);
    let h = side / 2.0;
    let projection = DMat4::orthographic_rh(cx - h, cx + h, cy - h, cy + h, far, near);
    ShadowView { view_proj: projection * view, texel, perspective: false }
}

fn perspective(
    position: DVec3,
    direction: DVec3,
    fov: f64,
    corners: &[DVec3],
    res: f64,
) -> ShadowView {
    let view = DMat4::look_to_rh(position, direction, up_for(direction));
    let far = corners.iter().map(|p| p.distance(position)).fold(0.0, f64::max).max(1e-6) * 1.01;
    let near = far * 1e-4;
    let projection = DMat4::perspective_rh(fov, 1.0, far, near);
    ShadowView {
        view_proj: projection * view,
        texel: 2.0 * (fov / 2.0).tan() / res,
        perspective: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_faces_follow_the_largest_component() {
        assert_eq!(cube_face(DVec3::new(2.0, 1.0, -1.0)), 0);
        assert_eq!(cube_face(DVec3::new(-2.0, 1.0, -1.0)), 1);
        assert_eq!(cube_face(DVec3::new(0.1, 1.0, -0.5)), 2);
        assert_eq!(cube_face(DVec3::new(0.1, -1.0, -0.5)), 3);
        assert_eq!(cube_face(DVec3::new(0.1, 0.2, 0.5)), 4);
        assert_eq!(cube_face(DVec3::new(0.1, 0.2, -0.5)), 5);
        // Each face's own axis lands in the middle of its view.
        for (face, &(axis, up)) in CUBE.iter().enumerate() {
            assert_eq!(cube_face(axis), face);
            let view = DMat4::look_to_rh(DVec3::ZERO, axis, up);
            let ahead = view.transform_point3(axis);
            assert!(ahead.x.abs() < 1e-12 && ahead.y.abs() < 1e-12 && ahead.z < 0.0);
        }
    }

    #[test]
    fn reverse_depth_puts_the_light_side_at_one() {
        let corners = [DVec3::new(-1.0, -1.0, -1.0), DVec3::new(1.0, 1.0, 1.0)];
        let v = perspective(DVec3::new(0.0, 5.0, 0.0), DVec3::NEG_Y, 1.0, &corners, 512.0);
        let depth = |p: DVec3| {
            let c = v.view_proj * p.extend(1.0);
            c.z / c.w
        };
        let (near, far) = (depth(DVec3::new(0.0, 1.0, 0.0)), depth(DVec3::new(0.0, -1.0, 0.0)));
        assert!(near > far && (0.0..=1.0).contains(&far) && (0.0..=1.0).contains(&near));
        // A texel at distance 4 is 4 times the unit one.
        assert!((v.texel_at(DVec3::new(0.0, 1.0, 0.0)) - 4.0 * v.texel).abs() < 1e-12);
    }
}
