// water.wgsl: an animated water surface, footlight's example of a material with its own
// shader (docs/shaders.md). Used by scripts/water.rhai:
//     material(#{ shader: "../shaders/water.wgsl", specular: rgb(0.9, 0.9, 0.9), shininess: 120 })
//
// Three travelling sine waves tilt the normal of a flat surface per fragment; the slope
// also mixes a deep and a shallow colour, which the scene's lights then light with the
// material's ambient, specular and shininess (light_surface, the built-in Phong lights);
// at grazing angles the sky colour takes over (Schlick's Fresnel term, F0 = 0.02).
// Waves are functions of the object-space position, so they move with the object.

const DEEP: vec3<f32> = vec3<f32>(0.01, 0.06, 0.11);
const SHALLOW: vec3<f32> = vec3<f32>(0.04, 0.30, 0.36);
const SKY: vec3<f32> = vec3<f32>(0.30, 0.45, 0.65);

// The slope (d height / dx, d height / dz) of the wave field at `p` and time `t`.
fn wave_slope(p: vec2<f32>, t: f32) -> vec2<f32> {
    let directions = array<vec2<f32>, 3>(vec2<f32>(1.0, 0.2), vec2<f32>(-0.4, 1.0), vec2<f32>(0.7, -0.7));
    let frequencies = array<f32, 3>(1.7, 2.9, 4.3);
    let amplitudes = array<f32, 3>(0.06, 0.035, 0.02);
    let speeds = array<f32, 3>(1.1, 1.6, 2.3);
    var slope = vec2<f32>(0.0);
    for (var i = 0; i < 3; i++) {
        let d = normalize(directions[i]);
        let phase = dot(d, p) * frequencies[i] + t * speeds[i];
        slope += d * (amplitudes[i] * frequencies[i] * cos(phase));
    }
    return slope;
}

fn shade_material(s: Surface) -> vec3<f32> {
    let slope = wave_slope(s.local.xz, s.time);
    var water = s;
    // The height field's normal, (-dh/dx, 1, -dh/dz), tilting the surface's own normal.
    water.normal = safe_normalize(s.normal + vec3<f32>(-slope.x, 0.0, -slope.y), s.normal);
    water.diffuse = mix(DEEP, SHALLOW, clamp(0.5 + 3.0 * (slope.x + slope.y), 0.0, 1.0));
    let lit = light_surface(water);
    let f = 1.0 - clamp(dot(water.normal, water.view), 0.0, 1.0);
    let fresnel = 0.02 + 0.98 * f * f * f * f * f;
    return mix(lit, SKY, fresnel);
}
