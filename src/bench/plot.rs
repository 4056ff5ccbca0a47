//! What `footlight bench` writes: every point as a CSV row, and the plot of time against
//! error with each scene's Pareto front named.

use std::path::Path;

use super::measure::Point;
use super::sweep::Tessellation;
use crate::scene::ShadowFilter;
use crate::{Error, Result};

pub fn write_csv(points: &[Point], path: &Path) -> Result<()> {
    let mut text = String::from(
        "scene,supersample,msaa,tessellation,light_cutoff,target,shadow_resolution,shadow_filter,triangles,ms_per_frame,rmse_codes,max_codes,shadow_disagree,pareto,light_lists\n",
    );
    for p in points {
        let (resolution, filter) = match p.quality.shadows {
            Some((r, ShadowFilter::Hard)) => (r.to_string(), "hard"),
            Some((r, ShadowFilter::Pcf)) => (r.to_string(), "pcf"),
            None => (String::new(), ""),
        };
        text += &format!(
            "{},{},{},{},{},{},{},{},{},{:.3},{:.4},{},{},{},{}\n",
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
            p.pareto,
            if p.quality.light_lists { "on" } else { "off" }
        );
    }
    crate::atomic::write_atomic(path, text.as_bytes())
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

/// The chart the plot draws on: log time against log error.
type Chart<'a> = plotters::chart::ChartContext<
    'a,
    plotters::prelude::BitMapBackend<'a>,
    plotters::prelude::Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// Time per frame (log) against error (log), one colour per scene: meshes as dots, exact
/// spheres and cylinders as triangles, each scene's Pareto front ringed, joined by a line
/// and numbered ([`front_name`]); a legend says what the colours and
/// the shapes are, and a panel beside the plot gives each numbered point's settings.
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
    let root = BitMapBackend::new(path, (1500, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| failed(e.to_string()))?;
    let (plot_area, panel) = root.split_horizontally(1060);
    let mut chart = chart(&plot_area, points, adapter, text).map_err(|e| failed(e.to_string()))?;
    let mut scenes: Vec<&str> = points.iter().map(|p| p.scene.as_str()).collect();
    scenes.dedup();
    let mut fronts = Vec::new();
    for (k, scene) in scenes.iter().enumerate() {
        let mine: Vec<&Point> = points.iter().filter(|p| p.scene == *scene).collect();
        let color = Palette99::pick(k).to_rgba();
        let front =
            draw_scene(&mut chart, scene, &mine, color, text).map_err(|e| failed(e.to_string()))?;
        fronts.push((*scene, color, front));
    }
    if text {
        draw_front_panel(&panel, &fronts).map_err(|e| failed(e.to_string()))?;
    }
    if text {
        draw_marker_legend(&mut chart).map_err(|e| failed(e.to_string()))?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| failed(e.to_string()))?;
    }
    root.present().map_err(|e| failed(e.to_string()))?;
    Ok(())
}

/// A point's place on the plot: its time, and its error kept above zero for the log axis.
fn at(p: &Point) -> (f64, f64) {
    (p.ms_per_frame, p.rmse.max(1e-3))
}

/// The axes, over every point, with their captions when there is a font.
fn chart<'a>(
    root: &plotters::drawing::DrawingArea<
        plotters::prelude::BitMapBackend<'a>,
        plotters::coord::Shift,
    >,
    points: &[Point],
    adapter: &str,
    text: bool,
) -> std::result::Result<Chart<'a>, String> {
    use plotters::prelude::*;
    let (t0, t1) =
        points.iter().map(at).fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (e0, e1) =
        points.iter().map(at).fold((f64::MAX, 0.0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let mut builder = ChartBuilder::on(root);
    builder.margin(20);
    if text {
        builder
            .caption(format!("footlight bench: time against error ({adapter})"), ("sans-serif", 18))
            .x_label_area_size(45)
            .y_label_area_size(70);
    }
    let mut chart = builder
        .build_cartesian_2d(
            ((t0 * 0.8).max(1e-3)..t1 * 1.6).log_scale(),
            ((e0 * 0.8)..e1 * 1.25).log_scale(),
        )
        .map_err(|e| e.to_string())?;
    if text {
        chart
            .configure_mesh()
            .x_labels(9)
            .y_labels(20)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.1}"))
            .x_desc("time per frame (ms, log)")
            .y_desc("RMS error against the reference (8-bit sRGB codes, log)")
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(chart)
}

/// The name of a scene's `n`-th front point (from 0) on the plot: the initials of the
/// scene's words and its place along the front from the fastest (`bs1` for bench_scene,
/// `bml1` for bench_many_lights, `d1` for demo).
fn front_name(scene: &str, n: usize) -> String {
    let initials: String =
        scene.split(['_', '-', ' ']).filter_map(|word| word.chars().next()).collect();
    format!("{}{}", if initials.is_empty() { "?".into() } else { initials }, n + 1)
}

/// One scene's points in its colour, its front ringed, joined and numbered; returns the
/// front, fastest first.
fn draw_scene<'p>(
    chart: &mut Chart<'_>,
    scene: &str,
    mine: &[&'p Point],
    color: plotters::style::RGBAColor,
    text: bool,
) -> std::result::Result<Vec<&'p Point>, String> {
    use plotters::prelude::*;
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let (exact, meshes): (Vec<&Point>, Vec<&Point>) =
        mine.iter().partition(|p| p.quality.tessellation == Tessellation::Exact);
    let series = chart
        .draw_series(meshes.iter().map(|p| Circle::new(at(p), 4, color.filled())))
        .map_err(e)?;
    if text {
        series
            .label(scene)
            .legend(move |(x, y)| Rectangle::new([(x - 5, y - 5), (x + 5, y + 5)], color.filled()));
    }
    chart
        .draw_series(exact.iter().map(|p| TriangleMarker::new(at(p), 6, color.filled())))
        .map_err(e)?;
    let mut front: Vec<&'p Point> = mine.iter().copied().filter(|p| p.pareto).collect();
    front.sort_by(|a, b| a.ms_per_frame.total_cmp(&b.ms_per_frame));
    chart
        .draw_series(LineSeries::new(front.iter().map(|p| at(p)), color.stroke_width(2)))
        .map_err(e)?;
    chart
        .draw_series(front.iter().map(|p| Circle::new(at(p), 8, color.stroke_width(2))))
        .map_err(e)?;
    if text {
        // Above and below in turn: neighbours along a front are often close.
        let font = ("sans-serif", 13).into_font().color(&color.mix(1.0));
        chart
            .draw_series(front.iter().enumerate().map(|(n, p)| {
                let offset = if n % 2 == 0 { (9, -20) } else { (9, 8) };
                EmptyElement::at(at(p)) + Text::new(front_name(scene, n), offset, font.clone())
            }))
            .map_err(e)?;
    }
    Ok(front)
}

