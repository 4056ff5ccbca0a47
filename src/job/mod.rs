//! The one orchestrator. A render job loads the script, evaluates the frames, renders them
//! and hands them to the sinks (`output`: frame files, the manifest, a video); the frame
//! loop ([`FrameLoop`]) and [`render_each`] drive a renderer over a job's frames, so
//! `render`, `watch`, `check`, `gallery` and the tests run frames the same way (`bench`
//! times one frame at a time, which a frame in flight would hide, in a loop of its own).
//! It ties the layers together (script -> scene -> frame -> render -> output); the command
//! files only turn arguments into a [`RenderJob`].

mod frame_loop;

pub use frame_loop::{render_each, FrameLoop, LoopDone, LoopFrame, Progress};

use std::path::PathBuf;
use std::time::Instant;

use crate::accuracy::{against_reference, Figures, Tolerances};
use crate::adapter::AdapterRecord;
use crate::frames::{list_text, render_indices, FrameSet, Shard};
use crate::output::resume::Kept;
use crate::output::video::{Clip, Video, VideoOptions};
use crate::output::{
    Compression, Format, Inputs, JobRecord, LiveManifest, Manifest, SettingsRecord,
};
use crate::render::FrameRenderer;
use crate::render::ReferenceRenderer;
use crate::render::{BackendChoice, ShaderSource, Skips};
use crate::scene::Scene;
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};

/// Everything a render needs, from the command line or from a test.
#[derive(Clone, Debug)]
pub struct RenderJob {
    pub script: PathBuf,
    pub out: PathBuf,
    /// The frames asked for.
    pub frames: FrameSet,
    /// This machine's share of them, when a render is split.
    pub shard: Option<Shard>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    /// Draw the light gizmos whatever the script says.
    pub show_lights: bool,
    pub backend: BackendChoice,
    /// A WGSL file to build the pipeline from instead of the built-in shader.
    pub shader: Option<PathBuf>,
    pub format: Format,
    pub compression: Compression,
    /// The work the renderer leaves out (`--no-skip`: none).
    pub skips: Skips,
    /// Render a frame that shows the same picture as the one before it only once, and
    /// write it again by copy (off with `--no-skip`).
    pub copy_identical: bool,
    /// Threads encoding frames while the next ones render.
    pub encoders: usize,
    /// Compare every rendered frame with the CPU reference, against these tolerances.
    pub verify: Option<Tolerances>,
    pub limits: ScriptLimits,
    pub quiet: bool,
    /// The built-in scene `script` is in, kept until the job is dropped.
    pub builtin: Option<std::sync::Arc<crate::builtin::Extracted>>,
    /// Also (or only) write the frames as one video file (`--video`).
    pub video: Option<VideoOptions>,
    /// Write the frames as files into `out` (false: `--video` without `--out`).
    pub write_files: bool,
    /// Leave the frames already in `out` as a manifest there records them
    /// (`--skip-existing`: [`crate::output::resume`]).
    pub skip_existing: bool,
    /// Set to stop after the frames in flight (a signal): the job ends with
    /// [`Error::Stopped`], its frames and manifest on disk.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl RenderJob {
    pub fn new(script: impl Into<PathBuf>, out: impl Into<PathBuf>) -> Self {
        Self {
            script: script.into(),
            out: out.into(),
            frames: FrameSet::All,
            shard: None,
            width: None,
            height: None,
            show_lights: false,
            backend: BackendChoice::Auto,
            shader: None,
            format: Format::Png,
            compression: Compression::Fast,
            skips: Skips::default(),
            copy_identical: true,
            encoders: default_encoders(),
            verify: None,
            limits: ScriptLimits::default(),
            quiet: true,
            builtin: None,
            video: None,
            write_files: true,
            skip_existing: false,
            stop: None,
        }
    }

    /// What the command line overrides in the script's settings: size, light gizmos.
    pub fn override_settings(&self, scene: &mut Scene) {
        if let Some(w) = self.width {
            scene.settings.width = w;
        }
        if let Some(h) = self.height {
            scene.settings.height = h;
        }
        scene.settings.show_lights |= self.show_lights;
    }
}

