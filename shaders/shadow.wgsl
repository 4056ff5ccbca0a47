// footlight's shadow-map pass (docs/shading-notes.md, "Shadows"): depth alone, seen from a
// light. Positions are camera-relative, as in phong.wgsl; the view's matrix takes them to
// the map's clip space with reversed depth (1 nearest the light).

struct ShadowPass {
    view_proj: mat4x4<f32>,
    // Where the view looks from, camera-relative: a point (w = 1, perspective views) or the
    // direction the light travels (w = 0, orthographic ones); for exact quadrics' rays.
    eye: vec4<f32>,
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

struct ExactShadowOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) local: vec3<f32>,
};

@vertex
fn vs_shadow_exact(@location(0) position: vec3<f32>) -> ExactShadowOut {
    var out: ExactShadowOut;
    out.clip = pass_view.view_proj * (object.model * vec4<f32>(position, 1.0));
    out.local = position;
    return out;
}

@fragment
fn fs_shadow_exact(in: ExactShadowOut) -> @builtin(frag_depth) f32 {
    let eye = (object.to_local * pass_view.eye).xyz;
    let direction = select(eye, in.local - eye, pass_view.eye.w > 0.5);
    let to_clip = pass_view.view_proj * object.model;
    let hit = quadric_hit(EXACT_CYLINDER, object.quadric.xy, in.local, direction, to_clip);
    let clip = to_clip * vec4<f32>(in.local + hit.t * direction, 1.0);
    if (!(hit.hit & (object.quadric.x > 0.0))) {
        discard;
    }
    return clamp(clip.z / clip.w, 0.0, 1.0);
}
