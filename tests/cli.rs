//! The `footlight` binary as a user runs it: exit codes, messages, files written.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::TestProject;

fn footlight(args: &[&str], dir: &Path) -> Output {
    footlight_with(args, dir, &[])
}

/// Runs the binary with extra environment variables.
fn footlight_with(args: &[&str], dir: &Path, env: &[(&str, &str)]) -> Output {
    common::run_footlight(args, dir, env)
}

/// The Vulkan loader pointed at a driver that does not exist: no Vulkan adapter remains.
const NO_VULKAN: [(&str, &str); 2] =
    [("VK_DRIVER_FILES", "/nonexistent/icd.json"), ("VK_ICD_FILENAMES", "/nonexistent/icd.json")];

fn stderr(o: &Output) -> String {
    common::stderr_of(o)
}

fn backend() -> &'static str {
    common::test_backend().name()
}

#[test]
fn a_bad_command_line_exits_2() {
    let project = TestProject::new();
    let o = footlight(&["render", "--frames", "5..2"], project.root());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = footlight(&["render", "--shard", "3/3"], project.root());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = footlight(&["frobnicate"], project.root());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_script_error_exits_1_with_file_line_column_and_writes_nothing() {
    let project = TestProject::new();
    project.write("bad.rhai", "settings(#{ width: 32, height: 32 });\ncube(#{ sise: 1 });\n");
    let o = footlight(&["render", "bad.rhai", "--out", "frames"], project.root());
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("error: bad.rhai:2:1: cube: unknown option `sise` (did you mean `size`?)"),
        "{err}"
    );
    assert!(err.contains(" 2 | cube(#{ sise: 1 });"), "{err}");
    assert!(!project.path("frames").exists(), "nothing is written for a bad script");
}

#[test]
fn render_without_a_script_renders_the_built_in_demo_from_any_folder() {
    let test = "render_without_a_script_renders_the_built_in_demo_from_any_folder";
    common::on_each_gpu(test, |_| {
        // A folder with no scripts/ and no project marker: only the binary's own copy.
        let dir = tempfile::tempdir().unwrap();
        let o = footlight(&["render", "--frames", "0..2", "--backend", backend()], dir.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stderr(&o).contains("rendering footlight's built-in demo"), "{}", stderr(&o));
        for f in ["frame_0000.png", "frame_0001.png", "manifest.json"] {
            assert!(dir.path().join("out/demo").join(f).is_file(), "out/demo/{f}");
        }
        let frame = image::open(dir.path().join("out/demo/frame_0000.png")).unwrap();
        assert_eq!((frame.width(), frame.height()), (640, 360), "the demo's size");
        // Nothing else is left in the folder (the copy was temporary).
        let left: Vec<_> =
            std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["out"], "{left:?}");
    });
}

