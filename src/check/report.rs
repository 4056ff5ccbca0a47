//! The mismatch report: for each failing frame, the rendered frame, its golden and a
//! difference picture, and an `index.html` showing them side by side with the figures.
//! The page is self-contained: it opens from the folder, with no server and no network.

use std::fmt::Write as _;
use std::path::Path;

use super::bounds::Bounds;
use super::{escape_xml as escape, FrameResult, Outcome};
use crate::atomic::write_atomic;
use crate::output::frame_file_name;
use crate::{Error, Result};

/// A colour for a difference of `d` in [0, 1]: black, then blue, red, yellow and white
/// (a heat scale, so small differences show and large ones stand out).
pub fn heat(d: f64) -> [u8; 3] {
    let stops: [(f64, [f64; 3]); 5] = [
        (0.0, [0.0, 0.0, 0.0]),
        (0.25, [0.0, 0.2, 1.0]),
        (0.5, [1.0, 0.0, 0.2]),
        (0.75, [1.0, 0.9, 0.0]),
        (1.0, [1.0, 1.0, 1.0]),
    ];
    let d = d.clamp(0.0, 1.0);
    for pair in stops.windows(2) {
        let ((t0, c0), (t1, c1)) = (pair[0], pair[1]);
        if d <= t1 {
            let s = (d - t0) / (t1 - t0);
            return [0, 1, 2].map(|i| ((c0[i] + (c1[i] - c0[i]) * s) * 255.0).round() as u8);
        }
    }
    [255, 255, 255]
}

/// The difference picture: each pixel's largest channel difference, times `gain`, on the
/// heat scale (a difference of 255 / gain code values or more is white). With a reference
/// golden's `bounds`, the difference is how far the pixel lies beyond them, what the check
/// counts: black wherever the frame keeps them.
pub fn difference_picture(
    actual: &image::RgbImage,
    golden: &image::RgbImage,
    bounds: Option<&Bounds>,
    gain: f64,
) -> image::RgbImage {
    image::RgbImage::from_fn(actual.width(), actual.height(), |x, y| {
        let (a, g) = (actual.get_pixel(x, y).0, golden.get_pixel(x, y).0);
        let d = (0..3)
            .map(|c| match bounds {
                Some(b) => b.beyond(x, y, c, a[c]),
                None => a[c].abs_diff(g[c]),
            })
            .max()
            .unwrap_or(0);
        image::Rgb(heat(d as f64 * gain / 255.0))
    })
}

fn save(image: &image::RgbImage, path: &Path) -> Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| Error::User(format!("{}: {e}", path.display())))?;
    write_atomic(path, &bytes)
}

/// Writes the report of the failing frames of `results` into `dir`.
pub fn write(dir: &Path, results: &[FrameResult], golden_dir: &Path, gain: f64) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut rows = String::new();
    let mut failures = 0;
    let mut pictures: Vec<Pictures> = Vec::new();
    for r in results.iter().filter(|r| r.failed()) {
        failures += 1;
        let stem = format!("{}_{}", r.scene, frame_file_name(r.frame).trim_end_matches(".png"));
        let actual_name = format!("{stem}.actual.png");
        let mut cells = String::new();
        if !r.actual.is_empty() {
            write_atomic(&dir.join(&actual_name), &r.actual)?;
            let _ = write!(
                cells,
                "<figure><img src=\"{}\" alt=\"rendered\"><figcaption>rendered</figcaption></figure>",
                escape(&actual_name)
            );
        }
        let golden_path = golden_dir.join(&r.scene).join(frame_file_name(r.frame));
        if let (Ok(golden), Ok(actual)) =
            (image::open(&golden_path), image::load_from_memory(&r.actual))
        {
            let (golden, actual) = (golden.to_rgb8(), actual.to_rgb8());
            let golden_name = format!("{stem}.golden.png");
            save(&golden, &dir.join(&golden_name))?;
            let _ = write!(
                cells,
                "<figure><img src=\"{}\" alt=\"golden\"><figcaption>golden</figcaption></figure>",
                escape(&golden_name)
            );
            if golden.dimensions() == actual.dimensions() {
                let diff_name = format!("{stem}.diff.png");
                let bounds = Bounds::read(&golden_path, golden.dimensions()).ok().flatten();
                let picture = difference_picture(&actual, &golden, bounds.as_ref(), gain);
                save(&picture, &dir.join(&diff_name))?;
                let what =
                    if bounds.is_some() { "beyond the golden's bounds" } else { "difference" };
                let names = [actual_name.clone(), golden_name.clone(), diff_name.clone()];
                pictures.push(Pictures { scene: r.scene.clone(), frame: r.frame, names });
                let _ = write!(
                    cells,
                    "<figure><img src=\"{}\" alt=\"difference\"><figcaption>{what} \
                     (x{gain}, heat scale)</figcaption></figure>",
                    escape(&diff_name)
                );
            }
        }
        let figures = figures_text(r, golden_dir);
        let _ = writeln!(
            rows,
            "<section class=\"frame\"><h2>{} frame {}</h2><p>{}</p><div class=\"images\">{cells}</div></section>",
            escape(&r.scene),
            r.frame,
            escape(&figures)
        );
    }
    let flipbooks = flipbooks(&pictures, gain);
    let html = format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>footlight check: {failures} failing frame(s)</title>
