//! `footlight check`: scripted regression renders. Every scene of a folder is rendered and
//! each frame compared with its golden image; mismatches are reported (one line each, and
//! with `--report` an HTML page with the frame, the golden and a difference picture).

pub mod bounds;
pub mod edges;
pub mod junit;
pub mod report;

use std::path::{Path, PathBuf};

use crate::accuracy::Tolerances;
use crate::atomic::write_atomic;
use crate::frames::{FrameSet, Shard};
use crate::numbers::{self, Decimal, Whole, MAX_IMAGE_SIDE};
use crate::output::{encode_png, frame_file_name};
use crate::render::{BackendChoice, ShaderSource};
use crate::render::{FrameRenderer, ReferenceRenderer};
use crate::scene::Scene;
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};
use bounds::Bounds;

/// How far a frame may be from its golden.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Per-pixel tolerance: the largest channel difference, in 8-bit code values, that
    /// still counts as equal.
    pub tolerance: u8,
    /// How many pixels may be beyond the tolerance.
    pub allowed: Allowance,
    /// The optional perceptual gate: NVIDIA FLIP's mean error at most this.
    pub flip_mean: Option<f32>,
    /// ... and FLIP's 99th percentile at most this.
    pub flip_p99: Option<f32>,
    /// With a budget here, the pixels beyond the tolerance on an edge of the golden
    /// ([`edges::edge_mask`]) count against it, apart from those in flat regions, which
    /// count against `allowed` (`--max-edge-pixels`); without, every pixel counts against
    /// `allowed`.
    pub edge_allowed: Option<Allowance>,
}

/// Pixels beyond the tolerance on the golden's edges, and how many were allowed there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeFigures {
    pub beyond: usize,
    pub allowed: usize,
}

/// NVIDIA FLIP figures of a frame against its golden (0 = identical, 1 = maximal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlipFigures {
    pub mean: f32,
    pub p99: f32,
}

impl FlipFigures {
    /// FLIP (through the nv-flip crate) of `actual` against `golden`, both 8-bit sRGB.
    pub fn of(actual: &image::RgbImage, golden: &image::RgbImage) -> Self {
        let (w, h) = actual.dimensions();
        let reference = nv_flip::FlipImageRgb8::with_data(w, h, golden.as_raw());
        let test = nv_flip::FlipImageRgb8::with_data(w, h, actual.as_raw());
        let map = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
        let mut pool = nv_flip::FlipPool::from_image(&map);
        FlipFigures { mean: pool.mean(), p99: pool.get_percentile(0.99, false) }
    }

    fn exceeds(&self, t: &Thresholds) -> bool {
        t.flip_mean.is_some_and(|m| self.mean > m) || t.flip_p99.is_some_and(|p| self.p99 > p)
    }
}

/// A count of pixels, or a share of the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Allowance {
    Pixels(usize),
    Share(f64),
}

/// The per-pixel tolerance's range, in 8-bit code values.
pub const TOLERANCE: Whole = Whole::new(0, 255);
/// The range of the FLIP gates.
pub const FLIP: Decimal = Decimal::new(0.0, 1.0);
/// The range of a pixel count: no image has more than 16384 x 16384 pixels.
const PIXELS: Whole = Whole::new(0, (MAX_IMAGE_SIDE as u64) * (MAX_IMAGE_SIDE as u64));
/// The range of a share, in percent.
const PERCENT: Decimal = Decimal::new(0.0, 100.0);
/// The range of `max_error` in a header, as `--max-error` has it.
const MAX_ERROR: Decimal = Decimal::new(0.0, 1e6);

impl Allowance {
    /// `12` (pixels, from 0 to 268435456) or `0.1%` (from 0 to 100%).
    pub fn parse(text: &str) -> std::result::Result<Self, String> {
        match text.trim().strip_suffix('%') {
            Some(p) => Ok(Allowance::Share(
                PERCENT.parse(p).map_err(|e| format!("the share {text}: {e} (and a %)"))? / 100.0,
            )),
            None => PIXELS
                .parse(text)
                .map(|n| Allowance::Pixels(n as usize))
                .map_err(|e| format!("{e} pixels, or a share from 0 to 100% (like 0.1%)")),
        }
    }

