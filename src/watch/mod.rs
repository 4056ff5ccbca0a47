//! `footlight watch`: render, then re-render on every change of the script, the shader or
//! an asset, redoing only what the change touches, and never losing the last good state.
//!
//! A reload goes through the steps below, each only when something it depends on changed,
//! and commits nothing until all of them succeeded; on an error the last good shader,
//! scene, renderer (pipeline) and frames stay, and the change stays pending until the file
//! is fixed:
//! 1. read the shader file (a shader edit);
//! 2. run the script (a script or material-library edit), or reload a changed OBJ in
//!    place (an OBJ edit whose parts stay the same);
//! 3. rebuild the renderer on the same device, keeping the pipeline and every mesh buffer
//!    that did not change, or only rebuild the pipeline (a shader edit);
//! 4. render the frames whose picture may have changed (their evaluated state, or anything
//!    they are drawn with, differs from what made the file on disk), encode them, and write
//!    those whose bytes differ from the file's.

pub mod files;
pub mod status;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

use files::{FileWatcher, InputKind, Inputs, Looks, Message};
use status::{LastGood, Stage, State, Status, StatusError};

use crate::adapter::AdapterRecord;
use crate::frames::{render_indices, FrameSet};
use crate::hash::content_hash;
use crate::job::RenderJob;
use crate::job::{FrameLoop, Progress};
use crate::output::{FrameRecord, Manifest, SettingsRecord};
use crate::render::FrameRenderer;
use crate::render::ShaderSource;
use crate::scene::{FrameState, ObjReload, Scene, Settings};
use crate::script::{load_scene_cached, AssetCache};
use crate::serve::Preview;
use crate::{Error, Result};

/// A watch: the render it repeats, and how files are watched.
#[derive(Clone, Debug)]
pub struct WatchJob {
    pub render: RenderJob,
    /// How long a burst of file events must be quiet before it counts as one change.
    pub debounce: Duration,
    /// Poll the files instead of using the OS's file events.
    pub poll: bool,
    /// Serve the preview page at this address (`--serve`).
    pub serve: Option<std::net::SocketAddr>,
    /// The folder the watch was started in: status.json's paths are relative to it.
    pub started_in: PathBuf,
}

/// How long a file that became empty or disappeared is given to come back before that
/// counts as the change: an editor that truncates then writes, or deletes then creates,
/// is not reported as an error in between.
const SETTLE: Duration = Duration::from_millis(300);

/// A frame file on disk and what made it.
struct DiskFrame {
    /// The renderer generation that drew it: a new one means anything besides the frame's
    /// own state (shader, meshes, materials, settings) may look different.
    generation: u64,
    state: FrameState,
    hash: u64,
    record: FrameRecord,
}

/// Changes seen but not applied yet (applying failed, or has not run).
#[derive(Default)]
struct Pending {
    script: bool,
    shader: bool,
    objs: BTreeSet<PathBuf>,
    material_shaders: BTreeSet<PathBuf>,
    textures: BTreeSet<PathBuf>,
}

/// A reload done and not reported yet.
struct Outcome {
    trigger: String,
    /// When the change was seen.
    seen: Instant,
    result: Result<Applied, (Stage, Error)>,
}

impl Outcome {
    fn failed(&self) -> bool {
        self.result.is_err()
    }
}

/// What a successful reload did.
struct Applied {
    redone: Vec<String>,
    frames: usize,
    rendered: usize,
    written: usize,
    removed: usize,
    /// The frame files written and removed, for the preview's event.
    written_files: Vec<String>,
    removed_files: Vec<String>,
    first_done: Option<Instant>,
    last_done: Option<Instant>,
    /// Ended early for a newer change or Ctrl-C.
    stopped: bool,
}

struct Session<'a> {
    job: &'a WatchJob,
    shader: ShaderSource,
    scene: Option<Scene>,
    renderer: Option<FrameRenderer>,
    adapter: Option<AdapterRecord>,
    generation: u64,
    disk: BTreeMap<u32, DiskFrame>,
    pending: Pending,
    /// The last reload stopped before all frames were on disk.
    needs_frames: bool,
    status: Status,
    reload: u64,
    inputs: Inputs,
    watcher: FileWatcher,
    stop: Arc<AtomicBool>,
    touched: Arc<AtomicBool>,
    /// The preview server, told after each reload (frames and status are on disk first).
    preview: Option<Preview>,
    /// The OBJ and glTF models the script loaded (a glTF's images with it), kept for its
    /// next run.
    assets: AssetCache,
}

