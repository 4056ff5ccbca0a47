// Conformance: shadows of exact spheres and cylinders. They cast into the shadow maps as
// the true surface (each shadow-map fragment casts the light's ray), and the reference
// traces its shadow rays against the true quadrics: a sphere's shadow on the plane is an
// exact ellipse, the cylinder's a true round-ended band, and the sphere shadows the cylinder.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
sphere(#{ radius: 0.6, exact: true, position: vec3(-0.8, 1.2, 0), material: m });
cylinder(#{ radius: 0.3, height: 1.4, exact: true, position: vec3(0.9, 0.7, -0.3), material: m });
directional_light(#{ direction: vec3(-1, -2, -0.5), ambient: rgb(0.1, 0.1, 0.1), diffuse: rgb(0.7, 0.7, 0.6), specular: rgb(1, 1, 1), cast_shadows: true });
spot_light(#{ position: vec3(-2, 3, 1), direction: vec3(0.6, -1, -0.2), inner: 20, outer: 35, color: rgb(0.4, 0.4, 0.4), cast_shadows: true });
