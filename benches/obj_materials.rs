//! What per-face materials and the file format cost: a flat grid of triangles as OBJ with
//! one material, against the same grid with a `usemtl` before every face (8 materials in
//! turn, as exporters write per-face materials), and the same grid as glTF (`.gltf` + `.bin`)
//! with one primitive, and (for grids up to 100k triangles, whose JSON stays near 15 MB)
//! with a primitive per face, 8 materials in turn. Each is loaded and drawn as a whole
//! `footlight render --frame 0` at 320x180 (the release binary), on Vulkan and on GL.
//!
//!     cargo bench --bench obj_materials   (FOOTLIGHT_BENCH_ROUNDS=N, default 3;
//!                                          FOOTLIGHT_BENCH_OBJ_SIDES=224,707: grids of
//!                                          n x n quads, 2 n^2 triangles)
//!
//! For each grid: the median wall time and the median peak resident memory (`wait4`'s
//! `ru_maxrss`) of each variant, the variants taking turns round by round; per-face against
//! one material, and glTF against OBJ. The files are written under target/bench_obj/.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};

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
    framing_script(dir, &name, &format!("mesh(\"{name}.obj\")"))
}

/// A script that loads the grid with `load` and looks at it from above.
fn framing_script(dir: &Path, name: &str, load: &str) -> PathBuf {
    let script = dir.join(format!("{name}.rhai"));
    std::fs::write(
        &script,
        format!(
            "camera(#{{ position: vec3(0, 1.2, 1.2), target: vec3(0, 0, 0) }});\n\
             {load};\ndirectional_light(#{{ direction: vec3(-1, -2, -1) }});\n"
        ),
    )
    .unwrap();
    script
}

/// The same grid as a `.gltf` with its `.bin`: one primitive, or one per face with 8
/// materials in turn (each face its own indices accessor, as a per-face export would be).
fn write_gltf_grid(dir: &Path, side: usize, per_face: bool) -> PathBuf {
    let name = format!("gltf_{side}_{}", if per_face { "per_face" } else { "one" });
    let n = side + 1;
    let mut bin = Vec::with_capacity(n * n * 24 + side * side * 24);
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (i as f32 / side as f32 - 0.5, j as f32 / side as f32 - 0.5);
            [x, 0.0, z].iter().for_each(|c| bin.extend_from_slice(&c.to_le_bytes()));
        }
    }
    for _ in 0..n * n {
        [0f32, 1.0, 0.0].iter().for_each(|c| bin.extend_from_slice(&c.to_le_bytes()));
    }
    let index_start = bin.len();
    for j in 0..side {
        for i in 0..side {
            let a = (j * n + i) as u32;
            let (b, c) = (a + 1, a + n as u32);
            for v in [a, c, b, b, c, c + 1] {
                bin.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    std::fs::write(dir.join(format!("{name}.bin")), &bin).unwrap();
    let faces = 2 * side * side;
    let (accessors, primitives) = if per_face {
        let accessors: Vec<String> = (0..faces)
            .map(|f| format!(r#"{{"bufferView":1,"byteOffset":{},"componentType":5125,"count":3,"type":"SCALAR"}}"#, f * 12))
            .collect();
        let primitives: Vec<String> = (0..faces)
            .map(|f| {
                format!(
                    r#"{{"attributes":{{"POSITION":0,"NORMAL":1}},"indices":{},"material":{}}}"#,
                    f + 2,
                    f % 8
                )
            })
            .collect();
        (accessors.join(","), primitives.join(","))
    } else {
        (
            format!(
                r#"{{"bufferView":1,"componentType":5125,"count":{},"type":"SCALAR"}}"#,
                faces * 3
            ),
            r#"{"attributes":{"POSITION":0,"NORMAL":1},"indices":2,"material":0}"#.to_string(),
        )
    };
    let materials: Vec<String> = (0..8)
        .map(|m| format!(r#"{{"pbrMetallicRoughness":{{"baseColorFactor":[{:.2},0.5,0.5,1],"metallicFactor":0,"roughnessFactor":0.6}}}}"#, 0.1 * m as f64 + 0.1))
        .collect();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{primitives}]}}],"materials":[{materials}],
"buffers":[{{"byteLength":{len},"uri":"{name}.bin"}}],
"bufferViews":[{{"buffer":0,"byteLength":{index_start}}},{{"buffer":0,"byteOffset":{index_start},"byteLength":{ilen}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{count},"type":"VEC3","min":[-0.5,0,-0.5],"max":[0.5,0,0.5]}},
{{"bufferView":0,"byteOffset":{nstart},"componentType":5126,"count":{count},"type":"VEC3"}},{accessors}]}}"#,
        materials = materials.join(","),
        len = bin.len(),
        ilen = bin.len() - index_start,
        count = n * n,
        nstart = n * n * 12,
    );
    std::fs::write(dir.join(format!("{name}.gltf")), json).unwrap();
    framing_script(dir, &name, &format!("gltf(\"{name}.gltf\")"))
}

/// Seconds and peak resident memory (MiB) of `footlight render SCRIPT --frame 0`.
fn render_first_frame(script: &Path, backend: &str, out: &Path) -> (f64, f64) {
    let args = ["--frame", "0", "--width", "320", "--height", "180", "--out"];
    let mut args: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    args.push(out.as_os_str());
    common::timing::render_with_peak(script, backend, &args)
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
        let mut variants = vec![
            ("OBJ, one material", write_grid(&dir, side, false)),
            ("OBJ, a material per face", write_grid(&dir, side, true)),
            ("glTF, one primitive", write_gltf_grid(&dir, side, false)),
        ];
        if side <= 300 {
            variants.push(("glTF, a primitive per face", write_gltf_grid(&dir, side, true)));
        }
        for backend in ["vulkan", "gl"] {
            let mut figures = vec![(Vec::new(), Vec::new()); variants.len()];
            for round in 0..rounds {
                for k in 0..variants.len() {
                    let v = (k + round) % variants.len();
                    let (seconds, mib) = render_first_frame(&variants[v].1, backend, &out);
                    figures[v].0.push(seconds);
                    figures[v].1.push(mib);
                }
            }
            let figures: Vec<(f64, f64)> =
                figures.into_iter().map(|(t, m)| (median(t), median(m))).collect();
            println!(
                "{backend}: {} triangles, first frame of a whole render (median of {rounds}):",
                2 * side * side
            );
            for (k, (what, _)) in variants.iter().enumerate() {
                let (t, m) = figures[k];
                let (t1, m1) = figures[0];
                println!("  {what}: {t:.2} s {m:.0} MiB ({:.2}x the time, {:.2}x the memory of OBJ with one material)", t / t1, m / m1);
            }
            if let Some(&(tp, mp)) = figures.get(3) {
                let (tg, mg) = figures[2];
                println!("  glTF per face against glTF one primitive: {:.2}x the time, {:.2}x the memory", tp / tg, mp / mg);
            }
        }
    }
}
