//! `footlight watch` as a user runs it: a real child process in a temporary project, real
//! file edits the way editors make them, and what it prints, writes and keeps. Every wait
//! is bounded by a deadline, and the child is killed when a test ends.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use std::time::{Duration, Instant, SystemTime};

use common::{ChildLog, TestProject};

/// How long any one thing may take before the test fails (a debug build on a loaded
/// two-core machine renders a small frame in well under a second).
const DEADLINE: Duration = Duration::from_secs(60);

use common::SMALL_SCENE as SCENE;

/// The built-in shader, which the tests edit as a user would edit their copy.
fn builtin_shader() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/phong.wgsl"))
        .expect("shaders/phong.wgsl")
}

/// `shader` with its last `return color;` (the end of `shade`, which every frame of the
/// test scenes goes through) made `with`.
fn edit_shade_return(shader: &str, with: &str) -> String {
    let at = shader.rfind("return color;").expect("shade() ends with `return color;`");
    format!("{}{with}{}", &shader[..at], &shader[at + "return color;".len()..])
}

/// The built-in shader, darker: a visible change.
fn darker_shader() -> String {
    edit_shade_return(&builtin_shader(), "return color * 0.5;")
}

/// A `footlight watch` child process and everything it printed on stderr.
struct Watch {
    log: ChildLog,
    project: TestProject,
    out: PathBuf,
}

impl Watch {
    /// Starts `footlight watch <args>` in `project` on the backend of the test (inside
    /// [`common::on_each_gpu`]) and waits for its first render.
    fn start(project: TestProject, args: &[&str]) -> Self {
        let backend = common::test_backend().name();
        let args: Vec<&str> = ["watch"]
            .into_iter()
            .chain(args.iter().copied())
            .chain(["--backend", backend, "--out", "out"])
            .collect();
        let log = ChildLog::footlight(project.root(), &args);
        let out = project.path("out");
        let mut watch = Watch { log, project, out };
        watch.wait_for("the first render", |text| text.lines().any(|l| l.starts_with("start")));
        watch
    }

    fn text(&self) -> String {
        self.log.text()
    }

    /// Waits until `done` holds for everything printed so far; returns that text.
    fn wait_for(&mut self, what: &str, done: impl Fn(&str) -> bool) -> String {
        self.log.wait_for(what, DEADLINE, done)
    }

    /// The lines that start a reload (or its error).
    fn reload_lines(&self) -> Vec<String> {
        reload_lines(&self.log.lines())
    }

    /// Waits for reload number `n` (1-based) and returns its line.
    fn reload(&mut self, n: usize) -> String {
        let text = self.wait_for(&format!("reload {n}"), |text| reload_lines_of(text).len() >= n);
        reload_lines_of(&text)[n - 1].clone()
    }

    fn status(&self) -> serde_json::Value {
        let text = std::fs::read_to_string(self.out.join("status.json")).expect("status.json");
        serde_json::from_str(&text).expect("status.json is JSON")
    }

    fn frame(&self, index: u32) -> Vec<u8> {
        std::fs::read(self.frame_path(index)).expect("the frame file")
    }

    fn frame_path(&self, index: u32) -> PathBuf {
        self.out.join(format!("frame_{index:04}.png"))
    }

    fn modified(&self, index: u32) -> SystemTime {
        std::fs::metadata(self.frame_path(index)).and_then(|m| m.modified()).expect("mtime")
    }

    /// The process is still running.
    fn assert_alive(&mut self) {
        let exited = self.log.child.try_wait().expect("try_wait");
        assert!(exited.is_none(), "footlight watch exited: {exited:?}\n{}", self.text());
    }

    /// Saves `text` to `name` the way vim and many IDEs do: a temporary file renamed over
    /// the original (the original inode goes away).
    fn save_by_rename(&self, name: &str, text: &str) {
        let temp = self.project.path(&format!(".{name}.swp"));
        std::fs::write(&temp, text).unwrap();
        std::fs::rename(&temp, self.project.path(name)).unwrap();
    }
}

/// The lines that start a reload (or its error), among `lines`.
fn reload_lines(lines: &[String]) -> Vec<String> {
    lines.iter().filter(|l| l.starts_with("reload ")).cloned().collect()
}

fn reload_lines_of(text: &str) -> Vec<String> {
    reload_lines(&text.lines().map(String::from).collect::<Vec<_>>())
}

