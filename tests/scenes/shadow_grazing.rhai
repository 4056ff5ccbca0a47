// Conformance: shadows. A low sun, 8 degrees above the plane: long shadows, and the place
// where shadow acne (surfaces shadowing themselves) and peter-panning (shadows detached
// from their casters) would show if the default bias were wrong.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
cube(#{ size: 0.6, position: vec3(-1.2, 0.3, 0.5), material: m });
sphere(#{ radius: 0.4, position: vec3(1.0, 0.4, -0.5), material: m });
directional_light(#{ direction: vec3(-1, -0.1405, -0.3), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.9, 0.9, 0.8), specular: rgb(1, 1, 1), cast_shadows: true });
