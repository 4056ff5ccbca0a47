// glTF skins and morph targets: the Khronos samples SimpleSkin (© 2017 javagl, CC0; a strip
// whose two joints a clip bends) and AnimatedMorphCube (© 2017 Microsoft, CC0; a cube whose
// two morph targets a `weights` clip blends). Both clips play by themselves, posed once a
// frame for both renderers (docs/scripting.md, "Skins and morph targets"); here they loop
// over the scene's four seconds, and the strip casts its bending shadow on the floor.

settings(#{ width: 640, height: 360, frames: 96, background: rgb(0.8, 0.85, 0.9),
            ambient: rgb(0.3, 0.3, 0.3) });
let strip = gltf("../assets/gltf/SimpleSkin/SimpleSkin.gltf",
                 #{ position: vec3(-1.6, 0, 0), repeat: true });
let cube = gltf("../assets/gltf/AnimatedMorphCube/AnimatedMorphCube.gltf",
                #{ position: vec3(1.2, 0.8, 0), rotation: vec3(20, 35, 0), scale: 0.5, repeat: true });
plane(#{ size: 20, material: material(#{ diffuse: rgb(0.4, 0.4, 0.42), specular: rgb(0, 0, 0) }) });
camera(#{ position: vec3(0, 2.2, 6.5), target: vec3(0, 0.9, 0) });
directional_light(#{ direction: vec3(-0.4, -2, -1.2), cast_shadows: true });
