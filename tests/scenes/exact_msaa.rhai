// Conformance: exact spheres and cylinders with 4x MSAA (docs/shading-notes.md, "Exact
// spheres and cylinders"): each sample casts its own ray, so the silhouette is resolved per
// sample, against the background, the plane a sphere is half sunk into, and a cube.
settings(#{ width: 160, height: 90, samples: 4, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.8, exact: true, position: vec3(0, 0.8, 0), material: m });
sphere(#{ radius: 0.6, exact: true, position: vec3(-2.2, 0.0, -0.5), material: m });
cube(#{ size: 0.7, rotation: vec3(10, 35, 0), position: vec3(1.8, 0.4, 0.6), material: m });
cylinder(#{ radius: 0.3, height: 1.2, exact: true, rotation: vec3(0, 0, 70), position: vec3(-1.2, 0.5, 1.2), material: m });
directional_light(#{ direction: vec3(-1, -2, -0.5), ambient: rgb(0.1, 0.1, 0.1), color: rgb(0.9, 0.9, 0.8) });
