//! `footlight check` as a CI job uses it: goldens, thresholds, reports, blessing, sharding.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::TestProject;

fn footlight(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_footlight")).args(args).current_dir(dir).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const SCENE: &str = "settings(#{ width: 32, height: 24, fps: 2, frames: 2 });
camera(#{ position: vec3(0, 2, 4), target: vec3(0, 0.4, 0) });
plane(#{ size: 6 });
let s = sphere(#{ radius: 0.5, position: vec3(0, 0.5, 0) });
s.key(\"position\", 0, vec3(-0.5, 0.5, 0)); s.key(\"position\", 0.5, vec3(0.5, 0.5, 0));
point_light(#{ position: vec3(1, 2, 1), attenuation: vec3(1, 0.1, 0.05) });
";

/// A project with two scenes (the second static) and no goldens yet.
fn project() -> TestProject {
    let p = TestProject::new();
    p.write("tests/scenes/moving.rhai", SCENE);
    p.write(
        "tests/scenes/still.rhai",
        "settings(#{ width: 16, height: 16 }); cube(#{}); directional_light(#{ direction: vec3(-1, -1, -1) });",
    );
    p
}

fn check(p: &TestProject, extra: &[&str]) -> Output {
    let backend = common::test_backend().name();
    let mut args = vec!["check", "--backend", backend];
    args.extend_from_slice(extra);
    footlight(&args, p.root())
}

#[test]
fn missing_goldens_fail_and_say_how_to_bless_then_update_makes_it_pass() {
    common::on_each_gpu("check bless", |_| {
        let p = project();
        let o = check(&p, &[]);
        assert_eq!(o.status.code(), Some(1));
        assert!(
            stderr(&o).contains("no golden image at tests/golden/moving/frame_0000.png"),
            "{}",
            stderr(&o)
        );
        assert!(stderr(&o).contains("footlight check --update"), "{}", stderr(&o));

        let o = check(&p, &["--update"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains("wrote moving/frame_0000.png")
                && err.contains("wrote still/frame_0000.png"),
            "{err}"
        );
        assert!(p.path("tests/golden/moving/frame_0001.png").is_file());

        // Unchanged output passes; a second --update writes nothing.
        let o = check(&p, &[]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stderr(&o).contains("all 3 frame(s) match their goldens"), "{}", stderr(&o));
        let o = check(&p, &["--update"]);
        assert!(!stderr(&o).contains("wrote"), "{}", stderr(&o));
    });
}

/// Blesses plain goldens, the backend's frames as they are: the tests that edit a golden's
/// pixels need those (a reference golden's bounds, not its pixels, decide).
fn bless(p: &TestProject) {
    let o = check(p, &["--update", "--bless-with", "backend"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn reference_goldens_carry_bounds_that_decide_and_blessing_on_the_backend_drops_them() {
    common::on_each_gpu("reference goldens", |_| {
        let p = project();
        let o = check(&p, &["--update"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let golden = "tests/golden/moving/frame_0001";
        for end in ["png", "low.png", "high.png"] {
            assert!(p.path(&format!("{golden}.{end}")).is_file(), "{golden}.{end}");
        }
        // The CPU reference's frame is the golden: the same bytes as a render on it.
        let o = footlight(
            &["render", "tests/scenes/moving.rhai", "--backend", "cpu", "--out", "cpu"],
            p.root(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let pixels = |path: &str| image::open(p.path(path)).unwrap().to_rgb8();
        assert_eq!(pixels("cpu/frame_0001.png"), pixels(&format!("{golden}.png")));
        let o = check(&p, &[]);
        assert_eq!(o.status.code(), Some(0), "the GPU's frames keep the bounds: {}", stderr(&o));
        // A bound pulled below the frame's pixel fails it, naming the bounds.
        let rendered = {
            let o = footlight(
                &[
                    "render",
                    "tests/scenes/moving.rhai",
                    "--backend",
                    common::test_backend().name(),
                    "--out",
                    "gpu",
                ],
                p.root(),
            );
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            image::open(p.path("gpu/frame_0001.png")).unwrap().to_rgb8()
        };
        let high = p.path(&format!("{golden}.high.png"));
        let mut img = image::open(&high).unwrap().to_rgb8();
        let red = rendered.get_pixel(10, 10).0[0];
        assert!(red >= 3, "a lit pixel to pull the bound under");
        img.get_pixel_mut(10, 10).0[0] = red - 3;
        img.save(&high).unwrap();
        let o = check(&p, &[]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("FAIL  moving/frame_0001.png: 1 of 768 px beyond the tolerance (allowed 0); worst at (10, 10)"), "{err}");
        assert!(err.contains("(its bounds ["), "{err}");
        // Half a reference golden is an error, not a plain golden.
        std::fs::remove_file(p.path(&format!("{golden}.low.png"))).unwrap();
        let err = stderr(&check(&p, &[]));
        assert!(
            err.contains("a reference golden needs both") && err.contains("bless it again"),
            "{err}"
        );
        // With a shader of one's own, the reference cannot render the frames: they are blessed
        // on the backend, as plain goldens, and the run says so.
        let own = format!("{}\n// my edit\n", footlight::render::ShaderSource::builtin().text);
        p.write("mine.wgsl", &own);
        let o = check(&p, &["--update", "--shader", "mine.wgsl"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(
                "not the CPU reference: mine.wgsl: the CPU reference renders the built-in shading"
            ),
            "{}",
            stderr(&o)
        );
        assert!(!p.path(&format!("{golden}.high.png")).exists(), "a plain golden");
        // Blessed on the backend, the golden is plain again: no bounds left beside it.
        check(&p, &["--update"]);
        bless(&p);
        assert!(!p.path(&format!("{golden}.high.png")).exists());
        assert_eq!(check(&p, &[]).status.code(), Some(0));
    });
}

/// Changes one pixel of a golden by `delta` code values in its red channel.
fn nudge_golden(p: &TestProject, name: &str, delta: i16) {
    let path = p.path(name);
    let mut img = image::open(&path).unwrap().to_rgb8();
    let px = img.get_pixel_mut(10, 10);
    px.0[0] = (px.0[0] as i16 + delta).clamp(0, 255) as u8;
    img.save(&path).unwrap();
}

#[test]
fn a_one_code_change_passes_under_the_default_threshold_and_a_bigger_one_fails() {
    common::on_each_gpu("check thresholds", |_| {
        let p = project();
        bless(&p);
        nudge_golden(&p, "tests/golden/moving/frame_0001.png", 1);
        assert_eq!(check(&p, &[]).status.code(), Some(0));
        nudge_golden(&p, "tests/golden/moving/frame_0001.png", 5);
        let o = check(&p, &[]);
        assert_eq!(o.status.code(), Some(1));
        let err = stderr(&o);
        assert!(err.contains("FAIL  moving/frame_0001.png: 1 of 768 px beyond the tolerance (allowed 0); worst at (10, 10)"), "{err}");
        // Thresholds on the command line and in the scene's header let it through.
        assert_eq!(check(&p, &["--max-pixels", "1"]).status.code(), Some(0));
        assert_eq!(check(&p, &["--tolerance", "8"]).status.code(), Some(0));
        p.write("tests/scenes/moving.rhai", &format!("// check: max_pixels=0.5%\n{SCENE}"));
        assert_eq!(check(&p, &[]).status.code(), Some(0), "768 * 0.5% = 3 pixels allowed");
    });
}

#[test]
fn a_changed_shader_constant_fails_and_writes_a_report_and_junit() {
    common::on_each_gpu("check shader change", |_| {
        let p = project();
        bless(&p);
        let shader = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/phong.wgsl"),
        )
        .unwrap()
        .replace("let r = 2.0 * n_dot_l * s.normal - l;", "let r = 2.2 * n_dot_l * s.normal - l;");
        p.write("changed.wgsl", &shader);
        let o =
            check(&p, &["--shader", "changed.wgsl", "--report", "report", "--junit", "junit.xml"]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("FAIL  moving/frame_0000.png"), "{}", stderr(&o));
        for f in [
            "moving_frame_0000.actual.png",
            "moving_frame_0000.golden.png",
            "moving_frame_0000.diff.png",
        ] {
            assert!(p.path("report").join(f).is_file(), "{f}");
        }
        let html = std::fs::read_to_string(p.path("report/index.html")).unwrap();
        assert!(
            html.contains("moving_frame_0000.diff.png") && html.contains("failing frame"),
            "{html}"
        );
        let junit = std::fs::read_to_string(p.path("junit.xml")).unwrap();
        assert!(
            junit.contains("<testcase classname=\"moving\" name=\"frame_0000.png\">"),
            "{junit}"
        );
        assert!(junit.contains("<failure message=\"FAIL  moving/frame_0000.png"), "{junit}");
        assert!(junit.contains("tests=\"3\""), "{junit}");
    });
}

#[test]
fn shards_split_the_frames_and_cover_them_all_once() {
    common::on_each_gpu("check shards", |_| {
        let p = project();
        bless(&p);
        let mut seen = 0;
        for i in 0..3 {
            let shard = format!("{i}/3");
            let o = check(&p, &["--shard", &shard, "--junit", "j.xml"]);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            let junit = std::fs::read_to_string(p.path("j.xml")).unwrap();
            seen += junit.matches("<testcase").count();
        }
        assert_eq!(seen, 3);
    });
}

#[test]
fn frames_render_byte_identical_whole_and_in_three_shards() {
    common::on_each_gpu("shard bytes", |_| {
        let p = project();
        let backend = common::test_backend().name();
        let s = "tests/scenes/moving.rhai";
        let o = footlight(
            &["render", s, "--frames", "0..6", "--out", "whole", "--backend", backend],
            p.root(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        for i in 0..3 {
            let shard = format!("{i}/3");
            let o = footlight(
                &[
                    "render",
                    s,
                    "--frames",
                    "0..6",
                    "--shard",
                    &shard,
                    "--out",
                    "parts",
                    "--backend",
                    backend,
                ],
                p.root(),
            );
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        }
        for f in 0..6 {
            let name = format!("frame_{f:04}.png");
            let whole = std::fs::read(p.path("whole").join(&name)).unwrap();
            let part = std::fs::read(p.path("parts").join(&name)).unwrap();
            assert_eq!(whole, part, "{name}");
        }
    });
}

#[test]
fn the_html_report_opens_in_a_browser_and_shows_three_images_per_failing_frame() {
    common::on_each_gpu("report in chromium", |_| {
        let Some(browser) = common::chromium("report in chromium") else { return };
        let p = project();
        bless(&p);
        for golden in ["tests/golden/moving/frame_0000.png", "tests/golden/still/frame_0000.png"] {
            // Invert one pixel: a difference of at least one code value, whatever it was.
            let path = p.path(golden);
            let mut img = image::open(&path).unwrap().to_rgb8();
            let px = img.get_pixel_mut(3, 3);
            px.0 = px.0.map(|c| 255 - c);
            img.save(&path).unwrap();
        }
        let o = check(&p, &["--report", "report"]);
        assert_eq!(o.status.code(), Some(1));
        let page = format!("file://{}", p.path("report/index.html").display());
        let profile = tempfile::tempdir().unwrap();
        let out = common::headless_chromium(browser, profile.path())
            .args(["--allow-file-access-from-files", "--virtual-time-budget=5000"])
            .arg("--dump-dom")
            .arg(&page)
            .output()
            .unwrap();
        let dom = String::from_utf8_lossy(&out.stdout);
        // Two failing frames, three pictures each, all decoded by the browser.
        assert!(
            dom.contains("data-images-loaded=\"6\""),
            "{dom}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(dom.matches("<section class=\"frame\">").count(), 2);
    });
}

#[test]
fn a_scene_that_does_not_load_is_reported_the_others_are_checked_and_the_exit_says_so() {
    common::on_each_gpu("check broken scene", |_| {
        let p = project();
        bless(&p);
        p.write("tests/scenes/broken.rhai", "cube(#{ sise: 1 });");
        let o = check(&p, &["--update", "--bless-with", "backend"]);
        let err = stderr(&o);
        // 4: the setup is broken, which is not a regression (1).
        assert_eq!(o.status.code(), Some(4), "{err}");
        assert!(
            err.contains("ERROR broken: not checked: ") && err.contains("unknown option `sise`"),
            "{err}"
        );
        assert!(err.contains("same  moving/frame_0001.png"), "the other scenes are checked: {err}");
        assert!(!p.path("tests/golden/broken").exists(), "nothing of the broken scene is blessed");
        assert!(
            err.contains(
                "check: 3 passed, 1 failed (0 differ, 0 without a golden, 1 scene(s) not checked)"
            ),
            "{err}"
        );
    });
}

#[test]
fn missing_goldens_give_the_bless_command_with_the_folders_used_and_blessing_says_new() {
    common::on_each_gpu("check missing", |_| {
        let p = TestProject::new();
        p.write("my-scenes/moving.rhai", SCENE);
        let folders = ["--scenes", "my-scenes", "--golden", "my-goldens"];
        let o = check(&p, &folders);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        let bless = "footlight check --scenes my-scenes --golden my-goldens --update";
        assert!(err.contains(&format!("MISSING moving/frame_0000.png: no golden image at my-goldens/moving/frame_0000.png; bless the current output with `{bless}`")), "{err}");
        assert!(err.contains("2 frame(s) have no golden yet"), "not 'differ': {err}");
        // The command as printed blesses them, and says they are new.
        let mut args: Vec<&str> = bless.split(' ').skip(2).collect();
        args.extend(["--backend", common::test_backend().name()]);
        let o = footlight(&[&["check"], &args[..]].concat(), p.root());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stderr(&o).contains("wrote moving/frame_0000.png (new)"), "{}", stderr(&o));
    });
}

#[test]
fn the_report_and_junit_go_into_new_folders_and_every_output_and_the_summary_is_written() {
    common::on_each_gpu("check outputs", |_| {
        let p = project();
        let o = check(
            &p,
            &["--report", "report", "--junit", "report/deep/junit.xml", "--annotate", "github"],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(!err.contains("No such file or directory"), "{err}");
        assert!(p.path("report/index.html").is_file() && p.path("report/deep/junit.xml").is_file());
        assert!(err.contains("check: 0 passed, 3 failed"), "{err}");
        // One GitHub annotation a failing frame, on stdout, its properties escaped.
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("::error ")).collect();
        assert_eq!(lines.len(), 3, "{out}");
        assert!(
            lines[0].starts_with("::error file=tests/scenes/moving.rhai,title=footlight check%3A moving/frame_0000.png::MISSING "),
            "{out}"
        );
    });
}

#[test]
fn the_report_shows_an_animated_scenes_failing_frames_as_a_flip_book_to_step_through() {
    let test = "report flip-book in chromium";
    common::on_each_gpu(test, |_| {
        let Some(path) = common::chromium(test) else { return };
        let p = project();
        bless(&p);
        for k in 0..2 {
            let golden = p.path(&format!("tests/golden/moving/frame_{k:04}.png"));
            let mut img = image::open(&golden).unwrap().to_rgb8();
            let px = img.get_pixel_mut(3, 3);
            px.0 = px.0.map(|c| 255 - c);
            img.save(&golden).unwrap();
        }
        assert_eq!(check(&p, &["--report", "report"]).status.code(), Some(1));
        let mut browser = common::browser::Browser::start(path);
        let page = format!("file://{}", p.path("report/index.html").display());
        browser.call("Page.navigate", serde_json::json!({ "url": page }));
        const STATE: &str = r#"(() => {
  const book = document.querySelector("section.flipbook");
  if (!book) return null;
  const imgs = [...book.querySelectorAll("img.fb")];
  return { scene: book.dataset.scene, label: book.querySelector(".fb-label").textContent,
           sources: imgs.map((i) => i.getAttribute("src")),
           loaded: imgs.every((i) => i.complete && i.naturalWidth > 0) };
})()"#;
        let ready = format!("(() => {{ const s = {STATE}; return s !== null && s.loaded; }})()");
        let first = browser.wait_until("the flip-book", &ready, STATE);
        assert_eq!(first["scene"], "moving", "{first}");
        assert_eq!(first["label"], "frame 0 (1 / 2)", "{first}");
        let sources = |s: &serde_json::Value| s["sources"].to_string();
        assert!(sources(&first).contains("moving_frame_0000.actual.png"), "{first}");
        assert!(sources(&first).contains("moving_frame_0000.golden.png"), "{first}");
        browser.eval("document.querySelector('section.flipbook .fb-next').click()");
        let next = browser.wait_until(
            "the next frame",
            &format!("(() => {{ const s = {STATE}; return s.label.startsWith('frame 1') && s.loaded; }})()"),
            STATE,
        );
        for name in [
            "moving_frame_0001.actual.png",
            "moving_frame_0001.golden.png",
            "moving_frame_0001.diff.png",
        ] {
            assert!(sources(&next).contains(name), "{name} in {next}");
        }
        // Stepping past the last frame comes back to the first.
        browser.eval("document.querySelector('section.flipbook .fb-next').click()");
        let wrapped = browser.eval(STATE);
        assert_eq!(wrapped["label"], "frame 0 (1 / 2)", "{wrapped}");
        // The still scene has one failing frame at most: no flip-book of its own.
        let books = browser.eval("document.querySelectorAll('section.flipbook').length");
        assert_eq!(books, 1);
    });
}

/// A lit sphere over a plane at 96x64, its x as given.
fn sphere_at(x: f64) -> String {
    format!(
        "settings(#{{ width: 96, height: 64 }});
camera(#{{ position: vec3(0, 1, 4), target: vec3(0, 0.5, 0) }});
plane(#{{ size: 6, material: material(#{{ diffuse: rgb(0.3, 0.3, 0.35) }}) }});
sphere(#{{ radius: 0.6, position: vec3({x}, 0.6, 0), material: material(#{{ diffuse: rgb(0.9, 0.6, 0.2) }}) }});
directional_light(#{{ direction: vec3(-1, -2, -1) }});
"
    )
}

#[test]
fn edge_pixels_have_a_budget_of_their_own_and_a_flat_change_still_fails() {
    common::on_each_gpu("check edges", |_| {
        let p = TestProject::new();
        p.write("tests/scenes/ball.rhai", &sphere_at(0.0));
        assert_eq!(check(&p, &["--update"]).status.code(), Some(0));
        // The sphere moved by about a third of a pixel: only its silhouette changes.
        p.write("tests/scenes/ball.rhai", &sphere_at(0.01));
        let o = check(&p, &[]);
        assert_eq!(o.status.code(), Some(1), "edges count with the rest by default");
        let o = check(&p, &["--max-edge-pixels", "1%"]);
        let said = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "1% of the pixels is too few: {said}");
        assert!(
            said.contains("0 of 6144 px beyond the tolerance (allowed 0) in flat regions"),
            "{said}"
        );
        assert!(said.contains("on edges (allowed 61)"), "{said}");
        let o = check(&p, &["--max-edge-pixels", "5%"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        // The sphere's green by a tenth: its whole face, a flat region, fails.
        p.write(
            "tests/scenes/ball.rhai",
            &sphere_at(0.0).replace("0.9, 0.6, 0.2", "0.9, 0.66, 0.2"),
        );
        let o = check(&p, &["--max-edge-pixels", "100%"]);
        let said = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{said}");
        assert!(
            said.contains("FAIL  ball/frame_0000.png") && said.contains("in flat regions"),
            "{said}"
        );
    });
}
