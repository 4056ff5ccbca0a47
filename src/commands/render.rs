//! `footlight render`: run a script, render its frames, write them and the manifest.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::accuracy::{against_reference, Figures, Tolerances};
use crate::cli::{RenderArgs, SceneArgs};
use crate::image::ImageF32;
use crate::output::{
    content_hash, default_out_dir, encode, frame_file_name_as, write_atomic, AdapterRecord,
    Compression, Format, FrameRecord, Manifest,
};
use crate::render::gpu::{BackendChoice, GpuContext, GpuRenderer, ShaderSource, Skips};
use crate::render::reference::ReferenceRenderer;
use crate::scene::{FrameState, Scene};
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};

/// The demo, rendered when no script is given: this file when it is in the current folder
/// (the repository), else footlight's built-in copy ([`crate::builtin`]).
pub const DEMO_SCRIPT: &str = crate::builtin::DEMO_SCRIPT;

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
        }
    }

    /// A job for the script, output folder, frames and size of `scene`, with the defaults
    /// of [`RenderJob::new`] for the rest.
    pub fn for_scene(scene: &SceneArgs) -> Result<Self> {
        let script = script_or_demo(scene.script.as_ref())?;
        let out = scene.out.clone().unwrap_or_else(|| default_out_dir(&script));
        let mut job = Self::new(script, out);
        job.frames = scene.frame_range();
        job.width = scene.width;
        job.height = scene.height;
        job.show_lights = scene.show_lights;
        Ok(job)
    }

    /// What the command line overrides in the script's settings: size, light gizmos.
    pub fn override_settings(&self, scene: &mut crate::scene::Scene) {
        if let Some(w) = self.width {
            scene.settings.width = w;
        }
        if let Some(h) = self.height {
            scene.settings.height = h;
        }
        scene.settings.show_lights |= self.show_lights;
    }

    fn from_args(args: &RenderArgs) -> Result<Self> {
        let mut job = Self::for_scene_or_builtin(&args.scene)?;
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
        Ok(job)
    }

    /// [`RenderJob::for_scene`], rendering footlight's built-in demo when no script is
    /// given and the demo is not in the current folder.
    fn for_scene_or_builtin(scene: &SceneArgs) -> Result<Self> {
        if scene.script.is_some() || Path::new(DEMO_SCRIPT).exists() {
            return Self::for_scene(scene);
        }
        let extracted = crate::builtin::Extracted::new(crate::builtin::DEMO)?;
        let script = extracted.path(DEMO_SCRIPT);
        let mut job = Self::for_scene(&SceneArgs { script: Some(script), ..scene.clone() })?;
        job.out = scene.out.clone().unwrap_or_else(|| default_out_dir(Path::new(DEMO_SCRIPT)));
        job.builtin = Some(std::sync::Arc::new(extracted));
        Ok(job)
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

/// The script named on the command line, or the demo in the current folder when there is
/// none (`watch` edits files, so it does not watch a built-in copy).
pub fn script_or_demo(script: Option<&PathBuf>) -> Result<PathBuf> {
    match script {
        Some(s) => Ok(s.clone()),
        None => {
            let demo = PathBuf::from(DEMO_SCRIPT);
            if !demo.exists() {
                return Err(Error::Other(format!(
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

/// What a render did.
#[derive(Debug)]
pub struct RenderReport {
    pub manifest: Manifest,
    pub out: PathBuf,
    pub warnings: Vec<String>,
    /// With `verify`: the figures of every rendered frame (copies are not compared again).
    pub verified: Vec<(u32, Figures)>,
}

/// A frame started by [`FrameRenderer::submit`].
pub enum Pending {
    Gpu(crate::render::gpu::PendingFrame),
    Ready(ImageF32),
}

/// What renders the frames: the GPU, or the CPU reference.
pub enum FrameRenderer {
    Gpu(Box<GpuRenderer>),
    Cpu,
}

impl FrameRenderer {
    /// The renderer `choice` asks for; `auto` falls back to the CPU reference, with one
    /// warning line, when there is no adapter.
    pub fn open(
        choice: BackendChoice,
        scene: &Scene,
        shader: &ShaderSource,
    ) -> Result<(Self, AdapterRecord)> {
        Self::open_with(choice, scene, shader, Skips::default())
    }

    /// [`FrameRenderer::open`] with the skips chosen.
    pub fn open_with(
        choice: BackendChoice,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
    ) -> Result<(Self, AdapterRecord)> {
        let cpu = || -> Result<(Self, AdapterRecord)> {
            ReferenceRenderer::check_size(scene)?;
            if scene.settings.show_lights {
                eprintln!(
                    "warning: the CPU reference renderer draws no light gizmos (show_lights); \
                     render on a GPU backend to see them"
                );
            }
            Ok((FrameRenderer::Cpu, cpu_adapter()))
        };
        let ctx = match choice {
            BackendChoice::Cpu => return cpu(),
            BackendChoice::Auto => match GpuContext::new(choice) {
                Ok(ctx) => ctx,
                Err(Error::NoAdapter(_)) => {
                    eprintln!(
                        "warning: no GPU adapter found; rendering with the CPU reference renderer \
                         (slow; `footlight info` says why)"
                    );
                    return cpu();
                }
                Err(e) => return Err(e),
            },
            _ => GpuContext::new(choice)?,
        };
        let adapter = AdapterRecord {
            name: ctx.info.name.clone(),
            backend: format!("{:?}", ctx.info.backend),
            device_type: format!("{:?}", ctx.info.device_type),
            driver: ctx.info.driver.clone(),
            driver_info: ctx.info.driver_info.clone(),
        };
        let renderer = GpuRenderer::with_skips(ctx, scene, shader, skips)?;
        Ok((FrameRenderer::Gpu(Box::new(renderer)), adapter))
    }

    /// A renderer for a changed scene or shader, on the same device, keeping what did not
    /// change (see [`GpuRenderer::rebuild`]); `self` is untouched on error.
    pub fn rebuild(&self, scene: &Scene, shader: &ShaderSource) -> Result<Self> {
        match self {
            FrameRenderer::Gpu(gpu) => {
                Ok(FrameRenderer::Gpu(Box::new(gpu.rebuild(scene, shader)?)))
            }
            FrameRenderer::Cpu => {
                ReferenceRenderer::check_size(scene)?;
                Ok(FrameRenderer::Cpu)
            }
        }
    }

    /// Rebuilds the pipeline from new shader text (the CPU reference only checks it); on
    /// error the old pipeline stays.
    pub fn set_shader(&mut self, shader: &ShaderSource) -> Result<()> {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.set_shader(shader),
            FrameRenderer::Cpu => {
                crate::render::gpu::pipeline::check_wgsl(&shader.text, &shader.path)
            }
        }
    }

    /// Whether the last build or `set_shader` compiled a GPU pipeline.
    pub fn compiled_pipeline(&self) -> bool {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.compiled_pipeline(),
            FrameRenderer::Cpu => false,
        }
    }

    pub fn render(&mut self, scene: &Scene, frame: &FrameState) -> Result<ImageF32> {
        let pending = self.submit(scene, frame)?;
        self.finish(pending)
    }

    /// Starts a frame: on the GPU, submitted and not waited for (see
    /// [`GpuRenderer::submit`]); the CPU reference renders it at once.
    pub fn submit(&mut self, scene: &Scene, frame: &FrameState) -> Result<Pending> {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.submit(scene, frame).map(Pending::Gpu),
            FrameRenderer::Cpu => {
                Ok(Pending::Ready(ReferenceRenderer::render(scene, frame).to_f32()))
            }
        }
    }

    pub fn finish(&mut self, pending: Pending) -> Result<ImageF32> {
        match (self, pending) {
            (FrameRenderer::Gpu(gpu), Pending::Gpu(p)) => gpu.finish(p),
            (_, Pending::Ready(image)) => Ok(image),
            (FrameRenderer::Cpu, Pending::Gpu(_)) => {
                Err(Error::Other("internal: a GPU frame finished on the CPU renderer".into()))
            }
        }
    }

    pub fn describe(&self) -> String {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.context().describe(),
            FrameRenderer::Cpu => "the CPU reference renderer".into(),
        }
    }
}

fn cpu_adapter() -> AdapterRecord {
    AdapterRecord {
        name: "footlight CPU reference renderer (f64)".into(),
        backend: "cpu".into(),
        device_type: "Cpu".into(),
        driver: format!("footlight {}", env!("CARGO_PKG_VERSION")),
        driver_info: format!("{} threads", rayon::current_num_threads()),
    }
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
    let job = RenderJob::from_args(args)?;
    if job.builtin.is_some() && !job.quiet {
        eprintln!(
            "no {DEMO_SCRIPT} here: rendering footlight's built-in demo (footlight render \
             --demo-to DIR writes it out to edit)"
        );
    }
    render(&job)?;
    Ok(())
}

/// The frame indices a job renders: the range asked for (or all the scene's frames), then
/// the shard's share of them. Nothing to render is an error that says why: a render that
/// writes no frame must not look like a success.
pub fn frame_indices(scene: &Scene, job: &RenderJob) -> Result<Vec<u32>> {
    let range = job.frames.clone().unwrap_or(0..scene.frame_count());
    let indices: Vec<u32> = match job.shard {
        Some((i, n)) => range.clone().filter(|f| f % n == i).collect(),
        None => range.clone().collect(),
    };
    if indices.is_empty() {
        let what = match &job.frames {
            Some(r) => format!("frames {}..{}", r.start, r.end),
            None => format!("the scene's {} frame(s), {}..{}", range.end, range.start, range.end),
        };
        let (i, n) = job.shard.unwrap_or((0, 1));
        return Err(Error::Other(format!(
            "nothing to render: --shard {i}/{n} takes the frames whose index is {i} mod {n}, \
             and none of {what} is; use fewer shards or more frames"
        )));
    }
    Ok(indices)
}

/// Loads the script and renders the job's frames on the GPU.
pub fn render(job: &RenderJob) -> Result<RenderReport> {
    let started = Instant::now();
    let loaded = load_scene(&job.script, &job.limits)?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let mut scene = loaded.scene;
    job.override_settings(&mut scene);
    let indices = frame_indices(&scene, job)?;
    // Evaluate every frame first: a bad key shows before any GPU work or file is written.
    // The states are made again as the frames render, so memory does not grow with the
    // length of the animation.
    for &i in &indices {
        scene.frame(i)?;
    }

    if job.verify.is_some() && job.backend == BackendChoice::Cpu {
        return Err(Error::Other(
            "--verify compares the GPU with the CPU reference; with --backend cpu there is \
             nothing to compare (use auto, vulkan or gl)"
                .into(),
        ));
    }
    let shader = match &job.shader {
        Some(path) => ShaderSource::from_file(path)?,
        None => ShaderSource::builtin(),
    };
    let (mut renderer, adapter) =
        FrameRenderer::open_with(job.backend, &scene, &shader, job.skips)?;
    if job.verify.is_some() {
        ReferenceRenderer::check_size(&scene)?;
    }
    if job.verify.is_some() && matches!(renderer, FrameRenderer::Cpu) {
        return Err(Error::Other(
            "--verify needs a GPU adapter to compare with the reference, and none was found".into(),
        ));
    }
    std::fs::create_dir_all(&job.out).map_err(|e| Error::io(&job.out, e))?;

    let progress = Progress::new(job.quiet, indices.len());
    let mut verified = Vec::new();
    let pass = FramePass {
        out: &job.out,
        format: job.format,
        compression: job.compression,
        on_disk: None,
        copy_identical: job.copy_identical,
        encoders: job.encoders,
        stop: &|| false,
    };
    let states = indices.iter().map(|&i| scene.frame(i));
    let done = pass.run(&mut renderer, &scene, states, &progress, |state, image| {
        if job.verify.is_some() {
            let reference = ReferenceRenderer::render(&scene, state);
            let figures = against_reference(image, &reference, &scene, state);
            progress.line(&format!("verify frame {}: {figures}", state.index));
            verified.push((state.index, figures));
        }
    })?;
    let records = done.frames.into_iter().map(|f| f.record).collect();
    progress.finish();

    let total_ms = started.elapsed().as_secs_f64() * 1e3;
    let manifest = Manifest::new(&scene, &job.script, adapter, job.format, records, total_ms);
    manifest.write(&job.out)?;
    if !job.quiet {
        eprintln!(
            "wrote {} frame(s) to {} in {:.2} s on {}",
            manifest.frames.len(),
            job.out.display(),
            manifest.total_ms / 1e3,
            renderer.describe()
        );
    }
    if let Some(tolerances) = &job.verify {
        let mut total = Figures::default();
        for (_, f) in &verified {
            total.add(f);
        }
        eprintln!("verify, all {} frame(s): {total}", verified.len());
        if let Err(why) = total.check(tolerances) {
            return Err(Error::Other(format!("verification failed: {why}")));
        }
    }
    Ok(RenderReport { manifest, out: job.out.clone(), warnings: loaded.warnings, verified })
}

/// One pass of frames through a renderer and a writer thread: the GPU renders frame N+1
/// while frame N is encoded and written. The queue between them holds at most two frames,
/// so memory stays flat however many frames there are.
pub(crate) struct FramePass<'a> {
    pub out: &'a Path,
    pub format: Format,
    pub compression: Compression,
    /// The hash of each frame file already on disk (watch): a frame whose new bytes hash
    /// the same is not written again.
    pub on_disk: Option<&'a HashMap<u32, u64>>,
    /// Write a frame showing the same picture as the last one rendered by copy.
    pub copy_identical: bool,
    /// Threads encoding frames in parallel.
    pub encoders: usize,
    /// Asked before each frame; `true` ends the pass early (watch: a newer change came, or
    /// Ctrl-C).
    pub stop: &'a (dyn Fn() -> bool + Sync),
}

/// A frame a pass finished.
pub(crate) struct PassFrame {
    pub record: FrameRecord,
    /// The hash of the file's bytes.
    pub hash: u64,
    /// Whether the file was written (false: the same bytes were on disk already).
    pub written: bool,
    /// When the frame was on disk (or found to be there already).
    pub done: Instant,
}

pub(crate) struct PassDone {
    /// The frames finished, in order.
    pub frames: Vec<PassFrame>,
    /// Whether `stop` ended the pass before its last frame.
    pub stopped: bool,
}

impl FramePass<'_> {
    /// Renders `states` in order and writes each frame; a frame showing the same picture
    /// as the last one rendered is written from the same bytes without rendering. Each
    /// rendered image goes to `inspect` first (verification).
    ///
    /// The frames come from `states` one at a time, so a long animation holds only the
    /// few frames in flight, not all of them.
    pub fn run(
        &self,
        renderer: &mut FrameRenderer,
        scene: &Scene,
        states: impl Iterator<Item = Result<FrameState>>,
        progress: &Progress,
        mut inspect: impl FnMut(&FrameState, &ImageF32),
    ) -> Result<PassDone> {
        let encoding = scene.settings.encoding;
        let encoders = self.encoders.max(1);
        // Render thread -> encoder pool -> writer, each queue bounded: at most two frames
        // wait for an encoder, and the writer holds at most a few encoded ones to put
        // them back in order.
        let (work_tx, work_rx) = std::sync::mpsc::sync_channel::<(usize, Work)>(2);
        let (done_tx, done_rx) = std::sync::mpsc::sync_channel::<Result<Encoded>>(encoders + 2);
        // The encoders share the queue's receiver. The first one to stop (the writer gave
        // up on an error, or encoding failed) drops it, so the render thread's next send
        // fails and it stops too, instead of waiting forever on a full queue.
        let work_rx = std::sync::Mutex::new(Some(work_rx));
        let close_queue = || {
            if let Ok(mut receiver) = work_rx.lock() {
                receiver.take();
            }
        };
        let (rendered, written) = std::thread::scope(|scope| {
            for _ in 0..encoders {
                let (work_rx, done_tx, close_queue) = (&work_rx, done_tx.clone(), &close_queue);
                scope.spawn(move || loop {
                    let next = work_rx.lock().map_err(|_| ()).and_then(|r| match r.as_ref() {
                        Some(r) => r.recv().map_err(|_| ()),
                        None => Err(()),
                    });
                    let Ok((seq, work)) = next else {
                        close_queue();
                        break;
                    };
                    let encoded = match work {
                        Work::Frame { index, time, image, started } => {
                            encode(&image, encoding, self.format, self.compression).map(|bytes| {
                                let hash = content_hash(&bytes);
                                Encoded::Frame { seq, index, time, bytes, hash, started }
                            })
                        }
                        Work::Copy { index, time, of } => {
                            Ok(Encoded::Copy { seq, index, time, of })
                        }
                    };
                    let failed = encoded.is_err();
                    if done_tx.send(encoded).is_err() || failed {
                        close_queue();
                        break;
                    }
                });
            }
            drop(done_tx);
            let writer = scope.spawn(|| self.write_frames(done_rx, progress));
            let rendered = (|| -> Result<bool> {
                // One frame in flight: frame N+1 is submitted before frame N is read back.
                let mut in_flight: Option<(usize, FrameState, Instant, Pending)> = None;
                let mut finish = |renderer: &mut FrameRenderer,
                                  flight: Option<(usize, FrameState, Instant, Pending)>|
                 -> Result<bool> {
                    let Some((seq, state, started, pending)) = flight else { return Ok(true) };
                    let image = renderer.finish(pending)?;
                    inspect(&state, &image);
                    let work = Work::Frame { index: state.index, time: state.time, image, started };
                    // A closed queue: the writer stopped on an error, which it reports.
                    Ok(work_tx.send((seq, work)).is_ok())
                };
                // The last frame rendered: a frame showing the same picture is its copy.
                let mut previous: Option<FrameState> = None;
                for (seq, state) in states.enumerate() {
                    if (self.stop)() {
                        finish(renderer, in_flight.take())?;
                        return Ok(true);
                    }
                    let state = state?;
                    let started = Instant::now();
                    match &previous {
                        Some(last) if self.copy_identical && last.same_picture(&state) => {
                            if !finish(renderer, in_flight.take())? {
                                break;
                            }
                            let copy =
                                Work::Copy { index: state.index, time: state.time, of: last.index };
                            if work_tx.send((seq, copy)).is_err() {
                                break;
                            }
                        }
                        _ => {
                            let pending = renderer.submit(scene, &state)?;
                            previous = Some(state.clone());
                            if !finish(renderer, in_flight.replace((seq, state, started, pending)))?
                            {
                                break;
                            }
                        }
                    }
                }
                finish(renderer, in_flight.take())?;
                Ok(false)
            })();
            drop(work_tx);
            // A panic is a bug: it goes on up (exit 101, reported once by the panic hook)
            // rather than becoming an ordinary error.
            let written = writer.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (rendered, written)
        });
        let frames = written?;
        let stopped = rendered?;
        Ok(PassDone { frames, stopped })
    }

    /// The writer: takes encoded frames as the pool finishes them and writes them in the
    /// order they were rendered (a copy needs the bytes of the frame before it).
    fn write_frames(
        &self,
        receiver: std::sync::mpsc::Receiver<Result<Encoded>>,
        progress: &Progress,
    ) -> Result<Vec<PassFrame>> {
        let mut frames = Vec::new();
        let mut last: Vec<u8> = Vec::new();
        let mut last_hash = 0;
        let mut waiting = std::collections::BTreeMap::new();
        let mut next = 0;
        for encoded in receiver {
            let encoded = encoded?;
            let seq = match &encoded {
                Encoded::Frame { seq, .. } | Encoded::Copy { seq, .. } => *seq,
            };
            waiting.insert(seq, encoded);
            while let Some(encoded) = waiting.remove(&next) {
                next += 1;
                let (index, time, copy_of, render_ms) = match encoded {
                    Encoded::Frame { index, time, bytes, hash, started, .. } => {
                        last = bytes;
                        last_hash = hash;
                        (index, time, None, Some(started))
                    }
                    Encoded::Copy { index, time, of, .. } => (index, time, Some(of), None),
                };
                let file = frame_file_name_as(index, self.format);
                let path = self.out.join(&file);
                let same = self.on_disk.and_then(|d| d.get(&index)) == Some(&last_hash);
                if !same {
                    write_atomic(&path, &last)?;
                }
                let render_ms = render_ms.map_or(0.0, |s| s.elapsed().as_secs_f64() * 1e3);
                progress.frame(&path, index, time, render_ms, copy_of);
                frames.push(PassFrame {
                    record: FrameRecord { index, time, file, render_ms, copy_of },
                    hash: last_hash,
                    written: !same,
                    done: Instant::now(),
                });
            }
        }
        Ok(frames)
    }
}

/// A frame for the encoder pool.
enum Work {
    /// A rendered frame to encode and write.
    Frame { index: u32, time: f64, image: ImageF32, started: Instant },
    /// A frame identical to frame `of`, the last one rendered: the same bytes again.
    Copy { index: u32, time: f64, of: u32 },
}

/// A frame the encoder pool is done with, numbered in render order.
enum Encoded {
    Frame { seq: usize, index: u32, time: f64, bytes: Vec<u8>, hash: u64, started: Instant },
    Copy { seq: usize, index: u32, time: f64, of: u32 },
}

/// A progress bar on a terminal, one line per frame otherwise, nothing when quiet.
pub(crate) struct Progress {
    bar: Option<ProgressBar>,
    lines: bool,
}

impl Progress {
    pub fn new(quiet: bool, frames: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        if quiet {
            return Self { bar: None, lines: false };
        }
        if terminal && frames > 1 {
            let bar = ProgressBar::new(frames as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} [{bar:30}] {pos}/{len} frames, {per_sec}, eta {eta} {msg}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            return Self { bar: Some(bar), lines: false };
        }
        Self { bar: None, lines: true }
    }

    pub fn frame(&self, path: &Path, index: u32, time: f64, ms: f64, copy_of: Option<u32>) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
        } else if self.lines {
            let how = match copy_of {
                Some(i) => format!("copy of frame {i}"),
                None => format!("{ms:.1} ms"),
            };
            eprintln!("frame {} (t = {:.3} s): {} ({how})", index, time, path.display());
        }
    }

    /// A line of text that must show even with a progress bar (verification figures).
    pub fn line(&self, text: &str) {
        match &self.bar {
            Some(bar) => bar.println(text),
            None => eprintln!("{text}"),
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
