// glTF: the Khronos sample Cesium Milk Truck (assets/gltf/CesiumMilkTruck, © 2017 Cesium,
// CC BY 4.0 with trademark limitations): several nodes, meshes and materials and a JPEG
// texture. A script reaches inside the file by node name: `truck.node("Wheels")` is the
// front axle, turned here by the script's own keys while the truck drives past (the
// file's own wheel animation is not played yet).

settings(#{ width: 640, height: 360, frames: 48, background: rgb(0.8, 0.85, 0.9),
            ambient: rgb(0.3, 0.3, 0.3) });
let truck = gltf("../assets/gltf/CesiumMilkTruck/CesiumMilkTruck.gltf", #{ rotation: vec3(0, 90, 0) });
camera(#{ frame: truck });
truck.key("position", 0, vec3(-1.5, 0, 0));
truck.key("position", 2, vec3(1.5, 0, 0));
let axle = truck.node("Wheels");
axle.key("rotation", 0, vec3(0, 0, 0), "turns");
axle.key("rotation", 2, vec3(0, 0, -720));
plane(#{ size: 40, material: material(#{ diffuse: rgb(0.4, 0.4, 0.42), specular: rgb(0, 0, 0) }) });
directional_light(#{ direction: vec3(-0.5, -2, -1), cast_shadows: true });
