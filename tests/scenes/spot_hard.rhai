// Conformance: a spot light alone, inner 25 and outer 25 degrees.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, segments: 48, rings: 24, position: vec3(0, 0.8, 0), material: m });
spot_light(#{ position: vec3(0.5, 4, 1), direction: vec3(-0.1, -1, -0.25), inner: 25, outer: 25, attenuation: vec3(1, 0.02, 0.01), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
