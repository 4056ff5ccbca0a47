// bench_one_light: the bench scene (scripts/bench_scene.rhai) with only its directional light,
// static: what shader specialization is measured on (docs/performance.md).
settings(#{ width: 640, height: 360, fps: 24, frames: 48, background: rgb(0.0, 0.0, 0.0),
            ambient: rgb(0.0, 0.0, 0.0), encoding: "srgb", samples: 1 });
camera(#{ position: vec3(0.0, 3.0, 9.0), target: vec3(0.0, 0.5, 0.0), up: vec3(0.0, 1.0, 0.0),
          fov: 45.0, near: 0.1, far: 100.0 });
plane(#{ size: 20.0, material: material(#{ ambient: rgb(0.2, 0.2, 0.2),
         diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(0.2, 0.2, 0.2), shininess: 8.0 }) });
for i in 0..5 {
    for j in 0..5 {
        let r = 0.15 + 0.175 * i.to_float();
        let g = 0.15 + 0.175 * j.to_float();
        let b = 0.85 - 0.0875 * (i + j).to_float();
        sphere(#{ radius: 0.4, segments: 64, rings: 32,
                  position: vec3(-4.0 + 2.0 * i.to_float(), 0.4, -4.0 + 2.0 * j.to_float()),
                  material: material(#{ ambient: rgb(0.25 * r, 0.25 * g, 0.25 * b), diffuse: rgb(r, g, b),
                                        specular: rgb(1.0, 1.0, 1.0), shininess: 64.0 }) });
    }
}
let sun = directional_light(#{ direction: vec3(-1.0, -2.0, -1.0), ambient: rgb(0.05, 0.05, 0.05),
                     diffuse: rgb(0.4, 0.4, 0.4), specular: rgb(0.4, 0.4, 0.4) });
// The sun turns once about the Y axis over the 48 frames, so every frame is rendered.
for f in 0..49 {
    let th = 2.0 * PI() * f.to_float() / 48.0;
    sun.key("direction", f.to_float() / 24.0, vec3(-th.cos() - th.sin(), -2.0, th.sin() - th.cos()));
}
