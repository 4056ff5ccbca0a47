// footlight's Phong shader: per-fragment lighting exactly as the shading model defines it
// (docs/shading-notes.md), one function per light type, like the
// local-illumination practical it comes from.
//
// Positions are camera-relative (the host subtracts the camera position in f64 before
// upload), so the eye is the origin and objects far from the world origin keep their
// precision.
//
// Bind groups: 0 frame + lights, 1 material (and its maps), 2 object.

struct Frame {
    view_proj: mat4x4<f32>,
    // Unused (the eye is the origin); keeps the layout of older copies of this shader.
    _reserved: vec3<f32>,
    directional_count: u32,
    scene_ambient: vec3<f32>,
    point_count: u32,
    spot_count: u32,
    time: f32,
    // Tiles across the image, for the light lists (TILED).
    tiles_x: u32,
    _pad: u32,
};

// Lights are stored directional first, then point, then spot.
struct Light {
    position: vec3<f32>,
    cos_inner: f32,
    // Unit vector the light travels along.
    direction: vec3<f32>,
    cos_outer: f32,
    ambient: vec3<f32>,
    kc: f32,
    diffuse: vec3<f32>,
    kl: f32,
    specular: vec3<f32>,
    kq: f32,
    // Shadows (docs/shading-notes.md, "Shadows"): the light's first view in
    // `shadow_views`, how many (6: a cube's faces, +X -X +Y -Y +Z -Z), and its biases in
    // texels of its map.
    shadow_view: u32,
    shadow_faces: u32,
    shadow_constant: f32,
    shadow_slope: f32,
    // 1 / range, 0 without a range (docs/shading-notes.md, "Light range").
    inv_range: f32,
};

// One shadow-map view: camera-relative position to the map's clip space (reverse depth,
// 1 nearest the light), the world size of a texel (times clip w when perspective), the
// view's share of its atlas layer, and the layer.
struct ShadowView {
    view_proj: mat4x4<f32>,
    texel: f32,
    perspective: f32,
    scale: f32,
    layer: u32,
};

struct Material {
    ambient: vec3<f32>,
    shininess: f32,
    diffuse: vec3<f32>,
    // Toon shading's diffuse bands; 0 for Phong.
    bands: f32,
    specular: vec3<f32>,
    // Toon: where N.V < edge the colour is multiplied by edge_color.
    edge: f32,
    edge_color: vec3<f32>,
    // Bit 0: the vertex colour replaces `diffuse` (vertex_colors).
    flags: u32,
    // The maps are read at rotate(uv * uv_scale) + uv_offset, the rotation's cosine and
    // sine in uv_rotation.
    uv_scale: vec2<f32>,
    uv_offset: vec2<f32>,
    // Light the surface gives off, added last, whatever the lights.
    emissive: vec3<f32>,
    // Fragments whose diffuse map's alpha is below this are discarded (a cut-out: glTF's
    // alphaMode MASK); -1 for none.
    alpha_cutoff: f32,
    uv_rotation: vec2<f32>,
    // A glTF metallic-roughness map's base colour factor, metallic and roughness factors,
    // and 1 where the material has the map (docs/scripting.md, "glTF").
    pbr_base: vec3<f32>,
    metallic: f32,
    roughness: f32,
    pbr: f32,
};
const VERTEX_COLORS: u32 = 1u;
// Material flags: back faces are not drawn (glTF single-sided); back faces are lit with the
// flipped normal (glTF double-sided). Neither: both sides, the normal as it is.
const CULL_BACK: u32 = 2u;
const TWO_SIDED: u32 = 4u;

