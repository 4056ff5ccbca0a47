// Conformance: maps on exact spheres and cylinders (docs/shading-notes.md, "Exact spheres
// and cylinders"). The uv is the true surface's, and the level of detail the true
// footprint's: a sphere with the 4x4 tiles turned so the seam faces the camera, a cylinder
// tilted to show its side and top cap with the checker and a half-bright specular map, a
// toon sphere, and a row of small far spheres where the checker is minified (mipmaps).
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.8, 6), target: vec3(0, 0.6, 0), fov: 45 });
plane(#{ size: 12, material: material(#{ diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0, 0, 0) }) });
let tiles = material(#{ diffuse_map: "textures/tiles4.png", ambient: rgb(0.2, 0.2, 0.2),
                        specular: rgb(0.5, 0.5, 0.5), shininess: 30 });
sphere(#{ radius: 0.7, exact: true, position: vec3(-1.9, 0.7, 0), rotation: vec3(0, 110, 0), material: tiles });
let boxed = material(#{ diffuse_map: "textures/checker8.png", specular_map: "textures/half_specular.png",
                        ambient: rgb(0.2, 0.2, 0.2), specular: rgb(0.9, 0.9, 0.9), shininess: 12 });
cylinder(#{ radius: 0.5, height: 1.1, exact: true, position: vec3(0, 0.7, 0), rotation: vec3(25, 35, 0),
            material: boxed });
let toon = material(#{ shading: "toon", bands: 3, edge: 0.25, edge_color: rgb(0.1, 0.1, 0.3),
                       diffuse_map: "textures/tiles4.png", ambient: rgb(0.1, 0.1, 0.1),
                       specular: rgb(0.6, 0.6, 0.6), shininess: 24 });
sphere(#{ radius: 0.7, exact: true, position: vec3(1.9, 0.7, 0), material: toon });
let fine = material(#{ diffuse_map: "textures/checker64.png", uv_scale: [4, 2],
                       ambient: rgb(0.2, 0.2, 0.2), specular: rgb(0.3, 0.3, 0.3), shininess: 20 });
for i in 0..5 {
    sphere(#{ radius: 0.25, exact: true, position: vec3(-2.4 + 1.2 * i, 2.2, -6), material: fine });
}
directional_light(#{ direction: vec3(-0.5, -1, -1), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.7, 0.7, 0.7),
                     specular: rgb(0.7, 0.7, 0.7) });
point_light(#{ position: vec3(2, 2.5, 2), attenuation: vec3(1, 0.1, 0.05), diffuse: rgb(0.6, 0.6, 0.5) });
