//! glTF 2.0 scenes: the Khronos sample models load, render and match the reference on every
//! backend; nodes stand where the spec's transforms put them; the script API's options and
//! errors; and a corpus of broken files that must each give an error naming the file,
//! never a panic or an empty scene.

mod common;

use std::io::Write;

use std::path::Path;

use base64::Engine as _;
use footlight::accuracy::{against_reference, Figures, Tolerances};
use footlight::render::{GpuRenderer, ReferenceRenderer, ShaderSource};
use footlight::scene::{NodeKind, Part, Scene};
use footlight::script::{load_scene_from_source, ScriptLimits};
use glam::{DMat4, DQuat, DVec3, DVec4};

use common::TestProject;

/// A project holding a copy of the sample models under `models/`.
fn samples_project(test: &str) -> Option<TestProject> {
    let samples = common::gltf_samples(test)?;
    let project = TestProject::new();
    common::copy_folder(&samples, &project.path("models"));
    Some(project)
}

/// Every `.gltf` and `.glb` of the samples, relative to the project.
fn sample_files(project: &TestProject) -> Vec<String> {
    let mut files = Vec::new();
    for model in std::fs::read_dir(project.path("models")).unwrap() {
        let model = model.unwrap().path();
        for sub in ["glTF", "glTF-Binary"] {
            let Ok(entries) = std::fs::read_dir(model.join(sub)) else { continue };
            for f in entries {
                let f = f.unwrap().path();
                if f.extension().is_some_and(|e| e == "gltf" || e == "glb") {
                    files.push(f.strip_prefix(project.root()).unwrap().display().to_string());
                }
            }
        }
    }
    files.sort();
    files
}

/// A script that shows `file` lit from above, framed by the camera.
fn viewing_script(file: &str) -> String {
    format!(
        r#"settings(#{{ width: 160, height: 90, ambient: rgb(0.2, 0.2, 0.2) }});
let g = gltf("{file}");
directional_light(#{{ direction: vec3(-1, -2, -1) }});
camera(#{{ frame: g }});
"#
    )
}

/// How many pixels differ from the background by more than a code.
fn shown_pixels(image: &footlight::image::ImageF32, background: DVec3) -> usize {
    let bg = background.as_vec3();
    image
        .pixels
        .iter()
        .filter(|p| (p[0] - bg.x).abs() + (p[1] - bg.y).abs() + (p[2] - bg.z).abs() > 0.01)
        .count()
}

#[test]
fn every_sample_model_renders_as_the_reference_does_on_every_backend() {
    let Some(project) = samples_project("gltf samples") else { return };
    let files = sample_files(&project);
    assert!(files.len() >= 21, "the samples hold 21 models and 2 .glb files: {files:?}");
    let scenes: Vec<(String, Scene, Vec<_>)> = files
        .iter()
        .map(|file| {
            let loaded = load_scene_from_source(
                &project.path("view.rhai"),
                &viewing_script(file),
                &ScriptLimits::default(),
            )
            .unwrap_or_else(|e| panic!("{file}: {e}"));
            let scene = loaded.scene;
            let triangles: usize = common::object_meshes(&scene)
                .iter()
                .map(|&m| scene.meshes[m].triangle_count())
                .sum();
            assert!(triangles > 0, "{file}: no triangles were loaded");
            let frame = scene.frame(0).unwrap();
            let reference = ReferenceRenderer::render(&scene, &frame);
            assert_eq!(reference.to_f32().non_finite_count(), 0, "{file}: reference NaN");
            let references = vec![(frame, reference)];
            (file.clone(), scene, references)
        })
        .collect();
    common::on_each_gpu("gltf samples", |ctx| {
        for (file, scene, references) in &scenes {
            let mut gpu = GpuRenderer::new(ctx.clone(), scene, &ShaderSource::builtin()).unwrap();
            let (frame, reference) = &references[0];
            let image = gpu.render(scene, frame).unwrap();
            let shown = shown_pixels(&image, scene.settings.background);
            assert!(
                shown * 50 > image.pixels.len(),
                "{file}: a flat frame ({shown} pixels show the model)"
            );
            let figures: Figures = against_reference(&image, reference, scene, frame);
            let _ = writeln!(std::io::stderr(), "{file}: {figures}");
            if let Err(why) = figures.check(&Tolerances::default()) {
                panic!("{file}: {why}\n{figures}");
            }
            let lod_share = figures.lod_differ as f64 / figures.lod.max(1) as f64;
            assert!(lod_share <= 0.25, "{file}: {lod_share:.3} of level-of-detail pixels differ");
        }
    });
}

#[test]
fn what_footlight_does_not_draw_yet_is_named_in_a_warning() {
    let Some(project) = samples_project("gltf warnings") else { return };
    let cases = [
        (
            "models/AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf",
            "alphaMode BLEND (drawn opaque)",
        ),
        ("models/NormalTangentTest/glTF/NormalTangentTest.gltf", "normal maps"),
        ("models/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf", "KHR_materials_transmission"),
    ];
    for (file, said) in cases {
        let loaded = load_scene_from_source(
            &project.path("w.rhai"),
            &viewing_script(file),
            &ScriptLimits::default(),
        )
        .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(
            loaded.warnings.iter().any(|w| w.contains(said) && w.contains(file)),
            "{file}: {:?}",
            loaded.warnings
        );
    }
    let plain = load_scene_from_source(
        &project.path("w.rhai"),
        &viewing_script("models/Box/glTF/Box.gltf"),
        &ScriptLimits::default(),
    )
    .unwrap();
    assert!(plain.warnings.is_empty(), "Box has nothing footlight lacks: {:?}", plain.warnings);
    // Skins, morph targets and their clips are drawn as the file means: no warning.
    for file in [
        "models/SimpleSkin/glTF/SimpleSkin.gltf",
        "models/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",
    ] {
        let script = viewing_script(file);
        let loaded =
            load_scene_from_source(&project.path("w.rhai"), &script, &ScriptLimits::default())
                .unwrap();
        assert!(loaded.warnings.is_empty(), "{file}: {:?}", loaded.warnings);
    }
}

#[test]
fn the_lamps_lights_become_footlight_point_lights_by_the_documented_rule() {
    let Some(project) = samples_project("gltf lights") else { return };
    let file = "models/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf";
    let lights = |options: &str| {
        let script = format!("let g = gltf(\"{file}\"{options});");
        let scene = project.load("l.rhai", &script).unwrap();
        scene
            .nodes
            .iter()
            .filter_map(|n| match &n.kind {
                NodeKind::Light(l) => Some((n.name.clone(), l.clone())),
                _ => None,
            })
            .collect::<Vec<_>>()
    };
    let all = lights("");
    assert_eq!(all.len(), 5, "the file has 5 point lights");
    // Point.004: colour (1, 0.6278, 0.5012), intensity 180 candela: colour * 180 / pi.
    let (_, brightest) =
        all.iter().find(|(name, _)| name.contains("Point.004")).expect("Point.004");
    let expected =
        DVec3::new(1.0, 0.6278365254402161, 0.5012403726577759) * 180.0 / std::f64::consts::PI;
    assert!(
        (brightest.diffuse.base - expected).abs().max_element() < 1e-4,
        "{:?}",
        brightest.diffuse.base
    );
    match &brightest.kind {
        footlight::scene::LightParams::Point { attenuation } => {
            assert_eq!(attenuation.base, DVec3::new(0.0, 0.0, 1.0))
        }
        other => panic!("a point light, not {other:?}"),
    }
    assert!(lights(", #{ lights: false }").is_empty());
}

/// A glTF of unit-free test geometry: a cube of half-size `h` (8 corners, 36 indices, no
/// normals), as one base64 buffer.
fn cube_buffer(h: f32) -> (String, usize, usize) {
    let mut bytes = Vec::new();
    for i in 0..8 {
        for axis in 0..3 {
            let sign = if i >> axis & 1 == 1 { 1.0 } else { -1.0 };
            bytes.extend_from_slice(&(sign * h).to_le_bytes());
        }
    }
    let faces =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let positions = bytes.len();
    for [a, b, c, d] in faces {
        for i in [a, b, c, a, c, d] {
            bytes.extend_from_slice(&(i as u16).to_le_bytes());
        }
    }
    let indices = bytes.len() - positions;
    (base64::engine::general_purpose::STANDARD.encode(&bytes), positions, indices)
}

/// Colours of the test nodes: each node's mesh glows in its own.
const COLOURS: [[f64; 3]; 5] =
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0]];

