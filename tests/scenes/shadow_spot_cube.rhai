// Conformance: shadows. A spot light's shadow of a cube, PCF filter, with a smooth cone.
settings(#{ width: 160, height: 90, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 3, 6), target: vec3(0, 0.5, 0), fov: 45 });
let m = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.7, 0.6, 0.5), specular: rgb(0.5, 0.5, 0.5), shininess: 32 });
plane(#{ size: 12, material: m });
cube(#{ size: 0.8, position: vec3(0.2, 0.6, 0), rotation: vec3(0, 30, 0), material: m });
spot_light(#{ position: vec3(-1.5, 4, 1.5), direction: vec3(0.4, -1, -0.4), inner: 20, outer: 35, attenuation: vec3(1, 0.02, 0.01),
              ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 1, 1), cast_shadows: true, shadow_filter: "pcf" });
