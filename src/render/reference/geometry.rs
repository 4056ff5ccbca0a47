//! The vertex stage: every mesh triangle of a frame in world space and its clipped pieces
//! on screen (the near and far planes), the camera's rays for the exact quadrics, and the
//! barycentrics a screen point has in its triangle.

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::context::SceneFrame;
use super::shading::safe_normalize;
use crate::scene::normal_matrix;

/// A vertex after the vertex stage: clip position, and its barycentric coordinates in the
/// original (unclipped) triangle.
#[derive(Clone, Copy, Debug)]
struct ClipVertex {
    clip: DVec4,
    bary: DVec3,
}

/// A triangle ready to rasterize.
#[derive(Clone, Copy, Debug)]
pub(super) struct ScreenTriangle {
    pub(super) object: u32,
    pub(super) triangle: u32,
    /// Screen positions (pixels, y down).
    pub(super) screen: [DVec2; 3],
    /// NDC depth of each vertex.
    pub(super) depth: [f64; 3],
    /// 1 / w of each vertex.
    pub(super) inv_w: [f64; 3],
    pub(super) bary: [DVec3; 3],
}

/// A frame's triangle: its object (the index in `FrameState::objects`) and its index in
/// the part of the mesh that object draws.
#[derive(Clone, Copy, Debug)]
pub(super) struct TriangleId {
    pub(super) object: u32,
    pub(super) triangle: u32,
}

/// A frame's size in pixels.
#[derive(Clone, Copy, Debug)]
pub(super) struct Size {
    pub(super) width: usize,
    pub(super) height: usize,
}

/// The world triangles of a frame (every object's in order) and where each object's
/// first one is: a screen triangle's world triangle and key, by its object and triangle.
#[derive(Clone, Copy)]
pub(super) struct Triangles<'a> {
    pub(super) world: &'a [WorldTriangle],
    pub(super) first: &'a [u32],
}

impl<'a> Triangles<'a> {
    /// The key (the index in `world`) of triangle `triangle` of object `object`.
    pub(super) fn key(&self, object: u32, triangle: u32) -> u32 {
        self.first[object as usize] + triangle
    }

    /// Screen triangle `tri`'s world triangle.
    pub(super) fn of(&self, tri: &ScreenTriangle) -> &'a WorldTriangle {
        &self.world[self.key(tri.object, tri.triangle) as usize]
    }
}

/// A world-space triangle, for shading.
pub(super) struct WorldTriangle {
    pub(super) position: [DVec3; 3],
    pub(super) normal: [DVec3; 3],
    /// Vertex colours (white where the mesh has none).
    pub(super) color: [DVec3; 3],
    /// Texture coordinates ((0, 0) where the mesh has none).
    pub(super) uv: [DVec2; 3],
}

/// Whether a world-space triangle of an object with model matrix `model` shows its front
/// to the eye: counter-clockwise seen from the eye, or clockwise where the model mirrors
/// (glTF's rule; the GPU's `front_facing` the same way, docs/shading-notes.md).
pub(super) fn faces_eye(world: &WorldTriangle, eye: DVec3, model: &DMat4) -> bool {
    let [p0, p1, p2] = world.position;
    let ccw = (p1 - p0).cross(p2 - p0).dot(eye - p0) > 0.0;
    ccw != (model.determinant() < 0.0)
}

/// Clips a polygon against the plane `dot(plane, clip) >= 0`, interpolating linearly in
/// clip space (where clipping is exact).
fn clip_polygon(polygon: &[ClipVertex], plane: DVec4) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for i in 0..polygon.len() {
        let a = polygon[i];
        let b = polygon[(i + 1) % polygon.len()];
        let (da, db) = (plane.dot(a.clip), plane.dot(b.clip));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            out.push(ClipVertex {
                clip: a.clip + (b.clip - a.clip) * t,
                bary: a.bary + (b.bary - a.bary) * t,
            });
        }
    }
    out
}

