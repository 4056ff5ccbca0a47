//! `footlight bench`: run time against error. Each scene of a fixed set is rendered with
//! every combination of the quality settings that trade time for error, each frame timed
//! and compared with a high-quality reference; the results go to a CSV and a plot of time
//! per frame against error, with the Pareto front (the settings no other setting beats on
//! both) marked.
//!
//! The settings swept: supersampling (render at 1x or 2x the size and average down), MSAA
//! (1 or 4 samples), and the tessellation of curved primitives (0.25x to 2x the segments
//! the script asked for, and the exact surfaces), float or 8-bit colour targets, and light
//! culling at two cutoffs;
//! for scenes with shadow-casting lights, the shadow maps' resolution (256 to 2048) and
//! filter (hard, PCF), set on every casting light, against the reference's traced shadows.
//! The reference is the CPU reference renderer (f64) with every sphere and cylinder the true
//! surface (so tessellation error is measured against the truth) and 4x4 supersampling.
//! Error is the RMS difference, in 8-bit sRGB code values, over every pixel of the frame
//! (edges included: that is where anti-aliasing and tessellation show).

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::frames::FrameSet;
use crate::image::Encoding;
use crate::image::ImageF32;
use crate::render::ReferenceRenderer;
use crate::render::{BackendChoice, GpuContext, GpuRenderer, Precision, ShaderSource, Skips};
use crate::scene::{NodeKind, Scene, ShadowFilter};
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};

/// One combination of quality settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Render at this many times the width and height, then average down.
    pub supersample: u32,
    pub msaa: u32,
    /// The curved primitives: their meshes' segments (and rings) scaled, or exact.
    pub tessellation: Tessellation,
    /// Light culling's cutoff (`--light-cutoff`), or none.
    pub light_cutoff: Option<f64>,
    /// Render into an 8-bit target instead of a float one.
    pub eight_bit: bool,
    /// Every shadow-casting light's map resolution and filter, or the script's own.
    pub shadows: Option<(u32, ShadowFilter)>,
}

/// How the curved primitives (spheres and cylinders a script tessellated) are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tessellation {
    /// Meshes of this many times the segments and rings the script asked for.
    Times(f64),
    /// The true surfaces (docs/shading-notes.md, "Exact spheres and cylinders").
    Exact,
}

impl std::fmt::Display for Tessellation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tessellation::Times(factor) => write!(f, "{factor}"),
            Tessellation::Exact => f.write_str("exact"),
        }
    }
}

impl Quality {
    pub fn label(&self) -> String {
        let cutoff = self.light_cutoff.map_or(String::new(), |c| format!(" cutoff{c}"));
        let target = if self.eight_bit { " 8-bit" } else { "" };
        let shadows = match self.shadows {
            Some((resolution, ShadowFilter::Hard)) => format!(" shadows{resolution} hard"),
            Some((resolution, ShadowFilter::Pcf)) => format!(" shadows{resolution} pcf"),
            None => String::new(),
        };
        format!(
            "ss{}x msaa{} tess{}{cutoff}{target}{shadows}",
            self.supersample, self.msaa, self.tessellation
        )
    }
}

/// The sweep: every combination of supersampling, MSAA and tessellation, and light
/// culling at two cutoffs on the script's own quality; with `shadows` (the scene has
/// shadow-casting lights), every shadow resolution and filter too.
pub fn sweep(shadows: bool) -> Vec<Quality> {
    let mut all = Vec::new();
    for supersample in [1, 2] {
        for msaa in [1, 4] {
            let tessellations = [0.25, 0.5, 1.0, 2.0].map(Tessellation::Times);
            for tessellation in tessellations.into_iter().chain([Tessellation::Exact]) {
                for eight_bit in [false, true] {
                    all.push(Quality {
                        supersample,
                        msaa,
                        tessellation,
                        light_cutoff: None,
                        eight_bit,
                        shadows: None,
                    });
                }
            }
        }
    }
    for cutoff in [0.001, 0.01] {
        all.push(Quality {
            supersample: 1,
            msaa: 1,
            tessellation: Tessellation::Times(1.0),
            light_cutoff: Some(cutoff),
            eight_bit: false,
            shadows: None,
        });
    }
    if shadows {
        for resolution in [256, 512, 1024, 2048] {
            for filter in [ShadowFilter::Hard, ShadowFilter::Pcf] {
                all.push(Quality {
                    supersample: 1,
                    msaa: 1,
                    tessellation: Tessellation::Times(1.0),
                    light_cutoff: None,
                    eight_bit: false,
                    shadows: Some((resolution, filter)),
                });
            }
        }
    }
    all
}