/// A file whose nodes are moved by translations, a rotation, a scale, a `matrix` with a
/// negative determinant, and a hierarchy; node `k` holds mesh `k`, a cube glowing in
/// `COLOURS[k]`.
fn transforms_file() -> String {
    let (data, positions, indices) = cube_buffer(0.06);
    let meshes: Vec<String> = (0..5)
        .map(|k| {
            format!(
                r#"{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"material":{k}}}]}}"#
            )
        })
        .collect();
    let materials: Vec<String> = COLOURS
        .iter()
        .map(|[r, g, b]| format!(r#"{{"pbrMetallicRoughness":{{"baseColorFactor":[0,0,0,1],"metallicFactor":0}},"emissiveFactor":[{r},{g},{b}]}}"#))
        .collect();
    let s = std::f64::consts::FRAC_1_SQRT_2;
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0,1,3]}}],
"nodes":[
 {{"name":"a","mesh":0,"translation":[-1.0,0.5,0.0]}},
 {{"name":"b","mesh":1,"translation":[1.0,0.0,0.0],"rotation":[0,0,{s},{s}],"scale":[2,2,2],"children":[2]}},
 {{"name":"c","mesh":2,"translation":[0.3,0.0,0.0]}},
 {{"name":"d","mesh":3,"matrix":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,-0.8,0,1],"children":[4]}},
 {{"name":"e","mesh":4,"translation":[0.5,0.0,0.0]}}],
"meshes":[{meshes}],
"materials":[{materials}],
"buffers":[{{"byteLength":{len},"uri":"data:application/octet-stream;base64,{data}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{positions}}},{{"buffer":0,"byteOffset":{positions},"byteLength":{indices}}}],
"accessors":[
 {{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3","min":[-0.06,-0.06,-0.06],"max":[0.06,0.06,0.06]}},
 {{"bufferView":1,"componentType":5123,"count":36,"type":"SCALAR"}}]}}"#,
        meshes = meshes.join(","),
        materials = materials.join(","),
        len = positions + indices,
    )
}

/// Where the spec puts node `k`'s origin, in pixels of a `w x h` image seen by footlight's
/// default camera (at (0, 0, 5) looking down -Z, 45 degrees vertical): the node matrices
/// (T * R * S, or `matrix`) multiplied down the tree, and the `perspective_rh` projection.
fn expected_pixels(w: f64, h: f64) -> Vec<(f64, f64)> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let a = DMat4::from_translation(DVec3::new(-1.0, 0.5, 0.0));
    let b = DMat4::from_translation(DVec3::X)
        * DMat4::from_quat(DQuat::from_xyzw(0.0, 0.0, s, s))
        * DMat4::from_scale(DVec3::splat(2.0));
    let c = b * DMat4::from_translation(DVec3::new(0.3, 0.0, 0.0));
    let d = DMat4::from_cols_array(&[
        -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -0.8, 0.0, 1.0,
    ]);
    let e = d * DMat4::from_translation(DVec3::new(0.5, 0.0, 0.0));
    let view = DMat4::look_at_rh(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y);
    let projection = DMat4::perspective_rh(45f64.to_radians(), w / h, 0.1, 100.0);
    [a, b, c, d, e]
        .iter()
        .map(|m| {
            let clip = projection * view * *m * DVec4::new(0.0, 0.0, 0.0, 1.0);
            let ndc = clip.truncate() / clip.w;
            ((ndc.x + 1.0) / 2.0 * w, (1.0 - ndc.y) / 2.0 * h)
        })
        .collect()
}

/// The centroid (pixel centres) of the pixels nearest in colour to `colour`.
fn centroid(image: &footlight::image::ImageF32, colour: [f64; 3]) -> Option<(f64, f64)> {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for y in 0..image.height {
        for x in 0..image.width {
            let p = image.pixels[(y * image.width + x) as usize];
            let d: f64 = (0..3).map(|i| (p[i] as f64 - colour[i]).abs()).sum();
            if d < 0.05 {
                (sx, sy, n) = (sx + x as f64 + 0.5, sy + y as f64 + 0.5, n + 1.0);
            }
        }
    }
    (n > 0.0).then(|| (sx / n, sy / n))
}

#[test]
fn nodes_stand_within_a_pixel_of_where_the_spec_puts_them() {
    let project = TestProject::new();
    project.write("t.gltf", &transforms_file());
    let scene = project
        .load(
            "t.rhai",
            "settings(#{ width: 320, height: 240, encoding: \"linear\" });\ngltf(\"t.gltf\");",
        )
        .unwrap();
    let expected = expected_pixels(320.0, 240.0);
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame).to_f32();
    let check = |image: &footlight::image::ImageF32, who: &str| {
        for (k, colour) in COLOURS.iter().enumerate() {
            let (x, y) = centroid(image, *colour)
                .unwrap_or_else(|| panic!("{who}: node {k} is not in view"));
            let (ex, ey) = expected[k];
            let off = ((x - ex).powi(2) + (y - ey).powi(2)).sqrt();
            assert!(
                off <= 1.0,
                "{who}: node {k} at ({x:.2}, {y:.2}), the spec puts it at ({ex:.2}, {ey:.2})"
            );
        }
    };
    check(&reference, "reference");
    common::on_each_gpu("gltf node positions", |ctx| {
        check(&common::render_frame(ctx, &scene, 0), "GPU")
    });
}

