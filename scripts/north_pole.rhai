// The practical's project scene: the North Pole at night.
// - snow: a wide bluish-white ground with soft drifts (a texture repeated every 2 units),
//   glossy only where its specular map has sparkles, and snowflakes that fall through
//   the frames (small spheres made once, moved by update(), wrapping back to the top);
// - an igloo: a flattened half-buried sphere with a cylinder for its entrance tunnel, and
//   a round wooden door (footlight's wood grain texture) at the tunnel's mouth;
// - pine trees (assets/models/pine.obj, with the colours of its MTL);
// - a toon-shaded snowman: three spheres with 3 diffuse bands, a dark outline where the
//   surface turns away from the camera (edge), a carrot nose (a cylinder) and coal eyes;
// - the aurora: a point light keyed along the sky above the scene, its colour keyed from
//   green through teal to violet, with a "smooth" (cubic) path; a dim blue moonlight
//   (directional, casting shadows: the snowman and the pines stand on the snow) keeps the
//   shadowed sides readable; a warm lamp glows in the igloo door.
// Render with --show-lights to see where the lights are as they move.

settings(#{ width: 640, height: 360, fps: 24, duration: 4, background: rgb(0.005, 0.01, 0.03),
            ambient: rgb(0.02, 0.03, 0.05) });
camera(#{ position: vec3(0, 2.6, 9.5), target: vec3(0, 1.0, 0), fov: 45 });

let snow = material(#{ ambient: rgb(0.5, 0.55, 0.65), diffuse: rgb(0.9, 0.92, 1.0),
                       specular: rgb(0.9, 0.9, 1.0), shininess: 40, uv_scale: 20,
                       diffuse_map: "../assets/textures/snow.png",
                       specular_map: "../assets/textures/snow_sparkle.png" });
let wood = material(#{ ambient: rgb(0.4, 0.4, 0.4), diffuse: rgb(1, 1, 1), specular: rgb(0.1, 0.08, 0.05),
                       shininess: 8, diffuse_map: "../assets/textures/wood.png" });
let ice = material(#{ ambient: rgb(0.45, 0.5, 0.6), diffuse: rgb(0.8, 0.88, 0.95),
                      specular: rgb(0.6, 0.6, 0.7), shininess: 40 });
plane(#{ size: 40, material: snow });

// The igloo and its tunnel.
sphere(#{ radius: 1.6, segments: 64, rings: 32, position: vec3(-2.6, -0.2, -1.2), scale: vec3(1, 0.8, 1),
          material: ice });
let tunnel = cylinder(#{ radius: 0.55, height: 1.2, segments: 48, position: vec3(-2.0, 0.35, 0.2),
                         rotation: vec3(90, -25, 0), material: ice });
// The door: a thin disc at the tunnel's mouth, 0.58 along its axis (sin, 0, cos of -25 deg).
cylinder(#{ radius: 0.47, height: 0.04, segments: 48, position: vec3(-2.245, 0.35, 0.726),
            rotation: vec3(90, -25, 0), material: wood });

// Pines around the back.
for i in 0..7 {
    let x = -6.0 + 2.0 * i.to_float();
    let z = -5.5 - (i % 3).to_float();
    mesh("../assets/models/pine.obj", #{ position: vec3(x, 0, z), scale: 1.7 + 0.3 * (i % 2).to_float() });
}

// The snowman, toon-shaded.
let body = material(#{ shading: "toon", bands: 3, edge: 0.3, edge_color: rgb(0.15, 0.18, 0.3),
                       ambient: rgb(0.5, 0.55, 0.65), diffuse: rgb(0.95, 0.97, 1.0),
                       specular: rgb(0.4, 0.4, 0.4), shininess: 30 });
let coal = material(#{ shading: "toon", bands: 2, diffuse: rgb(0.05, 0.05, 0.05), specular: rgb(0, 0, 0) });
let carrot = material(#{ shading: "toon", bands: 3, diffuse: rgb(1.0, 0.45, 0.1), ambient: rgb(0.4, 0.2, 0.05),
                         specular: rgb(0, 0, 0) });
let snowman = group(#{ position: vec3(1.8, 0, 0.8), rotation: vec3(0, -20, 0) });
snowman.add(sphere(#{ radius: 0.75, segments: 48, rings: 24, position: vec3(0, 0.7, 0), material: body }));
snowman.add(sphere(#{ radius: 0.55, segments: 48, rings: 24, position: vec3(0, 1.75, 0), material: body }));
snowman.add(sphere(#{ radius: 0.38, segments: 48, rings: 24, position: vec3(0, 2.55, 0), material: body }));
snowman.add(cylinder(#{ radius: 0.06, height: 0.4, position: vec3(0, 2.55, 0.5), rotation: vec3(90, 0, 0),
                        material: carrot }));
for side in [-1.0, 1.0] {
    snowman.add(sphere(#{ radius: 0.05, position: vec3(0.13 * side, 2.68, 0.33), material: coal }));
}

// Snowflakes: made once here; update() moves them.
let flake = material(#{ ambient: rgb(1, 1, 1), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });
let flakes = [];
for i in 0..60 {
    // Too small to shadow anything, and moving every frame: kept out of the moon's map.
    flakes.push(sphere(#{ radius: 0.035, segments: 8, rings: 4, material: flake, shadows: false }));
}

// Lights: the aurora (moving, changing colour), the moon, the igloo's lamp.
let aurora = point_light(#{ attenuation: vec3(1, 0.05, 0.03), ambient: rgb(0.02, 0.04, 0.03) });
aurora.key("position", 0, vec3(-6, 5, -3), "smooth");
aurora.key("position", 2, vec3(0, 6, -1), "smooth");
aurora.key("position", 4, vec3(6, 5, -3), "smooth");
aurora.key("color", 0, rgb(0.05, 0.7, 0.3), "smooth");
aurora.key("color", 2, rgb(0.05, 0.55, 0.65), "smooth");
aurora.key("color", 4, rgb(0.5, 0.15, 0.7), "smooth");
directional_light(#{ position: vec3(4, 4, 2), direction: vec3(-0.3, -1, -0.6), ambient: rgb(0.05, 0.06, 0.1),
                     diffuse: rgb(0.12, 0.15, 0.3), specular: rgb(0.1, 0.1, 0.2),
                     cast_shadows: true, shadow_resolution: 2048 });
point_light(#{ position: vec3(-1.7, 0.35, 0.9), attenuation: vec3(1, 0.8, 1.5),
               diffuse: rgb(1.0, 0.6, 0.25), specular: rgb(0.5, 0.3, 0.1) });

// Each flake falls at its own speed from its own height and drifts a little sideways;
// its height wraps, so the snowfall never ends. A pseudo-random layout from the index.
fn update(t, frame) {
    for i in 0..flakes.len() {
        let a = (i * 37 % 101).to_float() / 101.0;
        let b = (i * 53 % 97).to_float() / 97.0;
        let c = (i * 71 % 89).to_float() / 89.0;
        let speed = 0.6 + 0.6 * c;
        let height = 6.0 - ((6.0 * a + speed * t) % 6.0);
        let drift = 0.2 * (t * (1.0 + b) + 6.0 * a).sin();
        flakes[i].position = vec3(-6.0 + 12.0 * b + drift, height, -3.0 + 6.0 * c);
    }
}
