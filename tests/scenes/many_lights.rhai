// Conformance: 72 lights summed (48 point lights, 24 spot lights) and a directional one.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 9, 9), target: vec3(0, 0, 0), fov: 50 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, segments: 48, rings: 24, position: vec3(0, 0.8, 0), material: m });
directional_light(#{ direction: vec3(0, -1, -1), diffuse: rgb(0.05, 0.05, 0.05), specular: rgb(0, 0, 0) });
for i in 0..8 {
    for j in 0..9 {
        let p = vec3(-5.6 + 1.6 * i.to_float(), 0.6, -5.6 + 1.4 * j.to_float());
        let c = rgb(0.05 + 0.1 * i.to_float(), 0.4, 0.9 - 0.1 * j.to_float()) * 0.15;
        if (i + j) % 3 == 0 {
            spot_light(#{ position: p + vec3(0, 1, 0), direction: vec3(0, -1, 0), inner: 20, outer: 40, attenuation: vec3(1, 0.5, 0.5), color: c });
        } else {
            point_light(#{ position: p, attenuation: vec3(1, 0.7, 1.8), color: c });
        }
    }
}
