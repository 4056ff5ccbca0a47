// Conformance: a magnified texture (docs/shading-notes.md, "Textures"). An 8x8 checker of
// two colours far apart in every channel, each texel 10-20 pixels wide: texel interiors are
// the texel's own colour (sRGB-decoded, times the lighting), the rows between them the
// bilinear blend. The plane is turned so no texel edge lines up with the pixel grid.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 4, 1.2), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ diffuse_map: "textures/checker8.png", ambient: rgb(0.3, 0.3, 0.3),
                    diffuse: rgb(0.9, 0.9, 0.9), specular: rgb(0.3, 0.3, 0.3), shininess: 16 });
plane(#{ size: 3, rotation: vec3(0, 20, 0), material: m });
directional_light(#{ direction: vec3(-0.3, -1, -0.4), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8) });
