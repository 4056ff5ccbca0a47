//! glTF animation clips: nodes where the spec's interpolations put them (the expected
//! values computed here from the spec's formulas, not footlight's code), the time mapping
//! (`speed`, `offset`, `loop`), a script's keys against a clip's, broken clips, and the
//! animated sample models playing on every backend as the reference renders them.

mod common;

use std::io::Write;

use base64::Engine as _;
use footlight::accuracy::{against_reference, Tolerances};
use footlight::render::{GpuRenderer, ReferenceRenderer, ShaderSource};
use footlight::scene::Scene;
use footlight::script::ScriptLimits;
use glam::{DQuat, DVec3};

use common::TestProject;

/// Floats as a little-endian buffer.
fn floats(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The test clip's data, one accessor per entry: (values, type, count).
fn clip_data(times3: [f32; 3]) -> Vec<(Vec<f32>, &'static str, usize)> {
    let lin = vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.0];
    // CUBICSPLINE: (in tangent, value, out tangent) per key.
    let cubic = vec![
        1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, // key 0
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, // key 1
        0.0, 3.0, 0.0, 1.0, 2.0, 0.0, 1.0, 1.0, 1.0, // key 2
    ];
    let s = (60f32).to_radians().sin();
    let c = (60f32).to_radians().cos();
    vec![
        (times3.to_vec(), "SCALAR", 3),
        (lin, "VEC3", 3),
        (cubic, "VEC3", 9),
        (vec![0.0, 1.0], "SCALAR", 2),
        // Identity, then 120 degrees about +Y.
        (vec![0.0, 0.0, 0.0, 1.0, 0.0, s, 0.0, c], "VEC4", 2),
    ]
}

/// A file with nodes `lin`, `step`, `cubic` (translations keyed LINEAR, STEP, CUBICSPLINE at
/// `times3`), and `spin` (a rotation of 120 degrees in 1 s, LINEAR) with a child `arm` one
/// unit along +X. Each node holds a small cube so the scene has something to draw.
fn clip_file(times3: [f32; 3], cubic_output: usize) -> String {
    let data = clip_data(times3);
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    for (k, (values, kind, count)) in data.iter().enumerate() {
        let start = bin.len();
        bin.extend(floats(values));
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{start},"byteLength":{}}}"#,
            bin.len() - start
        ));
        let extra = if k == 0 {
            format!(r#","min":[{}],"max":[{}]"#, times3[0], times3[2])
        } else {
            String::new()
        };
        accessors.push(format!(
            r#"{{"bufferView":{k},"componentType":5126,"count":{count},"type":"{kind}"{extra}}}"#
        ));
    }
    let cube_start = bin.len();
    let h = 0.05f32;
    let cube: Vec<f32> = vec![-h, -h, 0.0, h, -h, 0.0, 0.0, h, 0.0];
    bin.extend(floats(&cube));
    views.push(format!(r#"{{"buffer":0,"byteOffset":{cube_start},"byteLength":36}}"#));
    accessors.push(format!(
        r#"{{"bufferView":{},"componentType":5126,"count":3,"type":"VEC3","min":[-{h},-{h},0],"max":[{h},{h},0]}}"#,
        data.len()
    ));
    let mesh = data.len();
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0,1,2,3]}}],
"nodes":[{{"name":"lin","mesh":0}},{{"name":"step","mesh":0}},{{"name":"cubic","mesh":0}},{{"name":"spin","children":[4]}},
 {{"name":"arm","mesh":0,"translation":[1,0,0]}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{mesh}}}}}]}}],
"animations":[{{"name":"moves","samplers":[
  {{"input":0,"output":1,"interpolation":"LINEAR"}},{{"input":0,"output":1,"interpolation":"STEP"}},
  {{"input":0,"output":{cubic_output},"interpolation":"CUBICSPLINE"}},{{"input":3,"output":4}}],
 "channels":[{{"sampler":0,"target":{{"node":0,"path":"translation"}}}},{{"sampler":1,"target":{{"node":1,"path":"translation"}}}},
  {{"sampler":2,"target":{{"node":2,"path":"translation"}}}},{{"sampler":3,"target":{{"node":3,"path":"rotation"}}}}]}}],
"buffers":[{{"byteLength":{},"uri":"{uri}"}}],
"bufferViews":[{}],
"accessors":[{}]}}"#,
        bin.len(),
        views.join(","),
        accessors.join(",")
    )
}

/// The world position of the node named `name` at `time`.
fn world_position(scene: &Scene, name: &str, time: f64) -> DVec3 {
    let id = scene
        .nodes
        .iter()
        .position(|n| n.name == format!("glTF node `{name}`"))
        .unwrap_or_else(|| panic!("no node {name}"));
    scene.world_matrices(time)[id].w_axis.truncate()
}

