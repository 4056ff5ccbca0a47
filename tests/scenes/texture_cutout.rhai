// Conformance: cut-outs (docs/shading-notes.md, "Textures"; glTF's alphaMode MASK). A 16x16
// image whose alpha is a disc, 1 in the middle and falling to 0 at the corners, on two
// squares with alpha_cutoff 0.5 and 0.9 over a lit floor: where the alpha (filtered as the
// colour is) is below the cutoff the square is not there, and the floor shows through, in
// both renderers; the edge of the disc is where they may differ.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.2, 4), target: vec3(0, 0.5, 0), fov: 45 });
plane(#{ size: 8, material: material(#{ diffuse: rgb(0.3, 0.35, 0.3), specular: rgb(0, 0, 0) }) });
let half = material(#{ diffuse_map: "textures/disc_alpha.png", alpha_cutoff: 0.5, specular: rgb(0, 0, 0) });
let most = material(#{ diffuse_map: "textures/disc_alpha.png", alpha_cutoff: 0.9, specular: rgb(0, 0, 0) });
plane(#{ size: 1.4, position: vec3(-0.8, 0.75, 0), rotation: vec3(90, 0, 0), material: half });
plane(#{ size: 1.4, position: vec3(0.8, 0.75, 0), rotation: vec3(90, 0, 0), material: most });
directional_light(#{ direction: vec3(-0.3, -1, -0.6), ambient: rgb(0.2, 0.2, 0.2) });
