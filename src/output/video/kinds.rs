//! The kinds of video footlight writes and what every writer is told: the frames' size,
//! rate and number, the options, and the frame delays each format keeps time with.

use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// What kind of file a video is, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VideoKind {
    /// `.apng`, `.png`: animated PNG, lossless.
    Apng,
    /// `.gif`: one palette for the whole animation, error-diffusion dithered.
    Gif,
    /// `.mp4`, `.mov`, `.mkv`: H.264 (yuv420p) through ffmpeg.
    H264(Container),
    /// `.webm`: VP9 through ffmpeg.
    Vp9,
}

/// The container ffmpeg writes H.264 into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Container {
    Mp4,
    Mov,
    Mkv,
}

impl VideoKind {
    /// The kind a file name asks for.
    pub fn of(path: &Path) -> Result<Self> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        Ok(match ext.as_deref() {
            Some("apng" | "png") => Self::Apng,
            Some("gif") => Self::Gif,
            Some("mp4") => Self::H264(Container::Mp4),
            Some("mov") => Self::H264(Container::Mov),
            Some("mkv") => Self::H264(Container::Mkv),
            Some("webm") => Self::Vp9,
            _ => {
                return Err(Error::User(format!(
                    "--video {}: footlight writes .apng (or .png), .gif, .mp4, .webm, .mkv and \
                     .mov; name the file with one of those extensions",
                    path.display()
                )))
            }
        })
    }

    /// Whether ffmpeg writes it.
    pub fn needs_ffmpeg(self) -> bool {
        matches!(self, Self::H264(_) | Self::Vp9)
    }
}

/// How a video is written.
#[derive(Clone, Debug)]
pub struct VideoOptions {
    pub path: PathBuf,
    /// ffmpeg's CRF (`--video-quality`): lower is better; default 18 for H.264, 31 for VP9.
    pub quality: Option<u32>,
    /// How many times an animated PNG or GIF plays: 0 (the default) for ever.
    pub plays: u32,
    /// The ffmpeg to run (`--ffmpeg`); else `ffmpeg` on PATH.
    pub ffmpeg: Option<PathBuf>,
}

impl VideoOptions {
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into(), quality: None, plays: 0, ffmpeg: None }
    }
}

pub fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The frames' size, rate and number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clip {
    pub width: u32,
    pub height: u32,
    pub fps: f64,
    pub frames: u32,
}

/// `1 / fps` seconds as a fraction `num / den` of 16-bit numbers (APNG's frame delay), the
/// closest there is.
pub fn frame_delay(fps: f64) -> (u16, u16) {
    let mut best = (1u16, fps.round().clamp(1.0, 65535.0) as u16);
    let mut error = f64::INFINITY;
    for num in 1..=65535u32 {
        let den = (fps * num as f64).round();
        if !(1.0..=65535.0).contains(&den) {
            continue;
        }
        let e = (num as f64 / den - 1.0 / fps).abs();
        if e < error - 1e-15 {
            (best, error) = ((num as u16, den as u16), e);
        }
        if e < 1e-12 {
            break;
        }
    }
    best
}

/// GIF delays in hundredths of a second, frame after frame, rounded so that the frames
/// end where `frames / fps` says (24 fps is 4, 4, 5, 4, 4, 4, ... centiseconds): frame `k`
/// lasts `round(100 (k + 1) / fps) - round(100 k / fps)`.
pub fn gif_delay(k: u32, fps: f64) -> u16 {
    let end = |k: u32| (100.0 * k as f64 / fps).round();
    (end(k + 1) - end(k)).clamp(0.0, 65535.0) as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_keep_the_frame_rate_over_the_whole_animation() {
        assert_eq!(frame_delay(24.0), (1, 24));
        assert_eq!(frame_delay(30000.0 / 1001.0), (1001, 30000));
        let total: u32 = (0..240).map(|k| gif_delay(k, 24.0) as u32).sum();
        assert_eq!(total, 1000, "240 frames at 24 fps are 10 s");
        let first: Vec<u16> = (0..6).map(|k| gif_delay(k, 24.0)).collect();
        assert_eq!(first, [4, 4, 5, 4, 4, 4]);
    }

    #[test]
    fn the_extension_names_the_kind() {
        assert_eq!(VideoKind::of(Path::new("a.MP4")).unwrap(), VideoKind::H264(Container::Mp4));
        assert_eq!(VideoKind::of(Path::new("a.png")).unwrap(), VideoKind::Apng);
        let e = VideoKind::of(Path::new("a.avi")).unwrap_err().to_string();
        assert!(e.contains(".apng") && e.contains("a.avi"), "{e}");
    }
}
