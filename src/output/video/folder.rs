//! `footlight encode DIR --video FILE`: a video made from frames already on disk (a
//! render's `--out`, or the folder the shards of a render farm filled), in frame order.

use std::path::{Path, PathBuf};

use super::kinds::{Clip, VideoOptions};
use super::writer::{check, Video};
use crate::{Error, Result};

/// What to encode.
#[derive(Clone, Debug)]
pub struct EncodeJob {
    pub dir: PathBuf,
    pub video: VideoOptions,
    /// Frames a second; else the folder's manifest.json says.
    pub fps: Option<f64>,
    /// Encode the frames there are when their numbers have gaps (else an error).
    pub allow_gaps: bool,
}

/// What was encoded: the video, its frames (their indices), its rate.
#[derive(Clone, Debug)]
pub struct Encoded {
    pub video: PathBuf,
    pub frames: Vec<u32>,
    pub fps: f64,
}

/// The frame files of `dir` (`frame_0000.png` ..., or `.exr`), by frame number.
fn frame_files(dir: &Path) -> Result<Vec<(u32, PathBuf)>> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut frames = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| Error::io(dir, e))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let number = name
            .strip_prefix("frame_")
            .and_then(|r| r.strip_suffix(".png").or_else(|| r.strip_suffix(".exr")))
            .and_then(|n| n.parse::<u32>().ok());
        if let Some(n) = number {
            frames.push((n, path));
        }
    }
    frames.sort();
    if let Some(w) = frames.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(Error::User(format!(
            "{}: frame {} is there twice ({} and {}); keep one",
            dir.display(),
            w[0].0,
            w[0].1.display(),
            w[1].1.display()
        )));
    }
    Ok(frames)
}

/// The folder's frame rate from its manifests (`manifest.json`, a shard's or a chunk's:
/// every part of a render has the same settings), the first in name order that gives one.
fn manifest_fps(dir: &Path) -> Option<f64> {
    let manifests = crate::output::Manifest::read_all(dir).ok()?;
    let fps = manifests.into_iter().map(|(_, m)| m.settings.fps);
    fps.into_iter().find(|f| f.is_finite() && *f > 0.0)
}

/// A frame file as 8-bit sRGB codes: a PNG's own (16-bit ones rounded), an EXR's linear
/// values encoded.
fn frame_rgb(path: &Path) -> Result<(u32, u32, Vec<u8>)> {
    if path.extension().is_some_and(|e| e == "exr") {
        let image = crate::output::read_image(path, crate::image::Encoding::Linear)?;
        let rgb = image.to_rgb8(crate::image::Encoding::Srgb);
        return Ok((image.width, image.height, rgb));
    }
    let decoded = image::open(path)
        .map_err(|e| Error::User(format!("{}: cannot read the frame: {e}", path.display())))?;
    let rgb = decoded.to_rgb8();
    Ok((rgb.width(), rgb.height(), rgb.into_raw()))
}

/// Encodes the frames of `job.dir` into `job.video`.
pub fn encode_folder(job: &EncodeJob) -> Result<Encoded> {
    check(&job.video)?;
    let frames = frame_files(&job.dir)?;
    let Some(&(first, ref first_path)) = frames.first() else {
        return Err(Error::User(format!(
            "{}: no frame files (frame_0000.png, ...) to encode",
            job.dir.display()
        )));
    };
    let last = frames[frames.len() - 1].0;
    let missing = (last - first + 1) as usize - frames.len();
    if missing > 0 && !job.allow_gaps {
        let mut have = frames.iter().map(|f| f.0).peekable();
        let gap = (first..=last).find(|n| have.next_if_eq(n).is_none()).unwrap_or(first);
        return Err(Error::User(format!(
            "{}: frames {first} to {last} lack {missing} (the first missing is frame {gap}); \
             render them, or encode what is there with --allow-gaps",
            job.dir.display()
        )));
    }
    let fps = job.fps.or_else(|| manifest_fps(&job.dir)).ok_or_else(|| {
        Error::User(format!(
            "{}: no manifest.json gives the frame rate; say it with --fps",
            job.dir.display()
        ))
    })?;
    let (width, height, _) = frame_rgb(first_path)?;
    let clip = Clip { width, height, fps, frames: frames.len() as u32 };
    let mut video = Video::create(&job.video, clip)?;
    for (_, path) in &frames {
        let (w, h, rgb) = frame_rgb(path)?;
        if (w, h) != (width, height) {
            return Err(Error::User(format!(
                "{}: is {w}x{h}, but the first frame is {width}x{height}; a video has one size",
                path.display()
            )));
        }
        video.frame(&rgb)?;
    }
    let path = video.finish()?;
    Ok(Encoded { video: path, frames: frames.iter().map(|f| f.0).collect(), fps })
}