    pub fn pixels(self, total: usize) -> usize {
        match self {
            Allowance::Pixels(n) => n,
            Allowance::Share(s) => (s * total as f64).floor() as usize,
        }
    }
}

impl Default for Thresholds {
    /// One code value (software rasterizers of different versions round differently) and
    /// no pixel beyond it.
    fn default() -> Self {
        Self {
            tolerance: 1,
            allowed: Allowance::Pixels(0),
            flip_mean: None,
            flip_p99: None,
            edge_allowed: None,
        }
    }
}

/// What a scene's header says: `// check: tolerance=2 max_pixels=0.5% frames=0,3`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneHeader {
    pub tolerance: Option<u8>,
    pub allowed: Option<Allowance>,
    pub frames: Option<FrameSet>,
    pub flip_mean: Option<f32>,
    pub flip_p99: Option<f32>,
    pub edge_allowed: Option<Allowance>,
    /// The GPU-against-reference bound on interior pixels (linear float) for this scene,
    /// when the default of `--verify` does not fit it (the conformance test reads it, and
    /// blessing reference goldens).
    pub max_error: Option<f64>,
}

impl SceneHeader {
    pub fn parse(script: &Path, text: &str) -> Result<Self> {
        let mut h = SceneHeader::default();
        for (n, line) in text.lines().enumerate() {
            let Some(rest) = line.trim().strip_prefix("// check:") else {
                continue;
            };
            let loc = crate::SourceLoc::new(script, n + 1, 1);
            for pair in rest.split_whitespace() {
                let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
                let bad = |what: &str| {
                    Error::located(loc.clone(), format!("check header: `{pair}`: {what}"))
                };
                // The same rules, and words, as the command-line flags of the same names.
                match key {
                    "tolerance" => {
                        h.tolerance = Some(TOLERANCE.parse(value).map_err(|e| bad(&e))? as u8)
                    }
                    "max_pixels" => h.allowed = Some(Allowance::parse(value).map_err(|e| bad(&e))?),
                    "max_edge_pixels" => {
                        h.edge_allowed = Some(Allowance::parse(value).map_err(|e| bad(&e))?)
                    }
                    "flip_mean" => {
                        h.flip_mean = Some(FLIP.parse(value).map_err(|e| bad(&e))? as f32)
                    }
                    "flip_p99" => h.flip_p99 = Some(FLIP.parse(value).map_err(|e| bad(&e))? as f32),
                    "max_error" => h.max_error = Some(MAX_ERROR.parse(value).map_err(|e| bad(&e))?),
                    "frames" => h.frames = Some(numbers::frames(value).map_err(|e| bad(&e))?),
                    _ => {
                        return Err(bad(
                            "unknown key; the keys are tolerance, max_pixels, max_edge_pixels, \
                             frames, flip_mean, flip_p99, max_error",
                        ))
                    }
                }
            }
        }
        Ok(h)
    }
}

/// What to check and how.
/// Where `footlight check` looks when not told.
pub const DEFAULT_SCENES: &str = "tests/scenes";
pub const DEFAULT_GOLDEN: &str = "tests/golden";

/// What `--update` blesses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BlessWith {
    /// The CPU reference's frames, with the bounds a GPU frame must keep (a reference
    /// golden: it passes on every GPU that renders correctly); a scene the reference
    /// cannot render (a WGSL material, a frame too large, a `--shader` of one's own) is
    /// blessed on --backend.
    Reference,
    /// The frames of --backend, as they are (a plain golden: compared code by code).
    Backend,
}

#[derive(Clone, Debug)]
pub struct CheckJob {
    pub scenes: PathBuf,
    pub golden: PathBuf,
    pub report: Option<PathBuf>,
    pub junit: Option<PathBuf>,
    pub update: bool,
    pub bless_with: BlessWith,
    pub shard: Option<Shard>,
    /// Command-line thresholds; a scene's header overrides them.
    pub thresholds: Thresholds,
    pub backend: BackendChoice,
    pub shader: ShaderSource,
    pub limits: ScriptLimits,
}

