// Conformance: non-uniform scale (an ellipsoid, a squashed cube), normals by the normal matrix.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, segments: 64, rings: 32, scale: vec3(2.2, 0.6, 0.9), rotation: vec3(0, 30, 20), position: vec3(-0.5, 0.9, 0), material: m });
cube(#{ size: 0.8, scale: vec3(0.4, 1.8, 1), rotation: vec3(0, 45, 0), position: vec3(1.8, 0.72, 0.5), material: m });
directional_light(#{ direction: vec3(-1, -1.5, -1), ambient: rgb(0.1, 0.1, 0.1), color: rgb(0.8, 0.8, 0.8) });
point_light(#{ position: vec3(0, 2, 2), attenuation: vec3(1, 0.1, 0.05), color: rgb(0.6, 0.6, 0.6) });
