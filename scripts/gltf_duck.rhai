// glTF: the Khronos sample Duck (assets/gltf/Duck, © 2006 Sony, SCEA Shared Source License
// 1.0), loaded as it comes: its node `matrix`, its texture, its material mapped onto Phong
// (docs/scripting.md, "glTF"). The camera frames it from the front and a little above,
// and it turns once in 2 s on a floor of footlight's own.

settings(#{ width: 640, height: 360, frames: 48, background: rgb(0.55, 0.7, 0.85),
            ambient: rgb(0.25, 0.25, 0.3) });
let duck = gltf("../assets/gltf/Duck/Duck.gltf");
duck.key("rotation", 0, vec3(0, 0, 0), "turns");
duck.key("rotation", 2, vec3(0, 360, 0));
camera(#{ frame: duck });
plane(#{ size: 800, material: material(#{ diffuse: rgb(0.35, 0.5, 0.35), specular: rgb(0, 0, 0) }) });
directional_light(#{ direction: vec3(-1, -2, -1.5), diffuse: rgb(0.9, 0.9, 0.85), cast_shadows: true });
