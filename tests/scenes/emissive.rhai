// Conformance: emission (docs/shading-notes.md, "Lighting"): a bulb that only gives off
// light (an exact sphere, no other term), a lit mesh that glows a little as well, and a
// toon cube whose darkened silhouette keeps its emission, under a point light at the bulb.
settings(#{ width: 160, height: 90, background: rgb(0.02, 0.02, 0.03) });
camera(#{ position: vec3(0, 2, 7), target: vec3(0, 0.8, 0), fov: 45 });
plane(#{ size: 12, material: material(#{ diffuse: rgb(0.4, 0.4, 0.4), specular: rgb(0.1, 0.1, 0.1) }) });
let bulb = material(#{ ambient: rgb(0, 0, 0), diffuse: rgb(0, 0, 0), specular: rgb(0, 0, 0),
                       emissive: rgb(1, 0.85, 0.5) });
sphere(#{ radius: 0.3, position: vec3(0, 2, 0), material: bulb, shadows: false });
let glowing = material(#{ diffuse: rgb(0.2, 0.5, 0.8), specular: rgb(0.5, 0.5, 0.5), shininess: 40,
                          emissive: rgb(0.1, 0.05, 0.0) });
sphere(#{ radius: 0.7, segments: 48, rings: 24, position: vec3(-1.8, 0.7, 0), material: glowing });
let toon = material(#{ shading: "toon", bands: 3, edge: 0.3, edge_color: rgb(0.1, 0.1, 0.2),
                       diffuse: rgb(0.9, 0.4, 0.2), emissive: rgb(0.05, 0.1, 0.05) });
cube(#{ size: 1.2, position: vec3(1.8, 0.6, 0), rotation: vec3(0, 30, 0), material: toon });
point_light(#{ position: vec3(0, 2, 0), attenuation: vec3(1, 0.1, 0.05), color: rgb(1, 0.85, 0.5) });
directional_light(#{ direction: vec3(-0.5, -1, -1), ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.4, 0.4, 0.4) });
