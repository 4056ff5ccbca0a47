//! The frame loop, the one place that drives a renderer over a job's frames into the
//! sinks: render -> encoder pool -> ordered atomic writer (and the video), with the
//! progress shown as it goes.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::atomic::write_atomic;
use crate::hash::{content_hash, sha256_hex};
use crate::image::ImageF32;
use crate::output::video::Video;
use crate::output::{encode, encode_png_rgb, frame_file_name_as, Compression, Format, FrameRecord};
use crate::render::{FrameRenderer, Submitted};
use crate::scene::{FrameState, Scene};
use crate::{Error, Result};

/// The frame loop: frames through a renderer, an encoder pool and a writer thread: the GPU renders frame N+1
/// while frame N is encoded and written. The queue between them holds at most two frames,
/// so memory stays flat however many frames there are.
pub struct FrameLoop<'a> {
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
    /// Asked before each frame; `true` ends the loop early (watch: a newer change came, or
    /// Ctrl-C).
    pub stop: &'a (dyn Fn() -> bool + Sync),
    /// Told of each frame file written, the moment it is in place (`watch` tells the
    /// preview, so the first frame of a reload shows before the others are done).
    pub written: Option<&'a (dyn Fn(&FrameRecord) + Sync)>,
    /// Whether frames are written as files (`render --video` without `--out`: not).
    pub write_files: bool,
    /// The video the frames also go to, in order (`render --video`).
    pub video: Option<&'a std::sync::Mutex<Video>>,
}

/// A frame the loop finished.
pub struct LoopFrame {
    pub record: FrameRecord,
    /// The hash of the file's bytes.
    pub hash: u64,
    /// Whether the file was written (false: the same bytes were on disk already).
    pub written: bool,
    /// When the frame was on disk (or found to be there already).
    pub done: Instant,
}

pub struct LoopDone {
    /// The frames finished, in order.
    pub frames: Vec<LoopFrame>,
    /// Whether `stop` ended the loop before its last frame.
    pub stopped: bool,
}