/// `scene` with every shadow-casting light's maps at `resolution`, read with `filter`.
fn with_shadows(scene: &mut Scene, (resolution, filter): (u32, ShadowFilter)) {
    for node in &mut scene.nodes {
        if let NodeKind::Light(light) = &mut node.kind {
            light.shadow.resolution = resolution;
            light.shadow.filter = filter;
        }
    }
}

/// What one scene at one quality measured.
#[derive(Clone, Debug)]
pub struct Point {
    pub scene: String,
    pub quality: Quality,
    /// Median over the frames, render and read back (and averaging down).
    pub ms_per_frame: f64,
    /// RMS difference from the reference, 8-bit codes, over all frames' pixels.
    pub rmse: f64,
    /// Largest channel difference from the reference, 8-bit codes.
    pub max: u8,
    pub triangles: usize,
    /// On the shadow axis: the share of the surface's pixels (at 1x, against the reference
    /// with traced shadows at the same size) more than a code off in the interior or on the
    /// other side of a shadow's edge.
    pub shadow_disagree: Option<f64>,
    pub pareto: bool,
}

pub struct BenchJob {
    pub scenes: Vec<PathBuf>,
    pub out: PathBuf,
    pub backend: BackendChoice,
    pub width: u32,
    pub height: u32,
    /// The frames of each scene to render (spread over the animation).
    pub frames: u32,
    pub quiet: bool,
}

/// The CPU reference's quality: exact surfaces, 4x4 supersampling.
const REFERENCE_SUPERSAMPLE: u32 = 4;

/// The mean of each `factor` x `factor` block: a box filter down to the base size.
pub fn downsample(image: &ImageF32, factor: u32) -> ImageF32 {
    if factor == 1 {
        return image.clone();
    }
    let (w, h) = (image.width / factor, image.height / factor);
    let mut pixels = Vec::with_capacity((w * h) as usize);
    let n = (factor * factor) as f64;
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f64; 3];
            for dy in 0..factor {
                let row = ((y * factor + dy) * image.width) as usize;
                for dx in 0..factor {
                    let p = image.pixels[row + (x * factor + dx) as usize];
                    for c in 0..3 {
                        sum[c] += p[c] as f64;
                    }
                }
            }
            pixels.push(sum.map(|s| (s / n) as f32));
        }
    }
    ImageF32 { width: w, height: h, pixels }
}

/// (sum of squared code differences, largest difference) between two 8-bit images.
fn code_error(a: &[u8], b: &[u8]) -> (f64, u8) {
    a.iter().zip(b).fold((0.0, 0), |(sq, max), (&x, &y)| {
        let d = x.abs_diff(y);
        (sq + (d as f64).powi(2), max.max(d))
    })
}

/// Marks the Pareto front of each scene: a point is on it when no other point of the
/// scene is at least as fast and at least as accurate, and better in one of them.
pub fn mark_pareto(points: &mut [Point]) {
    for i in 0..points.len() {
        let p = &points[i];
        let dominated = points.iter().any(|q| {
            q.scene == p.scene
                && q.ms_per_frame <= p.ms_per_frame
                && q.rmse <= p.rmse
                && (q.ms_per_frame < p.ms_per_frame || q.rmse < p.rmse)
        });
        points[i].pareto = !dominated;
    }
}

