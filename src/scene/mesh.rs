//! Triangle meshes: the primitives scripts make (OBJ files are read in `scene/obj/`).

use std::f64::consts::PI;

use glam::DVec3;

use super::quadric::Quadric;

/// An indexed triangle mesh in object space. Normals are unit length or zero (a zero normal
/// makes the renderers fall back to the face normal, docs/shading-notes.md, "Geometry").
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub name: String,
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates, one per vertex (primitives make them; an OBJ's `vt`), or none.
    pub uvs: Vec<[f32; 2]>,
    /// Linear RGB vertex colours, one per vertex (an OBJ's `v x y z r g b`, or painted by a
    /// script), or none: then the colour is white.
    pub colors: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    /// Set on an exact sphere's or cylinder's proxy: the box the rasterizer draws, whose
    /// fragments ray-cast this quadric (docs/shading-notes.md, "Exact spheres and
    /// cylinders"). The triangles are then the box's, not the surface's.
    pub quadric: Option<Quadric>,
}

/// Which of its mesh's triangles an object draws: all of them, or a run of them. A run is
/// the triangles of one material in a mesh whose vertices several materials share (a glTF
/// mesh's primitives, an OBJ's parts), so the vertices are read, kept and uploaded once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Part {
    #[default]
    Whole,
    /// `count` triangles from triangle `first`.
    Run { first: u32, count: u32 },
}

impl Part {
    /// The range of `mesh.indices` this part draws.
    pub fn indices(self, mesh: &Mesh) -> std::ops::Range<usize> {
        match self {
            Part::Whole => 0..mesh.indices.len(),
            Part::Run { first, count } => 3 * first as usize..3 * (first + count) as usize,
        }
    }

    /// The number of triangles this part draws of `mesh`.
    pub fn triangle_count(self, mesh: &Mesh) -> usize {
        self.indices(mesh).len() / 3
    }
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub(super) fn push(&mut self, position: DVec3, normal: DVec3, uv: [f64; 2]) -> u32 {
        let index = self.positions.len() as u32;
        self.positions.push(position.as_vec3().to_array());
        self.normals.push(normal.normalize_or_zero().as_vec3().to_array());
        self.uvs.push([uv[0] as f32, uv[1] as f32]);
        index
    }

    /// The texture coordinate of vertex `i`: (0, 0) when the mesh has none.
    pub fn uv(&self, i: usize) -> [f32; 2] {
        self.uvs.get(i).copied().unwrap_or([0.0, 0.0])
    }

    /// The colour of vertex `i`: white when the mesh has none.
    pub fn color(&self, i: usize) -> [f32; 3] {
        self.colors.get(i).copied().unwrap_or([1.0, 1.0, 1.0])
    }

    /// A square of side `size` in the XZ plane, centred on the origin, normal +Y,
    /// two counter-clockwise triangles seen from above. uv: u along +X, v along -Z (seen
    /// from above with -Z ahead, the image lies upright), (0, 0) at the corner (-h, +h).
    pub fn plane(size: f64) -> Mesh {
        let h = size / 2.0;
        let mut m = Mesh { name: "plane".into(), ..Default::default() };
        for (x, z) in [(-h, -h), (-h, h), (h, h), (h, -h)] {
            m.push(DVec3::new(x, 0.0, z), DVec3::Y, [x / size + 0.5, 0.5 - z / size]);
        }
        m.indices = vec![0, 1, 2, 0, 2, 3];
        m
    }

    /// A cube of edge `size` centred on the origin, flat faces (4 vertices each). Each
    /// face's uv spans 0..1 with u x v = the face's normal, so an image is upright on the
    /// side faces and on the top one seen from the front (+Z).
    pub fn cube(size: f64) -> Mesh {
        let h = size / 2.0;
        let mut m = Mesh { name: "cube".into(), ..Default::default() };
        for normal in [DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z] {
            // Two axes spanning the face, with u x v = normal (counter-clockwise from outside).
            let u = if normal.y.abs() > 0.5 { DVec3::NEG_Z } else { DVec3::Y }.cross(normal);
            let v = normal.cross(u);
            let base = m.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.push(
                    (normal + u * su + v * sv) * h,
                    normal,
                    [(su + 1.0) / 2.0, (sv + 1.0) / 2.0],
                );
            }
            m.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        m
    }

