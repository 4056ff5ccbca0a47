//! `footlight bench`: the command-line side of [`crate::bench`].

use std::path::PathBuf;

use crate::bench::{self, BenchJob};
use crate::cli::BenchArgs;
use crate::render::gpu::BackendChoice;

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if args.backend == BackendChoice::Cpu {
        anyhow::bail!(
            "footlight bench measures the GPU renderer against the CPU reference; use --backend \
             auto, vulkan or gl"
        );
    }
    let scenes = if args.scenes.is_empty() {
        let defaults =
            [PathBuf::from("scripts/bench_scene.rhai"), PathBuf::from("scripts/demo.rhai")];
        if let Some(missing) = defaults.iter().find(|p| !p.exists()) {
            anyhow::bail!(
                "{} is not here; run from the footlight repository or name scenes with --scenes",
                missing.display()
            );
        }
        defaults.to_vec()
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
