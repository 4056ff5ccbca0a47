//! The sinks a job's frames go to: frame files and their names, the encoders, the
//! manifest, resuming a job and verifying its folder, and video. Nothing here renders or
//! drives a renderer (that is `job`'s): a sink is given frames, in order.

mod format;
mod manifest;
pub mod resume;
pub mod verify;
pub mod video;

use std::path::{Path, PathBuf};

use image::ImageEncoder;

use crate::image::Encoding;
use crate::image::ImageF32;
use crate::{Error, Result};
pub use format::{Compression, Format};
pub use manifest::{FrameRecord, Inputs, JobRecord, LiveManifest, Manifest, SettingsRecord};

/// `frame_0000.png`, ...: the pattern ffmpeg reads as `frame_%04d.png`.
pub fn frame_file_name(index: u32) -> String {
    frame_file_name_as(index, Format::Png)
}

/// The name of frame `index` in `format`: `frame_0000.png` or `frame_0000.exr`.
pub fn frame_file_name_as(index: u32, format: Format) -> String {
    format!("frame_{index:04}.{}", format.extension())
}

/// The file bytes of `image` in `format`; PNGs at `compression`.
pub fn encode(
    image: &ImageF32,
    encoding: Encoding,
    format: Format,
    compression: Compression,
) -> Result<Vec<u8>> {
    match format {
        Format::Png => encode_png_as(image, encoding, compression),
        Format::Png16 => encode_png16_as(image, encoding, compression),
        Format::Exr => encode_exr(image),
    }
}

fn png_encoder(
    out: &mut Vec<u8>,
    compression: Compression,
) -> image::codecs::png::PngEncoder<&mut Vec<u8>> {
    image::codecs::png::PngEncoder::new_with_quality(
        out,
        compression.png(),
        image::codecs::png::FilterType::Adaptive,
    )
}

/// A 16-bit RGB PNG of `image` in `encoding`, at the default compression.
pub fn encode_png16(image: &ImageF32, encoding: Encoding) -> Result<Vec<u8>> {
    encode_png16_as(image, encoding, Compression::Default)
}

fn encode_png16_as(
    image: &ImageF32,
    encoding: Encoding,
    compression: Compression,
) -> Result<Vec<u8>> {
    let codes: Vec<u16> = image
        .pixels
        .iter()
        .flat_map(|p| p.map(|c| crate::image::encode_channel16(c, encoding)))
        .collect();
    let mut out = Vec::new();
    png_encoder(&mut out, compression)
        .write_image(
            bytemuck::cast_slice(&codes),
            image.width,
            image.height,
            image::ExtendedColorType::Rgb16,
        )
        .map_err(|e| Error::User(format!("encoding a 16-bit PNG failed: {e}")))?;
    Ok(out)
}

/// An OpenEXR file of the linear, unclamped float pixels.
pub fn encode_exr(image: &ImageF32) -> Result<Vec<u8>> {
    let mut out = std::io::Cursor::new(Vec::new());
    image::codecs::openexr::OpenExrEncoder::new(&mut out)
        .write_image(
            bytemuck::cast_slice(&image.pixels),
            image.width,
            image.height,
            image::ExtendedColorType::Rgb32F,
        )
        .map_err(|e| Error::User(format!("encoding an EXR file failed: {e}")))?;
    Ok(out.into_inner())
}

/// Reads an image file (8- or 16-bit PNG in `encoding`, or EXR) as linear float RGB.
pub fn read_image(path: &Path, encoding: Encoding) -> Result<ImageF32> {
    let decoded = image::open(path)
        .map_err(|e| Error::User(format!("{}: cannot read the image: {e}", path.display())))?;
    let (width, height) = (decoded.width(), decoded.height());
    let to_linear = |v: f64| match encoding {
        Encoding::Srgb => crate::image::linear_from_srgb(v),
        Encoding::Linear => v,
    };
    let pixels = match &decoded {
        image::DynamicImage::ImageRgb32F(_) | image::DynamicImage::ImageRgba32F(_) => {
            decoded.to_rgb32f().pixels().map(|p| p.0).collect()
        }
        image::DynamicImage::ImageRgb16(_)
        | image::DynamicImage::ImageRgba16(_)
        | image::DynamicImage::ImageLuma16(_)
        | image::DynamicImage::ImageLumaA16(_) => decoded
            .to_rgb16()
            .pixels()
            .map(|p| p.0.map(|c| to_linear(c as f64 / 65535.0) as f32))
            .collect(),
        _ => decoded
            .to_rgb8()
            .pixels()
            .map(|p| p.0.map(|c| to_linear(c as f64 / 255.0) as f32))
            .collect(),
    };
    Ok(ImageF32 { width, height, pixels })
}

