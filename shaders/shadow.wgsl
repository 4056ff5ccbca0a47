// footlight's shadow-map pass (docs/shading-notes.md, "Shadows"): depth alone, seen from a
// light. Positions are camera-relative, as in phong.wgsl; the view's matrix takes them to
// the map's clip space with reversed depth (1 nearest the light).

struct ShadowPass {
    view_proj: mat4x4<f32>,
};

struct Object {
    model: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,
};

@group(0) @binding(0) var<uniform> pass_view: ShadowPass;
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return pass_view.view_proj * (object.model * vec4<f32>(position, 1.0));
}
