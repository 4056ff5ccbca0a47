//! `footlight render`: run a script, render its frames, write them and the manifest.

use std::io::IsTerminal;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::RenderArgs;
use crate::output::{
    default_out_dir, encode_png, frame_file_name, write_atomic, AdapterRecord, FrameRecord,
    Manifest, SettingsRecord,
};
use crate::render::gpu::{BackendChoice, GpuContext, GpuRenderer, ShaderSource};
use crate::scene::{FrameState, Scene};
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};

/// The bundled demo, rendered when no script is given.
pub const DEMO_SCRIPT: &str = "scripts/demo.rhai";

/// Everything a render needs, from the command line or from a test.
#[derive(Clone, Debug)]
pub struct RenderJob {
    pub script: PathBuf,
    pub out: PathBuf,
    /// Frames asked for; `None`: every frame of the scene.
    pub frames: Option<Range<u32>>,
    pub shard: Option<(u32, u32)>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub backend: BackendChoice,
    pub limits: ScriptLimits,
    pub quiet: bool,
}

impl RenderJob {
    pub fn new(script: impl Into<PathBuf>, out: impl Into<PathBuf>) -> Self {
        Self {
            script: script.into(),
            out: out.into(),
            frames: None,
            shard: None,
            width: None,
            height: None,
            backend: BackendChoice::Auto,
            limits: ScriptLimits::default(),
            quiet: true,
        }
    }

    fn from_args(args: &RenderArgs) -> Result<Self> {
        let script = match &args.script {
            Some(s) => s.clone(),
            None => {
                let demo = PathBuf::from(DEMO_SCRIPT);
                if !demo.exists() {
                    return Err(Error::Other(format!(
                        "no SCRIPT given and the demo {DEMO_SCRIPT} is not in the current \
                         folder; run from the footlight repository or name a script"
                    )));
                }
                demo
            }
        };
        Ok(Self {
            out: args.out.clone().unwrap_or_else(|| default_out_dir(&script)),
            script,
            frames: args.frames.clone().or(args.frame.map(|n| n..n + 1)),
            shard: args.shard,
            width: args.width,
            height: args.height,
            backend: args.backend.backend,
            limits: args.limits.limits(),
            quiet: args.quiet,
        })
    }
}

/// What a render did.
#[derive(Debug)]
pub struct RenderReport {
    pub manifest: Manifest,
    pub out: PathBuf,
    pub warnings: Vec<String>,
}

pub fn run(args: &RenderArgs) -> anyhow::Result<RenderReport> {
    let job = RenderJob::from_args(args)?;
    Ok(render(&job)?)
}

/// The frame indices a job renders: the range asked for (or all the scene's frames), then
/// the shard's share of them.
pub fn frame_indices(scene: &Scene, job: &RenderJob) -> Vec<u32> {
    let range = job.frames.clone().unwrap_or(0..scene.frame_count());
    match job.shard {
        Some((i, n)) => range.filter(|f| f % n == i).collect(),
        None => range.collect(),
    }
}

/// Loads the script and renders the job's frames on the GPU.
pub fn render(job: &RenderJob) -> Result<RenderReport> {
    let started = Instant::now();
    let loaded = load_scene(&job.script, &job.limits)?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let mut scene = loaded.scene;
    if let Some(w) = job.width {
        scene.settings.width = w;
    }
    if let Some(h) = job.height {
        scene.settings.height = h;
    }
    let indices = frame_indices(&scene, job);
    // Evaluate every frame first: a bad key shows before any GPU work or file is written.
    let states = indices
        .iter()
        .map(|&i| scene.frame(i))
        .collect::<Result<Vec<_>>>()?;

    let ctx = GpuContext::new(job.backend)?;
    let adapter = AdapterRecord {
        name: ctx.info.name.clone(),
        backend: format!("{:?}", ctx.info.backend),
        device_type: format!("{:?}", ctx.info.device_type),
        driver: ctx.info.driver.clone(),
        driver_info: ctx.info.driver_info.clone(),
    };
    let mut renderer = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin())?;
    std::fs::create_dir_all(&job.out).map_err(|e| Error::io(&job.out, e))?;

    let progress = Progress::new(job.quiet, states.len());
    let mut records = Vec::with_capacity(states.len());
    let mut previous: Option<(FrameState, Vec<u8>)> = None;
    for state in &states {
        let frame_started = Instant::now();
        let (bytes, copy_of) = match &previous {
            Some((last, bytes)) if last.same_picture(state) => (bytes.clone(), Some(last.index)),
            _ => {
                let image = renderer.render(&scene, state)?;
                (encode_png(&image, scene.settings.encoding)?, None)
            }
        };
        let file = frame_file_name(state.index);
        write_atomic(&job.out.join(&file), &bytes)?;
        let render_ms = if copy_of.is_some() {
            0.0
        } else {
            frame_started.elapsed().as_secs_f64() * 1e3
        };
        progress.frame(&job.out.join(&file), state, render_ms, copy_of);
        records.push(FrameRecord {
            index: state.index,
            time: state.time,
            file,
            render_ms,
            copy_of,
        });
        if copy_of.is_none() {
            previous = Some((state.clone(), bytes));
        }
    }
    progress.finish();

    let s = &scene.settings;
    let manifest = Manifest {
        footlight_version: env!("CARGO_PKG_VERSION").into(),
        script: job.script.display().to_string(),
        adapter,
        settings: SettingsRecord {
            width: s.width,
            height: s.height,
            fps: s.fps,
            frame_count: scene.frame_count(),
            background: s.background.to_array(),
            ambient: s.ambient.to_array(),
            encoding: s.encoding,
            samples: s.samples,
        },
        frames: records,
        total_ms: started.elapsed().as_secs_f64() * 1e3,
    };
    manifest.write(&job.out)?;
    if !job.quiet {
        eprintln!(
            "wrote {} frame(s) to {} in {:.2} s on {}",
            manifest.frames.len(),
            job.out.display(),
            manifest.total_ms / 1e3,
            renderer.context().describe()
        );
    }
    Ok(RenderReport {
        manifest,
        out: job.out.clone(),
        warnings: loaded.warnings,
    })
}

/// A progress bar on a terminal, one line per frame otherwise, nothing when quiet.
struct Progress {
    bar: Option<ProgressBar>,
    lines: bool,
}

impl Progress {
    fn new(quiet: bool, frames: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        if quiet {
            return Self {
                bar: None,
                lines: false,
            };
        }
        if terminal && frames > 1 {
            let bar = ProgressBar::new(frames as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} [{bar:30}] {pos}/{len} frames, {per_sec}, eta {eta} {msg}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            return Self {
                bar: Some(bar),
                lines: false,
            };
        }
        Self {
            bar: None,
            lines: true,
        }
    }

    fn frame(&self, path: &Path, state: &FrameState, ms: f64, copy_of: Option<u32>) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
        } else if self.lines {
            let how = match copy_of {
                Some(i) => format!("copy of frame {i}"),
                None => format!("{ms:.1} ms"),
            };
            eprintln!(
                "frame {} (t = {:.3} s): {} ({how})",
                state.index,
                state.time,
                path.display()
            );
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
