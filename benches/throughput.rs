//! Throughput of `footlight render` against an independent baseline, and how its time
//! grows with size, triangles, lights and frames.
//!
//!     cargo bench --bench throughput            (FOOTLIGHT_BENCH_QUICK=1: fewer cases;
//!                                                FOOTLIGHT_BENCH_INDEPENDENT_ONLY=1: only
//!                                                the first part)
//!
//! First, the independent baseline (benches/independent): the bench scene as an outsider
//! would write it from scratch, with its own shader, an sRGB 8-bit target and fast PNG
//! compression, against footlight's default `render`, on Vulkan and GL, 640x360 and
//! 1280x720; and in the same rounds footlight rendering the scene with its spheres exact
//! (scripts/bench_exact.rhai), against the baseline's 64x32 meshes.
//!
//! Then footlight alone, on Vulkan, over cases that grow one thing at a time (image size,
//! triangles, lights, frames): each case's whole `render` job (running the script,
//! evaluating the frames, opening the device, building its pipeline, rendering, writing),
//! three times, the median printed as ms per frame. (A "mirror" baseline built from
//! footlight's own shader and structs was timed here before; it shared footlight's
//! choices, so it could not show their cost, and was dropped.)

mod common;
mod independent;

use std::path::{Path, PathBuf};
use std::time::Instant;

use footlight::image::ImageF32;
use footlight::job::{render, RenderJob};
use footlight::render::{BackendChoice, GpuContext, Skips};
use footlight::script::{load_scene, ScriptLimits};

const REPEATS: usize = 3;
/// Rounds of the independent comparison: more than the cases, because its ratio is read
/// against a 1.1x goal and a software rasterizer's run time moves by 5-15% between runs.
const INDEPENDENT_ROUNDS: usize = 7;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

struct Case {
    name: String,
    script: PathBuf,
    width: u32,
    height: u32,
    frames: u32,
}

/// footlight's whole render job; returns seconds.
fn footlight(case: &Case, skips: Skips, out: &Path) -> f64 {
    let mut job = RenderJob::new(&case.script, out);
    job.frames = footlight::frames::FrameSet::Range(0..case.frames);
    job.width = Some(case.width);
    job.height = Some(case.height);
    job.backend = BackendChoice::Vulkan;
    job.skips = skips;
    job.copy_identical = skips != Skips::none();
    let started = Instant::now();
    render(&job).expect("footlight renders the case");
    started.elapsed().as_secs_f64()
}

/// One case: footlight's whole render job, as ms a frame (median of [`REPEATS`]).
fn run(case: &Case, dir: &Path) {
    let mut scene = load_scene(&case.script, &ScriptLimits::default()).unwrap().scene;
    scene.settings.width = case.width;
    scene.settings.height = case.height;
    let first = scene.frame(0).unwrap();
    let out = dir.join("out");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let triangles: usize =
        first.objects.iter().map(|o| scene.meshes[o.mesh].triangle_count()).sum();
    let fl = median((0..REPEATS).map(|_| footlight(case, Skips::default(), &out)).collect());
    println!(
        "{:<46} {:>5}x{:<5} {:>3} fr {:>9} tris {:>3} lights | footlight {:>8.1} ms/fr",
        case.name,
        case.width,
        case.height,
        case.frames,
        triangles,
        first.lights.len(),
        fl * 1e3 / case.frames as f64,
    );
}

/// A grid of 25 spheres (the bench scene's layout) with `segments` around and `lights`
/// point lights, as a script in `dir`.
fn generated(dir: &Path, name: &str, segments: u32, lights: u32) -> PathBuf {
    let mut s = String::from(
        "settings(#{ width: 640, height: 360, fps: 24, frames: 48 });\n\
         camera(#{ position: vec3(0, 3, 9), target: vec3(0, 0.5, 0), fov: 45 });\n\
         plane(#{ size: 20 });\n",
    );
    s += &format!(
        "for i in 0..5 {{ for j in 0..5 {{ sphere(#{{ radius: 0.4, segments: {segments}, rings: {}, \
         position: vec3(-4.0 + 2.0 * i.to_float(), 0.4, -4.0 + 2.0 * j.to_float()) }}); }} }}\n",
        (segments / 2).max(2)
    );
    s += &format!(
        "for k in 0..{lights} {{ let a = 6.283 * k.to_float() / {lights}.0; \
         let l = point_light(#{{ attenuation: vec3(1, 0.09, 0.032), diffuse: rgb(0.3, 0.3, 0.3) }}); \
         l.key(\"position\", 0.0, vec3(4.0 * a.cos(), 1.5, 4.0 * a.sin())); \
         l.key(\"position\", 2.0, vec3(4.0 * (a + 1.0).cos(), 1.5, 4.0 * (a + 1.0).sin())); }}\n"
    );
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, s).unwrap();
    path
}