/// Runs the watch until `stop` is set (Ctrl-C) or a [`Message::Stop`] arrives. Returns an
/// error only for what no file edit can fix: an output folder that cannot be written, a
/// folder that cannot be watched, no GPU adapter.
pub fn run(
    job: &WatchJob,
    stop: Arc<AtomicBool>,
    sender: Sender<Message>,
    receiver: Receiver<Message>,
) -> Result<()> {
    let mut session = Session::open(job, stop.clone(), sender)?;
    let watched = session.watch_until_stopped(&receiver);
    // Whatever ended it, status.json no longer says a live process is watching.
    session.status.state = State::Stopped;
    session.write_status();
    if !job.render.quiet {
        eprintln!(
            "stopped watching; {} holds the frames of the last good reload",
            job.render.out.display()
        );
    }
    watched
}

/// The file events of a watch, taken in as changes.
struct Events<'r> {
    receiver: &'r Receiver<Message>,
    /// When the last event taken in arrived: an event within the debounce window of it is
    /// part of the same save (an editor's second write), not a save of its own.
    last_event: Option<Instant>,
    /// A message taken while deciding whether a failed reload is reported.
    next: Option<Message>,
}

/// One change: the inputs its events named, what they held before, and when it came.
struct Change {
    keys: BTreeSet<PathBuf>,
    before: BTreeMap<PathBuf, Option<u64>>,
    /// When the change was seen, and its latest event.
    seen: Instant,
    latest: Instant,
    /// Part of the save taken in before (within the debounce window of its last event).
    same_save: bool,
}

impl Events<'_> {
    /// The next change: every event that has arrived, then the files it names given
    /// [`SETTLE`] to come back when they look half-written. `None`: the watch ends.
    fn next_change(&mut self, session: &mut Session<'_>) -> Option<Change> {
        let (mut keys, first, mut latest) = self.take_events(session)?;
        let same_save = self
            .last_event
            .is_some_and(|t| first.saturating_duration_since(t) <= session.job.debounce);
        let seen = Instant::now();
        let mut before = session.inputs.snapshot(&keys);
        let mut looks = session.inputs.reread(&keys);
        let deadline = seen + SETTLE;
        while looks.iter().any(|(_, l)| *l != Looks::Present) && !session.stopped() {
            let now = Instant::now();
            if now >= deadline {
                break;
            }
            match self.receiver.recv_timeout(deadline - now) {
                Ok(Message::Touched(paths, at)) => {
                    session.touched.store(false, Ordering::SeqCst);
                    latest = latest.max(at);
                    let new: BTreeSet<PathBuf> =
                        paths.into_iter().filter(|p| !keys.contains(p)).collect();
                    before.extend(session.inputs.snapshot(&new));
                    keys.extend(new);
                    looks = session.inputs.reread(&keys);
                }
                Ok(Message::Stop) => session.stop.store(true, Ordering::SeqCst),
                Ok(Message::WatchError(text)) => eprintln!("warning: the file watcher: {text}"),
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => break,
            }
        }
        self.last_event = Some(latest);
        Some(Change { keys, before, seen, latest, same_save })
    }

    /// The next touched files, with those of every event already waiting: the paths, the
    /// first event's time and the latest's. `None`: stopped, or the watcher is gone.
    fn take_events(
        &mut self,
        session: &Session<'_>,
    ) -> Option<(BTreeSet<PathBuf>, Instant, Instant)> {
        let (mut keys, first, mut latest) = loop {
            let message = match self.next.take() {
                Some(message) => message,
                None => self.receiver.recv().ok()?,
            };
            match message {
                Message::Stop => return None,
                Message::WatchError(text) => {
                    eprintln!("warning: the file watcher: {text}");
                    if session.stopped() {
                        return None;
                    }
                }
                Message::Touched(paths, at) => {
                    break (paths.into_iter().collect::<BTreeSet<_>>(), at, at)
                }
            }
        };
        session.touched.store(false, Ordering::SeqCst);
        while let Ok(more) = self.receiver.try_recv() {
            match more {
                Message::Touched(paths, at) => {
                    keys.extend(paths);
                    latest = latest.max(at);
                }
                Message::Stop => session.stop.store(true, Ordering::SeqCst),
                Message::WatchError(text) => eprintln!("warning: the file watcher: {text}"),
            }
        }
        Some((keys, first, latest))
    }
}

