//! The command line (../shared/spec/cli.md). Doc comments are the `--help` text.

use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Parser, Subcommand};

use crate::accuracy::Tolerances;
use crate::frames::{FrameSet, Shard};
use crate::image::Encoding;
use crate::numbers::{self, Decimal, Whole, MAX_IMAGE_SIDE};
use crate::output::{Compression, Format};
use crate::render::{BackendChoice, Hidden, Skips};
use crate::script::ScriptLimits;

/// The names `--backend` takes, with their help.
impl clap::ValueEnum for BackendChoice {
    fn value_variants<'a>() -> &'a [Self] {
        &BackendChoice::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            BackendChoice::Auto => {
                "The best adapter of this build's graphics APIs, the platform's own first on a \
                 tie (`WGPU_BACKEND` narrows the search)"
            }
            BackendChoice::Vulkan => "Vulkan only (lavapipe on a machine without a GPU)",
            BackendChoice::Metal => "Metal only (macOS builds)",
            BackendChoice::Dx12 => "Direct3D 12 only (Windows builds)",
            BackendChoice::Gl => {
                "OpenGL / GLES only (EGL on Linux, WGL on Windows; llvmpipe on a machine \
                 without a GPU)"
            }
            BackendChoice::Cpu => "The CPU reference renderer (f64, slow): no GPU at all",
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

/// Render lit, animated Rhai scenes offscreen through a wgpu Phong pipeline.
#[derive(Debug, Parser)]
#[command(
    name = "footlight",
    version,
    propagate_version = true,
    after_help = "Start with `footlight render`: it renders the demo into out/demo/ \
                  (`footlight render --demo-to DIR` writes the demo out to edit)."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a script, render its frames offscreen and write them as PNG files.
    Render(RenderArgs),
    /// Render, then watch the script, the shader and every asset the scene loads, and
    /// render again on each change, redoing only what the change touches. A broken file
    /// keeps the last good frames; fixing it resumes. Ctrl-C (or SIGTERM) stops.
    Watch(WatchArgs),
    /// Render every scene of a folder and compare each frame with its golden image.
    Check(CheckArgs),
    /// Time against error: render a fixed set of scenes at every combination of the
    /// quality settings (supersampling, MSAA, tessellation), compare each with a
    /// high-quality CPU reference, and write bench.csv and bench.png (Pareto front marked).
    Bench(BenchArgs),
    /// Render one picture per example script, a contact sheet of each animated one, and
    /// the page that shows them (docs/gallery.md, images in docs/gallery/).
    Gallery(GalleryArgs),
    /// Serve the live preview page over a folder of frames already on disk (updates when
    /// its manifest.json or status.json changes).
    Serve(ServeArgs),
    /// Make one video file of frames already on disk (a render's --out, or the folder a
    /// render farm's shards filled), in frame order.
    #[command(mut_arg("video", |a| a.required(true)))]
    Encode(EncodeArgs),
    /// Error figures between two images (PNG or EXR), and a difference picture.
    Compare(CompareArgs),
    /// Check a folder of frames gathered from a render farm's shards: every frame of the
    /// job there, each with the bytes its manifest records, all made from the same inputs
    /// and settings; exit 1 naming what is missing or wrong.
    Verify(VerifyArgs),
    /// List the adapters and backends found, the one that would be used and why.
    Info(InfoArgs),
}

/// What to render of a script: where frames go, which frames, at what size. (Each command
/// names its own SCRIPT, since what it does without one differs.)
#[derive(Clone, Debug, Args)]
pub struct SceneArgs {
    /// Where frames go [default: out/<script name>/].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Frames to render: half-open like a Rust range, 0..48 (frame numbers from 0 to
    /// 10000000); or a render farm's list, rendered in order: 7, 1-30 (inclusive),
    /// 3,5-10,47-327, 1-20:2 (every second), frame numbers from 0 to 9999999. A list's
    /// frames must lie in the scene.
    #[arg(long, value_name = "FRAMES", value_parser = numbers::frames, conflicts_with = "frame")]
    pub frames: Option<FrameSet>,
    /// Render only frame N, from 0 to 9999999.
    #[arg(long, value_name = "N", value_parser = numbers::FRAME.parser::<u32>())]
    pub frame: Option<u32>,
    /// Image width, from 1 to 16384, overriding the script's settings.
    #[arg(long, value_parser = Whole::new(1, MAX_IMAGE_SIDE as u64).parser::<u32>())]
    pub width: Option<u32>,
    /// Image height, from 1 to 16384, overriding the script's settings.
    #[arg(long, value_parser = Whole::new(1, MAX_IMAGE_SIDE as u64).parser::<u32>())]
    pub height: Option<u32>,
    /// Draw every light as an unlit gizmo: point lights as markers, spot lights as their
    /// inner and outer cones, directional lights as arrows (like `show_lights: true`).
    #[arg(long)]
    pub show_lights: bool,
}

impl SceneArgs {
    /// The frames asked for by `--frames` or `--frame`, else all of them.
    pub fn frame_set(&self) -> FrameSet {
        // `--frame` is below MAX_FRAMES, so `n + 1` cannot overflow.
        match (&self.frames, self.frame) {
            (Some(set), _) => set.clone(),
            (None, Some(n)) => FrameSet::Range(n..n + 1),
            (None, None) => FrameSet::All,
        }
    }
}

/// One file for the whole animation (`render`, `encode`).
#[derive(Clone, Debug, Args)]
pub struct VideoArgs {
    /// The animation as one file, the kind chosen by its extension: .apng (or .png:
    /// animated PNG) and .gif written by footlight; .mp4, .mov, .mkv (H.264) and .webm
    /// (VP9) by ffmpeg. `render --video` writes the frames as files too only when --out is
    /// given.
    #[arg(long, value_name = "FILE")]
    pub video: Option<PathBuf>,
    /// ffmpeg's CRF for .mp4, .mov, .mkv and .webm, from 0 to 63 (0: lossless): lower is
    /// better and larger [default: 18 for H.264, 31 for VP9].
    #[arg(long, value_name = "CRF", value_parser = Whole::new(0, 63).parser::<u32>())]
    pub video_quality: Option<u32>,
    /// How many times an animated PNG or GIF plays, from 0 to 65536: 0 for ever.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = Whole::new(0, 65536).parser::<u32>())]
    pub video_loop: u32,
    /// The ffmpeg to run [default: ffmpeg on PATH].
    #[arg(long, value_name = "PATH")]
    pub ffmpeg: Option<PathBuf>,
}

impl VideoArgs {
    /// The video asked for, if any.
    pub fn options(&self) -> Option<crate::output::video::VideoOptions> {
        self.video.as_ref().map(|path| crate::output::video::VideoOptions {
            path: path.clone(),
            quality: self.video_quality,
            plays: self.video_loop,
            ffmpeg: self.ffmpeg.clone(),
        })
    }
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene script; without one, the demo: scripts/demo.rhai in the current folder, or
    /// footlight's built-in copy of it.
    pub script: Option<PathBuf>,
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Render only the frames whose index is I mod N (N from 1 to 10000000, 0 <= I < N),
    /// to split an animation across machines; frames are identical however they are split.
    /// `auto`: I and N of a Slurm array task (SLURM_ARRAY_TASK_ID, _MIN, _STEP, _COUNT);
    /// `auto/N`: I from JOB_COMPLETION_INDEX (a Kubernetes Indexed Job).
    #[arg(long, value_name = "I/N", value_parser = numbers::shard)]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub backend: BackendArgs,
    /// File format: 8-bit PNG, 16-bit PNG, or linear float EXR.
    #[arg(long, value_enum, default_value_t = Format::Png)]
    pub format: Format,
    /// How hard the PNG encoder works (the pixels are the same at every level).
    #[arg(long, value_enum, value_name = "LEVEL", default_value_t = Compression::Fast)]
    pub png_compression: Compression,
    /// Threads encoding frames while the next ones render, from 1 to 64 [default: 1 on two
    /// cores or fewer, else 2].
    #[arg(long, value_name = "N", value_parser = Whole::new(1, 64).parser::<u64>())]
    pub encoders: Option<u64>,
    #[command(flatten)]
    pub skips: SkipArgs,
    /// Also render each frame with the CPU reference and print the error figures; exit 1
    /// when they exceed the tolerances.
    #[arg(long)]
    pub verify: bool,
    #[command(flatten)]
    pub tolerances: ToleranceArgs,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    #[command(flatten)]
    pub limits: LimitArgs,
    #[command(flatten)]
    pub video: VideoArgs,
    /// Leave the frames already in the output folder as its manifests record them (made
    /// from the same script, assets, shader and settings; each file's SHA-256 as recorded)
    /// and render the rest, so a requeued or preempted task goes on where it stopped. A
    /// missing, truncated or altered frame is rendered again.
    #[arg(long)]
    pub skip_existing: bool,
    /// Write the demo's script and assets under DIR (DIR/scripts/demo.rhai, DIR/assets/...)
    /// to start from, and render nothing. An existing file that differs is never
    /// overwritten.
    #[arg(long, value_name = "DIR", conflicts_with = "script")]
    pub demo_to: Option<PathBuf>,
}

#[derive(Debug, Args)]
#[command(after_help = "The output folder also holds status.json, the watch's state for \
                        editors and CI (docs/watch.md). `--frame N` is the fastest loop while \
                        editing. Ctrl-C, SIGTERM or SIGHUP stop after the frame being \
                        rendered, leaving status.json \"stopped\"; a second one stops at once.")]
