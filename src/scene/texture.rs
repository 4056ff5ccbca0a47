//! Image textures (docs/shading-notes.md, "Textures"): decoded once, sRGB-decoded to linear
//! light, their mip levels box-filtered in linear light on the CPU and rounded to f16. Those
//! texels are what both renderers sample: the GPU uploads them as they are (`Rgba16Float`),
//! the CPU reference reads them in f64 with the same sampling rule.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

use glam::{DVec2, DVec3, DVec4};
use half::f16;

/// The largest side of a texture, in pixels. A 4096x4096 texture takes about 180 MB with
/// its mip levels (8 bytes a texel) while footlight runs, and about 400 MB while it loads.
pub const MAX_SIDE: u32 = 4096;
/// The largest texture file read, in bytes (a PNG or JPEG of 4096x4096 is far smaller).
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// What happens outside uv [0, 1] along one axis: the image repeats, its edge texels
/// stretch, or it repeats mirrored every other time (glTF's MIRRORED_REPEAT).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    #[default]
    Repeat,
    Clamp,
    Mirror,
}

/// How a level is filtered: its nearest texel, or the four around (bilinear).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    Nearest,
    #[default]
    Linear,
}

/// How a map is filtered (glTF's sampler filters): within level 0 when magnified (`mag`),
/// within a level when minified (`min`), and between levels (`mipmap`: the nearest level,
/// or a blend of the two around; `None`: level 0 only, as glTF's NEAREST and LINEAR
/// minification filters have it). The default is trilinear.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Filters {
    pub mag: Filter,
    pub min: Filter,
    pub mipmap: Option<Filter>,
}

impl Default for Filters {
    fn default() -> Self {
        Self { mag: Filter::Linear, min: Filter::Linear, mipmap: Some(Filter::Linear) }
    }
}

/// How near (in texels) a nearest-filtered sample may lie to a texel's edge for another
/// renderer to read the texel beside it: Vulkan lets a GPU keep 4 bits of a texel
/// coordinate's fraction.
pub const TEXEL_EDGE: f64 = 1.0 / 16.0;

/// The wrap along u and along v.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Wraps {
    pub u: Wrap,
    pub v: Wrap,
}

impl Wraps {
    pub const fn both(wrap: Wrap) -> Self {
        Self { u: wrap, v: wrap }
    }
}

impl Wrap {
    /// The texel of index `i` (any integer) along an axis of `n` texels.
    fn texel(self, i: f64, n: u32) -> u32 {
        let n_f = n as f64;
        match self {
            Wrap::Repeat => i.rem_euclid(n_f) as u32 % n,
            Wrap::Clamp => i.clamp(0.0, n_f - 1.0) as u32,
            Wrap::Mirror => {
                let m = i.rem_euclid(2.0 * n_f);
                (if m >= n_f { 2.0 * n_f - 1.0 - m } else { m }).clamp(0.0, n_f - 1.0) as u32
            }
        }
    }
}

/// One mip level: `width x height` texels, row 0 at the top of the image, each the f16 bits
/// of linear R, G, B and the image's alpha (1 for an image without).
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[u16; 4]>,
}

impl Level {
    /// The linear colour of texel (x, y), which must be inside the level.
    pub fn texel(&self, x: u32, y: u32) -> DVec3 {
        let t = self.texels[(y * self.width + x) as usize];
        DVec3::new(to_f64(t[0]), to_f64(t[1]), to_f64(t[2]))
    }

    /// The alpha of texel (x, y), which must be inside the level.
    pub fn alpha(&self, x: u32, y: u32) -> f64 {
        to_f64(self.texels[(y * self.width + x) as usize][3])
    }
}

fn to_f64(bits: u16) -> f64 {
    f16::from_bits(bits).to_f64()
}

/// A texture: its file and its mip chain, level 0 the image itself, each next level half
/// the size (rounded down, at least 1), down to 1x1.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    pub path: PathBuf,
    pub levels: Vec<Level>,
}

