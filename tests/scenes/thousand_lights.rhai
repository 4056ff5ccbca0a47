// Conformance: 1024 point lights, more than a 64 KiB uniform array holds, so the lights
// come from the storage buffer (the other scenes use the uniform array).
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 9, 9), target: vec3(0, 0, 0), fov: 50 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, segments: 48, rings: 24, position: vec3(0, 0.8, 0), material: m });
for i in 0..32 {
    for j in 0..32 {
        let p = vec3(-6.0 + 12.0 * i.to_float() / 31.0, 0.4, -6.0 + 12.0 * j.to_float() / 31.0);
        point_light(#{ position: p, attenuation: vec3(1, 2, 6),
                       color: rgb(0.02 * i.to_float() / 31.0, 0.01, 0.02 * j.to_float() / 31.0) });
    }
}