/// The spec's cubic Hermite spline over a segment of `h` seconds at `s` in [0, 1].
fn hermite(v0: DVec3, out0: DVec3, v1: DVec3, in1: DVec3, h: f64, s: f64) -> DVec3 {
    let (s2, s3) = (s * s, s * s * s);
    v0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + out0 * h * (s3 - 2.0 * s2 + s)
        + v1 * (-2.0 * s3 + 3.0 * s2)
        + in1 * h * (s3 - s2)
}

fn close(a: DVec3, b: DVec3, what: &str) {
    assert!((a - b).length() < 1e-6, "{what}: {a}, the spec gives {b}");
}

#[test]
fn nodes_follow_the_specs_step_linear_cubic_and_slerp_between_keys() {
    let project = TestProject::new();
    project.write("c.gltf", &clip_file([0.0, 1.0, 2.0], 2));
    let scene = project.load("c.rhai", "gltf(\"c.gltf\");").unwrap();
    let (x, y) = (DVec3::X, DVec3::Y);
    for (t, expected) in [(0.25, x * 0.25), (1.5, x + y), (-1.0, DVec3::ZERO), (3.0, x + y * 2.0)] {
        close(world_position(&scene, "lin", t), expected, &format!("LINEAR at {t} s"));
    }
    for (t, expected) in [(0.99, DVec3::ZERO), (1.0, x), (1.5, x), (2.5, x + y * 2.0)] {
        close(world_position(&scene, "step", t), expected, &format!("STEP at {t} s"));
    }
    let v = [DVec3::ZERO, x, x + y * 2.0];
    let (out, inn) = ([x * 2.0, y, DVec3::ONE], [DVec3::ONE, DVec3::ZERO, y * 3.0]);
    for t in [0.1, 0.5, 0.9, 1.25, 1.75] {
        let k = if t < 1.0 { 0 } else { 1 };
        let expected = hermite(v[k], out[k], v[k + 1], inn[k + 1], 1.0, t - k as f64);
        close(world_position(&scene, "cubic", t), expected, &format!("CUBICSPLINE at {t} s"));
    }
    // 120 degrees about +Y in 1 s, slerped along the shorter arc: at t, 120 t degrees.
    for t in [0.25f64, 0.5, 0.75] {
        let angle = (120.0 * t).to_radians();
        let expected = DQuat::from_rotation_y(angle) * DVec3::X;
        close(world_position(&scene, "arm", t), expected, &format!("rotation at {t} s"));
    }
    // The scene lasts as long as the clip: keys up to 2 s at 24 fps.
    assert_eq!(scene.frame_count(), 49);
}

#[test]
fn speed_offset_and_loop_map_the_scenes_time_onto_the_clips() {
    let project = TestProject::new();
    project.write("c.gltf", &clip_file([0.0, 1.0, 2.0], 2));
    let scene = project
        .load(
            "c.rhai",
            "settings(#{ frames: 200 });\ngltf(\"c.gltf\", #{ speed: 2, offset: 1, repeat: true });",
        )
        .unwrap();
    // Scene time T is clip time (T - 1) * 2, repeating every 2 clip seconds (1 scene second).
    for (scene_time, clip_time) in [(1.125, 0.25), (1.75, 1.5), (2.125, 0.25), (5.75, 1.5)] {
        let expected = if clip_time < 1.0 {
            DVec3::X * clip_time
        } else {
            DVec3::X + DVec3::Y * (clip_time - 1.0) * 2.0
        };
        close(
            world_position(&scene, "lin", scene_time),
            expected,
            &format!("scene {scene_time} s"),
        );
    }
    close(world_position(&scene, "lin", 0.5), DVec3::ZERO, "before the offset the first key holds");
}

