// Conformance: one point light with four attenuations (kc, kl, kq), one per frame.
settings(#{ width: 160, height: 90, fps: 1, frames: 4, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, segments: 48, rings: 24, position: vec3(0, 0.8, 0), material: m });
let p = point_light(#{ position: vec3(-1, 1.5, 1.5), ambient: rgb(0.2, 0.2, 0.2), color: rgb(1, 1, 1) });
p.key("attenuation", 0, vec3(1, 0, 0), "step");
p.key("attenuation", 1, vec3(1, 0.5, 0), "step");
p.key("attenuation", 2, vec3(1, 0, 0.5), "step");
p.key("attenuation", 3, vec3(0.2, 0.3, 0.1), "step");
