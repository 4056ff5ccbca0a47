//! `footlight check`: the command-line face of [`crate::check`].

use crate::check::{self, CheckJob, Thresholds};
use crate::cli::CheckArgs;
use crate::render::ShaderSource;

pub fn run(args: &CheckArgs) -> anyhow::Result<()> {
    let job = CheckJob {
        scenes: args.scenes.clone(),
        golden: args.golden.clone(),
        report: args.report.clone(),
        junit: args.junit.clone(),
        update: args.update,
        shard: args.shard,
        thresholds: Thresholds {
            tolerance: args.tolerance,
            allowed: args.max_pixels,
            flip_mean: args.flip_mean,
            flip_p99: args.flip_p99,
        },
        backend: args.backend.backend,
        shader: match &args.backend.shader {
            Some(path) => ShaderSource::from_file(path)?,
            None => ShaderSource::builtin(),
        },
        limits: args.limits.limits(),
    };
    let results = check::run(&job)?;
    for r in &results {
        if r.failed() || job.update {
            eprintln!("{}", r.line(&job.golden));
        }
    }
    if let Some(path) = &job.junit {
        check::junit::write(path, &results, &job.golden)?;
    }
    let failed = results.iter().filter(|r| r.failed()).count();
    // The summary line CI systems and log readers look for.
    eprintln!("check: {} passed, {failed} failed", results.len() - failed);
    if failed > 0 {
        if let Some(dir) = &job.report {
            check::report::write(dir, &results, &job.golden, args.gain)?;
            eprintln!("report: {}", dir.join("index.html").display());
        }
        anyhow::bail!("{failed} of {} frame(s) differ from their goldens", results.len());
    }
    if !job.update {
        eprintln!("all {} frame(s) match their goldens", results.len());
    }
    Ok(())
}
