// Conformance: a textured OBJ (docs/shading-notes.md, "Textures"): a tilted quad whose MTL
// gives it the checker with `map_Kd` (a path relative to the MTL, written with a Windows
// `\` separator), its OBJ `vt` coordinates putting v = 0 at the image's bottom row.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.2, 4), target: vec3(0, 0.8, 0), fov: 45 });
mesh("textures/quad.obj", #{ position: vec3(0, 0.8, 0), rotation: vec3(-10, 25, 5) });
directional_light(#{ direction: vec3(-0.3, -0.5, -1), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8) });