/// Runs the sweep; returns every point, Pareto front marked.
pub fn run(job: &BenchJob) -> Result<Vec<Point>> {
    let ctx = GpuContext::new(job.backend)?;
    if !job.quiet {
        eprintln!("bench: {} on {}", job.scenes.len(), ctx.describe());
    }
    let mut points = Vec::new();
    for path in &job.scenes {
        let mut scene = load_scene(path, &ScriptLimits::default())?.scene;
        scene.settings.width = job.width;
        scene.settings.height = job.height;
        let name = path.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        let indices = FrameSet::Spread(job.frames).indices(scene.frame_count());
        let encoding = Encoding::Srgb;

        let started = Instant::now();
        let mut reference_scene = scene.clone();
        reference_scene.make_exact();
        reference_scene.settings.width = job.width * REFERENCE_SUPERSAMPLE;
        reference_scene.settings.height = job.height * REFERENCE_SUPERSAMPLE;
        reference_scene.settings.samples = 1;
        ReferenceRenderer::check_size(&reference_scene)?;
        let references: Vec<Vec<u8>> = indices
            .iter()
            .map(|&i| {
                let state = reference_scene.frame(i)?;
                let image = ReferenceRenderer::render(&reference_scene, &state).to_f32();
                Ok(downsample(&image, REFERENCE_SUPERSAMPLE).to_rgb8(encoding))
            })
            .collect::<Result<_>>()?;
        if !job.quiet {
            eprintln!(
                "bench: {name}: reference ({} frame(s), exact spheres and cylinders, {s}x{s} \
                 supersampling) in {:.1} s",
                indices.len(),
                started.elapsed().as_secs_f64(),
                s = REFERENCE_SUPERSAMPLE
            );
        }

        let casts =
            scene.nodes.iter().any(|n| matches!(&n.kind, NodeKind::Light(l) if l.cast_shadows));
        // With shadows, the reference at the frame's own size and tessellation too: what the
        // shadow axis is compared with pixel for pixel (docs/accuracy.md, "Shadows").
        let exact: Vec<_> = if casts {
            indices
                .iter()
                .map(|&i| {
                    let state = scene.frame(i)?;
                    Ok((ReferenceRenderer::render(&scene, &state), state))
                })
                .collect::<Result<_>>()?
        } else {
            Vec::new()
        };
        for quality in sweep(casts) {
            let mut s = scene.clone();
            match quality.tessellation {
                Tessellation::Times(factor) => s.retessellate(factor),
                Tessellation::Exact => s.make_exact(),
            }
            if let Some(shadows) = quality.shadows {
                with_shadows(&mut s, shadows);
            }
            s.settings.width = job.width * quality.supersample;
            s.settings.height = job.height * quality.supersample;
            s.settings.samples = quality.msaa;
            let skips = Skips { light_cutoff: quality.light_cutoff, ..Skips::default() };
            let precision = match quality.eight_bit {
                true => Precision::Unorm8 { srgb: true },
                false => Precision::Float,
            };
            let mut renderer = GpuRenderer::with_precision(
                ctx.clone(),
                &s,
                &ShaderSource::builtin(),
                skips,
                precision,
            )?;
            // One frame first: the driver compiles shader variants on first use.
            renderer.render(&s, &s.frame(indices[0])?)?;
            let mut times = Vec::new();
            let (mut squares, mut max) = (0.0, 0u8);
            let mut shadow_figures = crate::accuracy::Figures::default();
            for (k, &i) in indices.iter().enumerate() {
                let state = s.frame(i)?;
                let t = Instant::now();
                let rendered = renderer.render(&s, &state)?;
                let image = downsample(&rendered, quality.supersample);
                times.push(t.elapsed().as_secs_f64() * 1e3);
                let (sq, m) = code_error(&image.to_rgb8(encoding), &references[k]);
                squares += sq;
                max = max.max(m);
                if quality.shadows.is_some() {
                    let (reference, state) = &exact[k];
                    shadow_figures
                        .add(&crate::accuracy::against_reference(&rendered, reference, &s, state));
                }
            }
            // Pixels on the other side of a shadow's edge (or interior pixels off), as a
            // share of the surface's pixels.
            let shadow_disagree = quality.shadows.map(|_| {
                let f = &shadow_figures;
                (f.shadow_edge_differ + f.codes_differ_by_more_than_one) as f64
                    / (f.interior + f.shadow_edge).max(1) as f64
            });
            times.sort_by(f64::total_cmp);
            let samples = (indices.len() as u64 * job.width as u64 * job.height as u64 * 3) as f64;
            let triangles =
                s.frame(0)?.objects.iter().map(|o| s.meshes[o.mesh].triangle_count()).sum();
            let point = Point {
                scene: name.clone(),
                quality,
                ms_per_frame: times[times.len() / 2],
                rmse: (squares / samples).sqrt(),
                max,
                triangles,
                shadow_disagree,
                pareto: false,
            };
            if !job.quiet {
                eprintln!(
                    "bench: {name} {:<22} {:>8.1} ms/frame  RMSE {:.3} codes (max {})",
                    quality.label(),
                    point.ms_per_frame,
                    point.rmse,
                    point.max
                );
            }
            points.push(point);
        }
    }
    mark_pareto(&mut points);
    std::fs::create_dir_all(&job.out).map_err(|e| Error::io(&job.out, e))?;
    write_csv(&points, &job.out.join("bench.csv"))?;
    plot(&points, &job.out.join("bench.png"), &ctx.describe())?;
    Ok(points)
}

