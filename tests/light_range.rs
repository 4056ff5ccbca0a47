//! Lights with a `range`: glTF's window in both renderers, evaluated only in the tiles the
//! range reaches, and that cull changing no pixel (`--no-skip=lights` is the unculled
//! frame), on every backend; the script's option and its errors.

mod common;

use footlight::render::{GpuRenderer, ReferenceRenderer, ShaderSource, Skips};
use footlight::script::ScriptLimits;

use common::TestProject;

/// `n` small ranged point lights on a grid over a plane, seen from above.
fn lamps(n: usize, size: (u32, u32)) -> String {
    let side = (n as f64).sqrt().ceil() as usize;
    let mut s = format!(
        "settings(#{{ width: {}, height: {}, ambient: rgb(0.02, 0.02, 0.02) }});\n\
         camera(#{{ position: vec3(0, 14, 10), target: vec3(0, 0, 0) }});\n\
         plane(#{{ size: 24 }});\nsphere(#{{ radius: 1, position: vec3(0, 1, 0) }});\n",
        size.0, size.1
    );
    for k in 0..n {
        let (i, j) = ((k % side) as f64, (k / side) as f64);
        let x = (i + 0.5) / side as f64 * 20.0 - 10.0;
        let z = (j + 0.5) / side as f64 * 20.0 - 10.0;
        let c = [(k % 3) as f64 / 2.0, ((k / 3) % 3) as f64 / 2.0, 0.8];
        s += &format!(
            "point_light(#{{ position: vec3({x:.3}, 0.4, {z:.3}), color: rgb({}, {}, {}), \
             attenuation: vec3(1, 0, 2), range: {:.3} }});\n",
            c[0],
            c[1],
            c[2],
            40.0 / side as f64
        );
    }
    s
}

#[test]
fn ranged_lights_culled_per_tile_give_the_unculled_pixels_and_the_references() {
    let project = TestProject::new();
    let scene = project.load("lamps.rhai", &lamps(400, (160, 90))).unwrap();
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame);
    common::on_each_gpu("ranged lights", |ctx| {
        let builtin = ShaderSource::builtin();
        let mut culled = GpuRenderer::new(ctx.clone(), &scene, &builtin).unwrap();
        assert!(culled.culls_lights(), "400 ranged lights are culled per tile");
        let unculled_skips = Skips { light_ranges: false, ..Skips::default() };
        let mut unculled =
            GpuRenderer::with_skips(ctx.clone(), &scene, &builtin, unculled_skips).unwrap();
        assert!(!unculled.culls_lights(), "--no-skip=lights evaluates every light everywhere");
        let (a, b) =
            (culled.render(&scene, &frame).unwrap(), unculled.render(&scene, &frame).unwrap());
        let encoding = scene.settings.encoding;
        let (a8, b8) = (a.to_rgb8(encoding), b.to_rgb8(encoding));
        let differ = a8.iter().zip(&b8).filter(|(x, y)| x != y).count();
        assert_eq!(
            differ,
            0,
            "the cull changes no pixel's bytes ({differ} of {} differ)",
            a8.len()
        );
        common::assert_matches_reference("ranged lights", &a, &reference, (&scene, &frame));
    });
}

#[test]
fn a_thousand_ranged_lights_pass_the_reference() {
    let project = TestProject::new();
    let scene = project.load("many.rhai", &lamps(1000, (96, 54))).unwrap();
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame);
    common::each_gpu_matches_reference("1,000 ranged lights", &scene, &frame, &reference);
}

#[test]
fn few_ranged_lights_are_not_tiled_and_range_is_checked() {
    let project = TestProject::new();
    let scene = project.load("few.rhai", &lamps(8, (64, 36))).unwrap();
    common::on_each_gpu("few ranged lights", |ctx| {
        let renderer = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin()).unwrap();
        assert!(!renderer.culls_lights(), "below the threshold the lists would cost more");
    });
    for (source, said) in [
        ("point_light(#{ range: 0 });", "range"),
        ("spot_light(#{ range: -1 });", "range"),
        ("directional_light(#{ range: 2 });", "unknown option `range`"),
    ] {
        let (line, _, message) = project.script_error(source, &ScriptLimits::default());
        assert_eq!(line, 1);
        assert!(message.contains(said), "{source}: {message}");
    }
}