    /// A UV sphere with `segments` around +Y and `rings` from pole to pole, smooth normals.
    /// The vertex grid and winding are those of bench-scene.md (three.js SphereGeometry):
    /// `position = r * (-cos(phi) sin(theta), cos(theta), sin(phi) sin(theta))`, with the
    /// degenerate triangle at each pole left out.
    pub fn sphere(radius: f64, segments: u32, rings: u32) -> Mesh {
        let mut m = Mesh { name: "sphere".into(), ..Default::default() };
        for iy in 0..=rings {
            let theta = PI * iy as f64 / rings as f64;
            for ix in 0..=segments {
                let phi = 2.0 * PI * ix as f64 / segments as f64;
                let n = DVec3::new(-phi.cos() * theta.sin(), theta.cos(), phi.sin() * theta.sin());
                // v = 1 at the top pole, 0 at the bottom: an equirectangular image upright.
                let v = 1.0 - iy as f64 / rings as f64;
                m.push(n * radius, n, [ix as f64 / segments as f64, v]);
            }
        }
        let row = segments + 1;
        for iy in 0..rings {
            for ix in 0..segments {
                let a = iy * row + ix + 1;
                let b = iy * row + ix;
                let c = (iy + 1) * row + ix;
                let d = (iy + 1) * row + ix + 1;
                if iy != 0 {
                    m.indices.extend([a, b, d]);
                }
                if iy != rings - 1 {
                    m.indices.extend([b, c, d]);
                }
            }
        }
        m
    }

    /// A cylinder of `radius` and `height` along +Y, centred on the origin: a smooth side
    /// and two flat caps. uv: the side's u goes round +Y from +Z, v from the bottom (0) to
    /// the top (1); the caps are planar, as the plane's.
    pub fn cylinder(radius: f64, height: f64, segments: u32) -> Mesh {
        let mut m = Mesh { name: "cylinder".into(), ..Default::default() };
        let h = height / 2.0;
        let around = |i: u32| {
            let phi = 2.0 * PI * i as f64 / segments as f64;
            DVec3::new(phi.sin(), 0.0, phi.cos())
        };
        // Side: a column of two vertices per segment boundary.
        for i in 0..=segments {
            let n = around(i);
            let u = i as f64 / segments as f64;
            m.push(n * radius + DVec3::Y * h, n, [u, 1.0]);
            m.push(n * radius - DVec3::Y * h, n, [u, 0.0]);
        }
        for i in 0..segments {
            let (top0, bottom0, top1, bottom1) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
            m.indices.extend([top0, bottom0, bottom1, top0, bottom1, top1]);
        }
        // Caps: a centre and a ring each.
        for (y, normal) in [(h, DVec3::Y), (-h, DVec3::NEG_Y)] {
            let centre = m.push(DVec3::Y * y, normal, [0.5, 0.5]);
            for i in 0..=segments {
                let a = around(i);
                // u along +X; v along -Z on the top cap, +Z on the bottom (u x v = normal).
                let v = 0.5 - normal.y * a.z / 2.0;
                m.push(a * radius + DVec3::Y * y, normal, [0.5 + a.x / 2.0, v]);
            }
            for i in 0..segments {
                let (p, q) = (centre + 1 + i, centre + 2 + i);
                if normal.y > 0.0 {
                    m.indices.extend([centre, p, q]);
                } else {
                    m.indices.extend([centre, q, p]);
                }
            }
        }
        m
    }

    /// The proxy the rasterizer draws for an exact quadric: the box around it (so every pixel the
    /// quadric covers is covered by the box), marked with the quadric it stands for.
    pub fn proxy(quadric: Quadric) -> Mesh {
        let h = quadric.half_extent();
        let mut m = Self::cube(2.0);
        for p in &mut m.positions {
            *p = [p[0] * h.x as f32, p[1] * h.y as f32, p[2] * h.z as f32];
        }
        m.name = match quadric {
            Quadric::Sphere { .. } => "exact sphere".into(),
            Quadric::Cylinder { .. } => "exact cylinder".into(),
        };
        m.quadric = Some(quadric);
        m
    }

    /// The faceted mesh of an exact quadric's surface at the default tessellation (what `paint`
    /// colours: it needs vertices).
    pub fn faceted(quadric: Quadric) -> Mesh {
        match quadric {
            Quadric::Sphere { radius } => Self::sphere(radius, 32, 16),
            Quadric::Cylinder { radius, height } => Self::cylinder(radius, height, 32),
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    /// Every triangle's winding agrees with its vertex normals (counter-clockwise seen
    /// from the side the normals point to).
    fn assert_outward_winding(m: &Mesh) {
        for tri in m.indices.chunks_exact(3) {
            let p = |i: u32| DVec3::from(m.positions[i as usize].map(f64::from));
            let n = |i: u32| DVec3::from(m.normals[i as usize].map(f64::from));
            let face = (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0]));
            let normal = n(tri[0]) + n(tri[1]) + n(tri[2]);
            assert!(face.dot(normal) > 0.0, "{} triangle {tri:?} winds inward", m.name);
        }
    }

    #[test]
    fn sphere_matches_the_bench_scene_counts() {
        let m = Mesh::sphere(0.4, 64, 32);
        assert_eq!(m.positions.len(), 2145);
        assert_eq!(m.triangle_count(), 3968);
        assert_outward_winding(&m);
        for p in &m.positions {
            assert!((DVec3::from(p.map(f64::from)).length() - 0.4).abs() < 1e-6);
        }
    }