pub fn write_csv(points: &[Point], path: &Path) -> Result<()> {
    let mut text = String::from(
        "scene,supersample,msaa,tessellation,light_cutoff,target,shadow_resolution,shadow_filter,triangles,ms_per_frame,rmse_codes,max_codes,shadow_disagree,pareto\n",
    );
    for p in points {
        let (resolution, filter) = match p.quality.shadows {
            Some((r, ShadowFilter::Hard)) => (r.to_string(), "hard"),
            Some((r, ShadowFilter::Pcf)) => (r.to_string(), "pcf"),
            None => (String::new(), ""),
        };
        text += &format!(
            "{},{},{},{},{},{},{},{},{},{:.3},{:.4},{},{},{}\n",
            p.scene,
            p.quality.supersample,
            p.quality.msaa,
            p.quality.tessellation,
            p.quality.light_cutoff.map_or(String::new(), |c| c.to_string()),
            if p.quality.eight_bit { "8bit" } else { "float" },
            resolution,
            filter,
            p.triangles,
            p.ms_per_frame,
            p.rmse,
            p.max,
            p.shadow_disagree.map_or(String::new(), |d| format!("{d:.5}")),
            p.pareto
        );
    }
    crate::output::write_atomic(path, text.as_bytes())
}

/// The font the plot's text is drawn with, from the system (Debian: fonts-dejavu-core).
const FONT_FILES: [&str; 2] =
    ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"];

fn register_font() -> bool {
    use std::sync::OnceLock;
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| {
        let Some(bytes) = FONT_FILES.iter().find_map(|f| std::fs::read(f).ok()) else {
            return false;
        };
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes)
            .is_ok()
    })
}

