//! What building the per-tile light lists costs a frame, on the CPU where footlight builds
//! them, against the whole frame they serve: the bound on what a compute pass building
//! them on the GPU could save.
//!
//!     cargo bench --bench light_lists   (FOOTLIGHT_BENCH_LIGHTS=1000,10000: the counts)
//!
//! For each count of ranged point lights over a square (as scripts/bench_many_lights.rhai,
//! each range 0.6 or for 100,000 lights 0.15) and size, the median time of `tile_lists`
//! (the CPU build: every light's projected box, f64, then the flat lists), the bytes
//! written to the tile buffer, and, for each backend, the median frame (render and
//! readback, the lists built and written inside it) and the build's share of it.

mod common;

use std::path::Path;
use std::time::Instant;

use common::timing::median;
use footlight::render::{
    tile_lists, BackendChoice, GpuContext, GpuRenderer, Precision, ShaderSource, Skips,
};
use footlight::scene::{LightType, Scene};
use footlight::script::{load_scene, ScriptLimits};

/// A scene of `n` ranged lamps over a square, as scripts/bench_many_lights.rhai.
fn lamps(dir: &Path, n: usize, (width, height): (u32, u32)) -> Scene {
    let side = (n as f64).sqrt().ceil() as usize;
    let range = if n > 20_000 { 0.15 } else { 0.6 };
    let script = format!(
        "settings(#{{ width: {width}, height: {height}, ambient: rgb(0.02, 0.02, 0.03) }});
         camera(#{{ position: vec3(0, 14, 10), target: vec3(0, 0, 0) }});
         plane(#{{ size: 24 }});
         sphere(#{{ radius: 1, position: vec3(0, 1, 0) }});
         for k in 0..{n} {{
             let x = ((k % {side}).to_float() + 0.5) / {side}.0 * 20.0 - 10.0;
             let z = ((k / {side}).to_float() + 0.5) / {side}.0 * 20.0 - 10.0;
             point_light(#{{ position: vec3(x, 0.3, z), attenuation: vec3(1, 0, 4), range: {range} }});
         }}"
    );
    let path = dir.join(format!("lamps_{n}_{width}.rhai"));
    std::fs::write(&path, script).unwrap();
    let limits = ScriptLimits { max_operations: u64::MAX, ..ScriptLimits::default() };
    load_scene(&path, &limits).unwrap().scene
}

/// Median milliseconds of `f` over `rounds` calls.
fn time_ms(rounds: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..rounds)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!("light_lists: run it with `cargo bench --bench light_lists`");
        return;
    }
    let counts: Vec<usize> = std::env::var("FOOTLIGHT_BENCH_LIGHTS")
        .unwrap_or_else(|_| "1000,10000,100000".into())
        .split(',')
        .map(|s| s.trim().parse().expect("a count of lights"))
        .collect();
    println!("machine: {}", common::machine());
    let dir = tempfile::tempdir().unwrap();
    let contexts: Vec<(&str, GpuContext)> = BackendChoice::built()
        .into_iter()
        .map(|b| (b.name(), GpuContext::new(b).expect("an adapter")))
        .collect();
    for (name, ctx) in &contexts {
        println!("{name}: {}", ctx.describe());
    }
    for size in [(640, 360), (1920, 1080)] {
        for &n in &counts {
            let scene = lamps(dir.path(), n, size);
            let frame = scene.frame(0).unwrap();
            let local: Vec<_> = frame
                .lights
                .iter()
                .filter(|l| l.kind != LightType::Directional)
                .enumerate()
                .map(|(k, l)| (k as u32, l))
                .collect();
            let mut bytes = 0;
            let build = time_ms(9, || {
                let (_, lists) = tile_lists(&local, &frame.camera, size, None);
                bytes = lists.len() * 4;
            });
            let mut line = format!(
                "{n:>6} lights {}x{}: CPU build {build:.2} ms, {:.1} KiB of lists",
                size.0,
                size.1,
                bytes as f64 / 1024.0
            );
            for (name, ctx) in &contexts {
                let shader = ShaderSource::builtin();
                let mut renderer = GpuRenderer::with_precision(
                    ctx.clone(),
                    &scene,
                    &shader,
                    Skips::default(),
                    Precision::Float,
                )
                .unwrap();
                renderer.render(&scene, &frame).unwrap();
                let ms = time_ms(3, || {
                    renderer.render(&scene, &frame).unwrap();
                });
                line += &format!(" | {name} frame {ms:.1} ms, build {:.1}%", 100.0 * build / ms);
            }
            println!("{line}");
        }
    }
}