pub struct WatchArgs {
    /// The scene script to watch; without one, scripts/demo.rhai in the current folder
    /// (write it out to edit with `footlight render --demo-to .`).
    pub script: Option<PathBuf>,
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub backend: BackendArgs,
    /// File format: 8-bit PNG, 16-bit PNG, or linear float EXR.
    #[arg(long, value_enum, default_value_t = Format::Png)]
    pub format: Format,
    /// How hard the PNG encoder works (the pixels are the same at every level).
    #[arg(long, value_enum, value_name = "LEVEL", default_value_t = Compression::Fast)]
    pub png_compression: Compression,
    /// The window after a file event within which further events belong to the same save,
    /// in milliseconds from 1 to 10000. The first event reloads at once; a file that fails
    /// to parse is reported only when the window passes without another write.
    #[arg(long, value_name = "MS", default_value_t = 25, value_parser = Whole::new(1, 10_000).parser::<u64>())]
    pub debounce: u64,
    /// Poll the files instead of using the OS's file events (network drives, some
    /// containers and VMs where file events do not arrive).
    #[arg(long)]
    pub poll: bool,
    /// Serve a live preview page of the frames at ADDR, IP:PORT with a port from 0 to 65535,
    /// while watching [default: 127.0.0.1:7878; port 0 picks a free one]. Give the script
    /// before it.
    #[arg(
        long,
        value_name = "ADDR",
        value_parser = numbers::address,
        num_args = 0..=1,
        default_missing_value = crate::serve::DEFAULT_ADDR
    )]
    pub serve: Option<std::net::SocketAddr>,
    /// Print nothing but errors (and the preview's address).
    #[arg(long, short)]
    pub quiet: bool,
    #[command(flatten)]
    pub limits: LimitArgs,
}

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The folder to show: a render's or watch's output folder, a CI artifact, a
    /// `footlight check` report.
    pub dir: PathBuf,
    /// Where to listen, IP:PORT with a port from 0 to 65535; port 0 picks a free one.
    /// Another address than loopback is reachable from other machines (read-only).
    #[arg(long, value_name = "ADDR", value_parser = numbers::address, default_value = crate::serve::DEFAULT_ADDR)]
    pub addr: std::net::SocketAddr,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scenes [default: scripts/bench_scene.rhai scripts/demo.rhai
    /// scripts/bench_many_lights.rhai].
    #[arg(long, value_name = "SCRIPT", num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    /// Where bench.csv and bench.png go.
    #[arg(long, value_name = "DIR", default_value = "out/bench")]
    pub out: PathBuf,
    /// The base image width, from 8 to 4096 (supersampling renders at a multiple of it).
    #[arg(long, default_value_t = 320, value_parser = Whole::new(8, 4096).parser::<u32>())]
    pub width: u32,
    /// The base image height, from 8 to 4096.
    #[arg(long, default_value_t = 180, value_parser = Whole::new(8, 4096).parser::<u32>())]
    pub height: u32,
    /// Frames of each scene, from 1 to 1000, spread over its animation (a scene with fewer
    /// frames gives each of its own once).
    #[arg(long, default_value_t = 3, value_parser = Whole::new(1, 1000).parser::<u32>())]
    pub frames: u32,
    /// Renderer: auto, vulkan, metal, dx12 or gl (the CPU reference is what the GPU is
    /// compared with).
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct GalleryArgs {
    /// The folder of example scripts.
    #[arg(long, value_name = "DIR", default_value = "scripts")]
    pub scripts: PathBuf,
    /// The page to write; its images go to the folder of the same name beside it.
    #[arg(long, value_name = "FILE", default_value = "docs/gallery.md")]
    pub page: PathBuf,
    /// Picture width, from 8 to 4096.
    #[arg(long, default_value_t = 400, value_parser = Whole::new(8, 4096).parser::<u32>())]
    pub width: u32,
    /// Picture height, from 8 to 4096.
    #[arg(long, default_value_t = 225, value_parser = Whole::new(8, 4096).parser::<u32>())]
    pub height: u32,
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Also write every frame of each animated example as an animated PNG or a GIF beside
    /// its contact sheet, and show it on the page [default: none].
    #[arg(long, value_enum, value_name = "KIND")]
    pub animations: Option<AnimationKind>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The animated files `gallery --animations` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum AnimationKind {
    Apng,
    Gif,
}

impl AnimationKind {
    pub fn extension(self) -> &'static str {
        match self {
            Self::Apng => "apng",
            Self::Gif => "gif",
        }
    }
}

/// The work the renderer leaves out (docs/performance.md).
#[derive(Debug, Args)]
pub struct SkipArgs {
    /// Turn skips off, to measure what each gains: `--no-skip` turns off all of them,
    /// `--no-skip=specialize,cull` those named (specialize: shader specialization; cull:
    /// frustum culling; order: front-to-back drawing; copy: identical frames rendered once;
    /// shadows: shadow maps drawn only when they change; exact-front: the pre-pass that
    /// keeps exact spheres and cylinders hidden by others from being shaded; lights: each
    /// light with a range evaluated only in the tiles it reaches).
    /// The frames stay the same within one 8-bit code.
    #[arg(
        long,
        value_name = "SKIPS",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = "all",
        value_parser = parse_skip_list
    )]
    pub no_skip: Option<SkipList>,
    /// How fragments hidden behind others are kept from being shaded.
    #[arg(long, value_enum, value_name = "HOW", conflicts_with = "no_skip")]
    pub hidden: Option<HiddenArg>,
    /// Light culling, an approximation: evaluate a point or spot light only where it adds
    /// at least this much (linear, per channel, for material colours up to 1), per
    /// 16x16-pixel tile: a number above 0, up to 1. Off by default; 0.001 is well below an
    /// 8-bit code on most pixels.
    #[arg(long, value_name = "C", conflicts_with = "no_skip", value_parser = Decimal::above(0.0, 1.0).parser())]
    pub light_cutoff: Option<f64>,
}