/// The process the independent baseline runs in: this bench, started again with
/// `FOOTLIGHT_INDEPENDENT_CHILD=backend:width:height:out[:tuned]`. It prints its times.
fn independent_child(spec: &str) {
    let parts: Vec<&str> = spec.split(':').collect();
    let backends = BackendChoice::ALL
        .into_iter()
        .find(|b| b.name() == parts[0])
        .map_or(wgpu::Backends::VULKAN, |b| b.backends());
    if parts.get(4) == Some(&"tuned") {
        footlight::process::keep_freed_memory();
    }
    let (width, height) = (parts[1].parse().unwrap(), parts[2].parse().unwrap());
    let timing = independent::render(backends, width, height, Path::new(parts[3]));
    println!("{} {} {}", timing.total_s, timing.first_frame_s, timing.adapter);
}

/// Runs a command to its end; wall seconds, and the minor page faults of the children so
/// far (getrusage, cumulative).
fn timed(command: &mut std::process::Command) -> (f64, String, i64) {
    let started = Instant::now();
    let output = command.output().expect("the process starts");
    let seconds = started.elapsed().as_secs_f64();
    assert!(output.status.success(), "{command:?}: {}", String::from_utf8_lossy(&output.stderr));
    // SAFETY: getrusage writes the struct it is given.
    let faults = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage);
        usage.ru_minflt
    };
    (seconds, String::from_utf8_lossy(&output.stdout).into_owned(), faults)
}

/// footlight's default `render` of the bench scene against the independent baseline
/// (benches/independent), each a process of its own, whole-process wall time: the two
/// alternate, three rounds each, on each backend and size. The baseline runs as written
/// and again with footlight's allocator setting (`process::keep_freed_memory`), which
/// shows what of the difference is that setting. The frames of both are compared as a
/// check that they draw the same scene.
/// The same scene drawn two ways, over all 48 frames: the largest difference in codes, how
/// many pixels are more than a code apart, and how many were compared.
fn frames_apart(out: &Path, base_out: &Path) -> (u8, usize, usize) {
    let (mut worst, mut off, mut total) = (0u8, 0usize, 0usize);
    for f in 0..48 {
        let name = format!("frame_{f:04}.png");
        let a = image::open(out.join(&name)).unwrap().to_rgb8().into_raw();
        let b = image::open(base_out.join(&name)).unwrap().to_rgb8().into_raw();
        for (pa, pb) in a.chunks_exact(3).zip(b.chunks_exact(3)) {
            let d = pa.iter().zip(pb).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
            worst = worst.max(d);
            off += usize::from(d > 1);
            total += 1;
        }
    }
    (worst, off, total)
}

