// Shadows from every light type (docs/scripting.md, "Shadows"):
// - a low sun (directional), casting long shadows across the ground with the hard filter;
// - a spot light over a tilted cube, its shadow filtered with PCF (softer edges);
// - a point light circling inside a ring of pillars, shadowing outwards in every direction
//   (its six-face cube map);
// - a lantern post that casts no shadow of its own (`shadows: false`).
settings(#{ width: 640, height: 360, fps: 24, frames: 48, background: rgb(0.02, 0.02, 0.04),
            ambient: rgb(0.02, 0.02, 0.03) });
camera(#{ position: vec3(0, 6.5, 10), target: vec3(0, 0.5, 0), fov: 45 });

let ground = material(#{ ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.75, 0.72, 0.68),
                         specular: rgb(0.1, 0.1, 0.1), shininess: 8 });
let stone = material(#{ ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.6, 0.62, 0.7),
                        specular: rgb(0.3, 0.3, 0.3), shininess: 24 });
let red = material(#{ ambient: rgb(0.3, 0.1, 0.1), diffuse: rgb(0.8, 0.25, 0.2),
                      specular: rgb(0.6, 0.6, 0.6), shininess: 48 });
plane(#{ size: 16, material: ground });

// The ring of pillars, with the point light moving inside it.
for k in 0..10 {
    let a = k.to_float() * PI() / 5.0;
    cylinder(#{ radius: 0.14, height: 1.4, position: vec3(-2.5 + 1.4 * a.cos(), 0.7, 1.4 * a.sin()),
                material: stone });
}
let glow = point_light(#{ attenuation: vec3(1, 0.15, 0.08), ambient: rgb(0.02, 0.015, 0.01),
                          color: rgb(1.0, 0.7, 0.35), cast_shadows: true, shadow_resolution: 512 });
for f in 0..49 {
    let a = 2.0 * PI() * f.to_float() / 48.0;
    glow.key("position", f.to_float() / 24.0, vec3(-2.5 + 0.5 * a.cos(), 0.9, 0.5 * a.sin()));
}

// A tilted cube under a spot light.
cube(#{ size: 0.9, position: vec3(2.4, 0.6, 0.2), rotation: vec3(20, 35, 10), material: red });
spot_light(#{ position: vec3(3.2, 4.0, 1.6), direction: vec3(-0.2, -1, -0.35), inner: 18, outer: 30,
              attenuation: vec3(1, 0.03, 0.01), color: rgb(0.8, 0.85, 1.0),
              cast_shadows: true, shadow_filter: "pcf" });

// A sphere and a lantern post in the low sun.
sphere(#{ radius: 0.5, position: vec3(0.3, 0.5, 2.6), material: red });
cylinder(#{ radius: 0.05, height: 1.8, position: vec3(-0.6, 0.9, 3.2), material: stone, shadows: false });
directional_light(#{ direction: vec3(-1, -0.35, -0.45), ambient: rgb(0.04, 0.04, 0.05),
                     diffuse: rgb(0.45, 0.42, 0.38), specular: rgb(0.3, 0.3, 0.3), cast_shadows: true });
