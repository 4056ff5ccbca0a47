//! Loading a scene from a script: run once, or kept running for `update`.

use std::path::Path;

use super::cache::AssetCache;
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
    load_scene_cached(path, source, limits, None)
}

/// [`load_scene_from_source`], finding in `cache` (when given) the OBJ and glTF models that
/// earlier runs loaded and whose files did not change, and keeping there what this run
/// loads (`footlight watch`).
pub fn load_scene_cached(
    path: &Path,
    source: &str,
    limits: &ScriptLimits,
    cache: Option<&AssetCache>,
) -> Result<LoadedScene> {
    if let Some(cache) = cache {
        cache.start_run();
    }
    let cache = cache.cloned();
    if !update::defines_update(source) {
        let ran = run_script(path, source, limits, true, cache)?;
        return ran.finish(path);
    }
    update::load(path, source, limits, cache)
}