/// Beside the plot, each scene's front: every numbered point's time, error and settings.
fn draw_front_panel(
    panel: &plotters::drawing::DrawingArea<
        plotters::prelude::BitMapBackend<'_>,
        plotters::coord::Shift,
    >,
    fronts: &[(&str, plotters::style::RGBAColor, Vec<&Point>)],
) -> std::result::Result<(), String> {
    use plotters::prelude::*;
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let mut y = 40;
    let line = |text: String, y: i32, color: &RGBAColor| {
        panel.draw(&Text::new(text, (10, y), ("sans-serif", 13).into_font().color(color)))
    };
    line("The Pareto fronts (no other setting is both".into(), y, &BLACK.to_rgba()).map_err(e)?;
    line("faster and more accurate), fastest first:".into(), y + 16, &BLACK.to_rgba())
        .map_err(e)?;
    y += 44;
    for (scene, color, front) in fronts {
        line(format!("{scene}:"), y, color).map_err(e)?;
        y += 18;
        for (n, p) in front.iter().enumerate() {
            let text = format!(
                "{:<4} {:>6.1} ms {:>6.2} codes  {}",
                front_name(scene, n),
                p.ms_per_frame,
                p.rmse,
                p.quality.label()
            );
            line(text, y, color).map_err(e)?;
            y += 16;
        }
        y += 10;
    }
    line("ssNx: supersampling, msaaN: samples a pixel,".into(), y + 6, &BLACK.to_rgba())
        .map_err(e)?;
    line("tessF: F times the script's segments (exact:".into(), y + 22, &BLACK.to_rgba())
        .map_err(e)?;
    line("ray cast), 8-bit: an 8-bit target, cutoffC:".into(), y + 38, &BLACK.to_rgba())
        .map_err(e)?;
    line("light culling, shadowsN: map resolution,".into(), y + 54, &BLACK.to_rgba()).map_err(e)?;
    line("lists-off: no per-tile lists of ranged lights".into(), y + 70, &BLACK.to_rgba())
        .map_err(e)?;
    Ok(())
}

/// Legend entries for the shapes, drawn in black: what a dot, a triangle and a ring are.
fn draw_marker_legend(chart: &mut Chart<'_>) -> std::result::Result<(), String> {
    use plotters::prelude::*;
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let none = || std::iter::empty::<Circle<(f64, f64), i32>>();
    chart
        .draw_series(none())
        .map_err(e)?
        .label("dot: tessellated meshes")
        .legend(|(x, y)| Circle::new((x, y), 4, BLACK.filled()));
    chart
        .draw_series(none())
        .map_err(e)?
        .label("triangle: exact spheres and cylinders")
        .legend(|(x, y)| TriangleMarker::new((x, y), 6, BLACK.filled()));
    chart
        .draw_series(none())
        .map_err(e)?
        .label("ring, line, name: the Pareto front")
        .legend(|(x, y)| Circle::new((x, y), 8, BLACK.stroke_width(2)));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::front_name;

    #[test]
    fn scenes_sharing_an_initial_get_front_names_apart() {
        assert_eq!(front_name("bench_scene", 0), "bs1");
        assert_eq!(front_name("bench_many_lights", 2), "bml3");
        assert_eq!(front_name("demo", 8), "d9");
        assert_eq!(front_name("", 0), "?1");
    }
}
