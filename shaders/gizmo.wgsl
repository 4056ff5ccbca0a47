// footlight's light gizmos (show_lights): unlit lines whose clip positions the host
// computes, in the light's colour. Drawn twice: where nothing is in front of them at full
// colour, and where the scene hides them dimmed, so a light inside an object still shows.

struct GizmoIn {
    @location(0) clip: vec4<f32>,
    @location(1) color: vec3<f32>,
};

struct GizmoOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
};

// How bright the hidden parts are.
const HIDDEN: f32 = 0.35;

@vertex
fn vs_gizmo(v: GizmoIn) -> GizmoOut {
    var out: GizmoOut;
    out.clip = v.clip;
    out.color = v.color;
    return out;
}

@fragment
fn fs_visible(in: GizmoOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}

@fragment
fn fs_hidden(in: GizmoOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color * HIDDEN, 1.0);
}

// For targets that hold the bits of a float colour (see phong.wgsl's fs_main_bits).
@fragment
fn fs_visible_bits(in: GizmoOut) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(vec4<f32>(in.color, 1.0));
}

@fragment
fn fs_hidden_bits(in: GizmoOut) -> @location(0) vec4<u32> {
    return bitcast<vec4<u32>>(vec4<f32>(in.color * HIDDEN, 1.0));
}
