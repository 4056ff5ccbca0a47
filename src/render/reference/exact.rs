//! Exact spheres and cylinders in the reference: each sample's view ray intersected with the
//! true quadric in f64, in the quadric's own coordinates (so any transform is exact), and
//! the shadow rays tested against the casting ones.

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::geometry::Size;
use crate::scene::QuadricHit as Hit;
use crate::scene::{FrameState, Quadric, Scene};

/// An exact object of the frame, with what ray casting it needs.
#[derive(Clone)]
pub(super) struct Exact {
    /// Its index in `FrameState::objects`.
    pub object: u32,
    pub quadric: Quadric,
    pub model: DMat4,
    /// World to the quadric's own coordinates.
    to_local: DMat4,
    /// The pixels it may cover: columns `x.0..x.1`, rows `y.0..y.1`.
    pub x: (usize, usize),
    pub y: (usize, usize),
}

/// Where a sample's ray meets an exact object: the hit in the quadric's coordinates, the
/// world point and its depth (NDC z, 0 at the near plane).
pub(super) struct ExactHit {
    pub hit: Hit,
    pub position: DVec3,
    pub depth: f64,
}

/// The camera's rays: from the eye through a screen point (pixels, y down).
pub(super) struct Rays {
    pub(super) eye: DVec3,
    pub(super) view_proj: DMat4,
    pub(super) inverse: DMat4,
    pub(super) size: DVec2,
}

/// How far from a sample (in pixels) the reference looks for a change in what its ray
/// meets: far more than the GPU's f32 ray is off by, far less than a pixel.
const GRAZING_PIXELS: f64 = 1.0 / 128.0;

impl Rays {
    /// Whether the rays a hair from screen point `p` meet `e` otherwise than the ray through
    /// `p`: one misses where it hits (a silhouette the ray grazes), or meets it with another
    /// normal (the rim between a cylinder's side and cap). There f32 may land on the other
    /// side, so the sample counts as near a discontinuity (docs/accuracy.md).
    pub(super) fn grazing(&self, e: &Exact, p: DVec2) -> bool {
        let here = self.hit(e, p).map(|h| h.hit.normal);
        [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)].iter().any(|&(dx, dy)| {
            let there = self.hit(e, p + GRAZING_PIXELS * DVec2::new(dx, dy)).map(|h| h.hit.normal);
            match (here, there) {
                (Some(a), Some(b)) => a.dot(b) < 1.0 - 1e-3,
                (a, b) => a.is_some() != b.is_some(),
            }
        })
    }

    pub(super) fn hit(&self, e: &Exact, p: DVec2) -> Option<ExactHit> {
        e.hit(self.eye, self.through(p), &self.view_proj)
    }

    /// The world point on the near plane that screen point `p`'s ray passes through.
    pub(super) fn through(&self, p: DVec2) -> DVec3 {
        let ndc = DVec3::new(2.0 * p.x / self.size.x - 1.0, 1.0 - 2.0 * p.y / self.size.y, 0.0);
        self.inverse.project_point3(ndc)
    }
}

/// The frame's exact objects. One whose transform cannot be inverted (a scale of zero on
/// some axis) is left out: it has no volume to meet a ray, the same on the GPU.
pub(super) fn exact_objects(
    scene: &Scene,
    frame: &FrameState,
    view_proj: &DMat4,
    size: Size,
) -> Vec<Exact> {
    let mut out = Vec::new();
    for (i, object) in frame.objects.iter().enumerate() {
        let Some(quadric) = scene.meshes[object.mesh].quadric else { continue };
        let to_local = object.model.inverse();
        if object.model.determinant() == 0.0 || !to_local.is_finite() {
            continue;
        }
        let (x, y) = screen_bounds(quadric, &object.model, view_proj, size);
        out.push(Exact { object: i as u32, quadric, model: object.model, to_local, x, y });
    }
    out
}