/// How many threads encode frames by default: one on a machine of two cores or fewer,
/// two above. With fast PNG compression one thread keeps up on two cores, where a second
/// one only competes with a software rasterizer's threads (docs/performance.md, "Frame
/// pipelining": bench scene on GL at 640x360, 1.04 s with one against 1.13 s with two);
/// with a GPU doing the rendering, the second helps at large sizes.
pub fn default_encoders() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if cores <= 2 {
        1
    } else {
        ENCODERS_DEFAULT
    }
}

const ENCODERS_DEFAULT: usize = 2;

/// What a render did.
#[derive(Debug)]
pub struct RenderReport {
    pub manifest: Manifest,
    pub out: PathBuf,
    pub warnings: Vec<String>,
    /// With `verify`: the figures of every rendered frame (copies are not compared again).
    pub verified: Vec<(u32, Figures)>,
    /// The video written, with `video`.
    pub video: Option<PathBuf>,
}

/// Loads the script and renders the job's frames on the GPU.
pub fn render(job: &RenderJob) -> Result<RenderReport> {
    let started = Instant::now();
    check_video(job)?;
    check_skip_existing(job)?;
    let loaded = load_scene(&job.script, &job.limits)?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let mut scene = loaded.scene;
    job.override_settings(&mut scene);
    let mut indices =
        render_indices(&job.frames, job.shard, scene.frame_count(), scene.is_animated())?;
    // Evaluate every frame first: a bad key shows before any GPU work or file is written.
    // The states are made again as the frames render, so memory does not grow with the
    // length of the animation.
    for &i in &indices {
        scene.frame(i)?;
    }
    let mut manifest = job_manifest(job, &scene)?;
    let kept = match job.skip_existing {
        true => kept_frames(job, &manifest, &mut indices)?,
        false => Kept::default(),
    };
    // Nothing left to render: no adapter is opened (the manifest names the earlier one).
    let (mut renderer, adapter) = match kept.adapter.clone() {
        Some(adapter) if indices.is_empty() => (None, adapter),
        _ => open_renderer(job, &scene).map(|(r, a)| (Some(r), a))?,
    };
    manifest.adapter = adapter;
    if job.write_files {
        std::fs::create_dir_all(&job.out).map_err(|e| Error::io(&job.out, e))?;
    }
    let live = LiveManifest::new(job.write_files.then_some(&*job.out), manifest, kept.frames);
    let video = open_video(job, &scene, indices.len())?;
    let ran = match renderer.as_mut() {
        Some(renderer) => run_frames(job, &scene, renderer, &indices, (video.as_ref(), &live)),
        None => Ok((Vec::new(), false)),
    };
    // A job that fails part-way still records every frame that landed before the error.
    let (verified, stopped) = match ran {
        Ok(ran) => ran,
        Err(error) => {
            let _ = live.finish(started.elapsed().as_secs_f64() * 1e3);
            return Err(error);
        }
    };
    // A stopped job's video would lack frames: it is not put in place.
    let video = if stopped { None } else { finish_video(video, job.quiet)? };
    let manifest = live.finish(started.elapsed().as_secs_f64() * 1e3)?;
    if stopped {
        return Err(stopped_error(job, &manifest, indices.len()));
    }
    if !job.quiet {
        let on =
            renderer.as_ref().map_or("no adapter (nothing to render)".into(), |r| r.describe());
        say_written(job, &manifest, video.as_deref(), (indices.len(), &on));
    }
    if let Some(tolerances) = &job.verify {
        check_verified(&verified, tolerances)?;
    }
    Ok(RenderReport { manifest, out: job.out.clone(), warnings: loaded.warnings, verified, video })
}