fn project_with_shader() -> TestProject {
    let project = TestProject::new();
    project.write("scene.rhai", SCENE);
    project.write("phong.wgsl", &builtin_shader());
    project
}

#[test]
fn a_shader_edit_in_place_rebuilds_the_pipeline_without_running_the_script() {
    let test = "a_shader_edit_in_place_rebuilds_the_pipeline_without_running_the_script";
    common::on_each_gpu(test, |_| {
        let mut watch =
            Watch::start(project_with_shader(), &["scene.rhai", "--shader", "phong.wgsl"]);
        let before = watch.frame(0);
        let status = watch.status();
        assert_eq!(status["state"], "ok", "{status}");

        // std::fs::write truncates the file and writes it again: an in-place save.
        watch.project.write("phong.wgsl", &darker_shader());
        let line = watch.reload(1);
        assert!(line.contains("phong.wgsl changed"), "{line}");
        assert!(line.contains("built the pipeline"), "{line}");
        assert!(!line.contains("ran the script"), "a shader edit must not run the script: {line}");
        assert!(line.contains("1 written"), "{line}");
        assert_ne!(watch.frame(0), before, "the darker shader changes the frame");

        let status = watch.status();
        assert_eq!(status["state"], "ok", "{status}");
        assert_eq!(status["reload"], 1, "{status}");
        assert_eq!(status["last_good"]["reload"], 1, "{status}");
        assert!(status["last_good"]["total_ms"].as_f64().unwrap() > 0.0, "{status}");
        watch.assert_alive();
    });
}

#[test]
fn a_shader_saved_by_rename_is_picked_up_on_every_save() {
    let test = "a_shader_saved_by_rename_is_picked_up_on_every_save";
    common::on_each_gpu(test, |_| {
        let mut watch =
            Watch::start(project_with_shader(), &["scene.rhai", "--shader", "phong.wgsl"]);
        let original = watch.frame(0);
        watch.save_by_rename("phong.wgsl", &darker_shader());
        let line = watch.reload(1);
        assert!(line.contains("built the pipeline") && line.contains("1 written"), "{line}");
        let darker = watch.frame(0);
        assert_ne!(darker, original);
        // A watch that followed the first file's inode would go silent now.
        watch.save_by_rename("phong.wgsl", &builtin_shader());
        let line = watch.reload(2);
        assert!(line.contains("1 written"), "{line}");
        assert_eq!(watch.frame(0), original, "back to the original shader, back to its frame");
        watch.assert_alive();
    });
}

#[test]
fn a_broken_shader_keeps_the_last_good_frames_and_pipeline_and_resumes_when_fixed() {
    let test = "a_broken_shader_keeps_the_last_good_frames_and_pipeline_and_resumes_when_fixed";
    common::on_each_gpu(test, |_| {
        let mut watch =
            Watch::start(project_with_shader(), &["scene.rhai", "--shader", "phong.wgsl"]);
        let good = watch.frame(0);
        let good_time = watch.modified(0);
        let broken = edit_shade_return(&builtin_shader(), "return color +;");
        let line_number = broken.lines().position(|l| l.contains("return color +;")).unwrap() + 1;
        watch.project.write("phong.wgsl", &broken);

        let line = watch.reload(1);
        assert!(line.contains("shader error"), "{line}");
        let text = watch.wait_for("naga's report", |t| t.contains("return color +;"));
        assert!(text.contains(&format!("phong.wgsl:{line_number}:")), "{text}");
        let status = watch.status();
        assert_eq!(status["state"], "error", "{status}");
        assert_eq!(status["error"]["stage"], "shader", "{status}");
        assert!(status["error"]["file"].as_str().unwrap().ends_with("phong.wgsl"), "{status}");
        assert_eq!(status["error"]["line"], line_number, "{status}");
        assert!(status["error"]["column"].as_u64().unwrap() > 0, "{status}");
        assert_eq!(status["error"]["source_line"].as_str().unwrap().trim(), "return color +;");
        assert_eq!(status["last_good"]["reload"], 0, "{status}");
        assert_eq!(watch.frame(0), good, "the last good frame stays");
        assert_eq!(watch.modified(0), good_time, "the last good frame is not even rewritten");
        watch.assert_alive();

        // A script edit while the shader is broken still reports the shader, and the frame
        // stays; fixing the shader applies both.
        watch
            .project
            .write("scene.rhai", &SCENE.replace("rgb(0.8, 0.3, 0.2)", "rgb(0.2, 0.3, 0.8)"));
        let line = watch.reload(2);
        assert!(line.contains("shader error"), "{line}");
        assert_eq!(watch.modified(0), good_time);
        watch.project.write("phong.wgsl", &darker_shader());
        let line = watch.reload(3);
        assert!(line.contains("ran the script") && line.contains("built the pipeline"), "{line}");
        assert!(line.contains("1 written"), "{line}");
        assert_ne!(watch.frame(0), good);
        assert_eq!(watch.status()["state"], "ok");
        watch.assert_alive();
    });
}

