// Conformance: wrap modes (docs/shading-notes.md, "Textures"). The same 4x4 texture of 16
// colours on two squares, read at uv * 2.5 - 0.75: on the left it repeats (the edges
// blend with the opposite side), on the right it is clamped (the edge texels stretch
// outwards).
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 5, 0.8), target: vec3(0, 0, 0), fov: 45 });
let repeat = material(#{ diffuse_map: "textures/tiles4.png", uv_scale: 2.5, uv_offset: [-0.75, -0.75],
                         ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });
let clamp = material(#{ diffuse_map: "textures/tiles4.png", uv_scale: 2.5, uv_offset: [-0.75, -0.75],
                        wrap: "clamp", ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });
plane(#{ size: 2.2, position: vec3(-1.3, 0, 0), material: repeat });
plane(#{ size: 2.2, position: vec3(1.3, 0, 0), material: clamp });
directional_light(#{ direction: vec3(0, -1, -0.2), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8) });