/// The job's frames through the frame loop: `indices` rendered on `renderer`, each frame
/// file joining the live manifest as it lands; with `verify`, each compared with the
/// reference. Returns the figures, and whether a signal stopped it.
fn run_frames(
    job: &RenderJob,
    scene: &Scene,
    renderer: &mut FrameRenderer,
    indices: &[u32],
    (video, live): (Option<&std::sync::Mutex<Video>>, &LiveManifest),
) -> Result<(Vec<(u32, Figures)>, bool)> {
    let progress = Progress::new(job.quiet, indices.len());
    let mut verified = Vec::new();
    let stop = || job.stop.as_ref().is_some_and(|s| s.load(std::sync::atomic::Ordering::SeqCst));
    let landed = |record: &crate::output::FrameRecord| live.add(record);
    let frames = FrameLoop {
        out: &job.out,
        format: job.format,
        compression: job.compression,
        on_disk: None,
        copy_identical: job.copy_identical,
        encoders: job.encoders,
        written: job
            .write_files
            .then_some(&landed as &(dyn Fn(&crate::output::FrameRecord) + Sync)),
        stop: &stop,
        write_files: job.write_files,
        video,
    };
    let states = indices.iter().map(|&i| scene.frame(i));
    let done = frames.run(renderer, scene, states, &progress, |state, image| {
        if job.verify.is_some() {
            let reference = ReferenceRenderer::render(scene, state);
            let figures = against_reference(image, &reference, scene, state);
            progress.line(&format!("verify frame {}: {figures}", state.index));
            verified.push((state.index, figures));
        }
    })?;
    progress.finish();
    // Without files, the loop tells of none landing: the manifest (not written) lists
    // the frames the video holds.
    if !job.write_files {
        done.frames.iter().for_each(|f| live.add(&f.record));
    }
    Ok((verified, done.stopped))
}

/// The manifest of the job before any frame: footlight's version, the script, the
/// settings, the inputs' hashes, the whole job's frames (before `--shard`), the shard.
fn job_manifest(job: &RenderJob, scene: &Scene) -> Result<Manifest> {
    let (count, animated) = (scene.frame_count(), scene.is_animated());
    let settings = SettingsRecord::new(&scene.settings, count, (job.format, job.compression));
    let all = render_indices(&job.frames, None, count, animated)?;
    let mut manifest =
        Manifest::new(&job.script, AdapterRecord::default(), settings, Vec::new(), 0.0);
    manifest.shard = job.shard;
    manifest.inputs = Some(Inputs::of(&job.script, job.shader.as_deref(), &scene.assets)?);
    manifest.job = Some(JobRecord { frames: list_text(&all), count: all.len() });
    // A farm's chunk: its manifest is its own, beside the other chunks'.
    if let (FrameSet::List(_), None) = (&job.frames, job.shard) {
        manifest.part = Some(list_text(&all));
    }
    Ok(manifest)
}

/// `--skip-existing`: the frames of `indices` already in the job's folder as recorded,
/// taken out of `indices`; what was kept and why other manifests were not used, said.
fn kept_frames(job: &RenderJob, manifest: &Manifest, indices: &mut Vec<u32>) -> Result<Kept> {
    let kept = crate::output::resume::kept(&job.out, manifest, indices)?;
    let on_disk: std::collections::HashSet<u32> = kept.frames.iter().map(|f| f.index).collect();
    let asked = indices.len();
    indices.retain(|i| !on_disk.contains(i));
    if !job.quiet {
        for (name, why) in &kept.other_jobs {
            eprintln!("--skip-existing: not using {name}: its frames are another job's ({why})");
        }
        eprintln!(
            "--skip-existing: {} of {asked} frame(s) already in {} as recorded; rendering {}",
            asked - indices.len(),
            job.out.display(),
            indices.len()
        );
    }
    Ok(kept)
}

/// The error of a job a signal stopped, saying what is on disk and how to go on.
fn stopped_error(job: &RenderJob, manifest: &Manifest, asked: usize) -> Error {
    Error::Stopped(format!(
        "stopped by a signal; {} frame(s) of this run's {asked} and the manifest are in {}: \
         the same command with --skip-existing renders the rest",
        manifest.frames.len(),
        job.out.display()
    ))
}

/// The line a render ends with: how many frames went where, in how long, on what.
fn say_written(
    job: &RenderJob,
    manifest: &Manifest,
    video: Option<&std::path::Path>,
    (rendered, on): (usize, &str),
) {
    let to = match (video, job.write_files) {
        (Some(v), false) => v.display().to_string(),
        (Some(v), true) => format!("{} and {}", job.out.display(), v.display()),
        (None, _) => job.out.display().to_string(),
    };
    let seconds = manifest.total_ms / 1e3;
    eprintln!("wrote {rendered} frame(s) to {to} in {seconds:.2} s on {on}");
}