#[test]
fn script_errors_and_runaway_scripts_keep_the_last_good_frames() {
    let test = "script_errors_and_runaway_scripts_keep_the_last_good_frames";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("scene.rhai", SCENE);
        let mut watch = Watch::start(project, &["scene.rhai", "--script-max-operations", "100000"]);
        let good = watch.frame(0);

        watch.project.write("scene.rhai", &format!("{SCENE}\nlet x = ;\n"));
        let line = watch.reload(1);
        assert!(line.contains("script error"), "{line}");
        let status = watch.status();
        assert_eq!(status["state"], "error", "{status}");
        assert_eq!(status["error"]["stage"], "script", "{status}");
        assert_eq!(status["error"]["line"], SCENE.lines().count() + 2, "{status}");
        assert_eq!(watch.frame(0), good);
        watch.assert_alive();

        watch.project.write("scene.rhai", &format!("{SCENE}\nloop {{ }}\n"));
        let line = watch.reload(2);
        assert!(line.contains("script error"), "{line}");
        let status = watch.status();
        assert!(status["error"]["message"].as_str().unwrap().contains("operations"), "{status}");
        assert_eq!(watch.frame(0), good);
        watch.assert_alive();

        watch
            .project
            .write("scene.rhai", &SCENE.replace("rgb(0.8, 0.3, 0.2)", "rgb(0.2, 0.3, 0.8)"));
        let line = watch.reload(3);
        assert!(line.contains("ran the script") && line.contains("1 written"), "{line}");
        assert_ne!(watch.frame(0), good);
        assert_eq!(watch.status()["state"], "ok");
    });
}

#[test]
fn a_script_broken_at_start_is_reported_and_rendered_once_fixed() {
    let test = "a_script_broken_at_start_is_reported_and_rendered_once_fixed";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("scene.rhai", "sphere(#{ radius: -1 });\n");
        let mut watch = Watch::start(project, &["scene.rhai"]);
        let text = watch.text();
        assert!(text.contains("start: script error (no good frames yet"), "{text}");
        assert!(text.contains("scene.rhai:1:"), "{text}");
        let status = watch.status();
        assert_eq!(status["state"], "error", "{status}");
        assert!(status["last_good"].is_null(), "{status}");
        assert!(!watch.frame_path(0).exists());
        watch.assert_alive();

        watch.project.write("scene.rhai", SCENE);
        let line = watch.reload(1);
        assert!(line.contains("ran the script") && line.contains("opened"), "{line}");
        assert!(line.contains("1 written"), "{line}");
        assert!(watch.frame_path(0).exists());
        assert_eq!(watch.status()["state"], "ok");
    });
}

#[test]
fn polling_picks_up_saves_where_file_events_do_not_arrive() {
    let test = "polling_picks_up_saves_where_file_events_do_not_arrive";
    common::on_each_gpu(test, |_| {
        let mut watch = Watch::start(
            project_with_shader(),
            &["scene.rhai", "--shader", "phong.wgsl", "--poll"],
        );
        assert!(watch.text().contains("(polling, debounce"), "{}", watch.text());
        let before = watch.frame(0);
        watch.save_by_rename("phong.wgsl", &darker_shader());
        let line = watch.reload(1);
        assert!(line.contains("built the pipeline") && line.contains("1 written"), "{line}");
        assert_ne!(watch.frame(0), before);
    });
}