#[test]
fn a_node_inside_is_a_handle_the_script_moves() {
    let project = TestProject::new();
    project.write("t.gltf", &transforms_file());
    let scene = project.load("n.rhai", "let g = gltf(\"t.gltf\");\nlet c = g.node(\"c\");\nc.position = vec3(0.0, 0.0, 0.0);\ng.position = vec3(0, 0, -1);").unwrap();
    let world = scene.world_matrices(0.0);
    let c = scene.nodes.iter().position(|n| n.name == "glTF node `c`").unwrap();
    // c now sits at b's origin, (1, 0, 0), moved with the whole file by (0, 0, -1).
    let at = world[c].w_axis.truncate();
    assert!((at - DVec3::new(1.0, 0.0, -1.0)).length() < 1e-9, "{at}");
    let (_, _, message) = project
        .script_error("let g = gltf(\"t.gltf\");\ng.node(\"cc\");", &ScriptLimits::default());
    assert!(message.contains("no glTF node named `cc`") && message.contains("`c`"), "{message}");
}

#[test]
fn options_that_cannot_be_met_are_errors_that_say_why() {
    let project = TestProject::new();
    project.write("t.gltf", &transforms_file());
    let cases = [
        ("gltf(\"t.gltf\", #{ scene: 3 });", "there is no scene 3"),
        ("gltf(\"t.gltf\", #{ scene: \"main\" });", "no scene named `main`"),
        ("gltf(\"t.gltf\", #{ camera: true });", "has no camera"),
        ("gltf(\"t.gltf\", #{ animation: \"walk\" });", "no animation named `walk`"),
        ("gltf(\"t.gltf\", #{ animation: 2 });", "there is no animation 2"),
        ("gltf(\"t.gltf\", #{ speed: 0 });", "speed"),
        ("gltf(\"missing.gltf\");", "cannot open `missing.gltf`"),
        ("gltf(\"t.gltf\", #{ lihgts: false });", "lights"),
    ];
    for (script, said) in cases {
        let (line, _, message) = project.script_error(script, &ScriptLimits::default());
        assert_eq!(line, 1, "{script}: {message}");
        assert!(message.contains(said), "{script}: {message}");
    }
}

#[test]
fn the_files_camera_becomes_the_scenes_and_an_orthographic_one_is_refused() {
    let Some(project) = samples_project("gltf cameras") else { return };
    let scene =
        project.load("c.rhai", "gltf(\"models/Duck/glTF/Duck.gltf\", #{ camera: true });").unwrap();
    let NodeKind::Camera(camera) = &scene.nodes[scene.camera].kind else { panic!("no camera") };
    // Duck.gltf's camera: yfov 0.6605925 rad, znear 1, zfar 10000.
    assert!((camera.fov.base - 0.6605925f64.to_degrees()).abs() < 1e-4, "{}", camera.fov.base);
    assert_eq!((camera.near, camera.far), (1.0, 10000.0));
    let parent = scene.nodes[scene.camera].parent.expect("the camera rides on its node");
    assert!(scene.nodes[parent].name.starts_with("glTF node"), "{}", scene.nodes[parent].name);
    let file = "models/Cameras/glTF/Cameras.gltf";
    let text = std::fs::read_to_string(project.path(file)).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let ortho = json["cameras"]
        .as_array()
        .unwrap()
        .iter()
        .position(|c| c["type"] == "orthographic")
        .unwrap();
    let name = json["cameras"][ortho]["name"]
        .as_str()
        .map(str::to_owned)
        .unwrap_or(format!("cameras[{ortho}]"));
    let (_, _, message) = project.script_error(
        &format!("gltf(\"{file}\", #{{ camera: \"{name}\" }});"),
        &ScriptLimits::default(),
    );
    assert!(message.contains("orthographic") && message.contains(&name), "{message}");
}

#[test]
fn every_file_a_gltf_reads_is_an_asset_that_watch_follows() {
    let Some(project) = samples_project("gltf assets") else { return };
    let scene =
        project.load("a.rhai", "gltf(\"models/BoxTextured/glTF/BoxTextured.gltf\");").unwrap();
    let names: Vec<String> = scene
        .assets
        .iter()
        .map(|a| a.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for wanted in ["BoxTextured.gltf", "BoxTextured0.bin", "CesiumLogoFlat.png"] {
        assert!(names.iter().any(|n| n == wanted), "{wanted} not in {names:?}");
    }
    assert!(
        scene.textures.iter().any(|t| t.path.ends_with("CesiumLogoFlat.png")),
        "the texture is the file's, for watch to reload"
    );
}

/// A deterministic stream of numbers (a linear congruential generator).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n.max(1)
    }
}

/// Loads `script` in `project`: `Ok(true)` when it loads with triangles, `Ok(false)` when
/// it loads with none (a silent empty scene), `Err(message)` for an error. A panic fails.
fn outcome(project: &TestProject, script: &str, what: &str) -> Result<bool, String> {
    let path = project.write("m.rhai", script);
    let result = std::panic::catch_unwind(|| {
        load_scene_from_source(&path, script, &ScriptLimits::default())
    });
    match result {
        Err(_) => panic!("{what}: loading panicked"),
        Ok(Err(e)) => Err(e.to_string()),
        Ok(Ok(loaded)) => Ok(loaded.scene.nodes.iter().any(|n| match n.kind {
            NodeKind::Object { mesh, .. } => loaded.scene.meshes[mesh].triangle_count() > 0,
            _ => false,
        })),
    }
}

