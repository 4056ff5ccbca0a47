//! `footlight gallery`: one rendered picture per example script, a contact sheet of frames
//! spread over each animated one, and the markdown page that shows them with each
//! script's own description (its leading comment). The page is generated, never edited, so
//! it stays true to the scripts.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::frames::FrameSet;
use crate::job::{render, RenderJob};
use crate::output::FrameRecord;
use crate::render::BackendChoice;
use crate::script::{load_scene, ScriptLimits};
use crate::{Error, Result};

/// Frames on a contact sheet, at most.
pub const SHEET_FRAMES: u32 = 8;
/// Contact sheet columns.
const SHEET_COLUMNS: u32 = 4;

#[derive(Clone, Debug)]
pub struct GalleryJob {
    /// The folder of example scripts.
    pub scripts: PathBuf,
    /// The markdown page to write; its images go to a folder named after it, beside it.
    pub page: PathBuf,
    pub width: u32,
    pub height: u32,
    pub backend: BackendChoice,
    pub quiet: bool,
    /// Also write each animated example as an animated file beside its contact sheet:
    /// `"apng"` or `"gif"` (`--animations`); none by default, as the committed gallery
    /// keeps to stills and sheets.
    pub animations: Option<&'static str>,
}

/// What the gallery shows of one script.
#[derive(Clone, Debug)]
pub struct Entry {
    pub name: String,
    pub script: PathBuf,
    pub description: String,
    /// The frame shown large, and the scene's frame count.
    pub shown: FrameRecord,
    pub frame_count: u32,
    /// The frames on the contact sheet (empty for a still scene).
    pub sheet: Vec<FrameRecord>,
    /// The animated file of every frame, in the image folder (with `animations`).
    pub animation: Option<String>,
    pub render_ms: f64,
}

/// The leading `//` comment of a script, as one paragraph per blank-line-separated block,
/// with list items kept as markdown list items.
pub fn description(source: &str) -> String {
    let mut lines = Vec::new();
    for line in source.lines() {
        let Some(text) = line.trim_start().strip_prefix("//") else { break };
        lines.push(text.trim().to_string());
    }
    let mut out = String::new();
    for line in lines {
        let starts_item = line.starts_with("- ");
        if out.is_empty() {
            out = line;
        } else if starts_item || line.is_empty() {
            out.push('\n');
            out.push_str(&line);
        } else {
            out.push(' ');
            out.push_str(&line);
        }
    }
    out
}

/// The frames sampled for a scene of `count` frames: every `step`-th, at most
/// [`SHEET_FRAMES`]; `None` for a still scene (one frame).
pub fn sheet_step(count: u32) -> Option<u32> {
    (count > 1).then(|| count.div_ceil(SHEET_FRAMES))
}

