// Conformance: shininess 0 (pow(0, 0) = 1), 1, 128 and 1e4 on four spheres.
// check: max_error=5e-3
// (shininess 1e4: pow(x, s) = exp2(s log2 x) in f32 carries an error of about 3.3e-7 s,
//  3.3e-3 at s = 1e4, on the highlight; the other spheres stay far below 1e-3.)
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 2, 7), target: vec3(0, 0.6, 0), fov: 45 });
plane(#{ size: 12, material: material(#{ diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0, 0, 0) }) });
let s = [0, 1, 128, 10000];
for i in 0..4 {
    let m = material(#{ ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.4, 0.3, 0.3), specular: rgb(0.8, 0.8, 0.8), shininess: s[i] });
    sphere(#{ radius: 0.6, segments: 64, rings: 32, position: vec3(-2.4 + 1.6 * i.to_float(), 0.6, 0), material: m });
}
directional_light(#{ direction: vec3(-0.5, -1, -1), ambient: rgb(0.1, 0.1, 0.1), color: rgb(0.8, 0.8, 0.8) });
