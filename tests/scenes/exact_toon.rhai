// Conformance: toon shading on exact spheres and cylinders: the bands and the edge
// darkening follow the true normal.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1, 4.5), target: vec3(0, 0, 0), fov: 45 });
let t = material(#{ shading: "toon", bands: 4, edge: 0.3, edge_color: rgb(0.1, 0.1, 0.1), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.5, 0.3), specular: rgb(0.6, 0.6, 0.6), shininess: 20 });
sphere(#{ radius: 1, exact: true, position: vec3(-0.8, 0, 0), material: t });
cylinder(#{ radius: 0.5, height: 1.5, exact: true, position: vec3(1.4, 0, 0), rotation: vec3(20, 0, 0), material: t });
directional_light(#{ direction: vec3(-1, -1, -1), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.9, 0.9, 0.9), specular: rgb(1, 1, 1) });