impl CheckJob {
    /// The command that blesses this run's goldens: `footlight check --update`, with the
    /// folders this run used when they are not the defaults.
    pub fn bless_command(&self) -> String {
        let mut command = String::from("footlight check");
        if self.scenes != Path::new(DEFAULT_SCENES) {
            command += &format!(" --scenes {}", self.scenes.display());
        }
        if self.golden != Path::new(DEFAULT_GOLDEN) {
            command += &format!(" --golden {}", self.golden.display());
        }
        if self.bless_with == BlessWith::Backend {
            command += " --bless-with backend";
        }
        command + " --update"
    }
}

/// The comparison of one frame with its golden.
#[derive(Clone, Debug)]
pub struct FrameResult {
    pub scene: String,
    pub frame: u32,
    pub outcome: Outcome,
    /// The rendered PNG.
    pub actual: Vec<u8>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// `beyond`: pixels beyond the tolerance (in flat regions only, with `edges`).
    Pass {
        beyond: usize,
        flip: Option<FlipFigures>,
        edges: Option<EdgeFigures>,
    },
    Fail {
        beyond: usize,
        allowed: usize,
        worst: Worst,
        total: usize,
        flip: Option<FlipFigures>,
        edges: Option<EdgeFigures>,
    },
    /// No golden yet; `bless` is the command that writes it, with the folders of the run.
    MissingGolden {
        bless: String,
    },
    SizeMismatch {
        golden: (u32, u32),
        actual: (u32, u32),
    },
    /// `--update` wrote the golden: a `new` one, or one whose bytes changed.
    Blessed {
        new: bool,
    },
    Unchanged,
    /// The scene could not be checked (it does not load, or a frame does not render): the
    /// error. Nothing of the scene is blessed.
    NotChecked(String),
}

/// The pixel that differs most.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Worst {
    pub x: u32,
    pub y: u32,
    pub actual: [u8; 3],
    pub golden: [u8; 3],
    /// A reference golden's bounds there, low and high.
    pub bounds: Option<([u8; 3], [u8; 3])>,
}

impl FrameResult {
    pub fn failed(&self) -> bool {
        matches!(
            self.outcome,
            Outcome::Fail { .. }
                | Outcome::MissingGolden { .. }
                | Outcome::SizeMismatch { .. }
                | Outcome::NotChecked(_)
        )
    }

    /// One line for the log.
    pub fn line(&self, golden: &Path) -> String {
        let name = format!("{}/{}", self.scene, frame_file_name(self.frame));
        match &self.outcome {
            Outcome::Pass { beyond, flip, edges } => format!(
                "ok    {name} ({beyond} px beyond the tolerance{}{})",
                edge_text(edges),
                flip_text(flip)
            ),
            Outcome::Fail { beyond, allowed, worst, total, flip, edges } => format!(
                "FAIL  {name}: {beyond} of {total} px beyond the tolerance (allowed {allowed}){}; \
                 worst at ({}, {}): {:?} against golden {:?}{}{}",
                edge_text(edges),
                worst.x,
                worst.y,
                worst.actual,
                worst.golden,
                worst
                    .bounds
                    .map(|(l, h)| format!(" (its bounds {l:?} to {h:?})"))
                    .unwrap_or_default(),
                flip_text(flip)
            ),
            Outcome::MissingGolden { bless } => format!(
                "MISSING {name}: no golden image at {}; bless the current output with \
                 `{bless}`",
                golden.join(&self.scene).join(frame_file_name(self.frame)).display()
            ),
            Outcome::SizeMismatch { golden, actual } => format!(
                "FAIL  {name}: the frame is {}x{} but its golden is {}x{}",
                actual.0, actual.1, golden.0, golden.1
            ),
            Outcome::Blessed { new: true } => format!("wrote {name} (new)"),
            Outcome::Blessed { new: false } => format!("wrote {name} (it changed)"),
            Outcome::Unchanged => format!("same  {name}"),
            Outcome::NotChecked(error) => format!("ERROR {}: not checked: {error}", self.scene),
        }
    }
}

/// The edge figures, as `, and 14 on the golden's edges (allowed 20)`, in flat regions
/// being what the count before says.
pub fn edge_text(edges: &Option<EdgeFigures>) -> String {
    edges
        .map(|e| format!(" in flat regions, {} on edges (allowed {})", e.beyond, e.allowed))
        .unwrap_or_default()
}

fn flip_text(flip: &Option<FlipFigures>) -> String {
    flip.map(|f| format!("; FLIP mean {:.4}, 99th percentile {:.4}", f.mean, f.p99))
        .unwrap_or_default()
}

