//! Memory stays flat over long renders: the peak resident memory of a render of 80 frames
//! is within 25% of one of 8 frames, for the bench scene, the demo (its sun and street
//! lamp cast shadows) and scripts/shadows.rhai (a moving point light's six shadow maps drawn
//! every frame), on Vulkan and on GL. Each render is a child process (`footlight render`), measured by the kernel
//! (`wait4`'s `ru_maxrss`). Every frame is rendered (`--no-skip=copy`): a leak that grows
//! per rendered frame, as lavapipe's shader variants once did (docs/performance.md, "The
//! Vulkan leak"), cannot hide behind copied frames. This is a leak test, not a timing.

mod common;

use std::path::Path;
use std::process::Command;

use footlight::render::{BackendChoice, GpuContext};

/// Peak resident memory of `footlight render SCRIPT ...`, in KiB.
fn peak_rss_kib(script: &Path, backend: &str, frames: u32, out: &Path) -> i64 {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (exited, peak_kib) = common::peak::run_with_peak_kib(
        Command::new(env!("CARGO_BIN_EXE_footlight"))
            .current_dir(root)
            .arg("render")
            .arg(script)
            .args(["--backend", backend, "-q", "--no-skip=copy", "--frames"])
            .arg(format!("0..{frames}"))
            .arg("--out")
            .arg(out),
    );
    if let Err(status) = exited {
        panic!(
            "footlight render {} --backend {backend} --frames 0..{frames} failed ({status})",
            script.display()
        );
    }
    let written = std::fs::read_dir(out)
        .unwrap()
        .filter(|e| e.as_ref().is_ok_and(|e| e.path().extension().is_some_and(|x| x == "png")));
    assert_eq!(written.count(), frames as usize, "every frame written");
    peak_kib
}

fn memory_stays_flat(test: &str, choice: BackendChoice, backend: &str) {
    if let Err(e) = GpuContext::new(choice) {
        common::not_run::<()>(test, &format!("no {backend} adapter ({e})"));
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for script in ["scripts/bench_scene.rhai", "scripts/demo.rhai", "scripts/shadows.rhai"] {
        let script = Path::new(script);
        let short = peak_rss_kib(script, backend, 8, &dir.path().join("short"));
        let long = peak_rss_kib(script, backend, 80, &dir.path().join("long"));
        eprintln!(
            "{} on {backend}: peak RSS {short} KiB for 8 frames, {long} KiB for 80 ({:+.1}%)",
            script.display(),
            100.0 * (long - short) as f64 / short as f64
        );
        assert!(
            long as f64 <= 1.25 * short as f64,
            "{} on {backend}: peak memory grew from {short} KiB (8 frames) to {long} KiB (80 \
             frames), more than 25%: something is kept per frame",
            script.display()
        );
    }
}

#[test]
fn memory_stays_flat_over_80_frames_on_vulkan() {
    memory_stays_flat(
        "memory_stays_flat_over_80_frames_on_vulkan",
        BackendChoice::Vulkan,
        "vulkan",
    );
}

#[test]
fn memory_stays_flat_over_80_frames_on_gl() {
    memory_stays_flat("memory_stays_flat_over_80_frames_on_gl", BackendChoice::Gl, "gl");
}
