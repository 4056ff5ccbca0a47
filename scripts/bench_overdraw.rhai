// bench_overdraw: the scene footlight's lossless skips are measured on (docs/performance.md).
// Six rows of eight dense spheres one behind another, drawn from the back row to the front
// (the worst order for a depth test), 24 more spheres outside the view (a third of all),
// 40 point lights that drift for the first second, then hold still: frames 24..47 show
// the same picture as frame 24.
//
//   footlight render scripts/bench_overdraw.rhai            (all skips)
//   footlight render scripts/bench_overdraw.rhai --no-skip  (none)

settings(#{ width: 640, height: 360, fps: 24, frames: 48,
            background: rgb(0.02, 0.02, 0.03), ambient: rgb(0.03, 0.03, 0.03) });
camera(#{ position: vec3(0, 1.6, 9), target: vec3(0, 0.9, 0), fov: 45 });

plane(#{ size: 60, material: material(#{ diffuse: rgb(0.5, 0.5, 0.55), specular: rgb(0.1, 0.1, 0.1),
                                         shininess: 8 }) });

// Back row first.
for row in 0..6 {
    let z = -10.0 + 2.0 * row.to_float();
    for k in 0..8 {
        let x = -3.5 + k.to_float();
        let hue = k.to_float() / 8.0;
        sphere(#{ radius: 0.55, segments: 96, rings: 48, position: vec3(x, 0.9, z),
                  material: material(#{ diffuse: rgb(0.3 + 0.6 * hue, 0.4, 0.9 - 0.6 * hue),
                                        specular: rgb(0.8, 0.8, 0.8), shininess: 48 }) });
    }
}
// Outside the view: behind the camera, and far to either side.
for k in 0..8 {
    let x = -3.5 + k.to_float();
    sphere(#{ radius: 0.55, segments: 96, rings: 48, position: vec3(x, 0.9, 14.0) });
    sphere(#{ radius: 0.55, segments: 96, rings: 48, position: vec3(-40.0 - x, 0.9, -4.0) });
    sphere(#{ radius: 0.55, segments: 96, rings: 48, position: vec3(40.0 + x, 0.9, -4.0) });
}

// 40 point lights over the rows, drifting sideways during the first second.
for k in 0..40 {
    let x = -4.5 + 9.0 * ((k % 8).to_float() / 7.0);
    let z = -10.0 + 2.5 * (k / 8).to_float();
    let warm = (k % 3).to_float() / 2.0;
    let light = point_light(#{ position: vec3(x, 2.4, z), attenuation: vec3(1.0, 0.35, 0.44),
                               diffuse: rgb(0.5 + 0.5 * warm, 0.6, 1.0 - 0.5 * warm),
                               specular: rgb(0.5, 0.5, 0.5) });
    light.key("position", 0.0, vec3(x, 2.4, z));
    light.key("position", 1.0, vec3(x + 0.8, 2.4, z));
}