/// Compares a rendered frame with its golden, both 8-bit RGB: the pixel gate, then FLIP
/// when the thresholds ask for it. With a reference golden's `bounds`, a pixel's
/// difference is how far it lies beyond them; otherwise, from the golden.
pub fn compare_frames(
    actual: &image::RgbImage,
    golden: &image::RgbImage,
    bounds: Option<&Bounds>,
    t: &Thresholds,
) -> Outcome {
    if actual.dimensions() != golden.dimensions() {
        return Outcome::SizeMismatch { golden: golden.dimensions(), actual: actual.dimensions() };
    }
    let (mut beyond, mut on_edges) = (0, 0);
    let mut worst: Option<(u8, Worst)> = None;
    let edges = t.edge_allowed.map(|_| edges::edge_mask(golden));
    for (x, y, a) in actual.enumerate_pixels() {
        let g = golden.get_pixel(x, y);
        let d = (0..3)
            .map(|c| match bounds {
                Some(b) => b.beyond(x, y, c, a.0[c]),
                None => a.0[c].abs_diff(g.0[c]),
            })
            .max()
            .unwrap_or(0);
        let on_edge = edges.as_ref().is_some_and(|m| m[(y * actual.width() + x) as usize]);
        match (d > t.tolerance, on_edge) {
            (true, true) => on_edges += 1,
            (true, false) => beyond += 1,
            _ => {}
        }
        if worst.is_none_or(|(w, _)| d > w) {
            let bounds = bounds.map(|b| (b.low.get_pixel(x, y).0, b.high.get_pixel(x, y).0));
            worst = Some((d, Worst { x, y, actual: a.0, golden: g.0, bounds }));
        }
    }
    let total = (actual.width() * actual.height()) as usize;
    let allowed = t.allowed.pixels(total);
    let edges = t.edge_allowed.map(|a| EdgeFigures { beyond: on_edges, allowed: a.pixels(total) });
    let flip =
        (t.flip_mean.is_some() || t.flip_p99.is_some()).then(|| FlipFigures::of(actual, golden));
    let flip_fails = flip.is_some_and(|f| f.exceeds(t));
    let edges_fail = edges.is_some_and(|e| e.beyond > e.allowed);
    match worst {
        Some((_, worst)) if beyond > allowed || edges_fail || flip_fails => {
            Outcome::Fail { beyond, allowed, worst, total, flip, edges }
        }
        _ => Outcome::Pass { beyond, flip, edges },
    }
}

/// Text made safe inside HTML or XML content and attribute values.
pub fn escape_xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// The scenes of a folder, sorted.
pub fn scene_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        Error::User(format!(
            "{}: cannot read the scenes folder ({e}); run from the project folder or pass \
             --scenes DIR",
            dir.display()
        ))
    })?;
    let mut scenes: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
        .collect();
    scenes.sort();
    if scenes.is_empty() {
        return Err(Error::User(format!("{}: no scenes (*.rhai) to check", dir.display())));
    }
    Ok(scenes)
}

/// Runs the check; the results of every frame checked. A scene that does not load or
/// render is one `NotChecked` result, and the others are still checked; a failure of the
/// machine (no adapter) ends the check.
pub fn run(job: &CheckJob) -> Result<Vec<FrameResult>> {
    let mut results = Vec::new();
    let mut counter = 0u64;
    for script in scene_files(&job.scenes)? {
        let name = script.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        match check_scene(job, &script, &name, &mut counter) {
            Ok(frames) => results.extend(frames),
            Err(e) if e.is_the_machines() => return Err(e),
            Err(e) => results.push(FrameResult {
                scene: name,
                frame: 0,
                outcome: Outcome::NotChecked(e.to_string()),
                actual: Vec::new(),
            }),
        }
    }
    if results.is_empty() {
        // Only a shard can leave nothing: every scene has at least one frame.
        let what = format!("the {counter} frame(s) of the scenes in {}", job.scenes.display());
        return Err(match job.shard {
            Some(shard) => shard.left_nothing("check", &what),
            None => Error::Internal(format!("{what}: no frame to check")),
        });
    }
    Ok(results)
}