/// `--skip-existing` with `--video` fails before any work: the video needs every frame
/// rendered in one run.
fn check_skip_existing(job: &RenderJob) -> Result<()> {
    if job.skip_existing && job.video.is_some() {
        return Err(Error::User(
            "--skip-existing with --video: the video needs every frame rendered in one run; \
             render the frames with --skip-existing, then make the video of the folder with \
             `footlight encode DIR --video FILE`"
                .into(),
        ));
    }
    Ok(())
}

/// A video that cannot be written (with `--shard`, no ffmpeg, an unknown extension) fails
/// before any work.
fn check_video(job: &RenderJob) -> Result<()> {
    let Some(video) = &job.video else { return Ok(()) };
    if job.shard.is_some() {
        return Err(Error::User(
            "--video with --shard: each shard has only its share of the frames; write the \
             frames (--out) and make the video of the shared folder with `footlight encode DIR \
             --video FILE` once every shard is done"
                .into(),
        ));
    }
    crate::output::video::check(video).map(|_| ())
}

/// The job's video, started for `frames` frames of `scene`.
fn open_video(
    job: &RenderJob,
    scene: &Scene,
    frames: usize,
) -> Result<Option<std::sync::Mutex<Video>>> {
    let Some(options) = &job.video else { return Ok(None) };
    let clip = Clip {
        width: scene.settings.width,
        height: scene.settings.height,
        fps: scene.settings.fps,
        frames: frames as u32,
    };
    Ok(Some(std::sync::Mutex::new(Video::create(options, clip)?)))
}

/// Puts the video in place once every frame is in it.
fn finish_video(video: Option<std::sync::Mutex<Video>>, quiet: bool) -> Result<Option<PathBuf>> {
    let Some(video) = video else { return Ok(None) };
    let video = video.into_inner().map_err(|_| Error::Internal("the video's lock".into()))?;
    // A GIF's palette needs every frame, so its frames are written after the render: a bar
    // of its own shows that pass (on a terminal, unless quiet).
    let gif = video.path().extension().is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    let bar = (gif && !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let bar = indicatif::ProgressBar::new(video.frames() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} [{bar:30}] {pos}/{len} GIF frames (palette and dithering), eta {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    });
    let done = video.finish_telling(&|k| {
        if let Some(bar) = &bar {
            bar.set_position(k as u64);
        }
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    done.map(Some)
}

/// The renderer the job asks for, with what it runs on; its warnings said unless quiet.
/// With `verify`, the GPU and a scene the reference can render too.
fn open_renderer(job: &RenderJob, scene: &Scene) -> Result<(FrameRenderer, AdapterRecord)> {
    if job.verify.is_some() && job.backend == BackendChoice::Cpu {
        return Err(Error::User(
            "--verify compares the GPU with the CPU reference; with --backend cpu there is \
             nothing to compare (use auto or a GPU backend: vulkan, metal, dx12, gl)"
                .into(),
        ));
    }
    let shader = match &job.shader {
        Some(path) => ShaderSource::from_file(path)?,
        None => ShaderSource::builtin(),
    };
    let opened = FrameRenderer::open_with(job.backend, scene, &shader, job.skips)?;
    if !job.quiet {
        for w in &opened.warnings {
            eprintln!("warning: {w}");
        }
    }
    if job.verify.is_some() {
        ReferenceRenderer::check_size(scene)?;
    }
    if job.verify.is_some() && matches!(opened.renderer, FrameRenderer::Cpu) {
        return Err(Error::User(
            "--verify needs a GPU adapter to compare with the reference, and none was found".into(),
        ));
    }
    Ok((opened.renderer, opened.adapter))
}

/// The verified frames' figures in total, printed, and checked against the tolerances.
fn check_verified(verified: &[(u32, Figures)], tolerances: &Tolerances) -> Result<()> {
    let mut total = Figures::default();
    for (_, f) in verified {
        total.add(f);
    }
    eprintln!("verify, all {} frame(s): {total}", verified.len());
    total.check(tolerances).map_err(|why| Error::User(format!("verification failed: {why}")))
}
