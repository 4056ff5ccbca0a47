//! The one door every video goes through: the kind checked before any work, the writer of
//! that kind fed frame after frame, and the file renamed into place at the end (removed,
//! with ffmpeg stopped, when anything fails).

use super::kinds::{folder_of, Clip, VideoKind, VideoOptions};
use super::{apng, ffmpeg, gif};
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Checks what can be checked before any frame renders: the extension, the folder, and
/// for ffmpeg's kinds that ffmpeg runs. Returns the kind.
pub fn check(options: &VideoOptions) -> Result<VideoKind> {
    let kind = VideoKind::of(&options.path)?;
    let folder = folder_of(&options.path);
    if !folder.is_dir() {
        return Err(Error::User(format!(
            "--video {}: the folder {} does not exist; make it first",
            options.path.display(),
            folder.display()
        )));
    }
    if kind.needs_ffmpeg() {
        ffmpeg::check(options.ffmpeg.as_deref())?;
    }
    Ok(kind)
}

/// A video being written: 8-bit sRGB frames (`width * height * 3` bytes each) in order,
/// then [`Video::finish`] puts the file in place. Dropped unfinished, it removes what it
/// wrote.
pub struct Video {
    writer: Writer,
    path: PathBuf,
    temp: PathBuf,
    clip: Clip,
    written: u32,
    done: bool,
}

enum Writer {
    Apng(apng::ApngWriter),
    Gif(gif::GifWriter),
    Ffmpeg(ffmpeg::FfmpegWriter),
}

impl Video {
    /// Starts writing `options.path`, which [`check`] has passed.
    pub fn create(options: &VideoOptions, clip: Clip) -> Result<Self> {
        // The callers [`check`] before any work (ffmpeg found, the folder there); a missing
        // ffmpeg here is still an error, from its start.
        let kind = VideoKind::of(&options.path)?;
        let name = options
            .path
            .file_name()
            .map_or_else(|| "video".into(), |n| n.to_string_lossy().into_owned());
        let temp = folder_of(&options.path).join(format!(".{name}.partial"));
        let writer = match kind {
            VideoKind::Apng => Writer::Apng(apng::ApngWriter::create(&temp, clip, options.plays)?),
            VideoKind::Gif => Writer::Gif(gif::GifWriter::create(&temp, clip, options.plays)?),
            _ => Writer::Ffmpeg(ffmpeg::FfmpegWriter::start(&temp, clip, kind, options)?),
        };
        Ok(Self { writer, path: options.path.clone(), temp, clip, written: 0, done: false })
    }

    /// The file it writes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// How many frames it holds when finished.
    pub fn frames(&self) -> u32 {
        self.clip.frames
    }

    /// Adds the next frame.
    pub fn frame(&mut self, rgb: &[u8]) -> Result<()> {
        let expected = self.clip.width as usize * self.clip.height as usize * 3;
        if rgb.len() != expected {
            return Err(Error::Internal(format!(
                "a video frame of {} bytes for {}x{} ({expected})",
                rgb.len(),
                self.clip.width,
                self.clip.height
            )));
        }
        match &mut self.writer {
            Writer::Apng(w) => w.frame(rgb),
            Writer::Gif(w) => w.frame(rgb),
            Writer::Ffmpeg(w) => w.frame(rgb),
        }
        .map_err(|e| self.located(e))?;
        self.written += 1;
        Ok(())
    }

    /// Finishes the file and renames it into place.
    pub fn finish(self) -> Result<PathBuf> {
        self.finish_telling(&|_| {})
    }

    /// [`Video::finish`], telling `done` how many frames of a GIF's last pass (its palette
    /// mapping, which can only start once every frame is in) are written.
    pub fn finish_telling(mut self, done: &dyn Fn(u32)) -> Result<PathBuf> {
        if self.written != self.clip.frames {
            return Err(Error::Internal(format!(
                "the video got {} of its {} frames",
                self.written, self.clip.frames
            )));
        }
        let writer = std::mem::replace(&mut self.writer, Writer::Apng(apng::ApngWriter::none()));
        match writer {
            Writer::Apng(w) => w.finish(),
            Writer::Gif(w) => w.finish(done),
            Writer::Ffmpeg(w) => w.finish(),
        }
        .map_err(|e| self.located(e))?;
        std::fs::rename(&self.temp, &self.path).map_err(|e| Error::io(&self.path, e))?;
        self.done = true;
        Ok(self.path.clone())
    }

    fn located(&self, e: Error) -> Error {
        match e {
            Error::User(m) => Error::User(format!("--video {}: {m}", self.path.display())),
            other => other,
        }
    }
}

impl Drop for Video {
    fn drop(&mut self) {
        if !self.done {
            if let Writer::Ffmpeg(w) = &mut self.writer {
                w.kill();
            }
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}