/// One scene's share of the check: every frame is rendered before any is compared or
/// blessed, so a scene that fails part way blesses nothing. `counter` numbers the check's
/// frames over every scene, for the shard.
fn check_scene(
    job: &CheckJob,
    script: &Path,
    name: &str,
    counter: &mut u64,
) -> Result<Vec<FrameResult>> {
    let text = std::fs::read_to_string(script).map_err(|e| Error::io(script, e))?;
    let header = SceneHeader::parse(script, &text)?;
    let thresholds = Thresholds {
        tolerance: header.tolerance.unwrap_or(job.thresholds.tolerance),
        allowed: header.allowed.unwrap_or(job.thresholds.allowed),
        flip_mean: header.flip_mean.or(job.thresholds.flip_mean),
        flip_p99: header.flip_p99.or(job.thresholds.flip_p99),
        edge_allowed: header.edge_allowed.or(job.thresholds.edge_allowed),
    };
    let scene = load_scene(script, &job.limits)?.scene;
    let frames = header.frames.clone().unwrap_or(FrameSet::All);
    if scene.is_animated() {
        frames
            .within(scene.frame_count())
            .map_err(|e| Error::User(format!("{}: {e}", script.display())))?;
    }
    // The shard's share of the check's frames, numbered over every scene in order.
    let mine: Vec<u32> = frames
        .indices(scene.frame_count())
        .into_iter()
        .filter(|_| {
            let number = *counter;
            *counter += 1;
            job.shard.is_none_or(|s| s.takes(number))
        })
        .collect();
    if mine.is_empty() {
        return Ok(Vec::new());
    }
    let max_error = header.max_error.unwrap_or(Tolerances::default().max_error);
    let rendered = render_frames(job, &scene, &mine, max_error)?;
    let mut results = Vec::with_capacity(rendered.len());
    for (index, frame) in rendered {
        let golden_path = job.golden.join(name).join(frame_file_name(index));
        let outcome = match job.update {
            true => bless_frame(&frame, &golden_path)?,
            false => check_frame(&frame.png, &golden_path, &thresholds, job)?,
        };
        let actual = frame.png;
        results.push(FrameResult { scene: name.to_string(), frame: index, outcome, actual });
    }
    Ok(results)
}

/// A frame rendered for the check: its PNG, and when it is to be blessed as a reference
/// golden, its bounds' PNGs (low, high).
struct Rendered {
    png: Vec<u8>,
    bounds: Option<[Vec<u8>; 2]>,
}

/// Frames `indices` of `scene`: by the CPU reference, with their bounds, where `--update`
/// blesses with it and it can render the scene; otherwise on the job's backend.
fn render_frames(
    job: &CheckJob,
    scene: &Scene,
    indices: &[u32],
    max_error: f64,
) -> Result<Vec<(u32, Rendered)>> {
    let encoding = scene.settings.encoding;
    if job.update && job.bless_with == BlessWith::Reference {
        let blessable = match job.shader.is_builtin() {
            true => ReferenceRenderer::check_size(scene),
            false => Err(Error::User(format!(
                "{}: the CPU reference renders the built-in shading, not this --shader",
                job.shader.path.display()
            ))),
        };
        match blessable {
            Ok(()) => {
                let mut frames = Vec::with_capacity(indices.len());
                for &index in indices {
                    let state = scene.frame(index)?;
                    let reference = ReferenceRenderer::render_knowing(scene, &state);
                    let b = Bounds::of_reference(&reference, max_error, encoding);
                    let bounds = [encode_rgb(&b.low)?, encode_rgb(&b.high)?];
                    let png = encode_png(&reference.to_f32(), encoding)?;
                    frames.push((index, Rendered { png, bounds: Some(bounds) }));
                }
                return Ok(frames);
            }
            Err(e) => eprintln!("note: blessing on --backend, not the CPU reference: {e}"),
        }
    }
    let opened = FrameRenderer::open(job.backend, scene, &job.shader)?;
    for w in &opened.warnings {
        eprintln!("warning: {w}");
    }
    let mut renderer = opened.renderer;
    let mut frames = Vec::with_capacity(indices.len());
    crate::job::render_each(&mut renderer, scene, indices, |index, image| {
        frames.push((index, Rendered { png: encode_png(&image, encoding)?, bounds: None }));
        Ok(())
    })?;
    Ok(frames)
}