/// Time per frame (log) against error (log), one colour per scene, the Pareto front of
/// each scene joined by a line.
pub fn plot(points: &[Point], path: &Path, adapter: &str) -> Result<()> {
    use plotters::prelude::*;
    let text = register_font();
    if !text {
        eprintln!(
            "warning: no DejaVu Sans font found ({}); the plot has no labels (Debian: apt-get \
             install fonts-dejavu-core)",
            FONT_FILES[0]
        );
    }
    let failed = |e: String| Error::User(format!("drawing {} failed: {e}", path.display()));
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| failed(e.to_string()))?;
    let positive = |v: f64| v.max(1e-3);
    let (t0, t1) = points
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.ms_per_frame), b.max(p.ms_per_frame)));
    let (e0, e1) = points
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(positive(p.rmse)), b.max(positive(p.rmse))));
    let mut builder = ChartBuilder::on(&root);
    builder.margin(20);
    if text {
        builder
            .caption(format!("footlight bench: time against error ({adapter})"), ("sans-serif", 18))
            .x_label_area_size(45)
            .y_label_area_size(70);
    }
    let mut chart = builder
        .build_cartesian_2d(
            ((t0 * 0.8).max(1e-3)..t1 * 1.25).log_scale(),
            ((e0 * 0.8)..e1 * 1.25).log_scale(),
        )
        .map_err(|e| failed(e.to_string()))?;
    if text {
        chart
            .configure_mesh()
            .x_labels(9)
            .y_labels(20)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.1}"))
            .x_desc("time per frame (ms, log); triangles: spheres and cylinders exact")
            .y_desc("RMS error (8-bit codes, log)")
            .draw()
            .map_err(|e| failed(e.to_string()))?;
    }
    let mut scenes: Vec<&str> = points.iter().map(|p| p.scene.as_str()).collect();
    scenes.dedup();
    for (k, scene) in scenes.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let mine: Vec<&Point> = points.iter().filter(|p| p.scene == *scene).collect();
        // Meshes as dots, exact surfaces as triangles.
        let (exact, meshes): (Vec<&Point>, Vec<&Point>) =
            mine.iter().partition(|p| p.quality.tessellation == Tessellation::Exact);
        let series = chart
            .draw_series(
                meshes
                    .iter()
                    .map(|p| Circle::new((p.ms_per_frame, positive(p.rmse)), 4, color.filled())),
            )
            .map_err(|e| failed(e.to_string()))?;
        if text {
            series.label(*scene).legend(move |(x, y)| Circle::new((x, y), 4, color.filled()));
        }
        chart
            .draw_series(exact.iter().map(|p| {
                TriangleMarker::new((p.ms_per_frame, positive(p.rmse)), 6, color.filled())
            }))
            .map_err(|e| failed(e.to_string()))?;
        let mut front: Vec<(f64, f64)> =
            mine.iter().filter(|p| p.pareto).map(|p| (p.ms_per_frame, positive(p.rmse))).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(front.clone(), color.stroke_width(2)))
            .map_err(|e| failed(e.to_string()))?;
        chart
            .draw_series(front.iter().map(|&p| Circle::new(p, 7, color.stroke_width(2))))
            .map_err(|e| failed(e.to_string()))?;
    }
    if text {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| failed(e.to_string()))?;
    }
    root.present().map_err(|e| failed(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(scene: &str, ms: f64, rmse: f64) -> Point {
        Point {
            scene: scene.into(),
            quality: Quality {
                supersample: 1,
                msaa: 1,
                tessellation: Tessellation::Times(1.0),
                light_cutoff: None,
                eight_bit: false,
                shadows: None,
            },
            ms_per_frame: ms,
            rmse,
            max: 0,
            triangles: 0,
            shadow_disagree: None,
            pareto: false,
        }
    }

    #[test]
    fn the_pareto_front_is_what_nothing_beats_on_both_time_and_error() {
        let mut points = vec![
            point("a", 10.0, 5.0),
            point("a", 20.0, 2.0),
            point("a", 25.0, 3.0), // slower and worse than (20, 2)
            point("a", 40.0, 0.5),
            point("a", 10.0, 6.0), // as fast as (10, 5), worse
            point("b", 25.0, 3.0), // another scene: compared with its own only
        ];
        mark_pareto(&mut points);
        let front: Vec<bool> = points.iter().map(|p| p.pareto).collect();
        assert_eq!(front, [true, true, false, true, false, true]);
    }

    #[test]
    fn downsampling_averages_each_block() {
        let image = ImageF32 {
            width: 4,
            height: 2,
            pixels: vec![
                [0.0; 3], [1.0; 3], [0.5; 3], [0.5; 3], [1.0; 3], [0.0; 3], [0.5; 3], [0.5; 3],
            ],
        };
        let small = downsample(&image, 2);
        assert_eq!((small.width, small.height), (2, 1));
        assert_eq!(small.pixels, vec![[0.5; 3], [0.5; 3]]);
    }
}
