//! A shader against the built-in one, on one script: the renderer alone (ms a frame) and
//! its CPU time, the two alternating round by round, medians, on Vulkan and on GL. For
//! measuring a change to shaders/phong.wgsl before making it:
//!
//!     FOOTLIGHT_AB_SHADER=changed.wgsl FOOTLIGHT_AB_SCRIPT=scripts/bench_exact.rhai \
//!         cargo bench --bench shader_ab      (FOOTLIGHT_BENCH_ROUNDS=N, default 9)
//!
//! The frames of the two are compared too: the bench says whether they are byte-identical.

mod common;

use std::path::PathBuf;

use footlight::render::{BackendChoice, GpuContext, GpuRenderer, ShaderSource};
use footlight::script::{load_scene, ScriptLimits};

use common::timing::{median, render_all};

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(9);
    let shader = PathBuf::from(
        std::env::var("FOOTLIGHT_AB_SHADER")
            .expect("FOOTLIGHT_AB_SHADER names the WGSL file to time against the built-in shader"),
    );
    let script = PathBuf::from(
        std::env::var("FOOTLIGHT_AB_SCRIPT").unwrap_or_else(|_| "scripts/bench_exact.rhai".into()),
    );
    println!("machine: {}", common::machine());
    let scene = load_scene(&script, &ScriptLimits::default()).unwrap().scene;
    let changed = ShaderSource::from_file(&shader).unwrap();
    for backend in BackendChoice::built() {
        let ctx = GpuContext::new(backend).expect("an adapter");
        let mut renderers = [
            GpuRenderer::new(ctx.clone(), &scene, &ShaderSource::builtin()).unwrap(),
            GpuRenderer::new(ctx.clone(), &scene, &changed).unwrap(),
        ];
        let mut same = true;
        for i in 0..scene.frame_count() {
            let state = scene.frame(i).unwrap();
            let [a, b] = &mut renderers;
            let (fa, fb) = (a.render(&scene, &state).unwrap(), b.render(&scene, &state).unwrap());
            same &= fa.pixels == fb.pixels;
        }
        let (mut render, mut cpu) = ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
        for round in 0..rounds {
            for k in [round % 2, (round + 1) % 2] {
                let (wall, used) = render_all(&mut renderers[k], &scene);
                render[k].push(wall);
                cpu[k].push(used);
            }
        }
        let [r0, r1] = render.map(median);
        let [c0, c1] = cpu.map(median);
        println!(
            "{}, {}, median of {rounds} rounds: built-in {r0:.2} ms/frame (CPU {c0:.2}), \
             {} {r1:.2} ms/frame ({:.3}x; CPU {c1:.2}, {:.3}x); frames {}",
            script.display(),
            ctx.describe(),
            shader.display(),
            r1 / r0,
            c1 / c0,
            if same { "byte-identical" } else { "DIFFER" }
        );
    }
}