/// The exact sRGB decoding of one channel in [0, 1] (the inverse of image.rs's encoding).
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The textures decoded so far, by file: the hash of the file's bytes and the texture, for
/// as long as a scene holds it. A script run again (watch) finds its unchanged textures
/// here instead of decoding them and making their mip levels again, and gets the same
/// `Arc`, which the GPU renderer recognises and does not upload again.
static DECODED: Mutex<Option<Decoded>> = Mutex::new(None);

/// Each file's path, the hash of its bytes, and its texture while some scene holds it.
type Decoded = HashMap<PathBuf, (u64, Weak<Texture>)>;

impl Texture {
    /// Reads a PNG or JPEG file, or finds it decoded already with the same bytes. The error
    /// says what is wrong with it (the caller names the file and where it was asked for).
    pub fn load(path: &Path) -> Result<Arc<Texture>, String> {
        let size = std::fs::metadata(path).map_err(|e| format!("cannot read it: {e}"))?.len();
        if size > MAX_FILE_BYTES {
            return Err(format!(
                "the file has {size} bytes, more than footlight reads for a texture \
                 ({MAX_FILE_BYTES}); scale the image down"
            ));
        }
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read it: {e}"))?;
        let hash = crate::hash::content_hash(&bytes);
        // A poisoned lock only means another thread panicked while holding it; the map
        // holds nothing that panic could leave half-written.
        let mut decoded = DECODED.lock().unwrap_or_else(|p| p.into_inner());
        let decoded = decoded.get_or_insert_with(HashMap::new);
        if let Some(texture) =
            decoded.get(path).filter(|(h, _)| *h == hash).and_then(|(_, w)| w.upgrade())
        {
            return Ok(texture);
        }
        let texture = Arc::new(Texture::decode(path, &bytes)?);
        decoded.retain(|_, (_, w)| w.strong_count() > 0);
        decoded.insert(path.to_path_buf(), (hash, Arc::downgrade(&texture)));
        Ok(texture)
    }

    /// Decodes the bytes of a PNG or JPEG image that is not a file of its own (one inside a
    /// glTF); `name` stands for its path.
    pub fn from_bytes(name: PathBuf, bytes: &[u8]) -> Result<Texture, String> {
        Texture::decode(&name, bytes)
    }

    /// Decodes the bytes of the PNG or JPEG file `path`.
    fn decode(path: &Path, bytes: &[u8]) -> Result<Texture, String> {
        let image = decode_limited(bytes)?;
        let (width, height) = (image.width(), image.height());
        Ok(Texture::from_linear_rgba(path.to_path_buf(), width, height, linear_pixels(&image)))
    }

    /// A texture made from linear RGB pixels (alpha 1), row 0 at the top; builds the mip chain.
    pub fn from_linear(path: PathBuf, width: u32, height: u32, pixels: Vec<[f32; 3]>) -> Texture {
        let rgba = pixels.into_iter().map(|[r, g, b]| [r, g, b, 1.0]).collect();
        Texture::from_linear_rgba(path, width, height, rgba)
    }

    /// A texture made from linear RGB pixels with alpha, row 0 at the top; builds the mip
    /// chain (alpha filtered like the colour channels, not premultiplied).
    pub fn from_linear_rgba(
        path: PathBuf,
        width: u32,
        height: u32,
        pixels: Vec<[f32; 4]>,
    ) -> Texture {
        assert_eq!(pixels.len(), (width * height) as usize, "pixels of a {width}x{height} image");
        let mut levels = vec![level_of(width, height, &pixels)];
        let (mut w, mut h, mut current) = (width, height, pixels);
        while w > 1 || h > 1 {
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            current = downsample(&current, (w, h), (nw, nh));
            (w, h) = (nw, nh);
            levels.push(level_of(w, h, &current));
        }
        Texture { path, levels }
    }

    pub fn width(&self) -> u32 {
        self.levels[0].width
    }

    pub fn height(&self) -> u32 {
        self.levels[0].height
    }

