// bench_lights: a ground plane under 256 small point lights, what light culling
// (`--light-cutoff`) is measured on (docs/performance.md). Each light fades fast (kl = 2, kq = 20),
// so it lights a small patch; without culling, every pixel evaluates all 256.

settings(#{ width: 640, height: 360, fps: 24, frames: 24, background: rgb(0, 0, 0) });
camera(#{ position: vec3(0, 7, 11), target: vec3(0, 0, -1), fov: 50 });
plane(#{ size: 40, material: material(#{ diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(0.3, 0.3, 0.3),
                                         shininess: 16 }) });
for i in 0..3 {
    for j in 0..3 {
        // 32x16 meshes, as when docs/performance.md's light-culling figures were measured.
        sphere(#{ radius: 0.7, segments: 32, rings: 16,
                  position: vec3(-4.0 + 4.0 * i.to_float(), 0.7, -5.0 + 4.0 * j.to_float()) });
    }
}
for k in 0..256 {
    let x = -12.0 + 24.0 * ((k % 16).to_float() + 0.5) / 16.0;
    let z = -14.0 + 22.0 * ((k / 16).to_float() + 0.5) / 16.0;
    let hue = (k % 7).to_float() / 6.0;
    let light = point_light(#{ attenuation: vec3(1.0, 2.0, 20.0),
                               diffuse: rgb(0.4 + 0.6 * hue, 0.5, 1.0 - 0.6 * hue),
                               specular: rgb(0.3, 0.3, 0.3) });
    light.key("position", 0.0, vec3(x, 0.5, z));
    light.key("position", 1.0, vec3(x + 0.5, 0.5, z + 0.5));
}
