// Conformance: a minified checker at a grazing angle, where mipmapping matters
// (docs/shading-notes.md, "Textures"). 64x64 texels in squares of 4, repeated 10 times over
// a 40-unit ground seen from 1 unit above: near the camera a texel covers pixels, towards
// the horizon dozens of texels fall in one pixel and the mip levels (box-filtered in linear
// light) blend to grey. Pixels whose level of detail decides the colour are counted apart
// (docs/accuracy.md); the near part is magnified and exact.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1, 6), target: vec3(0, 0.2, -10), fov: 50 });
let m = material(#{ diffuse_map: "textures/checker64.png", uv_scale: 10, ambient: rgb(0.2, 0.2, 0.2),
                    diffuse: rgb(0.9, 0.9, 0.9), specular: rgb(0, 0, 0) });
plane(#{ size: 40, material: m });
directional_light(#{ direction: vec3(0.2, -1, -0.3), ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.7, 0.7, 0.7) });