#[test]
fn a_save_that_empties_the_file_first_is_not_reported_as_an_error() {
    let test = "a_save_that_empties_the_file_first_is_not_reported_as_an_error";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("scene.rhai", SCENE);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        // Some editors truncate the file, then write the content a moment later.
        watch.project.write("scene.rhai", "");
        std::thread::sleep(Duration::from_millis(60));
        watch.project.write("scene.rhai", &SCENE.replace("rgb(0.1, 0.1, 0.1)", "rgb(0, 0, 0.3)"));
        let line = watch.reload(1);
        assert!(line.contains("ran the script") && line.contains("1 written"), "{line}");
        // One reload, of the whole file: the empty moment was neither rendered (an empty
        // script is a valid, empty scene) nor reported.
        std::thread::sleep(Duration::from_millis(500));
        assert_eq!(watch.reload_lines().len(), 1, "{}", watch.text());
        assert!(!watch.text().contains("script error"), "{}", watch.text());
    });
}

/// An editor that writes a file in two parts (truncate and the first half, then the rest a
/// moment later), keeping it open or closing it in between: footlight reloads on the first
/// event, so it may read the half file, which does not parse. That state was never a save:
/// no error line, no error in status.json, and one reload per save, of the whole file.
#[test]
fn a_save_written_in_two_halves_is_one_reload_and_no_error() {
    let test = "a_save_written_in_two_halves_is_one_reload_and_no_error";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("scene.rhai", SCENE);
        // A window with room for a loaded machine: the halves come 5 ms apart.
        let args = ["scene.rhai", "--debounce", "200"];
        let mut watch = Watch::start(project, &args);
        let path = watch.project.path("scene.rhai");
        const SAVES: usize = 12;
        for n in 1..=SAVES {
            let text =
                SCENE.replace("rgb(0.1, 0.1, 0.1)", &format!("rgb(0.1, 0.1, {})", n as f64 / 20.0));
            // Cut inside `sphere(#{ ... })`: the first half never parses.
            let cut = text.find("radius: 1").expect("the scene has a sphere");
            {
                use std::io::Write;
                let mut file = std::fs::File::create(&path).unwrap();
                file.write_all(&text.as_bytes()[..cut]).unwrap();
                if n % 2 == 0 {
                    // Closed between the halves: the first close shows the half file.
                    drop(file);
                    std::thread::sleep(Duration::from_millis(5));
                    file = std::fs::OpenOptions::new().append(true).open(&path).unwrap();
                } else {
                    std::thread::sleep(Duration::from_millis(5));
                }
                file.write_all(&text.as_bytes()[cut..]).unwrap();
            }
            let line = watch.reload(n);
            assert!(line.contains("ran the script") && line.contains("1 written"), "{line}");
            assert_eq!(watch.status()["state"], "ok", "{}", watch.text());
        }
        // Time for a late, wrong report to show.
        std::thread::sleep(Duration::from_millis(600));
        let text = watch.text();
        assert_eq!(watch.reload_lines().len(), SAVES, "one reload a save:\n{text}");
        assert!(!text.contains("error"), "a half-written file was reported:\n{text}");
        assert!(!text.contains("saved with the same content"), "{text}");
        watch.assert_alive();
    });
}

#[test]
fn a_deleted_and_recreated_script_is_picked_up_again() {
    let test = "a_deleted_and_recreated_script_is_picked_up_again";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("scene.rhai", SCENE);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        let good = watch.frame(0);
        std::fs::remove_file(watch.project.path("scene.rhai")).unwrap();
        // Gone for longer than an editor's delete-then-create: reported, frames kept.
        let line = watch.reload(1);
        assert!(line.contains("script error"), "{line}");
        assert_eq!(watch.status()["state"], "error");
        assert_eq!(watch.frame(0), good);
        watch.assert_alive();

        watch.project.write("scene.rhai", &SCENE.replace("rgb(0.1, 0.1, 0.1)", "rgb(0.3, 0, 0)"));
        let line = watch.reload(2);
        assert!(line.contains("1 written"), "{line}");
        assert_ne!(watch.frame(0), good);
        // And it keeps watching the new file.
        watch.project.write("scene.rhai", SCENE);
        let line = watch.reload(3);
        assert!(line.contains("1 written"), "{line}");
        assert_eq!(watch.frame(0), good);
    });
}

const TRIANGLE_OBJ: &str = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";

