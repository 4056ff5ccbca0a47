// Conformance: exact cylinders seen end-on (the cap a true disc, the side a ring around it)
// and edge-on (straight sides, flat caps seen edgewise), lit by a spot light.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 0, 5), target: vec3(0, 0, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.5, 0.6, 0.7), specular: rgb(0.6, 0.6, 0.6), shininess: 40 });
cylinder(#{ radius: 0.8, height: 1, exact: true, position: vec3(-1.3, 0, 0), rotation: vec3(80, 0, 0), material: m });
cylinder(#{ radius: 0.5, height: 1.8, exact: true, position: vec3(1.3, 0, 0), rotation: vec3(0, 0, 90), material: m });
spot_light(#{ position: vec3(0, 2, 4), direction: vec3(0, -0.4, -1), inner: 20, outer: 35, ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1) });
directional_light(#{ direction: vec3(-0.3, -0.5, -1), diffuse: rgb(0.3, 0.3, 0.3) });
