// Textures: Keenan Crane's cow "Spot" (assets/spot/, public domain) with its own colour
// texture, turning slowly on a wooden floor under a warm key light and a cool fill.
// - the cow: an OBJ without an MTL, so the script binds its texture by hand with
//   `diffuse_map` (its `vt` coordinates put v = 0 at the bottom row of the image);
// - the floor: footlight's own wood grain (assets/textures/wood.png), repeated 12 times
//   across with `uv_scale`, so the mip levels blend it to an even brown towards the back;
// - the texture multiplies the ambient and diffuse colours; the specular highlight stays
//   white (a `specular_map` would tint or mask it).
// docs/shading-notes.md, "Textures", gives the sampling rule both renderers follow.

settings(#{ width: 640, height: 360, fps: 24, duration: 2, background: rgb(0.02, 0.02, 0.03),
            ambient: rgb(0.03, 0.03, 0.03) });
camera(#{ position: vec3(0, 1.4, 3.4), target: vec3(0, 0.35, 0), fov: 40 });

let floor = material(#{ diffuse_map: "../assets/textures/wood.png", uv_scale: 12,
                        ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(1, 1, 1),
                        specular: rgb(0.15, 0.12, 0.1), shininess: 20 });
plane(#{ size: 30, position: vec3(0, -0.74, 0), material: floor });

let hide = material(#{ diffuse_map: "../assets/spot/spot_texture.png", ambient: rgb(0.35, 0.35, 0.35),
                       diffuse: rgb(1, 1, 1), specular: rgb(0.4, 0.4, 0.4), shininess: 30 });
let cow = mesh("../assets/spot/spot_quadrangulated.obj", #{ material: hide, rotation: vec3(0, 140, 0) });
cow.key("rotation", 0.0, vec3(0, 140, 0));
cow.key("rotation", 2.0, vec3(0, 230, 0));

directional_light(#{ direction: vec3(-0.6, -1, -0.8), ambient: rgb(0.25, 0.25, 0.25),
                     diffuse: rgb(1.0, 0.9, 0.75), specular: rgb(1, 1, 1) });
point_light(#{ position: vec3(2.5, 1.5, 2.0), attenuation: vec3(1, 0.1, 0.05),
               diffuse: rgb(0.25, 0.35, 0.6), specular: rgb(0.3, 0.3, 0.4) });