#[test]
fn an_obj_edit_reloads_that_asset_without_running_the_script() {
    let test = "an_obj_edit_reloads_that_asset_without_running_the_script";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("models/tri.obj", TRIANGLE_OBJ);
        let scene = SCENE.replace(
            "sphere(#{ radius: 1,",
            "mesh(\"models/tri.obj\", #{ position: vec3(0, 0, 0),",
        );
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        let good = watch.frame(0);

        watch.project.write("models/tri.obj", &TRIANGLE_OBJ.replace("v 0 1 0", "v 0 1.5 0"));
        let line = watch.reload(1);
        assert!(line.contains("tri.obj changed") && line.contains("reloaded tri.obj"), "{line}");
        assert!(!line.contains("ran the script"), "an OBJ edit must not run the script: {line}");
        assert!(line.contains("1 written"), "{line}");
        let taller = watch.frame(0);
        assert_ne!(taller, good);

        watch.project.write("models/tri.obj", "v -1 -1 0\nv 1 -1\nf 1 2 7\n");
        let line = watch.reload(2);
        assert!(line.contains("asset error"), "{line}");
        let status = watch.status();
        assert_eq!(status["error"]["stage"], "asset", "{status}");
        assert!(status["error"]["file"].as_str().unwrap().ends_with("tri.obj"), "{status}");
        assert_eq!(watch.frame(0), taller);
        watch.assert_alive();

        watch.project.write("models/tri.obj", TRIANGLE_OBJ);
        let line = watch.reload(3);
        assert!(line.contains("reloaded tri.obj") && line.contains("1 written"), "{line}");
        assert_eq!(watch.frame(0), good);
        assert_eq!(watch.status()["state"], "ok");
    });
}

#[test]
fn a_missing_material_library_is_loaded_once_it_is_written() {
    let test = "a_missing_material_library_is_loaded_once_it_is_written";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        let obj = format!("mtllib tri.mtl\nusemtl red\n{TRIANGLE_OBJ}");
        project.write("models/tri.obj", &obj);
        // No `material:` in the script, which would stand in for the library's.
        let scene = SCENE.replace(
            "sphere(#{ radius: 1, material: material(#{ diffuse: rgb(0.8, 0.3, 0.2) }) });",
            "mesh(\"models/tri.obj\");",
        );
        assert!(scene.contains("tri.obj"));
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        assert!(watch.text().contains("material library not loaded"), "{}", watch.text());
        let plain = watch.frame(0);

        // Written later: the watch sees it, runs the script, and the OBJ takes its colour.
        watch.project.write("models/tri.mtl", "newmtl red\nKd 1 0 0\nKs 0 0 0\n");
        let line = watch.reload(1);
        assert!(line.contains("tri.mtl changed") && line.contains("ran the script"), "{line}");
        assert!(line.contains("1 written"), "{line}");
        assert_ne!(watch.frame(0), plain, "the frame in the library's red");
        watch.assert_alive();
    });
}

/// A triangle as a `.gltf` whose vertices are in `tri.bin` beside it.
const TRIANGLE_GLTF: &str = r#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"buffers":[{"byteLength":36,"uri":"tri.bin"}],"bufferViews":[{"buffer":0,"byteLength":36}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[-1,-1,0],"max":[1,1.5,0]}]}"#;

/// The triangle's vertices, the top one at height `top`.
fn triangle_bin(top: f32) -> Vec<u8> {
    [-1.0f32, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, top, 0.0]
        .iter()
        .flat_map(|c| c.to_le_bytes())
        .collect()
}

#[test]
fn a_gltf_buffer_edit_renders_again_and_a_broken_one_keeps_the_frames() {
    let test = "a_gltf_buffer_edit_renders_again_and_a_broken_one_keeps_the_frames";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("models/tri.gltf", TRIANGLE_GLTF);
        std::fs::write(project.path("models/tri.bin"), triangle_bin(1.0)).unwrap();
        let scene = SCENE
            .replace("sphere(#{ radius: 1,", "gltf(\"models/tri.gltf\", #{")
            .replace("material: material(#{ diffuse: rgb(0.8, 0.3, 0.2) }) });", "});");
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        let good = watch.frame(0);
        assert!(watch.status()["watching"].to_string().contains("tri.bin"), "{}", watch.status());

        std::fs::write(watch.project.path("models/tri.bin"), triangle_bin(1.5)).unwrap();
        let line = watch.reload(1);
        assert!(line.contains("tri.bin changed") && line.contains("1 written"), "{line}");
        let taller = watch.frame(0);
        assert_ne!(taller, good);

        std::fs::write(watch.project.path("models/tri.bin"), &triangle_bin(1.0)[..20]).unwrap();
        let line = watch.reload(2);
        assert!(line.contains("error"), "{line}");
        let text = watch.text();
        assert!(
            text.contains("tri.gltf: buffers[0]: declares 36 bytes, but only 20 are there"),
            "{text}"
        );
        assert_eq!(watch.frame(0), taller, "a broken buffer keeps the last good frames");
        watch.assert_alive();

        std::fs::write(watch.project.path("models/tri.bin"), triangle_bin(1.0)).unwrap();
        let line = watch.reload(3);
        assert!(line.contains("1 written"), "{line}");
        assert_eq!(watch.frame(0), good);
    });
}

