//! What each lossless skip gains, alone, on every bench scene and backend.
//!
//!     cargo bench --bench skips      (FOOTLIGHT_BENCH_QUICK=1: one round, fewer scenes)
//!
//! Each case is a whole `footlight render` process (the release binary), timed wall to
//! wall with its peak memory (`wait4`): the defaults, `--no-skip` (none), and each skip
//! turned off alone (`--no-skip=specialize`, `cull`, `order`, `copy`, `exact-front`,
//! `lights`: the per-tile lists of lights with a range). The runs of one
//! scene and backend alternate, three rounds, each round starting at the next
//! configuration; the median is printed. Every run's frames
//! are compared byte for byte with the defaults' (the skips are exact). A skip gains on a
//! scene where turning it off alone is slower than the defaults.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const CONFIGS: [(&str, Option<&str>); 8] = [
    ("defaults", None),
    ("--no-skip", Some("--no-skip")),
    ("specialize off", Some("--no-skip=specialize")),
    ("cull off", Some("--no-skip=cull")),
    ("order off", Some("--no-skip=order")),
    ("copy off", Some("--no-skip=copy")),
    ("exact-front off", Some("--no-skip=exact-front")),
    ("lights off", Some("--no-skip=lights")),
];

/// Wall seconds and peak resident KiB of one render into `out`.
fn run(script: &Path, backend: &str, flag: Option<&str>, out: &Path) -> (f64, i64) {
    let _ = std::fs::remove_dir_all(out);
    let mut command = Command::new(env!("CARGO_BIN_EXE_footlight"));
    command.arg("render").arg(script).args(["--backend", backend, "-q", "--out"]).arg(out);
    command.args(flag);
    let started = Instant::now();
    // Reaped by the wait4 below, which also gives its peak memory.
    #[allow(clippy::zombie_processes)]
    let child = command.spawn().expect("footlight starts");
    let (mut status, mut usage) = (0, unsafe { std::mem::zeroed::<libc::rusage>() });
    // SAFETY: wait4 on our own child, with valid pointers to locals.
    unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    let seconds = started.elapsed().as_secs_f64();
    assert!(libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0, "{command:?} failed");
    (seconds, usage.ru_maxrss)
}

fn frames(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    files.sort();
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).unwrap())).collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!("skips: run it with `cargo bench --bench skips`");
        return;
    }
    let quick = std::env::var_os("FOOTLIGHT_BENCH_QUICK").is_some();
    let rounds = if quick { 1 } else { 3 };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenes: &[&str] = if quick {
        &["bench_scene", "bench_geometry", "bench_many_lights"]
    } else {
        &[
            "bench_scene",
            "bench_one_light",
            "bench_overdraw",
            "bench_geometry",
            "demo",
            "bench_exact",
            "bench_overdraw_exact",
            "bench_many_lights",
        ]
    };
    println!("machine: {}", common::machine());
    let dir = tempfile::tempdir().unwrap();
    for backend in footlight::render::BackendChoice::built().iter().map(|b| b.name()) {
        println!(
            "\n{backend}: seconds (median of {rounds}), peak MiB; frames against the defaults'"
        );
        for scene in scenes {
            let script = root.join(format!("scripts/{scene}.rhai"));
            let mut times = vec![Vec::new(); CONFIGS.len()];
            let mut peaks = vec![0i64; CONFIGS.len()];
            let mut same = vec![true; CONFIGS.len()];
            for round in 0..rounds {
                // Each round starts at another configuration, so none is always first.
                let outs: Vec<PathBuf> =
                    (0..CONFIGS.len()).map(|k| dir.path().join(format!("config{k}"))).collect();
                for step in 0..CONFIGS.len() {
                    let k = (step + round) % CONFIGS.len();
                    let (s, peak) = run(&script, backend, CONFIGS[k].1, &outs[k]);
                    times[k].push(s);
                    peaks[k] = peaks[k].max(peak);
                }
                let reference = frames(&outs[0]);
                for k in 1..CONFIGS.len() {
                    let other = frames(&outs[k]);
                    same[k] &= reference.len() == other.len()
                        && reference
                            .iter()
                            .zip(&other)
                            .all(|(x, y)| x.0.file_name() == y.0.file_name() && x.1 == y.1);
                }
            }
            let base = median(times[0].clone());
            let cells: Vec<String> = CONFIGS
                .iter()
                .enumerate()
                .map(|(k, (name, _))| {
                    let t = median(times[k].clone());
                    let lo = times[k].iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = times[k].iter().copied().fold(0.0, f64::max);
                    let frames = if k == 0 {
                        ""
                    } else if same[k] {
                        ", same bytes"
                    } else {
                        ", FRAMES DIFFER"
                    };
                    format!(
                        "{name} {t:.2} s [{lo:.2}-{hi:.2}] ({:.2}x, {} MiB{frames})",
                        t / base,
                        peaks[k] / 1024
                    )
                })
                .collect();
            println!("{scene}: {}", cells.join(" | "));
        }
    }
}