/// The edge function of `a -> b` at `p`: its signed distance from the edge times the
/// edge's length (positive to the right of the edge, y down).
pub(super) fn edge(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

/// How many triangles the reference rasterizes of `part` of `mesh`: none of an exact
/// surface's proxy.
pub(super) fn triangles_of(mesh: &crate::scene::Mesh, part: crate::scene::Part) -> u32 {
    if mesh.quadric.is_some() {
        0
    } else {
        part.triangle_count(mesh) as u32
    }
}

/// The vertex stage: every mesh triangle in world space (in object order), and its
/// clipped pieces on screen. Exact quadrics are ray cast, not rasterized: they have none.
pub(super) fn vertex_stage(
    at: SceneFrame,
    view_proj: &DMat4,
    size: Size,
) -> (Vec<WorldTriangle>, Vec<ScreenTriangle>) {
    let SceneFrame { scene, frame } = at;
    let mut world: Vec<WorldTriangle> = Vec::new();
    let mut screen: Vec<ScreenTriangle> = Vec::new();
    for (object_index, object) in frame.objects.iter().enumerate() {
        let mesh = frame.mesh(&scene.meshes, object.mesh);
        if mesh.quadric.is_some() {
            continue;
        }
        let normals = normal_matrix(&object.model);
        let position = |i: u32| {
            object.model.transform_point3(DVec3::from(mesh.positions[i as usize].map(f64::from)))
        };
        let normal = |i: u32| {
            let n = DVec3::from(mesh.normals[i as usize].map(f64::from));
            safe_normalize(normals * n, DVec3::ZERO)
        };
        let color = |i: u32| DVec3::from(mesh.color(i as usize).map(f64::from));
        let uv = |i: u32| DVec2::from(mesh.uv(i as usize).map(f64::from));
        // Triangle ids count from the object's part (the world triangles hold each
        // object's own in order).
        for (t, tri) in mesh.indices[object.part.indices(mesh)].chunks_exact(3).enumerate() {
            let p = [position(tri[0]), position(tri[1]), position(tri[2])];
            world.push(WorldTriangle {
                position: p,
                normal: [normal(tri[0]), normal(tri[1]), normal(tri[2])],
                color: [color(tri[0]), color(tri[1]), color(tri[2])],
                uv: [uv(tri[0]), uv(tri[1]), uv(tri[2])],
            });
            let id = TriangleId { object: object_index as u32, triangle: t as u32 };
            screen.extend(clipped_on_screen(p, view_proj, size, id));
        }
    }
    (world, screen)
}

/// Triangle `p` (world space) clipped to the near and far planes and put on screen: the
/// fan of screen triangles of what is left, each its piece of triangle `id`.
fn clipped_on_screen(
    p: [DVec3; 3],
    view_proj: &DMat4,
    size: Size,
    id: TriangleId,
) -> Vec<ScreenTriangle> {
    let (width, height) = (size.width as f64, size.height as f64);
    let corners = [DVec3::X, DVec3::Y, DVec3::Z];
    let polygon: Vec<ClipVertex> = (0..3)
        .map(|k| ClipVertex { clip: *view_proj * p[k].extend(1.0), bary: corners[k] })
        .collect();
    // Near: z >= 0; far: z <= w.
    let polygon = clip_polygon(&polygon, DVec4::new(0.0, 0.0, 1.0, 0.0));
    let polygon = clip_polygon(&polygon, DVec4::new(0.0, 0.0, -1.0, 1.0));
    if polygon.len() < 3 {
        return Vec::new();
    }
    let to_screen = |v: &ClipVertex| {
        let inv_w = 1.0 / v.clip.w;
        let ndc = v.clip.truncate() * inv_w;
        let s = DVec2::new((ndc.x + 1.0) * 0.5 * width, (1.0 - ndc.y) * 0.5 * height);
        (s, ndc.z, inv_w)
    };
    let first = to_screen(&polygon[0]);
    (1..polygon.len() - 1)
        .map(|k| {
            let (b, c) = (to_screen(&polygon[k]), to_screen(&polygon[k + 1]));
            ScreenTriangle {
                object: id.object,
                triangle: id.triangle,
                screen: [first.0, b.0, c.0],
                depth: [first.1, b.1, c.1],
                inv_w: [first.2, b.2, c.2],
                bary: [polygon[0].bary, polygon[k].bary, polygon[k + 1].bary],
            }
        })
        .collect()
}

/// Each object's first triangle in the world triangles, which hold every object's
/// triangles in order.
pub(super) fn first_triangles(at: SceneFrame) -> Vec<u32> {
    let SceneFrame { scene, frame } = at;
    let mut first_triangle = Vec::with_capacity(frame.objects.len());
    let mut count = 0u32;
    for object in &frame.objects {
        first_triangle.push(count);
        count += triangles_of(frame.mesh(&scene.meshes, object.mesh), object.part);
    }
    first_triangle
}

/// Perspective-correct barycentrics of the original triangle at screen point `p`, and
/// their derivatives along x and y (the analytic footprint textures are filtered over).
pub(super) fn barycentrics(tri: &ScreenTriangle, p: DVec2) -> (DVec3, DVec3, DVec3) {
    let [a, b, c] = tri.screen;
    let area = edge(a, b, c);
    let l = [edge(b, c, p) / area, edge(c, a, p) / area, edge(a, b, p) / area];
    // d edge(q, r, p) / dp = (-(r.y - q.y), r.x - q.x).
    let dl = |q: DVec2, r: DVec2| DVec2::new(-(r.y - q.y), r.x - q.x) / area;
    let dl = [dl(b, c), dl(c, a), dl(a, b)];
    let w = tri.inv_w;
    let n = tri.bary[0] * l[0] * w[0] + tri.bary[1] * l[1] * w[1] + tri.bary[2] * l[2] * w[2];
    let d = l[0] * w[0] + l[1] * w[1] + l[2] * w[2];
    let derivative = |axis: usize| {
        let dn = tri.bary[0] * dl[0][axis] * w[0]
            + tri.bary[1] * dl[1][axis] * w[1]
            + tri.bary[2] * dl[2][axis] * w[2];
        let dd = dl[0][axis] * w[0] + dl[1][axis] * w[1] + dl[2][axis] * w[2];
        (dn * d - n * dd) / (d * d)
    };
    (n / d, derivative(0), derivative(1))
}
