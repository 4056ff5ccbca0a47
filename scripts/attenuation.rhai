// Attenuation: a row of point lights at the same height with different (kc, kl, kq),
// a = 1 / (kc + kl d + kq d^2). From left to right: a very fast falloff (1, 0.7, 1.8),
// the common "range 7" terms (1, 0.7, 0.44)... down to the gentle "range 50" terms, then
// linear only (1, 0.5, 0). Each light also shows on the sphere in front of it.

settings(#{ width: 640, height: 360, background: rgb(0, 0, 0) });
camera(#{ position: vec3(0, 6, 9), target: vec3(0, 0, 0), fov: 50 });

let floor = material(#{ ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.8, 0.8, 0.8),
                        specular: rgb(0.3, 0.3, 0.3), shininess: 16 });
plane(#{ size: 24, material: floor });

let terms = [vec3(1, 0.7, 1.8), vec3(1, 0.7, 0.44), vec3(1, 0.22, 0.2), vec3(1, 0.09, 0.032),
             vec3(1, 0.5, 0)];
for i in 0..5 {
    let x = -6.0 + 3.0 * i.to_float();
    point_light(#{ position: vec3(x, 1.0, 0), attenuation: terms[i],
                   color: rgb(0.45, 0.45, 0.45) });
    sphere(#{ radius: 0.3, segments: 32, rings: 16, position: vec3(x, 0.3, 1.6), material: floor });
}