fn encode_rgb(image: &image::RgbImage) -> Result<Vec<u8>> {
    crate::output::encode_png_rgb(
        image.as_raw(),
        image.dimensions(),
        crate::output::Compression::Default,
    )
}

/// Writes `frame` as the golden at `golden_path` (with its bounds beside it, or removing
/// old ones when it has none); the bounds first, so that a golden is never newer than
/// them.
fn bless_frame(frame: &Rendered, golden_path: &Path) -> Result<Outcome> {
    let existing = std::fs::read(golden_path).ok();
    let bound_files = bounds::files(golden_path);
    let old_bounds = bound_files.each_ref().map(|f| std::fs::read(f).ok());
    let new_bounds: [Option<&[u8]>; 2] = match &frame.bounds {
        Some([low, high]) => [Some(low), Some(high)],
        None => [None, None],
    };
    let same_bounds = old_bounds.iter().zip(new_bounds).all(|(old, new)| old.as_deref() == new);
    if existing.as_deref() == Some(frame.png.as_slice()) && same_bounds {
        return Ok(Outcome::Unchanged);
    }
    if let Some(dir) = golden_path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    for (file, bytes) in bound_files.iter().zip(&new_bounds) {
        match bytes {
            Some(bytes) => write_atomic(file, bytes)?,
            None if file.exists() => std::fs::remove_file(file).map_err(|e| Error::io(file, e))?,
            None => {}
        }
    }
    write_atomic(golden_path, &frame.png)?;
    Ok(Outcome::Blessed { new: existing.is_none() })
}

