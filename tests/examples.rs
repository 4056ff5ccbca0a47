//! Every example script renders without error, on the GPU, into real PNG files.

mod common;

use std::path::Path;

use footlight::job::{render, RenderJob};

fn example_scripts() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts");
    let mut scripts: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
        .collect();
    scripts.sort();
    scripts
}

fn renders(name: &str) {
    common::on_each_gpu(name, |_| {
        let script =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts").join(format!("{name}.rhai"));
        let out = tempfile::tempdir().unwrap();
        let mut job = RenderJob::new(&script, out.path());
        job.backend = common::test_backend();
        // Small and two frames: this checks that the script works, not how fast it renders.
        job.width = Some(160);
        job.height = Some(90);
        job.frames = footlight::frames::FrameSet::Range(0..2);
        let report = render(&job).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(report.manifest.frames.len(), 2);
        for frame in &report.manifest.frames {
            let png = image::open(out.path().join(&frame.file)).unwrap().to_rgb8();
            assert_eq!(png.dimensions(), (160, 90));
            // Something is lit: not every pixel is the background.
            let first = *png.get_pixel(0, 0);
            assert!(png.pixels().any(|p| *p != first), "{name}: {} is one flat colour", frame.file);
        }
        assert!(out.path().join("manifest.json").is_file());
    });
}

#[test]
fn every_example_script_has_a_test_here() {
    let names: Vec<String> = example_scripts()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "attenuation",
            "bench_exact",
            "bench_geometry",
            "bench_heavy",
            "bench_lights",
            "bench_many_lights",
            "bench_one_light",
            "bench_overdraw",
            "bench_overdraw_exact",
            "bench_scene",
            "bench_shadows",
            "bench_textured",
            "demo",
            "directional",
            "gltf_duck",
            "gltf_lamp",
            "gltf_milk_truck",
            "gltf_skin_and_morph",
            "moving_lights",
            "north_pole",
            "shadows",
            "spot_cones",
            "spot_hard",
            "spot_smooth",
            "textured",
            "vertex_colors",
            "water"
        ]
    );
}

#[test]
fn textured_renders() {
    renders("textured");
}

#[test]
fn shadows_renders() {
    renders("shadows");
}

#[test]
fn bench_exact_renders() {
    renders("bench_exact");
}

#[test]
fn bench_overdraw_exact_renders() {
    renders("bench_overdraw_exact");
}

#[test]
fn bench_many_lights_renders() {
    renders("bench_many_lights");
}

#[test]
fn bench_shadows_renders() {
    renders("bench_shadows");
}

#[test]
fn bench_textured_renders() {
    renders("bench_textured");
}

/// The cow of scripts/textured.rhai comes out patched, as its texture is: inside its
/// outline, near-black patches (and eyes) beside a white hide. Without the texture it is
/// one lit colour.
#[test]
fn the_textured_cow_comes_out_patched() {
    common::on_each_gpu("textured cow", |ctx| {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/textured.rhai");
        let scene = footlight::script::load_scene(&script, &Default::default()).unwrap().scene;
        let image = common::render_frame(ctx.clone(), &scene, 12);
        let luminance = |p: &[f32; 3]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        // The middle of the frame, where the cow stands (640x360: x 250..390, y 120..300).
        let region: Vec<f32> = (120..300)
            .flat_map(|y| (250..390).map(move |x| (x, y)))
            .map(|(x, y)| luminance(&image.pixels[y * 640 + x]))
            .collect();
        let dark = region.iter().filter(|&&l| l < 0.03).count();
        let white = region.iter().filter(|&&l| l > 0.5).count();
        assert!(dark > 200 && white > 2000, "dark {dark}, white {white}: not patched");
        // The same scene with the cow's map taken away: no such patches.
        let mut plain = scene.clone();
        for m in &mut plain.materials {
            if m.diffuse_map.is_some_and(|t| scene.textures[t].path.ends_with("spot_texture.png")) {
                m.diffuse_map = None;
            }
        }
        let image = common::render_frame(ctx, &plain, 12);
        let dark_plain = (120..300)
            .flat_map(|y| (250..390).map(move |x| (x, y)))
            .filter(|&(x, y)| luminance(&image.pixels[y * 640 + x]) < 0.03)
            .count();
        assert!(dark_plain < dark / 4, "untextured: {dark_plain} dark pixels, textured {dark}");
    });
}

#[test]
fn demo_renders() {
    renders("demo");
}

#[test]
fn gltf_duck_renders() {
    renders("gltf_duck");
}

#[test]
fn gltf_lamp_renders() {
    renders("gltf_lamp");
}

#[test]
fn gltf_milk_truck_renders() {
    renders("gltf_milk_truck");
}

#[test]
fn gltf_skin_and_morph_renders() {
    renders("gltf_skin_and_morph");
}

#[test]
fn moving_lights_renders() {
    renders("moving_lights");
}

#[test]
fn spot_cones_renders() {
    renders("spot_cones");
}

#[test]
fn attenuation_renders() {
    renders("attenuation");
}

#[test]
fn bench_scene_renders() {
    renders("bench_scene");
}

#[test]
fn bench_heavy_renders() {
    renders("bench_heavy");
}

#[test]
fn bench_geometry_renders() {
    renders("bench_geometry");
}

#[test]
fn bench_overdraw_renders() {
    renders("bench_overdraw");
}

#[test]
fn bench_one_light_renders() {
    renders("bench_one_light");
}

#[test]
fn bench_lights_renders() {
    renders("bench_lights");
}

#[test]
fn directional_renders() {
    renders("directional");
}

#[test]
fn spot_hard_renders() {
    renders("spot_hard");
}

#[test]
fn spot_smooth_renders() {
    renders("spot_smooth");
}

#[test]
fn north_pole_renders() {
    renders("north_pole");
}

#[test]
fn vertex_colors_renders() {
    renders("vertex_colors");
}

#[test]
fn water_renders() {
    renders("water");
}
