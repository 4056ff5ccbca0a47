// Conformance: toon shading (docs/shading-notes.md, "Toon shading"): three spheres with 2, 3 and 5
// diffuse bands, stepped specular highlights and darkened silhouettes (edge 0.25, a dark
// blue edge colour), under a directional and a point light, on a Phong ground.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 2, 7), target: vec3(0, 0.6, 0), fov: 45 });
plane(#{ size: 12, material: material(#{ diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0, 0, 0) }) });
let bands = [2, 3, 5];
for i in 0..3 {
    let m = material(#{ shading: "toon", bands: bands[i], edge: 0.25, edge_color: rgb(0.1, 0.1, 0.3),
                        ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.9, 0.5, 0.3),
                        specular: rgb(0.6, 0.6, 0.6), shininess: 24 });
    sphere(#{ radius: 0.7, segments: 64, rings: 32, position: vec3(-2.0 + 2.0 * i.to_float(), 0.7, 0), material: m });
}
directional_light(#{ direction: vec3(-0.5, -1, -1), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.7, 0.7, 0.7),
                     specular: rgb(0.7, 0.7, 0.7) });
point_light(#{ position: vec3(2, 2.5, 2), attenuation: vec3(1, 0.1, 0.05), diffuse: rgb(0.6, 0.6, 0.5) });
