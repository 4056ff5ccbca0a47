// Vertex colours: `h.paint(|position, normal| rgb(..))` gives an object its own copy of its
// mesh with a colour per vertex, from the vertex's position and normal in the object's own
// coordinates; a material with `vertex_colors: true` uses that colour instead of its
// `diffuse` (ambient, specular and shininess stay the material's). The GPU interpolates the
// colours across each triangle, so coarse meshes show their vertices.
// - left: a sphere coloured by height, a sunset gradient;
// - middle: a cube coloured by face normal (|n.x|, |n.y|, |n.z|);
// - right: a cylinder coloured by angle around its axis, a colour wheel.

settings(#{ width: 640, height: 360, background: rgb(0.03, 0.03, 0.05) });
camera(#{ position: vec3(0, 2.2, 7.5), target: vec3(0, 0.8, 0), fov: 45 });

plane(#{ size: 20, material: material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.35, 0.35, 0.38),
                                         specular: rgb(0, 0, 0) }) });
let painted = material(#{ vertex_colors: true, ambient: rgb(0.25, 0.25, 0.25),
                          specular: rgb(0.5, 0.5, 0.5), shininess: 40 });

let ball = sphere(#{ radius: 0.9, segments: 64, rings: 32, position: vec3(-2.4, 0.9, 0), material: painted });
ball.paint(|p, n| {
    let h = (p.y / 0.9 + 1.0) / 2.0;
    rgb(1.0, 0.25 + 0.6 * h, 0.5 * (1.0 - h))
});
let box = cube(#{ size: 1.3, position: vec3(0, 0.65, 0), rotation: vec3(0, 30, 0), material: painted });
box.paint(|p, n| rgb(n.x.abs(), n.y.abs(), n.z.abs()));
let wheel = cylinder(#{ radius: 0.7, height: 1.8, segments: 96, position: vec3(2.4, 0.9, 0), material: painted });
wheel.paint(|p, n| {
    // Hue from the angle around +Y, as three phase-shifted cosines.
    let a = atan(p.z, p.x);
    rgb(0.5 + 0.5 * a.cos(), 0.5 + 0.5 * (a - 2.094).cos(), 0.5 + 0.5 * (a + 2.094).cos())
});

directional_light(#{ direction: vec3(-0.5, -1, -0.8), ambient: rgb(0.3, 0.3, 0.3),
                     diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(1, 1, 1) });