    /// The texture's colour at `uv` (OBJ convention: v = 0 at the bottom row of the image)
    /// for a pixel whose uv changes by `du_dx` and `du_dy` across it, filtered by `filters`
    /// (trilinear by default): docs/shading-notes.md, "Textures". This is the CPU
    /// reference's sampler; the GPU's does the same in hardware.
    pub fn sample_filtered(
        &self,
        uv: DVec2,
        (du_dx, du_dy): (DVec2, DVec2),
        wrap: Wraps,
        filters: Filters,
    ) -> Sample {
        let st = DVec2::new(uv.x, 1.0 - uv.y);
        let size = DVec2::new(self.width() as f64, self.height() as f64);
        // v runs up, rows down: the flip changes the sign of the derivative's t, not its length.
        let rho = (du_dx * size).length().max((du_dy * size).length());
        let lod = rho.log2();
        let last = (self.levels.len() - 1) as f64;
        let mut near_texel_edge = false;
        let mut at = |level: usize, filter: Filter| match filter {
            Filter::Linear => bilinear(&self.levels[level], st, wrap),
            Filter::Nearest => {
                let (texel, near) = nearest(&self.levels[level], st, wrap);
                near_texel_edge |= near;
                texel
            }
        };
        // Magnified: level 0 (a footprint of zero, log2(0) = -inf, or NaN lands here too).
        let rgba = if lod.is_nan() || lod <= 0.0 {
            at(0, filters.mag)
        } else {
            let lod = lod.min(last);
            match filters.mipmap {
                _ if last == 0.0 => at(0, filters.min),
                None => at(0, filters.min),
                // Vulkan's nearest level: ceil(lod + 1/2) - 1 (a tie goes down).
                Some(Filter::Nearest) => {
                    at(((lod + 0.5).ceil() - 1.0).max(0.0) as usize, filters.min)
                }
                Some(Filter::Linear) => {
                    let d = lod.floor();
                    let f = lod - d;
                    let lower = at(d as usize, filters.min);
                    if f == 0.0 {
                        lower
                    } else {
                        lower * (1.0 - f) + at(d as usize + 1, filters.min) * f
                    }
                }
            }
        };
        Sample { color: rgba.truncate(), alpha: rgba.w, lod, near_texel_edge }
    }
}

/// The texel of `level` that image coordinates `st` fall in, and whether they lie within
/// [`TEXEL_EDGE`] of its edge (where another renderer may read the next one).
fn nearest(level: &Level, st: DVec2, wrap: Wraps) -> (DVec4, bool) {
    let p = st * DVec2::new(level.width as f64, level.height as f64);
    let (fx, fy) = (p.x - p.x.floor(), p.y - p.y.floor());
    let near = [fx, fy].iter().any(|f| !(TEXEL_EDGE..=1.0 - TEXEL_EDGE).contains(f));
    let (x, y) = (wrap.u.texel(p.x.floor(), level.width), wrap.v.texel(p.y.floor(), level.height));
    (level.texel(x, y).extend(level.alpha(x, y)), near)
}

/// A texture sample: the colour, and the level of detail the footprint chose (log2 of
/// texels per pixel; at most 0 is magnification).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub color: DVec3,
    /// The image's alpha, filtered as the colour is (1 for an image without).
    pub alpha: f64,
    pub lod: f64,
    /// A nearest-filtered level was read within [`TEXEL_EDGE`] of a texel's edge.
    pub near_texel_edge: bool,
}

/// Bilinear filtering of one level at image coordinates `st` (0..1 across, row 0 at the
/// top): the four texels around `st * size - 0.5`, weighted by the distances.
fn bilinear(level: &Level, st: DVec2, wrap: Wraps) -> DVec4 {
    let p = st * DVec2::new(level.width as f64, level.height as f64) - 0.5;
    let (x0, y0) = (p.x.floor(), p.y.floor());
    let (a, b) = (p.x - x0, p.y - y0);
    let (xa, xb) = (wrap.u.texel(x0, level.width), wrap.u.texel(x0 + 1.0, level.width));
    let (ya, yb) = (wrap.v.texel(y0, level.height), wrap.v.texel(y0 + 1.0, level.height));
    let t = |x: u32, y: u32| level.texel(x, y).extend(level.alpha(x, y));
    let top = t(xa, ya) * (1.0 - a) + t(xb, ya) * a;
    let bottom = t(xa, yb) * (1.0 - a) + t(xb, yb) * a;
    top * (1.0 - b) + bottom * b
}