/// The default output folder of a script: `out/<script name>/`.
pub fn default_out_dir(script: &Path) -> PathBuf {
    let stem = script.file_stem().map(|s| s.to_string_lossy().into_owned());
    Path::new("out").join(stem.unwrap_or_else(|| "scene".into()))
}

/// An 8-bit RGB PNG of `image` in `encoding`. The encoder settings are fixed, so the same
/// pixels always give the same bytes.
pub fn encode_png(image: &ImageF32, encoding: Encoding) -> Result<Vec<u8>> {
    encode_png_as(image, encoding, Compression::Default)
}

fn encode_png_as(
    image: &ImageF32,
    encoding: Encoding,
    compression: Compression,
) -> Result<Vec<u8>> {
    encode_png_rgb(&image.to_rgb8(encoding), (image.width, image.height), compression)
}

/// An 8-bit RGB PNG of codes `rgb` (`width * height * 3` bytes).
pub fn encode_png_rgb(
    rgb: &[u8],
    (width, height): (u32, u32),
    compression: Compression,
) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    png_encoder(&mut out, compression)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::User(format!("encoding a PNG failed: {e}")))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names_follow_the_ffmpeg_pattern() {
        assert_eq!(frame_file_name(0), "frame_0000.png");
        assert_eq!(frame_file_name(47), "frame_0047.png");
        assert_eq!(frame_file_name(12345), "frame_12345.png");
    }

    #[test]
    fn float_and_16_bit_files_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let mut img = ImageF32::new(5, 3);
        img.pixels[7] = [0.5, 2.5, 1e-3];
        let exr = dir.path().join("f.exr");
        std::fs::write(&exr, encode_exr(&img).unwrap()).unwrap();
        // EXR keeps the unclamped linear values exactly.
        assert_eq!(read_image(&exr, Encoding::Srgb).unwrap(), img);
        let png16 = dir.path().join("f.png");
        std::fs::write(&png16, encode_png16(&img, Encoding::Srgb).unwrap()).unwrap();
        let back = read_image(&png16, Encoding::Srgb).unwrap();
        assert!((back.pixels[7][0] - 0.5).abs() < 2e-5, "{:?}", back.pixels[7]);
        assert_eq!(back.pixels[7][1], 1.0, "clamped");
    }

    #[test]
    fn png_encoding_is_deterministic_and_round_trips() {
        let mut img = ImageF32::new(3, 2);
        img.pixels[4] = [0.5, 0.25, 1.0];
        let a = encode_png(&img, Encoding::Srgb).unwrap();
        let b = encode_png(&img, Encoding::Srgb).unwrap();
        assert_eq!(a, b);
        let decoded = image::load_from_memory(&a).unwrap().to_rgb8();
        assert_eq!(decoded.dimensions(), (3, 2));
        assert_eq!(decoded.get_pixel(1, 1).0, [188, 137, 255]);
    }

    #[test]
    fn every_compression_level_decodes_to_the_same_pixels() {
        let mut img = ImageF32::new(64, 16);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            *p = [(i % 64) as f32 / 63.0, (i / 64) as f32 / 15.0, 0.5];
        }
        for format in [Format::Png, Format::Png16] {
            let decoded: Vec<_> = [Compression::Fast, Compression::Default, Compression::Best]
                .map(|c| {
                    let bytes = encode(&img, Encoding::Srgb, format, c).unwrap();
                    image::load_from_memory(&bytes).unwrap().to_rgb16().into_raw()
                })
                .into_iter()
                .collect();
            assert_eq!(decoded[0], decoded[1], "{format:?}");
            assert_eq!(decoded[1], decoded[2], "{format:?}");
        }
    }
}
