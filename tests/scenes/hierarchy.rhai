// Conformance: a spot light and a cube parented to a rotating, moving group (3 frames).
settings(#{ width: 160, height: 90, fps: 1, frames: 3, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
let arm = group(#{});
arm.key("position", 0, vec3(-1, 0, 0));
arm.key("position", 2, vec3(1, 0, 0));
arm.key("rotation", 0, vec3(0, 0, 0));
arm.key("rotation", 2, vec3(0, 120, 0));
arm.add(cube(#{ size: 0.6, position: vec3(1, 0.3, 0), material: m }));
spot_light(#{ parent: arm, position: vec3(1, 3, 0), direction: vec3(0, -1, 0.3), inner: 15, outer: 30, color: rgb(1, 0.9, 0.7) });
point_light(#{ parent: arm, position: vec3(-1, 1, 1), attenuation: vec3(1, 0.3, 0.2), color: rgb(0.3, 0.5, 1) });