/// Mutations of a `.glb` and of a `.gltf` with its `.bin`: truncations, flipped bytes, and
/// JSON edits (huge counts, offsets and lengths, wrong types, indices past the vertices).
#[test]
fn broken_files_are_errors_that_name_the_file_never_panics_or_empty_scenes() {
    let Some(samples) = common::gltf_samples("gltf corpus") else { return };
    let project = TestProject::new();
    let glb = std::fs::read(samples.join("Box/glTF-Binary/Box.glb")).unwrap();
    let gltf = std::fs::read_to_string(samples.join("Box/glTF/Box.gltf")).unwrap();
    let bin = std::fs::read(samples.join("Box/glTF/Box0.bin")).unwrap();
    let mut rng = Lcg(2026);
    let mut cases: Vec<(String, Vec<u8>, &str)> = Vec::new();
    for k in 0..40 {
        let at = if k < 20 { k * glb.len() / 20 } else { rng.next(glb.len()) };
        cases.push((format!("glb truncated at {at}"), glb[..at].to_vec(), "glb"));
    }
    for _ in 0..200 {
        let mut bytes = glb.clone();
        let at = rng.next(bytes.len());
        bytes[at] ^= 1 << rng.next(8);
        cases.push((format!("glb with byte {at} flipped"), bytes, "glb"));
    }
    for _ in 0..100 {
        let mut bytes = bin.clone();
        let at = rng.next(bytes.len());
        bytes[at] = rng.next(256) as u8;
        cases.push((format!("bin with byte {at} changed"), bytes, "bin"));
    }
    for (name, from, to) in json_edits() {
        assert!(gltf.contains(from), "{name}: the edit's text `{from}` is not in Box.gltf");
        cases.push((name.to_string(), gltf.replacen(from, to, 1).into_bytes(), "gltf"));
    }
    let (mut errors, mut drawn) = (0, 0);
    for (what, bytes, kind) in &cases {
        std::fs::write(project.path("Box0.bin"), if *kind == "bin" { bytes } else { &bin })
            .unwrap();
        std::fs::write(
            project.path("Box.gltf"),
            if *kind == "gltf" { bytes.as_slice() } else { gltf.as_bytes() },
        )
        .unwrap();
        std::fs::write(
            project.path("Box.glb"),
            if *kind == "glb" { bytes.as_slice() } else { glb.as_slice() },
        )
        .unwrap();
        let file = if *kind == "glb" { "Box.glb" } else { "Box.gltf" };
        match outcome(&project, &format!("gltf(\"{file}\");"), what) {
            Ok(true) => drawn += 1,
            Ok(false) => panic!("{what}: the scene loaded with no triangles and no error"),
            Err(message) => {
                assert!(
                    message.contains(file),
                    "{what}: the error does not name {file}: {message}"
                );
                errors += 1;
            }
        }
    }
    let _ = writeln!(
        std::io::stderr(),
        "gltf corpus: {} files, {errors} errors, {drawn} drawn",
        cases.len()
    );
    assert!(errors > cases.len() / 4, "most mutations break the file: {errors} of {}", cases.len());
}

/// Edits of Box.gltf's JSON: (what, text, replacement).
fn json_edits() -> Vec<(&'static str, &'static str, &'static str)> {
    vec![
        ("a huge index count", "\"count\": 36", "\"count\": 4294967295"),
        ("an index count past the view", "\"count\": 36", "\"count\": 37"),
        ("a huge vertex count", "\"count\": 24", "\"count\": 4000000000"),
        ("a huge byteOffset", "\"byteOffset\": 288", "\"byteOffset\": 18446744073709551000"),
        ("an offset past the view", "\"byteOffset\": 288", "\"byteOffset\": 400"),
        (
            "fewer positions than the indices use",
            "\"byteOffset\": 288,\n            \"componentType\": 5126,\n            \"count\": 24",
            "\"byteOffset\": 288,\n            \"componentType\": 5126,\n            \"count\": 20",
        ),
        ("a buffer claiming 4 GB", "\"byteLength\": 648", "\"byteLength\": 4294967295"),
        ("a view past its buffer", "\"byteLength\": 576", "\"byteLength\": 5760"),
        ("positions as bytes", "\"componentType\": 5126", "\"componentType\": 5121"),
        ("indices as floats", "\"componentType\": 5123", "\"componentType\": 5126"),
        ("positions as VEC2", "\"type\": \"VEC3\"", "\"type\": \"VEC2\""),
        ("a stride of 1", "\"byteStride\": 12", "\"byteStride\": 1"),
        ("a missing .bin", "Box0.bin", "Nothing.bin"),
        ("a .bin outside the project", "Box0.bin", "../../../../etc/passwd"),
        ("a network .bin", "Box0.bin", "https://example.com/Box0.bin"),
        ("not glTF", "\"asset\"", "\"assett\""),
        ("a cycle of nodes", "\"children\": [\n                1\n            ]", "\"children\": [\n                0\n            ]"),
        ("an accessor that does not exist", "\"POSITION\": 2", "\"POSITION\": 9"),
        ("a required extension", "\"asset\": {", "\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], \"extensionsUsed\": [\"KHR_draco_mesh_compression\"], \"asset\": {"),
        ("points", "\"mode\": 4", "\"mode\": 0"),
        ("a zero count", "\"count\": 24", "\"count\": 0"),
    ]
}

/// A `.glb` that claims a 4 GB buffer and an accessor of 4 billion vertices: refused, with
/// memory that stays near what an empty run takes.
#[test]
fn a_glb_that_claims_4_gb_is_refused_in_bounded_memory() {
    let project = TestProject::new();
    let json = r#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"buffers":[{"byteLength":4294967295}],
"bufferViews":[{"buffer":0,"byteLength":4294967295}],
"accessors":[{"bufferView":0,"componentType":5126,"count":357913941,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}]}"#;
    let mut chunk = json.as_bytes().to_vec();
    while chunk.len() % 4 != 0 {
        chunk.push(b' ');
    }
    let bin = vec![0u8; 64];
    let total = 12 + 8 + chunk.len() + 8 + bin.len();
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&chunk);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    std::fs::write(project.path("huge.glb"), &glb).unwrap();
    project.write("huge.rhai", "gltf(\"huge.glb\");");
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"));
    command
        .args(["render", "huge.rhai", "--out", "out"])
        .current_dir(project.root())
        .stderr(std::process::Stdio::piped());
    let (exited, peak_kib) = common::peak::run_with_peak_kib(&mut command);
    assert!(exited.is_err(), "the file must be refused");
    assert!(peak_kib < 300 * 1024, "peak memory {peak_kib} KiB for a file of {} bytes", glb.len());
    let o = common::run_footlight(&["render", "huge.rhai", "--out", "out"], project.root(), &[]);
    let stderr = common::stderr_of(&o);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("huge.glb: buffers[0]: declares 4294967295 bytes"), "{stderr}");
    assert!(!project.path("out").join("frame_0000.png").exists());
}

/// Six primitives over one vertex buffer, two materials in turn: two objects (two draws),
/// each a run of one mesh that holds the vertices once.
#[test]
fn primitives_that_share_a_material_become_one_mesh() {
    let project = TestProject::new();
    let (data, positions, indices) = cube_buffer(0.5);
    let accessors: Vec<String> = (0..6)
        .map(|f| format!(r#"{{"bufferView":1,"byteOffset":{},"componentType":5123,"count":6,"type":"SCALAR"}}"#, f * 12))
        .collect();
    let primitives: Vec<String> = (0..6)
        .map(|f| {
            format!(r#"{{"attributes":{{"POSITION":0}},"indices":{},"material":{}}}"#, f + 1, f % 2)
        })
        .collect();
    let file = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{}]}}],"materials":[{{}},{{"emissiveFactor":[1,0,0]}}],
