//! What per-face materials and the file format cost: a flat grid of triangles as OBJ with
//! one material, against the same grid with a `usemtl` before every face (8 materials in
//! turn, as exporters write per-face materials), and the same grid as glTF (`.gltf` + `.bin`)
//! with one primitive, with a primitive per material (8 materials in turn face by face, each
//! primitive's indices every eighth face over the shared vertices), and (for grids up to
//! 100k triangles, whose JSON stays near 15 MB) with a primitive per face, 8 materials in
//! turn, with the time the `gltf` crate takes to parse that JSON alone. Each is loaded and drawn as a whole
//! `footlight render --frame 0` at 320x180 (the release binary), on Vulkan and on GL.
//!
//!     cargo bench --bench obj_materials   (FOOTLIGHT_BENCH_ROUNDS=N, default 3;
//!                                          FOOTLIGHT_BENCH_OBJ_SIDES=224,707: grids of
//!                                          n x n quads, 2 n^2 triangles;
//!                                          FOOTLIGHT_BENCH_BASELINE=BINARY: the OBJ
//!                                          variants also rendered by another footlight
//!                                          build, an earlier commit's release binary,
//!                                          in the same rounds)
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

/// How the glTF grid's triangles are given their materials.
#[derive(Clone, Copy, PartialEq)]
enum Layout {
    /// One primitive, one material.
    One,
    /// A primitive per material, 8 materials in turn face by face: each primitive's indices
    /// every eighth face of the grid, over the one shared vertex buffer (how an exporter
    /// writes a mesh whose faces change material at every face).
    PerMaterial,
    /// A primitive per face, 8 materials in turn (each face its own indices accessor).
    PerFace,
}

