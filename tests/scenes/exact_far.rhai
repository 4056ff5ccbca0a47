// Conformance: exact spheres and cylinders about 1e4 from the origin (f32 spacing 1e-3):
// the GPU's ray starts camera-relative, so the surface stays exact there.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
let o = vec3(10000, 0, -10000);
camera(#{ position: o + vec3(0, 3, 6), target: o + vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m, position: o });
sphere(#{ radius: 0.8, exact: true, position: o + vec3(-0.6, 0.8, 0), material: m });
cylinder(#{ radius: 0.4, height: 1.4, exact: true, position: o + vec3(1.2, 0.7, 0.5), material: m });
point_light(#{ position: o + vec3(1.2, 1.8, 1), attenuation: vec3(1, 0.1, 0.05), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
spot_light(#{ position: o + vec3(-1, 3, 0), direction: vec3(0.2, -1, 0), inner: 15, outer: 25, color: rgb(0.5, 0.5, 0.5) });
