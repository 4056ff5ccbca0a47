//! Writing frames: names, encoders, atomic writes, and the manifest.

pub mod frame_loop;

use std::io::Write;
use std::path::{Path, PathBuf};

use image::ImageEncoder;

use crate::image::Encoding;
use crate::image::ImageF32;
pub use crate::render::AdapterRecord;
use crate::{Error, Result};

/// How frames are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// 8-bit RGB PNG in the scene's encoding.
    #[default]
    Png,
    /// 16-bit RGB PNG in the scene's encoding.
    Png16,
    /// OpenEXR, 32-bit float RGB, linear and unclamped (what accuracy is measured on).
    Exr,
}

impl Format {
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png | Format::Png16 => "png",
            Format::Exr => "exr",
        }
    }
}

/// How hard the PNG encoder works: a trade of encoding time against file size. The pixels
/// are the same whatever the level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Compression {
    /// Fastest encoding, larger files: the default of `render` and `watch` (on the bench
    /// scene a quarter less time than `default` for a quarter larger files;
    /// docs/performance.md).
    #[default]
    Fast,
    /// The encoder's default level.
    Default,
    /// Smallest files, slowest.
    Best,
}

impl Compression {
    fn png(self) -> image::codecs::png::CompressionType {
        use image::codecs::png::CompressionType;
        match self {
            Compression::Fast => CompressionType::Fast,
            Compression::Default => CompressionType::Default,
            Compression::Best => CompressionType::Best,
        }
    }
}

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

/// A hash of a file's bytes, to tell whether a file changed without keeping its bytes.
pub fn content_hash(bytes: &[u8]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut hasher);
    hasher.finish()
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader sees the old file or the new one, never half of one. On error the temporary file
/// is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = Unfinished(dir.join(format!(".{name}.{}.tmp", std::process::id())));
    let result = (|| {
        let mut file = std::fs::File::create(&temp.0)?;
        if injected_panic(&name) {
            file.write_all(&bytes[..bytes.len() / 2])?;
            panic!("FOOTLIGHT_INJECT_PANIC: writing {name}");
        }
        file.write_all(bytes)?;
        file.flush()?;
        drop(file);
        std::fs::rename(&temp.0, path)
    })();
    result.map_err(|e| Error::io(path, e))
}

/// A temporary file not yet renamed into place; removed when dropped, so neither an error
/// nor a panic (its unwinding drops this) leaves half a file behind. After the rename the
/// removal finds nothing.
struct Unfinished(PathBuf);

impl Drop for Unfinished {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Fault injection for the tests of what a panic leaves on disk: with
/// `FOOTLIGHT_INJECT_PANIC=frame_0002.png` in the environment, writing that file panics
/// half-way. Unset, this is one look at an environment variable read once.
fn injected_panic(name: &str) -> bool {
    static TARGET: std::sync::OnceLock<Option<String>> = std::sync::OnceLock::new();
    TARGET.get_or_init(|| std::env::var("FOOTLIGHT_INJECT_PANIC").ok()).as_deref() == Some(name)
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

/// One frame in the manifest.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrameRecord {
    pub index: u32,
    /// Seconds.
    pub time: f64,
    pub file: String,
    /// Wall time from the start of its render to its file on disk, in ms; 0 for a copy.
    /// Frames overlap (the next one renders while this one is encoded), so these add up to
    /// more than the total.
    pub render_ms: f64,
    /// The frame it is a byte-for-byte copy of, when the scene did not change between them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub copy_of: Option<u32>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct SettingsRecord {
    pub width: u32,
    pub height: u32,
    pub fps: f64,
    pub frame_count: u32,
    pub background: [f64; 3],
    pub ambient: [f64; 3],
    pub encoding: Encoding,
    pub samples: u32,
    pub format: Format,
}

/// `manifest.json`: what was rendered, how, and how long it took.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Manifest {
    pub footlight_version: String,
    pub script: String,
    pub adapter: AdapterRecord,
    pub settings: SettingsRecord,
    pub frames: Vec<FrameRecord>,
    pub total_ms: f64,
    /// The shard that rendered these frames, if the render was one (`--shard I/N`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shard: Option<crate::frames::Shard>,
}

impl SettingsRecord {
    /// The settings a render used: the scene's (after command-line overrides), its frame
    /// count, and the file format.
    pub fn new(s: &crate::scene::Settings, frame_count: u32, format: Format) -> Self {
        SettingsRecord {
            width: s.width,
            height: s.height,
            fps: s.fps,
            frame_count,
            background: s.background.to_array(),
            ambient: s.ambient.to_array(),
            encoding: s.encoding,
            samples: s.samples,
            format,
        }
    }
}

impl Manifest {
    /// The manifest of `frames`, rendered from `script` on `adapter` with `settings`.
    pub fn new(
        script: &Path,
        adapter: AdapterRecord,
        settings: SettingsRecord,
        frames: Vec<FrameRecord>,
        total_ms: f64,
    ) -> Self {
        Manifest {
            footlight_version: env!("CARGO_PKG_VERSION").into(),
            script: script.display().to_string(),
            adapter,
            settings,
            frames,
            total_ms,
            shard: None,
        }
    }

    /// The manifest's file: `manifest.json`, or for a shard `manifest.shard-I-of-N.json`,
    /// so that shards writing into one folder keep each other's records.
    pub fn file_name(shard: Option<crate::frames::Shard>) -> String {
        match shard {
            None => "manifest.json".into(),
            Some(s) => format!("manifest.shard-{}-of-{}.json", s.index, s.count),
        }
    }

    /// Writes the manifest into `dir`, under [`Manifest::file_name`].
    pub fn write(&self, dir: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::Internal(format!("serializing the manifest: {e}")))?;
        let path = dir.join(Self::file_name(self.shard));
        write_atomic(&path, format!("{text}\n").as_bytes())
    }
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
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame_0000.png");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let names: Vec<_> =
            std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn failed_atomic_write_leaves_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame_0000.png");
        write_atomic(&path, b"old").unwrap();
        // A folder where the temporary file should go makes the write fail.
        let blocked = dir.path().join("missing").join("frame_0000.png");
        assert!(write_atomic(&blocked, b"new").is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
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
