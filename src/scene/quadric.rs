//! Exact curved surfaces: spheres and cylinders drawn as the true quadric rather than a mesh
//! (docs/shading-notes.md, "Exact spheres and cylinders"). The GPU ray-casts them in the
//! fragment shader on a proxy (its box, of which the renderer draws what faces the eye, or
//! a sphere's screen-space quad); the reference intersects the same surfaces in f64 here.

use std::f64::consts::PI;

use glam::{DVec2, DVec3};

/// A quadric in its object's own coordinates, centred on the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quadric {
    Sphere {
        radius: f64,
    },
    /// Along +Y, from `-height / 2` to `height / 2`, with flat caps.
    Cylinder {
        radius: f64,
        height: f64,
    },
}

/// Where a ray meets a quadric: its parameter, the unit outward normal and the texture
/// coordinate there, all in the quadric's own coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f64,
    pub normal: DVec3,
    pub uv: DVec2,
}

impl Quadric {
    /// Half the extent of the box around it, along each local axis.
    pub fn half_extent(&self) -> DVec3 {
        match *self {
            Quadric::Sphere { radius } => DVec3::splat(radius),
            Quadric::Cylinder { radius, height } => DVec3::new(radius, height / 2.0, radius),
        }
    }

    /// The uv of point `p` on (or beside) the surface, in the map of the part whose unit
    /// normal is `normal` there: [`sphere_uv`] on a sphere; on a cylinder u around +Y from +Z
    /// towards +X and v from the bottom (0) to the top (1) on its side, u along +X and v
    /// along -Z (top) or +Z (bottom) on its caps, as [`Mesh::cylinder`]'s vertices.
    pub fn uv_at(&self, p: DVec3, normal: DVec3) -> DVec2 {
        match *self {
            Quadric::Sphere { .. } => sphere_uv(p.normalize_or(DVec3::Y)),
            Quadric::Cylinder { radius, .. } if normal.y.abs() > 0.5 => {
                let sign = normal.y.signum();
                DVec2::new(0.5 + p.x / (2.0 * radius), 0.5 - sign * p.z / (2.0 * radius))
            }
            Quadric::Cylinder { height, .. } => {
                let u = p.x.atan2(p.z).rem_euclid(2.0 * PI) / (2.0 * PI);
                DVec2::new(u, (p.y + height / 2.0) / height)
            }
        }
    }

    /// The hits of the ray `origin + t * direction` with the surface, nearest first (at most
    /// two: a ray through a convex surface enters once and leaves once). `direction` need not
    /// be unit length. No allocation: the reference calls this for every sample.
    pub fn hits(&self, origin: DVec3, direction: DVec3) -> Hits {
        let mut hits = match *self {
            Quadric::Sphere { radius } => sphere_hits(radius, origin, direction),
            Quadric::Cylinder { radius, height } => {
                cylinder_hits(radius, height, origin, direction)
            }
        };
        hits.hits[..hits.len].sort_by(|a, b| a.t.total_cmp(&b.t));
        hits
    }
}

/// The hits of one ray, at most four candidates (a cylinder's side twice and its caps; a
/// ray through its rim meets both), read as a slice.
#[derive(Clone, Copy, Debug)]
pub struct Hits {
    hits: [Hit; 4],
    len: usize,
}

impl Hits {
    fn new() -> Self {
        let none = Hit { t: 0.0, normal: DVec3::ZERO, uv: DVec2::ZERO };
        Hits { hits: [none; 4], len: 0 }
    }

    fn push(&mut self, hit: Hit) {
        self.hits[self.len] = hit;
        self.len += 1;
    }
}

impl std::ops::Deref for Hits {
    type Target = [Hit];

    fn deref(&self) -> &[Hit] {
        &self.hits[..self.len]
    }
}

/// The roots of `a t^2 + 2 b t + c = 0`, smaller first, computed without cancellation.
fn roots(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let discriminant = b * b - a * c;
    if a == 0.0 || discriminant < 0.0 || !discriminant.is_finite() {
        return None;
    }
    let q = -(b + b.signum() * discriminant.sqrt());
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some((t0.min(t1), t0.max(t1)))
}

/// A sphere's uv at unit normal `n`: that of [`Mesh::sphere`]'s vertices, u around +Y from
/// -X towards +Z, v from the bottom pole (0) to the top (1).
pub fn sphere_uv(n: DVec3) -> DVec2 {
    let phi = n.z.atan2(-n.x).rem_euclid(2.0 * PI);
    DVec2::new(phi / (2.0 * PI), 1.0 - n.y.clamp(-1.0, 1.0).acos() / PI)
}

fn sphere_hits(radius: f64, o: DVec3, d: DVec3) -> Hits {
    let mut hits = Hits::new();
    if let Some((t0, t1)) = roots(d.dot(d), o.dot(d), o.dot(o) - radius * radius) {
        for t in [t0, t1] {
            let normal = ((o + t * d) / radius).normalize_or(DVec3::Y);
            hits.push(Hit { t, normal, uv: sphere_uv(normal) });
        }
    }
    hits
}

