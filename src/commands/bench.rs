//! `footlight bench`: the command-line side of [`crate::bench`].

use std::path::PathBuf;

use crate::bench::{self, BenchJob};
use crate::builtin::{Extracted, DEMO_SCRIPT};
use crate::cli::BenchArgs;
use crate::render::BackendChoice;

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if args.backend == BackendChoice::Cpu {
        anyhow::bail!(
            "footlight bench measures the GPU renderer against the CPU reference; use --backend \
             auto or a GPU backend (vulkan, metal, dx12, gl)"
        );
    }
    // The default scenes: the repository's when they are in the current folder, else
    // footlight's built-in copies (kept until the bench ends).
    let mut builtin = None;
    let scenes = if args.scenes.is_empty() {
        let defaults = [
            PathBuf::from("scripts/bench_scene.rhai"),
            PathBuf::from(DEMO_SCRIPT),
            PathBuf::from("scripts/bench_many_lights.rhai"),
        ];
        if defaults.iter().all(|p| p.exists()) {
            defaults.to_vec()
        } else {
            let files = crate::builtin::BENCH_SCENE.iter().chain(crate::builtin::DEMO);
            let extracted = Extracted::new(files)?;
            let scenes = defaults.iter().map(|p| extracted.path(&p.to_string_lossy())).collect();
            builtin = Some(extracted);
            scenes
        }
    } else {
        args.scenes.clone()
    };
    let job = BenchJob {
        scenes,
        out: args.out.clone(),
        backend: args.backend,
        width: args.width,
        height: args.height,
        frames: args.frames,
        quiet: args.quiet,
    };
    let points = bench::run(&job)?;
    drop(builtin);
    let front = points.iter().filter(|p| p.pareto).count();
    if !args.quiet {
        eprintln!(
            "bench: {} points, {front} on the Pareto front; wrote {} and {}",
            points.len(),
            job.out.join("bench.csv").display(),
            job.out.join("bench.png").display()
        );
    }
    Ok(())
}