#[test]
fn a_script_keying_what_a_clip_plays_is_told_and_animation_false_frees_it() {
    let project = TestProject::new();
    project.write("c.gltf", &clip_file([0.0, 1.0, 2.0], 2));
    let script = "let g = gltf(\"c.gltf\");\ng.node(\"lin\").key(\"position\", 0, vec3(5, 0, 0));";
    let (line, _, message) = project.script_error(script, &ScriptLimits::default());
    assert_eq!(line, 2, "{message}");
    assert!(
        message.contains("played by the file's animation `moves`")
            && message.contains("animation: false"),
        "{message}"
    );
    let (_, _, message) = project.script_error(
        "let g = gltf(\"c.gltf\");\nlet s = g.node(\"spin\");\ns.rotation = vec3(0, 10, 0);",
        &ScriptLimits::default(),
    );
    assert!(message.contains("`rotation` is played by"), "{message}");
    let (_, _, message) = project.script_error(
        "let g = gltf(\"c.gltf\");\nlet s = g.node(\"spin\");\ns.look_at(vec3(0, 0, 5));",
        &ScriptLimits::default(),
    );
    assert!(message.contains("look_at: its `rotation` is played by"), "{message}");
    // The properties no clip plays stay the script's, and without the clip all of them are.
    project
        .load(
            "ok.rhai",
            "let g = gltf(\"c.gltf\");\ng.node(\"lin\").key(\"scale\", 0, vec3(2, 2, 2));",
        )
        .unwrap();
    let scene = project
        .load("free.rhai", "let g = gltf(\"c.gltf\", #{ animation: false });\ng.node(\"lin\").key(\"position\", 0, vec3(5, 0, 0));")
        .unwrap();
    close(world_position(&scene, "lin", 1.5), DVec3::new(5.0, 0.0, 0.0), "the script's key");
}

#[test]
fn broken_clips_are_errors_that_name_the_sampler_and_the_key() {
    let project = TestProject::new();
    let cases = [
        (
            clip_file([0.0, 1.0, 1.0], 2),
            "animations[0].samplers[0].input: times not increasing at key 2",
        ),
        (
            clip_file([0.0, f32::NAN, 2.0], 2).replace("NaN", "0"),
            "time 1 (NaN) is not a number of seconds",
        ),
        (
            clip_file([0.0, 1.0, 2.0], 1),
            "animations[0].samplers[2].output: 3 values for 3 keys; CUBICSPLINE needs 3 a key",
        ),
        (clip_file([-1.0, 1.0, 2.0], 2), "time 0 (-1) is not a number of seconds >= 0"),
    ];
    common::each_gltf_error(&project, &cases);
}

/// The animated sample models (skinned and morphed ones included), three frames each (the
/// first, a quarter and three quarters in), on every backend against the reference; and
/// their frames differ (the clip plays).
#[test]
fn the_animated_samples_play_as_the_reference_renders_them() {
    let Some(samples) = common::gltf_samples("gltf animated samples") else { return };
    let project = TestProject::new();
    common::copy_folder(&samples, &project.path("models"));
    let files = [
        "models/BoxAnimated/glTF/BoxAnimated.gltf",
        "models/AnimatedCube/glTF/AnimatedCube.gltf",
        "models/AnimatedTriangle/glTF/AnimatedTriangle.gltf",
        "models/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf",
        "models/SimpleSkin/glTF/SimpleSkin.gltf",
        "models/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf",
    ];
    let mut cases = Vec::new();
    for file in files {
        let script = format!(
            "settings(#{{ width: 160, height: 90, ambient: rgb(0.2, 0.2, 0.2) }});\nlet g = gltf(\"{file}\", #{{ rotation: vec3(0, 60, 0) }});\n\
             directional_light(#{{ direction: vec3(-1, -2, -1) }});\ncamera(#{{ frame: g }});"
        );
        let scene = project.load("a.rhai", &script).unwrap_or_else(|e| panic!("{file}: {e}"));
        let n = scene.frame_count();
        assert!(n > 2, "{file}: the clip makes the scene animated ({n} frames)");
        // A quarter and three quarters of the way in (halfway, a wheel's half turn may
        // look the same, and a skin's swing be back where it started).
        let frames: Vec<_> =
            [0, n / 4, 3 * n / 4].iter().map(|&i| scene.frame(i).unwrap()).collect();
        let references: Vec<_> =
            frames.iter().map(|f| ReferenceRenderer::render(&scene, f)).collect();
        let moved = references[1]
            .pixels
            .iter()
            .zip(&references[0].pixels)
            .filter(|(a, b)| (**a - **b).abs().max_element() > 1e-3)
            .count();
        assert!(moved > 0, "{file}: frame {} shows the same as frame 0", n / 4);
        cases.push((file, scene, frames, references));
    }
    common::on_each_gpu("gltf animated samples", |ctx| {
        for (file, scene, frames, references) in &cases {
            let mut gpu = GpuRenderer::new(ctx.clone(), scene, &ShaderSource::builtin()).unwrap();
            for (frame, reference) in frames.iter().zip(references) {
                let image = gpu.render(scene, frame).unwrap();
                let figures = against_reference(&image, reference, scene, frame);
                let _ = writeln!(std::io::stderr(), "{file} frame {}: {figures}", frame.index);
                if let Err(why) = figures.check(&Tolerances::default()) {
                    panic!("{file} frame {}: {why}\n{figures}", frame.index);
                }
            }
        }
    });
}

/// A deterministic stream of numbers (a linear congruential generator).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % n.max(1)
    }
}

