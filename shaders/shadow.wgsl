// footlight's shadow-map pass (docs/shading-notes.md, "Shadows"): depth alone, seen from a
// light. Positions are camera-relative, as in phong.wgsl; the view's matrix takes them to
// the map's clip space with reversed depth (1 nearest the light).

struct ShadowPass {
    view_proj: mat4x4<f32>,
    // Where the view looks from, camera-relative: a point (w = 1, perspective views) or the
    // direction the light travels (w = 0, orthographic ones); for exact quadrics' rays.
    eye: vec4<f32>,
    // The inverse of view_proj, and the map's resolution in texels: the exact quadrics'
    // rays, from each texel's position (the box's interpolated point is ill-conditioned in
    // f32 on a face seen nearly edge-on).
    inverse_view_proj: mat4x4<f32>,
    resolution: f32,
};

struct Object {
    model: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,
    to_local: mat4x4<f32>,
    quadric: vec4<f32>,
};

@group(0) @binding(0) var<uniform> pass_view: ShadowPass;
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return pass_view.view_proj * (object.model * vec4<f32>(position, 1.0));
}

// Exact spheres and cylinders cast as the true surface: their box is drawn and each fragment
// casts the light's ray through it (shaders/quadric.wgsl, appended by footlight).
override EXACT_CYLINDER: bool = false;

@vertex
fn vs_shadow_exact(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return pass_view.view_proj * (object.model * vec4<f32>(position, 1.0));
}

@fragment
fn fs_shadow_exact(@builtin(position) at: vec4<f32>) -> @builtin(frag_depth) f32 {
    // The texel's point at the map's near end (depth 1), camera-relative.
    let r = pass_view.resolution;
    let ndc = vec2<f32>(2.0 * at.x / r - 1.0, 1.0 - 2.0 * at.y / r);
    let near = pass_view.inverse_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    let point = (object.to_local * vec4<f32>(near.xyz / near.w, 1.0)).xyz;
    let eye = (object.to_local * pass_view.eye).xyz;
    // From the light's position through the texel, or along its direction.
    let direction = select(eye, point - eye, pass_view.eye.w > 0.5);
    let to_clip = pass_view.view_proj * object.model;
    let hit = quadric_hit(EXACT_CYLINDER, object.quadric.xy, point, direction, to_clip);
    let clip = to_clip * vec4<f32>(point + hit.t * direction, 1.0);
    if (!(hit.hit & (object.quadric.x > 0.0))) {
        discard;
    }
    return clamp(clip.z / clip.w, 0.0, 1.0);
}
