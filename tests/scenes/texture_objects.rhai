// Conformance: textures on primitives and on a toon material (docs/shading-notes.md,
// "Textures"; where uv (0, 0) lies on each primitive: docs/scripting.md). A sphere with the
// 4x4 tiles (the seam at the back), a cube with the checker on every face and a specular
// map bright on one half of each face (the highlight is kept there and dimmed elsewhere),
// and a toon-shaded sphere whose bands and edge darkening multiply the texture's colour.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.8, 6), target: vec3(0, 0.6, 0), fov: 45 });
plane(#{ size: 12, material: material(#{ diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0, 0, 0) }) });
let tiles = material(#{ diffuse_map: "textures/tiles4.png", ambient: rgb(0.2, 0.2, 0.2),
                        specular: rgb(0.5, 0.5, 0.5), shininess: 30 });
sphere(#{ radius: 0.7, segments: 64, rings: 32, position: vec3(-1.9, 0.7, 0), rotation: vec3(0, 30, 0), material: tiles });
let boxed = material(#{ diffuse_map: "textures/checker8.png", specular_map: "textures/half_specular.png",
                        ambient: rgb(0.2, 0.2, 0.2), specular: rgb(0.9, 0.9, 0.9), shininess: 12 });
cube(#{ size: 1.1, position: vec3(0, 0.55, 0), rotation: vec3(0, 35, 0), material: boxed });
let toon = material(#{ shading: "toon", bands: 3, edge: 0.25, edge_color: rgb(0.1, 0.1, 0.3),
                       diffuse_map: "textures/tiles4.png", ambient: rgb(0.1, 0.1, 0.1),
                       specular: rgb(0.6, 0.6, 0.6), shininess: 24 });
sphere(#{ radius: 0.7, segments: 64, rings: 32, position: vec3(1.9, 0.7, 0), material: toon });
directional_light(#{ direction: vec3(-0.5, -1, -1), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.7, 0.7, 0.7),
                     specular: rgb(0.7, 0.7, 0.7) });
point_light(#{ position: vec3(2, 2.5, 2), attenuation: vec3(1, 0.1, 0.05), diffuse: rgb(0.6, 0.6, 0.5) });