/// Decodes a PNG or JPEG image within footlight's size limits: the size is read from the
/// header first, so an image too large is refused before any memory is given to its pixels.
pub fn decode_limited(bytes: &[u8]) -> Result<image::DynamicImage, String> {
    let open = || {
        image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| format!("cannot read it: {e}"))
    };
    let reader = open()?;
    match reader.format() {
        Some(image::ImageFormat::Png | image::ImageFormat::Jpeg) => {}
        Some(other) => {
            return Err(format!("it is a {other:?} image; footlight reads PNG and JPEG textures"))
        }
        None => return Err("it is not a PNG or JPEG image".into()),
    }
    let (width, height) =
        reader.into_dimensions().map_err(|e| format!("it is not a valid image: {e}"))?;
    check_size(width, height)?;
    let mut reader = open()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_SIDE);
    limits.max_image_height = Some(MAX_SIDE);
    reader.limits(limits);
    reader.decode().map_err(|e| format!("it is not a valid image: {e}"))
}

fn check_size(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("it is {width}x{height}: an image without pixels"));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "it is {width}x{height}, larger than footlight's texture limit of {MAX_SIDE} pixels \
             a side; scale it down"
        ));
    }
    Ok(())
}

/// The image's RGB in linear light and its alpha (linear, as stored; 1 without), row 0 at
/// the top. 8-bit channels go through a table of the exact decoding, others (16-bit, float)
/// through the formula.
fn linear_pixels(image: &image::DynamicImage) -> Vec<[f32; 4]> {
    use image::DynamicImage::*;
    match image {
        ImageLuma8(_) | ImageLumaA8(_) | ImageRgb8(_) | ImageRgba8(_) => {
            let table: Vec<f32> =
                (0..256).map(|c| srgb_to_linear(c as f64 / 255.0) as f32).collect();
            let rgba = image.to_rgba8();
            rgba.pixels()
                .map(|p| {
                    let [r, g, b, a] = p.0;
                    [table[r as usize], table[g as usize], table[b as usize], a as f32 / 255.0]
                })
                .collect()
        }
        _ => {
            let rgba = image.to_rgba32f();
            rgba.pixels()
                .map(|p| {
                    let [r, g, b, a] = p.0.map(|c| c.clamp(0.0, 1.0));
                    let l = |c: f32| srgb_to_linear(c as f64) as f32;
                    [l(r), l(g), l(b), a]
                })
                .collect()
        }
    }
}

fn level_of(width: u32, height: u32, pixels: &[[f32; 4]]) -> Level {
    let bits = |c: f32| f16::from_f32(c).to_bits();
    Level { width, height, texels: pixels.iter().map(|p| p.map(bits)).collect() }
}

/// A box filter from `from` to `to` texels: each new texel is the mean of the old texels
/// under its footprint, weighted by how much of each it covers (so odd sizes lose nothing).
/// Separable: rows first, then columns; in f64, stored as f32.
fn downsample(pixels: &[[f32; 4]], from: (u32, u32), to: (u32, u32)) -> Vec<[f32; 4]> {
    let rows = resample_axis(pixels, from.0, from.1, to.0, true);
    resample_axis(&rows, to.0, from.1, to.1, false)
}