/// Waits out the debounce window after the event at `latest` for one that changes an
/// input's content again (the rest of a save seen half-written). Returns whether one came,
/// and the message that ended the wait, to be handled next.
fn overtaken(
    receiver: &Receiver<Message>,
    inputs: &Inputs,
    mut latest: Instant,
    window: Duration,
) -> (bool, Option<Message>) {
    loop {
        let wait = (latest + window).saturating_duration_since(Instant::now());
        match receiver.recv_timeout(wait) {
            Ok(Message::Touched(paths, at)) => {
                if inputs.any_differs_on_disk(&paths) {
                    return (true, Some(Message::Touched(paths, at)));
                }
                // The same bytes again (a close after the write): the window goes on.
                latest = latest.max(at);
            }
            Ok(message) => return (false, Some(message)),
            Err(_) => return (false, None),
        }
    }
}

/// The file names of `paths`, for a reload line.
fn names(paths: &BTreeSet<PathBuf>) -> String {
    let names: Vec<String> = paths
        .iter()
        .map(|p| {
            p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into())
        })
        .collect();
    names.join(", ")
}

fn ms(since: Instant) -> String {
    millis(since.elapsed())
}

fn millis(d: Duration) -> String {
    let ms = d.as_secs_f64() * 1e3;
    if ms < 10.0 {
        format!("{ms:.1} ms")
    } else if ms < 10_000.0 {
        format!("{ms:.0} ms")
    } else {
        format!("{:.1} s", ms / 1e3)
    }
}

/// Whether two scenes draw their objects the same way: everything besides the per-frame
/// state (which the frames compare themselves).
fn same_look(a: &Scene, b: &Scene) -> bool {
    // The frame count and rate change which states there are, which the frames compare.
    let settings = |s: &Settings| Settings { loc: None, frames: None, fps: 0.0, ..s.clone() };
    settings(&a.settings) == settings(&b.settings)
        && a.materials == b.materials
        && a.shaders == b.shaders
        && a.meshes.len() == b.meshes.len()
        && a.meshes.iter().zip(&b.meshes).all(|(x, y)| Arc::ptr_eq(x, y) || x == y)
        && a.textures.len() == b.textures.len()
        && a.textures.iter().zip(&b.textures).all(|(x, y)| Arc::ptr_eq(x, y) || x == y)
}

/// The step an error belongs to, from the file it is in.
fn stage_of(error: &Error, script: &Path, shader: &Path, scene: &Scene) -> Stage {
    let key = |p: &Path| files::watch_key(p);
    match error.location() {
        Some(loc) if key(&loc.file) == key(script) => Stage::Script,
        Some(loc) if key(&loc.file) == key(shader) => Stage::Shader,
        // A material's own shader, which the pipeline build reports in its file.
        Some(loc) if scene.shaders.iter().any(|m| key(&m.path) == key(&loc.file)) => Stage::Shader,
        Some(_) => Stage::Asset,
        None => Stage::Render,
    }
}

/// The line a finished reload prints: what was redone, the frames rendered, written,
/// unchanged and removed, and how long after the change (`seen`) the frames were on disk.
fn reload_line(heading: &str, applied: &Applied, starting: bool, seen: Instant) -> String {
    let frames = match applied.frames {
        1 => "1 frame".to_string(),
        n => format!("{n} frames"),
    };
    let mut line = format!("{heading}: ");
    if !applied.redone.is_empty() {
        line += &format!("{}; ", applied.redone.join(", "));
    }
    let unchanged = applied.frames - applied.rendered;
    line += &format!("{frames}: {} rendered, {} written", applied.rendered, applied.written);
    if !applied.stopped {
        line += &format!(", {unchanged} unchanged");
    }
    if applied.removed > 0 {
        line += &format!(", {} removed past the new end", applied.removed);
    }
    let total = applied.last_done.unwrap_or_else(Instant::now) - seen;
    if starting {
        line += &format!("; in {}", millis(total));
    } else if applied.stopped {
        line += &format!(
            "; stopped after {} for a newer change (the rest follow)",
            millis(seen.elapsed())
        );
    } else {
        match applied.first_done {
            Some(first) if applied.written > 1 => {
                line += &format!(
                    "; first new frame {}, last {} after the change was seen",
                    millis(first - seen),
                    millis(total)
                )
            }
            Some(_) => line += &format!("; {} after the change was seen", millis(total)),
            None => line += &format!("; done {} after the change", millis(total)),
        }
    }
    line
}

