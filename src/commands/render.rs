//! `footlight render`: the command line's render job, or the demo written out to edit.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::cli::{RenderArgs, SceneArgs};
use crate::job::{default_encoders, render, RenderJob};
use crate::output::default_out_dir;
use crate::{Error, Result};

/// The demo, rendered when no script is given: this file when it is in the current folder
/// (the repository), else footlight's built-in copy ([`crate::builtin`]).
pub const DEMO_SCRIPT: &str = crate::builtin::DEMO_SCRIPT;

/// A job for `script` (or the demo) and the output folder, frames and size of `scene`, with
/// the defaults of [`RenderJob::new`] for the rest.
pub fn job_for_scene(script: Option<&PathBuf>, scene: &SceneArgs) -> Result<RenderJob> {
    let script = script_or_demo(script)?;
    let out = scene.out.clone().unwrap_or_else(|| default_out_dir(&script));
    let mut job = RenderJob::new(script, out);
    job.frames = scene.frame_set();
    job.width = scene.width;
    job.height = scene.height;
    job.show_lights = scene.show_lights;
    Ok(job)
}

/// The job `footlight render` runs.
fn job_from_args(args: &RenderArgs) -> Result<RenderJob> {
    let mut job = job_for_scene_or_builtin(args.script.as_ref(), &args.scene)?;
    job.shard = args.shard;
    job.backend = args.backend.backend;
    job.shader = args.backend.shader.clone();
    job.format = args.format;
    job.compression = args.png_compression;
    job.skips = args.skips.skips();
    job.copy_identical = args.skips.copy_identical();
    job.encoders = args.encoders.map_or_else(default_encoders, |n| n as usize);
    job.verify = args.verify.then(|| args.tolerances.tolerances());
    job.limits = args.limits.limits();
    job.quiet = args.quiet;
    job.video = args.video.options();
    job.write_files = job.video.is_none() || args.scene.out.is_some();
    job.skip_existing = args.skip_existing;
    Ok(job)
}

/// [`job_for_scene`], rendering footlight's built-in demo when no script is given and the
/// demo is not in the current folder.
fn job_for_scene_or_builtin(script: Option<&PathBuf>, scene: &SceneArgs) -> Result<RenderJob> {
    if script.is_some() || Path::new(DEMO_SCRIPT).exists() {
        return job_for_scene(script, scene);
    }
    let extracted = crate::builtin::Extracted::new(crate::builtin::DEMO)?;
    let script = extracted.path(DEMO_SCRIPT);
    let mut job = job_for_scene(Some(&script), scene)?;
    job.out = scene.out.clone().unwrap_or_else(|| default_out_dir(Path::new(DEMO_SCRIPT)));
    job.builtin = Some(std::sync::Arc::new(extracted));
    Ok(job)
}

/// The script named on the command line, or the demo in the current folder when there is
/// none (`watch` edits files, so it does not watch a built-in copy).
pub fn script_or_demo(script: Option<&PathBuf>) -> Result<PathBuf> {
    match script {
        Some(s) => Ok(s.clone()),
        None => {
            let demo = PathBuf::from(DEMO_SCRIPT);
            if !demo.exists() {
                return Err(Error::User(format!(
                    "no SCRIPT given and no {DEMO_SCRIPT} in the current folder; name a script, \
                     or write footlight's demo out to edit it: footlight render --demo-to DIR"
                )));
            }
            Ok(demo)
        }
    }
}

/// `footlight render --demo-to DIR`: writes the demo and its assets under `dir`.
pub fn write_demo(dir: &Path) -> Result<Vec<PathBuf>> {
    crate::builtin::write_files(crate::builtin::DEMO, dir)
}

/// `footlight render`: renders the job, or writes the demo out (`--demo-to`).
pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.demo_to {
        let written = write_demo(dir)?;
        if !args.quiet {
            for path in &written {
                eprintln!("wrote {}", path.display());
            }
            eprintln!("render it with: footlight render {}", dir.join(DEMO_SCRIPT).display());
        }
        return Ok(());
    }
    let mut job = job_from_args(args)?;
    if job.builtin.is_some() && !job.quiet {
        eprintln!(
            "no {DEMO_SCRIPT} here: rendering footlight's built-in demo (footlight render \
             --demo-to DIR writes it out to edit)"
        );
    }
    job.stop = Some(stop_on_signal()?);
    render(&job)?;
    Ok(())
}

/// A flag the first Ctrl-C, SIGTERM or SIGHUP sets: the render stops after the frames in
/// flight, its manifest true for the frames on disk (a scheduler's cancel or preemption
/// sends SIGTERM first). A second signal ends the process at once.
fn stop_on_signal() -> anyhow::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(crate::error::EXIT_STOPPED.into());
        }
    })
    .map_err(|e| anyhow::anyhow!("cannot handle Ctrl-C and SIGTERM: {e}"))?;
    Ok(stop)
}
