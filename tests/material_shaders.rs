//! Materials with their own WGSL shader (docs/shaders.md): what `shade_material` receives,
//! that it reaches the pixels exactly (and finitely), and the errors a bad file gets.

mod common;

use common::TestProject;
use footlight::image::ImageF32;
use footlight::render::GpuContext;
use footlight::script::ScriptLimits;

/// A lit sphere filling the middle of a small image, with material `m` (a Rhai expression).
fn scene_with(material: &str) -> String {
    format!(
        "settings(#{{ width: 64, height: 48, fps: 24, frames: 25, background: rgb(0.1, 0.2, 0.3) }});
         camera(#{{ position: vec3(0, 0, 4), target: vec3(0, 0, 0), fov: 40 }});
         let m = {material};
         sphere(#{{ radius: 1, segments: 48, rings: 24, material: m }});
         directional_light(#{{ direction: vec3(-1, -1, -1), ambient: rgb(0.1, 0.1, 0.1),
                               diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(0.8, 0.8, 0.8) }});
         point_light(#{{ position: vec3(1, 1, 2), attenuation: vec3(1, 0.1, 0.05) }});"
    )
}

/// Frame `frame` of the scene `source` (a script of `project`) on the GPU of `ctx`.
fn render(ctx: &GpuContext, project: &TestProject, source: &str, frame: u32) -> ImageF32 {
    let scene = project.load("scene.rhai", source).unwrap_or_else(|e| panic!("{e}"));
    common::render_frame(ctx.clone(), &scene, frame)
}

const PHONG: &str =
    "material(#{ diffuse: rgb(0.7, 0.4, 0.2), specular: rgb(0.5, 0.5, 0.5), shininess: 30 })";

#[test]
fn a_shader_returning_light_surface_draws_what_the_builtin_shading_draws() {
    let project = TestProject::new();
    project.write(
        "lit.wgsl",
        "fn shade_material(s: Surface) -> vec3<f32> {\n  return light_surface(s);\n}\n",
    );
    let custom = PHONG.replace("shininess: 30", "shininess: 30, shader: \"lit.wgsl\"");
    common::on_each_gpu("material shader: light_surface", |ctx| {
        let builtin = render(&ctx, &project, &scene_with(PHONG), 0);
        let own = render(&ctx, &project, &scene_with(&custom), 0);
        let largest = common::largest_difference(&builtin, &own);
        assert!(largest < 1e-6, "largest difference {largest}");
        // The sphere is lit: the comparison is not between two empty images.
        assert!(builtin.pixels[24 * 64 + 32][0] > 0.2);
    });
}

#[test]
fn shade_material_gets_the_uv_the_time_and_its_color_reaches_the_pixel() {
    // Red = u, green = the frame's time, blue a constant: read back exactly.
    let project = TestProject::new();
    project.write(
        "probe.wgsl",
        "fn shade_material(s: Surface) -> vec3<f32> {\n  return vec3<f32>(s.uv.x, s.time, 0.25);\n}\n",
    );
    let source = scene_with("material(#{ shader: \"probe.wgsl\" })");
    let scene = project.load("scene.rhai", &source).unwrap();
    assert!(scene.is_animated(), "a shader that reads the time animates the scene");
    assert_eq!(scene.frame_count(), 25);
    assert!(!scene.frame(0).unwrap().same_picture(&scene.frame(12).unwrap()));
    common::on_each_gpu("material shader: inputs", |ctx| {
        let (first, middle) =
            (render(&ctx, &project, &source, 0), render(&ctx, &project, &source, 12));
        let centre = 24 * 64 + 32;
        assert_eq!(first.pixels[centre][1], 0.0);
        assert_eq!(middle.pixels[centre][1], 0.5, "frame 12 at 24 fps is t = 0.5 s");
        assert_eq!(middle.pixels[centre][2], 0.25);
        // The sphere's u is phi / 2 pi with the vertex at r (-cos phi sin theta, cos theta,
        // sin phi sin theta): the point facing the camera (+Z) has phi = pi / 2, u = 0.25.
        let u = middle.pixels[centre][0];
        assert!((u - 0.25).abs() < 0.02, "u at the centre {u}");
        // Outside the sphere, the background.
        assert_eq!(&middle.pixels[0][..3], &[0.1, 0.2, 0.3]);
    });
}

#[test]
fn a_shader_without_time_keeps_identical_frames_identical() {
    let project = TestProject::new();
    project
        .write("flat.wgsl", "fn shade_material(s: Surface) -> vec3<f32> { return s.diffuse; }\n");
    let scene =
        project.load("scene.rhai", &scene_with("material(#{ shader: \"flat.wgsl\" })")).unwrap();
    assert!(!scene.is_animated());
    assert!(scene.frame(0).unwrap().same_picture(&scene.frame(1).unwrap()));
}

#[test]
fn nan_and_infinity_from_a_material_shader_never_reach_a_pixel() {
    // At t = 0, 0 / 0 is NaN and 1 / 0 infinite; finite_or_zero makes them 0.
    let project = TestProject::new();
    project.write(
        "nan.wgsl",
        "fn shade_material(s: Surface) -> vec3<f32> {\n  let z = s.time * 0.0;\n  return vec3<f32>(z / z, 1.0 / z, 0.5);\n}\n",
    );
    common::on_each_gpu("material shader: NaN", |ctx| {
        let image = render(&ctx, &project, &scene_with("material(#{ shader: \"nan.wgsl\" })"), 0);
        assert_eq!(image.non_finite_count(), 0);
        assert_eq!(&image.pixels[24 * 64 + 32][..3], &[0.0, 0.0, 0.5]);
    });
}

/// The error loading a scene whose material uses `shader` (the file's text).
fn shader_error(shader: &str) -> String {
    let project = TestProject::new();
    project.write("bad.wgsl", shader);
    let source = scene_with("material(#{ shader: \"bad.wgsl\" })");
    let (line, _, message) = project.script_error(&source, &ScriptLimits::default());
    assert_eq!(line, 3, "the error is at the material's line of the script: {message}");
    message
}

#[test]
fn a_shader_that_does_not_compile_is_an_error_with_its_file_line_and_column() {
    let message =
        shader_error("fn shade_material(s: Surface) -> vec3<f32> {\n  return s.normal +;\n}\n");
    assert!(message.contains("the shader `bad.wgsl` does not compile"), "{message}");
    assert!(message.contains("bad.wgsl:2:"), "{message}");
    assert!(message.contains("return s.normal +;"), "the offending line is shown: {message}");
}

#[test]
fn a_shader_without_shade_material_or_of_the_wrong_type_is_an_error_that_says_so() {
    let message = shader_error("fn colour(s: Surface) -> vec3<f32> { return s.color; }\n");
    assert!(
        message.contains("must define `fn shade_material(s: Surface) -> vec3<f32>`"),
        "{message}"
    );
    let message = shader_error("fn shade_material(s: Surface) -> f32 { return 1.0; }\n");
    assert!(message.contains("where this shader meets footlight's"), "{message}");
    let message = shader_error(
        "fn shade_material(s: Surface) -> vec3<f32> { return s.color; }\nfn light_surface(s: Surface) -> vec3<f32> { return s.color; }\n",
    );
    assert!(message.contains("light_surface"), "a name the main shader defines: {message}");
}

#[test]
fn a_render_draws_every_frame_of_a_shader_that_reads_the_time_and_copies_the_others() {
    use footlight::job::{render, RenderJob};
    common::on_each_gpu("material shader: frames", |_| {
        let project = TestProject::new();
        project.write(
            "timed.wgsl",
            "fn shade_material(s: Surface) -> vec3<f32> { return vec3<f32>(s.time); }\n",
        );
        project.write(
            "still.wgsl",
            "fn shade_material(s: Surface) -> vec3<f32> { return s.diffuse; }\n",
        );
        for (shader, frames_differ) in [("timed.wgsl", true), ("still.wgsl", false)] {
            let script = project.write(
                "scene.rhai",
                &scene_with(&format!("material(#{{ shader: \"{shader}\" }})")),
            );
            let out = project.path(&format!("out-{shader}"));
            let mut job = RenderJob::new(&script, &out);
            job.backend = common::test_backend();
            job.frames = footlight::frames::FrameSet::Range(0..2);
            let report = render(&job).unwrap();
            let bytes: Vec<Vec<u8>> = report
                .manifest
                .frames
                .iter()
                .map(|f| std::fs::read(out.join(&f.file)).unwrap())
                .collect();
            assert_eq!(bytes[0] != bytes[1], frames_differ, "{shader}");
        }
    });
}
