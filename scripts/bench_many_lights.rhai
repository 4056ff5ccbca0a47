// Many lights at the cost of few: a thousand small lamps over a square, each a point light
// with a `range` (glTF's window: it reaches zero there; docs/shading-notes.md, "Light
// range"), so each is evaluated only in the 16x16-pixel tiles its range reaches. The
// pixels are the same as evaluating every light everywhere (`--no-skip=lights`, about 3 s
// a frame here on a software rasterizer against about 0.5 s).

settings(#{ width: 640, height: 360, ambient: rgb(0.02, 0.02, 0.03), background: rgb(0.01, 0.01, 0.02) });
camera(#{ position: vec3(0, 14, 10), target: vec3(0, 0, 0) });
plane(#{ size: 24, material: material(#{ diffuse: rgb(0.7, 0.7, 0.7), specular: rgb(0.2, 0.2, 0.2) }) });
sphere(#{ radius: 1, position: vec3(0, 1, 0) });
let side = 32;
for k in 0..1000 {
    let x = ((k % side).to_float() + 0.5) / side.to_float() * 20.0 - 10.0;
    let z = ((k / side).to_float() + 0.5) / side.to_float() * 20.0 - 10.0;
    let warm = (k % 3).to_float() / 2.0;
    point_light(#{ position: vec3(x, 0.3, z), color: rgb(0.9, 0.4 + 0.4 * warm, 0.25),
                   attenuation: vec3(1, 0, 4), range: 0.6 });
}
