//! Texture maps through real scripts and files (docs/shading-notes.md, "Textures"): what
//! loads, what is shared, and the errors bad images get. Every bad image is an error that
//! names the file and the script line, never a panic, and never half applied.

mod common;

use std::path::Path;

use common::TestProject;
use footlight::scene::Scene;
use footlight::scene::MAX_SIDE;
use footlight::script::{load_scene_from_source, ScriptLimits};
use glam::DVec3;

fn scenes_folder() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenes/textures"))
}

/// A project holding a copy of one of tests/scenes/textures/'s images.
fn project_with(image: &str) -> TestProject {
    let project = TestProject::new();
    std::fs::copy(scenes_folder().join(image), project.path(image)).unwrap();
    project
}

fn textured(project: &TestProject, image: &str) -> footlight::Result<Scene> {
    project.load(
        "scene.rhai",
        &format!("plane(#{{ material: material(#{{ diffuse_map: \"{image}\" }}) }});"),
    )
}

/// The script error a material with `diffuse_map: image` gets: its line and message.
fn map_error(project: &TestProject, image: &str) -> (usize, String) {
    let source = format!(
        "// a textured plane\nplane(#{{ material: material(#{{ diffuse_map: \"{image}\" }}) }});"
    );
    let (line, _, message) = project.script_error(&source, &ScriptLimits::default());
    (line, message)
}

/// CRC-32 (PNG's), to write image headers by hand.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// A 1x1 RGB PNG whose header claims `width x height` (the pixel data stays one pixel).
fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&[10, 20, 30], 1, 1, image::ExtendedColorType::Rgb8)
        .unwrap();
    // IHDR starts at byte 8: length (4), "IHDR" (4), width, height, ..., CRC over type+data.
    png[16..20].copy_from_slice(&width.to_be_bytes());
    png[20..24].copy_from_slice(&height.to_be_bytes());
    let crc = crc32(&png[12..29]);
    png[29..33].copy_from_slice(&crc.to_be_bytes());
    png
}

use image::ImageEncoder;

#[test]
fn a_texture_is_read_once_however_many_materials_use_it() {
    let project = project_with("checker8.png");
    let source = "let a = material(#{ diffuse_map: \"checker8.png\" });\n\
                  let b = material(#{ diffuse_map: \"checker8.png\", specular_map: \"./checker8.png\" });\n\
                  plane(#{ material: a }); cube(#{ material: b });";
    let scene = project.load("scene.rhai", source).unwrap();
    assert_eq!(scene.textures.len(), 1);
    let (a, b) = (&scene.materials[0], &scene.materials[1]);
    assert_eq!((a.diffuse_map, b.diffuse_map, b.specular_map), (Some(0), Some(0), Some(0)));
    // watch sees the file once, as an input of its own.
    assert_eq!(scene.assets.iter().filter(|p| p.ends_with("checker8.png")).count(), 1);
    // 8x8: levels of 8, 4, 2 and 1 texels a side.
    assert_eq!(scene.textures[0].levels.len(), 4);
}

#[test]
fn a_script_run_again_gets_its_unchanged_textures_without_decoding_them_again() {
    let project = project_with("checker8.png");
    let first = textured(&project, "checker8.png").unwrap();
    let again = textured(&project, "checker8.png").unwrap();
    // The same decoded texture (the GPU renderer then keeps its upload too).
    assert!(std::sync::Arc::ptr_eq(&first.textures[0], &again.textures[0]));
    // New bytes in the file: decoded anew.
    std::fs::copy(scenes_folder().join("tiles4.png"), project.path("checker8.png")).unwrap();
    let changed = textured(&project, "checker8.png").unwrap();
    assert!(!std::sync::Arc::ptr_eq(&first.textures[0], &changed.textures[0]));
    assert_eq!(changed.textures[0].levels[0].width, 4);
}

#[test]
fn maps_can_be_set_through_a_material_handle() {
    let project = project_with("checker8.png");
    let source = "let m = material();\nm.diffuse_map = \"checker8.png\";\nm.wrap = \"clamp\";\n\
                  plane(#{ material: m });";
    let scene = project.load("scene.rhai", source).unwrap();
    assert_eq!(scene.materials[0].diffuse_map, Some(0));
    assert_eq!(
        scene.materials[0].wrap,
        footlight::scene::Wraps::both(footlight::scene::Wrap::Clamp)
    );
    let (line, _, message) = project.script_error(
        "let m = material();\nm.specular_map = \"nope.png\";",
        &ScriptLimits::default(),
    );
    assert_eq!(line, 2);
    assert!(message.contains("cannot open `nope.png`"), "{message}");
}