"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{data}"}}],
"bufferViews":[{{"buffer":0,"byteLength":{positions}}},{{"buffer":0,"byteOffset":{positions},"byteLength":{indices}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3","min":[-0.5,-0.5,-0.5],"max":[0.5,0.5,0.5]}},{}]}}"#,
        primitives.join(","),
        positions + indices,
        accessors.join(",")
    );
    project.write("m.gltf", &file);
    let scene = project.load("m.rhai", "gltf(\"m.gltf\");").unwrap();
    let objects: Vec<(usize, usize, Part)> = scene
        .nodes
        .iter()
        .filter_map(|n| match n.kind {
            NodeKind::Object { mesh, material, part } => Some((mesh, material, part)),
            _ => None,
        })
        .collect();
    assert_eq!(objects.len(), 2, "one object per material");
    assert_eq!(objects[0].0, objects[1].0, "one mesh");
    assert_ne!(objects[0].1, objects[1].1, "two materials");
    // Six faces of the cube, flat-shaded (no normals): 12 triangles of 3 own vertices, the
    // three faces of each material a run of 6.
    let mesh = &scene.meshes[objects[0].0];
    assert_eq!((mesh.triangle_count(), mesh.positions.len()), (12, 36));
    let runs = [objects[0].2, objects[1].2];
    assert_eq!(runs, [Part::Run { first: 0, count: 6 }, Part::Run { first: 6, count: 6 }]);
    // Each run is the faces its material's primitives list, in file order: faces 0, 2, 4
    // and 1, 3, 5 of cube_buffer, each face's first triangle its corners a, b, c.
    let corner = |i: usize| [0, 1, 2].map(|axis| if i >> axis & 1 == 1 { 0.5 } else { -0.5 });
    let faces =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    for (run, parity) in runs.into_iter().zip([0, 1]) {
        let drawn: Vec<[[f32; 3]; 3]> = mesh.indices[run.indices(mesh)]
            .chunks(6)
            .map(|t| [0, 1, 2].map(|k| mesh.positions[t[k] as usize]))
            .collect();
        let listed: Vec<[[f32; 3]; 3]> = (0..6)
            .filter(|f| f % 2 == parity)
            .map(|f| [0, 1, 2].map(|k| corner(faces[f][k])))
            .collect();
        assert_eq!(drawn, listed, "the faces of material {parity}");
    }
    // Drawn, each run in its own material: from there the -X face (material 0, grey) and
    // the +Y and +Z faces (material 1, glowing red) show, in the reference and on each GPU.
    let script = "settings(#{ width: 64, height: 48 });
        camera(#{ position: vec3(-1.4, 1.1, 1.8), target: vec3(0, 0, 0) });
        point_light(#{ position: vec3(-2, 3, 2) });
        gltf(\"m.gltf\");";
    let scene = project.load("view.rhai", script).unwrap();
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame);
    let image = reference.to_f32();
    let pixels: Vec<[f32; 3]> = (0..48)
        .flat_map(|y| (0..64).map(move |x| (x, y)))
        .map(|(x, y)| image.pixel(x, y))
        .collect();
    let red = pixels.iter().filter(|p| p[0] > 0.9 && p[0] - p[1] > 0.5).count();
    let grey = pixels.iter().filter(|p| p[0] > 0.05 && (p[0] - p[1]).abs() < 0.02).count();
    assert!(red > 100 && grey > 100, "red faces {red} px, grey faces {grey} px");
    common::each_gpu_matches_reference("two materials over one mesh", &scene, &frame, &reference);
}

/// The bytes as a base64 `data:` URI.
fn data_uri(bytes: &[u8], mime: &str) -> String {
    format!("data:{mime};base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes))
}

/// A fan of one triangle whose third position comes from a sparse accessor, with
/// normalized u16 texture coordinates and normalized u8 RGBA colours: each value as the spec
/// defines it (normalized: `c / 255`, `c / 65535`; a fan of 3 is the triangle 1, 2, 0).
#[test]
fn sparse_normalized_and_fan_primitives_read_as_the_spec_defines_them() {
    let mut bin = Vec::new();
    for c in [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&c.to_le_bytes());
    }
    bin.extend_from_slice(&[2, 0, 0, 0]); // sparse index 2 (u8), padded
    for c in [0f32, 2.0, 0.0] {
        bin.extend_from_slice(&c.to_le_bytes());
    }
    for c in [0u16, 0, 65535, 0, 0, 65535] {
        bin.extend_from_slice(&c.to_le_bytes());
    }
    bin.extend_from_slice(&[255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0]);
    assert_eq!(bin.len(), 76);
    let file = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":1,"COLOR_0":2}},"mode":6,"material":0}}]}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[0.5,1,1,1],"metallicFactor":0}}}}],
"buffers":[{{"byteLength":76,"uri":"{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":4}},{{"buffer":0,"byteOffset":40,"byteLength":12}},
 {{"buffer":0,"byteOffset":52,"byteLength":12}},{{"buffer":0,"byteOffset":64,"byteLength":12}}],
"accessors":[
 {{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,2,0],
   "sparse":{{"count":1,"indices":{{"bufferView":1,"componentType":5121}},"values":{{"bufferView":2}}}}}},
 {{"bufferView":3,"componentType":5123,"normalized":true,"count":3,"type":"VEC2"}},
 {{"bufferView":4,"componentType":5121,"normalized":true,"count":3,"type":"VEC4"}}]}}"#,
        data_uri(&bin, "application/octet-stream")
    );
    let project = TestProject::new();
    project.write("f.gltf", &file);
    let scene = project.load("f.rhai", "gltf(\"f.gltf\");").unwrap();
    let mesh = &scene.meshes[*common::object_meshes(&scene).first().expect("one object")];
    // Flat (no normals): the fan's triangle (1, 2, 0), vertex 2 replaced by the sparse (0, 2, 0).
    assert_eq!(mesh.positions, [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]]);
    assert_eq!(mesh.normals, [[0.0, 0.0, 1.0]; 3]);
    // glTF's v runs down the image, footlight's up: (u, 1 - v).
    assert_eq!(mesh.uvs, [[1.0, 1.0], [0.0, 0.0], [0.0, 1.0]]);
    // COLOR_0 (alpha dropped) times the diffuse colour, base * (1 - metallic) = (0.5, 1, 1).
    assert_eq!(mesh.colors, [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.5, 0.0, 0.0]]);
    let NodeKind::Object { material, .. } =
        scene.nodes.iter().find(|n| matches!(n.kind, NodeKind::Object { .. })).unwrap().kind
    else {
        unreachable!()
    };
    assert!(scene.materials[material].vertex_colors);
}

/// A base colour texture on TEXCOORD_1 with `KHR_texture_transform`, and a material's factors:
/// the mapping docs/scripting.md states, computed here from its formulas.
#[test]
fn materials_map_onto_phong_by_the_documented_formulas() {
    let mut png = Vec::new();
    image::RgbImage::from_pixel(2, 2, image::Rgb([255, 255, 255]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let mut bin = Vec::new();
    for c in
        [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]
    {
        bin.extend_from_slice(&c.to_le_bytes());
    }
    for c in [0f32, 0.0, 1.0, 0.0, 0.0, 1.0, 0.25, 0.25, 0.75, 0.25, 0.25, 0.5] {
        bin.extend_from_slice(&c.to_le_bytes());
    }
    let file = format!(
        r#"{{"asset":{{"version":"2.0"}},"extensionsUsed":["KHR_texture_transform"],"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2,"TEXCOORD_1":3}},"material":0}}]}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[0.8,0.6,0.4,1],"metallicFactor":0.25,"roughnessFactor":0.5,
  "baseColorTexture":{{"index":0,"texCoord":1,"extensions":{{"KHR_texture_transform":{{"offset":[0.25,0.5],"scale":[2,3]}}}}}}}},
  "emissiveFactor":[0.1,0.2,0.3],"emissiveTexture":{{"index":0,"texCoord":1}}}}],
