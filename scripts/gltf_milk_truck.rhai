// glTF: the Khronos sample Cesium Milk Truck (assets/gltf/CesiumMilkTruck, © 2017 Cesium,
// CC BY 4.0 with trademark limitations): several nodes, meshes and materials and a JPEG
// texture. A script reaches inside the file by node name: `truck.node("Wheels")` and
// `truck.node("Wheels.001")` are the axles (turning about their own Y, inside the file's
// Z-up group), keyed here by the script to turn half a turn in 2 s (the file's own wheel animation is
// not played yet).

settings(#{ width: 640, height: 360, frames: 48, background: rgb(0.8, 0.85, 0.9),
            ambient: rgb(0.3, 0.3, 0.3) });
let truck = gltf("../assets/gltf/CesiumMilkTruck/CesiumMilkTruck.gltf", #{ rotation: vec3(0, 90, 0) });
camera(#{ frame: truck });
for name in ["Wheels", "Wheels.001"] {
    let axle = truck.node(name);
    axle.key("rotation", 0, vec3(0, 0, 0), "turns");
    axle.key("rotation", 2, vec3(0, 180, 0));
}
plane(#{ size: 40, material: material(#{ diffuse: rgb(0.4, 0.4, 0.42), specular: rgb(0, 0, 0) }) });
directional_light(#{ direction: vec3(-0.5, -2, -1), cast_shadows: true });