#[test]
fn demo_to_writes_the_demo_out_renders_it_and_never_overwrites() {
    let test = "demo_to_writes_the_demo_out_renders_it_and_never_overwrites";
    let dir = tempfile::tempdir().unwrap();
    let o = footlight(&["render", "--demo-to", "mine"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for file in ["scripts/demo.rhai", "assets/models/pine.obj", "assets/models/pine.mtl"] {
        let written = std::fs::read(dir.path().join("mine").join(file)).unwrap();
        assert!(written == std::fs::read(root.join(file)).unwrap(), "{file} as in the repository");
    }
    assert!(dir.path().join("mine/footlight.toml").is_file(), "the project marker");
    assert!(!dir.path().join("out").exists(), "--demo-to renders nothing");
    assert!(stderr(&o).contains("footlight render mine/scripts/demo.rhai"), "{}", stderr(&o));
    // An edited file is never overwritten, and nothing else is written then.
    std::fs::write(dir.path().join("mine/scripts/demo.rhai"), "// my scene\n").unwrap();
    let o = footlight(&["render", "--demo-to", "mine"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("exists and differs"), "{}", stderr(&o));
    let kept = std::fs::read_to_string(dir.path().join("mine/scripts/demo.rhai")).unwrap();
    assert_eq!(kept, "// my scene\n");
    // The written demo renders from where it is.
    std::fs::remove_dir_all(dir.path().join("mine")).unwrap();
    footlight(&["render", "--demo-to", "mine", "-q"], dir.path());
    common::on_each_gpu(test, |_| {
        let o = footlight(
            &["render", "mine/scripts/demo.rhai", "--frame", "3", "--backend", backend(), "-q"],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(dir.path().join("out/demo/frame_0003.png").is_file());
    });
}

#[test]
fn bench_runs_its_default_scenes_from_any_folder() {
    let test = "bench_runs_its_default_scenes_from_any_folder";
    common::on_each_gpu(test, |_| {
        let dir = tempfile::tempdir().unwrap();
        let o = footlight(
            &["bench", "--width", "32", "--height", "18", "--frames", "1", "--out", "b", "-q"],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let csv = std::fs::read_to_string(dir.path().join("b/bench.csv")).unwrap();
        for scene in ["bench_scene", "demo", "bench_many_lights"] {
            assert!(csv.contains(scene), "bench.csv has no {scene} rows:\n{csv}");
        }
        // The many-lights scene gets a point without its lights' per-tile lists, which
        // are exact: the same error as with them.
        let rows: Vec<Vec<&str>> = csv
            .lines()
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|r| r[0] == "bench_many_lights")
            .collect();
        let plain = |lists: &str| {
            rows.iter()
                .find(|r| {
                    r[1] == "1"
                        && r[2] == "1"
                        && r[3] == "1"
                        && r[4].is_empty()
                        && r[5] == "float"
                        && r[6].is_empty()
                        && r[14] == lists
                })
                .unwrap_or_else(|| panic!("no plain point with lists {lists}:\n{csv}"))
        };
        assert_eq!(plain("off")[10], plain("on")[10], "the same RMSE with and without the lists");
        assert_eq!(rows.iter().filter(|r| r[14] == "off").count(), 1, "{csv}");
        assert!(!csv.lines().any(|l| l.starts_with("demo,") && l.ends_with(",off")), "{csv}");
        let left: Vec<_> =
            std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["b"], "only the output folder is left: {left:?}");
    });
}

#[test]
fn a_frame_that_cannot_be_written_stops_the_render_with_its_error() {
    let test = "a_frame_that_cannot_be_written_stops_the_render_with_its_error";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write(
            "moving.rhai",
            "settings(#{ width: 32, height: 32, frames: 40 });\n\
             let s = sphere(#{});\n\
             s.key(\"position\", 0, vec3(-1, 0, 0));\n\
             s.key(\"position\", 1.6, vec3(1, 0, 0));\n\
             point_light(#{ position: vec3(1, 2, 3) });\n",
        );
        // A folder where frame 3 should go: that frame cannot be written. The frames behind
        // it must not pile up: the render stops with the error (it once waited forever).
        std::fs::create_dir_all(project.path("out/frame_0003.png/in_the_way")).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_footlight"))
            .args(["render", "moving.rhai", "--out", "out", "-q", "--backend", backend()])
            .current_dir(project.root())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let started = std::time::Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if started.elapsed() > std::time::Duration::from_secs(120) {
                child.kill().unwrap();
                panic!("the render did not stop after a frame failed to write");
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        assert_eq!(status.code(), Some(1), "{err}");
        assert!(err.contains("frame_0003.png"), "{err}");
        for f in 0..3 {
            assert!(project.path(&format!("out/frame_{f:04}.png")).is_file(), "frame {f} kept");
        }
        assert!(project.path("out/frame_0003.png/in_the_way").is_dir(), "nothing deleted");
    });
}

#[test]
fn watch_without_a_script_or_demo_says_what_to_do() {
    let project = TestProject::new();
    let o = footlight(&["watch"], project.root());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("footlight render --demo-to DIR"), "{}", stderr(&o));
}

#[test]
fn the_driver_is_given_a_runtime_folder_when_the_environment_has_none() {
    let test = "the_driver_is_given_a_runtime_folder_when_the_environment_has_none";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("s.rhai", "settings(#{ width: 16, height: 16 });\nsphere(#{});\n");
        let mut command = Command::new(env!("CARGO_BIN_EXE_footlight"));
        command
            .args(["render", "s.rhai", "-q", "--backend", backend()])
            .current_dir(project.root());
        command.env_remove("XDG_RUNTIME_DIR");
        // Its own temporary folder, to see that the runtime folder is removed at the end.
        let tmp = tempfile::tempdir().unwrap();
        command.env("TMPDIR", tmp.path());
        let o = command.output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(!stderr(&o).contains("XDG_RUNTIME_DIR"), "{}", stderr(&o));
        let left: Vec<_> =
            std::fs::read_dir(tmp.path()).unwrap().map(|e| e.unwrap().path()).collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    });
}

