// Conformance: colours above 1 (clamped in 8-bit, kept in float).
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.5, 0.5, 0.5), diffuse: rgb(2, 1.5, 1), specular: rgb(3, 3, 3), shininess: 16 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, segments: 48, rings: 24, position: vec3(0, 0.8, 0), material: m });
point_light(#{ position: vec3(1, 2, 1.5), attenuation: vec3(1, 0.05, 0.02), ambient: rgb(1, 1, 1), color: rgb(4, 3.5, 3) });