"textures":[{{"source":0,"sampler":0}}],"samplers":[{{"wrapS":33648,"wrapT":33071}}],"images":[{{"uri":"{}"}}],
"buffers":[{{"byteLength":{},"uri":"{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":36}},{{"buffer":0,"byteOffset":72,"byteLength":24}},{{"buffer":0,"byteOffset":96,"byteLength":24}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
 {{"bufferView":1,"componentType":5126,"count":3,"type":"VEC3"}},
 {{"bufferView":2,"componentType":5126,"count":3,"type":"VEC2"}},{{"bufferView":3,"componentType":5126,"count":3,"type":"VEC2"}}]}}"#,
        data_uri(&png, "image/png"),
        bin.len(),
        data_uri(&bin, "application/octet-stream")
    );
    let project = TestProject::new();
    project.write("m.gltf", &file);
    let scene = project.load("m.rhai", "gltf(\"m.gltf\");").unwrap();
    let (mesh, material) = scene
        .nodes
        .iter()
        .find_map(|n| match n.kind {
            NodeKind::Object { mesh, material, .. } => {
                Some((&scene.meshes[mesh], &scene.materials[material]))
            }
            _ => None,
        })
        .unwrap();
    // TEXCOORD_1, v flipped.
    assert_eq!(mesh.uvs, [[0.25, 0.75], [0.75, 0.75], [0.25, 0.5]]);
    let base = DVec3::new(0.8, 0.6, 0.4).as_vec3().as_dvec3();
    let close = |a: DVec3, b: DVec3| (a - b).abs().max_element() < 1e-6;
    assert!(close(material.diffuse, base * 0.75), "{}", material.diffuse);
    assert!(close(material.ambient, material.diffuse));
    // alpha = 0.25, n = (2 / 0.0625 - 2) / 4 = 7.5, Ks = F0 (n + 2) / 2, F0 = 0.04 * 0.75 + base * 0.25.
    assert!((material.shininess - 7.5).abs() < 1e-9, "{}", material.shininess);
    let f0 = DVec3::splat(0.04 * 0.75) + base * 0.25;
    assert!(close(material.specular, f0 * 4.75), "{}", material.specular);
    assert!(close(material.emissive, DVec3::new(0.1, 0.2, 0.3).as_vec3().as_dvec3()));
    // uv' = offset + scale * uv in glTF's v-down terms: uv_scale (2, 3), uv_offset (0.25, 1 - 0.5 - 3).
    assert_eq!(material.uv_scale.to_array(), [2.0, 3.0]);
    assert_eq!(material.uv_offset.to_array(), [0.25, -2.5]);
    // wrapS MIRRORED_REPEAT (33648), wrapT CLAMP_TO_EDGE (33071).
    use footlight::scene::{Wrap, Wraps};
    assert_eq!(material.wrap, Wraps { u: Wrap::Mirror, v: Wrap::Clamp });
    assert!(material.diffuse_map.is_some());
    // The emissive texture is the material's emissive map (the same image: one texture).
    assert_eq!(material.emissive_map, material.diffuse_map);
}

/// The lamp post's spot light: its angles in degrees, its colour by the rule, pointing down
/// its node's -Z, which the file turns to -Y.
#[test]
fn a_spot_light_keeps_its_cone_and_shines_along_its_nodes_minus_z() {
    let project = TestProject::new();
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/gltf/lamp_post.gltf");
    std::fs::copy(from, project.path("lamp.gltf")).unwrap();
    let scene = project.load("s.rhai", "gltf(\"lamp.gltf\");").unwrap();
    let frame = scene.frame(0).unwrap();
    let spots: Vec<_> =
        frame.lights.iter().filter(|l| l.kind == footlight::scene::LightType::Spot).collect();
    assert_eq!(spots.len(), 1);
    let spot = spots[0];
    assert!((spot.direction - DVec3::NEG_Y).length() < 1e-6, "{}", spot.direction);
    assert!(
        (spot.inner - 0.35).abs() < 1e-6 && (spot.outer - 0.6).abs() < 1e-6,
        "{} {}",
        spot.inner,
        spot.outer
    );
    let colour = DVec3::new(1.0, 0.9, 0.7) * 25.0 / std::f64::consts::PI;
    assert!((spot.diffuse - colour).abs().max_element() < 1e-4, "{}", spot.diffuse);
    assert_eq!(frame.lights.len(), 2, "the bulb and the spot");
}

/// Three squares in front of the camera: a single-sided one seen from behind (not drawn), a
/// double-sided one seen from behind (lit as if from the front: its normal flipped), and a
/// single-sided one facing the camera under a mirroring node (drawn: glTF's front faces
/// wind clockwise under a negative determinant). The reference and both GPUs agree.
#[test]
fn single_sided_back_faces_are_not_drawn_and_double_sided_ones_are_lit_flipped() {
    let mut bin = floats_of(&[-0.4, -0.4, 0.0, 0.4, -0.4, 0.0, 0.4, 0.4, 0.0, -0.4, 0.4, 0.0]);
    for i in [0u16, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let file = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0,1,2]}}],
"nodes":[{{"mesh":1,"translation":[-1.2,0,0]}},{{"mesh":2,"translation":[0,0,0]}},{{"mesh":3,"translation":[1.2,0,0],"scale":[-1,1,1]}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"material":2}}]}},
 {{"primitives":[{{"attributes":{{"POSITION":0}},"indices":2,"material":0}}]}},
 {{"primitives":[{{"attributes":{{"POSITION":0}},"indices":2,"material":1}}]}},
 {{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1,"material":2}}]}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[0,0,0,1]}},"emissiveFactor":[1,0,0]}},
 {{"doubleSided":true,"pbrMetallicRoughness":{{"baseColorFactor":[1,1,1,1],"metallicFactor":0,"roughnessFactor":1}}}},
 {{"pbrMetallicRoughness":{{"baseColorFactor":[0,0,0,1]}},"emissiveFactor":[0,1,0]}}],
