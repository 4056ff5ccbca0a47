// Conformance: an OBJ mesh with MTL materials and flat normals (footlight's own pine).
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 2, 5), target: vec3(0, 1.1, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
mesh("../../assets/models/pine.obj", #{ rotation: vec3(0, 10, 0) });
directional_light(#{ direction: vec3(-1, -1, -1), ambient: rgb(0.3, 0.3, 0.3), color: rgb(0.9, 0.9, 0.8) });
point_light(#{ position: vec3(1, 1.5, 1.5), attenuation: vec3(1, 0.2, 0.1), color: rgb(0.6, 0.5, 0.3) });
