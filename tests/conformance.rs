//! The conformance scenes of tests/scenes/, each isolating one feature, rendered on the GPU
//! and by the CPU reference: the GPU must match on interior pixels (docs/accuracy.md).
//!
//! The bar: max absolute error 1e-3 in linear float (a scene may set its own bound in a
//! `// check: max_error=E` comment, with the reason), more than one 8-bit code off on
//! at most 0.1% of interior pixels, and no NaN or Inf anywhere.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};

use footlight::accuracy::{against_reference, Figures, Tolerances};
use footlight::check::SceneHeader;
use footlight::render::ReferenceRenderer;
use footlight::render::{GpuRenderer, ShaderSource};
use footlight::script::{load_scene, ScriptLimits};

fn scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let mut scenes: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
        .collect();
    scenes.sort();
    scenes
}

/// The scene's tolerances: the default, or the bound of its `// check: max_error=E` line.
fn tolerances(script: &Path) -> Tolerances {
    let text = std::fs::read_to_string(script).unwrap();
    let header = SceneHeader::parse(script, &text).unwrap_or_else(|e| panic!("{e}"));
    let default = Tolerances::default();
    Tolerances { max_error: header.max_error.unwrap_or(default.max_error), ..default }
}

/// The scene's frames on each GPU backend against the reference, which renders each
/// frame once for all of them.
fn verify(script: &Path) {
    let name = script.file_name().unwrap().to_string_lossy().into_owned();
    let scene = load_scene(script, &ScriptLimits::default()).unwrap().scene;
    let references = std::cell::OnceCell::new();
    common::on_each_gpu(&format!("conformance {name}"), |ctx| {
        let references = references.get_or_init(|| {
            let frames = (0..scene.frame_count()).map(|index| scene.frame(index).unwrap());
            frames
                .map(|frame| {
                    let reference = ReferenceRenderer::render(&scene, &frame);
                    assert_eq!(reference.to_f32().non_finite_count(), 0, "{name}: reference NaN");
                    (frame, reference)
                })
                .collect::<Vec<_>>()
        });
        check_against(&name, script, &scene, ctx, references);
    });
}

/// The GPU's frames of `scene` against their references, held to the scene's tolerances.
fn check_against(
    name: &str,
    script: &Path,
    scene: &footlight::scene::Scene,
    ctx: footlight::render::GpuContext,
    references: &[(footlight::scene::FrameState, footlight::render::ReferenceImage)],
) {
    let mut gpu = GpuRenderer::new(ctx, scene, &ShaderSource::builtin()).unwrap();
    let mut total = Figures::default();
    for (frame, reference) in references {
        let image = gpu.render(scene, frame).unwrap();
        total.add(&against_reference(&image, reference, scene, frame));
    }
    // The scene made for the exact front pre-pass is checked with it drawn.
    if name == "exact_overlap.rhai" {
        assert!(gpu.drew_exact_front(), "{name}: the exact front pre-pass was not drawn");
    }
    let backend = gpu.context().info.backend;
    let _ = writeln!(std::io::stderr(), "{name} ({backend:?}): {total}");
    if let Err(why) = total.check(&tolerances(script)) {
        panic!("{name}: {why}\n{total}");
    }
    assert!(total.interior > total.edge, "{name}: most pixels should be interior: {total}");
    // Where a texture's level of detail decides the colour, the GPU's estimate (from 2x2
    // pixel differences) and the reference's analytic footprint may blend other levels:
    // those pixels are counted apart, and at most a quarter may be more than a code off
    // (docs/accuracy.md gives the figures).
    let lod_share = total.lod_differ as f64 / total.lod.max(1) as f64;
    assert!(lod_share <= 0.25, "{name}: {lod_share:.3} of level-of-detail pixels differ: {total}");
    // Shadows (docs/accuracy.md, "Shadows"): no interior pixel, shadowed or lit, more than
    // a code off, and at most 0.5% of the surface's pixels (interior and shadow edge) on
    // the other side of a shadow's edge from the traced one.
    if name.starts_with("shadow_") {
        assert_eq!(total.codes_differ_by_more_than_one, 0, "{name}: {total}");
        assert!(total.shadow_edge > 0, "{name}: the scene shows no shadow edge: {total}");
        let surface = (total.interior + total.shadow_edge) as f64;
        let share = total.shadow_edge_differ as f64 / surface;
        assert!(
            share <= 0.005,
            "{name}: {:.3}% of pixels disagree on shadows: {total}",
            share * 100.0
        );
    }
}

#[test]
fn the_scene_list_is_what_this_file_expects() {
    let names: Vec<String> =
        scenes().iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(
        names,
        [
            "attenuation",
            "back_faces",
            "bright_colours",
            "directional",
            "emissive",
            "exact_closeup",
            "exact_cylinder",
            "exact_far",
            "exact_inside",
            "exact_intersecting",
            "exact_msaa",
            "exact_overlap",
            "exact_rows",
            "exact_scaled",
            "exact_terminator",
            "exact_textured",
            "exact_toon",
            "far_from_origin",
            "hierarchy",
            "linear_encoding",
            "many_lights",
            "msaa",
            "non_uniform_scale",
            "obj_mesh",
            "point",
            "shadow_exact",
            "shadow_grazing",
            "shadow_offscreen",
            "shadow_pillars",
            "shadow_sphere",
            "shadow_spot_cube",
            "shadow_torus",
            "shininess",
            "spot_hard",
            "spot_near",
            "spot_smooth",
            "texture_cutout",
            "texture_magnified",
            "texture_minified",
            "texture_mirror",
            "texture_obj",
            "texture_objects",
            "texture_rotated",
            "texture_wrap",
            "thousand_lights",
            "toon",
            "vertex_colors",
        ]
    );
}

macro_rules! conformance {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            let script = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/scenes")
                .join(concat!(stringify!($name), ".rhai"));
            verify(&script);
        }
    )*};
}

conformance!(
    attenuation,
    back_faces,
    bright_colours,
    directional,
    emissive,
    exact_closeup,
    exact_cylinder,
    exact_far,
    exact_inside,
    exact_intersecting,
    exact_msaa,
    exact_overlap,
    exact_rows,
    exact_scaled,
    exact_terminator,
    exact_textured,
    exact_toon,
    far_from_origin,
    hierarchy,
    linear_encoding,
    many_lights,
    msaa,
    non_uniform_scale,
    obj_mesh,
    point,
    shadow_exact,
    shadow_grazing,
    shadow_offscreen,
    shadow_pillars,
    shadow_sphere,
    shadow_spot_cube,
    shadow_torus,
    shininess,
    spot_hard,
    spot_near,
    spot_smooth,
    texture_cutout,
    texture_magnified,
    texture_minified,
    texture_obj,
    texture_objects,
    texture_mirror,
    texture_rotated,
    texture_wrap,
    thousand_lights,
    toon,
    vertex_colors,
);

#[test]
fn the_reference_detects_a_wrong_gpu_image() {
    // The comparison must be able to fail: a frame one 8-bit step too bright fails it.
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/point.rhai");
    let scene = load_scene(&script, &ScriptLimits::default()).unwrap().scene;
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame);
    common::on_each_gpu("conformance self-check", |ctx| {
        let mut image = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin())
            .unwrap()
            .render(&scene, &frame)
            .unwrap();
        for p in &mut image.pixels {
            p[1] += 0.01;
        }
        let figures = against_reference(&image, &reference, &scene, &frame);
        assert!(figures.check(&Tolerances::default()).is_err(), "{figures}");
    });
}