"buffers":[{{"byteLength":72,"uri":"{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":12}},{{"buffer":0,"byteOffset":60,"byteLength":12}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-0.4,-0.4,0],"max":[0.4,0.4,0]}},
 {{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}},{{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}}]}}"#,
        data_uri(&bin, "application/octet-stream")
    );
    let project = TestProject::new();
    project.write("s.gltf", &file);
    let script =
        "settings(#{ width: 320, height: 240, encoding: \"linear\", background: rgb(0, 0, 1) });\n\
                  gltf(\"s.gltf\");\ndirectional_light(#{ direction: vec3(0, 0, -1) });";
    let scene = project.load("s.rhai", script).unwrap();
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame);
    // Each square's centre, projected as the node test does: x = -1.2, 0, 1.2 at z = 0.
    let half_width = 5.0 * (22.5f64).to_radians().tan() * (320.0 / 240.0);
    let pixel = |x: f64| ((x / half_width + 1.0) / 2.0 * 320.0) as usize + 120 * 320;
    let check = |pixels: &[DVec3], who: &str| {
        let (culled, flipped, mirrored) =
            (pixels[pixel(-1.2)], pixels[pixel(0.0)], pixels[pixel(1.2)]);
        assert!(
            (culled - DVec3::Z).length() < 1e-3,
            "{who}: the single-sided back face shows {culled}, not the background"
        );
        // A white Lambertian square facing the light head-on (flipped): Kd * 1 = 1 (Ks adds).
        assert!(
            flipped.x > 0.9,
            "{who}: the double-sided back face is {flipped}, not lit as a front"
        );
        assert!(
            (mirrored - DVec3::Y).length() < 1e-3,
            "{who}: the mirrored front face shows {mirrored}"
        );
    };
    check(&reference.pixels, "reference");
    common::on_each_gpu("gltf sides", |ctx| {
        let mut gpu = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin()).unwrap();
        let image = gpu.render(&scene, &frame).unwrap();
        let pixels: Vec<DVec3> = image
            .pixels
            .iter()
            .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
            .collect();
        check(&pixels, "GPU");
        let figures = against_reference(&image, &reference, &scene, &frame);
        figures.check(&Tolerances::default()).unwrap_or_else(|why| panic!("{why}\n{figures}"));
    });
}

fn floats_of(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// KHR_texture_transform with a rotation: where footlight reads the image for a few uvs is
/// where the extension's own formula (`t = T * R * S * uv` on glTF's v-down uv, R the
/// README's column-major `mat3(cos, sin, 0, -sin, cos, 0, 0, 0, 1)`) puts them.
#[test]
fn a_texture_transforms_rotation_reads_the_image_where_the_extension_says() {
    let (offset, rotation, scale) = ([0.3f64, -0.2], 0.5f64, [1.5f64, 0.75]);
    let file = transforms_file().replace(
        r#""pbrMetallicRoughness":{"baseColorFactor":[0,0,0,1],"metallicFactor":0},"emissiveFactor":[1,0,0]"#,
        &format!(
            r#""pbrMetallicRoughness":{{"baseColorFactor":[0,0,0,1],"metallicFactor":0,"baseColorTexture":{{"index":0,
"extensions":{{"KHR_texture_transform":{{"offset":[{},{}],"rotation":{rotation},"scale":[{},{}]}}}}}}}},"emissiveFactor":[1,0,0]"#,
            offset[0], offset[1], scale[0], scale[1]
        ),
    );
    let mut png = Vec::new();
    image::RgbImage::from_pixel(2, 2, image::Rgb([255, 255, 255]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let file = file.replacen(
        r#""buffers":"#,
        &format!(
            r#""textures":[{{"source":0}}],"images":[{{"uri":"{}"}}],"buffers":"#,
            data_uri(&png, "image/png")
        ),
        1,
    );
    let project = TestProject::new();
    project.write("r.gltf", &file);
    let scene = project.load("r.rhai", "gltf(\"r.gltf\");").unwrap();
    let material =
        scene.materials.iter().find(|m| m.diffuse_map.is_some()).expect("the textured material");
    let (c, s) = (rotation.cos(), rotation.sin());
    for f in [[0.0, 0.0], [1.0, 0.0], [0.25, 0.75], [-0.5, 2.0]] {
        // The extension on glTF's uv g = (u, 1 - v): t = O + R (S g), R = [[c, -s], [s, c]].
        let g = [f[0], 1.0 - f[1]];
        let sg = [scale[0] * g[0], scale[1] * g[1]];
        let spec = [offset[0] + c * sg[0] - s * sg[1], offset[1] + s * sg[0] + c * sg[1]];
        // footlight reads the image at (st.x, 1 - st.y) for its st (the file's values are
        // f32: agreement to 1e-6, where a wrong sign or order is off by tenths).
        let st = material.map_uv(glam::DVec2::from_array(f));
        let read = [st.x, 1.0 - st.y];
        assert!(
            (read[0] - spec[0]).abs() < 1e-6 && (read[1] - spec[1]).abs() < 1e-6,
            "uv {f:?}: {read:?}, the extension {spec:?}"
        );
    }
}

/// A quad facing +Z (2 units wide) showing an `n` x `n` checker through its emissive
/// texture (black base: the pixels are the texels), with the sampler's `magFilter` `mag`
/// and `minFilter` `min`.
fn checker_quad(n: u32, mag: u32, min: u32) -> String {
    let checker = image::RgbImage::from_fn(n, n, |x, y| {
        image::Rgb(if (x + y) % 2 == 0 { [255; 3] } else { [0; 3] })
    });
    let mut png = Vec::new();
    checker.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    let mut bin = floats_of(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0]);
    bin.extend(floats_of(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]));
    bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":1}},"indices":2,"material":0}}]}}],
"materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[0,0,0,1],"metallicFactor":0}},"emissiveFactor":[1,1,1],"emissiveTexture":{{"index":0}}}}],
"textures":[{{"source":0,"sampler":0}}],"samplers":[{{"magFilter":{mag},"minFilter":{min}}}],"images":[{{"uri":"{}"}}],
"buffers":[{{"byteLength":{},"uri":"{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":32}},{{"buffer":0,"byteOffset":80,"byteLength":12}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}},
 {{"bufferView":1,"componentType":5126,"count":4,"type":"VEC2"}},{{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}}]}}"#,
        data_uri(&png, "image/png"),
        bin.len(),
        data_uri(&bin, "application/octet-stream")
    )
}

