//! Animations as one file people can watch (docs/video.md): animated PNG and GIF
//! written by footlight itself (the `png` and `gif` crates), MP4, WebM, Matroska and
//! QuickTime through an installed ffmpeg fed raw RGB on a pipe. Every kind takes 8-bit
//! sRGB frames in order and writes to a temporary name in the video's folder, renamed into
//! place when the last frame is in, so a failed or stopped encode leaves no partial file.

mod apng;
mod ffmpeg;
mod folder;
mod gif;
mod kinds;
mod writer;

pub use folder::{encode_folder, EncodeJob, Encoded};

pub use kinds::{frame_delay, gif_delay, Clip, Container, VideoKind, VideoOptions};
pub use writer::{check, Video};
