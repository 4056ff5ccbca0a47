// bench_geometry: the geometry-heavy scene footlight's lossless skips are measured on
// (docs/performance.md). 150 spheres of 64x32 segments (614,400 triangles in all) and one
// light: 100 spheres stand in ten rows one behind another, drawn from the back row to
// the front (the worst order for a depth test); 50 lie outside the view (a third of all).
// The light circles during the first half second and then holds still, so frames 12..23
// show the same picture as frame 12.
//
//   footlight render scripts/bench_geometry.rhai              (all skips)
//   footlight render scripts/bench_geometry.rhai --no-skip    (none)
//   footlight render scripts/bench_geometry.rhai --no-skip=cull   (one off)

settings(#{ width: 640, height: 360, fps: 24, frames: 24,
            background: rgb(0.02, 0.02, 0.03), ambient: rgb(0.03, 0.03, 0.03) });
camera(#{ position: vec3(0, 3.5, 10), target: vec3(0, 0.3, -4), fov: 45 });

plane(#{ size: 60, material: material(#{ diffuse: rgb(0.55, 0.55, 0.6), specular: rgb(0.1, 0.1, 0.1),
                                         shininess: 8 }) });

// Ten rows of ten, the back row first.
for row in 0..10 {
    let z = -12.0 + 1.3 * row.to_float();
    for k in 0..10 {
        let x = -4.5 + k.to_float();
        let hue = (row * 10 + k).to_float() / 100.0;
        sphere(#{ radius: 0.45, segments: 64, rings: 32, position: vec3(x, 0.45, z),
                  material: material(#{ diffuse: rgb(0.25 + 0.7 * hue, 0.45, 0.95 - 0.7 * hue),
                                        specular: rgb(0.7, 0.7, 0.7), shininess: 40 }) });
    }
}
// Outside the view: behind the camera, and far to either side.
for k in 0..10 {
    let x = -4.5 + k.to_float();
    sphere(#{ radius: 0.45, segments: 64, rings: 32, position: vec3(x, 0.45, 16.0) });
    sphere(#{ radius: 0.45, segments: 64, rings: 32, position: vec3(x, 0.45, 20.0) });
    sphere(#{ radius: 0.45, segments: 64, rings: 32, position: vec3(-45.0 - x, 0.45, -4.0) });
    sphere(#{ radius: 0.45, segments: 64, rings: 32, position: vec3(45.0 + x, 0.45, -4.0) });
    sphere(#{ radius: 0.45, segments: 64, rings: 32, position: vec3(x, 30.0, -4.0) });
}

// One light, circling above the rows for frames 0..12, then still.
let lamp = point_light(#{ attenuation: vec3(1, 0.02, 0.004), color: rgb(1.0, 0.95, 0.85),
                          ambient: rgb(0.02, 0.02, 0.02) });
for f in 0..13 {
    let th = 2.0 * PI() * f.to_float() / 12.0;
    lamp.key("position", f.to_float() / 24.0, vec3(4.0 * th.cos(), 3.0, -2.0 + 4.0 * th.sin()));
}
