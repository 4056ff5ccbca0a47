// Spot cones side by side, from above-front: a hard-edged cone (inner == outer), a smooth
// one (inner 10, outer 30) and an almost hard one (inner 24, outer 25). The cone scales
// the diffuse and specular terms; each light's ambient term stays (shading.md).

settings(#{ width: 640, height: 360, background: rgb(0, 0, 0) });
camera(#{ position: vec3(0, 7, 7), target: vec3(0, 0, 0), fov: 50 });

let floor = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8),
                        specular: rgb(0.4, 0.4, 0.4), shininess: 32 });
plane(#{ size: 20, material: floor });
for x in [-4, 0, 4] {
    sphere(#{ radius: 0.5, segments: 48, rings: 24, position: vec3(x, 0.5, 1.2), material: floor });
}

let cones = [[20, 20], [10, 30], [24, 25]];
for i in 0..3 {
    let x = -4.0 + 4.0 * i.to_float();
    spot_light(#{ position: vec3(x, 5, 0), direction: vec3(0, -1, 0),
                  inner: cones[i][0], outer: cones[i][1], attenuation: vec3(1, 0, 0.01),
                  ambient: rgb(0.02, 0.02, 0.02), color: rgb(1, 0.95, 0.85) });
}
