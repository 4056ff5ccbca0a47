//! Every ```rhai example of the README and of docs/scripting.md runs: it loads without an
//! error or a warning, renders on the GPU, and an example that animates gives frames that
//! differ from its first.
//! The examples are written into a project folder of their own (with copies of assets/ and
//! shaders/, which some of them read as `../assets/..`, as a script in scripts/ would).

mod common;

use std::path::{Path, PathBuf};

use footlight::frames::FrameSet;
use footlight::job::{render, RenderJob};
use footlight::script::{load_scene, ScriptLimits};

/// The documents whose ```rhai blocks are examples a reader copies.
const DOCUMENTS: &[&str] = &["README.md", "docs/scripting.md"];

/// Every ```rhai block of [`DOCUMENTS`], each with where its text starts (`file:line`).
fn examples() -> Vec<(String, String)> {
    let mut blocks = Vec::new();
    for document in DOCUMENTS {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(document);
        let text = std::fs::read_to_string(&path).unwrap();
        let mut current: Option<(String, String)> = None;
        for (n, line) in text.lines().enumerate() {
            match current.as_mut() {
                None if line.trim() == "```rhai" => {
                    current = Some((format!("{document}:{}", n + 2), String::new()))
                }
                Some(_) if line.trim() == "```" => blocks.extend(current.take()),
                Some((_, body)) => {
                    body.push_str(line);
                    body.push('\n');
                }
                None => {}
            }
        }
    }
    blocks
}

/// A project folder (`footlight.toml`, assets/, shaders/) with each example as scripts/example_N.rhai.
fn project(examples: &[(String, String)]) -> (tempfile::TempDir, Vec<(String, PathBuf)>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("footlight.toml"), "").unwrap();
    for folder in ["assets", "shaders"] {
        common::copy_folder(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join(folder),
            &dir.path().join(folder),
        );
    }
    std::fs::create_dir(dir.path().join("scripts")).unwrap();
    let scripts = examples
        .iter()
        .enumerate()
        .map(|(i, (line, body))| {
            let path = dir.path().join("scripts").join(format!("example_{}.rhai", i + 1));
            std::fs::write(&path, body).unwrap();
            (line.clone(), path)
        })
        .collect();
    (dir, scripts)
}

#[test]
fn the_documents_have_examples_and_some_of_them_animate() {
    let examples = examples();
    assert!(examples.len() >= 13, "found {} examples in {DOCUMENTS:?}", examples.len());
    let (_dir, scripts) = project(&examples);
    let animated = scripts
        .iter()
        .filter(|(_, s)| load_scene(s, &ScriptLimits::default()).unwrap().scene.frame_count() > 1)
        .count();
    assert!(animated >= 7, "{animated} of the examples animate");
}

#[test]
fn every_example_loads_without_a_warning() {
    let (_dir, scripts) = project(&examples());
    for (line, script) in &scripts {
        let loaded =
            load_scene(script, &ScriptLimits::default()).unwrap_or_else(|e| panic!("{line}: {e}"));
        assert_eq!(loaded.warnings, Vec::<String>::new(), "{line}");
    }
}

#[test]
fn every_example_renders_and_the_animated_ones_move() {
    let (dir, scripts) = project(&examples());
    common::on_each_gpu("every_example_renders_and_the_animated_ones_move", |_| {
        for (line, script) in &scripts {
            let count = load_scene(script, &ScriptLimits::default()).unwrap().scene.frame_count();
            let out = dir.path().join("out").join(script.file_stem().unwrap());
            let mut job = RenderJob::new(script, &out);
            job.backend = common::test_backend();
            job.width = Some(96);
            job.height = Some(54);
            job.quiet = true;
            // Five frames spread over the animation: none of them is the first picture again
            // (the spins are sampled at angles that are not multiples of 90 degrees).
            job.frames = FrameSet::Spread(5);
            let report = render(&job).unwrap_or_else(|e| panic!("{line}: {e}"));
            let frames: Vec<image::RgbImage> = report
                .manifest
                .frames
                .iter()
                .map(|f| image::open(out.join(&f.file)).unwrap().to_rgb8())
                .collect();
            assert_eq!(frames.len(), count.min(5) as usize, "{line}");
            for (k, frame) in frames.iter().enumerate().skip(1) {
                assert!(
                    *frame != frames[0],
                    "{line}: the example animates ({count} frames), but \
                     its sampled frame {k} is the same picture as its first"
                );
            }
        }
    });
}
