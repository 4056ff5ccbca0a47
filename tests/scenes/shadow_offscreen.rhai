// Conformance: shadows. The casters stand outside the view (a tall box behind the camera's
// left, a sphere above the top edge): only their shadows are in the picture.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 16, material: m });
cube(#{ size: 1, position: vec3(-3.5, 1.5, 6), scale: vec3(1, 3, 1), material: m });
sphere(#{ radius: 0.5, position: vec3(0.5, 4.5, 1), material: m });
directional_light(#{ direction: vec3(0.5, -1, -0.9), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.9, 0.9, 0.8), specular: rgb(1, 1, 1), cast_shadows: true });