/// `[fastest-slowest]` of times `t`.
fn spread(t: &[f64]) -> String {
    let (lo, hi) = t.iter().fold((f64::MAX, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    format!("[{lo:.2}-{hi:.2}]")
}

/// One run of the independent baseline as a child process (`spec`: its backend, size,
/// folder and tuning): its seconds, its first frame's time on disk, its page faults, and
/// the adapter it printed.
fn run_baseline(exe: &Path, spec: String) -> (f64, f64, i64, String) {
    let before = timed(&mut std::process::Command::new("true")).2;
    let (s, printed, after) = timed(
        std::process::Command::new(exe).env("FOOTLIGHT_INDEPENDENT_CHILD", spec).arg("--bench"),
    );
    let mut words = printed.split_whitespace();
    let _total = words.next();
    let first = words.next().unwrap().parse::<f64>().unwrap();
    (s, first, after - before, words.collect::<Vec<_>>().join(" "))
}

fn against_independent(root: &Path, dir: &Path) {
    let script = root.join("scripts/bench_scene.rhai");
    // The same scene with its spheres exact, timed in the same rounds: against the baseline
    // drawing the 64x32 meshes (docs/performance.md, "Exact spheres and cylinders").
    let exact_script = root.join("scripts/bench_exact.rhai");
    let exe = std::env::current_exe().unwrap();
    for backend in footlight::render::BackendChoice::built().iter().map(|b| b.name()) {
        for (width, height) in [(640, 360), (1280, 720)] {
            let (out, base_out) = (dir.join("fl"), dir.join("independent"));
            let exact_out = dir.join("fl_exact");
            let mut exact_times = Vec::new();
            let mut times: [Vec<f64>; 3] = Default::default();
            let mut faults = [0i64; 3];
            let (mut first, mut adapter) = (Vec::new(), String::new());
            for _ in 0..INDEPENDENT_ROUNDS {
                for d in [&out, &base_out] {
                    let _ = std::fs::remove_dir_all(d);
                    std::fs::create_dir_all(d).unwrap();
                }
                // footlight's default `render` of `script` into `out`.
                let render = |script: &Path, out: &Path| {
                    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"));
                    command
                        .args(["render", "-q", "--backend", backend])
                        .arg(script)
                        .args(["--width", &width.to_string(), "--height", &height.to_string()])
                        .arg("--out")
                        .arg(out);
                    command
                };
                let before = timed(&mut std::process::Command::new("true")).2;
                let (s, _, after) = timed(&mut render(&script, &out));
                times[0].push(s);
                faults[0] += after - before;
                let _ = std::fs::remove_dir_all(&exact_out);
                exact_times.push(timed(&mut render(&exact_script, &exact_out)).0);
                for (k, tuned) in [(1, ""), (2, ":tuned")] {
                    let spec = format!("{backend}:{width}:{height}:{}{tuned}", base_out.display());
                    let (s, first_frame, page_faults, on) = run_baseline(&exe, spec);
                    times[k].push(s);
                    faults[k] += page_faults;
                    if k == 1 {
                        first.push(first_frame);
                    }
                    adapter = on;
                }
            }
            let (worst, off, total) = frames_apart(&out, &base_out);
            let spreads = [spread(&times[0]), spread(&times[1]), spread(&times[2])];
            let [ours, theirs, tuned] = times.map(median);
            let per_run = |f: i64| f / INDEPENDENT_ROUNDS as i64;
            println!(
                "independent baseline, bench scene, 48 frames at {width}x{height} on {adapter}, \
                 median of {INDEPENDENT_ROUNDS} alternating rounds [fastest-slowest]: \
                 footlight {ours:.2} s {} ({} page faults), baseline {theirs:.2} s {} ({} page \
                 faults; first frame on disk after {:.2} s), ratio {:.2}; baseline with \
                 footlight's allocator setting {tuned:.2} s {} ({} page faults), ratio {:.2}; \
                 frames: {:.3}% of pixels more than one code apart, largest {worst}",
                spreads[0],
                per_run(faults[0]),
                spreads[1],
                per_run(faults[1]),
                median(first),
                ours / theirs,
                spreads[2],
                per_run(faults[2]),
                ours / tuned,
                100.0 * off as f64 / total.max(1) as f64,
            );
            let exact = median(exact_times.clone());
            println!(
                "  footlight with the spheres exact (scripts/bench_exact.rhai): {exact:.2} s {}; \
                 the baseline's 64x32 meshes take {:.2}x as long",
                spread(&exact_times),
                theirs / exact,
            );
        }
    }
}

/// How long the correctly rounded 8-bit encoding (`ImageF32::to_rgb8`) takes a frame, on values spread
/// as a lit frame's are hard to predict: a tenth negative, a fifth one dark value, a twentieth
/// above 1, the rest uniform in (0, 0.9); fixed seed.
fn encoding_speed() {
    for (width, height) in [(640u32, 360u32), (1280, 720)] {
        let mut image = ImageF32::new(width, height);
        let mut seed = 12345u64;
        for channel in image.pixels.iter_mut().flatten() {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let r = (seed >> 40) as f32 / (1u64 << 24) as f32;
            *channel = match r {
                r if r < 0.1 => -0.1,
                r if r < 0.3 => 0.02,
                r if r > 0.95 => 1.5,
                r => r * 0.9,
            };
        }
        let encoding = footlight::image::Encoding::Srgb;
        let mut times: Vec<f64> = (0..20)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(image.to_rgb8(encoding));
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        println!(
            "correctly rounded 8-bit encoding of a {width}x{height} frame: {:.2} ms (median of 20)",
            times[10]
        );
    }
}

/// Whether the GPU's 8-bit target gives the PNG the same codes as footlight's float target
/// and correctly rounded encoder: every frame of every conformance scene, rendered both ways.
fn eight_bit_target_codes(root: &Path) {
    use footlight::render::{GpuRenderer, Precision, ShaderSource};
    for backend in BackendChoice::built() {
        let (mut differ, mut total, mut worst) = (0usize, 0usize, 0u8);
        let mut scenes = 0;
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join("tests/scenes"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
            .collect();
        paths.sort();
        let mut adapter = String::new();
        for path in paths {
            let scene = load_scene(&path, &ScriptLimits::default()).unwrap().scene;
            let shader = ShaderSource::builtin();
            let ctx = GpuContext::new(backend).expect("an adapter");
            adapter = ctx.describe();
            let mut float =
                GpuRenderer::with_skips(ctx.clone(), &scene, &shader, Skips::default()).unwrap();
            let srgb = scene.settings.encoding == footlight::image::Encoding::Srgb;
            let mut eight = GpuRenderer::with_precision(
                ctx,
                &scene,
                &shader,
                Skips::default(),
                Precision::Unorm8 { srgb },
            )
            .unwrap();
            scenes += 1;
            for i in 0..scene.frame_count().min(4) {
                let state = scene.frame(i).unwrap();
                let encoding = scene.settings.encoding;
                let a = float.render(&scene, &state).unwrap().to_rgb8(encoding);
                let b = eight.render(&scene, &state).unwrap().to_rgb8(encoding);
                for (x, y) in a.iter().zip(&b) {
                    differ += usize::from(x != y);
                    worst = worst.max(x.abs_diff(*y));
                    total += 1;
                }
            }
        }
        println!(
            "8-bit target against the float target and correctly rounded encoder, {scenes} conformance \
             scenes on {adapter}: {differ} of {total} channel codes differ ({:.3}%), largest \
             difference {worst}",
            100.0 * differ as f64 / total.max(1) as f64
        );
    }
}

fn case(name: &str, script: PathBuf, (width, height): (u32, u32), frames: u32) -> Case {
    Case { name: name.into(), script, width, height, frames }
}

/// The cases timed after the independent baseline: sizes, triangles, lights, frames.
fn cases(root: &Path, dir: &Path, quick: bool) -> Vec<Case> {
    let sizes: &[(u32, u32)] =
        if quick { &[(640, 360)] } else { &[(640, 360), (1280, 720), (1920, 1080)] };
    let mut cases = Vec::new();
    for &size in sizes {
        cases.push(case("demo", root.join("scripts/demo.rhai"), size, 8));
    }
    for &size in sizes {
        cases.push(case(
            "heavy (1 M triangles, 64 lights)",
            root.join("scripts/bench_heavy.rhai"),
            size,
            2,
        ));
    }
    cases.push(case("bench scene", root.join("scripts/bench_scene.rhai"), (640, 360), 24));
    cases.push(case(
        "one directional light",
        root.join("scripts/bench_one_light.rhai"),
        (640, 360),
        24,
    ));
    let segments: &[u32] = if quick { &[8, 64] } else { &[8, 24, 64, 200] };
    for &s in segments {
        let script = generated(dir, &format!("tris_{s}"), s, 4);
        cases.push(case(&format!("triangles: 25 spheres of {s} segments"), script, (640, 360), 8));
    }
    let lights: &[u32] = if quick { &[1, 64] } else { &[1, 4, 16, 64, 256] };
    for &n in lights {
        let script = generated(dir, &format!("lights_{n}"), 32, n);
        cases.push(case(&format!("lights: {n} point lights"), script, (640, 360), 8));
    }
    let frames: &[u32] = if quick { &[1, 24] } else { &[1, 8, 48] };
    for &n in frames {
        cases.push(case(
            &format!("frames: demo, {n} frame(s)"),
            root.join("scripts/demo.rhai"),
            (640, 360),
            n,
        ));
    }
    cases
}

fn main() {
    if let Ok(spec) = std::env::var("FOOTLIGHT_INDEPENDENT_CHILD") {
        independent_child(&spec);
        return;
    }
    if !std::env::args().any(|a| a == "--bench") {
        println!("throughput: run it with `cargo bench --bench throughput`");
        return;
    }
    let quick = std::env::var_os("FOOTLIGHT_BENCH_QUICK").is_some();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    println!("machine: {}", common::machine());
    encoding_speed();
    eight_bit_target_codes(root);
    against_independent(root, dir.path());
    if std::env::var_os("FOOTLIGHT_BENCH_INDEPENDENT_ONLY").is_some() {
        return;
    }
    std::fs::write(dir.path().join("footlight.toml"), "").unwrap();
    let ctx = GpuContext::new(BackendChoice::Vulkan).expect("a Vulkan adapter");
    println!("adapter of the cases below: {}", ctx.describe());
    drop(ctx);
    let cases = cases(root, dir.path(), quick);
    for c in &cases {
        run(c, dir.path());
    }

    // The lossless skips against none, on the overdraw scene (footlight against itself).
    let overdraw = case("overdraw", root.join("scripts/bench_overdraw.rhai"), (640, 360), 48);
    let out = dir.path().join("out");
    let with = median((0..REPEATS).map(|_| footlight(&overdraw, Skips::default(), &out)).collect());
    let without = median((0..REPEATS).map(|_| footlight(&overdraw, Skips::none(), &out)).collect());
    println!(
        "overdraw scene, 48 frames at 640x360: all skips {:.2} s, --no-skip {:.2} s: {:.2}x faster",
        with,
        without,
        without / with
    );
}
