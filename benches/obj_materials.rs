//! What per-face materials cost an OBJ: a flat grid of triangles with one material, against
//! the same grid with a `usemtl` before every face (8 materials in turn, as exporters write
//! per-face materials), loaded and drawn as a whole `footlight render --frame 0` at 320x180
//! (the release binary), on Vulkan and on GL.
//!
//!     cargo bench --bench obj_materials   (FOOTLIGHT_BENCH_ROUNDS=N, default 3;
//!                                          FOOTLIGHT_BENCH_OBJ_SIDES=224,707: grids of
//!                                          n x n quads, 2 n^2 triangles)
//!
//! For each grid: the median wall time and the median peak resident memory (`wait4`'s
//! `ru_maxrss`) of each variant, the variants alternating round by round, and per-face
//! against one material. The files are written under target/bench_obj/.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use common::timing::median;

/// Writes the grid of `side` x `side` quads, with one material or one per face, and a
/// script that frames it; returns the script.
fn write_grid(dir: &Path, side: usize, per_face: bool) -> PathBuf {
    let name = format!("grid_{side}_{}", if per_face { "per_face" } else { "one" });
    let mut obj =
        std::io::BufWriter::new(std::fs::File::create(dir.join(format!("{name}.obj"))).unwrap());
    writeln!(obj, "mtllib grid.mtl").unwrap();
    for j in 0..=side {
        for i in 0..=side {
            let (x, z) = (i as f64 / side as f64 - 0.5, j as f64 / side as f64 - 0.5);
            writeln!(obj, "v {x:.6} 0 {z:.6}").unwrap();
        }
    }
    writeln!(obj, "vn 0 1 0").unwrap();
    if !per_face {
        writeln!(obj, "usemtl m0").unwrap();
    }
    let mut face = 0;
    for j in 0..side {
        for i in 0..side {
            let a = j * (side + 1) + i + 1;
            let (b, c) = (a + 1, a + side + 1);
            for [p, q, r] in [[a, c, b], [b, c, c + 1]] {
                if per_face {
                    writeln!(obj, "usemtl m{}", face % 8).unwrap();
                    face += 1;
                }
                writeln!(obj, "f {p}//1 {q}//1 {r}//1").unwrap();
            }
        }
    }
    obj.flush().unwrap();
    let mtl: String = (0..8)
        .map(|m| {
            format!("newmtl m{m}\nKd {:.2} 0.5 0.5\nKs 0.2 0.2 0.2\nNs 20\n", 0.1 * m as f64 + 0.1)
        })
        .collect();
    std::fs::write(dir.join("grid.mtl"), mtl).unwrap();
    let script = dir.join(format!("{name}.rhai"));
    std::fs::write(
        &script,
        format!(
            "camera(#{{ position: vec3(0, 1.2, 1.2), target: vec3(0, 0, 0) }});\n\
             mesh(\"{name}.obj\");\ndirectional_light(#{{ direction: vec3(-1, -2, -1) }});\n"
        ),
    )
    .unwrap();
    script
}

/// Seconds and peak resident memory (MiB) of `footlight render SCRIPT --frame 0`.
fn render_first_frame(script: &Path, backend: &str, out: &Path) -> (f64, f64) {
    let started = Instant::now();
    let (exited, peak_kib) = common::peak::run_with_peak_kib(
        Command::new(env!("CARGO_BIN_EXE_footlight"))
            .arg("render")
            .arg(script)
            .args(["--backend", backend, "-q", "--frame", "0", "--width", "320", "--height", "180"])
            .arg("--out")
            .arg(out),
    );
    assert!(exited.is_ok(), "{} failed ({exited:?})", script.display());
    (started.elapsed().as_secs_f64(), peak_kib as f64 / 1024.0)
}

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(3);
    let sides: Vec<usize> = std::env::var("FOOTLIGHT_BENCH_OBJ_SIDES")
        .unwrap_or_else(|_| "224,707".into())
        .split(',')
        .map(|s| s.trim().parse().expect("FOOTLIGHT_BENCH_OBJ_SIDES: whole numbers"))
        .collect();
    println!("machine: {}", common::machine());
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_obj");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("footlight.toml"), "").unwrap();
    let out = std::env::temp_dir().join("footlight-bench-obj");
    for side in sides {
        let scripts = [write_grid(&dir, side, false), write_grid(&dir, side, true)];
        for backend in ["vulkan", "gl"] {
            let mut figures = [(Vec::new(), Vec::new()), (Vec::new(), Vec::new())];
            for round in 0..rounds {
                for k in 0..2 {
                    let v = (k + round) % 2;
                    let (seconds, mib) = render_first_frame(&scripts[v], backend, &out);
                    figures[v].0.push(seconds);
                    figures[v].1.push(mib);
                }
            }
            let [(t1, m1), (tp, mp)] = figures.map(|(t, m)| (median(t), median(m)));
            println!(
                "{backend}: {} triangles, first frame of a whole render (median of {rounds}): \
                 one material {t1:.2} s {m1:.0} MiB; a material per face {tp:.2} s {mp:.0} MiB \
                 ({:.2}x the time, {:.2}x the memory)",
                2 * side * side,
                tp / t1,
                mp / m1
            );
        }
    }
}
