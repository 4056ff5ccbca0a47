//! Reload latency of `footlight watch`: from a file saved to the new frame on disk, for
//! shader and script edits saved in place and by rename, on the demo scene at 160x90 and
//! 640x360, with and without `--serve` (and a page following it); then 1000 saves of mixed
//! kinds in a row, counting lost reloads and error lines.
//!
//!     cargo bench --bench watch_latency
//!
//! It runs the release binary as a user would, in a copy of the demo project, saves each
//! file alternately in two versions that render differently, and times from just before
//! the write to the frame file being replaced (polled every 0.2 ms) and to status.json
//! reporting the reload done. It prints p50/p95 per case, the machine and the adapter.
//! `FOOTLIGHT_BENCH_BACKEND` picks the backend (default vulkan: lavapipe here);
//! `FOOTLIGHT_BENCH_ROUNDS` the saves per case (default 16); `FOOTLIGHT_BENCH_SAVES` the
//! saves of the mixed run (default 1000). Last, script edits beside a 999,698-triangle OBJ
//! (a 40 MB grid), which the watch keeps loaded between runs of the script;
//! `FOOTLIGHT_BENCH_ONLY=model` runs that case alone.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

const TIMEOUT: Duration = Duration::from_secs(120);

struct Project {
    dir: tempfile::TempDir,
}

impl Project {
    /// A copy of the demo: its script, model and the built-in shader.
    fn demo() -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = tempfile::tempdir().expect("temporary folder");
        for file in ["scripts/demo.rhai", "assets/models/pine.obj", "assets/models/pine.mtl"] {
            let to = dir.path().join(file);
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            std::fs::copy(root.join(file), &to).expect(file);
        }
        std::fs::copy(root.join("shaders/phong.wgsl"), dir.path().join("phong.wgsl")).unwrap();
        std::fs::write(dir.path().join("footlight.toml"), "").unwrap();
        Self { dir }
    }

    /// A script that loads a grid of 707 x 707 quads (999,698 triangles, written here as a
    /// 40 MB OBJ) under a light whose colour the edits change.
    fn big_model() -> Self {
        use std::io::Write;
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::create_dir_all(dir.path().join("scripts")).unwrap();
        let file = std::fs::File::create(dir.path().join("scripts/grid.obj")).unwrap();
        let mut obj = std::io::BufWriter::new(file);
        let side = 707;
        for j in 0..=side {
            for i in 0..=side {
                let (x, z) = (i as f64 / side as f64 - 0.5, j as f64 / side as f64 - 0.5);
                writeln!(obj, "v {x:.6} 0 {z:.6}").unwrap();
            }
        }
        writeln!(obj, "vn 0 1 0").unwrap();
        for j in 0..side {
            for i in 0..side {
                let a = j * (side + 1) + i + 1;
                let (b, c) = (a + 1, a + side + 1);
                writeln!(obj, "f {a}//1 {c}//1 {b}//1\nf {b}//1 {c}//1 {}//1", c + 1).unwrap();
            }
        }
        obj.flush().unwrap();
        std::fs::write(dir.path().join("scripts/demo.rhai"), big_model_script(0)).unwrap();
        std::fs::copy(root.join("shaders/phong.wgsl"), dir.path().join("phong.wgsl")).unwrap();
        std::fs::write(dir.path().join("footlight.toml"), "").unwrap();
        // A model just written is not kept by the watch (its bytes may still be changing):
        // start with one that has settled, as a user's models have.
        std::thread::sleep(Duration::from_millis(200));
        Self { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
}

struct Watch {
    child: Child,
    out: PathBuf,
}

impl Drop for Watch {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn status(out: &Path) -> Option<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(out.join("status.json")).ok()?).ok()
}