impl FrameLoop<'_> {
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
        inspect: impl FnMut(&FrameState, &ImageF32),
    ) -> Result<LoopDone> {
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
        let (rendered, written) = std::thread::scope(|scope| {
            for _ in 0..encoders {
                let (work_rx, done_tx) = (&work_rx, done_tx.clone());
                scope.spawn(move || self.encode_frames(work_rx, done_tx, scene.settings.encoding));
            }
            drop(done_tx);
            let writer = scope.spawn(|| self.write_frames(done_rx, progress));
            let rendered = self.render_frames(renderer, scene, states, inspect, &work_tx);
            drop(work_tx);
            // A panic is a bug: it goes on up (exit 101, reported once by the panic hook)
            // rather than becoming an ordinary error.
            let written = writer.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (rendered, written)
        });
        let frames = written?;
        let stopped = rendered?;
        Ok(LoopDone { frames, stopped })
    }

    /// An encoder of the pool: takes work from the shared queue until it closes, and hands
    /// each encoded frame to the writer; the first to stop closes the queue.
    fn encode_frames(
        &self,
        work_rx: &std::sync::Mutex<Option<std::sync::mpsc::Receiver<(usize, Work)>>>,
        done_tx: std::sync::mpsc::SyncSender<Result<Encoded>>,
        encoding: crate::image::Encoding,
    ) {
        let close_queue = || {
            if let Ok(mut receiver) = work_rx.lock() {
                receiver.take();
            }
        };
        loop {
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
                    self.encode_frame(&image, encoding).map(|(bytes, rgb)| {
                        let hash = content_hash(&bytes);
                        let sha256 = self.write_files.then(|| sha256_hex(&bytes));
                        Encoded::Frame { seq, index, time, bytes, rgb, hash, sha256, started }
                    })
                }
                Work::Copy { index, time, of } => Ok(Encoded::Copy { seq, index, time, of }),
            };
            let failed = encoded.is_err();
            if done_tx.send(encoded).is_err() || failed {
                close_queue();
                break;
            }
        }
    }

    /// A frame's file bytes (none when no file is written) and, for the video, its 8-bit
    /// codes (made once, when the file is an 8-bit PNG of the same codes).
    fn encode_frame(
        &self,
        image: &ImageF32,
        encoding: crate::image::Encoding,
    ) -> Result<(Vec<u8>, Option<Vec<u8>>)> {
        let rgb = self.video.is_some().then(|| image.to_rgb8(encoding));
        let bytes = match (&rgb, self.format) {
            _ if !self.write_files => Vec::new(),
            (Some(rgb), Format::Png) => {
                encode_png_rgb(rgb, (image.width, image.height), self.compression)?
            }
            _ => encode(image, encoding, self.format, self.compression)?,
        };
        Ok((bytes, rgb))
    }

    /// The render thread: one frame in flight (frame N+1 is submitted before frame N is
    /// read back), each finished image to `inspect` and then the encoders, a frame showing
    /// the same picture as the last one rendered sent as its copy. Returns whether `stop`
    /// ended it early; a closed queue (the writer stopped on an error, which it reports)
    /// ends it too.
    fn render_frames(
        &self,
        renderer: &mut FrameRenderer,
        scene: &Scene,
        states: impl Iterator<Item = Result<FrameState>>,
        mut inspect: impl FnMut(&FrameState, &ImageF32),
        work_tx: &std::sync::mpsc::SyncSender<(usize, Work)>,
    ) -> Result<bool> {
        let mut in_flight: Option<InFlight> = None;
        let mut finish = |renderer: &mut FrameRenderer, flight: Option<InFlight>| -> Result<bool> {
            let Some((seq, state, started, pending)) = flight else { return Ok(true) };
            let image = renderer.finish(pending)?;
            inspect(&state, &image);
            let work = Work::Frame { index: state.index, time: state.time, image, started };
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
                    let copy = Work::Copy { index: state.index, time: state.time, of: last.index };
                    if work_tx.send((seq, copy)).is_err() {
                        break;
                    }
                }
                _ => {
                    let pending = renderer.submit(scene, &state)?;
                    previous = Some(state.clone());
                    if !finish(renderer, in_flight.replace((seq, state, started, pending)))? {
                        break;
                    }
                }
            }
        }
        finish(renderer, in_flight.take())?;
        Ok(false)
    }

    /// The writer: takes encoded frames as the pool finishes them and writes them in the
    /// order they were rendered (a copy needs the bytes of the frame before it).
    fn write_frames(
        &self,
        receiver: std::sync::mpsc::Receiver<Result<Encoded>>,
        progress: &Progress,
    ) -> Result<Vec<LoopFrame>> {
        let mut frames = Vec::new();
        let mut last: Vec<u8> = Vec::new();
        let mut last_rgb: Vec<u8> = Vec::new();
        let mut last_hash = 0;
        let mut last_sha256 = None;
        // Without frame files, the progress names the video the frames go to.
        let video_path = match (self.write_files, self.video) {
            (false, Some(video)) => video.lock().ok().map(|v| v.path().to_path_buf()),
            _ => None,
        };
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
                    Encoded::Frame { index, time, bytes, rgb, hash, sha256, started, .. } => {
                        last = bytes;
                        last_rgb = rgb.unwrap_or_default();
                        last_hash = hash;
                        last_sha256 = sha256;
                        (index, time, None, Some(started))
                    }
                    Encoded::Copy { index, time, of, .. } => (index, time, Some(of), None),
                };
                let file = frame_file_name_as(index, self.format);
                let path = self.out.join(&file);
                let same = !self.write_files
                    || self.on_disk.and_then(|d| d.get(&index)) == Some(&last_hash);
                if !same {
                    write_atomic(&path, &last)?;
                }
                if let Some(video) = self.video {
                    let mut video =
                        video.lock().map_err(|_| Error::Internal("the video's lock".into()))?;
                    video.frame(&last_rgb)?;
                }
                let render_ms = render_ms.map_or(0.0, |s| s.elapsed().as_secs_f64() * 1e3);
                progress.frame(
                    video_path.as_deref().unwrap_or(&path),
                    index,
                    time,
                    render_ms,
                    copy_of,
                );
                let sha256 = last_sha256.clone();
                let record = FrameRecord { index, time, file, render_ms, copy_of, sha256 };
                if let (false, Some(told)) = (same, self.written) {
                    told(&record);
                }
                frames.push(LoopFrame {
                    record,
                    hash: last_hash,
                    written: !same,
                    done: Instant::now(),
                });
            }
        }
        Ok(frames)
    }
}

/// Renders frames `indices` of `scene` in order and hands each image to `each`, with one
/// frame in flight as in the frame loop (frame N+1 is submitted before frame N is read
/// back), for a caller that keeps frames in memory instead of writing them (`check`).
pub fn render_each(
    renderer: &mut FrameRenderer,
    scene: &Scene,
    indices: &[u32],
    mut each: impl FnMut(u32, ImageF32) -> Result<()>,
) -> Result<()> {
    let mut in_flight: Option<(u32, Submitted)> = None;
    for &index in indices {
        let state = scene.frame(index)?;
        let submitted = renderer.submit(scene, &state)?;
        if let Some((done, pending)) = in_flight.replace((index, submitted)) {
            each(done, renderer.finish(pending)?)?;
        }
    }
    match in_flight {
        Some((done, pending)) => each(done, renderer.finish(pending)?),
        None => Ok(()),
    }
}

/// A frame submitted and not read back yet: its place in the loop, its state, when it
/// started, the renderer's handle on it.
type InFlight = (usize, FrameState, Instant, Submitted);

/// A frame for the encoder pool.
enum Work {
    /// A rendered frame to encode and write.
    Frame { index: u32, time: f64, image: ImageF32, started: Instant },
    /// A frame identical to frame `of`, the last one rendered: the same bytes again.
    Copy { index: u32, time: f64, of: u32 },
}

/// A frame the encoder pool is done with, numbered in render order.
enum Encoded {
    Frame {
        seq: usize,
        index: u32,
        time: f64,
        bytes: Vec<u8>,
        /// The 8-bit codes, when a video takes them.
        rgb: Option<Vec<u8>>,
        hash: u64,
        /// Of the file's bytes, when a file is written (the manifest's record).
        sha256: Option<String>,
        started: Instant,
    },
    Copy {
        seq: usize,
        index: u32,
        time: f64,
        of: u32,
    },
}

/// A progress bar on a terminal, one line per frame otherwise, nothing when quiet.
pub struct Progress {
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
