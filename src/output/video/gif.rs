//! GIF through the `gif` crate, with one palette for the whole animation: the frames are
//! kept in a raw file beside the video (memory stays flat however long the animation),
//! while a sample of their pixels is gathered; at the end NeuQuant (`color_quant`, the
//! image crates' quantizer) picks 256 colours from the sample, and each frame is mapped
//! onto them with Floyd-Steinberg error diffusion, in serpentine order, so gradients do not
//! band (the nearest colour looked up by cells of 4 x 4 x 4 codes, [`Nearest`]). Delays
//! are in hundredths of a second, rounded so the whole lasts `frames / fps`
//! ([`super::gif_delay`]).

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Seek, Write};
use std::path::{Path, PathBuf};

use super::kinds::Clip;
use crate::{Error, Result};

/// The pixels sampled for the palette, at most (spread evenly over the frames).
const SAMPLE_PIXELS: usize = 1 << 20;

pub struct GifWriter {
    path: PathBuf,
    raw: BufWriter<File>,
    raw_path: PathBuf,
    clip: Clip,
    plays: u32,
    /// RGBA samples for NeuQuant.
    sample: Vec<u8>,
    /// Take every `stride`-th pixel of each frame.
    stride: usize,
}

fn failed(e: impl std::fmt::Display) -> Error {
    Error::User(format!("writing the GIF failed: {e}"))
}

impl GifWriter {
    pub fn create(path: &Path, clip: Clip, plays: u32) -> Result<Self> {
        let raw_path = path.with_extension("frames");
        let raw = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(&raw_path)
            .map_err(|e| Error::io(&raw_path, e))?;
        let pixels = clip.width as usize * clip.height as usize * clip.frames.max(1) as usize;
        Ok(Self {
            path: path.to_path_buf(),
            raw: BufWriter::new(raw),
            raw_path,
            clip,
            plays,
            sample: Vec::new(),
            stride: pixels.div_ceil(SAMPLE_PIXELS).max(1),
        })
    }

    pub fn frame(&mut self, rgb: &[u8]) -> Result<()> {
        self.raw.write_all(rgb).map_err(|e| Error::io(&self.raw_path, e))?;
        for p in rgb.chunks_exact(3).step_by(self.stride) {
            self.sample.extend_from_slice(&[p[0], p[1], p[2], 255]);
        }
        Ok(())
    }

    /// Picks the palette and writes the frames, telling `done` after each.
    pub fn finish(self, done: &dyn Fn(u32)) -> Result<()> {
        let raw_path = self.raw_path.clone();
        let result = self.encode(done);
        let _ = std::fs::remove_file(raw_path);
        result
    }

    fn encode(mut self, done: &dyn Fn(u32)) -> Result<()> {
        self.raw.flush().map_err(|e| Error::io(&self.raw_path, e))?;
        let mut raw = self.raw.into_inner().map_err(|e| failed(e.error()))?;
        raw.rewind().map_err(|e| Error::io(&self.raw_path, e))?;
        let quant = color_quant::NeuQuant::new(10, 256, &self.sample);
        let palette = quant.color_map_rgb();
        let (w, h) = (self.clip.width as u16, self.clip.height as u16);
        let file = File::create(&self.path).map_err(|e| Error::io(&self.path, e))?;
        let mut encoder =
            gif::Encoder::new(BufWriter::new(file), w, h, &palette).map_err(failed)?;
        match self.plays {
            0 => encoder.set_repeat(gif::Repeat::Infinite).map_err(failed)?,
            1 => {}
            n => encoder
                .set_repeat(gif::Repeat::Finite((n - 1).min(65535) as u16))
                .map_err(failed)?,
        }
        let mut nearest = Nearest::new(&quant);
        let mut reader = BufReader::new(raw);
        let mut rgb = vec![0u8; self.clip.width as usize * self.clip.height as usize * 3];
        for k in 0..self.clip.frames {
            reader.read_exact(&mut rgb).map_err(|e| Error::io(&self.raw_path, e))?;
            let indices = dither(&rgb, self.clip.width as usize, &mut nearest, &palette);
            let frame = gif::Frame {
                width: w,
                height: h,
                delay: super::kinds::gif_delay(k, self.clip.fps),
                buffer: std::borrow::Cow::Owned(indices),
                ..gif::Frame::default()
            };
            encoder.write_frame(&frame).map_err(failed)?;
            done(k + 1);
        }
        encoder.into_inner().map_err(failed)?.flush().map_err(|e| Error::io(&self.path, e))
    }
}

/// The palette index nearest each colour, by cells of 4 x 4 x 4 codes (each cell's centre
/// looked up in NeuQuant's network the first time a colour in it is asked for): the
/// network's search, per pixel, was most of a GIF's time. Error diffusion makes up for the
/// cell's width, as it does for the palette's.
struct Nearest<'a> {
    quant: &'a color_quant::NeuQuant,
    table: Vec<u16>,
}

impl<'a> Nearest<'a> {
    const UNKNOWN: u16 = u16::MAX;

    fn new(quant: &'a color_quant::NeuQuant) -> Self {
        Self { quant, table: vec![Self::UNKNOWN; 1 << 18] }
    }

    fn index(&mut self, [r, g, b]: [u8; 3]) -> usize {
        let cell = (r as usize >> 2) << 12 | (g as usize >> 2) << 6 | b as usize >> 2;
        if self.table[cell] == Self::UNKNOWN {
            let centre = [r & !3 | 2, g & !3 | 2, b & !3 | 2, 255];
            self.table[cell] = self.quant.index_of(&centre) as u16;
        }
        self.table[cell] as usize
    }
}

/// Each pixel's palette index, the error of each choice spread to the pixels not yet
/// chosen (Floyd-Steinberg: 7/16 ahead, 3/16, 5/16 and 1/16 on the next row), the rows
/// taken in turn left to right and right to left.
fn dither(rgb: &[u8], width: usize, nearest: &mut Nearest, palette: &[u8]) -> Vec<u8> {
    let height = rgb.len() / 3 / width.max(1);
    let mut error = vec![[0f32; 3]; 2 * (width + 2)];
    let mut out = vec![0u8; width * height];
    for y in 0..height {
        let (this, next) = error.split_at_mut(width + 2);
        next.fill([0.0; 3]);
        let forward = y % 2 == 0;
        for step in 0..width {
            let x = if forward { step } else { width - 1 - step };
            let at = (y * width + x) * 3;
            let want: [f32; 3] =
                std::array::from_fn(|c| (rgb[at + c] as f32 + this[x + 1][c]).clamp(0.0, 255.0));
            let code = |c: f32| (c + 0.5) as u8;
            let index = nearest.index([code(want[0]), code(want[1]), code(want[2])]);
            out[y * width + x] = index as u8;
            let got = &palette[index * 3..index * 3 + 3];
            let e: [f32; 3] = std::array::from_fn(|c| want[c] - got[c] as f32);
            let (ahead, behind) = if forward { (x + 2, x) } else { (x, x + 2) };
            for c in 0..3 {
                this[ahead][c] += e[c] * 7.0 / 16.0;
                next[behind][c] += e[c] * 3.0 / 16.0;
                next[x + 1][c] += e[c] * 5.0 / 16.0;
                next[ahead][c] += e[c] / 16.0;
            }
        }
        this.copy_from_slice(next);
    }
    out
}
