//! What a skin costs a frame: a vertical grid of triangles bent at its middle by a
//! two-joint skin whose upper joint a glTF clip turns, against the same grid and clip
//! with the grid's node a child of that joint (moved whole, unskinned). Both are glTF
//! files written here (target/bench_skinning/), 48 frames at 320x180.
//!
//!     cargo bench --bench skinning   (FOOTLIGHT_BENCH_ROUNDS=N, default 3;
//!                                     FOOTLIGHT_BENCH_SKIN_SIDES=100,300: grids of
//!                                     n x n quads, 2 n^2 triangles, (n+1)^2 vertices)
//!
//! For each grid and backend: milliseconds a frame in this process, each frame evaluated
//! (where the skin poses the mesh) and rendered, the frames' readback included; and the
//! whole `footlight render` of the 48 frames (PNG encoding and writing included). Then the
//! peak memory of the skinned grid looping its clip over 100 and over 1,000 frames.

mod common;

use std::path::{Path, PathBuf};
use std::time::Instant;

use common::timing::median;
use footlight::render::{BackendChoice, GpuContext, GpuRenderer, ShaderSource};
use footlight::scene::Scene;
use footlight::script::{load_scene, ScriptLimits};

/// The grid's vertices (x in [-0.5, 0.5], y in [0, 2], facing +Z), its normals, its
/// triangles, and each vertex's weight on the upper joint (a smooth step around y = 1).
fn grid(side: usize) -> (Vec<[f32; 3]>, Vec<u32>, Vec<f32>) {
    let n = side + 1;
    let mut positions = Vec::with_capacity(n * n);
    let mut upper = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f32 / side as f32 - 0.5, 2.0 * j as f32 / side as f32);
            positions.push([x, y, 0.0]);
            let s = ((y - 0.8) / 0.4).clamp(0.0, 1.0);
            upper.push(s * s * (3.0 - 2.0 * s));
        }
    }
    let mut indices = Vec::with_capacity(side * side * 6);
    for j in 0..side {
        for i in 0..side {
            let a = (j * n + i) as u32;
            let (b, c) = (a + 1, a + n as u32);
            indices.extend_from_slice(&[a, b, c, b, c + 1, c]);
        }
    }
    (positions, indices, upper)
}

fn push_f32s(bin: &mut Vec<u8>, values: impl IntoIterator<Item = f32>) {
    values.into_iter().for_each(|v| bin.extend_from_slice(&v.to_le_bytes()));
}

/// Writes the grid as glTF, skinned or moved whole, and the script that renders it;
/// returns the script.
fn write_variant(dir: &Path, side: usize, skinned: bool, frames: u32) -> PathBuf {
    let name = format!("grid_{side}_{}", if skinned { "skinned" } else { "rigid" });
    let (positions, indices, upper) = grid(side);
    let count = positions.len();
    let mut bin = Vec::new();
    push_f32s(&mut bin, positions.iter().flatten().copied());
    push_f32s(&mut bin, (0..count).flat_map(|_| [0.0, 0.0, 1.0]));
    let index_at = bin.len();
    indices.iter().for_each(|i| bin.extend_from_slice(&i.to_le_bytes()));
    let joints_at = bin.len();
    (0..count).for_each(|_| bin.extend_from_slice(&[0u8, 1, 0, 0]));
    let weights_at = bin.len();
    push_f32s(&mut bin, upper.iter().flat_map(|&u| [1.0 - u, u, 0.0, 0.0]));
    let ibm_at = bin.len();
    let identity = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    push_f32s(&mut bin, identity.iter().copied().chain([0.0, 0.0, 0.0, 1.0]));
    push_f32s(&mut bin, identity.iter().copied().chain([0.0, -1.0, 0.0, 1.0]));
    let clip_at = bin.len();
    push_f32s(&mut bin, [0.0, 1.0, 2.0]);
    let half = (30f32).to_radians();
    push_f32s(&mut bin, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, half.sin(), half.cos()]);
    push_f32s(&mut bin, [0.0, 0.0, 0.0, 1.0]);
    std::fs::write(dir.join(format!("{name}.bin")), &bin).unwrap();
    let view = |offset: usize, end: usize| {
        format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{}}}"#, end - offset)
    };
    let views = [
        view(0, index_at),
        view(index_at, joints_at),
        view(joints_at, weights_at),
        view(weights_at, ibm_at),
        view(ibm_at, clip_at),
        view(clip_at, bin.len()),
    ]
    .join(",");
    let (attributes, nodes, scene_nodes, skins) = match skinned {
        true => (
            r#""POSITION":0,"NORMAL":1,"JOINTS_0":3,"WEIGHTS_0":4"#,
            r#"{"children":[1]},{"translation":[0,1,0]},{"mesh":0,"skin":0}"#,
            "[0,2]",
            r#","skins":[{"joints":[0,1],"inverseBindMatrices":5}]"#,
        ),
        false => (
            r#""POSITION":0,"NORMAL":1"#,
            r#"{"children":[1]},{"translation":[0,1,0],"children":[2]},{"mesh":0,"translation":[0,-1,0]}"#,
            "[0]",
            "",
        ),
    };
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":{scene_nodes}}}],"nodes":[{nodes}]{skins},
"meshes":[{{"primitives":[{{"attributes":{{{attributes}}},"indices":2}}]}}],
"animations":[{{"channels":[{{"sampler":0,"target":{{"node":1,"path":"rotation"}}}}],"samplers":[{{"input":6,"output":7,"interpolation":"LINEAR"}}]}}],
"buffers":[{{"byteLength":{len},"uri":"{name}.bin"}}],
"bufferViews":[{views}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{count},"type":"VEC3","min":[-0.5,0,0],"max":[0.5,2,0]}},
{{"bufferView":0,"byteOffset":{normals_at},"componentType":5126,"count":{count},"type":"VEC3"}},
{{"bufferView":1,"componentType":5125,"count":{index_count},"type":"SCALAR"}},
{{"bufferView":2,"componentType":5121,"count":{count},"type":"VEC4"}},
{{"bufferView":3,"componentType":5126,"count":{count},"type":"VEC4"}},
{{"bufferView":4,"componentType":5126,"count":2,"type":"MAT4"}},
{{"bufferView":5,"componentType":5126,"count":3,"type":"SCALAR","min":[0],"max":[2]}},
{{"bufferView":5,"byteOffset":12,"componentType":5126,"count":3,"type":"VEC4"}}]}}"#,
        len = bin.len(),
        normals_at = count * 12,
        index_count = indices.len(),
    );
    std::fs::write(dir.join(format!("{name}.gltf")), json).unwrap();
    let script = dir.join(format!("{name}_{frames}.rhai"));
    std::fs::write(
        &script,
        format!(
            "settings(#{{ width: 320, height: 180, frames: {frames} }});\n\
             gltf(\"{name}.gltf\", #{{ repeat: true }});\n\
             camera(#{{ position: vec3(0, 1, 3.5), target: vec3(0, 1, 0) }});\n\
             directional_light(#{{ direction: vec3(-1, -1, -2) }});\n"
        ),
    )
    .unwrap();
    script
}

