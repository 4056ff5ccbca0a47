//! Timing helpers shared by the benches that compare scenes frame by frame (each bench
//! uses some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use footlight::render::GpuRenderer;
use footlight::scene::Scene;

pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// A script of the repository's scripts/ folder.
pub fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts").join(name)
}

/// CPU seconds this process (every thread: the software rasterizer's too) has used.
pub fn cpu_seconds() -> f64 {
    // SAFETY: getrusage fills the struct it is given.
    let mut usage = unsafe { std::mem::zeroed::<libc::rusage>() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// Wall and CPU milliseconds a frame for rendering every frame of `renderer`'s scene once.
pub fn render_all(renderer: &mut GpuRenderer, scene: &Scene) -> (f64, f64) {
    let states: Vec<_> = (0..scene.frame_count()).map(|i| scene.frame(i).unwrap()).collect();
    let (started, cpu) = (Instant::now(), cpu_seconds());
    for state in &states {
        renderer.render(scene, state).expect("the frame renders");
    }
    let per_frame = |s: f64| s * 1e3 / states.len() as f64;
    (per_frame(started.elapsed().as_secs_f64()), per_frame(cpu_seconds() - cpu))
}

/// Seconds for a whole `footlight render` of `script` on `backend` (the release binary),
/// with `extra` arguments.
pub fn process(script: &Path, backend: &str, extra: &[&str]) -> f64 {
    let out = std::env::temp_dir().join("footlight-bench-frames");
    let _ = std::fs::remove_dir_all(&out);
    let started = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_footlight"))
        .arg("render")
        .arg(script)
        .args(["--backend", backend, "-q", "--out"])
        .arg(&out)
        .args(extra)
        .status()
        .expect("footlight starts");
    assert!(status.success(), "footlight render {} failed", script.display());
    started.elapsed().as_secs_f64()
}

/// One variant of a scene-against-scene comparison: its script, the `footlight render`
/// arguments it adds, and the skips its in-process renderer uses.
pub struct Variant<'a> {
    pub label: &'a str,
    pub script: &'a Path,
    pub extra: &'a [&'a str],
    pub skips: footlight::render::Skips,
}

/// Renders every variant's scene on `backend` for `rounds` rounds (each round starting with
/// the next variant, so none always goes first), each in this process and as a whole
/// `footlight render`, and prints the medians against the first variant: the renderer
/// alone (ms a frame), its CPU time, and the whole process.
pub fn compare(variants: &[Variant], backend: footlight::render::BackendChoice, rounds: usize) {
    use footlight::render::{GpuContext, ShaderSource};
    use footlight::script::{load_scene, ScriptLimits};
    let name = backend.name();
    let scenes: Vec<Scene> = variants
        .iter()
        .map(|v| load_scene(v.script, &ScriptLimits::default()).unwrap().scene)
        .collect();
    let ctx = GpuContext::new(backend).expect("an adapter");
    let mut renderers: Vec<GpuRenderer> = scenes
        .iter()
        .zip(variants)
        .map(|(s, v)| {
            GpuRenderer::with_skips(ctx.clone(), s, &ShaderSource::builtin(), v.skips).unwrap()
        })
        .collect();
    // One warm-up pass each: the first draws compile the shaders.
    for (r, s) in renderers.iter_mut().zip(&scenes) {
        r.render(s, &s.frame(0).unwrap()).unwrap();
    }
    let n = variants.len();
    let (mut render, mut cpu, mut whole) =
        (vec![Vec::new(); n], vec![Vec::new(); n], vec![Vec::new(); n]);
    for round in 0..rounds {
        for k in (0..n).map(|i| (i + round) % n) {
            let (wall, used) = render_all(&mut renderers[k], &scenes[k]);
            render[k].push(wall);
            cpu[k].push(used);
            whole[k].push(process(variants[k].script, name, variants[k].extra));
        }
    }
    let [render, cpu, whole] =
        [render, cpu, whole].map(|v| v.into_iter().map(median).collect::<Vec<_>>());
    println!(
        "bench scene, 48 frames at 640x360, {}, median of {rounds} alternating rounds:",
        ctx.describe()
    );
    for k in 0..n {
        println!(
            "  {:<30} render {:>5.1} ms/frame ({:.3}x), CPU time {:>5.1} ms/frame ({:.3}x), \
             whole process {:.2} s ({:.3}x)",
            variants[k].label,
            render[k],
            render[k] / render[0],
            cpu[k],
            cpu[k] / cpu[0],
            whole[k],
            whole[k] / whole[0]
        );
    }
}

/// Seconds and peak resident memory (MiB, `wait4`'s `ru_maxrss`) of a whole
/// `footlight render SCRIPT --backend BACKEND -q` with `args` added (the release binary).
pub fn render_with_peak(script: &Path, backend: &str, args: &[&std::ffi::OsStr]) -> (f64, f64) {
    render_with_peak_by(Path::new(env!("CARGO_BIN_EXE_footlight")), script, backend, args)
}

/// [`render_with_peak`] with the footlight binary `binary` (another build's, to compare).
pub fn render_with_peak_by(
    binary: &Path,
    script: &Path,
    backend: &str,
    args: &[&std::ffi::OsStr],
) -> (f64, f64) {
    let started = Instant::now();
    let (exited, peak_kib) = super::peak::run_with_peak_kib(
        Command::new(binary)
            .arg("render")
            .arg(script)
            .args(["--backend", backend, "-q"])
            .args(args),
    );
    assert!(exited.is_ok(), "{} {args:?} failed ({exited:?})", script.display());
    (started.elapsed().as_secs_f64(), peak_kib as f64 / 1024.0)
}
