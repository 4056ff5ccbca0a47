// glTF: the Khronos sample Cesium Milk Truck (assets/gltf/CesiumMilkTruck, © 2017 Cesium,
// CC BY 4.0 with trademark limitations): several nodes, meshes and materials, a JPEG
// texture, and the file's own animation, which turns the wheels: it plays by itself
// (docs/scripting.md, "glTF animation"), here looped over the scene's two seconds. A
// script reaches inside by node name too: `truck.node("Cesium_Milk_Truck")` is the body.

settings(#{ width: 640, height: 360, frames: 48, background: rgb(0.8, 0.85, 0.9),
            ambient: rgb(0.3, 0.3, 0.3) });
let truck = gltf("../assets/gltf/CesiumMilkTruck/CesiumMilkTruck.gltf",
                 #{ rotation: vec3(0, 90, 0), repeat: true });
camera(#{ frame: truck });
plane(#{ size: 40, material: material(#{ diffuse: rgb(0.4, 0.4, 0.42), specular: rgb(0, 0, 0) }) });
directional_light(#{ direction: vec3(-0.5, -2, -1), cast_shadows: true });
