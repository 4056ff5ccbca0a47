//! Animated PNG through the `png` crate: 8-bit RGB frames, lossless, each frame the whole
//! image (so each decodes to exactly the pixels of the PNG frame), the frame delay `1 / fps`
//! as a 16-bit fraction.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use super::kinds::Clip;
use crate::{Error, Result};

pub struct ApngWriter {
    writer: Option<png::Writer<BufWriter<File>>>,
}

fn failed(e: impl std::fmt::Display) -> Error {
    Error::User(format!("writing the animated PNG failed: {e}"))
}

impl ApngWriter {
    /// A writer that holds nothing (what is left once one is finished).
    pub fn none() -> Self {
        Self { writer: None }
    }

    pub fn create(path: &Path, clip: Clip, plays: u32) -> Result<Self> {
        let file = File::create(path).map_err(|e| Error::io(path, e))?;
        let mut encoder = png::Encoder::new(BufWriter::new(file), clip.width, clip.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder.set_animated(clip.frames.max(1), plays).map_err(failed)?;
        let (num, den) = super::kinds::frame_delay(clip.fps);
        encoder.set_frame_delay(num, den).map_err(failed)?;
        let writer = encoder.write_header().map_err(failed)?;
        Ok(Self { writer: Some(writer) })
    }

    pub fn frame(&mut self, rgb: &[u8]) -> Result<()> {
        let writer = self.writer.as_mut().ok_or_else(|| failed("it is finished"))?;
        writer.write_image_data(rgb).map_err(failed)
    }

    pub fn finish(mut self) -> Result<()> {
        match self.writer.take() {
            Some(w) => w.finish().map_err(failed),
            None => Ok(()),
        }
    }
}
