//! What textures cost: the bench scene against the same scene with every material textured
//! (scripts/bench_textured.rhai: diffuse maps), and that scene with a specular map on every
//! sphere too, 48 frames at 640x360, on Vulkan and on GL.
//!
//!     cargo bench --bench textures      (FOOTLIGHT_BENCH_ROUNDS=N: rounds, default 7)
//!
//! Three figures for each backend, the scenes alternating round by round, medians:
//! - render: the renderer alone in this process (submit, draw, read back the float image;
//!   no encoding, no files), milliseconds a frame;
//! - its CPU time (every thread of the process, the rasterizer's too), which moves less
//!   than wall time on a busy machine;
//! - process: a whole `footlight render` of the 48 frames (the release binary), which also
//!   loads the textures and encodes the PNGs (the textured frames hold more detail, so they
//!   compress more slowly).

mod common;

use std::path::Path;

use footlight::render::gpu::{BackendChoice, GpuContext, GpuRenderer, ShaderSource};
use footlight::script::{load_scene, ScriptLimits};

use common::timing::{median, process, render_all, script};

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(7);
    println!("machine: {}", common::machine());
    let plain = script("bench_scene.rhai");
    let textured = script("bench_textured.rhai");
    // The specular variant beside the scripts' folder (target/ is one level down too, so
    // its relative texture paths hold), written from the textured one.
    let specular =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_textured_specular.rhai");
    let text = std::fs::read_to_string(&textured).unwrap();
    let with_specular = text.replace(
        "diffuse_map: \"../assets/textures/snow.png\",",
        "diffuse_map: \"../assets/textures/snow.png\", \
         specular_map: \"../assets/textures/snow_sparkle.png\",",
    );
    assert_ne!(text, with_specular, "the spheres' material is where this bench expects it");
    std::fs::write(&specular, with_specular).unwrap();
    let scripts = [&plain, &textured, &specular];
    let labels = ["untextured", "diffuse maps", "diffuse and specular maps"];
    for (backend, name) in [(BackendChoice::Vulkan, "vulkan"), (BackendChoice::Gl, "gl")] {
        let limits = ScriptLimits::default();
        let scenes = scripts.map(|s| load_scene(s, &limits).unwrap().scene);
        let ctx = GpuContext::new(backend).expect("an adapter");
        let adapter = ctx.describe();
        let mut renderers = scenes
            .each_ref()
            .map(|s| GpuRenderer::new(ctx.clone(), s, &ShaderSource::builtin()).unwrap());
        // One warm-up pass each: the first draws compile the shaders.
        for (r, s) in renderers.iter_mut().zip(&scenes) {
            r.render(s, &s.frame(0).unwrap()).unwrap();
        }
        let mut render = [(); 3].map(|_| Vec::new());
        let mut cpu = [(); 3].map(|_| Vec::new());
        let mut whole = [(); 3].map(|_| Vec::new());
        for round in 0..rounds {
            // Each round starts with the next scene, so none always goes first.
            for k in (0..3).map(|i| (i + round) % 3) {
                let (wall, used) = render_all(&mut renderers[k], &scenes[k]);
                render[k].push(wall);
                cpu[k].push(used);
                whole[k].push(process(scripts[k], name, &[]));
            }
        }
        let (render, cpu, whole) = (render.map(median), cpu.map(median), whole.map(median));
        println!(
            "bench scene, 48 frames at 640x360, {adapter}, median of {rounds} alternating rounds:"
        );
        for k in 0..3 {
            println!(
                "  {:<26} render {:>5.1} ms/frame ({:.3}x), CPU time {:>5.1} ms/frame ({:.3}x), \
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