/// A 2x2 PNG of one colour.
fn flat_png(rgb: [u8; 3]) -> Vec<u8> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image::RgbImage::from_pixel(2, 2, image::Rgb(rgb))
        .write_to(&mut bytes, image::ImageFormat::Png)
        .unwrap();
    bytes.into_inner()
}

#[test]
fn a_texture_edit_reloads_that_image_without_running_the_script() {
    let test = "a_texture_edit_reloads_that_image_without_running_the_script";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        std::fs::write(project.path("paint.png"), flat_png([200, 40, 40])).unwrap();
        let scene = SCENE.replace("diffuse: rgb(0.8, 0.3, 0.2)", "diffuse_map: \"paint.png\"");
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        let red = watch.frame(0);

        std::fs::write(watch.project.path("paint.png"), flat_png([40, 40, 200])).unwrap();
        let line = watch.reload(1);
        assert!(
            line.contains("paint.png changed") && line.contains("reloaded the texture"),
            "{line}"
        );
        assert!(!line.contains("ran the script"), "a texture edit must not run the script: {line}");
        assert!(line.contains("1 written"), "{line}");
        let blue = watch.frame(0);
        assert_ne!(blue, red);

        // A broken image keeps the last good frame, and says where the error is.
        std::fs::write(watch.project.path("paint.png"), b"not a png").unwrap();
        let line = watch.reload(2);
        assert!(line.contains("asset error"), "{line}");
        let status = watch.status();
        assert_eq!(status["error"]["stage"], "asset", "{status}");
        assert!(status["error"]["file"].as_str().unwrap().ends_with("paint.png"), "{status}");
        assert_eq!(watch.frame(0), blue);
        watch.assert_alive();

        std::fs::write(watch.project.path("paint.png"), flat_png([200, 40, 40])).unwrap();
        let line = watch.reload(3);
        assert!(line.contains("reloaded the texture") && line.contains("1 written"), "{line}");
        assert_eq!(watch.frame(0), red);
        assert_eq!(watch.status()["state"], "ok");
    });
}

#[test]
fn a_material_shader_edit_rebuilds_its_pipeline_without_running_the_script() {
    let test = "a_material_shader_edit_rebuilds_its_pipeline_without_running_the_script";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        let red =
            "fn shade_material(s: Surface) -> vec3<f32> {\n  return vec3<f32>(1.0, 0.0, 0.0);\n}\n";
        project.write("shaders/own.wgsl", red);
        let scene = SCENE.replace("diffuse: rgb(0.8, 0.3, 0.2)", "shader: \"shaders/own.wgsl\"");
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        let good = watch.frame(0);

        watch.project.write("shaders/own.wgsl", &red.replace("1.0, 0.0, 0.0", "0.0, 1.0, 0.0"));
        let line = watch.reload(1);
        assert!(
            line.contains("own.wgsl changed") && line.contains("read own.wgsl again"),
            "{line}"
        );
        assert!(!line.contains("ran the script"), "a shader edit must not run the script: {line}");
        assert!(line.contains("built the pipeline") && line.contains("1 written"), "{line}");
        let green = watch.frame(0);
        assert_ne!(green, good);

        let broken = red.replace("return vec3<f32>(1.0, 0.0, 0.0);", "return vec3<f32>(1.0 +);");
        watch.project.write("shaders/own.wgsl", &broken);
        let line = watch.reload(2);
        assert!(line.contains("shader error"), "{line}");
        let status = watch.status();
        assert_eq!(status["error"]["stage"], "shader", "{status}");
        assert!(status["error"]["file"].as_str().unwrap().ends_with("own.wgsl"), "{status}");
        assert_eq!(status["error"]["line"], 2, "{status}");
        assert_eq!(watch.frame(0), green, "the last good frame stays");
        watch.assert_alive();

        watch.project.write("shaders/own.wgsl", red);
        let line = watch.reload(3);
        assert!(line.contains("read own.wgsl again") && line.contains("1 written"), "{line}");
        assert_eq!(watch.frame(0), good);
        assert_eq!(watch.status()["state"], "ok");
    });
}

