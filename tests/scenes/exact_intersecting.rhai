// Conformance: depth between exact surfaces and meshes. Two spheres that intersect (their
// seam a true circle), a sphere half sunk into a plane (cut along the true circle), and a
// cylinder through a cube.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 2.5, 5), target: vec3(0, 0.3, 0), fov: 45 });
let a = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.4, 0.3), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
let b = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.3, 0.5, 0.7), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 10, material: b });
sphere(#{ radius: 0.7, exact: true, position: vec3(-1.6, 0.6, 0), material: a });
sphere(#{ radius: 0.6, exact: true, position: vec3(-0.9, 0.7, 0.3), material: b });
sphere(#{ radius: 0.8, exact: true, position: vec3(0.4, 0, 0.2), material: a });
cube(#{ size: 0.8, position: vec3(1.8, 0.4, 0), material: b });
cylinder(#{ radius: 0.25, height: 1.6, exact: true, position: vec3(1.8, 0.5, 0), rotation: vec3(0, 0, 70), material: a });
directional_light(#{ direction: vec3(-0.5, -1, -0.6), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(1, 1, 1) });
point_light(#{ position: vec3(0, 2, 2), attenuation: vec3(1, 0.2, 0.05), color: rgb(0.5, 0.5, 0.5) });