/// Milliseconds a frame: every frame evaluated (posed) and rendered, in this process.
fn in_process(renderer: &mut GpuRenderer, scene: &Scene) -> f64 {
    let started = Instant::now();
    let n = scene.frame_count();
    for i in 0..n {
        let state = scene.frame(i).expect("the frame evaluates");
        renderer.render(scene, &state).expect("the frame renders");
    }
    started.elapsed().as_secs_f64() * 1e3 / n as f64
}

/// Seconds and peak resident memory (MiB) of a whole `footlight render`.
fn whole_render(script: &Path, backend: &str) -> (f64, f64) {
    let out = std::env::temp_dir().join("footlight-bench-skinning");
    let _ = std::fs::remove_dir_all(&out);
    let args = [std::ffi::OsStr::new("--out"), out.as_os_str()];
    common::timing::render_with_peak(script, backend, &args)
}

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(3);
    let sides: Vec<usize> = std::env::var("FOOTLIGHT_BENCH_SKIN_SIDES")
        .unwrap_or_else(|_| "100,300".into())
        .split(',')
        .map(|s| s.trim().parse().expect("FOOTLIGHT_BENCH_SKIN_SIDES: whole numbers"))
        .collect();
    println!("machine: {}", common::machine());
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_skinning");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("footlight.toml"), "").unwrap();
    for side in &sides {
        let scripts = [write_variant(&dir, *side, false, 48), write_variant(&dir, *side, true, 48)];
        let scenes: Vec<Scene> = scripts
            .iter()
            .map(|s| load_scene(s, &ScriptLimits::default()).unwrap().scene)
            .collect();
        for (backend, name) in BackendChoice::built().into_iter().map(|b| (b, b.name())) {
            let ctx = GpuContext::new(backend).expect("an adapter");
            let mut renderers: Vec<GpuRenderer> = scenes
                .iter()
                .map(|s| GpuRenderer::new(ctx.clone(), s, &ShaderSource::builtin()).unwrap())
                .collect();
            for (r, s) in renderers.iter_mut().zip(&scenes) {
                r.render(s, &s.frame(0).unwrap()).unwrap();
            }
            let (mut frame_ms, mut whole) = ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
            for round in 0..rounds {
                for k in [round % 2, 1 - round % 2] {
                    frame_ms[k].push(in_process(&mut renderers[k], &scenes[k]));
                    whole[k].push(whole_render(&scripts[k], name).0);
                }
            }
            let [rigid, skinned] = frame_ms.map(median);
            let [rigid_s, skinned_s] = whole.map(median);
            println!(
                "{}: {} triangles, {} vertices, 48 frames at 320x180, median of {rounds}:",
                ctx.describe(),
                2 * side * side,
                (side + 1) * (side + 1)
            );
            println!(
                "  moved whole: {rigid:.1} ms/frame, whole render {rigid_s:.2} s\n  skinned:     \
                 {skinned:.1} ms/frame ({:.2}x), whole render {skinned_s:.2} s ({:.2}x)",
                skinned / rigid,
                skinned_s / rigid_s
            );
        }
    }
    let side = *sides.last().unwrap_or(&100);
    for backend in footlight::render::BackendChoice::built().iter().map(|b| b.name()) {
        let peaks: Vec<(u32, f64)> = [100, 1000]
            .iter()
            .map(|&frames| {
                (frames, whole_render(&write_variant(&dir, side, true, frames), backend).1)
            })
            .collect();
        println!(
            "{backend}: skinned grid of side {side} looping its clip: peak memory {:.1} MiB over \
             {} frames, {:.1} MiB over {} frames",
            peaks[0].1, peaks[0].0, peaks[1].1, peaks[1].0
        );
    }
}