/// Box-resamples `pixels` (`width x height`) along x (`along_x`) or y to `n` texels there.
fn resample_axis(
    pixels: &[[f32; 4]],
    width: u32,
    height: u32,
    n: u32,
    along_x: bool,
) -> Vec<[f32; 4]> {
    let old = if along_x { width } else { height };
    let (out_w, out_h) = if along_x { (n, height) } else { (width, n) };
    let scale = old as f64 / n as f64;
    // For each new texel: the old texels it covers and how much of each.
    let weights: Vec<Vec<(u32, f64)>> = (0..n)
        .map(|i| {
            let (start, end) = (i as f64 * scale, (i + 1) as f64 * scale);
            (start.floor() as u32..(end.ceil() as u32).min(old))
                .map(|k| (k, ((k + 1) as f64).min(end) - (k as f64).max(start)))
                .filter(|&(_, w)| w > 0.0)
                .collect()
        })
        .collect();
    let mut out = vec![[0.0f32; 4]; (out_w * out_h) as usize];
    for y in 0..out_h {
        for x in 0..out_w {
            let (i, fixed) = if along_x { (x, y) } else { (y, x) };
            let mut sum = [0.0f64; 4];
            for &(k, w) in &weights[i as usize] {
                let (sx, sy) = if along_x { (k, fixed) } else { (fixed, k) };
                let p = pixels[(sy * width + sx) as usize];
                for c in 0..4 {
                    sum[c] += p[c] as f64 * w;
                }
            }
            out[(y * out_w + x) as usize] = sum.map(|s| (s / scale) as f32);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Texture {
        /// The default (trilinear) sampling, as most tests read a texture.
        fn sample(&self, uv: DVec2, du_dx: DVec2, du_dy: DVec2, wrap: Wraps) -> Sample {
            self.sample_filtered(uv, (du_dx, du_dy), wrap, Filters::default())
        }
    }

    fn checker(n: u32) -> Texture {
        let pixels = (0..n * n)
            .map(|i| if (i % n + i / n) % 2 == 0 { [1.0; 3] } else { [0.0; 3] })
            .collect();
        Texture::from_linear("checker".into(), n, n, pixels)
    }

    #[test]
    fn srgb_decoding_inverts_the_encoding_at_every_code() {
        for code in 0..=255u8 {
            let linear = srgb_to_linear(code as f64 / 255.0);
            let back = crate::image::encode_channel(linear as f32, crate::image::Encoding::Srgb);
            assert_eq!(back, code, "code {code}");
        }
    }

    #[test]
    fn mip_levels_halve_down_to_one_texel_and_keep_the_mean() {
        let t = checker(8);
        let sizes: Vec<(u32, u32)> = t.levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(8, 8), (4, 4), (2, 2), (1, 1)]);
        // A 1-texel checker box-filters to grey in linear light: 0.5 at every level past 0.
        for level in &t.levels[1..] {
            for y in 0..level.height {
                for x in 0..level.width {
                    assert_eq!(level.texel(x, y), DVec3::splat(0.5));
                }
            }
        }
        // Odd sizes keep every texel's weight: a 3x1 row of 0, 0, 1 is one texel of 1/3.
        let odd = Texture::from_linear("odd".into(), 3, 1, vec![[0.0; 3], [0.0; 3], [1.0; 3]]);
        assert_eq!(odd.levels.len(), 2);
        let third = odd.levels[1].texel(0, 0).x;
        assert!((third - 1.0 / 3.0).abs() < 1e-3, "{third}");
    }

    #[test]
    fn magnified_texel_centres_are_the_texels_and_between_them_the_blend() {
        let t = checker(4);
        let tiny = DVec2::splat(1e-3);
        // Texel (0, 0) is the top-left: uv (0.125, 0.875) (v up).
        let at = |u: f64, v: f64, wrap| t.sample(DVec2::new(u, v), tiny, tiny, wrap).color.x;
        assert_eq!(at(0.125, 0.875, Wraps::both(Wrap::Repeat)), 1.0);
        assert_eq!(at(0.375, 0.875, Wraps::both(Wrap::Repeat)), 0.0);
        assert_eq!(at(0.25, 0.875, Wraps::both(Wrap::Repeat)), 0.5);
        // The left edge: repeat blends with the last column (0 there), clamp does not.
        assert_eq!(at(0.0, 0.875, Wraps::both(Wrap::Repeat)), 0.5);
        assert_eq!(at(0.0, 0.875, Wraps::both(Wrap::Clamp)), 1.0);
        // Repeat: one period over is the same.
        assert_eq!(at(1.125, 0.875, Wraps::both(Wrap::Repeat)), 1.0);
        assert_eq!(at(-0.875, -0.125, Wraps::both(Wrap::Repeat)), 1.0);
        // Mirror: the texel past the right edge is the last column (0), not the first (1);
        // at the edge the texel blends with itself, as clamp's does.
        let mirror = Wraps::both(Wrap::Mirror);
        assert_eq!(at(1.125, 0.875, mirror), 0.0);
        assert_eq!(at(0.0, 0.875, mirror), 1.0);
        assert_eq!(at(-0.125, 0.875, mirror), 1.0);
        // Each axis its own: u mirrored, v repeated.
        let mixed = Wraps { u: Wrap::Mirror, v: Wrap::Repeat };
        assert_eq!(at(1.125, 1.875, mixed), 0.0);
        assert_eq!(at(0.125, 0.0, mixed), 0.5);
    }

    #[test]
    fn minification_blends_the_levels_its_footprint_chooses() {
        let t = checker(8);
        // 4 texels a pixel: lod 2, the 2x2 level, grey.
        let s = t.sample(DVec2::new(0.3, 0.3), DVec2::new(0.5, 0.0), DVec2::ZERO, Wraps::default());
        assert_eq!(s.lod, 2.0);
        assert_eq!(s.color, DVec3::splat(0.5));
        // Beyond the last level it stays there.
        let s =
            t.sample(DVec2::new(0.3, 0.3), DVec2::new(100.0, 0.0), DVec2::ZERO, Wraps::default());
        assert_eq!(s.color, DVec3::splat(0.5));
        // A zero footprint is magnification, never NaN.
        let s = t.sample(DVec2::new(0.3, 0.3), DVec2::ZERO, DVec2::ZERO, Wraps::default());
        assert!(s.color.is_finite());
    }

    #[test]
    fn filters_choose_texels_and_levels_as_vulkan_does() {
        // 8x8: the left half white, the right half black; level 2 (2x2) keeps the halves,
        // level 3 (1x1) is grey.
        let pixels = (0..64).map(|i| if i % 8 < 4 { [1.0; 3] } else { [0.0; 3] }).collect();
        let t = Texture::from_linear("halves".into(), 8, 8, pixels);
        let at = |u: f64, lod: f64, filters| {
            let footprint = (DVec2::new(lod.exp2() / 8.0, 0.0), DVec2::ZERO);
            t.sample_filtered(DVec2::new(u, 0.45), footprint, Wraps::default(), filters)
        };
        use Filter::{Linear, Nearest};
        let trilinear = Filters::default();
        // Level 2 bilinear at u = 0.3 is 0.9 (texel coordinate 0.1), level 3 is 0.5.
        assert!((at(0.3, 2.5, trilinear).color.x - 0.7).abs() < 1e-12);
        let nearest_level = Filters { mipmap: Some(Nearest), ..trilinear };
        assert!((at(0.3, 2.4, nearest_level).color.x - 0.9).abs() < 1e-12);
        assert_eq!(at(0.3, 2.6, nearest_level).color.x, 0.5, "ceil(2.6 + 0.5) - 1 = 3");
        // No mipmapping: level 0 with the minification filter.
        let level_0 = Filters { min: Nearest, mipmap: None, ..trilinear };
        assert_eq!(at(0.3, 2.5, level_0).color.x, 1.0);
        // Magnified, near the halves' edge: nearest keeps the texel and says it is at an
        // edge; bilinear blends.
        let nearest = Filters { mag: Nearest, ..trilinear };
        let s = at(0.495, -2.0, nearest);
        assert_eq!((s.color.x, s.near_texel_edge), (1.0, true));
        assert!(!at(0.47, -2.0, nearest).near_texel_edge);
        assert!((at(0.495, -2.0, trilinear).color.x - 0.54).abs() < 1e-12);
        assert_eq!(Filters { mag: Linear, ..nearest }, trilinear);
    }

    #[test]
    fn texels_are_f16_of_linear_light() {
        let t = Texture::from_linear("one".into(), 1, 1, vec![[0.1, 0.2, 0.3]]);
        let c = t.levels[0].texel(0, 0);
        assert_eq!(c.x, f16::from_f32(0.1).to_f64());
        assert!((c - DVec3::new(0.1, 0.2, 0.3)).abs().max_element() < 1e-3);
    }
}
