// bench_shadows: bench-scene (version 1, scripts/bench_scene.rhai) with its directional and
// spot lights casting shadows (default settings: 1024-texel maps, the hard filter), to measure
// what shadows cost (docs/performance.md, "Textures and shadows"). Lights and objects do not move but the
// two point lights, which cast none, so the maps are drawn once.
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
directional_light(#{ direction: vec3(-1.0, -2.0, -1.0), cast_shadows: true, ambient: rgb(0.05, 0.05, 0.05),
                     diffuse: rgb(0.4, 0.4, 0.4), specular: rgb(0.4, 0.4, 0.4) });
let warm = point_light(#{ position: vec3(3.0, 1.5, 2.0), attenuation: vec3(1.0, 0.09, 0.032),
                          ambient: rgb(0.0, 0.0, 0.0), diffuse: rgb(0.9, 0.5, 0.15), specular: rgb(0.9, 0.5, 0.15) });
let cold = point_light(#{ position: vec3(-3.0, 1.5, 2.0), attenuation: vec3(1.0, 0.09, 0.032),
                          ambient: rgb(0.0, 0.0, 0.0), diffuse: rgb(0.15, 0.4, 0.9), specular: rgb(0.15, 0.4, 0.9) });
spot_light(#{ position: vec3(0.0, 6.0, 0.0), cast_shadows: true, direction: vec3(0.0, -1.0, 0.0), inner: 15.0, outer: 25.0,
              attenuation: vec3(1.0, 0.045, 0.0075), ambient: rgb(0.0, 0.0, 0.0),
              diffuse: rgb(0.6, 0.6, 0.6), specular: rgb(0.6, 0.6, 0.6) });
// The orbit, keyed at every frame time so positions are exact at the frames.
for f in 0..49 {
    let th = 2.0 * PI() * f.to_float() / 48.0;
    let t = f.to_float() / 24.0;
    warm.key("position", t, vec3(3.0 * th.cos() + 2.0 * th.sin(), 1.5, -3.0 * th.sin() + 2.0 * th.cos()));
    cold.key("position", t, vec3(-3.0 * th.cos() + 2.0 * th.sin(), 1.5, 3.0 * th.sin() + 2.0 * th.cos()));
}
