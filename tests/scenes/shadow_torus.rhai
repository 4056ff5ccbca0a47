// Conformance: shadows. A torus (tests/scenes/shadows/torus.obj) tilted under a directional
// light shadows itself: its far side falls in the shadow of its near side.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
mesh("shadows/torus.obj", #{ position: vec3(0, 1.0, 0), rotation: vec3(50, 0, 20), scale: 1.2, material: m });
directional_light(#{ direction: vec3(0.3, -1, -0.6), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.9, 0.9, 0.8), specular: rgb(1, 1, 1), cast_shadows: true });
