//! Timing helpers shared by the benches that compare scenes frame by frame (each bench
//! uses some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use footlight::render::gpu::GpuRenderer;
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