#[test]
fn texels_are_the_images_srgb_codes_decoded_to_linear() {
    let project = project_with("checker8.png");
    let scene = textured(&project, "checker8.png").unwrap();
    let level = &scene.textures[0].levels[0];
    // tools/make_textures.py: texel (0, 0) is sRGB (230, 70, 40), (1, 0) is (30, 90, 210).
    let decode = |c: f64| footlight::scene::srgb_to_linear(c / 255.0);
    let expected = DVec3::new(decode(230.0), decode(70.0), decode(40.0));
    assert!((level.texel(0, 0) - expected).abs().max_element() < 1e-3, "{}", level.texel(0, 0));
    let expected = DVec3::new(decode(30.0), decode(90.0), decode(210.0));
    assert!((level.texel(1, 0) - expected).abs().max_element() < 1e-3, "{}", level.texel(1, 0));
}

#[test]
fn palette_grey_alpha_16_bit_jpeg_and_1x1_images_load() {
    let project = project_with("palette.png");
    let scene = textured(&project, "palette.png").unwrap();
    // The palette's (0, 255, 0) is texel (1, 0).
    assert_eq!(scene.textures[0].levels[0].texel(1, 0), DVec3::new(0.0, 1.0, 0.0));

    let grey_alpha = image::GrayAlphaImage::from_raw(2, 1, vec![255, 0, 0, 255]).unwrap();
    grey_alpha.save(project.path("grey_alpha.png")).unwrap();
    let scene = textured(&project, "grey_alpha.png").unwrap();
    // Alpha is ignored: the first texel is white though fully transparent.
    assert_eq!(scene.textures[0].levels[0].texel(0, 0), DVec3::ONE);

    let deep =
        image::ImageBuffer::<image::Rgb<u16>, _>::from_raw(1, 1, vec![65535u16, 0, 32768]).unwrap();
    deep.save(project.path("deep.png")).unwrap();
    let scene = textured(&project, "deep.png").unwrap();
    let texel = scene.textures[0].levels[0].texel(0, 0);
    assert_eq!((texel.x, texel.y), (1.0, 0.0));
    let half = footlight::scene::srgb_to_linear(32768.0 / 65535.0);
    assert!((texel.z - half).abs() < 1e-3, "{texel}");
    // 1x1: one level.
    assert_eq!(scene.textures[0].levels.len(), 1);

    let rgb = image::RgbImage::from_pixel(16, 8, image::Rgb([200, 100, 50]));
    rgb.save(project.path("photo.jpg")).unwrap();
    let scene = textured(&project, "photo.jpg").unwrap();
    assert_eq!(scene.textures[0].levels[0].width, 16);
}

#[test]
fn bad_images_are_errors_naming_the_file_and_the_script_line() {
    let project = TestProject::new();
    std::fs::write(project.path("noise.png"), b"this is not a PNG at all").unwrap();
    let (line, message) = map_error(&project, "noise.png");
    assert_eq!(line, 2);
    assert!(message.contains("noise.png") && message.contains("not a PNG or JPEG"), "{message}");

    // A JPEG cut in half.
    let rgb = image::RgbImage::from_fn(64, 64, |x, y| image::Rgb([x as u8 * 4, y as u8 * 4, 90]));
    rgb.save(project.path("whole.jpg")).unwrap();
    let whole = std::fs::read(project.path("whole.jpg")).unwrap();
    std::fs::write(project.path("cut.jpg"), &whole[..whole.len() / 2]).unwrap();
    let (line, message) = map_error(&project, "cut.jpg");
    assert_eq!(line, 2);
    assert!(message.contains("cut.jpg") && message.contains("not a valid image"), "{message}");

    // A PNG cut in half.
    let png = image::RgbImage::from_fn(64, 64, |x, y| image::Rgb([x as u8, y as u8, 7]));
    png.save(project.path("whole.png")).unwrap();
    let whole = std::fs::read(project.path("whole.png")).unwrap();
    std::fs::write(project.path("cut.png"), &whole[..whole.len() / 2]).unwrap();
    let (_, message) = map_error(&project, "cut.png");
    assert!(message.contains("cut.png") && message.contains("not a valid image"), "{message}");

    std::fs::write(project.path("empty.png"), png_claiming(0, 5)).unwrap();
    let (_, message) = map_error(&project, "empty.png");
    assert!(message.contains("empty.png"), "{message}");

    // Too large: refused from its header, before any memory is given to its pixels.
    std::fs::write(project.path("huge.png"), png_claiming(16384, 16384)).unwrap();
    let (_, message) = map_error(&project, "huge.png");
    assert!(
        message.contains("16384x16384") && message.contains(&MAX_SIDE.to_string()),
        "{message}"
    );

    let (line, message) = map_error(&project, "missing.png");
    assert_eq!(line, 2);
    assert!(message.contains("cannot open `missing.png`"), "{message}");

    let (_, message) = map_error(&project, "../../../../../../etc/hostname");
    assert!(message.contains("outside the project folder"), "{message}");
}

