//! What frames are written as: the file format, and how hard the PNG encoder works.

/// How frames are written.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Default,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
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
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Default,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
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
    pub(super) fn png(self) -> image::codecs::png::CompressionType {
        use image::codecs::png::CompressionType;
        match self {
            Compression::Fast => CompressionType::Fast,
            Compression::Default => CompressionType::Default,
            Compression::Best => CompressionType::Best,
        }
    }
}
