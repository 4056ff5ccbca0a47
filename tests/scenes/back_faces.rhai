// Conformance: back faces (no culling): planes seen from behind, lit from their front and back.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, -2, 5), target: vec3(0, 0.5, 0), fov: 50 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
// The ground plane's normal is +Y; the camera below it sees its back.
plane(#{ size: 8, material: m });
// A wall facing away from the camera (normal -Z after the rotation).
plane(#{ size: 3, rotation: vec3(-90, 0, 0), position: vec3(0, 1.5, -1), material: m });
point_light(#{ position: vec3(0, 1, -2.5), attenuation: vec3(1, 0.1, 0.05), ambient: rgb(0.2, 0.2, 0.2), color: rgb(1, 1, 1) });
point_light(#{ position: vec3(1, -1, 2), attenuation: vec3(1, 0.1, 0.05), color: rgb(0.5, 0.5, 1) });