/// The renderer for `scene` and `shader`: opened the first time, rebuilt for a new
/// scene (keeping what did not change), or given the new shader. Returns a renderer to
/// put in place (none: the current one, changed in place or not at all) and whether a
/// pipeline was compiled.
fn changed_renderer(
    (renderer, adapter): (&mut Option<FrameRenderer>, &mut Option<AdapterRecord>),
    job: &RenderJob,
    scene: &Scene,
    shader: &ShaderSource,
    change: RendererChange,
    redone: &mut Vec<String>,
) -> Result<(Option<FrameRenderer>, bool)> {
    let started = Instant::now();
    Ok(match renderer {
        None => {
            let opened = FrameRenderer::open(job.backend, scene, shader)?;
            for w in &opened.warnings {
                eprintln!("warning: {w}");
            }
            redone.push(format!("opened {} ({})", opened.renderer.describe(), ms(started)));
            *adapter = Some(opened.adapter);
            (Some(opened.renderer), true)
        }
        Some(renderer) if change.new_scene => {
            let renderer = renderer.rebuild(scene, shader)?;
            let compiled = renderer.compiled_pipeline();
            if compiled {
                redone.push(format!("built the pipeline ({})", ms(started)));
            }
            (Some(renderer), compiled)
        }
        Some(renderer) if change.shader_changed => {
            renderer.set_shader(shader)?;
            redone.push(match renderer {
                FrameRenderer::Gpu(_) => format!("built the pipeline ({})", ms(started)),
                FrameRenderer::Cpu => {
                    "checked the shader (the CPU reference renderer does not use it)".into()
                }
            });
            (None, renderer.compiled_pipeline())
        }
        Some(_) => (None, false),
    })
}

/// What changed for the renderer: the scene, the shader's text.
#[derive(Clone, Copy)]
struct RendererChange {
    new_scene: bool,
    shader_changed: bool,
}

/// What kind of input an asset of `scene` is, for what its change redoes.
fn input_kind(scene: &Scene, asset: &Path) -> InputKind {
    if scene.obj_assets.iter().any(|o| o.path == *asset) {
        InputKind::Obj
    } else if scene.shaders.iter().any(|s| s.path == *asset) {
        InputKind::MaterialShader
    } else if scene.textures.iter().any(|t| t.path == *asset) {
        InputKind::Texture
    } else {
        InputKind::Other
    }
}