#[test]
fn render_writes_frames_and_a_manifest_and_keeps_earlier_frames_on_error() {
    common::on_each_gpu("cli render", |_| {
        let project = TestProject::new();
        let script = "settings(#{ width: 40, height: 30, fps: 4, frames: 4 });
                      let c = cube(#{});
                      c.key(\"rotation\", 0, vec3(0, 0, 0));
                      c.key(\"rotation\", 1, vec3(0, 90, 0));
                      directional_light(#{ direction: vec3(-1, -1, -1) });";
        project.write("spin.rhai", script);
        let o = footlight(&["render", "spin.rhai", "--backend", backend()], project.root());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = project.path("out/spin");
        for i in 0..4 {
            assert!(out.join(format!("frame_{i:04}.png")).is_file());
        }
        let manifest: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap())
                .unwrap();
        assert_eq!(manifest["frames"].as_array().unwrap().len(), 4);
        assert_eq!(manifest["frames"][2]["time"], 0.5);
        assert_eq!(manifest["settings"]["width"], 40);
        assert!(manifest["adapter"]["name"].as_str().is_some_and(|n| !n.is_empty()));
        // No temporary files are left behind.
        for entry in std::fs::read_dir(&out).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".tmp"), "{name}");
        }
        // Breaking the script fails the next render and leaves the frames alone.
        let before = std::fs::read(out.join("frame_0001.png")).unwrap();
        project.write("spin.rhai", &script.replace("vec3(0, 90, 0)", "vec3(0, 1.0 / 0.0, 0)"));
        let o = footlight(&["render", "spin.rhai", "--backend", backend()], project.root());
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("spin.rhai:4:"), "{}", stderr(&o));
        assert_eq!(std::fs::read(out.join("frame_0001.png")).unwrap(), before);
    });
}