fn cylinder_hits(radius: f64, height: f64, o: DVec3, d: DVec3) -> Hits {
    let h = height / 2.0;
    let mut hits = Hits::new();
    // The side: x^2 + z^2 = r^2 with |y| <= h.
    let (o2, d2) = (DVec2::new(o.x, o.z), DVec2::new(d.x, d.z));
    if let Some((t0, t1)) = roots(d2.dot(d2), o2.dot(d2), o2.dot(o2) - radius * radius) {
        for t in [t0, t1] {
            let p = o + t * d;
            if p.y.abs() <= h {
                let normal = DVec3::new(p.x, 0.0, p.z).normalize_or(DVec3::Z);
                let uv = Quadric::Cylinder { radius, height }.uv_at(p, normal);
                hits.push(Hit { t, normal, uv });
            }
        }
    }
    // The caps: y = +-h with x^2 + z^2 <= r^2.
    if d.y != 0.0 {
        for (y, sign) in [(h, 1.0), (-h, -1.0)] {
            let t = (y - o.y) / d.y;
            let p = o + t * d;
            if p.x * p.x + p.z * p.z <= radius * radius {
                let normal = DVec3::Y * sign;
                let uv = Quadric::Cylinder { radius, height }.uv_at(p, normal);
                hits.push(Hit { t, normal, uv });
            }
        }
    }
    hits
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_through_the_centre_enters_and_leaves_at_the_radius() {
        let s = Quadric::Sphere { radius: 2.0 };
        let hits = s.hits(DVec3::new(0.0, 0.0, 10.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(hits.len(), 2);
        assert!((hits[0].t - 8.0).abs() < 1e-12 && (hits[1].t - 12.0).abs() < 1e-12);
        assert!(hits[0].normal.abs_diff_eq(DVec3::Z, 1e-12));
        // From inside, one hit behind (t < 0) and one ahead.
        let hits = s.hits(DVec3::ZERO, DVec3::X);
        assert!((hits[0].t + 2.0).abs() < 1e-12 && (hits[1].t - 2.0).abs() < 1e-12);
        assert!(s.hits(DVec3::new(0.0, 2.5, 10.0), DVec3::NEG_Z).is_empty());
    }

    #[test]
    fn a_cylinder_is_hit_on_its_side_and_on_its_caps() {
        let c = Quadric::Cylinder { radius: 1.0, height: 2.0 };
        // Edge-on through the middle: the side twice.
        let hits = c.hits(DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z);
        assert_eq!(hits.len(), 2);
        assert!((hits[0].t - 4.0).abs() < 1e-12 && hits[0].normal.abs_diff_eq(DVec3::Z, 1e-12));
        assert!((hits[0].uv.y - 0.5).abs() < 1e-12 && hits[0].uv.x.abs() < 1e-12);
        // End-on down the axis: the top cap, then the bottom one.
        let hits = c.hits(DVec3::new(0.2, 5.0, 0.0), DVec3::NEG_Y);
        assert_eq!(hits.len(), 2);
        assert!((hits[0].t - 4.0).abs() < 1e-12 && hits[0].normal == DVec3::Y);
        assert!((hits[1].t - 6.0).abs() < 1e-12 && hits[1].normal == DVec3::NEG_Y);
        assert!((hits[0].uv - DVec2::new(0.6, 0.5)).length() < 1e-12);
        // Above the top, beside the axis: a miss.
        assert!(c.hits(DVec3::new(0.0, 1.5, 5.0), DVec3::NEG_Z).is_empty());
    }

    #[test]
    fn uv_at_follows_the_documented_maps_on_and_beside_the_surface() {
        let close = |a: DVec2, b: (f64, f64)| (a - DVec2::new(b.0, b.1)).length() < 1e-12;
        let s = Quadric::Sphere { radius: 2.0 };
        // u around +Y from -X (0) towards +Z (0.25); v from the bottom pole (0) to the top.
        assert!(close(s.uv_at(DVec3::new(-2.0, 0.0, 0.0), DVec3::NEG_X), (0.0, 0.5)));
        assert!(close(s.uv_at(DVec3::new(0.0, 0.0, 2.0), DVec3::Z), (0.25, 0.5)));
        assert!(close(s.uv_at(DVec3::new(2.0, 0.0, 0.0), DVec3::X), (0.5, 0.5)));
        assert!((s.uv_at(DVec3::new(0.0, 2.0, 0.0), DVec3::Y).y - 1.0).abs() < 1e-12);
        // Beside the surface (the reference's tangent-plane points): the uv along the ray
        // from the centre.
        assert!(close(s.uv_at(DVec3::new(0.0, 0.0, 3.0), DVec3::Z), (0.25, 0.5)));
        let c = Quadric::Cylinder { radius: 0.5, height: 2.0 };
        // Side: u from +Z (0) towards +X (0.25), v from the bottom (0) to the top (1).
        assert!(close(c.uv_at(DVec3::new(0.0, 0.0, 0.5), DVec3::Z), (0.0, 0.5)));
        assert!(close(c.uv_at(DVec3::new(0.5, 1.0, 0.0), DVec3::X), (0.25, 1.0)));
        // Caps: u along +X, v along -Z on the top and +Z on the bottom.
        assert!(close(c.uv_at(DVec3::new(0.25, 1.0, 0.0), DVec3::Y), (0.75, 0.5)));
        assert!(close(c.uv_at(DVec3::new(0.0, -1.0, 0.25), DVec3::NEG_Y), (0.5, 0.75)));
        assert!(close(c.uv_at(DVec3::new(0.0, 1.0, 0.25), DVec3::Y), (0.5, 0.25)));
    }
}