/// The index accessors (after the two vertex ones) and the primitives of a grid of `faces`
/// triangles laid out as `layout` says, `counts` faces in each material's group, as JSON
/// list items.
fn index_accessors(layout: Layout, counts: &[usize], faces: usize) -> (String, String) {
    if layout == Layout::PerMaterial {
        let mut offset = 0;
        let accessors: Vec<String> = counts
            .iter()
            .map(|&c| {
                let a = format!(r#"{{"bufferView":1,"byteOffset":{offset},"componentType":5125,"count":{},"type":"SCALAR"}}"#, 3 * c);
                offset += 12 * c;
                a
            })
            .collect();
        let primitives: Vec<String> = (0..8)
            .map(|m| {
                format!(
                    r#"{{"attributes":{{"POSITION":0,"NORMAL":1}},"indices":{},"material":{m}}}"#,
                    m + 2
                )
            })
            .collect();
        (accessors.join(","), primitives.join(","))
    } else if layout == Layout::PerFace {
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
    }
}

/// The same grid as a `.gltf` with its `.bin`, laid out as `layout` says.
fn write_gltf_grid(dir: &Path, side: usize, layout: Layout) -> PathBuf {
    let kind = match layout {
        Layout::One => "one",
        Layout::PerMaterial => "per_material",
        Layout::PerFace => "per_face",
    };
    let name = format!("gltf_{side}_{kind}");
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
    // The faces in file order, or (a primitive per material) grouped by material.
    let mut faces_of: Vec<Vec<[u32; 3]>> = vec![Vec::new(); 8];
    let mut face = 0;
    for j in 0..side {
        for i in 0..side {
            let a = (j * n + i) as u32;
            let (b, c) = (a + 1, a + n as u32);
            for f in [[a, c, b], [b, c, c + 1]] {
                let group = if layout == Layout::PerMaterial { face % 8 } else { 0 };
                faces_of[group].push(f);
                face += 1;
            }
        }
    }
    let mut counts = Vec::new();
    for faces in &faces_of {
        counts.push(faces.len());
        for v in faces.iter().flatten() {
            bin.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(dir.join(format!("{name}.bin")), &bin).unwrap();
    let faces = 2 * side * side;
    let (accessors, primitives) = index_accessors(layout, &counts, faces);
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
fn render_first_frame(variant: &Variant, backend: &str, out: &Path) -> (f64, f64) {
    let args = ["--frame", "0", "--width", "320", "--height", "180", "--out"];
    let mut args: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    args.push(out.as_os_str());
    common::timing::render_with_peak_by(&variant.binary, &variant.script, backend, &args)
}

/// One file rendered by one build of footlight.
struct Variant {
    what: String,
    script: PathBuf,
    binary: PathBuf,
}

/// Seconds (median of `rounds`) the `gltf` crate takes to parse the JSON of `path` into its
/// document, without validation: what any reader built on it pays for that file.
fn json_parse_seconds(path: &Path, rounds: usize) -> f64 {
    let bytes = std::fs::read(path).unwrap();
    let times = (0..rounds)
        .map(|_| {
            let start = std::time::Instant::now();
            let parsed = gltf::Gltf::from_slice_without_validation(&bytes).unwrap();
            let seconds = start.elapsed().as_secs_f64();
            drop(parsed);
            seconds
        })
        .collect();
    median(times)
}

const OBJ_ONE: &str = "OBJ, one material";
const GLTF_ONE: &str = "glTF, one primitive";
const GLTF_PER_MATERIAL: &str = "glTF, a primitive per material";
const GLTF_PER_FACE: &str = "glTF, a primitive per face";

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
        let this = PathBuf::from(env!("CARGO_BIN_EXE_footlight"));
        let variant = |what: &str, script: PathBuf| Variant {
            what: what.to_string(),
            script,
            binary: this.clone(),
        };
        let mut variants = vec![
            variant(OBJ_ONE, write_grid(&dir, side, false)),
            variant("OBJ, a material per face", write_grid(&dir, side, true)),
            variant(GLTF_ONE, write_gltf_grid(&dir, side, Layout::One)),
            variant(GLTF_PER_MATERIAL, write_gltf_grid(&dir, side, Layout::PerMaterial)),
        ];
        if side <= 300 {
            variants.push(variant(GLTF_PER_FACE, write_gltf_grid(&dir, side, Layout::PerFace)));
        }
        if let Some(baseline) = std::env::var_os("FOOTLIGHT_BENCH_BASELINE") {
            for k in 0..2 {
                variants.push(Variant {
                    what: format!("{}, by the baseline binary", variants[k].what),
                    script: variants[k].script.clone(),
                    binary: PathBuf::from(&baseline),
                });
            }
        }
        for backend in footlight::render::BackendChoice::built().iter().map(|b| b.name()) {
            let mut figures = vec![(Vec::new(), Vec::new()); variants.len()];
            for round in 0..rounds {
                for k in 0..variants.len() {
                    let v = (k + round) % variants.len();
                    let (seconds, mib) = render_first_frame(&variants[v], backend, &out);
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
            let of = |what: &str| variants.iter().position(|v| v.what == what).map(|k| figures[k]);
            let (t1, m1) = figures[0];
            for (variant, &(t, m)) in variants.iter().zip(&figures) {
                println!("  {}: {t:.2} s {m:.0} MiB ({:.2}x the time, {:.2}x the memory of OBJ with one material)", variant.what, t / t1, m / m1);
            }
            let (tg, mg) = of(GLTF_ONE).expect("one primitive");
            for (what, name) in [
                (GLTF_PER_MATERIAL, "a primitive per material"),
                (GLTF_PER_FACE, "a primitive per face"),
            ] {
                if let Some((t, m)) = of(what) {
                    println!(
                        "  glTF, {name}, against one primitive: {:.2}x the time, {:.2}x the memory",
                        t / tg,
                        m / mg
                    );
                }
            }
            if let Some(per_face) = variants.iter().find(|v| v.what == GLTF_PER_FACE) {
                let json = json_parse_seconds(&per_face.script.with_extension("gltf"), rounds);
                println!("  of which the gltf crate's JSON parse alone: {json:.3} s ({:.2}x the whole render of one primitive)", json / tg);
            }
        }
    }
}
