//! The lossless skips (docs/performance.md) leave out work and change no pixel: a scene with
//! objects outside the view, overdraw and no specular anywhere, rendered with every skip,
//! with none, and with each way of keeping hidden fragments from being shaded.

mod common;

use footlight::render::{GpuRenderer, Hidden, ShaderSource, Skips};

const SCENE: &str = r#"
settings(#{ width: 96, height: 64, frames: 3, ambient: rgb(0.05, 0.05, 0.05) });
camera(#{ position: vec3(0, 1, 6), target: vec3(0, 0.5, 0), fov: 50 });
let matte = material(#{ diffuse: rgb(0.7, 0.5, 0.3), specular: rgb(0, 0, 0) });
plane(#{ size: 20, material: matte });
// Back to front: the worst order for the depth test.
for z in [-6.0, -4.0, -2.0, 0.0] {
    for x in [-1.5, 0.0, 1.5] {
        sphere(#{ radius: 0.6, position: vec3(x, 0.6, z), material: matte });
    }
}
// Outside the view: behind the camera and far to the side.
sphere(#{ radius: 0.6, position: vec3(0, 0.6, 9), material: matte });
cube(#{ size: 1, position: vec3(40, 0.5, 0), material: matte });
let lamp = point_light(#{ position: vec3(1, 3, 2), attenuation: vec3(1, 0.1, 0.02) });
lamp.key("position", 0.0, vec3(1, 3, 2));
lamp.key("position", 2.0, vec3(-1, 3, 1));
directional_light(#{ direction: vec3(-1, -2, -1), diffuse: rgb(0.3, 0.3, 0.3) });
"#;

#[test]
fn every_skip_leaves_the_frames_as_they_are_without_it() {
    let test = "every_skip_leaves_the_frames_as_they_are_without_it";
    common::on_each_gpu(test, |ctx| {
        let project = common::TestProject::new();
        let scene = project.load("skips.rhai", SCENE).unwrap();
        let objects = 1 + 12 + 2;
        let render_all = |skips: Skips| {
            let mut gpu =
                GpuRenderer::with_skips(ctx.clone(), &scene, &ShaderSource::builtin(), skips)
                    .unwrap();
            let frames: Vec<_> =
                (0..3).map(|i| gpu.render(&scene, &scene.frame(i).unwrap()).unwrap()).collect();
            (frames, gpu.drawn_objects())
        };
        let (none, drawn_without) = render_all(Skips::none());
        assert_eq!(drawn_without, objects, "without culling every object is drawn");
        let variants = [
            ("all skips", Skips::default()),
            ("depth pre-pass", Skips { hidden: Hidden::DepthPrepass, ..Skips::default() }),
            ("unsorted", Skips { hidden: Hidden::Unsorted, ..Skips::default() }),
            ("only specialization", Skips { specialize: true, ..Skips::none() }),
        ];
        for (name, skips) in variants {
            let (frames, drawn) = render_all(skips);
            if skips.cull {
                assert_eq!(
                    drawn,
                    objects - 2,
                    "{name}: the two objects outside the view are culled"
                );
            }
            for (i, (a, b)) in frames.iter().zip(&none).enumerate() {
                let worst = common::largest_difference(a, b);
                // Exact up to the reordering of floating-point operations a different
                // specialization allows (far below one 8-bit code, 1/255).
                assert!(worst <= 1e-5, "{name}, frame {i}: differs by {worst}");
            }
        }
    });
}

/// Light culling is the one approximate skip: each light it leaves out of a tile adds less
/// than the cutoff there, so no pixel moves by more than lights x cutoff; at a cutoff no
/// light falls under, nothing moves.
#[test]
fn light_culling_errs_by_less_than_the_cutoff_per_light() {
    let test = "light_culling_errs_by_less_than_the_cutoff_per_light";
    common::on_each_gpu(test, |ctx| {
        let project = common::TestProject::new();
        let mut source = String::from(
            "settings(#{ width: 96, height: 64 });\n\
             camera(#{ position: vec3(0, 6, 8), target: vec3(0, 0, 0), fov: 60 });\n\
             plane(#{ size: 30, material: material(#{ diffuse: rgb(1, 1, 1), specular: rgb(1, 1, 1) }) });\n",
        );
        let lights = 24;
        for k in 0..lights {
            let (x, z) = (-9.0 + 18.0 * (k % 6) as f64 / 5.0, -9.0 + 18.0 * (k / 6) as f64 / 3.0);
            source += &format!(
                "point_light(#{{ position: vec3({x}, 0.4, {z}), attenuation: vec3(1, 0.5, 3) }});\n"
            );
        }
        source += "spot_light(#{ position: vec3(0, 3, 0), direction: vec3(0, -1, 0), attenuation: vec3(1, 0, 2) });\n";
        let scene = project.load("lights.rhai", &source).unwrap();
        let frame = scene.frame(0).unwrap();
        let render = |cutoff: Option<f64>| {
            let skips = Skips { light_cutoff: cutoff, ..Skips::default() };
            GpuRenderer::with_skips(ctx.clone(), &scene, &ShaderSource::builtin(), skips)
                .unwrap()
                .render(&scene, &frame)
                .unwrap()
        };
        let exact = render(None);
        let worst = |image: &footlight::image::ImageF32| {
            image
                .pixels
                .iter()
                .zip(&exact.pixels)
                .flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs()))
                .fold(0.0f32, f32::max)
        };
        let cutoff = 0.01;
        let culled = worst(&render(Some(cutoff)));
        assert!(culled > 0.0, "the cutoff leaves lights out somewhere");
        assert!(culled < (lights + 1) as f32 * cutoff as f32, "error {culled}");
        assert!(worst(&render(Some(1e-12))) <= 1e-5, "nothing is left out at a tiny cutoff");
    });
}
