// Exercise 3, a hard spot: inner == outer (20 degrees), so the cone factor is a step at
// the outer angle: full light inside, none outside, a sharp-edged disc on the floor and a
// sharp line across the sphere. Outside the cone only the light's ambient term remains
// (shading.md: the cone scales diffuse and specular, not ambient). Compare spot_smooth.

settings(#{ width: 640, height: 360, background: rgb(0, 0, 0) });
camera(#{ position: vec3(0, 4, 7), target: vec3(0, 0.3, 0), fov: 45 });

plane(#{ size: 20, material: material(#{ ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.7, 0.7, 0.7),
                                         specular: rgb(0.2, 0.2, 0.2), shininess: 16 }) });
sphere(#{ radius: 0.7, segments: 64, rings: 32, position: vec3(0.6, 0.7, 0),
          material: material(#{ diffuse: rgb(0.2, 0.4, 0.8), specular: rgb(0.6, 0.6, 0.6), shininess: 48 }) });

spot_light(#{ position: vec3(0, 4, 0), direction: vec3(0, -1, 0), inner: 20, outer: 20,
              attenuation: vec3(1, 0.05, 0.01), ambient: rgb(0.05, 0.05, 0.05),
              diffuse: rgb(1, 0.95, 0.85), specular: rgb(1, 1, 1) });