/// The pixels the quadric's box may cover: its corners' screen bounds widened by a pixel,
/// or the whole image when a corner is not in front of the camera.
fn screen_bounds(
    quadric: Quadric,
    model: &DMat4,
    view_proj: &DMat4,
    size: Size,
) -> ((usize, usize), (usize, usize)) {
    let (w, h) = (size.width, size.height);
    let e = quadric.half_extent();
    let (mut lo, mut hi) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
    for k in 0..8 {
        let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
        let corner = DVec3::new(e.x * sign(1), e.y * sign(2), e.z * sign(4));
        let clip: DVec4 = *view_proj * model.transform_point3(corner).extend(1.0);
        if clip.w <= 0.0 || clip.z < 0.0 {
            return ((0, w), (0, h));
        }
        let ndc = clip.truncate() / clip.w;
        let s = DVec2::new((ndc.x + 1.0) * 0.5 * w as f64, (1.0 - ndc.y) * 0.5 * h as f64);
        (lo, hi) = (lo.min(s), hi.max(s));
    }
    let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
    (
        (clamp((lo.x - 1.0).floor(), w), clamp((hi.x + 1.0).ceil(), w)),
        (clamp((lo.y - 1.0).floor(), h), clamp((hi.y + 1.0).ceil(), h)),
    )
}

impl Exact {
    /// The first hit of the ray from `eye` through world point `through` that lies between
    /// the near and far planes: the front of the surface, or its inside where the near
    /// plane cuts it or the camera is within it.
    pub fn hit(&self, eye: DVec3, through: DVec3, view_proj: &DMat4) -> Option<ExactHit> {
        let d = through - eye;
        let origin = self.to_local.transform_point3(eye);
        let direction = self.to_local.transform_vector3(d);
        self.quadric.hits(origin, direction).iter().find_map(|&hit| {
            let position = eye + hit.t * d;
            let clip = *view_proj * position.extend(1.0);
            let depth = clip.z / clip.w;
            (clip.w > 0.0 && (0.0..=1.0).contains(&depth)).then_some(ExactHit {
                hit,
                position,
                depth,
            })
        })
    }

    /// The screen derivatives of the uv at `hit`, the hit of the ray from `eye` through
    /// `through(p)` (`through` maps a screen point to a world point on its ray): the rays a
    /// thousandth of a pixel to each side met with the hit's tangent plane (the first-order
    /// footprint of the pixel on the surface), their uvs differenced centrally, u across the
    /// seam the short way. Independent of the GPU's way to the same quantity (the ray
    /// differential through the uv map's analytic derivatives, shaders/quadric.wgsl).
    pub fn uv_footprint(
        &self,
        eye: DVec3,
        through: impl Fn(DVec2) -> DVec3,
        p: DVec2,
        hit: &ExactHit,
    ) -> (DVec2, DVec2) {
        const H: f64 = 1e-3;
        let origin = self.to_local.transform_point3(eye);
        let at = self.to_local.transform_point3(hit.position);
        let normal = hit.hit.normal;
        let uv = |q: DVec2| {
            let d = self.to_local.transform_vector3(through(q) - eye);
            let s = (at - origin).dot(normal) / d.dot(normal);
            self.quadric.uv_at(origin + s * d, normal)
        };
        let derivative = |step: DVec2| {
            let mut d = uv(p + step) - uv(p - step);
            d.x -= d.x.round();
            d / (2.0 * H)
        };
        (derivative(DVec2::new(H, 0.0)), derivative(DVec2::new(0.0, H)))
    }

    /// Whether the segment `p + t l`, `t_min < t < t_max`, meets the surface.
    pub fn blocks(&self, p: DVec3, l: DVec3, t_min: f64, t_max: f64) -> bool {
        let origin = self.to_local.transform_point3(p);
        let direction = self.to_local.transform_vector3(l);
        self.quadric.hits(origin, direction).iter().any(|h| h.t > t_min && h.t < t_max)
    }
}
