// Conformance: exact spheres and cylinders in rows, at many rotations and non-uniform
// scales under a wide view (fov 60), so their boxes are seen at every angle, some faces
// nearly edge-on, beside and behind each other on a plane.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.5, 6), target: vec3(0, 0.3, 0), fov: 60 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.6, 0.6, 0.6), shininess: 32 });
plane(#{ size: 30, material: m });
for i in 0..7 {
    for j in 0..5 {
        let x = -6.0 + 2.0 * i.to_float();
        let z = -4.0 + 2.0 * j.to_float();
        if (i + j) % 2 == 0 {
            sphere(#{ radius: 0.5, exact: true, position: vec3(x, 0.5, z), scale: vec3(1.0, 1.0 + 0.2 * j.to_float(), 1.0), rotation: vec3(10.0 * i.to_float(), 20.0 * j.to_float(), 0), material: m });
        } else {
            cylinder(#{ radius: 0.35, height: 1.2, exact: true, position: vec3(x, 0.6, z), rotation: vec3(15.0 * j.to_float(), 25.0 * i.to_float(), 30.0), material: m });
        }
    }
}
point_light(#{ position: vec3(2, 3, 3), attenuation: vec3(1, 0.05, 0.01), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
directional_light(#{ direction: vec3(-0.5, -1, -0.7), diffuse: rgb(0.4, 0.4, 0.4), specular: rgb(0.4, 0.4, 0.4) });
