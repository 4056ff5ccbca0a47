// Water: a material with its own shader (shaders/water.wgsl, documented in docs/shaders.md).
// - the pool's surface is one flat plane; the shader's travelling waves tilt its normal per
//   fragment and read the frame's time, so every frame differs although nothing is keyed;
// - the waves are lit by the scene's own lights through light_surface(): a low sun and a
//   warm lamp that circles the pool (update() moves it), whose highlight glints on the waves;
// - the stones around the pool are plain Phong materials.

settings(#{ width: 640, height: 360, fps: 24, duration: 2, background: rgb(0.30, 0.45, 0.65) });
camera(#{ position: vec3(0, 3.2, 7.5), target: vec3(0, 0, 0), fov: 45 });

let water = material(#{ shader: "../shaders/water.wgsl", ambient: rgb(0.4, 0.4, 0.4),
                        specular: rgb(0.9, 0.9, 0.9), shininess: 120 });
let stone = material(#{ ambient: rgb(0.25, 0.25, 0.25), diffuse: rgb(0.45, 0.42, 0.38),
                        specular: rgb(0.1, 0.1, 0.1), shininess: 8 });
let sand = material(#{ ambient: rgb(0.3, 0.28, 0.22), diffuse: rgb(0.62, 0.55, 0.4),
                       specular: rgb(0, 0, 0) });
plane(#{ size: 8, material: water });
plane(#{ size: 40, position: vec3(0, -0.05, 0), material: sand });
for i in 0..10 {
    let a = i.to_float() * 36.0;
    let r = 4.2 + 0.3 * (i % 3).to_float();
    sphere(#{ radius: 0.45 + 0.1 * (i % 2).to_float(), position: vec3(r * a.to_radians().cos(), 0.05, r * a.to_radians().sin()),
              scale: vec3(1.3, 0.6, 1.0), rotation: vec3(0, a, 0), material: stone });
}

directional_light(#{ direction: vec3(-0.6, -0.35, -1), ambient: rgb(0.15, 0.15, 0.18),
                     diffuse: rgb(0.8, 0.75, 0.65), specular: rgb(1, 0.95, 0.85) });
let lamp = point_light(#{ position: vec3(2.5, 1.2, 0), attenuation: vec3(1, 0.2, 0.08),
                          diffuse: rgb(1, 0.6, 0.3), specular: rgb(1, 0.7, 0.4) });

// The lamp circles the pool once over the two seconds.
fn update(t, frame) {
    let a = t * 180.0;
    lamp.position = vec3(2.5 * a.to_radians().cos(), 1.2, 2.5 * a.to_radians().sin());
}
