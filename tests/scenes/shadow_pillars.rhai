// Conformance: shadows. A point light inside a ring of eight pillars: its six-face shadow
// map casts a shadow outwards from every pillar, across the faces' seams.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 5, 6.5), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.3, 0.3, 0.3), shininess: 16 });
plane(#{ size: 12, material: m });
for k in 0..8 {
    let a = k.to_float() * PI() / 4.0;
    cylinder(#{ radius: 0.15, height: 1.6, position: vec3(1.5 * a.cos(), 0.8, 1.5 * a.sin()), material: m });
}
point_light(#{ position: vec3(0, 1.0, 0), attenuation: vec3(1, 0.1, 0.05), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 0.9, 0.8), cast_shadows: true });
