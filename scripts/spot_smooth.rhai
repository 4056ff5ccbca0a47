// Exercise 4, a smooth spot: inner 10, outer 30 degrees. Between the two angles the cone
// factor ramps linearly in cos(angle), clamp((cos_phi - cos_outer) / (cos_inner -
// cos_outer), 0, 1), so the disc on the floor fades out instead of ending at a line. The
// same scene as spot_hard with only the cone changed; its gizmo (show_lights) draws both
// cones, the inner and the outer one.

settings(#{ width: 640, height: 360, background: rgb(0, 0, 0), show_lights: true });
camera(#{ position: vec3(0, 4, 7), target: vec3(0, 0.3, 0), fov: 45 });

plane(#{ size: 20, material: material(#{ ambient: rgb(0.3, 0.3, 0.3), diffuse: rgb(0.7, 0.7, 0.7),
                                         specular: rgb(0.2, 0.2, 0.2), shininess: 16 }) });
sphere(#{ radius: 0.7, segments: 64, rings: 32, position: vec3(0.6, 0.7, 0),
          material: material(#{ diffuse: rgb(0.2, 0.4, 0.8), specular: rgb(0.6, 0.6, 0.6), shininess: 48 }) });

spot_light(#{ position: vec3(0, 4, 0), direction: vec3(0, -1, 0), inner: 10, outer: 30,
              attenuation: vec3(1, 0.05, 0.01), ambient: rgb(0.05, 0.05, 0.05),
              diffuse: rgb(1, 0.95, 0.85), specular: rgb(1, 1, 1) });