/// The lossless skips `--no-skip` turns off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SkipList {
    pub specialize: bool,
    pub cull: bool,
    pub order: bool,
    pub copy: bool,
    pub shadows: bool,
    pub exact_front: bool,
    pub lights: bool,
}

impl SkipList {
    /// The names `--no-skip=` takes, with what each turns off.
    pub const NAMES: [&'static str; 8] =
        ["specialize", "cull", "order", "copy", "shadows", "exact-front", "lights", "all"];
}

fn parse_skip_list(text: &str) -> Result<SkipList, String> {
    let mut list = SkipList::default();
    for name in text.split(',').map(str::trim) {
        match name {
            "specialize" => list.specialize = true,
            "cull" => list.cull = true,
            "order" => list.order = true,
            "copy" => list.copy = true,
            "shadows" => list.shadows = true,
            "exact-front" => list.exact_front = true,
            "lights" => list.lights = true,
            "all" => {
                list = SkipList {
                    specialize: true,
                    cull: true,
                    order: true,
                    copy: true,
                    shadows: true,
                    exact_front: true,
                    lights: true,
                }
            }
            _ => {
                return Err(format!(
                    "`{name}` is not a skip; --no-skip takes a comma-separated list of {} \
                     (or nothing, meaning all), e.g. --no-skip=specialize,cull",
                    SkipList::NAMES.join(", ")
                ))
            }
        }
    }
    Ok(list)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum HiddenArg {
    /// Draw in the script's order.
    Unsorted,
    /// Draw whole objects nearest first (the default).
    FrontToBack,
    /// A depth-only pass first, then shade only the visible fragments.
    DepthPrepass,
}

impl SkipArgs {
    /// The renderer's skips: the defaults, less those `--no-skip` names.
    pub fn skips(&self) -> Skips {
        let mut skips = Skips { light_cutoff: self.light_cutoff, ..Skips::default() };
        if let Some(hidden) = self.hidden {
            skips.hidden = match hidden {
                HiddenArg::Unsorted => Hidden::Unsorted,
                HiddenArg::FrontToBack => Hidden::FrontToBack,
                HiddenArg::DepthPrepass => Hidden::DepthPrepass,
            };
        }
        if let Some(off) = self.no_skip {
            let none = Skips::none();
            if off.specialize {
                skips.specialize = none.specialize;
            }
            if off.cull {
                skips.cull = none.cull;
            }
            if off.order {
                skips.hidden = none.hidden;
            }
            if off.shadows {
                skips.shadow_maps = none.shadow_maps;
            }
            if off.exact_front {
                skips.exact_front = none.exact_front;
            }
            if off.lights {
                skips.light_ranges = none.light_ranges;
            }
        }
        skips
    }

    /// Whether a frame showing the same picture as the one before it is written by copy.
    pub fn copy_identical(&self) -> bool {
        !self.no_skip.is_some_and(|off| off.copy)
    }
}

/// Accuracy tolerances (docs/accuracy.md).
#[derive(Debug, Args)]
pub struct ToleranceArgs {
    /// Largest absolute difference allowed on interior pixels, in linear float: a number
    /// from 0 to 1000000.
    #[arg(long, value_name = "E", default_value_t = Tolerances::default().max_error, value_parser = Decimal::new(0.0, 1e6).parser())]
    pub max_error: f64,
    /// Largest share of interior pixels allowed to be more than one 8-bit code off: a
    /// number from 0 to 1.
    #[arg(long, value_name = "SHARE", default_value_t = Tolerances::default().max_code_share, value_parser = Decimal::new(0.0, 1.0).parser())]
    pub max_code_share: f64,
}

impl ToleranceArgs {
    pub fn tolerances(&self) -> Tolerances {
        Tolerances { max_error: self.max_error, max_code_share: self.max_code_share }
    }
}

#[derive(Debug, Args)]
pub struct EncodeArgs {
    /// The folder of frames: frame_0000.png, frame_0001.png, ... (or .exr).
    pub dir: PathBuf,
    #[command(flatten)]
    pub video: VideoArgs,
    /// Frames a second, from 0.001 to 1000 [default: what the folder's manifest.json says].
    #[arg(long, value_parser = Decimal::new(0.001, 1000.0).parser())]
    pub fps: Option<f64>,
    /// Encode the frames that are there when their numbers have gaps (a render farm's
    /// shard still running), instead of refusing.
    #[arg(long)]
    pub allow_gaps: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The folder: frames and the manifests the render (or each shard or chunk) wrote.
    pub dir: PathBuf,
    /// The job's frames, in `--frames`' syntax (frame numbers from 0 to 9999999): needed
    /// where a farm handed out chunks (`--frames 1-30` per task), whose manifests know
    /// only their own frames [default: the frames the manifests name; a split job's
    /// shards each name them all].
    #[arg(long, value_name = "FRAMES", value_parser = numbers::frames)]
    pub frames: Option<FrameSet>,
    /// Print nothing but what is wrong.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The image under test.
    pub a: PathBuf,
    /// The image it should match.
    pub b: PathBuf,
    /// Where the difference picture goes [default: A's name with `.diff.png`].
    #[arg(long, value_name = "PATH")]
    pub diff: Option<PathBuf>,
    /// How 8-bit and 16-bit PNGs encode linear values (EXR files are linear).
    #[arg(long, value_enum, default_value_t = EncodingArg::Srgb)]
    pub encoding: EncodingArg,
    /// How much the difference picture amplifies differences: a number above 0, up to
    /// 1000000.
    #[arg(long, default_value_t = 16.0, value_parser = Decimal::above(0.0, 1e6).parser())]
    pub gain: f64,
    #[command(flatten)]
    pub tolerances: ToleranceArgs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EncodingArg {
    Srgb,
    Linear,
}

impl EncodingArg {
    pub fn encoding(self) -> Encoding {
        match self {
            EncodingArg::Srgb => Encoding::Srgb,
            EncodingArg::Linear => Encoding::Linear,
        }
    }
}

#[derive(Debug, Args)]
pub struct BackendArgs {
    /// Renderer: the best GPU adapter of this platform's APIs, falling back to the CPU
    /// reference with a warning when there is none (auto); only Vulkan, Metal, DX12 or GL
    /// (the latter three where this build has them); or the CPU reference.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Build the pipeline from this WGSL file instead of the built-in shaders/phong.wgsl.
    #[arg(long, value_name = "FILE")]
    pub shader: Option<PathBuf>,
}

/// A CI system whose annotations `check --annotate` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Annotate {
    /// GitHub Actions workflow commands.
    Github,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scenes to render.
    #[arg(long, value_name = "DIR", default_value = crate::check::DEFAULT_SCENES)]
    pub scenes: PathBuf,
    /// The golden images, as <DIR>/<scene>/frame_NNNN.png.
    #[arg(long, value_name = "DIR", default_value = crate::check::DEFAULT_GOLDEN)]
    pub golden: PathBuf,
    /// Write the rendered frame, the golden, a difference picture and an index.html for
    /// every failing frame here.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Write the results as JUnit XML, for CI systems that show test results.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Write the goldens from the current output (only those that changed); a scene that
    /// does not load or render blesses nothing.
    #[arg(long)]
    pub update: bool,
    /// What --update blesses: the CPU reference's frames with the bounds a correct GPU
    /// frame keeps (reference goldens, which pass on every GPU), or the frames of --backend
    /// as they are (plain goldens, compared code by code). A scene the reference cannot
    /// render (a WGSL material, a --shader of your own) is blessed on --backend.
    #[arg(long, value_enum, value_name = "WHAT", default_value_t = crate::check::BlessWith::Reference)]
    pub bless_with: crate::check::BlessWith,
    /// Also print each failure as a CI annotation on stdout: `github` writes GitHub
    /// Actions' `::error file=...,title=...::...` lines.
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub annotate: Option<Annotate>,
    /// Check only the frames numbered I mod N, numbering every scene's frames in order, one
    /// scene after another (N from 1 to 10000000, 0 <= I < N); `auto` and `auto/N` as for
    /// render (Slurm's and Kubernetes' array variables).
    #[arg(long, value_name = "I/N", value_parser = numbers::shard)]
    pub shard: Option<Shard>,
    /// Per-pixel tolerance: the largest channel difference, in 8-bit code values from 0 to
    /// 255, that still counts as equal (a scene's `// check: tolerance=N` overrides it).
    #[arg(long, value_name = "CODES", default_value_t = 1, value_parser = crate::check::TOLERANCE.parser::<u8>())]
    pub tolerance: u8,
    /// How many pixels may be beyond the tolerance: a count (12), from 0 to 268435456, or a
    /// share (0.1%), from 0 to 100% (a scene's `// check: max_pixels=...` overrides it).
    #[arg(long, value_name = "N|P%", default_value = "0", value_parser = crate::check::Allowance::parse)]
    pub max_pixels: crate::check::Allowance,
    /// Count the pixels beyond the tolerance on the golden's edges (a Sobel filter: a
    /// silhouette, an MSAA edge, a shadow's edge, where renderers disagree by design) apart,
    /// with this budget: a count from 0 to 268435456, or a share from 0 to 100%; then
    /// --max-pixels is the budget of the flat regions alone (a scene's `// check:
    /// max_edge_pixels=...` overrides it) [default: edges count with the rest].
    #[arg(long, value_name = "N|P%", value_parser = crate::check::Allowance::parse)]
    pub max_edge_pixels: Option<crate::check::Allowance>,
    /// Optional perceptual gate: fail a frame whose NVIDIA FLIP mean error is above this,
    /// a number from 0 to 1 (0 = identical, 1 = maximal; a scene's `// check:
    /// flip_mean=...` overrides it).
    #[arg(long, value_name = "MEAN", value_parser = crate::check::FLIP.parser_f32())]
    pub flip_mean: Option<f32>,
    /// ... or whose FLIP 99th percentile is above this, a number from 0 to 1 (`// check:
    /// flip_p99=...`).
    #[arg(long, value_name = "P99", value_parser = crate::check::FLIP.parser_f32())]
    pub flip_p99: Option<f32>,
    /// How much the difference picture amplifies differences: a number above 0, up to
    /// 1000000.
    #[arg(long, default_value_t = 32.0, value_parser = Decimal::above(0.0, 1e6).parser())]
    pub gain: f64,
    #[command(flatten)]
    pub backend: BackendArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    #[command(flatten)]
    pub backend: BackendArgs,
}

/// Sandbox limits for scripts.
#[derive(Debug, Args)]
pub struct LimitArgs {
    /// Most operations a script may run before it is stopped, from 1 to 1000000000000.
    #[arg(long, value_name = "N", default_value_t = ScriptLimits::default().max_operations, value_parser = ScriptLimits::OPERATIONS.parser::<u64>())]
    pub script_max_operations: u64,
    /// Most seconds a script may run before it is stopped: a number above 0, up to 86400.
    #[arg(long, value_name = "SECONDS", default_value_t = ScriptLimits::default().timeout.as_secs_f64(), value_parser = ScriptLimits::TIMEOUT.parser())]
    pub script_timeout: f64,
    /// Deepest nesting of function calls, from 1 to 1000.
    #[arg(long, value_name = "N", default_value_t = ScriptLimits::default().max_call_levels, value_parser = ScriptLimits::CALL_DEPTH.parser::<usize>())]
    pub script_max_call_depth: usize,
    /// Largest string (bytes), array (items) or map (entries) a script may build, from 1
    /// to 1000000000.
    #[arg(long, value_name = "N", default_value_t = ScriptLimits::default().max_array_size, value_parser = ScriptLimits::SIZE.parser::<usize>())]
    pub script_max_size: usize,
}

impl LimitArgs {
    pub fn limits(&self) -> ScriptLimits {
        let defaults = ScriptLimits::default();
        ScriptLimits {
            max_operations: self.script_max_operations,
            // The parser keeps the value finite and above 0, so this cannot panic.
            timeout: Duration::from_secs_f64(self.script_timeout),
            max_call_levels: self.script_max_call_depth,
            max_string_size: self.script_max_size,
            max_array_size: self.script_max_size,
            max_map_size: self.script_max_size,
            ..defaults
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_definition_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }

    #[test]
    fn no_skip_turns_off_all_skips_or_those_it_names() {
        let parse = |args: &[&str]| {
            let cli = Cli::try_parse_from(["footlight", "render", "s.rhai"].iter().chain(args))
                .map_err(|e| e.to_string())?;
            match cli.command {
                Command::Render(r) => Ok((r.skips.skips(), r.skips.copy_identical())),
                _ => unreachable!(),
            }
        };
        assert_eq!(parse(&[]), Ok((Skips::default(), true)));
        assert_eq!(parse(&["--no-skip"]), Ok((Skips::none(), false)));
        assert_eq!(parse(&["--no-skip=all"]), Ok((Skips::none(), false)));
        let cull = parse(&["--no-skip=cull"]).unwrap();
        assert_eq!(cull, (Skips { cull: false, ..Skips::default() }, true));
        let two = parse(&["--no-skip=specialize,copy"]).unwrap();
        assert_eq!(two, (Skips { specialize: false, ..Skips::default() }, false));
        let shadows = parse(&["--no-skip=shadows"]).unwrap();
        assert_eq!(shadows, (Skips { shadow_maps: false, ..Skips::default() }, true));
        let front = parse(&["--no-skip=exact-front"]).unwrap();
        assert_eq!(front, (Skips { exact_front: false, ..Skips::default() }, true));
        let order = parse(&["--no-skip=order"]).unwrap();
        assert_eq!(order, (Skips { hidden: Hidden::Unsorted, ..Skips::default() }, true));
        let err: String = parse(&["--no-skip=cull,fast"]).unwrap_err();
        assert!(err.contains("`fast` is not a skip") && err.contains("specialize, cull"), "{err}");
        // The value needs `=`: a word after a bare --no-skip is the script.
        assert!(parse(&["--no-skip", "cull"]).is_err());
    }
}