/// Renders every script of `job.scripts` and writes the page and its images.
pub fn run(job: &GalleryJob) -> Result<Vec<Entry>> {
    let mut scripts: Vec<PathBuf> = std::fs::read_dir(&job.scripts)
        .map_err(|e| Error::io(&job.scripts, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
        .collect();
    scripts.sort();
    if scripts.is_empty() {
        return Err(Error::User(format!("{} holds no .rhai scripts", job.scripts.display())));
    }
    let images = image_folder(&job.page);
    std::fs::create_dir_all(&images).map_err(|e| Error::io(&images, e))?;
    let scratch = tempfile::tempdir().map_err(|e| Error::io(std::env::temp_dir(), e))?;
    let mut entries = Vec::new();
    let mut adapter = String::new();
    for script in &scripts {
        let (entry, used) = render_entry(job, script, scratch.path(), &images)?;
        if !job.quiet {
            eprintln!(
                "gallery: {} ({} frame(s) shown, {:.0} ms)",
                entry.name,
                entry.sheet.len().max(1),
                entry.render_ms
            );
        }
        adapter = used;
        entries.push(entry);
    }
    let page = page(job, &entries, &adapter);
    crate::atomic::write_atomic(&job.page, page.as_bytes())?;
    Ok(entries)
}

/// Where the page's images go: `docs/gallery.md` -> `docs/gallery/`.
pub fn image_folder(page: &Path) -> PathBuf {
    page.with_extension("")
}

fn render_entry(
    job: &GalleryJob,
    script: &Path,
    scratch: &Path,
    images: &Path,
) -> Result<(Entry, String)> {
    let name = script.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let source = std::fs::read_to_string(script).map_err(|e| Error::io(script, e))?;
    let frame_count = load_scene(script, &ScriptLimits::default())?.scene.frame_count();
    let out = scratch.join(&name);
    let mut render_job = RenderJob::new(script, &out);
    render_job.width = Some(job.width);
    render_job.height = Some(job.height);
    render_job.backend = job.backend;
    render_job.quiet = true;
    // The pictures are committed: smallest files, encoding time does not matter here.
    render_job.compression = crate::output::Compression::Best;
    let step = sheet_step(frame_count);
    if let Some(step) = step {
        render_job.frames = FrameSet::List((0..frame_count).step_by(step as usize).collect());
    }
    let report = render(&render_job)?;
    let mut frames = report.manifest.frames.clone();
    frames.sort_by_key(|f| f.index);
    let shown = frames.get(frames.len() / 2).cloned().ok_or_else(|| {
        Error::Internal(format!("{}: a render reported no frame", script.display()))
    })?;
    let picture = images.join(format!("{name}.png"));
    std::fs::copy(out.join(&shown.file), &picture).map_err(|e| Error::io(&picture, e))?;
    let sheet = if step.is_some() { frames } else { Vec::new() };
    if !sheet.is_empty() {
        let paths: Vec<PathBuf> = sheet.iter().map(|f| out.join(&f.file)).collect();
        contact_sheet(&paths, &images.join(format!("{name}_sheet.png")))?;
    }
    let animation = match (job.animations, sheet.is_empty()) {
        (Some(kind), false) => Some(animated_file(&render_job, &name, kind, images)?),
        _ => None,
    };
    let entry = Entry {
        name,
        script: script.to_path_buf(),
        description: description(&source),
        shown,
        frame_count,
        sheet,
        animation,
        render_ms: report.manifest.total_ms,
    };
    Ok((entry, report.manifest.adapter.name.clone()))
}

/// The frames at half size, [`SHEET_COLUMNS`] to a row, in order.
/// Every frame of the example `job` renders, as `images/NAME.KIND` (an animated PNG or a
/// GIF): the file's name.
fn animated_file(job: &RenderJob, name: &str, kind: &str, images: &Path) -> Result<String> {
    let file = format!("{name}.{kind}");
    let mut job = job.clone();
    job.frames = FrameSet::All;
    job.write_files = false;
    job.video = Some(crate::output::video::VideoOptions::new(images.join(&file)));
    render(&job)?;
    Ok(file)
}

fn contact_sheet(frames: &[PathBuf], to: &Path) -> Result<()> {
    let mut tiles = Vec::new();
    for path in frames {
        let image = image::open(path)
            .map_err(|e| Error::User(format!("{}: cannot read it: {e}", path.display())))?;
        let (w, h) = (image.width() / 2, image.height() / 2);
        tiles.push(image::imageops::resize(
            &image.to_rgb8(),
            w.max(1),
            h.max(1),
            image::imageops::Triangle,
        ));
    }
    let (w, h) = (tiles[0].width(), tiles[0].height());
    let columns = SHEET_COLUMNS.min(tiles.len() as u32);
    let rows = (tiles.len() as u32).div_ceil(columns);
    let mut sheet = image::RgbImage::new(w * columns, h * rows);
    for (i, tile) in tiles.iter().enumerate() {
        let (c, r) = (i as u32 % columns, i as u32 / columns);
        image::imageops::replace(&mut sheet, tile, (c * w) as i64, (r * h) as i64);
    }
    let mut bytes = Vec::new();
    sheet
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| Error::Internal(format!("encoding the contact sheet: {e}")))?;
    crate::atomic::write_atomic(to, &bytes)
}

fn page(job: &GalleryJob, entries: &[Entry], adapter: &str) -> String {
    let folder = image_folder(&job.page);
    let folder = folder.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let mut md = String::new();
    let _ = writeln!(md, "# Gallery\n");
    let _ = writeln!(
        md,
        "One picture per example script of `{}`, rendered by footlight itself at {}x{} on {} \
         (footlight {}). Each script's description is its own opening comment.\n",
        job.scripts.display(),
        job.width,
        job.height,
        adapter,
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        md,
        "This page is generated: do not edit it. `footlight gallery` (from the repository \
         root) renders every script again and rewrites it and `{folder}/`; \
         docs/scripting.md says more.\n"
    );
    for e in entries {
        let _ = writeln!(md, "## {}\n", e.name);
        let _ = writeln!(md, "`{}`\n", e.script.display());
        let _ = writeln!(md, "{}\n", e.description);
        let _ = writeln!(md, "![{}]({folder}/{}.png)\n", e.name, e.name);
        if e.sheet.is_empty() {
            let _ = writeln!(md, "A still scene: one frame.\n");
        } else {
            let listed: Vec<String> = e.sheet.iter().map(|f| f.index.to_string()).collect();
            let _ = writeln!(
                md,
                "Frame {} of {} (t = {:.2} s) above; the contact sheet below shows frames {} \
                 (t = {:.2} to {:.2} s).\n",
                e.shown.index,
                e.frame_count,
                e.shown.time,
                listed.join(", "),
                e.sheet[0].time,
                e.sheet[e.sheet.len() - 1].time
            );
            let _ = writeln!(md, "![{}, contact sheet]({folder}/{}_sheet.png)\n", e.name, e.name);
            if let Some(file) = &e.animation {
                let _ = writeln!(
                    md,
                    "Every frame, playing: ![{}, animated]({folder}/{file})\n",
                    e.name
                );
            }
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_is_the_opening_comment_with_its_list_items() {
        let source = "// Moving lights: keyed\n// point lights.\n// - a red one;\n// - a blue\n//   one.\n\nsettings(#{});\n// not this\n";
        assert_eq!(
            description(source),
            "Moving lights: keyed point lights.\n- a red one;\n- a blue one."
        );
        assert_eq!(description("settings(#{});"), "");
    }

    #[test]
    fn the_sheet_samples_at_most_eight_frames_evenly() {
        assert_eq!(sheet_step(1), None);
        assert_eq!(sheet_step(2), Some(1));
        assert_eq!(sheet_step(8), Some(1));
        assert_eq!(sheet_step(48), Some(6));
        assert_eq!(sheet_step(96), Some(12));
        // 9 frames, every 2nd: 0 2 4 6 8, five frames.
        assert_eq!(sheet_step(9), Some(2));
    }
}
