// glTF with its lights and camera: footlight's own lamp post (assets/gltf/lamp_post.gltf,
// made by tools/make_lamp_gltf.py). Its bulb (a KHR_lights_punctual point light, 6
// candela) and the spot under its head (25 candela, cone 20 to 34 degrees) become
// footlight lights by the documented rule (colour * intensity / pi, inverse-square
// falloff), and its camera `view` is the scene's. Nothing else lights the street.

settings(#{ width: 640, height: 360, background: rgb(0.02, 0.02, 0.05), ambient: rgb(0.03, 0.03, 0.05) });
gltf("../assets/gltf/lamp_post.gltf", #{ camera: "view" });
plane(#{ size: 20, material: material(#{ diffuse: rgb(0.5, 0.5, 0.5), specular: rgb(0.1, 0.1, 0.1), shininess: 8 }) });
cube(#{ size: 0.6, position: vec3(1.2, 0.3, 0.4), material: material(#{ diffuse: rgb(0.7, 0.2, 0.15) }) });
