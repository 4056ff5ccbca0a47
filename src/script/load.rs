//! Loading a scene from a script: run once, or kept running for `update`.

use std::path::Path;

use super::limits::ScriptLimits;
use super::run::{run_script, LoadedScene};
use super::update;
use crate::{Error, Result};

/// Runs the script at `path` and returns the scene it built.
pub fn load_scene(path: &Path, limits: &ScriptLimits) -> Result<LoadedScene> {
    let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    load_scene_from_source(path, &source, limits)
}

/// Like [`load_scene`], with the script's text already read (`path` names it in errors and
/// decides where relative paths point).
///
/// A script that defines `fn update(t, frame)` keeps its engine: it runs on a thread of its
/// own (Rhai's engine cannot move between threads) that then calls `update` for each frame
/// the scene is asked for ([`update::UpdateScript`]).
pub fn load_scene_from_source(
    path: &Path,
    source: &str,
    limits: &ScriptLimits,
) -> Result<LoadedScene> {
    if !update::defines_update(source) {
        let ran = run_script(path, source, limits, true)?;
        return ran.finish(path);
    }
    update::load(path, source, limits)
}