/// The sampler's filters are read, and the GPU filters as the reference does: magnified,
/// NEAREST keeps the texels hard-edged where LINEAR blends them; minified (the 2-unit quad
/// is about 43 pixels tall), level 0 alone, the nearest level, or two blended.
#[test]
fn sampler_filters_are_read_and_both_renderers_filter_alike() {
    use footlight::scene::{Filter, Filters};
    let project = TestProject::new();
    let script = "settings(#{ width: 160, height: 90 }); gltf(\"q.gltf\");";
    // (checker size, magFilter, minFilter, the filters, the most pixels between black and
    // white: in the first two, magnified).
    let nearest = Filters { mag: Filter::Nearest, min: Filter::Nearest, mipmap: None };
    let nearest_level = Filters { mipmap: Some(Filter::Nearest), ..Filters::default() };
    let cases = [
        (4, 9728, 9728, nearest, 300),
        (4, 9729, 9987, Filters::default(), usize::MAX),
        (64, 9728, 9728, nearest, usize::MAX),
        (128, 9729, 9985, nearest_level, usize::MAX),
        (64, 9729, 9987, Filters::default(), usize::MAX),
    ];
    let mut blends = Vec::new();
    let scenes: Vec<(Scene, Vec<_>)> = cases
        .iter()
        .map(|&(n, mag, min, filters, _)| {
            project.write("q.gltf", &checker_quad(n, mag, min));
            let scene = project.load("q.rhai", script).unwrap();
            let material = scene.materials.iter().find(|m| m.emissive_map.is_some()).unwrap();
            assert_eq!(material.filter, filters, "magFilter {mag}, minFilter {min}");
            let frame = scene.frame(0).unwrap();
            let reference = ReferenceRenderer::render(&scene, &frame);
            let grey = reference.pixels.iter().filter(|p| p.x > 0.05 && p.x < 0.95).count();
            blends.push(grey);
            (scene, vec![(frame, reference)])
        })
        .collect();
    eprintln!("pixels between black and white, by case: {blends:?}");
    assert!(blends[0] <= cases[0].4, "nearest blends {} pixels", blends[0]);
    assert!(blends[1] > 4 * blends[0].max(100), "linear blends only {} pixels", blends[1]);
    // Minified, level 0's nearest texels alias to black and white where trilinear greys.
    assert!(blends[2] * 2 < blends[4], "level 0 nearest {blends:?}");
    common::on_each_gpu("gltf sampler filters", |ctx| {
        for (scene, references) in &scenes {
            let mut gpu = GpuRenderer::new(ctx.clone(), scene, &ShaderSource::builtin()).unwrap();
            let (frame, reference) = &references[0];
            let image = gpu.render(scene, frame).unwrap();
            let figures: Figures = against_reference(&image, reference, scene, frame);
            if let Err(why) = figures.check(&Tolerances::default()) {
                panic!("{:?}: {why}\n{figures}", scene.materials.last().map(|m| m.filter));
            }
        }
    });
}

/// The quad of [`checker_quad`] with material `material` (JSON) and images `images`
/// (PNG bytes, in order).
fn quad_with(material: &str, images: &[Vec<u8>]) -> String {
    let mut bin = floats_of(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0]);
    bin.extend(floats_of(&[0.0, 0.0, 1.0].repeat(4)));
    bin.extend(floats_of(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]));
    bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    let images: Vec<String> =
        images.iter().map(|png| format!(r#"{{"uri":"{}"}}"#, data_uri(png, "image/png"))).collect();
    let textures: Vec<String> = (0..images.len()).map(|i| format!(r#"{{"source":{i}}}"#)).collect();
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2}},"indices":3,"material":0}}]}}],
"materials":[{material}],"textures":[{}],"images":[{}],
"buffers":[{{"byteLength":{},"uri":"{}"}}],
"bufferViews":[{{"buffer":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":48}},{{"buffer":0,"byteOffset":96,"byteLength":32}},{{"buffer":0,"byteOffset":128,"byteLength":12}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}},
 {{"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"}},
 {{"bufferView":2,"componentType":5126,"count":4,"type":"VEC2"}},{{"bufferView":3,"componentType":5123,"count":6,"type":"SCALAR"}}]}}"#,
        textures.join(","),
        images.join(","),
        bin.len(),
        data_uri(&bin, "application/octet-stream")
    )
}

/// A metallic-roughness texture gives each texel its own metallic and roughness: each half
/// of a quad whose map is rough dielectric on the left and smooth metal on the right
/// renders as a quad with those factors and no map does, on the reference; the GPU
/// renders it as the reference does.
#[test]
fn a_metallic_roughness_texture_gives_each_texel_its_own_surface() {
    // Left: green 255 (rough), blue 0; right: green 64, blue 255 (metal).
    // (8 texels across, so that each quarter reads its half's texels alone: bilinear
    // filtering wraps at the quad's edges.)
    let map = image::RgbImage::from_fn(8, 2, |x, _| {
        image::Rgb(if x < 4 { [0, 255, 0] } else { [0, 64, 255] })
    });
    let mut png = Vec::new();
    map.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    let pbr = |extra: &str| {
        format!(r#"{{"pbrMetallicRoughness":{{"baseColorFactor":[0.9,0.5,0.2,1],{extra}}}}}"#)
    };
    let mapped = quad_with(&pbr(r#""metallicRoughnessTexture":{"index":0}"#), &[png]);
    let rough = quad_with(&pbr(r#""metallicFactor":0,"roughnessFactor":1"#), &[]);
    let smooth = quad_with(
        &pbr(&format!(r#""metallicFactor":1,"roughnessFactor":{}"#, 64.0f32 / 255.0)),
        &[],
    );
    let project = TestProject::new();
    let script =
        "settings(#{ width: 160, height: 90, ambient: rgb(0.1, 0.1, 0.1) }); gltf(\"q.gltf\");
point_light(#{ position: vec3(0, 0, 3), attenuation: vec3(1, 0, 0) });";
    let render = |file: &str| {
        project.write("q.gltf", file);
        let scene = project.load("q.rhai", script).unwrap();
        let frame = scene.frame(0).unwrap();
        let reference = ReferenceRenderer::render(&scene, &frame);
        (scene, frame, reference)
    };
    let (scene, frame, with_map) = render(&mapped);
    let material = scene.materials.iter().find(|m| m.metal_rough.is_some()).expect("the map");
    let mr = material.metal_rough.unwrap();
    assert_eq!((mr.metallic, mr.roughness), (1.0, 1.0), "the spec's default factors");
    let (_, _, rough) = render(&rough);
    let (_, _, smooth) = render(&smooth);
    // The quad spans about x 59..101 of 160; its left and right quarters, away from the
    // texel seam in the middle (bilinear there).
    let (mut left, mut right, mut apart) = (0.0f64, 0.0f64, 0.0f64);
    for y in 30..60 {
        for (x, near, other) in [(64, &rough, &smooth), (96, &smooth, &rough)] {
            let i = y * 160 + x;
            let d = (with_map.pixels[i] - near.pixels[i]).abs().max_element();
            if x < 80 {
                left = left.max(d)
            } else {
                right = right.max(d)
            }
            apart = apart.max((near.pixels[i] - other.pixels[i]).abs().max_element());
        }
    }
    eprintln!("against the maps' surfaces: left {left:e}, right {right:e}; apart {apart}");
    assert!(left < 1e-9 && right < 2e-3, "per texel: left {left}, right {right}");
    assert!(apart > 0.05, "the two surfaces differ: {apart}");
    common::on_each_gpu("gltf metallic-roughness map", |ctx| {
        let mut gpu = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin()).unwrap();
        let image = gpu.render(&scene, &frame).unwrap();
        let figures: Figures = against_reference(&image, &with_map, &scene, &frame);
        if let Err(why) = figures.check(&Tolerances::default()) {
            panic!("{why}\n{figures}");
        }
    });
}
