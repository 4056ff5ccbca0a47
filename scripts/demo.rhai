// footlight's demo: a small North Pole scene at dusk. Snow, a frozen pond, an igloo and a
// snowman under a low sun, a street lamp's spot light, and a warm lantern (a point light)
// that circles the snowman over two seconds.
//
//   cargo run --release            renders it to out/demo/frame_0000.png ... frame_0047.png

settings(#{ width: 640, height: 360, fps: 24, frames: 48,
            background: rgb(0.010, 0.016, 0.045), ambient: rgb(0.05, 0.06, 0.09) });
camera(#{ position: vec3(0, 2.6, 8.5), target: vec3(0, 0.9, 0), fov: 42 });

let snow = material(#{ ambient: rgb(0.8, 0.85, 0.95), diffuse: rgb(0.82, 0.86, 0.95),
                       specular: rgb(0.25, 0.25, 0.3), shininess: 12 });
let ice = material(#{ ambient: rgb(0.3, 0.5, 0.7), diffuse: rgb(0.35, 0.6, 0.85),
                      specular: rgb(1, 1, 1), shininess: 180 });
let coal = material(#{ ambient: rgb(0.02, 0.02, 0.02), diffuse: rgb(0.05, 0.05, 0.06),
                       specular: rgb(0.4, 0.4, 0.4), shininess: 60 });
let carrot = material(#{ ambient: rgb(0.5, 0.2, 0.05), diffuse: rgb(0.9, 0.4, 0.1),
                         specular: rgb(0.2, 0.2, 0.2), shininess: 20 });
let iron = material(#{ ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.12, 0.12, 0.14),
                       specular: rgb(0.6, 0.6, 0.6), shininess: 40 });

plane(#{ size: 40, material: snow });

// The frozen pond and a few ice blocks beside it.
cylinder(#{ radius: 1.8, height: 0.04, segments: 64, position: vec3(-2.8, 0.02, 0.6), material: ice });
cube(#{ size: 0.5, position: vec3(-4.4, 0.25, -0.6), rotation: vec3(0, 20, 0), material: ice });
cube(#{ size: 0.35, position: vec3(-3.9, 0.175, -1.1), rotation: vec3(0, -15, 0), material: ice });

// The igloo: a flattened dome and its entrance.
sphere(#{ radius: 1.4, segments: 64, rings: 32, scale: vec3(1, 0.8, 1),
          position: vec3(3.2, 0, -1.8), material: snow });
cylinder(#{ radius: 0.45, height: 0.9, rotation: vec3(90, 0, 0),
            position: vec3(3.0, 0.3, -0.5), material: snow });

// Pine trees from an OBJ file; its MTL gives the needles and the bark their colours.
for p in [vec3(-5.5, 0, -4.5), vec3(-3.6, 0, -5.2), vec3(5.6, 0, -4.2), vec3(1.4, 0, -5.5)] {
    mesh("../assets/models/pine.obj", #{ position: p, scale: 1.0 + 0.1 * p.x.abs() / 5.5 });
}

// The snowman, built as a hierarchy so it can be moved as one.
let snowman = group(#{ position: vec3(0, 0, 0.3) });
snowman.add(sphere(#{ radius: 0.7, segments: 48, rings: 24, position: vec3(0, 0.62, 0), material: snow }));
snowman.add(sphere(#{ radius: 0.5, segments: 48, rings: 24, position: vec3(0, 1.55, 0), material: snow }));
snowman.add(sphere(#{ radius: 0.34, segments: 48, rings: 24, position: vec3(0, 2.25, 0), material: snow }));
snowman.add(cylinder(#{ radius: 0.05, height: 0.35, rotation: vec3(90, 0, 0),
                        position: vec3(0, 2.25, 0.45), material: carrot }));
for x in [-0.12, 0.12] {
    snowman.add(sphere(#{ radius: 0.045, segments: 12, rings: 6,
                          position: vec3(x, 2.36, 0.29), material: coal }));
}
snowman.add(cylinder(#{ radius: 0.26, height: 0.32, position: vec3(0, 2.68, 0), material: coal }));
snowman.add(cylinder(#{ radius: 0.38, height: 0.03, position: vec3(0, 2.53, 0), material: coal }));

// The street lamp: a pole, a head, and a spot light under the head. The lamp casts its own
// light, so it is kept out of the shadows (`shadows: false`); the snowman shadows the snow.
let lamp = group(#{ shadows: false });
lamp.add(cylinder(#{ radius: 0.06, height: 3.2, position: vec3(-1.6, 1.6, -1.4), material: iron }));
lamp.add(cube(#{ size: 0.3, scale: vec3(1.4, 0.5, 1.4), position: vec3(-1.6, 3.25, -1.4), material: iron }));
spot_light(#{ position: vec3(-1.6, 3.1, -1.4), direction: vec3(0.15, -1, 0.1),
              inner: 22, outer: 34, attenuation: vec3(1, 0.05, 0.02),
              ambient: rgb(0.02, 0.015, 0.01), color: rgb(1.0, 0.78, 0.45), cast_shadows: true });

// A low sun, casting long shadows.
directional_light(#{ direction: vec3(-1, -0.45, -0.6), ambient: rgb(0.05, 0.05, 0.07),
                     diffuse: rgb(0.55, 0.45, 0.4), specular: rgb(0.6, 0.5, 0.45), cast_shadows: true });

// The lantern: a warm point light circling the snowman once in two seconds.
let lantern = point_light(#{ attenuation: vec3(1, 0.25, 0.12), color: rgb(1.0, 0.55, 0.2) });
for k in 0..17 {
    let angle = 2.0 * PI() * k.to_float() / 16.0;
    lantern.key("position", 2.0 * k.to_float() / 16.0,
                vec3(2.0 * angle.sin(), 1.2, 0.3 + 2.0 * angle.cos()));
}
