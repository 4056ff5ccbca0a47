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

mod measure;
mod plot;
mod sweep;

use std::path::PathBuf;

use crate::frames::FrameSet;
use crate::render::{BackendChoice, GpuContext};
use crate::scene::NodeKind;
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};
use measure::References;
pub use measure::{downsample, mark_pareto, Point};
pub use plot::{plot, write_csv};
pub use sweep::{sweep, Quality, Tessellation};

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

/// Runs the sweep; returns every point, Pareto front marked.
pub fn run(job: &BenchJob) -> Result<Vec<Point>> {
    let ctx = GpuContext::new(job.backend)?;
    if !job.quiet {
        eprintln!("bench: {} on {}", job.scenes.len(), ctx.describe());
    }
    let mut points = Vec::new();
    for path in &job.scenes {
        points.extend(bench_scene(&ctx, job, path)?);
    }
    mark_pareto(&mut points);
    std::fs::create_dir_all(&job.out).map_err(|e| Error::io(&job.out, e))?;
    write_csv(&points, &job.out.join("bench.csv"))?;
    plot(&points, &job.out.join("bench.png"), &ctx.describe())?;
    Ok(points)
}

/// One scene of the set at every quality of the sweep.
fn bench_scene(ctx: &GpuContext, job: &BenchJob, path: &std::path::Path) -> Result<Vec<Point>> {
    let mut scene = load_scene(path, &ScriptLimits::default())?.scene;
    scene.settings.width = job.width;
    scene.settings.height = job.height;
    let name = path.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let indices = FrameSet::Spread(job.frames).indices(scene.frame_count());
    let casts = scene.nodes.iter().any(|n| matches!(&n.kind, NodeKind::Light(l) if l.cast_shadows));
    let ranged = crate::render::ranged_lights(&scene) >= crate::render::RANGED_TILES_FROM;
    let started = std::time::Instant::now();
    let references = References::of(&scene, &indices, casts)?;
    if !job.quiet {
        eprintln!(
            "bench: {name}: reference ({} frame(s), exact spheres and cylinders, {s}x{s} \
             supersampling) in {:.1} s",
            indices.len(),
            started.elapsed().as_secs_f64(),
            s = measure::REFERENCE_SUPERSAMPLE
        );
    }
    let mut points = Vec::new();
    for quality in sweep(casts, ranged) {
        let point = measure::measure(ctx, &scene, &name, quality, &indices, &references)?;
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
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::ImageF32;

    fn point(scene: &str, ms: f64, rmse: f64) -> Point {
        Point {
            scene: scene.into(),
            quality: Quality::SCRIPTS_OWN,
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
    fn a_scene_of_ranged_lights_gets_one_point_without_its_lists() {
        let off = |all: Vec<Quality>| all.iter().filter(|q| !q.light_lists).count();
        assert_eq!(off(sweep(false, true)), 1);
        assert_eq!(off(sweep(true, false)), 0);
        assert_eq!(sweep(false, true).len(), sweep(false, false).len() + 1);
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
