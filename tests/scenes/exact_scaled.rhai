// Conformance: exact spheres and cylinders under any transform: a non-uniformly scaled and
// rotated sphere (an ellipsoid), a mirrored cylinder (a negative scale), and a sphere in a
// scaled, rotated group. The reference intersects each ray in the object's own coordinates.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.5, 5), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.6, 0.7, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
sphere(#{ radius: 0.6, exact: true, position: vec3(-1.6, 0, 0), scale: vec3(1.6, 0.6, 1), rotation: vec3(0, 30, 25), material: m });
cylinder(#{ radius: 0.4, height: 1.2, exact: true, position: vec3(0, 0, 0), scale: vec3(-1, 1, 0.7), rotation: vec3(35, 0, 20), material: m });
let g = group(#{ position: vec3(1.6, 0, 0), scale: vec3(1, 2, 1), rotation: vec3(0, 0, 40) });
let s = sphere(#{ radius: 0.4, exact: true, material: m });
s.parent = g;
point_light(#{ position: vec3(1, 3, 3), attenuation: vec3(1, 0.05, 0.01), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
directional_light(#{ direction: vec3(0.5, -0.5, -1), diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0.4, 0.4, 0.4) });