#[test]
fn mtl_maps_load_relative_to_the_mtl_and_a_missing_one_is_a_warning() {
    let project = project_with("checker8.png");
    project.write(
        "models/a.mtl",
        "newmtl a\nKd 1 1 1\nmap_Kd ..\\checker8.png\nnewmtl b\nKd 1 1 1\nmap_Kd gone.png\n",
    );
    project.write(
        "models/a.obj",
        "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\no one\nusemtl a\nf 1/1 2/2 3/3\n\
         o two\nusemtl b\nf 1/1 3/3 2/2\n",
    );
    let source = "mesh(\"models/a.obj\");";
    let path = project.write("scene.rhai", source);
    let loaded = load_scene_from_source(&path, source, &ScriptLimits::default()).unwrap();
    let scene = &loaded.scene;
    assert_eq!(scene.textures.len(), 1);
    assert!(scene.materials.iter().any(|m| m.diffuse_map == Some(0)));
    // The part whose map is missing is drawn without it, and the user is told.
    assert!(scene.materials.iter().any(|m| m.diffuse_map.is_none()));
    assert!(
        loaded.warnings.iter().any(|w| w.contains("gone.png") && w.contains("not found")),
        "{:?}",
        loaded.warnings
    );

    // A corrupt map is an error at the line that loads the OBJ.
    std::fs::write(project.path("checker8.png"), b"broken").unwrap();
    let (line, _, message) =
        project.script_error("\n\nmesh(\"models/a.obj\");", &ScriptLimits::default());
    assert_eq!(line, 3);
    assert!(message.contains("map_Kd") && message.contains("checker8.png"), "{message}");
}

#[test]
fn uv_options_are_checked() {
    let project = TestProject::new();
    let bad = [
        ("material(#{ uv_scale: 0 });", "must be above 0"),
        ("material(#{ uv_scale: [1, 2, 3] });", "[u, v]"),
        ("material(#{ uv_offset: [1e9, 0] });", "within"),
        ("material(#{ wrap: \"mirrored\" });", "\"repeat\", \"clamp\" or \"mirror\""),
        ("material(#{ wrap: [\"repeat\"] });", "two of them, [u, v]"),
        ("material(#{ alpha_cutoff: 1.5 });", "alpha_cutoff"),
        ("material(#{ diffuse_map: 3 });", "path of a PNG or JPEG"),
    ];
    for (source, expected) in bad {
        let (line, _, message) = project.script_error(source, &ScriptLimits::default());
        assert_eq!(line, 1, "{source}");
        assert!(message.contains(expected), "{source}: {message}");
    }
    let scene = project
        .load(
            "scene.rhai",
            "let m = material(#{ uv_scale: [2, 3], uv_offset: 0.5, wrap: \"clamp\" });",
        )
        .unwrap();
    let m = &scene.materials[0];
    assert_eq!((m.uv_scale.x, m.uv_scale.y, m.uv_offset.x, m.uv_offset.y), (2.0, 3.0, 0.5, 0.5));
    assert_eq!(m.wrap, footlight::scene::Wraps::both(footlight::scene::Wrap::Clamp));
}