struct Object {
    model: mat4x4<f32>,
    // Cofactor of the model's upper 3x3 times sign(det), scaled to unit size on the host.
    normal_matrix: mat3x3<f32>,
    // An exact sphere's or cylinder's (docs/shading-notes.md): camera-relative position
    // to the quadric's own coordinates, and its radius and half height (zero: draws nothing),
    // then 1 where a sphere is drawn as its screen-space quad, then the object's index.
    to_local: mat4x4<f32>,
    quadric: vec4<f32>,
    // That quad's corners in the sphere's own coordinates (set by the host).
    quad: array<vec4<f32>, 4>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> lights: array<Light>;
// With light culling (TILED): for each 16x16-pixel tile, [offset, count], then at offset
// the indices (into `lights`) of the point and spot lights that reach into the tile.
@group(0) @binding(2) var<storage, read> tiles: array<u32>;
// The shadow maps of the lights that cast shadows, read only when HAS_SHADOWS.
@group(0) @binding(3) var<storage, read> shadow_views: array<ShadowView>;
@group(0) @binding(4) var shadow_maps: texture_depth_2d_array;
// Bilinear comparisons (one sampler: wgpu's GL backend allows one per texture).
@group(0) @binding(5) var shadow_sampler: sampler_comparison;
@group(1) @binding(0) var<uniform> material: Material;
// The material's maps (linear f16 texels with their mip levels, made on the host), white
// where it has none; read only when HAS_DIFFUSE_MAPS, HAS_SPECULAR_MAPS.
@group(1) @binding(1) var diffuse_map: texture_2d<f32>;
@group(1) @binding(2) var specular_map: texture_2d<f32>;
@group(1) @binding(3) var map_sampler: sampler;
// A map whose colour multiplies the emission (a glTF's emissiveTexture), white where the
// material has none; read only when HAS_EMISSIVE_MAPS.
@group(1) @binding(4) var emissive_map: texture_2d<f32>;
// A glTF metallic-roughness map (linear data: roughness in green, metallic in blue), white
// where the material has none; read only when HAS_METAL_ROUGH_MAPS.
@group(1) @binding(5) var metal_rough_map: texture_2d<f32>;
@group(2) @binding(0) var<uniform> object: Object;

// How many lights of each type the scene has, fixed when the pipeline is built for it, so
// the light loops have constant bounds (the compiler can unroll them, and a scene pays
// only for the light types it uses). The frame's counts are the same numbers.
override DIRECTIONAL_COUNT: u32 = 0u;
override POINT_COUNT: u32 = 0u;
override SPOT_COUNT: u32 = 0u;
// Whether the loops use those constants (the default), or the frame's counts: the generic
// pipeline that `--no-skip` measures specialization against.
override SPECIALIZED: bool = true;
// Whether any material of the scene has a specular colour; when none has, the specular
// term (and its pow) is not computed.
override HAS_SPECULAR: bool = true;
// Whether any material of the scene is toon-shaded (bands > 0); when none is, the bands and
// the edge darkening are not computed.
override HAS_TOON: bool = true;
// Whether point and spot lights come from the tile's light list (`--light-cutoff`): only
// the lights whose reach, where they add less than the cutoff, touches the tile.
override TILED: bool = false;
// Whether any material of the scene has a diffuse map, a specular map: only those are
// sampled (each sample costs a software rasterizer as much as a light).
override HAS_DIFFUSE_MAPS: bool = false;
override HAS_SPECULAR_MAPS: bool = false;
// Whether any material cuts out where its diffuse map's alpha is below its alpha_cutoff:
// only then is the discard compiled in (a discard costs the early depth test).
override HAS_ALPHA_MASK: bool = false;
// Whether any material shows one side or flips back faces' normals (glTF's doubleSided).
override HAS_SIDES: bool = false;
// Whether any material has an emissive map (meshes only).
override HAS_EMISSIVE_MAPS: bool = false;
// Whether any material has a metallic-roughness map (meshes only: glTF's).
override HAS_METAL_ROUGH_MAPS: bool = false;
// Whether any point or spot light has a range: only then is its window computed.
override HAS_RANGES: bool = false;
// Whether any light casts shadows; which do, by their index among the lights of their
// type (bit i: the i-th), and which of those filter with PCF (the others: hard). Fixed
// per pipeline, so lights without shadows cost nothing.
override HAS_SHADOWS: bool = false;
override SHADOWED_DIRECTIONAL: u32 = 0u;
override SHADOWED_POINT: u32 = 0u;
override SHADOWED_SPOT: u32 = 0u;
override SOFT_DIRECTIONAL: u32 = 0u;
override SOFT_POINT: u32 = 0u;
override SOFT_SPOT: u32 = 0u;
// Which quadric the exact pipeline ray-casts: a cylinder, or a sphere (shaders/quadric.wgsl).
override EXACT_CYLINDER: bool = false;
const TILE_SIZE: f32 = 16.0;

// No uniform-only branches. Nothing here branches (`if`, `&&`, `||`) on a condition made of
// material, light or frame values alone: such choices are `select` or an override constant.
// Mesa 22's lavapipe "inlines" the uniforms an `if` depends on: when that halves the
// shader, it compiles a new fragment shader for every draw whose uniform buffers changed
// and never frees the old ones. A toon test on `material.bands` did that once the light
// loops were unrolled: ~26 LLVM compiles and ~30 MB a frame on the bench scene
// (docs/performance.md, "Memory"). Loops with a count from the frame uniform are
// the generic pipeline's (`--no-skip specialize`), where inlining does not pay and stops.

// Squared lengths below this count as zero: normalize() of such a vector is undefined.
const MIN_LENGTH2: f32 = 1e-30;
// A surfel closer than 1e-12 scene units to a point or spot light is "at the light".
const MIN_DISTANCE2: f32 = 1e-24;
// Attenuation denominators are at least this (only kc < 1e-12 is affected), so a <= 1e12.
const MIN_DENOMINATOR: f32 = 1e-12;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

// What only some pipelines read (vertex colours, materials' own shaders): a second vertex
// buffer, which scenes that need neither never upload (vs_plain stands in for it).
struct VertexExtra {
    @location(2) uv: vec2<f32>,
    // Linear RGB; white when the mesh has no vertex colours.
    @location(3) color: vec3<f32>,
};

struct VertexOut {
    // Invariant: the depth pre-pass and the shading pass compute the same depth.
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec3<f32>,
    // The position in the object's own coordinates.
    @location(4) local: vec3<f32>,
};

fn safe_normalize(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let length2 = dot(v, v);
    if (length2 > MIN_LENGTH2) {
        return v * inverseSqrt(length2);
    }
    return fallback;
}

@vertex
fn vs_main(v: VertexIn, extra: VertexExtra) -> VertexOut {
    return vertex(v, extra);
}

// The stages of scenes without vertex colours or materials' own shaders, which read no uv,
// colour or object-space position: no second vertex buffer to fetch, and only the clip
// position, position and normal passed between the stages (each varying costs triangle
// setup and interpolation on a software rasterizer). uv (0, 0), colour white.
struct PlainOut {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs_plain(v: VertexIn) -> PlainOut {
    var extra: VertexExtra;
    extra.uv = vec2<f32>(0.0);
    extra.color = vec3<f32>(1.0);
    let full = vertex(v, extra);
    var out: PlainOut;
    out.clip = full.clip;
    out.position = full.position;
    out.normal = full.normal;
    return out;
}

// The stages of textured scenes without vertex colours or materials' own shaders: the plain
// ones with the uv added.
struct TexturedOut {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_textured(v: VertexIn, extra: VertexExtra) -> TexturedOut {
    let full = vertex(v, extra);
    var out: TexturedOut;
    out.clip = full.clip;
    out.position = full.position;
    out.normal = full.normal;
    out.uv = full.uv;
    return out;
}

// A textured fragment as the full one, with a white vertex colour.
fn widened_textured(in: TexturedOut) -> VertexOut {
    var full: VertexOut;
    full.clip = in.clip;
    full.position = in.position;
    full.normal = in.normal;
    full.uv = in.uv;
    full.color = vec3<f32>(1.0);
    full.local = vec3<f32>(0.0);
    return full;
}

// A plain fragment as the full one, with the constant uv and colour of vs_plain.
fn widened(in: PlainOut) -> VertexOut {
    var full: VertexOut;
    full.clip = in.clip;
    full.position = in.position;
    full.normal = in.normal;
    full.uv = vec2<f32>(0.0);
    full.color = vec3<f32>(1.0);
    full.local = vec3<f32>(0.0);
    return full;
}

fn vertex(v: VertexIn, extra: VertexExtra) -> VertexOut {
    let world = object.model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = frame.view_proj * world;
    out.position = world.xyz;
    // Unit length after the normal matrix (a zero normal stays zero), re-normalized per
    // fragment after interpolation.
    out.normal = safe_normalize(object.normal_matrix * v.normal, vec3<f32>(0.0));
    out.uv = extra.uv;
    out.color = extra.color;
    out.local = v.position;
    return out;
}

// One point of a surface being shaded: what the lights need, and what a material's own
// shader (docs/shaders.md) may use.
struct Surface {
    // Camera-relative world position (the camera is at the origin).
    position: vec3<f32>,
    // Unit normal.
    normal: vec3<f32>,
    // Unit vector from the surface to the camera.
    view: vec3<f32>,
    // Position in the object's own coordinates.
    local: vec3<f32>,
    uv: vec2<f32>,
    // The vertex colour (white when the mesh has none).
    color: vec3<f32>,
    // The colours the lights use: the material's, the vertex colour replacing the
    // diffuse one, and the maps multiplying them (the diffuse map also multiplies ambient).
    diffuse: vec3<f32>,
    ambient: vec3<f32>,
    specular: vec3<f32>,
    // The Phong exponent: the material's shininess, or a metallic-roughness map's texel's.
    shininess: f32,
    // Framebuffer position of the fragment, in pixels.
    pixel: vec2<f32>,
    // The frame's time, in seconds.
    time: f32,
};

// Whether bit i of mask is set (lights past the 32nd of a type never cast).
fn has_bit(mask: u32, i: u32) -> bool {
    return (i < 32u) & (((mask >> min(i, 31u)) & 1u) != 0u);
}

// How much of `light` reaches `s` along the unit direction `l` to it: 1 lit, 0 in shadow,
// between on a filtered edge. The receiver is moved `shadow_constant` texels towards the
// light and `shadow_slope` texels, times sin(N, L), along its normal before the test.
fn shadow_visibility(light: Light, s: Surface, l: vec3<f32>, soft: bool) -> f32 {
    let d = s.position - light.position;
    let a = abs(d);
    let face = select(select(select(5u, 4u, d.z > 0.0), select(3u, 2u, d.y > 0.0), a.y >= a.z),
                      select(1u, 0u, d.x > 0.0), (a.x >= a.y) & (a.x >= a.z));
    let view = shadow_views[light.shadow_view + select(0u, face, light.shadow_faces == 6u)];
    let at = view.view_proj * vec4<f32>(s.position, 1.0);
    let texel = view.texel * select(1.0, max(at.w, 0.0), view.perspective > 0.5);
    let n_dot_l = clamp(dot(s.normal, l), -1.0, 1.0);
    let sine = sqrt(max(1.0 - n_dot_l * n_dot_l, 0.0));
    let p = s.position + texel * (light.shadow_constant * l + light.shadow_slope * sine * s.normal);
    let clip = view.view_proj * vec4<f32>(p, 1.0);
    let ndc = clip.xyz / clip.w;
    let uv = (ndc.xy * vec2<f32>(0.5, -0.5) + 0.5) * view.scale;
    let side = f32(textureDimensions(shadow_maps).x);
    if (!soft) {
        // Hard: the one texel under the point (a bilinear comparison at its centre).
        let centre = (floor(uv * side) + 0.5) / side;
        return textureSampleCompareLevel(shadow_maps, shadow_sampler, centre, view.layer, ndc.z);
    }
    // PCF: 3x3 bilinear comparisons a texel apart.
    var sum = 0.0;
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            let offset = vec2<f32>(f32(x), f32(y)) / side;
            sum += textureSampleCompareLevel(shadow_maps, shadow_sampler, uv + offset, view.layer, ndc.z);
        }
    }
    return sum / 9.0;
}

// The ambient and direct (diffuse + specular) terms of one light.
struct Terms {
    ambient: vec3<f32>,
    direct: vec3<f32>,
};

// pow(x, s) for x in [0, 1] and s >= 0, with pow(0, 0) = 1. WGSL leaves pow(0, y)
// undefined (drivers give 0, 1 or NaN), so zero is handled here.
fn phong_pow(x: f32, s: f32) -> f32 {
    if (x <= 0.0) {
        return select(0.0, 1.0, s == 0.0);
    }
    return pow(x, s);
}

// Phong terms for the unit surfel-to-light direction `l`:
//   diffuse_factor  = max(N.L, 0)
//   R               = 2 (N.L) N - L
//   specular_factor = clamp(V.R, 0, 1)^shininess, only where N.L > 0
fn phong_terms(light: Light, s: Surface, l: vec3<f32>) -> Terms {
    let n_dot_l = dot(s.normal, l);
    let diffuse_factor = max(n_dot_l, 0.0);
    // No branch on a material or light value alone: see "No uniform-only branches" above.
    let toon = HAS_TOON & (material.bands > 0.0);
    var t: Terms;
    t.ambient = light.ambient * s.ambient;
    // Toon: floor(d n) / (n - 1), clamped: n bands, the lit side reaching full brightness.
    let n = material.bands;
    // (bands >= 2 for toon materials; the divisor is kept finite for the others.)
    let banded = clamp(floor(diffuse_factor * n) / select(1.0, n - 1.0, toon), 0.0, 1.0);
    t.direct = select(diffuse_factor, banded, toon) * light.diffuse * s.diffuse;
    // The gate at N.L > 0 is a select, not an `if`: with the `if`, lavapipe (Mesa 22.3)
    // crashed drawing exact quadrics (fs_exact) in its queue thread.
    if (HAS_SPECULAR) {
        let r = 2.0 * n_dot_l * s.normal - l;
        let specular_factor = phong_pow(clamp(dot(s.view, r), 0.0, 1.0), s.shininess);
        let specular = select(specular_factor, step(0.5, specular_factor), toon) * light.specular
            * s.specular;
        t.direct += select(vec3<f32>(0.0), specular, n_dot_l > 0.0);
    }
    return t;
}

// a = 1 / (kc + kl d + kq d^2), d in scene units, times a ranged light's window
// clamp(1 - (d / range)^4, 0, 1)^2 (1 without a range: inv_range = 0).
fn attenuation(light: Light, d: f32) -> f32 {
    let a = 1.0 / max(light.kc + light.kl * d + light.kq * d * d, MIN_DENOMINATOR);
    if (!HAS_RANGES) {
        return a;
    }
    let r = d * light.inv_range;
    let window = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    return window * window * a;
}

// Directional: L = -direction, no attenuation.
fn directional_light(light: Light, s: Surface) -> vec3<f32> {
    let t = phong_terms(light, s, -light.direction);
    return t.ambient + t.direct;
}

// The same, the direct terms scaled by how much of the light reaches the surfel.
fn directional_light_shadowed(light: Light, s: Surface, soft: bool) -> vec3<f32> {
    let t = phong_terms(light, s, -light.direction);
    return t.ambient + shadow_visibility(light, s, -light.direction, soft) * t.direct;
}

// Unit direction and distance from a surfel to a point or spot light.
struct ToLight {
    l: vec3<f32>,
    d: f32,
    // The surfel is at the light's position, where L is undefined.
    at_light: bool,
};

fn to_light(light: Light, s: Surface) -> ToLight {
    let v = light.position - s.position;
    let d2 = dot(v, v);
    var t: ToLight;
    t.at_light = d2 < MIN_DISTANCE2;
    t.d = sqrt(d2);
    // max() keeps the division defined at the light; the caller does not use l there.
    t.l = v * inverseSqrt(max(d2, MIN_DISTANCE2));
    return t;
}

// At a light's position only its ambient term remains, with a = 1 / kc.
fn ambient_at_light(light: Light, s: Surface) -> vec3<f32> {
    return light.ambient * s.ambient / max(light.kc, MIN_DENOMINATOR);
}

// Point: L = normalize(position - P), contribution = a * (ambient + diffuse + specular).
fn point_light(light: Light, s: Surface) -> vec3<f32> {
    let to = to_light(light, s);
    if (to.at_light) {
        return ambient_at_light(light, s);
    }
    let t = phong_terms(light, s, to.l);
    return attenuation(light, to.d) * (t.ambient + t.direct);
}

fn point_light_shadowed(light: Light, s: Surface, soft: bool) -> vec3<f32> {
    let to = to_light(light, s);
    if (to.at_light) {
        return ambient_at_light(light, s);
    }
    let t = phong_terms(light, s, to.l);
    return attenuation(light, to.d) * (t.ambient + shadow_visibility(light, s, to.l, soft) * t.direct);
}

// The cone: clamp((cos_phi - cos_outer) / (cos_inner - cos_outer), 0, 1), and a hard
// edge (a step at the outer angle) when inner == outer.
fn spot_factor(light: Light, l: vec3<f32>) -> f32 {
    let cos_phi = dot(l, -light.direction);
    let width = light.cos_inner - light.cos_outer;
    let smooth_edge = clamp((cos_phi - light.cos_outer) / select(1.0, width, width > 0.0), 0.0, 1.0);
    let hard_edge = select(0.0, 1.0, cos_phi >= light.cos_outer);
    return select(hard_edge, smooth_edge, width > 0.0);
}

// Spot: like a point light, with the cone scaling the direct terms only:
// contribution = a * (ambient + spot * (diffuse + specular)).
fn spot_light(light: Light, s: Surface) -> vec3<f32> {
    let to = to_light(light, s);
    if (to.at_light) {
        return ambient_at_light(light, s);
    }
    let t = phong_terms(light, s, to.l);
    return attenuation(light, to.d) * (t.ambient + spot_factor(light, to.l) * t.direct);
}

fn spot_light_shadowed(light: Light, s: Surface, soft: bool) -> vec3<f32> {
    let to = to_light(light, s);
    if (to.at_light) {
        return ambient_at_light(light, s);
    }
    let t = phong_terms(light, s, to.l);
    let seen = shadow_visibility(light, s, to.l, soft);
    return attenuation(light, to.d) * (t.ambient + spot_factor(light, to.l) * seen * t.direct);
}

// Light `k` of its type: the shadowed form where the pipeline says it casts shadows (a
// choice of override constants, never of light values: see "No uniform-only branches").
fn directional_at(k: u32, s: Surface) -> vec3<f32> {
    if (HAS_SHADOWS && has_bit(SHADOWED_DIRECTIONAL, k)) {
        return directional_light_shadowed(lights[k], s, has_bit(SOFT_DIRECTIONAL, k));
    }
    return directional_light(lights[k], s);
}

fn point_at(i: u32, k: u32, s: Surface) -> vec3<f32> {
    if (HAS_SHADOWS && has_bit(SHADOWED_POINT, k)) {
        return point_light_shadowed(lights[i], s, has_bit(SOFT_POINT, k));
    }
    return point_light(lights[i], s);
}

fn spot_at(i: u32, k: u32, s: Surface) -> vec3<f32> {
    if (HAS_SHADOWS && has_bit(SHADOWED_SPOT, k)) {
        return spot_light_shadowed(lights[i], s, has_bit(SOFT_SPOT, k));
    }
    return spot_light(lights[i], s);
}

// The linear colour of a fragment: the lights, then toon shading's edge darkening where
// N.V < edge, then the material's emission.
fn shade(in: VertexOut, front_facing: bool) -> vec3<f32> {
    var emissive_texel = vec3<f32>(1.0);
    if (HAS_EMISSIVE_MAPS) {
        emissive_texel = textureSample(emissive_map, map_sampler, map_coordinates(in.uv)).rgb;
    }
    let s = surface_of(in, front_facing);
    let color = light_surface(s);
    // `&`, not `&&`: both sides evaluated, no branch on the material alone.
    let edge = HAS_TOON & (material.bands > 0.0) & (dot(s.normal, s.view) < material.edge);
    return select(color, color * material.edge_color, edge) + material.emissive * emissive_texel;
}

// The surface point a fragment shows.
fn surface_of(in: VertexOut, front_facing: bool) -> Surface {
    let at = map_coordinates(in.uv);
    var diffuse_texel = vec4<f32>(1.0);
    var specular_texel = vec3<f32>(1.0);
    if (HAS_DIFFUSE_MAPS) {
        diffuse_texel = textureSample(diffuse_map, map_sampler, at);
    }
    if (HAS_SPECULAR_MAPS) {
        specular_texel = textureSample(specular_map, map_sampler, at).rgb;
    }
    var metal_rough_texel = vec3<f32>(1.0);
    if (HAS_METAL_ROUGH_MAPS) {
        metal_rough_texel = textureSample(metal_rough_map, map_sampler, at).rgb;
    }
    // After every sample, so the samples' derivatives stay those of whole quads.
    if (HAS_ALPHA_MASK && diffuse_texel.a < material.alpha_cutoff) {
        discard;
    }
    // A front face winds counter-clockwise, clockwise where the model mirrors (a mesh's
    // quadric.w is -1 then).
    let front = front_facing != (object.quadric.w < 0.0);
    if (HAS_SIDES && (material.flags & CULL_BACK) != 0u && !front) {
        discard;
    }
    var s = unmapped_surface(in, front_facing);
    if (HAS_METAL_ROUGH_MAPS) {
        s = with_metal_rough(s, metal_rough_texel);
    }
    s = with_maps(s, diffuse_texel.rgb, specular_texel);
    if (HAS_SIDES && (material.flags & TWO_SIDED) != 0u && !front) {
        s.normal = -s.normal;
    }
    return s;
}

// The surface with a glTF metallic-roughness map's texel applied, before the other maps
// multiply (docs/scripting.md, "glTF"): metallic m = metallic * blue, roughness r =
// roughness * green, Kd = base (1 - m) (also the ambient; the vertex colour keeps the
// diffuse), F0 = 0.04 (1 - m) + base m, n = (2 / alpha^2 - 2) / 4 with alpha = max(r^2,
// 0.001), at most 1000, Ks = F0 (n + 2) / 2. Selects, not branches, on the material's
// values (see "No uniform-only branches").
fn with_metal_rough(unmapped: Surface, texel: vec3<f32>) -> Surface {
    var s = unmapped;
    let m = clamp(material.metallic * texel.b, 0.0, 1.0);
    let r = clamp(material.roughness * texel.g, 0.0, 1.0);
    let alpha = max(r * r, 1e-3);
    let n = clamp((2.0 / (alpha * alpha) - 2.0) / 4.0, 0.0, 1000.0);
    let f0 = vec3<f32>(0.04 * (1.0 - m)) + material.pbr_base * m;
    let diffuse = material.pbr_base * (1.0 - m);
    let on = material.pbr > 0.5;
    s.diffuse = select(s.diffuse, diffuse, on && (material.flags & VERTEX_COLORS) == 0u);
    s.ambient = select(s.ambient, diffuse, on);
    s.specular = select(s.specular, f0 * (n + 2.0) / 2.0, on);
    s.shininess = select(s.shininess, n, on);
    return s;
}

// The surface with its maps' colours applied (docs/shading-notes.md, "Textures"): the
// diffuse map's multiplies the diffuse and ambient colours, the specular map's the specular
// (white where a map is absent: a product by 1 is exact).
fn with_maps(unmapped: Surface, diffuse_texel: vec3<f32>, specular_texel: vec3<f32>) -> Surface {
    var s = unmapped;
    s.diffuse *= diffuse_texel;
    s.ambient *= diffuse_texel;
    s.specular *= specular_texel;
    return s;
}

// The surface point a fragment shows, with the material's colours before its maps.
fn unmapped_surface(in: VertexOut, front_facing: bool) -> Surface {
    // The face normal, for where the interpolated normal vanishes (normals n and -n on one
    // triangle, zero normals): it points to the viewer on front (counter-clockwise) faces.
    let face = cross(safe_normalize(dpdy(in.position), vec3<f32>(0.0)),
                     safe_normalize(dpdx(in.position), vec3<f32>(0.0)));
    let face_normal = safe_normalize(face * select(-1.0, 1.0, front_facing), vec3<f32>(0.0, 1.0, 0.0));
    var s: Surface;
    s.position = in.position;
    s.normal = safe_normalize(in.normal, face_normal);
    s.view = safe_normalize(-in.position, s.normal);
    s.local = in.local;
    s.uv = in.uv;
    s.color = in.color;
    s.diffuse = select(material.diffuse, in.color, (material.flags & VERTEX_COLORS) != 0u);
    s.ambient = material.ambient;
    s.specular = material.specular;
    s.shininess = material.shininess;
    s.pixel = in.clip.xy;
    s.time = frame.time;
    return s;
}

// A uv difference turned by the material's uv rotation (counter-clockwise, v up).
fn uv_rotated(d: vec2<f32>) -> vec2<f32> {
    let r = material.uv_rotation;
    return vec2<f32>(r.x * d.x - r.y * d.y, r.y * d.x + r.x * d.y);
}

// Where the maps are read for uv: the material's uv transform, and v flipped (uv has v up,
// as OBJ; texture rows run down from the top of the image).
fn map_coordinates(uv: vec2<f32>) -> vec2<f32> {
    let st = uv_rotated(uv * material.uv_scale) + material.uv_offset;
    return vec2<f32>(st.x, 1.0 - st.y);
}

// The scene's ambient term and every light's contribution at `s`, with the surface's
// ambient, diffuse and specular colours and the material's shininess.
fn light_surface(s: Surface) -> vec3<f32> {
    var color = s.ambient * frame.scene_ambient;
    let directional_count = select(frame.directional_count, DIRECTIONAL_COUNT, SPECIALIZED);
    let point_count = select(frame.point_count, POINT_COUNT, SPECIALIZED);
    let spot_count = select(frame.spot_count, SPOT_COUNT, SPECIALIZED);
    for (var i = 0u; i < directional_count; i++) {
        color += directional_at(i, s);
    }
    if (TILED) {
        let tile = u32(s.pixel.y / TILE_SIZE) * frame.tiles_x + u32(s.pixel.x / TILE_SIZE);
        let offset = tiles[2u * tile];
        let count = tiles[2u * tile + 1u];
        // Indices ascend, so the lights add up in the same order as without culling.
        for (var k = 0u; k < count; k++) {
            let i = tiles[offset + k];
            if (i < directional_count + point_count) {
                color += point_at(i, i - directional_count, s);
            } else {
                color += spot_at(i, i - directional_count - point_count, s);
            }
        }
        return color;
    }
    for (var i = 0u; i < point_count; i++) {
        color += point_at(directional_count + i, i, s);
    }
    for (var i = 0u; i < spot_count; i++) {
        color += spot_at(directional_count + point_count + i, i, s);
    }
    return color;
}

// `c` with every component that is NaN or infinite replaced by 0 (checked on the bits:
// a compiler may assume floats are finite and drop a `c != c` test). A material's own
// shader goes through this, so nothing undefined reaches a pixel.
fn finite_or_zero(c: vec3<f32>) -> vec3<f32> {
    let exponent = bitcast<vec3<u32>>(c) & vec3<u32>(0x7f800000u);
    return select(c, vec3<f32>(0.0), exponent == vec3<u32>(0x7f800000u));
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(shade(in, front_facing), 1.0);
}

// For adapters that cannot render to 32-bit float targets (wgpu's GL backend): the same
// colour with its bits stored in an integer target, so the host still reads exact f32.
@fragment
fn fs_main_bits(in: VertexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(vec4<f32>(shade(in, front_facing), 1.0));
}

// The same two for vs_plain's pipelines.
@fragment
fn fs_plain(in: PlainOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(shade(widened(in), front_facing), 1.0);
}

@fragment
fn fs_plain_bits(in: PlainOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(vec4<f32>(shade(widened(in), front_facing), 1.0));
}

// And for vs_textured's.
@fragment
fn fs_textured(in: TexturedOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(shade(widened_textured(in), front_facing), 1.0);
}

@fragment
fn fs_textured_bits(in: TexturedOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(vec4<f32>(shade(widened_textured(in), front_facing), 1.0));
}

// Exact spheres and cylinders (docs/shading-notes.md, "Exact spheres and cylinders"): the
// rasterizer draws a proxy covering the quadric's projection once (a sphere's screen-space
// quad, or the faces of the box around it that face the eye, chosen by the host), and each
// fragment casts the view ray through its point on the proxy at the true surface
// (shaders/quadric.wgsl, appended by footlight), writing the hit's depth; with MSAA, once
// per sample.
//
// lavapipe (Mesa 22.3) crashes in its queue thread on some forms of this stage (a ray from
// the sample's screen position and the inverse projection; the hit point returned from
// quadric_hit; the eye inside the sample extrapolation's derivatives): the form here is the
// one every conformance scene runs with, on Vulkan and GL.
struct ExactOut {
    @builtin(position) clip: vec4<f32>,
    // The proxy's point in the quadric's coordinates, and its clip w, at the pixel's centre.
    @location(0) @interpolate(perspective, center) local: vec3<f32>,
    @location(1) @interpolate(perspective, center) w: f32,
};

@vertex
fn vs_exact(v: VertexIn, @builtin(vertex_index) index: u32) -> ExactOut {
    var out: ExactOut;
    // A sphere's quad is drawn as the box's first six indices, vertices 0 to 3.
    let position = select(v.position, object.quad[index & 3u].xyz, object.quadric.z > 0.5);
    out.clip = frame.view_proj * (object.model * vec4<f32>(position, 1.0));
    out.local = position;
    out.w = out.clip.w;
    return out;
}

// Samples a pixel of the exact pipelines: 1, or 4 (MSAA).
override EXACT_SAMPLES: u32 = 1u;

// Where sample `k` lies from the pixel's centre: the standard 4x positions (Vulkan's, which
// llvmpipe reports on Vulkan and GL alike; the reference's), or the centre. Reading the
// sample index here also makes the stage run once per sample (sample-rate shading).
fn exact_sample_offset(k: u32) -> vec2<f32> {
    let i = k & 3u;
    let four = vec2<f32>(vec4<f32>(-0.125, 0.375, -0.375, 0.125)[i],
                         vec4<f32>(-0.375, -0.125, 0.125, 0.375)[i]);
    return select(vec2<f32>(0.0), four, EXACT_SAMPLES == 4u);
}

// The proxy's point on the ray through the fragment's sample (its centre without MSAA), and
// its screen derivatives. local / w and 1 / w are affine in screen space, so they
// extrapolate exactly from the centre, where they are interpolated, to the sample: nothing
// is left to where a driver interpolates in a sample-rate stage (llvmpipe's own per-sample
// interpolation was off by up to 0.4 px), and perspective interpolation keeps them right
// where the near plane clips the box (noperspective varyings did not). lavapipe (Mesa
// 22.3) crashes on other arrangements of the same arithmetic (the eye inside the
// derivatives): keep this one.
struct ExactPoint {
    local: vec3<f32>,
    dx: vec3<f32>,
    dy: vec3<f32>,
};

fn exact_point(in: ExactOut, sample: u32) -> ExactPoint {
    var p: ExactPoint;
    p.local = in.local;
    p.dx = vec3<f32>(0.0);
    p.dy = vec3<f32>(0.0);
    // One sample a pixel and no maps: the centre's point is the ray's, and nothing else is
    // needed (override constants, so this costs nothing where it is not compiled in).
    if (EXACT_SAMPLES > 1u || HAS_DIFFUSE_MAPS || HAS_SPECULAR_MAPS) {
        let offset = exact_sample_offset(sample);
        let local_w = in.local / in.w;
        let inv_w = 1.0 / in.w;
        let lw_dx = dpdx(local_w);
        let lw_dy = dpdy(local_w);
        let iw_dx = dpdx(inv_w);
        let iw_dy = dpdy(inv_w);
        let lw = local_w + lw_dx * offset.x + lw_dy * offset.y;
        let iw = inv_w + iw_dx * offset.x + iw_dy * offset.y;
        p.local = lw / iw;
        p.dx = (lw_dx - p.local * iw_dx) / iw;
        p.dy = (lw_dy - p.local * iw_dy) / iw;
    }
    return p;
}

// The surface point an exact fragment shows, its depth, and whether the ray met the surface.
struct ExactSurface {
    surface: Surface,
    depth: f32,
    hit: bool,
};

fn exact_surface(in: ExactOut, sample: u32) -> ExactSurface {
    // The eye is the camera-relative origin. The ray starts on the proxy, near the surface,
    // so its parameters stay small in f32 however far the camera is.
    let eye = (object.to_local * vec4<f32>(0.0, 0.0, 0.0, 1.0)).xyz;
    let point = exact_point(in, sample);
    let direction = point.local - eye;
    let to_clip = frame.view_proj * object.model;
    let hit = quadric_hit(EXACT_CYLINDER, object.quadric.xy, point.local, direction, to_clip);
    let local = point.local + hit.t * direction;
    let world = object.model * vec4<f32>(local, 1.0);
    var full: VertexOut;
    full.clip = vec4<f32>(in.clip.xy, 0.0, 1.0);
    full.position = world.xyz;
    full.normal = safe_normalize(object.normal_matrix * hit.normal, vec3<f32>(0.0, 1.0, 0.0));
    full.uv = hit.uv;
    full.color = vec3<f32>(1.0);
    full.local = local;
    // The maps, at the level of detail of the true footprint: the ray's screen derivatives
    // (the proxy's point is the ray's, moving in the proxy's plane) carried to the surface
    // (docs/shading-notes.md, "Exact spheres and cylinders").
    var diffuse_texel = vec3<f32>(1.0);
    var specular_texel = vec3<f32>(1.0);
    if (HAS_DIFFUSE_MAPS | HAS_SPECULAR_MAPS) {
        let gradient = quadric_uv_gradient(EXACT_CYLINDER, object.quadric.xy, local, hit.normal,
                                           direction, 1.0 + hit.t, point.dx, point.dy);
        let at = map_coordinates(hit.uv);
        let flip = vec2<f32>(1.0, -1.0);
        let dx = uv_rotated(gradient.xy * material.uv_scale) * flip;
        let dy = uv_rotated(gradient.zw * material.uv_scale) * flip;
        if (HAS_DIFFUSE_MAPS) {
            diffuse_texel = textureSampleGrad(diffuse_map, map_sampler, at, dx, dy).rgb;
        }
        if (HAS_SPECULAR_MAPS) {
            specular_texel = textureSampleGrad(specular_map, map_sampler, at, dx, dy).rgb;
        }
    }
    let s = with_maps(unmapped_surface(full, true), diffuse_texel, specular_texel);
    let clip = frame.view_proj * world;
    var out: ExactSurface;
    out.surface = s;
    out.depth = clamp(clip.z / clip.w, 0.0, 1.0);
    out.hit = hit.hit & (object.quadric.x > 0.0);
    return out;
}

// The shaded hit (with toon shading's edge and the emission, as `shade`).
fn exact_color(s: Surface) -> vec3<f32> {
    let color = light_surface(s);
    let edge = HAS_TOON & (material.bands > 0.0) & (dot(s.normal, s.view) < material.edge);
    return select(color, color * material.edge_color, edge) + material.emissive;
}

struct ExactFragment {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

// The hit, if the fragment is shown (its ray meets the surface, and no other exact
// object's is nearer: `exact_is_front`), shaded. The shading is inside an `if` on that,
// not after a `discard`: lavapipe (Mesa 22.3) runs the rest of a stage for the fragments
// a `discard` removed (as helpers), but skips an `if` no fragment of a block takes, and
// llvmpipe on GL does both (docs/performance.md, "Exact spheres and cylinders").
struct ExactShaded {
    shown: bool,
    color: vec3<f32>,
    depth: f32,
};

fn exact_shaded(in: ExactOut, sample: u32) -> ExactShaded {
    let e = exact_surface(in, sample);
    var out: ExactShaded;
    out.shown = e.hit & exact_is_front(in);
    out.color = vec3<f32>(0.0);
    out.depth = e.depth;
    if (out.shown) {
        out.color = exact_color(e.surface);
    }
    return out;
}

@fragment
fn fs_exact(in: ExactOut, @builtin(sample_index) sample: u32) -> ExactFragment {
    let e = exact_shaded(in, sample);
    if (!e.shown) {
        discard;
    }
    return ExactFragment(vec4<f32>(e.color, 1.0), e.depth);
}

// The exact front pre-pass (docs/performance.md, "Exact spheres and cylinders"): where
// exact objects overlap each other enough, a pass before the shading draws their proxies
// with the ray alone and writes, for each pixel, the index of the exact object whose hit
// won the depth test (fs_exact_front). The shading pass's exact stage (EXACT_FRONT) then
// leaves unshaded, and discards, a fragment of any other exact object: it would lose the
// depth test to that one. Meshes are not in it; they and the depth test decide the rest as
// before. A copy of this shader without fs_exact_front is drawn without the pre-pass.
override EXACT_FRONT: bool = false;
@group(3) @binding(0) var exact_front: texture_2d<u32>;

// Whether the fragment's object is the exact object nearest at its pixel (always true
// without the pre-pass).
fn exact_is_front(in: ExactOut) -> bool {
    var front = true;
    if (EXACT_FRONT) {
        front = textureLoad(exact_front, vec2<i32>(in.clip.xy), 0).r == u32(object.quadric.w);
    }
    return front;
}

struct ExactFrontFragment {
    @location(0) index: u32,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_exact_front(in: ExactOut, @builtin(sample_index) sample: u32) -> ExactFrontFragment {
    let e = exact_surface(in, sample);
    if (!e.hit) {
        discard;
    }
    return ExactFrontFragment(u32(object.quadric.w), e.depth);
}

struct ExactBitsFragment {
    @location(0) color: vec4<u32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_exact_bits(in: ExactOut, @builtin(sample_index) sample: u32) -> ExactBitsFragment {
    let e = exact_shaded(in, sample);
    if (!e.shown) {
        discard;
    }
    return ExactBitsFragment(bitcast<vec4<u32>>(vec4<f32>(e.color, 1.0)), e.depth);
}
