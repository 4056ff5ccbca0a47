// bench_heavy: the heavy throughput scene (docs/performance.md): 64 spheres of 128 x 64
// segments (16,128 triangles each, 1,032,194 with the ground) under 64 lights (one
// directional, 48 points and 15 spots), the points circling for two seconds.

settings(#{ width: 1280, height: 720, fps: 24, frames: 48,
            background: rgb(0.0, 0.0, 0.0), ambient: rgb(0.02, 0.02, 0.02) });
camera(#{ position: vec3(0, 9, 16), target: vec3(0, 0, 0), fov: 45 });

plane(#{ size: 40, material: material(#{ diffuse: rgb(0.6, 0.6, 0.6), specular: rgb(0.2, 0.2, 0.2),
                                         shininess: 8 }) });
for i in 0..8 {
    for j in 0..8 {
        let r = 0.2 + 0.1 * i.to_float();
        let b = 0.9 - 0.1 * j.to_float();
        sphere(#{ radius: 0.6, segments: 128, rings: 64,
                  position: vec3(-7.0 + 2.0 * i.to_float(), 0.6, -7.0 + 2.0 * j.to_float()),
                  material: material(#{ diffuse: rgb(r, 0.5, b), specular: rgb(1, 1, 1), shininess: 64 }) });
    }
}
directional_light(#{ direction: vec3(-1, -2, -1), ambient: rgb(0.03, 0.03, 0.03),
                     diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0.3, 0.3, 0.3) });
for k in 0..48 {
    let a = 2.0 * PI() * k.to_float() / 48.0;
    let radius = 3.0 + 5.0 * (k % 3).to_float() / 2.0;
    let light = point_light(#{ attenuation: vec3(1.0, 0.22, 0.20),
                               diffuse: rgb(0.4 + 0.6 * (k % 2).to_float(), 0.5, 0.9 - 0.5 * (k % 2).to_float()),
                               specular: rgb(0.6, 0.6, 0.6) });
    for f in 0..5 {
        let t = f.to_float() * 0.5;
        let b = a + PI() * t / 2.0;
        light.key("position", t, vec3(radius * b.cos(), 1.5, radius * b.sin()));
    }
}
for k in 0..15 {
    let x = -7.0 + 14.0 * k.to_float() / 14.0;
    spot_light(#{ position: vec3(x, 6.0, 0.0), direction: vec3(0, -1, 0), inner: 12, outer: 20,
                  attenuation: vec3(1.0, 0.045, 0.0075), diffuse: rgb(0.5, 0.5, 0.5),
                  specular: rgb(0.5, 0.5, 0.5) });
}