#[test]
fn a_save_with_the_same_content_renders_nothing() {
    let test = "a_save_with_the_same_content_renders_nothing";
    common::on_each_gpu(test, |_| {
        let mut watch =
            Watch::start(project_with_shader(), &["scene.rhai", "--shader", "phong.wgsl"]);
        let written = watch.modified(0);
        watch.project.write("scene.rhai", SCENE);
        watch.save_by_rename("phong.wgsl", &builtin_shader());
        watch.wait_for("the no-op save", |t| t.matches("saved with the same content").count() >= 1);
        // Give a wrongly triggered reload the time to show.
        std::thread::sleep(Duration::from_millis(500));
        assert!(watch.reload_lines().is_empty(), "{}", watch.text());
        assert_eq!(watch.modified(0), written);
        assert_eq!(watch.status()["reload"], 0);
    });
}

#[test]
fn a_script_edit_rewrites_only_the_frames_it_changes() {
    let test = "a_script_edit_rewrites_only_the_frames_it_changes";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        // Three frames; the light moves only between frames 1 and 2.
        let scene = format!(
            "{SCENE}\nlet moving = point_light(#{{ position: vec3(-2, 0, 3) }});\n\
             moving.key(\"position\", 0.0, vec3(-2, 0, 3));\n\
             moving.key(\"position\", 1.0, vec3(-2, 0, 3));\n\
             moving.key(\"position\", 2.0, vec3(-2, 1, 3));\n\
             settings(#{{ fps: 1 }});\n"
        );
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        assert!(watch.text().contains("3 frames: 3 rendered, 3 written"), "{}", watch.text());
        let times: Vec<_> = (0..3).map(|i| watch.modified(i)).collect();
        let frames: Vec<_> = (0..3).map(|i| watch.frame(i)).collect();

        // Only the last key changes: frames 0 and 1 are not even rendered again.
        watch.project.write("scene.rhai", &scene.replace("vec3(-2, 1, 3)", "vec3(-2, -1, 3)"));
        let line = watch.reload(1);
        assert!(line.contains("3 frames: 1 rendered, 1 written, 2 unchanged"), "{line}");
        assert_eq!(watch.modified(0), times[0]);
        assert_eq!(watch.modified(1), times[1]);
        assert_ne!(watch.frame(2), frames[2]);

        // A comment changes no picture: the script runs, nothing is rendered or written.
        let commented =
            format!("// a comment\n{}", scene.replace("vec3(-2, 1, 3)", "vec3(-2, -1, 3)"));
        watch.project.write("scene.rhai", &commented);
        let line = watch.reload(2);
        assert!(line.contains("ran the script"), "{line}");
        assert!(line.contains("0 rendered, 0 written, 3 unchanged"), "{line}");

        // A shorter animation: the frames past its new end go, the others stay.
        watch.project.write("scene.rhai", &commented.replace("fps: 1", "fps: 1, frames: 2"));
        let line = watch.reload(3);
        assert!(line.contains("2 frames: 0 rendered, 0 written, 2 unchanged, 1 removed"), "{line}");
        assert!(!watch.frame_path(2).exists());
        assert_eq!(watch.modified(1), times[1]);
        let manifest: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(watch.out.join("manifest.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(manifest["frames"].as_array().unwrap().len(), 2, "{manifest}");
    });
}

