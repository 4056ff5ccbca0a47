// Conformance: mirrored and per-axis wraps (docs/shading-notes.md, "Textures"), as glTF's
// samplers ask for them. The 4x4 texture of 16 colours read at uv * 2.5 - 0.75: on the
// left mirrored along both axes (every other repeat flipped, the edges blending with
// themselves), on the right mirrored along u and clamped along v.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 5, 0.8), target: vec3(0, 0, 0), fov: 45 });
let mirror = material(#{ diffuse_map: "textures/tiles4.png", uv_scale: 2.5, uv_offset: [-0.75, -0.75],
                         wrap: "mirror", ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });
let mixed = material(#{ diffuse_map: "textures/tiles4.png", uv_scale: 2.5, uv_offset: [-0.75, -0.75],
                        wrap: ["mirror", "clamp"], ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });
plane(#{ size: 2.2, position: vec3(-1.3, 0, 0), material: mirror });
plane(#{ size: 2.2, position: vec3(1.3, 0, 0), material: mixed });
directional_light(#{ direction: vec3(0, -1, -0.2), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8) });
