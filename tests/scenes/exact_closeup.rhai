// Conformance: exact spheres and cylinders. One sphere filling most of the view, close to
// the camera, lit by a point and a directional light with a sharp highlight; the
// silhouette and every interior pixel are the true sphere's (the reference ray-casts it).
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 0.3, 2.2), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.8, 0.8, 0.8), shininess: 48 });
sphere(#{ radius: 0.8, exact: true, material: m });
point_light(#{ position: vec3(1.5, 1.5, 2), attenuation: vec3(1, 0.1, 0.02), ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
directional_light(#{ direction: vec3(1, -0.3, -0.6), diffuse: rgb(0.3, 0.3, 0.4), specular: rgb(0.3, 0.3, 0.3) });