<style>
body {{ font-family: sans-serif; background: #202124; color: #e8eaed; margin: 2em; }}
.images {{ display: flex; gap: 1em; flex-wrap: wrap; }}
figure {{ margin: 0; }}
img {{ image-rendering: pixelated; width: 320px; border: 1px solid #5f6368; }}
figcaption {{ text-align: center; font-size: 0.9em; }}
</style></head>
<body data-images-loaded="0">
<h1>footlight check: {failures} failing frame(s)</h1>
{flipbooks}{rows}<script>
// Marks how many pictures loaded, for tools that read the page (tests use it).
window.addEventListener("load", () => {{
  const loaded = [...document.images].filter((i) => i.complete && i.naturalWidth > 0).length;
  document.body.dataset.imagesLoaded = String(loaded);
}});
</script>
</body></html>
"#
    );
    write_atomic(&dir.join("index.html"), html.as_bytes())
}

/// What the report says of failing frame `r`: how many pixels are beyond the tolerance and
/// the worst one, or the line the console prints.
fn figures_text(r: &FrameResult, golden_dir: &Path) -> String {
    match &r.outcome {
        Outcome::Fail { beyond, allowed, worst, total, flip, edges } => format!(
            "{beyond} of {total} px beyond the tolerance (allowed {allowed}){}; worst at \
             ({}, {}): {:?} against {:?}{}",
            crate::check::edge_text(edges),
            worst.x,
            worst.y,
            worst.actual,
            worst.golden,
            flip.map(|f| format!("; FLIP mean {:.4}, 99th percentile {:.4}", f.mean, f.p99))
                .unwrap_or_default()
        ),
        _ => r.line(golden_dir),
    }
}

/// One failing frame's three pictures in the report: rendered, golden, difference.
struct Pictures {
    scene: String,
    frame: u32,
    names: [String; 3],
}

/// A flip-book for each scene with more than one failing frame: its rendered, golden and
/// difference pictures side by side, one frame at a time, stepped with the buttons, the
/// slider or the arrow keys (after a click on it), or played. The page stays
/// self-contained: the frames' names are in the section, the pictures beside the page.
fn flipbooks(pictures: &[Pictures], gain: f64) -> String {
    let mut out = String::new();
    let mut scenes: Vec<&str> = pictures.iter().map(|p| p.scene.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let frames: Vec<&Pictures> = pictures.iter().filter(|p| p.scene == scene).collect();
        if frames.len() < 2 {
            continue;
        }
        let list: Vec<serde_json::Value> = frames
            .iter()
            .map(|p| serde_json::json!({ "frame": p.frame, "pictures": p.names }))
            .collect();
        let data = escape(&serde_json::Value::Array(list).to_string());
        let figure = |k: usize, caption: &str| {
            format!(
                "<figure><img class=\"fb\" data-k=\"{k}\" src=\"{}\" alt=\"{caption}\"><figcaption>{caption}</figcaption></figure>",
                escape(&frames[0].names[k])
            )
        };
        let _ = writeln!(
            out,
            "<section class=\"flipbook\" tabindex=\"0\" data-scene=\"{}\" data-frames=\"{data}\"><h2>{} flip-book: its {} failing frames</h2>\
             <p><button class=\"fb-prev\">previous</button> <input class=\"fb-scrub\" type=\"range\" min=\"0\" max=\"{}\" value=\"0\" aria-label=\"frame\"> \
             <button class=\"fb-next\">next</button> <button class=\"fb-play\">play</button> <span class=\"fb-label\">frame {} (1 / {})</span></p>\
             <div class=\"images\">{}{}{}</div></section>",
            escape(scene),
            escape(scene),
            frames.len(),
            frames.len() - 1,
            frames[0].frame,
            frames.len(),
            figure(0, "rendered"),
            figure(1, "golden"),
            figure(2, &format!("difference (x{gain}, heat scale)")),
        );
    }
    if !out.is_empty() {
        out.push_str(FLIPBOOK_SCRIPT);
    }
    out
}

/// What makes the flip-books step and play (4 frames a second).
const FLIPBOOK_SCRIPT: &str = r#"<script>
for (const book of document.querySelectorAll("section.flipbook")) {
  const frames = JSON.parse(book.dataset.frames);
  const scrub = book.querySelector(".fb-scrub"), label = book.querySelector(".fb-label");
  const play = book.querySelector(".fb-play");
  let at = 0, timer = null;
  const show = (i) => {
    at = (i + frames.length) % frames.length;
    for (const img of book.querySelectorAll("img.fb")) img.src = frames[at].pictures[Number(img.dataset.k)];
    scrub.value = at;
    label.textContent = "frame " + frames[at].frame + " (" + (at + 1) + " / " + frames.length + ")";
    book.dataset.shown = String(frames[at].frame);
  };
  const stop = () => { clearInterval(timer); timer = null; play.textContent = "play"; };
  book.querySelector(".fb-prev").addEventListener("click", () => { stop(); show(at - 1); });
  book.querySelector(".fb-next").addEventListener("click", () => { stop(); show(at + 1); });
  scrub.addEventListener("input", () => { stop(); show(Number(scrub.value)); });
  play.addEventListener("click", () => {
    if (timer) { stop(); return; }
    timer = setInterval(() => show(at + 1), 250); play.textContent = "pause";
  });
  book.addEventListener("keydown", (e) => {
    if (e.key === "ArrowLeft") { stop(); show(at - 1); e.preventDefault(); }
    else if (e.key === "ArrowRight") { stop(); show(at + 1); e.preventDefault(); }
  });
  show(0);
}
</script>
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_heat_scale_runs_from_black_to_white() {
        assert_eq!(heat(0.0), [0, 0, 0]);
        assert_eq!(heat(1.0), [255, 255, 255]);
        assert_eq!(heat(0.5), [255, 0, 51]);
        assert_eq!(heat(7.0), [255, 255, 255]);
    }

    #[test]
    fn with_bounds_the_difference_is_what_lies_beyond_them() {
        let golden = image::RgbImage::from_pixel(2, 1, image::Rgb([100; 3]));
        let actual =
            image::RgbImage::from_fn(2, 1, |x, _| image::Rgb([[110; 3], [130; 3]][x as usize]));
        let bounds = Bounds {
            low: image::RgbImage::from_pixel(2, 1, image::Rgb([90; 3])),
            high: image::RgbImage::from_pixel(2, 1, image::Rgb([120; 3])),
        };
        let plain = difference_picture(&actual, &golden, None, 255.0 / 30.0);
        assert_ne!(plain.get_pixel(0, 0).0, [0; 3], "10 codes off the golden");
        let beyond = difference_picture(&actual, &golden, Some(&bounds), 255.0 / 30.0);
        assert_eq!(beyond.get_pixel(0, 0).0, [0; 3], "within its bounds");
        assert_eq!(beyond.get_pixel(1, 0).0, heat(10.0 / 30.0), "10 codes beyond");
    }
}