impl Session<'_> {
    /// Opens a watch: the output folder, the preview, the file watcher; says what it
    /// watches.
    fn open<'a>(
        job: &'a WatchJob,
        stop: Arc<AtomicBool>,
        sender: Sender<Message>,
    ) -> Result<Session<'a>> {
        let out = &job.render.out;
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let preview = job.serve.map(|addr| Preview::start(addr, out)).transpose()?;
        if let Some(preview) = &preview {
            // Printed even with --quiet: with port 0 it is the only way to know the address.
            eprintln!("{}", preview.announce());
        }
        let touched = Arc::new(AtomicBool::new(false));
        let inputs = Inputs::default();
        let watcher = FileWatcher::new(job.poll, sender, inputs.shared_keys(), touched.clone())?;
        let shader = match &job.render.shader {
            Some(path) => ShaderSource { text: String::new(), path: path.clone() },
            None => ShaderSource::builtin(),
        };
        let mut session = Session {
            job,
            shader,
            scene: None,
            renderer: None,
            adapter: None,
            generation: 0,
            disk: BTreeMap::new(),
            pending: Pending {
                script: true,
                shader: job.render.shader.is_some(),
                ..Default::default()
            },
            needs_frames: false,
            assets: AssetCache::default(),
            status: Status::new(&job.render.script, &job.started_in),
            reload: 0,
            inputs,
            watcher,
            stop,
            touched,
            preview,
        };
        session.watch_inputs(&[])?;
        if !job.render.quiet {
            let names: Vec<String> =
                session.inputs.shown().iter().map(|p| p.display().to_string()).collect();
            eprintln!(
                "watching {} ({}, debounce {} ms); frames go to {}; Ctrl-C stops",
                names.join(", "),
                if session.watcher.is_polling() { "polling" } else { "file events" },
                job.debounce.as_millis(),
                out.display()
            );
        }
        Ok(session)
    }

    fn stopped(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    /// Takes in a change: reloads what it changed and reports it, unless the files hold
    /// what they held (a save with the same content), or a reload that failed is overtaken
    /// by the rest of its save.
    fn take_change(&mut self, change: Change, events: &mut Events<'_>) -> Result<()> {
        let Change { keys, before, seen, latest, same_save } = change;
        let changed = self.inputs.changed_since(&before);
        if changed.is_empty() {
            // The rest of a save already reloaded says nothing; a save of its own does.
            if !self.job.render.quiet && !same_save {
                eprintln!("{}: saved with the same content; nothing to redo", names(&keys));
            }
            if self.needs_frames {
                let resumed = self.reload("resume".into(), seen)?;
                self.report(resumed);
            }
            return Ok(());
        }
        for (key, kind, _) in &changed {
            match kind {
                InputKind::Script | InputKind::Other => self.pending.script = true,
                InputKind::Shader => self.pending.shader = true,
                InputKind::Obj => {
                    self.pending.objs.insert(key.clone());
                }
                InputKind::MaterialShader => {
                    self.pending.material_shaders.insert(key.clone());
                }
                InputKind::Texture => {
                    self.pending.textures.insert(key.clone());
                }
            }
        }
        let shown: BTreeSet<PathBuf> = changed.into_iter().map(|(_, _, p)| p).collect();
        let outcome = self.reload(format!("{} changed", names(&shown)), seen)?;
        if outcome.failed() {
            // A file read while its editor was still writing it can fail to parse; the
            // editor's next write comes within the window. Then that state never was the
            // file as saved, and is not reported: the change stays pending, and the next
            // change reloads the new content.
            let (overtaken, message) =
                overtaken(events.receiver, &self.inputs, latest, self.job.debounce);
            events.next = message;
            if overtaken {
                return Ok(());
            }
        }
        self.report(outcome);
        Ok(())
    }
    /// Sets the inputs from the last good scene (or the script and shader alone) and
    /// watches their folders.
    fn watch_inputs(&mut self, assets: &[(PathBuf, InputKind)]) -> Result<()> {
        let mut wanted = vec![(self.job.render.script.clone(), InputKind::Script)];
        if let Some(shader) = &self.job.render.shader {
            wanted.push((shader.clone(), InputKind::Shader));
        }
        wanted.extend_from_slice(assets);
        self.inputs.set(&wanted);
        self.watcher.watch(&self.inputs.folders())?;
        self.status.set_watching(&self.inputs.shown());
        Ok(())
    }

    /// The first render, then a reload for each change, until `stop` is set or a
    /// [`Message::Stop`] arrives.
    fn watch_until_stopped(&mut self, receiver: &Receiver<Message>) -> Result<()> {
        let start = self.reload("start".into(), Instant::now())?;
        self.report(start);
        let mut events = Events { receiver, last_event: None, next: None };
        while !self.stop.load(Ordering::SeqCst) {
            let Some(change) = events.next_change(self) else { break };
            if self.stop.load(Ordering::SeqCst) {
                break;
            }
            self.take_change(change, &mut events)?;
        }
        Ok(())
    }

    fn write_status(&mut self) {
        if let Err(e) = self.status.write(&self.job.render.out) {
            eprintln!("warning: {e}");
        }
    }

    /// One reload: applies the pending changes. What it did is reported by
    /// [`Session::report`] (its line, status.json, the preview), which the caller may skip
    /// for a failure that a newer change overtakes. Returns an error only when the watch
    /// cannot go on (no GPU adapter).
    fn reload(&mut self, trigger: String, seen: Instant) -> Result<Outcome> {
        self.status.state = State::Rendering;
        self.status.reload = self.reload;
        self.write_status();
        match self.apply_or_report_panic() {
            Err((_, error)) if self.reload == 0 && matches!(error, Error::NoAdapter(_)) => {
                Err(error)
            }
            result => Ok(Outcome { trigger, seen, result }),
        }
    }

    /// Reports a reload: status.json, then the preview's event, then its line on stderr.
    fn report(&mut self, outcome: Outcome) {
        let Outcome { trigger, seen, result } = outcome;
        let heading = match self.reload {
            0 => "start".to_string(),
            n => format!("reload {n} ({trigger})"),
        };
        let mut changed: (Vec<String>, Vec<String>) = Default::default();
        // Printed once status.json says the same: a reader that sees the line finds the
        // state it reports there.
        let report = match result {
            Ok(applied) => {
                changed = (applied.written_files.clone(), applied.removed_files.clone());
                let line = reload_line(&heading, &applied, self.reload == 0, seen);
                if !applied.stopped {
                    self.record_good(applied, seen);
                }
                if self.job.render.quiet {
                    Vec::new()
                } else {
                    vec![line]
                }
            }
            Err((stage, error)) => {
                let kept = match (&self.scene, self.disk.is_empty()) {
                    (Some(_), false) => "keeping the last good frames",
                    _ => "no good frames yet",
                };
                let line =
                    format!("{heading}: {} error ({kept}; fix the file to go on):", stage.name());
                self.status.state = State::Error;
                self.status.error = Some(StatusError::new(stage, &error, self.status.base()));
                vec![line, error.to_string()]
            }
        };
        self.write_status();
        self.publish(&changed.0, &changed.1);
        for line in report {
            eprintln!("{line}");
        }
        self.reload += 1;
    }

    /// [`Session::apply`], with a panic turned into an internal error: a panic is a bug,
    /// but it must not end the watch. The renderer may be inconsistent, so a new one is
    /// made on the next change.
    fn apply_or_report_panic(&mut self) -> Result<Applied, (Stage, Error)> {
        let mut redone = Vec::new();
        std::panic::catch_unwind(AssertUnwindSafe(|| self.apply(&mut redone))).unwrap_or_else(
            |panic| {
                self.renderer = None;
                self.pending.script = true;
                let what = crate::error::panic_text(&*panic);
                Err((
                    Stage::Render,
                    Error::Internal(format!(
                        "{what}; the renderer is made again on the next change"
                    )),
                ))
            },
        )
    }

    /// status.json's account of a reload that finished.
    fn record_good(&mut self, applied: Applied, seen: Instant) {
        let total = applied.last_done.unwrap_or_else(Instant::now) - seen;
        self.status.state = State::Ok;
        self.status.error = None;
        self.status.last_good = Some(LastGood {
            time: status::now(),
            reload: self.reload,
            redone: applied.redone,
            total_ms: total.as_secs_f64() * 1e3,
            first_frame_ms: applied.first_done.map(|f| (f - seen).as_secs_f64() * 1e3),
            frames: applied.frames,
            rendered: applied.rendered,
            written: applied.written,
        });
    }

    /// Tells the preview a reload is done. After the frames, the manifest and status.json
    /// are on disk: a page that reads them on this event sees this reload whole.
    fn publish(&self, written: &[String], removed: &[String]) {
        if let Some(preview) = &self.preview {
            preview.publish_reload(self.reload, self.status.state.name(), written, removed);
        }
    }

    /// Runs the script; returns its scene and the hash of the text it ran.
    fn run_script(&self, redone: &mut Vec<String>) -> Result<(Scene, u64), (Stage, Error)> {
        let started = Instant::now();
        let job = &self.job.render;
        // Read here, not by the loader: the hash of the text that ran is what the watch
        // then compares the file on disk against.
        let source = std::fs::read_to_string(&job.script)
            .map_err(|e| (Stage::Script, Error::io(&job.script, e)))?;
        let hash = content_hash(source.as_bytes());
        let loaded = load_scene_cached(&job.script, &source, &job.limits, Some(&self.assets))
            .map_err(|e| (Stage::Script, e))?;
        for w in &loaded.warnings {
            eprintln!("warning: {w}");
        }
        let mut scene = loaded.scene;
        job.override_settings(&mut scene);
        redone.push(format!("ran the script ({})", ms(started)));
        Ok((scene, hash))
    }

    /// Applies the pending changes, in four steps: the shader's text, the scene, the
    /// renderer, the frames. Nothing is changed until the first three have succeeded, so a
    /// broken file leaves the last good state.
    fn apply(&mut self, redone: &mut Vec<String>) -> Result<Applied, (Stage, Error)> {
        let reload_started = Instant::now();
        let job = &self.job.render;
        // 1. The shader's text.
        let shader = match (&job.shader, self.pending.shader) {
            (Some(path), true) => {
                let read = ShaderSource::from_file(path).map_err(|e| (Stage::Shader, e))?;
                self.inputs.saw(path, read.text.as_bytes());
                read
            }
            _ => self.shader.clone(),
        };
        let shader_changed = shader != self.shader;
        // 2. The scene.
        let (new_scene, script_read) = self.changed_scene(redone)?;
        if let Some(hash) = script_read {
            self.inputs.saw_hash(&job.script, hash);
        }
        let script_ran = script_read.is_some();
        let scene = match (&new_scene, &self.scene) {
            (Some(s), _) | (None, Some(s)) => s,
            (None, None) => unreachable!("the script runs when there is no scene"),
        };
        let indices =
            render_indices(&job.frames, job.shard, scene.frame_count(), scene.is_animated())
                .map_err(|e| (Stage::Script, e))?;
        let states = indices.iter().map(|&i| scene.frame(i)).collect::<Result<Vec<_>>>();
        let states = states.map_err(|e| (Stage::Script, e))?;
        // 3. The renderer.
        let change = RendererChange { new_scene: new_scene.is_some(), shader_changed };
        let stage = |e: Error| (stage_of(&e, &job.script, &self.shader.path, scene), e);
        let slot = (&mut self.renderer, &mut self.adapter);
        let (rebuilt, compiled) =
            changed_renderer(slot, job, scene, &shader, change, redone).map_err(stage)?;
        self.commit(new_scene, shader, rebuilt, compiled, script_ran);
        // 4. The frames.
        let mut applied = self.render_frames(&states, redone)?;
        if applied.stopped {
            return Ok(applied);
        }
        if job.frames == FrameSet::All {
            self.remove_frames_past(&indices, &mut applied);
        }
        let total_ms = reload_started.elapsed().as_secs_f64() * 1e3;
        let scene = self.scene.as_ref().expect("committed above");
        self.write_manifest(scene, &indices, total_ms).map_err(|e| (Stage::Render, e))?;
        Ok(applied)
    }

    /// The scene after the pending changes, when they change it: the script run again,
    /// or the last scene with its changed material shaders and OBJ files read again (an OBJ
    /// whose parts changed runs the script). Also, when the script ran, the hash of its
    /// text.
    fn changed_scene(
        &self,
        redone: &mut Vec<String>,
    ) -> Result<(Option<Scene>, Option<u64>), (Stage, Error)> {
        if self.pending.script || self.scene.is_none() {
            let (scene, hash) = self.run_script(redone)?;
            return Ok((Some(scene), Some(hash)));
        }
        let Some(last) = self.scene.as_ref().filter(|_| {
            !self.pending.objs.is_empty()
                || !self.pending.material_shaders.is_empty()
                || !self.pending.textures.is_empty()
        }) else {
            return Ok((None, None));
        };
        let mut scene = last.clone();
        for path in &self.pending.material_shaders {
            let started = Instant::now();
            if scene.reload_shader(path).map_err(|e| (Stage::Shader, e))? {
                let name = names(&BTreeSet::from([path.clone()]));
                redone.push(format!("read {name} again ({})", ms(started)));
            }
        }
        for path in &self.pending.textures {
            let started = Instant::now();
            // A broken image is an error in its file; the last good frames stay.
            if scene.reload_texture(path).map_err(|e| (Stage::Asset, e))? {
                let name = names(&BTreeSet::from([path.clone()]));
                redone.push(format!("reloaded the texture {name} ({})", ms(started)));
            }
        }
        for path in &self.pending.objs {
            let started = Instant::now();
            let name = names(&BTreeSet::from([path.clone()]));
            match scene.reload_obj(path).map_err(|e| (Stage::Asset, e))? {
                ObjReload::Replaced { meshes } => {
                    redone.push(format!("reloaded {name} ({meshes} mesh(es), {})", ms(started)))
                }
                ObjReload::NeedsScript(why) => {
                    redone.push(format!("{name}: {why}"));
                    let (scene, hash) = self.run_script(redone)?;
                    return Ok((Some(scene), Some(hash)));
                }
            }
        }
        Ok((Some(scene), None))
    }

    /// Puts the new state in place, once everything that could fail has succeeded; a new
    /// look (or a new pipeline) starts a new generation of frames.
    fn commit(
        &mut self,
        new_scene: Option<Scene>,
        shader: ShaderSource,
        rebuilt: Option<FrameRenderer>,
        compiled: bool,
        script_ran: bool,
    ) {
        let look_changed = match (&new_scene, &self.scene) {
            (Some(new), Some(old)) => !same_look(new, old),
            (Some(_), None) => true,
            (None, _) => false,
        };
        if look_changed || compiled {
            self.generation += 1;
        }
        self.shader = shader;
        if let Some(scene) = new_scene {
            self.scene = Some(scene);
        }
        if let Some(renderer) = rebuilt {
            self.renderer = Some(renderer);
        }
        self.pending = Pending::default();
        if script_ran {
            let scene = self.scene.as_ref().expect("committed above");
            // A file the scene missed (an OBJ's MTL) runs the script again once written.
            let missed = scene.absent_assets.iter().map(|a| (a.clone(), InputKind::Other));
            let assets: Vec<(PathBuf, InputKind)> = scene
                .assets
                .iter()
                .map(|a| (a.clone(), input_kind(scene, a)))
                .chain(missed)
                .collect();
            // A folder that cannot be watched is reported; the render still goes on.
            if let Err(e) = self.watch_inputs(&assets) {
                eprintln!("warning: {e}");
            }
        }
    }

    /// The frames of `states` not on disk as they are now; the frame the preview shows
    /// first (without a preview the first is frame 0, or the start of --frames), the rest
    /// in order.
    fn frames_to_render(&self, states: &[FrameState]) -> Vec<FrameState> {
        let out = &self.job.render.out;
        let current = |d: &DiskFrame, s: &FrameState| {
            d.generation == self.generation && d.state == *s && out.join(&d.record.file).exists()
        };
        let mut to_render: Vec<FrameState> = states
            .iter()
            .filter(|s| !self.disk.get(&s.index).is_some_and(|d| current(d, s)))
            .cloned()
            .collect();
        let focus = self.preview.as_ref().and_then(Preview::focus);
        if let Some(at) = focus.and_then(|f| to_render.iter().position(|s| s.index == f)) {
            to_render[..=at].rotate_right(1);
        }
        to_render
    }

    /// Renders the frames of `states` that are not on disk as they are now, and records
    /// what it wrote.
    fn render_frames(
        &mut self,
        states: &[FrameState],
        redone: &[String],
    ) -> Result<Applied, (Stage, Error)> {
        let job = &self.job.render;
        let scene = self.scene.as_ref().expect("committed before the frames");
        let out = &job.out;
        let to_render = self.frames_to_render(states);
        let on_disk: HashMap<u32, u64> = self.disk.iter().map(|(i, d)| (*i, d.hash)).collect();
        let (stop, touched, inputs) = (&self.stop, &self.touched, &self.inputs);
        // A newer change stops the render after the frame in progress; an event that
        // leaves every input as this reload read it does not.
        let stop_now = || {
            stop.load(Ordering::SeqCst)
                || (touched.load(Ordering::SeqCst) && {
                    let differ = inputs.differ_on_disk();
                    if !differ {
                        touched.store(false, Ordering::SeqCst);
                    }
                    differ
                })
        };
        // Each frame goes to the preview the moment its file is in place.
        let (preview, reload) = (&self.preview, self.reload);
        let tell = |record: &FrameRecord| {
            if let Some(preview) = preview {
                preview.publish_frame(reload, &record.file);
            }
        };
        let frame_loop = FrameLoop {
            out,
            format: job.format,
            compression: job.compression,
            on_disk: Some(&on_disk),
            copy_identical: true,
            encoders: job.encoders,
            stop: &stop_now,
            written: Some(&tell),
            write_files: true,
            video: None,
        };
        let renderer = self.renderer.as_mut().expect("opened before the frames");
        let progress = Progress::new(true, to_render.len());
        let done = frame_loop
            .run(renderer, scene, to_render.iter().cloned().map(Ok), &progress, |_, _| {})
            .map_err(|e| (Stage::Render, e))?;
        let written: Vec<_> = done.frames.iter().filter(|f| f.written).collect();
        let applied = Applied {
            redone: redone.to_vec(),
            frames: states.len(),
            rendered: done.frames.len(),
            written: written.len(),
            removed: 0,
            written_files: written.iter().map(|f| f.record.file.clone()).collect(),
            removed_files: Vec::new(),
            first_done: written.first().map(|f| f.done),
            last_done: written.last().map(|f| f.done),
            stopped: done.stopped,
        };
        let by_index: HashMap<u32, &FrameState> = states.iter().map(|s| (s.index, s)).collect();
        for frame in done.frames {
            let index = frame.record.index;
            let (state, hash, record) = (by_index[&index].clone(), frame.hash, frame.record);
            self.disk.insert(index, DiskFrame { generation: self.generation, state, hash, record });
        }
        self.needs_frames = done.stopped;
        Ok(applied)
    }

    /// Removes the frames on disk past the scene's new end (when the whole animation is
    /// rendered, not a range of it).
    fn remove_frames_past(&mut self, indices: &[u32], applied: &mut Applied) {
        let out = &self.job.render.out;
        let wanted: BTreeSet<u32> = indices.iter().copied().collect();
        let past: Vec<u32> = self.disk.keys().filter(|i| !wanted.contains(i)).copied().collect();
        for index in past {
            if let Some(d) = self.disk.remove(&index) {
                if std::fs::remove_file(out.join(&d.record.file)).is_ok() {
                    applied.removed += 1;
                    applied.removed_files.push(d.record.file);
                }
            }
        }
    }

    fn write_manifest(&self, scene: &Scene, indices: &[u32], total_ms: f64) -> Result<()> {
        let job = &self.job.render;
        let Some(adapter) = self.adapter.clone() else { return Ok(()) };
        let frames =
            indices.iter().filter_map(|i| Some(self.disk.get(i)?.record.clone())).collect();
        let settings = SettingsRecord::new(
            &scene.settings,
            scene.frame_count(),
            (job.format, job.compression),
        );
        let manifest = Manifest::new(&job.script, adapter, settings, frames, total_ms);
        manifest.write(&job.out)
    }
}
