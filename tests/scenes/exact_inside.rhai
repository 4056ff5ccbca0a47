// Conformance: exact spheres and cylinders around and across the camera. The camera is
// inside a large sphere (its inner surface fills the background) and the near plane cuts a
// cylinder, whose inside shows where it is cut.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 0, 0), target: vec3(0, 0, -1), fov: 60, near: 0.5, far: 50 });
let wall = material(#{ ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.5, 0.5, 0.6), specular: rgb(0.2, 0.2, 0.2), shininess: 8 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.5, 0.4), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
sphere(#{ radius: 6, exact: true, material: wall });
cylinder(#{ radius: 0.6, height: 3, exact: true, position: vec3(0.4, -0.3, -0.6), rotation: vec3(90, 0, 0), material: m });
sphere(#{ radius: 0.7, exact: true, position: vec3(-1.2, 0.3, -3), material: m });
point_light(#{ position: vec3(1, 1.5, -1), attenuation: vec3(1, 0.1, 0.02), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
