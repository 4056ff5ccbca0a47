// Conformance: a rotated texture transform (docs/shading-notes.md, "Textures"; glTF's
// KHR_texture_transform rotation). The 4x4 texture of 16 colours on a square, read at
// rotate(uv * 1.5, 30 degrees) + (0.2, -0.4) and repeated, in both renderers: the tiles
// stand turned, their sizes and the mip level the same as unrotated.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 5, 0.8), target: vec3(0, 0, 0), fov: 45 });
let turned = material(#{ diffuse_map: "textures/tiles4.png", uv_scale: 1.5, uv_offset: [0.2, -0.4],
                         uv_rotation: 30, ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });
plane(#{ size: 3.5, material: turned });
directional_light(#{ direction: vec3(0, -1, -0.2), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8) });
