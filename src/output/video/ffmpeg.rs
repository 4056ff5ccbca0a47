//! MP4, MOV, MKV (H.264) and WebM (VP9) through an installed ffmpeg: raw 8-bit RGB frames
//! on its standard input at the scene's exact frame rate, no temporary images. Colour goes
//! out as BT.709 limited range with the sRGB transfer, and an odd width or height is padded
//! by one pixel (yuv420p halves both).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use super::kinds::{frame_delay, Clip, Container, VideoKind, VideoOptions};
use crate::{Error, Result};

/// The ffmpeg to run.
fn program(ffmpeg: Option<&Path>) -> PathBuf {
    ffmpeg.map_or_else(|| PathBuf::from("ffmpeg"), Path::to_path_buf)
}

/// That ffmpeg runs: an error naming it and how to install it otherwise.
pub fn check(ffmpeg: Option<&Path>) -> Result<()> {
    let program = program(ffmpeg);
    let ran = Command::new(&program)
        .args(["-hide_banner", "-version"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    match ran {
        Ok(status) if status.success() => Ok(()),
        _ => Err(Error::User(format!(
            "--video: MP4, WebM, MKV and MOV are written by ffmpeg, and `{}` does not run; \
             install it (Debian/Ubuntu: apt-get install ffmpeg; macOS: brew install ffmpeg; \
             Windows: winget install ffmpeg) or name it with --ffmpeg PATH. Animated PNG and \
             GIF (--video out.apng, out.gif) need no ffmpeg",
            program.display()
        ))),
    }
}

/// The frame rate as ffmpeg reads it: a fraction.
fn rate(fps: f64) -> String {
    let (num, den) = frame_delay(fps);
    format!("{den}/{num}")
}

pub struct FfmpegWriter {
    child: Child,
    stdin: Option<ChildStdin>,
    /// What ffmpeg said on its error stream, read on a thread of its own.
    said: Option<std::thread::JoinHandle<String>>,
}

impl FfmpegWriter {
    pub fn start(temp: &Path, clip: Clip, kind: VideoKind, options: &VideoOptions) -> Result<Self> {
        let (codec, format, quality): (&[&str], &str, u32) = match kind {
            VideoKind::Vp9 => (&["-c:v", "libvpx-vp9", "-b:v", "0", "-row-mt", "1"], "webm", 31),
            VideoKind::H264(c) => (
                &["-c:v", "libx264", "-preset", "veryfast"],
                match c {
                    Container::Mp4 => "mp4",
                    Container::Mov => "mov",
                    Container::Mkv => "matroska",
                },
                18,
            ),
            _ => return Err(Error::Internal("ffmpeg asked for a kind it does not write".into())),
        };
        let quality = options.quality.unwrap_or(quality).to_string();
        let size = format!("{}x{}", clip.width, clip.height);
        let mut command = Command::new(program(options.ffmpeg.as_deref()));
        command
            .args(["-hide_banner", "-loglevel", "error", "-y"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", &size])
            .args(["-framerate", &rate(clip.fps), "-i", "pipe:0"])
            .args([
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2,scale=out_color_matrix=bt709:out_range=tv",
            ])
            .args(["-pix_fmt", "yuv420p", "-colorspace", "bt709", "-color_primaries", "bt709"])
            .args(["-color_trc", "iec61966-2-1", "-color_range", "tv"])
            .args(codec)
            .args(["-crf", &quality]);
        if format == "mp4" || format == "mov" {
            command.args(["-movflags", "+faststart"]);
        }
        command.args(["-f", format]).arg(temp);
        let mut child = command
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| Error::User(format!("ffmpeg does not start: {e}")))?;
        let stdin = child.stdin.take();
        let said = child.stderr.take().map(|mut err| {
            std::thread::spawn(move || {
                let mut text = String::new();
                let _ = err.read_to_string(&mut text);
                text
            })
        });
        Ok(Self { child, stdin, said })
    }

    pub fn frame(&mut self, rgb: &[u8]) -> Result<()> {
        let stdin = self
            .stdin
            .as_mut()
            .ok_or_else(|| Error::Internal("ffmpeg's input is closed".into()))?;
        if stdin.write_all(rgb).is_err() {
            // ffmpeg stopped: what it said is the error.
            self.stdin = None;
            let status = self.child.wait().ok();
            return Err(self.stopped("ffmpeg stopped", status));
        }
        Ok(())
    }

    pub fn finish(mut self) -> Result<()> {
        drop(self.stdin.take());
        let status = self.child.wait().map_err(|e| Error::User(format!("ffmpeg: {e}")))?;
        if !status.success() {
            return Err(self.stopped(&format!("ffmpeg failed ({status})"), Some(status)));
        }
        Ok(())
    }

    /// The error of an ffmpeg that stopped: the machine's when a signal killed it (out of
    /// memory, a node going down), else the job's, with what ffmpeg said.
    fn stopped(&mut self, what: &str, status: Option<std::process::ExitStatus>) -> Error {
        let said = self.said();
        match status.and_then(killed_by) {
            Some(signal) => Error::Machine(format!(
                "ffmpeg was killed by signal {signal}, not by anything in the job; run it again \
                 (on another machine if it happens again): {said}"
            )),
            None => Error::User(format!("{what}: {said}")),
        }
    }

    /// Stops ffmpeg (the video is abandoned).
    pub fn kill(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    fn said(&mut self) -> String {
        let text = self.said.take().and_then(|t| t.join().ok()).unwrap_or_default();
        text.trim().lines().last().unwrap_or("(it said nothing)").to_string()
    }
}

/// The signal that killed a process, where the platform has signals.
#[cfg(unix)]
fn killed_by(status: std::process::ExitStatus) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    status.signal()
}

/// The signal that killed a process: none on a platform without signals (Windows).
#[cfg(not(unix))]
fn killed_by(_status: std::process::ExitStatus) -> Option<i32> {
    None
}
