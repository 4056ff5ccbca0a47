// Exact spheres and cylinders (docs/shading-notes.md, "Exact spheres and cylinders"),
// shared by the shading pass and the shadow-map pass; footlight appends it to both shaders
// (and to a user's copy of the main one), so it depends on nothing in them.
//
// A ray `origin + t * direction`, in the quadric's own coordinates, meets a sphere of radius
// `size.x`, or (`cylinder`) a cylinder along +Y of radius `size.x` and half height `size.y`
// with flat caps. The hit kept is the nearest whose point `to_clip` puts between the near
// and far planes: the front of the surface, or its inside where the near plane cuts it.
// Branch-free (`select`), so nothing branches on the object's uniform values.

struct QuadricHit {
    hit: bool,
    t: f32,
    // Unit outward normal and texture coordinate at the hit, in the quadric's coordinates.
    normal: vec3<f32>,
    uv: vec2<f32>,
};

const QUADRIC_PI: f32 = 3.14159265358979;

fn quadric_normalize(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let length2 = dot(v, v);
    return select(fallback, v * inverseSqrt(max(length2, 1e-30)), length2 > 1e-30);
}

// The roots of a t^2 + 2 b t + c = 0, smaller first, without cancellation; `ok` false where
// there are none.
struct QuadricRoots {
    ok: bool,
    t0: f32,
    t1: f32,
};

fn quadric_roots(a: f32, b: f32, c: f32) -> QuadricRoots {
    let discriminant = b * b - a * c;
    let q = -(b + select(-1.0, 1.0, b >= 0.0) * sqrt(max(discriminant, 0.0)));
    let ta = q / a;
    let tb = select(c / q, ta, q == 0.0);
    var r: QuadricRoots;
    r.ok = (discriminant >= 0.0) & (a > 0.0);
    r.t0 = min(ta, tb);
    r.t1 = max(ta, tb);
    return r;
}

// `best`, or the candidate at `t` where it is on the surface, in the depth range and nearer.
fn quadric_consider(best: QuadricHit, on_surface: bool, t: f32, normal: vec3<f32>, uv: vec2<f32>,
                    origin: vec3<f32>, direction: vec3<f32>, to_clip: mat4x4<f32>) -> QuadricHit {
    let clip = to_clip * vec4<f32>(origin + t * direction, 1.0);
    let in_range = (clip.w > 0.0) & (clip.z >= 0.0) & (clip.z <= clip.w);
    let take = on_surface & in_range & (!best.hit | (t < best.t));
    var out: QuadricHit;
    out.hit = best.hit | take;
    out.t = select(best.t, t, take);
    out.normal = select(best.normal, normal, take);
    out.uv = select(best.uv, uv, take);
    return out;
}

// u around +Y (from -X towards +Z on a sphere, from +Z towards +X on a cylinder's side),
// in [0, 1).
fn quadric_turn(y: f32, x: f32) -> f32 {
    let a = atan2(y, x);
    return select(a, a + 2.0 * QUADRIC_PI, a < 0.0) / (2.0 * QUADRIC_PI);
}