fn check_frame(
    actual: &[u8],
    golden_path: &Path,
    t: &Thresholds,
    job: &CheckJob,
) -> Result<Outcome> {
    let Some(golden) = std::fs::read(golden_path).ok() else {
        return Ok(Outcome::MissingGolden { bless: job.bless_command() });
    };
    let golden = bounds::decode(&golden, golden_path)?;
    let bounds = Bounds::read(golden_path, golden.dimensions())?;
    let actual = bounds::decode(actual, Path::new("the rendered frame"))?;
    Ok(compare_frames(&actual, &golden, bounds.as_ref(), t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allowances_are_counts_or_shares() {
        assert_eq!(Allowance::parse("12"), Ok(Allowance::Pixels(12)));
        assert_eq!(Allowance::parse("0.5%"), Ok(Allowance::Share(0.005)));
        assert_eq!(Allowance::Share(0.005).pixels(1000), 5);
        assert!(Allowance::parse("lots").is_err());
        assert!(Allowance::parse("150%").is_err());
    }

    #[test]
    fn headers_set_thresholds_and_frames_and_refuse_typos() {
        let h = SceneHeader::parse(
            Path::new("s.rhai"),
            "// a scene\n// check: tolerance=2 max_pixels=0.5% frames=0,3 max_error=5e-3\ncube(#{});",
        )
        .unwrap();
        assert_eq!(h.tolerance, Some(2));
        assert_eq!(h.allowed, Some(Allowance::Share(0.005)));
        assert_eq!(h.frames, Some(FrameSet::List(vec![0, 3])));
        assert_eq!(h.max_error, Some(5e-3));
        let e = SceneHeader::parse(Path::new("s.rhai"), "\n// check: tolerence=2").unwrap_err();
        assert!(e.to_string().starts_with("s.rhai:2:1: check header: `tolerence=2`"), "{e}");
    }

    #[test]
    fn header_numbers_follow_the_command_line_rules() {
        let cases = [
            ("flip_mean=nan", "a number from 0 to 1"),
            ("flip_p99=1.5", "a number from 0 to 1"),
            ("tolerance=256", "a whole number from 0 to 255"),
            ("max_error=inf", "a number from 0 to 1000000"),
            ("max_pixels=-3", "a whole number from 0 to 268435456"),
            ("max_pixels=101%", "from 0 to 100"),
            ("frames=0,0x3", "a whole number from 0 to 9999999"),
        ];
        for (pair, expected) in cases {
            let text = format!("// check: {pair}\n");
            let e = SceneHeader::parse(Path::new("s.rhai"), &text).unwrap_err().to_string();
            assert!(e.starts_with(&format!("s.rhai:1:1: check header: `{pair}`")), "{e}");
            assert!(e.contains(expected), "{pair}: {e}");
        }
    }

    #[test]
    fn a_silhouette_moved_a_pixel_counts_on_edges_and_a_flat_change_does_not() {
        // A bright disk of radius 10 on a dark ground, and the same disk a pixel right.
        let disk = |cx: f64| {
            image::RgbImage::from_fn(48, 32, |x, y| {
                let inside = (x as f64 - cx).hypot(y as f64 - 16.0) < 10.0;
                image::Rgb(if inside { [220, 180, 90] } else { [30, 30, 40] })
            })
        };
        let (golden, moved) = (disk(24.0), disk(25.0));
        let strict = Thresholds::default();
        let edge_aware = Thresholds { edge_allowed: Some(Allowance::Share(0.05)), ..strict };
        assert!(matches!(compare_frames(&moved, &golden, None, &strict), Outcome::Fail { .. }));
        match compare_frames(&moved, &golden, None, &edge_aware) {
            Outcome::Pass { beyond: 0, edges: Some(e), .. } => assert!(e.beyond > 10, "{e:?}"),
            other => panic!("the shift is all on the edges: {other:?}"),
        }
        // A colour changed inside the disk, away from its edge: a flat region's pixels.
        let mut recoloured = golden.clone();
        for (x, y) in [(22, 15), (23, 15), (24, 16), (25, 17)] {
            recoloured.put_pixel(x, y, image::Rgb([220, 180, 120]));
        }
        let generous = Thresholds { edge_allowed: Some(Allowance::Share(1.0)), ..strict };
        match compare_frames(&recoloured, &golden, None, &generous) {
            Outcome::Fail { beyond: 4, .. } => {}
            other => panic!("a flat change fails whatever the edge budget: {other:?}"),
        }
        let text = SceneHeader::parse(Path::new("s.rhai"), "// check: max_edge_pixels=0.2%");
        assert_eq!(text.unwrap().edge_allowed, Some(Allowance::Share(0.002)));
    }

    #[test]
    fn a_difference_within_the_tolerance_passes_and_beyond_it_fails() {
        let golden = image::RgbImage::from_pixel(4, 4, image::Rgb([100, 100, 100]));
        let mut actual = golden.clone();
        actual.put_pixel(1, 2, image::Rgb([101, 100, 100]));
        let t = Thresholds::default();
        let pass = Outcome::Pass { beyond: 0, flip: None, edges: None };
        assert_eq!(compare_frames(&actual, &golden, None, &t), pass);
        actual.put_pixel(3, 0, image::Rgb([100, 97, 100]));
        match compare_frames(&actual, &golden, None, &t) {
            Outcome::Fail { beyond: 1, allowed: 0, worst, total: 16, flip: None, edges: None } => {
                assert_eq!((worst.x, worst.y), (3, 0));
            }
            other => panic!("{other:?}"),
        }
        let lenient = Thresholds { allowed: Allowance::Pixels(1), ..Thresholds::default() };
        assert_eq!(
            compare_frames(&actual, &golden, None, &lenient),
            Outcome::Pass { beyond: 1, flip: None, edges: None }
        );
    }

    #[test]
    fn the_flip_gate_fails_a_frame_the_pixel_gate_lets_through() {
        let golden = image::RgbImage::from_fn(32, 32, |x, _| image::Rgb([(x * 8) as u8, 80, 80]));
        let same = FlipFigures::of(&golden, &golden);
        assert_eq!(same.mean, 0.0);
        // A uniform shift of 6 codes: within a tolerance of 8, but FLIP sees it.
        let shifted = image::RgbImage::from_fn(32, 32, |x, _| image::Rgb([(x * 8) as u8, 86, 80]));
        let pixels_only = Thresholds { tolerance: 8, ..Thresholds::default() };
        assert!(matches!(
            compare_frames(&shifted, &golden, None, &pixels_only),
            Outcome::Pass { .. }
        ));
        let with_flip = Thresholds { flip_mean: Some(1e-4), ..pixels_only };
        match compare_frames(&shifted, &golden, None, &with_flip) {
            Outcome::Fail { beyond: 0, flip: Some(f), .. } => assert!(f.mean > 1e-4, "{f:?}"),
            other => panic!("{other:?}"),
        }
    }
}