/// Mutations of sample files: every number of the JSON replaced in turn by a value chosen
/// to break it (0, -1, a huge count, a fraction, 3), and bytes of the first `.bin` (key times
/// and values among them) changed. Animated (BoxAnimated, AnimatedMorphCube), skinned
/// (SimpleSkin), textured with a camera (Duck), cameras (Cameras), samplers (TextureSettingsTest).
/// Loading never panics, an error names the file, and a scene that loads evaluates its
/// first, middle and last frames without a panic.
#[test]
fn broken_sample_files_are_errors_never_panics() {
    let Some(samples) = common::gltf_samples("gltf number corpus") else { return };
    let mut total = (0, 0, 0);
    for model in [
        "BoxAnimated",
        "AnimatedMorphCube",
        "SimpleSkin",
        "Duck",
        "Cameras",
        "TextureSettingsTest",
        "LightsPunctualLamp",
    ] {
        // The lamp's textures take most of a second to decode: only the numbers near its
        // lights' keys, and fewer byte changes.
        let focus = (model == "LightsPunctualLamp").then_some("light");
        let (files, errors, loaded) =
            number_corpus(&samples.join(model).join("glTF"), model, focus);
        total = (total.0 + files, total.1 + errors, total.2 + loaded);
    }
    let _ = writeln!(
        std::io::stderr(),
        "number corpus: {} files, {} errors, {} loaded",
        total.0,
        total.1,
        total.2
    );
    assert!(total.1 > 0 && total.2 > 0, "{total:?}");
}

/// The spans of the numbers in `json` (digits and dots, not inside a name).
fn number_spans(json: &str) -> Vec<(usize, usize)> {
    let bytes = json.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            spans.push((start, i));
        }
        i += 1;
    }
    spans
}

/// Runs the mutations of `dir`'s `<model>.gltf` in a project of its own: (files, errors,
/// loaded). With a `focus`, only the numbers within 40 characters after that text.
fn number_corpus(dir: &std::path::Path, model: &str, focus: Option<&str>) -> (usize, usize, usize) {
    let project = TestProject::new();
    common::copy_folder(dir, project.root());
    let name = format!("{model}.gltf");
    let json = std::fs::read_to_string(dir.join(&name)).unwrap();
    let bin_name = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .find(|n| n.ends_with(".bin"))
        .expect("a .bin");
    let bin = std::fs::read(dir.join(&bin_name)).unwrap();
    let replacements = ["0", "-1", "4294967295", "0.5", "3"];
    let mut cases: Vec<(String, String, Vec<u8>)> = Vec::new();
    let near_focus =
        |start: usize| focus.is_none_or(|f| json[start.saturating_sub(40)..start].contains(f));
    let spans: Vec<(usize, usize)> =
        number_spans(&json).into_iter().filter(|&(start, _)| near_focus(start)).collect();
    let step = if json.len() > 20_000 && focus.is_none() { 7 } else { 1 };
    for (k, &(start, end)) in spans.iter().enumerate().step_by(step) {
        let with = replacements[k % replacements.len()];
        let text = format!("{}{with}{}", &json[..start], &json[end..]);
        cases.push((
            format!("{model}: number {k} ({}) made {with}", &json[start..end]),
            text,
            bin.clone(),
        ));
    }
    let mut rng = Lcg(34);
    for _ in 0..if focus.is_some() { 5 } else { 60 } {
        let mut bytes = bin.clone();
        let at = rng.next(bytes.len());
        bytes[at] = rng.next(256) as u8;
        cases.push((format!("{model}: bin byte {at} changed"), json.clone(), bytes));
    }
    let (mut errors, mut loaded) = (0, 0);
    for (what, text, bytes) in &cases {
        std::fs::write(project.path(&name), text).unwrap();
        std::fs::write(project.path(&bin_name), bytes).unwrap();
        let script = format!("gltf(\"{name}\");");
        let path = project.write("m.rhai", &script);
        let result = std::panic::catch_unwind(|| {
            footlight::script::load_scene_from_source(&path, &script, &ScriptLimits::default())
        });
        match result {
            Err(_) => panic!("{what}: loading panicked"),
            Ok(Err(e)) => {
                let message = e.to_string();
                assert!(message.contains(&name), "{what}: {message}");
                errors += 1;
            }
            Ok(Ok(done)) => {
                let scene = done.scene;
                let last = scene.frame_count() - 1;
                for index in [0, last / 2, last] {
                    let frame = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        scene.frame(index)
                    }));
                    // A key far away may put a node beyond the world's bounds: an error is
                    // fine, a panic is not.
                    assert!(frame.is_ok(), "{what}: frame {index} panicked");
                }
                loaded += 1;
            }
        }
    }
    (cases.len(), errors, loaded)
}