fn quadric_hit(cylinder: bool, size: vec2<f32>, origin: vec3<f32>, direction: vec3<f32>,
               to_clip: mat4x4<f32>) -> QuadricHit {
    let r = size.x;
    let h = size.y;
    var best: QuadricHit;
    best.hit = false;
    best.t = 0.0;
    best.normal = vec3<f32>(0.0, 1.0, 0.0);
    best.uv = vec2<f32>(0.0);
    // The sphere, or the cylinder's side (the same equation in x and z alone).
    let o = select(origin, vec3<f32>(origin.x, 0.0, origin.z), cylinder);
    let d = select(direction, vec3<f32>(direction.x, 0.0, direction.z), cylinder);
    let roots = quadric_roots(dot(d, d), dot(o, d), dot(o, o) - r * r);
    for (var k = 0u; k < 2u; k++) {
        let t = select(roots.t1, roots.t0, k == 0u);
        let p = origin + t * direction;
        let side = quadric_normalize(vec3<f32>(p.x, 0.0, p.z), vec3<f32>(0.0, 0.0, 1.0));
        let round = quadric_normalize(p, vec3<f32>(0.0, 1.0, 0.0));
        let normal = select(round, side, cylinder);
        let sphere_uv = vec2<f32>(quadric_turn(round.z, -round.x),
                                  1.0 - acos(clamp(round.y, -1.0, 1.0)) / QUADRIC_PI);
        let side_uv = vec2<f32>(quadric_turn(side.x, side.z), (p.y + h) / (2.0 * h));
        let on = roots.ok & (!cylinder | (abs(p.y) <= h));
        best = quadric_consider(best, on, t, normal, select(sphere_uv, side_uv, cylinder),
                                origin, direction, to_clip);
    }
    // The cylinder's caps, at y = +h and y = -h.
    for (var k = 0u; k < 2u; k++) {
        let sign = select(-1.0, 1.0, k == 0u);
        let t = (sign * h - origin.y) / direction.y;
        let p = origin + t * direction;
        let on = cylinder & (direction.y != 0.0) & (p.x * p.x + p.z * p.z <= r * r);
        let uv = vec2<f32>(0.5 + p.x / (2.0 * r), 0.5 - sign * p.z / (2.0 * r));
        best = quadric_consider(best, on, t, vec3<f32>(0.0, sign, 0.0), uv, origin, direction,
                                to_clip);
    }
    return best;
}

// The screen derivatives of the uv at the hit `p` (unit normal `normal`) of the ray
// `eye + t_eye * direction`, for ray directions that change by `dd_dx` and `dd_dy` from one
// pixel to the next: the ray differential carried to the surface's tangent plane, then
// through the uv map's own derivatives. (du/dx, dv/dx, du/dy, dv/dy): finite, and large where
// the map is singular (a sphere's poles) or the ray grazes the surface.
fn quadric_uv_gradient(cylinder: bool, size: vec2<f32>, p: vec3<f32>, normal: vec3<f32>,
                       direction: vec3<f32>, t_eye: f32, dd_dx: vec3<f32>,
                       dd_dy: vec3<f32>) -> vec4<f32> {
    let facing = dot(direction, normal);
    let safe_facing = select(facing, select(-1e-20, 1e-20, facing >= 0.0), abs(facing) < 1e-20);
    let dp_dx = t_eye * (dd_dx - (dot(dd_dx, normal) / safe_facing) * direction);
    let dp_dy = t_eye * (dd_dy - (dot(dd_dy, normal) / safe_facing) * direction);
    let g = vec4<f32>(quadric_duv(cylinder, size, p, normal, dp_dx),
                      quadric_duv(cylinder, size, p, normal, dp_dy));
    return clamp(g, vec4<f32>(-1e18), vec4<f32>(1e18));
}

// How the uv changes for a step `dp` along the surface at `p`.
fn quadric_duv(cylinder: bool, size: vec2<f32>, p: vec3<f32>, normal: vec3<f32>,
               dp: vec3<f32>) -> vec2<f32> {
    let ring2 = max(p.x * p.x + p.z * p.z, 1e-30);
    // u around +Y is the same angle's on the sphere and on the cylinder's side.
    let du_around = (p.z * dp.x - p.x * dp.z) / (2.0 * QUADRIC_PI * ring2);
    let sphere = vec2<f32>(du_around, dp.y / (QUADRIC_PI * sqrt(ring2)));
    let side = vec2<f32>(du_around, dp.y / (2.0 * size.y));
    let cap = vec2<f32>(dp.x, -normal.y * dp.z) / (2.0 * size.x);
    return select(sphere, select(side, cap, abs(normal.y) > 0.5), cylinder);
}