/// Waits until status.json says reload `n` finished well; returns its status.
fn wait_reload(out: &Path, n: u64) -> serde_json::Value {
    let start = Instant::now();
    loop {
        if let Some(s) = status(out) {
            if s["state"] == "ok" && s["last_good"]["reload"] == n {
                return s;
            }
            if s["state"] == "error" {
                panic!("reload {n} failed: {}", s["error"]["text"]);
            }
        }
        assert!(start.elapsed() < TIMEOUT, "reload {n} did not finish");
        std::thread::sleep(Duration::from_micros(200));
    }
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// Starts `footlight watch` on the demo with `extra` options; stderr goes to `log` (or is
/// inherited).
fn start(project: &Project, extra: &[&str], debounce: u64, log: Option<&Path>) -> Watch {
    let backend = std::env::var("FOOTLIGHT_BENCH_BACKEND").unwrap_or_else(|_| "vulkan".into());
    let out = project.path("out");
    let _ = std::fs::remove_dir_all(&out);
    let stderr = match log {
        Some(path) => Stdio::from(std::fs::File::create(path).expect("the log file")),
        None => Stdio::inherit(),
    };
    let child = Command::new(env!("CARGO_BIN_EXE_footlight"))
        .args(["watch", "scripts/demo.rhai", "--shader", "phong.wgsl", "--out", "out", "-q"])
        .args(["--backend", &backend, "--debounce", &debounce.to_string()])
        .args(extra)
        .current_dir(project.dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .expect("footlight starts");
    wait_reload(&out, 0);
    Watch { child, out }
}

/// The big model's script at its n-th save: the light's red alternates, so each frame
/// differs from the one before.
fn big_model_script(n: u32) -> String {
    let red = if n % 2 == 1 { 0.9 } else { 1.0 };
    format!(
        "camera(#{{ position: vec3(0, 1.2, 1.2), target: vec3(0, 0, 0) }});\n\
         mesh(\"grid.obj\");\n\
         directional_light(#{{ direction: vec3(-1, -2, -1), diffuse: rgb({red}, 1, 1) }});\n"
    )
}

/// Script edits beside the big model: the reload keeps the model loaded (the watch's
/// cache), so the script's own run, not the 40 MB read, is what an edit costs.
fn big_model_case(rounds: u32) {
    let project = Project::big_model();
    let extra = ["--frame", "0", "--width", "320", "--height", "180"];
    let watch = start(&project, &extra, 25, None);
    let mut reloads = 0;
    let text = |n: u32| big_model_script(n);
    let samples =
        run_case(&watch, &project, "scripts/demo.rhai", &text, Save::InPlace, rounds, &mut reloads);
    report("999,698-triangle OBJ, 320x180, frame 0: script saved in place", &samples);
}

/// The content of a file's n-th save (from 1).
type Text<'a> = dyn Fn(u32) -> String + 'a;

/// How a file is saved.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Save {
    /// Truncated and written again (`std::fs::write`).
    InPlace,
    /// A temporary file in the same folder renamed over it (vim, many IDEs).
    Rename,
    /// Truncated, the first half written and the file closed, the rest appended 2 ms
    /// later: footlight may see the half file first.
    Halves,
}

fn save(path: &Path, text: &str, how: Save) {
    match how {
        Save::InPlace => std::fs::write(path, text).unwrap(),
        Save::Rename => {
            let name = path.file_name().unwrap().to_string_lossy();
            let temp = path.with_file_name(format!(".{name}.tmp"));
            std::fs::write(&temp, text).unwrap();
            std::fs::rename(&temp, path).unwrap();
        }
        Save::Halves => {
            use std::io::Write;
            let cut = text.len() / 2;
            std::fs::write(path, &text.as_bytes()[..cut]).unwrap();
            std::thread::sleep(Duration::from_millis(2));
            let mut file = std::fs::OpenOptions::new().append(true).open(path).unwrap();
            file.write_all(&text.as_bytes()[cut..]).unwrap();
        }
    }
}

/// What an open preview tab does, on a thread: follow the event stream and fetch the
/// frame after each event, so the cost of serving shows in the reload figures.
fn follow_like_a_page(addr: &str) {
    use std::io::{BufRead, BufReader, Read, Write};
    let addr = addr.to_string();
    std::thread::spawn(move || {
        let Ok(mut stream) = std::net::TcpStream::connect(&addr) else { return };
        let _ = write!(stream, "GET /events HTTP/1.1\r\nHost: {addr}\r\n\r\n");
        for line in BufReader::new(stream).lines().map_while(|l| l.ok()) {
            if line.starts_with("data:") {
                if let Ok(mut frame) = std::net::TcpStream::connect(&addr) {
                    let _ = write!(
                        frame,
                        "GET /frames/frame_0000.png HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
                    );
                    let _ = frame.read_to_end(&mut Vec::new());
                }
            }
        }
    });
}

struct Sample {
    first: f64,
    last: f64,
    /// What footlight itself measured, from the change being seen (after the debounce).
    inside_first: f64,
}

/// Saves `file` `rounds` times, saving `how`, as `text(n)` for reload n of the watch
/// (each renders differently from the one before), timing each reload; `reloads` counts
/// the watch's reloads so far.
fn run_case(
    watch: &Watch,
    project: &Project,
    file: &str,
    text: &Text<'_>,
    how: Save,
    rounds: u32,
    reloads: &mut u64,
) -> Vec<Sample> {
    let path = project.path(file);
    let frame = watch.out.join("frame_0000.png");
    let mut samples = Vec::new();
    for _ in 0..rounds {
        let before = modified(&frame);
        let saved = Instant::now();
        // Numbered by the watch's reloads, so each save differs from the one before.
        save(&path, &text(*reloads as u32 + 1), how);
        let first = loop {
            if modified(&frame) != before {
                break saved.elapsed();
            }
            assert!(saved.elapsed() < TIMEOUT, "no new frame");
            std::thread::sleep(Duration::from_micros(200));
        };
        *reloads += 1;
        let s = wait_reload(&watch.out, *reloads);
        let last = saved.elapsed();
        samples.push(Sample {
            first: first.as_secs_f64() * 1e3,
            last: last.as_secs_f64() * 1e3,
            inside_first: s["last_good"]["first_frame_ms"].as_f64().unwrap_or(f64::NAN),
        });
        // Let the machine settle between saves, as between a user's saves.
        std::thread::sleep(Duration::from_millis(100));
    }
    samples
}

/// `saves` saves in a row of mixed kinds (script and shader; in place, by rename, in two
/// halves), each as soon as the frame of the one before is on disk: how many never gave
/// a new frame (lost reloads), and how many lines footlight printed (with `-q` it prints
/// only errors: a half-written file reported is one).
fn stress(project: &Project, texts: [(&str, &Text<'_>); 2], saves: u32) {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("stderr.txt");
    let size = ["--frame", "0", "--width", "160", "--height", "90"];
    let watch = start(project, &size, 25, Some(&log));
    let frame = watch.out.join("frame_0000.png");
    let kinds = [Save::InPlace, Save::Rename, Save::Halves];
    let (mut lost, mut times) = (0, Vec::new());
    for n in 0..saves as usize {
        let (file, text) = texts[n % 2];
        let before = std::fs::read(&frame).ok();
        let saved = Instant::now();
        // The file's own count of saves, so each differs from its last.
        save(&project.path(file), &text((n / 2) as u32 + 1), kinds[(n / 2) % 3]);
        loop {
            if std::fs::read(&frame).ok() != before {
                times.push(saved.elapsed().as_secs_f64() * 1e3);
                break;
            }
            if saved.elapsed() > Duration::from_secs(5) {
                lost += 1;
                break;
            }
            std::thread::sleep(Duration::from_micros(500));
        }
    }
    drop(watch);
    let printed = std::fs::read_to_string(&log).unwrap_or_default();
    let lines: Vec<&str> = printed.lines().collect();
    println!(
        "{saves} saves of mixed kinds at 160x90 (script and shader; in place, by rename, in \
         two halves; each as soon as the last frame was on disk): {lost} lost reloads, {} \
         lines printed (errors), save->new frame p50 {:.1} ms p95 {:.1} ms",
        lines.len(),
        percentile(&mut times.clone(), 0.5),
        percentile(&mut times, 0.95),
    );
    for line in lines.iter().take(10) {
        println!("  printed: {line}");
    }
}

/// A constant of about 1e-30 (no visible change when added to a colour) drawn for this
/// run, so the shaders a run makes are new to Mesa's shader cache: two runs share one with
/// a chance of one in 8 million.
fn unique_constant() -> f64 {
    let nanos = SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).unwrap().subsec_nanos();
    let run = (nanos ^ std::process::id().rotate_left(16)) % (1 << 23);
    1e-30 * (1.0 + run as f64 / 8388608.0)
}

/// Where a shader edit's time goes inside footlight, on `backend` (in this process, the
/// library called as `watch` calls it): naga's parse and validation, the pipeline build
/// (`set_shader`: footlight's parse, wgpu, the driver), the first frame drawn with the new
/// pipeline and the one after it, against a script run. Each edit is a shader the driver
/// has not seen.
fn shader_path(backend: footlight::render::BackendChoice, name: &str) {
    use footlight::render::FrameRenderer;
    use footlight::render::ShaderSource;
    let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let script = root.join("scripts/demo.rhai");
    let limits = footlight::script::ScriptLimits::default();
    let mut scene = footlight::script::load_scene(&script, &limits).unwrap().scene;
    (scene.settings.width, scene.settings.height) = (640, 360);
    let path = root.join("shaders/phong.wgsl");
    let text = std::fs::read_to_string(&path).unwrap();
    let source = |text: String| ShaderSource { text, path: path.clone() };
    let Ok(opened) = FrameRenderer::open(backend, &scene, &source(text.clone())) else {
        println!("shader path on {name}: no adapter");
        return;
    };
    let mut renderer = opened.renderer;
    let frame = scene.frame(0).unwrap();
    renderer.render(&scene, &frame).unwrap();
    let at = text.rfind("return color;").expect("shade() ends with `return color;`");
    // New to the driver's shader cache (see the edits of `main`).
    let unique = unique_constant();
    let mut figures: [Vec<f64>; 5] = Default::default();
    for i in 0..12 {
        let factor = 0.7 + i as f64 * 1e-3;
        let end = format!("return color * {factor:.7} + vec3<f32>({unique:e});");
        let edited = format!("{}{end}{}", &text[..at], &text[at + 13..]);
        let t = Instant::now();
        footlight::shader::parse_wgsl(&edited, &path).unwrap();
        figures[0].push(ms(t));
        let t = Instant::now();
        renderer.set_shader(&source(edited)).unwrap();
        figures[1].push(ms(t));
        for k in [2, 3] {
            let t = Instant::now();
            renderer.render(&scene, &frame).unwrap();
            figures[k].push(ms(t));
        }
        let t = Instant::now();
        footlight::script::load_scene(&script, &limits).unwrap();
        figures[4].push(ms(t));
    }
    let [parse, build, first, next, script_run] = figures.map(|mut v| percentile(&mut v, 0.5));
    println!(
        "shader path on {} (demo, 640x360, 12 new shaders, medians): parse and validate \
         {parse:.1} ms; pipeline build {build:.1} ms; first frame with it {first:.1} ms, the \
         next {next:.1} ms; a script run for comparison {script_run:.1} ms",
        renderer.describe()
    );
}

fn percentile(values: &mut [f64], p: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let rank = (p * (values.len() - 1) as f64).round() as usize;
    values[rank]
}

fn report(case: &str, samples: &[Sample]) {
    let pick = |f: fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<_>>();
    let (mut first, mut last, mut inside) =
        (pick(|s| s.first), pick(|s| s.last), pick(|s| s.inside_first));
    println!(
        "{case:<44} n={:<3} save->first frame p50 {:>7.1} ms p95 {:>7.1} ms | save->last frame \
         p50 {:>7.1} ms p95 {:>7.1} ms | seen->first (inside) p50 {:>6.1} ms",
        samples.len(),
        percentile(&mut first, 0.5),
        percentile(&mut first, 0.95),
        percentile(&mut last, 0.5),
        percentile(&mut last, 0.95),
        percentile(&mut inside, 0.5),
    );
}

/// The watch sessions measured: (name, watch's options, debounce in ms); `serve` is the
/// address the preview cases serve on.
fn cases(serve: &str) -> Vec<(String, Vec<&str>, u64)> {
    let mut cases: Vec<(String, Vec<&str>, u64)> = Vec::new();
    for (w, h) in [("160", "90"), ("640", "360")] {
        for served in [false, true] {
            let mut extra = vec!["--frame", "0", "--width", w, "--height", h];
            if served {
                extra.extend(["--serve", serve]);
            }
            let name =
                format!("{w}x{h}, frame 0{}", if served { ", --serve + a page" } else { "" });
            cases.push((name, extra, 25));
        }
    }
    cases.push(("640x360, frame 0".into(), vec!["--frame", "0"], 5));
    cases.push(("640x360, frame 0".into(), vec!["--frame", "0"], 100));
    cases.push(("640x360, all 48 frames".into(), vec![], 25));
    cases
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` passes nothing: only run when
    // benchmarking.
    if !std::env::args().any(|a| a == "--bench") {
        println!("watch_latency: run it with `cargo bench --bench watch_latency`");
        return;
    }
    let rounds: u32 =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(16);
    if std::env::var("FOOTLIGHT_BENCH_ONLY").is_ok_and(|v| v == "model") {
        println!("machine: {}", common::machine());
        big_model_case(rounds);
        return;
    }
    let project = Project::demo();
    let shader = std::fs::read_to_string(project.path("phong.wgsl")).unwrap();
    // The end of shade(), which every pixel goes through.
    let at = shader.rfind("return color;").expect("shade() ends with `return color;`");
    // Every save is a new shader, as a user's edit is: the driver compiles it again (on
    // lavapipe most of a shader edit's time). Mesa keeps compiled shaders in a disk cache,
    // which would hit on a text seen before, here or in an earlier run. So each save
    // alternates between darker and not (so its frame differs from the one before), with a
    // factor that moves by 2e-7 (a few f32 steps) at every call, and adds a constant of
    // 1e-30 (no visible change) scaled by a number drawn for this run: two runs share a
    // shader with a chance of one in 8 million.
    let unique = unique_constant();
    let calls = std::cell::Cell::new(0u32);
    let shader_text = |n: u32| {
        calls.set(calls.get() + 1);
        let base = if n % 2 == 1 { 0.97 } else { 1.0 };
        let factor = base - calls.get() as f64 * 2e-7;
        let end = format!("return color * {factor:.8} + vec3<f32>({unique:e});");
        format!("{}{end}{}", &shader[..at], &shader[at + 13..])
    };
    let script = std::fs::read_to_string(project.path("scripts/demo.rhai")).unwrap();
    let snow = "diffuse: rgb(0.82, 0.86, 0.95)";
    assert!(script.contains(snow));
    let script_text = |n: u32| {
        let red = if n % 2 == 1 { 0.78 } else { 0.82 };
        script.replace(snow, &format!("diffuse: rgb({red}, 0.86, 0.95)"))
    };

    println!("machine: {}", common::machine());
    use footlight::render::BackendChoice;
    shader_path(BackendChoice::Vulkan, "Vulkan");
    shader_path(BackendChoice::Gl, "GL");
    let free = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap();
    let serve = free.to_string();
    let mut adapter_shown = false;
    let edits: [(&str, &str, &Text<'_>); 2] =
        [("shader", "phong.wgsl", &shader_text), ("script", "scripts/demo.rhai", &script_text)];
    for (name, extra, debounce) in &cases(&serve) {
        let watch = start(&project, extra, *debounce, None);
        if extra.contains(&"--serve") {
            follow_like_a_page(&serve);
        }
        if !adapter_shown {
            let manifest: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(watch.out.join("manifest.json")).unwrap(),
            )
            .unwrap();
            let a = &manifest["adapter"];
            println!("adapter: {} ({}, {})", a["name"], a["backend"], a["driver_info"]);
            adapter_shown = true;
        }
        let mut reloads = 0;
        for (edit, file, texts) in edits {
            for how in [Save::InPlace, Save::Rename] {
                let samples = run_case(&watch, &project, file, texts, how, rounds, &mut reloads);
                let how = if how == Save::InPlace { "in place" } else { "by rename" };
                report(&format!("{name}, debounce {debounce} ms: {edit} saved {how}"), &samples);
            }
        }
    }
    let saves = std::env::var("FOOTLIGHT_BENCH_SAVES").ok().and_then(|r| r.parse().ok());
    stress(
        &project,
        [("scripts/demo.rhai", &script_text), ("phong.wgsl", &shader_text)],
        saves.unwrap_or(1000),
    );
    big_model_case(rounds);
}