#[test]
fn frames_frame_and_shard_choose_what_is_rendered() {
    common::on_each_gpu("cli frames", |_| {
        let project = TestProject::new();
        project.write(
            "s.rhai",
            "settings(#{ width: 16, height: 16, fps: 1, frames: 10 });
             let c = cube(#{}); c.key(\"position\", 9, vec3(1, 0, 0));
             point_light(#{ position: vec3(0, 2, 2) });",
        );
        let names = |dir: &str| {
            let mut n: Vec<String> = std::fs::read_dir(project.path(dir))
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".png"))
                .collect();
            n.sort();
            n
        };
        let b = backend();
        let run = |args: &[&str]| {
            let o = footlight(args, project.root());
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        };
        run(&["render", "s.rhai", "--frames", "3..5", "--out", "a", "--backend", b]);
        assert_eq!(names("a"), ["frame_0003.png", "frame_0004.png"]);
        run(&["render", "s.rhai", "--frame", "7", "--out", "b", "--backend", b]);
        assert_eq!(names("b"), ["frame_0007.png"]);
        run(&["render", "s.rhai", "--shard", "1/3", "--out", "c", "--backend", b]);
        assert_eq!(names("c"), ["frame_0001.png", "frame_0004.png", "frame_0007.png"]);
        // Shards writing into one folder keep each other's records: a manifest each.
        run(&["render", "s.rhai", "--shard", "0/2", "--out", "farm", "--backend", b]);
        run(&["render", "s.rhai", "--shard", "1/2", "--out", "farm", "--backend", b]);
        assert_eq!(names("farm").len(), 10);
        assert!(!project.path("farm/manifest.json").exists());
        for (i, frames) in [(0, [0, 2, 4, 6, 8]), (1, [1, 3, 5, 7, 9])] {
            let path = project.path(&format!("farm/manifest.shard-{i}-of-2.json"));
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
            let manifest: serde_json::Value = serde_json::from_str(&text).unwrap();
            let listed: Vec<u64> = manifest["frames"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f["index"].as_u64().unwrap())
                .collect();
            assert_eq!(listed, frames, "{text}");
            assert_eq!(manifest["shard"], serde_json::json!({ "index": i, "count": 2 }));
        }
        // A render farm's frame list, inclusive, with a step, in any order.
        run(&["render", "s.rhai", "--frames", "8,1-5:2", "--out", "d", "--backend", b]);
        assert_eq!(
            names("d"),
            ["frame_0001.png", "frame_0003.png", "frame_0005.png", "frame_0008.png"]
        );
        // A Slurm array task (--array=2-8:2, this the third of four) and a Kubernetes index.
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "6"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        let o = footlight_with(
            &["render", "s.rhai", "--shard", "auto", "--out", "e", "--backend", b],
            project.root(),
            &slurm,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(names("e"), ["frame_0002.png", "frame_0006.png"]);
        let k8s = [("JOB_COMPLETION_INDEX", "1")];
        let o = footlight_with(
            &["render", "s.rhai", "--shard", "auto/3", "--out", "f", "--backend", b],
            project.root(),
            &k8s,
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(names("f"), names("c"));
        // A shard's frames are the same bytes as the whole render's.
        run(&["render", "s.rhai", "--out", "all", "--backend", b]);
        for dir in ["c", "d", "e"] {
            for name in names(dir) {
                let shard = std::fs::read(project.path(dir).join(&name)).unwrap();
                let whole = std::fs::read(project.path("all").join(&name)).unwrap();
                assert_eq!(shard, whole, "{dir}/{name}");
            }
        }
    });
}

#[test]
fn a_frame_list_past_the_scene_or_a_shard_auto_outside_an_array_job_is_refused() {
    let project = TestProject::new();
    project.write(
        "s.rhai",
        "settings(#{ frames: 10 }); let c = cube(#{}); c.key(\"position\", 1, vec3(1, 0, 0));",
    );
    let o = footlight(
        &["render", "s.rhai", "--frames", "5-12", "--backend", backend()],
        project.root(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("frame 10 is past the scene's last frame: it has 10 frame(s), 0-9"),
        "{}",
        stderr(&o)
    );
    assert!(!project.path("out").exists(), "nothing written");
    // Outside an array job (whatever this test runs in): exit 2, naming the variables.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"))
        .args(["render", "s.rhai", "--shard", "auto"])
        .current_dir(project.root())
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .output()
        .expect("footlight runs");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("SLURM_ARRAY_TASK_ID") && stderr(&o).contains("JOB_COMPLETION_INDEX"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_static_scene_asked_for_many_frames_renders_once_and_copies() {
    common::on_each_gpu("cli static", |_| {
        let project = TestProject::new();
        project.write("still.rhai", "settings(#{ width: 16, height: 16 }); sphere(#{}); point_light(#{ position: vec3(1, 2, 3) });");
        let o = footlight(
            &["render", "still.rhai", "--frames", "0..3", "--backend", backend()],
            project.root(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = std::fs::read_to_string(project.path("out/still/manifest.json")).unwrap();
        let manifest: serde_json::Value = serde_json::from_str(&text).unwrap();
        let frames = manifest["frames"].as_array().unwrap();
        assert_eq!(frames.len(), 3);
        assert!(frames[0].get("copy_of").is_none());
        assert_eq!(frames[1]["copy_of"], 0);
        assert_eq!(frames[2]["copy_of"], 0);
        let a = std::fs::read(project.path("out/still/frame_0000.png")).unwrap();
        assert_eq!(a, std::fs::read(project.path("out/still/frame_0002.png")).unwrap());
        // Without --frames a static scene is one frame.
        let o = footlight(
            &["render", "still.rhai", "--out", "one", "--backend", backend()],
            project.root(),
        );
        assert_eq!(o.status.code(), Some(0));
        assert!(!project.path("one/frame_0001.png").exists());
    });
}

#[test]
fn an_image_larger_than_the_device_allows_is_an_error_not_a_panic() {
    common::on_each_gpu("cli too large", |_| {
        let project = TestProject::new();
        project.write("big.rhai", "settings(#{ width: 16384, height: 16384 }); cube(#{});");
        let o = footlight(&["render", "big.rhai", "--backend", backend()], project.root());
        let err = stderr(&o);
        // Either the texture or its readback buffer is beyond the software rasterizers' limits.
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("big.rhai:1:1: settings:") && err.contains("allows"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    });
}

#[test]
fn info_lists_adapters_and_the_choice() {
    common::on_each_gpu("cli info", |_| {
        let project = TestProject::new();
        let o = footlight(&["info", "--backend", backend()], project.root());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("Vulkan:") && text.contains("GL:") && text.contains("would use"),
            "{text}"
        );
    });
}

#[test]
fn an_api_of_another_platform_is_refused_by_name_and_info_lists_the_other_builds() {
    // This suite runs on Linux: Metal and DX12 are the macOS and Windows builds' APIs.
    let project = TestProject::new();
    project.write("s.rhai", "cube(#{});");
    for (name, api, platform) in [("metal", "Metal", "macOS"), ("dx12", "DX12", "Windows")] {
        let o = footlight(&["render", "s.rhai", "--backend", name], project.root());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(3), "{err}");
        assert!(err.contains(&format!("has no {api}")) && err.contains(platform), "{err}");
        assert!(!project.path("out").exists(), "nothing rendered on another API");
    }
    let o = footlight(&["info", "--backend", "cpu"], project.root());
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(text.contains("(Linux build)"), "{text}");
    assert!(text.contains("the Windows build has DX12, Vulkan, GL"), "{text}");
    assert!(text.contains("the macOS build has Metal"), "{text}");
}

#[test]
fn a_missing_adapter_lists_what_was_found_and_how_to_get_one() {
    let project = TestProject::new();
    project.write("s.rhai", "cube(#{});");
    let o =
        footlight_with(&["render", "s.rhai", "--backend", "vulkan"], project.root(), &NO_VULKAN);
    let err = stderr(&o);
    // The machine's failure, not the job's: a scheduler may retry it elsewhere.
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("no GPU adapter found for --backend vulkan"), "{err}");
    assert!(err.contains("Adapters found on any backend:"), "{err}");
    assert!(err.contains("apt-get install mesa-vulkan-drivers"), "{err}");
    assert!(!project.path("out").exists());
}

#[test]
fn backend_cpu_renders_without_any_gpu_and_matches_the_gpu() {
    let project = TestProject::new();
    project.write(
        "s.rhai",
        "settings(#{ width: 48, height: 32 });
         camera(#{ position: vec3(0, 2, 4), target: vec3(0, 0, 0) });
         plane(#{ size: 4 }); sphere(#{ radius: 0.6, position: vec3(0, 0.6, 0) });
         point_light(#{ position: vec3(1, 2, 1), attenuation: vec3(1, 0.1, 0.05) });",
    );
    // No Vulkan driver: the CPU backend must not care.
    let args = ["render", "s.rhai", "--backend", "cpu", "--out", "cpu", "--format", "exr"];
    let o = footlight_with(&args, project.root(), &NO_VULKAN);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(project.path("cpu/manifest.json")).unwrap();
    assert!(text.contains("\"backend\": \"cpu\""), "{text}");
    assert!(project.path("cpu/frame_0000.exr").is_file());
    common::on_each_gpu("cli cpu vs gpu", |_| {
        let o = footlight(
            &["render", "s.rhai", "--backend", backend(), "--out", "gpu", "--format", "exr"],
            project.root(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        // compare: the same picture within the default tolerances (exit 0), with a diff image.
        let o = footlight(
            &[
                "compare",
                "gpu/frame_0000.exr",
                "cpu/frame_0000.exr",
                "--diff",
                "d.png",
                "--max-code-share",
                "0.05",
            ],
            project.root(),
        );
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(out.contains("interior 1536 px"), "{out}");
        assert!(project.path("d.png").is_file());
        // Every pixel counts as interior in compare, silhouettes too, so allow their share.
        assert_eq!(o.status.code(), Some(0), "{out}{}", stderr(&o));
    });
}

#[test]
fn compare_fails_on_different_images_and_on_different_sizes() {
    let project = TestProject::new();
    let write = |name: &str, w: u32, value: u8| {
        let img = image::RgbImage::from_pixel(w, 4, image::Rgb([value, value, value]));
        img.save(project.path(name)).unwrap();
    };
    write("a.png", 4, 100);
    write("b.png", 4, 110);
    write("c.png", 5, 100);
    let o = footlight(&["compare", "a.png", "b.png"], project.root());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("beyond the tolerances"), "{}", stderr(&o));
    assert!(project.path("a.diff.png").is_file(), "default difference picture next to A");
    let o = footlight(&["compare", "a.png", "a.png"], project.root());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("max error 0.00e0"));
    let o = footlight(&["compare", "a.png", "c.png"], project.root());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("only images of one size"), "{}", stderr(&o));
}

#[test]
fn verify_prints_figures_per_frame_and_in_total() {
    common::on_each_gpu("cli verify", |_| {
        let project = TestProject::new();
        project.write(
            "v.rhai",
            "settings(#{ width: 64, height: 36, fps: 2, frames: 2 });
             camera(#{ position: vec3(0, 2, 4), target: vec3(0, 0, 0) });
             plane(#{ size: 4 }); let s = sphere(#{ radius: 0.6, position: vec3(0, 0.6, 0) });
             s.key(\"position\", 0, vec3(-0.5, 0.6, 0)); s.key(\"position\", 0.5, vec3(0.5, 0.6, 0));
             spot_light(#{ position: vec3(0, 3, 0), inner: 20, outer: 30 });",
        );
        let o =
            footlight(&["render", "v.rhai", "--verify", "--backend", backend()], project.root());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{err}");
        assert!(
            err.contains("verify frame 0: interior") && err.contains("verify frame 1: interior"),
            "{err}"
        );
        assert!(err.contains("verify, all 2 frame(s): interior"), "{err}");
        assert!(err.contains("NaN/Inf 0"), "{err}");
        // An impossible tolerance fails the job with exit 1, naming what was exceeded.
        let o = footlight(
            &["render", "v.rhai", "--verify", "--max-error", "0", "--backend", backend()],
            project.root(),
        );
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("verification failed: max error"), "{}", stderr(&o));
    });
}

#[test]
fn auto_falls_back_to_the_cpu_reference_with_one_warning_line() {
    let project = TestProject::new();
    project.write("s.rhai", "settings(#{ width: 16, height: 16 }); sphere(#{}); point_light(#{ position: vec3(0, 2, 2) });");
    // WGPU_BACKEND narrows auto to Vulkan, which then finds no driver.
    let env = [("WGPU_BACKEND", "vulkan"), NO_VULKAN[0], NO_VULKAN[1]];
    let o = footlight_with(&["render", "s.rhai"], project.root(), &env);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("rendering with the CPU reference renderer"), "{err}");
    assert!(project.path("out/s/frame_0000.png").is_file());
}

#[test]
fn a_frame_too_large_for_the_cpu_reference_is_an_error_not_an_abort() {
    let project = TestProject::new();
    project.write("big.rhai", "settings(#{ width: 16384, height: 16384 }); cube(#{});");
    let o = footlight(&["render", "big.rhai", "--backend", "cpu"], project.root());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("big.rhai:1:1: settings: 16384x16384 with 1 sample(s) a pixel is too large for the CPU reference"), "{err}");
}

#[test]
fn check_without_a_scenes_folder_says_what_to_do() {
    let project = TestProject::new();
    let o = footlight(&["check"], project.root());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("pass --scenes DIR"), "{}", stderr(&o));
}

#[test]
fn bench_writes_a_csv_and_a_plot_and_more_quality_costs_time_and_buys_accuracy() {
    let test = "bench_writes_a_csv_and_a_plot_and_more_quality_costs_time_and_buys_accuracy";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write(
            "ball.rhai",
            "settings(#{ width: 64, height: 36 });\n\
             camera(#{ position: vec3(0, 0, 3), target: vec3(0, 0, 0) });\n\
             sphere(#{ radius: 0.8, segments: 16, rings: 8 });\n\
             point_light(#{ position: vec3(1, 2, 3) });\n",
        );
        project.write(
            "shadow.rhai",
            "camera(#{ position: vec3(0, 3, 5), target: vec3(0, 0.5, 0) });\n\
             plane(#{ size: 6 });\n\
             sphere(#{ radius: 0.6, position: vec3(0, 1, 0) });\n\
             directional_light(#{ direction: vec3(-1, -2, -0.5), cast_shadows: true });\n",
        );
        let o = footlight(
            &[
                "bench",
                "--scenes",
                "ball.rhai",
                "shadow.rhai",
                "--width",
                "96",
                "--height",
                "54",
                "--frames",
                "1",
                "--out",
                "b",
                "--backend",
                backend(),
            ],
            project.root(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let csv = std::fs::read_to_string(project.path("b/bench.csv")).unwrap();
        let all: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
        let rows: Vec<Vec<&str>> = all.iter().filter(|r| r[0] == "ball").cloned().collect();
        // 2 supersamplings x 2 MSAA x 5 tessellations (0.25x-2x and exact) x 2 targets, and
        // two light-culling cutoffs.
        assert_eq!(rows.len(), 42, "{csv}");
        // The scene with a shadow-casting light gets the shadow axis too: 4 resolutions x 2
        // filters, whose disagreement with the traced shadows falls as the maps get finer.
        let shadow: Vec<&Vec<&str>> = all.iter().filter(|r| r[0] == "shadow").collect();
        assert_eq!(shadow.len(), 42 + 8, "{csv}");
        let disagree = |resolution: &str, filter: &str| -> f64 {
            let row = shadow.iter().find(|r| r[6] == resolution && r[7] == filter).unwrap();
            row[12].parse().unwrap()
        };
        assert!(disagree("256", "pcf") > disagree("2048", "pcf"), "{csv}");
        assert!(disagree("256", "hard") >= disagree("2048", "hard"), "{csv}");
        assert!(rows.iter().any(|r| r[13] == "true"), "a Pareto front: {csv}");
        let find = |ss: &str, msaa: &str, tess: &str, target: &str| {
            let row = |r: &&Vec<&str>| {
                r[1] == ss && r[2] == msaa && r[3] == tess && r[4].is_empty() && r[5] == target
            };
            rows.iter().find(row).unwrap().clone()
        };
        let (low, high) = (find("1", "1", "0.25", "float"), find("2", "4", "2", "float"));
        let rmse = |r: &Vec<&str>| r[10].parse::<f64>().unwrap();
        assert!(rmse(&high) < rmse(&low), "more quality, less error: {csv}");
        assert!(low[8].parse::<u64>().unwrap() < high[8].parse::<u64>().unwrap(), "{csv}");
        // Without supersampling or MSAA the 8-bit target holds the file's own codes: the same
        // error as the float target, within the GPU's own rounding of the sRGB encoding.
        let (float, eight) = (find("1", "1", "1", "float"), find("1", "1", "1", "8bit"));
        assert!((rmse(&float) - rmse(&eight)).abs() < 0.1, "{csv}");
        // The exact point: the sphere as its proxy box (12 triangles), and against the exact
        // reference more accurate than the coarsest mesh at the same anti-aliasing.
        let exact = find("2", "4", "exact", "float");
        assert_eq!(exact[8], "12", "{csv}");
        assert!(rmse(&exact) < rmse(&find("2", "4", "0.25", "float")), "{csv}");
        let png = image::open(project.path("b/bench.png")).expect("the plot is a PNG");
        assert_eq!((png.width(), png.height()), (1500, 800));
    });
}

#[test]
fn gallery_writes_a_page_a_picture_per_script_and_a_contact_sheet_per_animation() {
    let test = "gallery_writes_a_page_a_picture_per_script_and_a_contact_sheet_per_animation";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write(
            "examples/still.rhai",
            "// A still ball.\n// Second line.\nsettings(#{ width: 640, height: 360 });\n\
             sphere(#{});\npoint_light(#{ position: vec3(1, 2, 3) });\n",
        );
        project.write(
            "examples/moving.rhai",
            "// A ball that moves.\nsettings(#{ fps: 10, frames: 20 });\nlet b = sphere(#{});\n\
             b.key(\"position\", 0, vec3(-1, 0, 0)); b.key(\"position\", 1.9, vec3(1, 0, 0));\n\
             point_light(#{ position: vec3(1, 2, 3) });\n",
        );
        let gallery = |extra: &[&str]| {
            let mut args = vec!["gallery", "--scripts", "examples", "--page", "site/gallery.md"];
            args.extend_from_slice(&["--width", "64", "--height", "36", "--backend", backend()]);
            args.extend_from_slice(extra);
            footlight(&args, project.root())
        };
        let o = gallery(&[]);
        assert!(o.status.success(), "{}", stderr(&o));
        let page = std::fs::read_to_string(project.path("site/gallery.md")).unwrap();
        assert!(page.contains("## moving") && page.contains("## still"), "{page}");
        assert!(page.contains("A still ball. Second line."), "the script's comment: {page}");
        assert!(page.contains("![still](gallery/still.png)"), "{page}");
        assert!(page.contains("A still scene: one frame."), "{page}");
        // 20 frames, every 3rd: 0, 3, ..., 18, seven frames; the middle one shown large.
        assert!(page.contains("frames 0, 3, 6, 9, 12, 15, 18"), "{page}");
        assert!(page.contains("Frame 9 of 20"), "{page}");
        let picture = image::open(project.path("site/gallery/still.png")).unwrap();
        assert_eq!((picture.width(), picture.height()), (64, 36), "the gallery's size wins");
        // Seven half-size tiles, four to a row: two rows.
        let sheet = image::open(project.path("site/gallery/moving_sheet.png")).unwrap();
        assert_eq!((sheet.width(), sheet.height()), (4 * 32, 2 * 18));
        assert!(!project.path("site/gallery/still_sheet.png").exists());
        assert!(!project.path("site/gallery/moving.gif").exists(), "no animations unless asked");
        // With --animations gif: every frame of the animated example, playing on the page.
        let o = gallery(&["--animations", "gif"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let page = std::fs::read_to_string(project.path("site/gallery.md")).unwrap();
        assert!(page.contains("![moving, animated](gallery/moving.gif)"), "{page}");
        assert!(!project.path("site/gallery/still.gif").exists(), "a still has no animation");
        let file = std::fs::File::open(project.path("site/gallery/moving.gif")).unwrap();
        let mut decoder = gif::DecodeOptions::new().read_info(file).unwrap();
        let mut frames = 0;
        while decoder.read_next_frame().unwrap().is_some() {
            frames += 1;
        }
        assert_eq!((decoder.width(), decoder.height(), frames), (64, 36, 20), "all 20 frames");
    });
}

#[test]
fn the_committed_gallery_shows_every_example_script() {
    // docs/gallery.md is generated (`footlight gallery`); this keeps it from going stale
    // when a script is added or removed.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(root.join("docs/gallery.md")).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(root.join("scripts"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let sections: Vec<String> =
        page.lines().filter_map(|l| l.strip_prefix("## ")).map(String::from).collect();
    assert_eq!(sections, names, "run `footlight gallery` to bring docs/gallery.md up to date");
    for name in &names {
        assert!(root.join(format!("docs/gallery/{name}.png")).is_file(), "{name}.png");
    }
}