#[test]
fn an_edit_of_update_rerenders_the_frames_it_moves_and_an_update_error_keeps_them() {
    let test = "an_edit_of_update_rerenders_the_frames_it_moves_and_an_update_error_keeps_them";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        // Three frames; update() moves a light from frame 1 on.
        let scene = format!(
            "{SCENE}\nsettings(#{{ fps: 1, frames: 3 }});\n\
             let moving = point_light(#{{ position: vec3(-2, 0, 3) }});\n\
             fn update(t, frame) {{\n  if frame >= 1 {{ moving.position = vec3(-2, t, 3); }}\n}}\n"
        );
        project.write("scene.rhai", &scene);
        let mut watch = Watch::start(project, &["scene.rhai"]);
        assert!(watch.text().contains("3 frames: 3 rendered, 3 written"), "{}", watch.text());
        let frames: Vec<_> = (0..3).map(|i| watch.frame(i)).collect();
        assert_ne!(frames[1], frames[2], "update moved the light between frames 1 and 2");

        // Now only frame 2 moves: frame 1 changes back, frame 0 is untouched.
        watch.project.write("scene.rhai", &scene.replace("frame >= 1", "frame >= 2"));
        let line = watch.reload(1);
        assert!(line.contains("3 frames: 1 rendered, 1 written, 2 unchanged"), "{line}");
        assert_ne!(watch.frame(1), frames[1]);
        assert_eq!(watch.frame(2), frames[2]);

        // An error inside update at frame 2: a script error naming the frame; frames kept.
        let kept: Vec<_> = (0..3).map(|i| watch.frame(i)).collect();
        watch.project.write("scene.rhai", &scene.replace("vec3(-2, t, 3)", "vec3(-2, t, 1 / 0)"));
        let line = watch.reload(2);
        assert!(line.contains("script error"), "{line}");
        let text = watch.wait_for("the update error", |t| t.contains("in update(t = 1, frame 1)"));
        assert!(text.contains("scene.rhai:"), "{text}");
        assert_eq!(watch.status()["error"]["stage"], "script");
        assert_eq!((0..3).map(|i| watch.frame(i)).collect::<Vec<_>>(), kept);
        watch.assert_alive();
    });
}

/// A project whose script lies in scripts/ and loads a model from assets/, as a user's does.
fn project_with_folders() -> TestProject {
    let project = TestProject::new();
    project.write("assets/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    project.write("scripts/scene.rhai", &format!("{SCENE}\nmesh(\"../assets/tri.obj\");\n"));
    project
}

#[test]
fn ctrl_c_sigterm_and_sighup_end_the_watch_alike_and_leave_status_json_stopped() {
    let test = "ctrl_c_sigterm_and_sighup_end_the_watch_alike";
    common::on_each_gpu(test, |_| {
        for signal in ["INT", "TERM", "HUP"] {
            let mut watch = Watch::start(project_with_folders(), &["scripts/scene.rhai"]);
            assert_eq!(watch.status()["state"], "ok");
            let pid = watch.log.child.id().to_string();
            let sent = Command::new("kill").args([&format!("-{signal}"), &pid]).status();
            assert!(sent.expect("kill runs").success());
            let start = Instant::now();
            let status = loop {
                if let Some(status) = watch.log.child.try_wait().unwrap() {
                    break status;
                }
                assert!(start.elapsed() < DEADLINE, "still running after SIG{signal}");
                std::thread::sleep(Duration::from_millis(20));
            };
            assert!(status.success(), "SIG{signal}: {status:?}\n{}", watch.text());
            watch.wait_for("the goodbye line", |t| t.contains("stopped watching"));
            assert!(watch.frame_path(0).exists(), "SIG{signal}: the frames stay");
            let json = watch.status();
            assert_eq!(json["state"], "stopped", "SIG{signal}: {json}");
            assert_eq!(json["pid"].as_u64(), Some(pid.parse().unwrap()));
        }
    });
}

#[test]
fn status_json_shows_every_path_relative_to_the_folder_the_watch_started_in() {
    common::on_each_gpu("status_json_shows_every_path_relative", |_| {
        let mut watch = Watch::start(project_with_folders(), &["scripts/scene.rhai"]);
        let json = watch.status();
        let folder = watch.project.root().canonicalize().unwrap();
        assert_eq!(Path::new(json["folder"].as_str().unwrap()).canonicalize().unwrap(), folder);
        assert_eq!(json["script"], "scripts/scene.rhai");
        assert_eq!(json["watching"], serde_json::json!(["assets/tri.obj", "scripts/scene.rhai"]));
        watch.project.write("scripts/scene.rhai", &format!("{SCENE}\nlet x = ;\n"));
        watch.wait_for("the error", |t| t.contains("error: "));
        let json = watch.status();
        assert_eq!(json["state"], "error");
        assert_eq!(json["error"]["file"], "scripts/scene.rhai", "{json}");
    });
}
