// Conformance: exact spheres and cylinders in rows one behind another, two of them
// intersecting, under twelve point lights: they overlap on screen enough, for that many
// lights, that the GPU draws the exact front pre-pass (docs/performance.md, "Exact spheres
// and cylinders"), and its picture is checked against the reference with it.
settings(#{ width: 160, height: 90, background: rgb(0.02, 0.02, 0.03), ambient: rgb(0.03, 0.03, 0.03) });
camera(#{ position: vec3(0, 0.9, 6.5), target: vec3(0, 0.4, 0), fov: 45 });
plane(#{ size: 30, material: material(#{ diffuse: rgb(0.5, 0.5, 0.55), specular: rgb(0.1, 0.1, 0.1), shininess: 8 }) });
for row in 0..4 {
    let z = -1.3 * row.to_float();
    for k in 0..6 {
        let x = -2.5 + k.to_float() + 0.3 * row.to_float();
        let hue = k.to_float() / 6.0;
        let m = material(#{ diffuse: rgb(0.3 + 0.6 * hue, 0.4, 0.9 - 0.6 * hue), specular: rgb(0.8, 0.8, 0.8), shininess: 48 });
        if (row + k) % 5 == 2 {
            cylinder(#{ radius: 0.4, height: 1.1, position: vec3(x, 0.55, z), rotation: vec3(0, 20.0 * k.to_float(), 0), material: m });
        } else {
            sphere(#{ radius: 0.55, position: vec3(x, 0.55, z), material: m });
        }
    }
}
// Two that cut into each other in front.
sphere(#{ radius: 0.45, position: vec3(-0.3, 0.45, 1.2), material: material(#{ diffuse: rgb(0.9, 0.3, 0.2) }) });
sphere(#{ radius: 0.45, position: vec3(0.2, 0.5, 1.3), material: material(#{ diffuse: rgb(0.2, 0.8, 0.3) }) });
for k in 0..12 {
    let x = -3.0 + 6.0 * ((k % 4).to_float() / 3.0);
    let z = 1.5 - 2.0 * (k / 4).to_float();
    let warm = (k % 3).to_float() / 2.0;
    point_light(#{ position: vec3(x, 2.2, z), attenuation: vec3(1.0, 0.35, 0.44),
                   diffuse: rgb(0.5 + 0.5 * warm, 0.6, 1.0 - 0.5 * warm), specular: rgb(0.5, 0.5, 0.5) });
}
