// Conformance: exact spheres and cylinders. A grazing light across the terminator: the
// directional light comes from the side, so the lit edge of the true sphere runs down its
// middle, where a mesh's facets show most.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 0.5, 4), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.6, 0.6, 0.6), shininess: 24 });
sphere(#{ radius: 1, exact: true, position: vec3(-0.6, 0, 0), material: m });
cylinder(#{ radius: 0.5, height: 1.6, exact: true, position: vec3(1.3, 0, 0), material: m });
directional_light(#{ direction: vec3(-1, 0, 0.05), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.9, 0.9, 0.8), specular: rgb(1, 1, 1) });