    /// Every triangle's texture frame agrees with its normal: the directions of growing u
    /// and growing v across it, crossed, point outwards (an image lies upright, unmirrored).
    fn assert_upright_uvs(m: &Mesh) {
        for tri in m.indices.chunks_exact(3) {
            let p = |i: u32| DVec3::from(m.positions[i as usize].map(f64::from));
            let uv = |i: u32| m.uvs[i as usize].map(f64::from);
            let (e1, e2) = (p(tri[1]) - p(tri[0]), p(tri[2]) - p(tri[0]));
            let (a, b, c) = (uv(tri[0]), uv(tri[1]), uv(tri[2]));
            let (du1, dv1, du2, dv2) = (b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
            let det = du1 * dv2 - du2 * dv1;
            if det.abs() < 1e-12 {
                continue;
            }
            // dP/du and dP/dv from the two edges.
            let dp_du = (e1 * dv2 - e2 * dv1) / det;
            let dp_dv = (e2 * du1 - e1 * du2) / det;
            let n = DVec3::from(m.normals[tri[0] as usize].map(f64::from));
            assert!(dp_du.cross(dp_dv).dot(n) > 0.0, "{} triangle {tri:?}: uvs mirrored", m.name);
        }
    }

    #[test]
    fn primitive_uvs_are_upright_with_v_up() {
        assert_upright_uvs(&Mesh::plane(2.0));
        assert_upright_uvs(&Mesh::cube(1.0));
        assert_upright_uvs(&Mesh::sphere(1.0, 16, 8));
        assert_upright_uvs(&Mesh::cylinder(0.5, 2.0, 12));
        // v = 1 at the top: the sphere's north pole, the cylinder's top rim, the plane's far edge.
        let sphere = Mesh::sphere(1.0, 16, 8);
        assert_eq!(sphere.uvs[0][1], 1.0);
        assert!(sphere.positions[0][1] > 0.99);
        let plane = Mesh::plane(2.0);
        let far = plane.positions.iter().position(|p| p[0] < 0.0 && p[2] < 0.0).unwrap();
        assert_eq!(plane.uvs[far], [0.0, 1.0]);
    }

    #[test]
    fn primitives_wind_counter_clockwise_seen_from_outside() {
        assert_outward_winding(&Mesh::plane(2.0));
        assert_outward_winding(&Mesh::cube(1.0));
        assert_outward_winding(&Mesh::cylinder(0.5, 2.0, 12));
        assert_eq!(Mesh::cube(1.0).triangle_count(), 12);
    }

    #[test]
    fn the_sphere_uv_is_that_of_the_mesh_vertices() {
        let m = Mesh::sphere(1.0, 8, 4);
        for (p, uv) in m.positions.iter().zip(&m.uvs) {
            let n = DVec3::from(p.map(f64::from)).normalize();
            // Off the poles and the seam (u = 0 and u = 1 are the same point).
            if n.y.abs() > 0.99 || uv[0] == 1.0 {
                continue;
            }
            let got = crate::scene::quadric::sphere_uv(n);
            assert!((got.x - uv[0] as f64).abs() < 1e-6, "{n} {got} {uv:?}");
            assert!((got.y - uv[1] as f64).abs() < 1e-6, "{n} {got} {uv:?}");
        }
    }

    #[test]
    fn the_cylinder_uv_is_that_of_the_mesh_vertices() {
        let c = Quadric::Cylinder { radius: 0.5, height: 2.0 };
        // Off the seam, where u = 1 is u = 0.
        let m = Mesh::cylinder(0.5, 2.0, 8);
        for ((p, n), uv) in m.positions.iter().zip(&m.normals).zip(&m.uvs) {
            let (p, n) = (DVec3::from(p.map(f64::from)), DVec3::from(n.map(f64::from)));
            if uv[0] == 1.0 {
                continue;
            }
            let got = c.uv_at(p, n);
            assert!((got - DVec2::new(uv[0] as f64, uv[1] as f64)).length() < 1e-6, "{p} {got}");
        }
    }

    #[test]
    fn the_proxy_box_holds_the_surface() {
        for q in [Quadric::Sphere { radius: 0.7 }, Quadric::Cylinder { radius: 0.3, height: 2.0 }] {
            let proxy = Mesh::proxy(q);
            let h = q.half_extent();
            let max = proxy
                .positions
                .iter()
                .fold(DVec3::ZERO, |m, p| m.max(DVec3::from(p.map(f64::from)).abs()));
            assert!(max.abs_diff_eq(h, 1e-6), "{max} {h}");
            assert_eq!(proxy.quadric, Some(q));
        }
    }
}
