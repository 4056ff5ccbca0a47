// Moving lights: keyframed point and spot lights orbiting a few objects.
// - a red point light orbits on keys (linear, one key per eighth of a turn);
// - a blue point light bobs up and down on "smooth" keys;
// - a spot light rides on a rotating arm (a group), so it follows the arm's hierarchy;
// - the spot's colour is keyed from white to amber.

settings(#{ width: 640, height: 360, fps: 24, duration: 3, background: rgb(0.02, 0.02, 0.03) });
camera(#{ position: vec3(0, 4, 9), target: vec3(0, 0.7, 0), fov: 45 });

let floor = material(#{ ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.6, 0.6, 0.6),
                        specular: rgb(0.3, 0.3, 0.3), shininess: 24 });
let shiny = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.7, 0.75),
                        specular: rgb(1, 1, 1), shininess: 96 });
plane(#{ size: 20, material: floor });
sphere(#{ radius: 0.8, segments: 64, rings: 32, position: vec3(0, 0.8, 0), material: shiny });
cube(#{ size: 1, position: vec3(-2.2, 0.5, 0.5), rotation: vec3(0, 30, 0), material: shiny });
cylinder(#{ radius: 0.45, height: 1.6, position: vec3(2.2, 0.8, -0.4), material: shiny });

directional_light(#{ direction: vec3(0, -1, -0.3), ambient: rgb(0.05, 0.05, 0.05),
                     diffuse: rgb(0.1, 0.1, 0.1), specular: rgb(0, 0, 0) });

let red = point_light(#{ attenuation: vec3(1, 0.1, 0.05), color: rgb(1, 0.2, 0.15) });
for k in 0..9 {
    let a = 2.0 * PI() * k.to_float() / 8.0;
    red.key("position", 3.0 * k.to_float() / 8.0, vec3(3.5 * a.cos(), 1.0, 3.5 * a.sin()));
}

let blue = point_light(#{ position: vec3(0, 0.3, 2.5), attenuation: vec3(1, 0.2, 0.1),
                          color: rgb(0.2, 0.4, 1) });
blue.key("position", 0.0, vec3(0, 0.3, 2.5), "smooth");
blue.key("position", 1.5, vec3(0, 2.5, 2.5), "smooth");
blue.key("position", 3.0, vec3(0, 0.3, 2.5), "smooth");

let arm = group(#{ position: vec3(0, 3.5, 0) });
arm.key("rotation", 0.0, vec3(0, 0, 0));
arm.key("rotation", 1.5, vec3(0, 180, 0));
arm.key("rotation", 3.0, vec3(0, 360, 0));
let spot = spot_light(#{ position: vec3(2, 0, 0), direction: vec3(-0.5, -1, 0), parent: arm,
                         inner: 12, outer: 22, attenuation: vec3(1, 0.05, 0.01) });
spot.key("color", 0.0, rgb(1, 1, 1));
spot.key("color", 3.0, rgb(1, 0.6, 0.1));
