//! What shadows cost: the bench scene against the same scene with its directional and spot
//! lights casting shadows (scripts/bench_shadows.rhai, default settings: the hard filter),
//! that scene with PCF, and that scene with its maps drawn again every frame
//! (`--no-skip=shadows`), 48 frames at 640x360, on Vulkan and on GL.
//!
//!     cargo bench --bench shadows      (FOOTLIGHT_BENCH_ROUNDS=N: rounds, default 7)
//!
//! The bench scene's casting lights and objects never move (only the two point lights do,
//! and they cast none), so by default the maps are drawn in the first frame only; the last
//! variant shows what each frame would cost without that skip. Three figures for each,
//! the variants alternating round by round, medians: the renderer alone in this process
//! (ms a frame), its CPU time, and a whole `footlight render` (the release binary).

mod common;

use std::path::Path;

use footlight::render::gpu::{BackendChoice, GpuContext, GpuRenderer, ShaderSource, Skips};
use footlight::script::{load_scene, ScriptLimits};

use common::timing::{median, process, render_all, script};

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(7);
    println!("machine: {}", common::machine());
    let plain = script("bench_scene.rhai");
    let shadowed = script("bench_shadows.rhai");
    let pcf = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_shadows_pcf.rhai");
    let text = std::fs::read_to_string(&shadowed).unwrap();
    let with_pcf =
        text.replace("cast_shadows: true,", "cast_shadows: true, shadow_filter: \"pcf\",");
    assert_ne!(text, with_pcf, "the lights are where this bench expects them");
    std::fs::write(&pcf, with_pcf).unwrap();
    let scripts = [&plain, &shadowed, &pcf, &shadowed];
    let redraw = Skips { shadow_maps: false, ..Skips::default() };
    let skips = [Skips::default(), Skips::default(), Skips::default(), redraw];
    let extra: [&[&str]; 4] = [&[], &[], &[], &["--no-skip=shadows"]];
    let labels = ["no shadows", "shadows (hard)", "shadows (PCF)", "hard, maps drawn every frame"];
    for (backend, name) in [(BackendChoice::Vulkan, "vulkan"), (BackendChoice::Gl, "gl")] {
        let limits = ScriptLimits::default();
        let scenes = scripts.map(|s| load_scene(s, &limits).unwrap().scene);
        let ctx = GpuContext::new(backend).expect("an adapter");
        let adapter = ctx.describe();
        let mut renderers: Vec<GpuRenderer> = scenes
            .iter()
            .zip(skips)
            .map(|(s, k)| {
                GpuRenderer::with_skips(ctx.clone(), s, &ShaderSource::builtin(), k).unwrap()
            })
            .collect();
        // One warm-up pass each: the first draws compile the shaders.
        for (r, s) in renderers.iter_mut().zip(&scenes) {
            r.render(s, &s.frame(0).unwrap()).unwrap();
        }
        let n = scripts.len();
        let mut render = vec![Vec::new(); n];
        let mut cpu = vec![Vec::new(); n];
        let mut whole = vec![Vec::new(); n];
        for round in 0..rounds {
            // Each round starts with the next variant, so none always goes first.
            for k in (0..n).map(|i| (i + round) % n) {
                let (wall, used) = render_all(&mut renderers[k], &scenes[k]);
                render[k].push(wall);
                cpu[k].push(used);
                whole[k].push(process(scripts[k], name, extra[k]));
            }
        }
        let [render, cpu, whole] =
            [render, cpu, whole].map(|v| v.into_iter().map(median).collect::<Vec<_>>());
        println!(
            "bench scene, 48 frames at 640x360, {adapter}, median of {rounds} alternating rounds:"
        );
        for k in 0..n {
            println!(
                "  {:<30} render {:>5.1} ms/frame ({:.3}x), CPU time {:>5.1} ms/frame ({:.3}x), \
                 whole process {:.2} s ({:.3}x)",
                labels[k],
                render[k],
                render[k] / render[0],
                cpu[k],
                cpu[k] / cpu[0],
                whole[k],
                whole[k] / whole[0]
            );
        }
    }
}
