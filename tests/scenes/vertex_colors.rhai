// Conformance: vertex colours (scripting.md `vertex_colors`, `h.paint`). A sphere painted
// by height and a cube painted by face normal, both with `vertex_colors: true`, so the
// interpolated vertex colour replaces the diffuse colour; a third sphere has the same
// painted mesh but a material without vertex_colors, which must ignore the colours.
settings(#{ width: 160, height: 90, background: rgb(0.02, 0.02, 0.03) });
camera(#{ position: vec3(0, 1.5, 6), target: vec3(0, 0.3, 0), fov: 45 });
plane(#{ size: 12, material: material(#{ diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0, 0, 0) }) });
let painted = material(#{ vertex_colors: true, ambient: rgb(0.1, 0.1, 0.1), specular: rgb(0.4, 0.4, 0.4), shininess: 20 });
let plain = material(#{ diffuse: rgb(0.6, 0.6, 0.6), specular: rgb(0, 0, 0) });
let ball = sphere(#{ radius: 0.7, segments: 48, rings: 24, position: vec3(-1.8, 0.7, 0), material: painted });
ball.paint(|p, n| rgb(0.5 + p.y / 1.4, 0.2, 0.5 - p.y / 1.4));
let box = cube(#{ size: 1.1, position: vec3(0, 0.55, 0), rotation: vec3(0, 35, 0), material: painted });
box.paint(|p, n| rgb(n.x.abs(), n.y.abs(), n.z.abs()));
let other = sphere(#{ radius: 0.7, segments: 48, rings: 24, position: vec3(1.8, 0.7, 0), material: plain });
other.paint(|p, n| rgb(1, 0, 0));
directional_light(#{ direction: vec3(-0.5, -1, -1), ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(0.8, 0.8, 0.8) });
point_light(#{ position: vec3(1, 2.5, 2), attenuation: vec3(1, 0.1, 0.05), diffuse: rgb(0.5, 0.5, 0.4) });
