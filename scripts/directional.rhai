// Exercise 1, directional Phong: one directional light (a sun) over three spheres whose
// materials differ only in their specular exponent (8, 32, 128), on a matte floor. The
// diffuse term max(N.L, 0) is the same on all three; the highlight narrows as the
// shininess grows. The light's ambient term lights the shadowed sides evenly.

settings(#{ width: 640, height: 360, background: rgb(0.02, 0.02, 0.04) });
camera(#{ position: vec3(0, 2.2, 7), target: vec3(0, 0.6, 0), fov: 45 });

plane(#{ size: 20, material: material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.35, 0.35, 0.38),
                                         specular: rgb(0, 0, 0) }) });
let shininess = [8, 32, 128];
for i in 0..3 {
    let m = material(#{ ambient: rgb(0.2, 0.05, 0.05), diffuse: rgb(0.75, 0.15, 0.12),
                        specular: rgb(0.8, 0.8, 0.8), shininess: shininess[i] });
    sphere(#{ radius: 0.8, segments: 64, rings: 32, position: vec3(-2.2 + 2.2 * i.to_float(), 0.8, 0),
              material: m });
}

directional_light(#{ direction: vec3(-0.6, -1, -0.5), ambient: rgb(0.25, 0.25, 0.25),
                     diffuse: rgb(0.9, 0.88, 0.8), specular: rgb(1, 1, 1) });
