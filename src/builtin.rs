//! Scenes compiled into the binary, so that `footlight render` (the demo) and `footlight
//! bench` (the bench scenes) work from any folder, installed or not. The repository's
//! files are the source of truth: each is included from its path at build time, and a test
//! checks that the copies equal the files.
//!
//! A built-in scene is rendered from a private copy written to a temporary folder, laid
//! out as in the repository (scripts/, assets/, and a `footlight.toml` that makes the
//! folder the project the script's paths stay inside), so it loads exactly like the file.

use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// A file of the repository, compiled in.
pub struct BuiltinFile {
    /// Its path in the repository.
    pub path: &'static str,
    pub bytes: &'static [u8],
}

macro_rules! builtin {
    ($path:literal) => {
        BuiltinFile { path: $path, bytes: include_bytes!(concat!("../", $path)) }
    };
}

/// The demo and every file it loads.
pub const DEMO: &[BuiltinFile] = &[
    builtin!("scripts/demo.rhai"),
    builtin!("assets/models/pine.obj"),
    builtin!("assets/models/pine.mtl"),
];

/// The demo's script, in the repository and in a copy.
pub const DEMO_SCRIPT: &str = "scripts/demo.rhai";

/// The bench scenes (docs/performance.md): the timed scene and the many-lights one;
/// `footlight bench` also renders the demo.
pub const BENCH_SCENE: &[BuiltinFile] =
    &[builtin!("scripts/bench_scene.rhai"), builtin!("scripts/bench_many_lights.rhai")];

/// The marker of a project folder (paths in scripts stay inside it).
const PROJECT_MARKER: &str = "footlight.toml";

/// Writes `files` under `dir`, in their repository layout, with a `footlight.toml` when
/// `dir` has none. A file that is there already with other bytes is an error, and nothing
/// is written then: nothing of the user's is overwritten. Returns the paths written.
pub fn write_files<'a>(
    files: impl IntoIterator<Item = &'a BuiltinFile>,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let files: Vec<&BuiltinFile> = files.into_iter().collect();
    for file in &files {
        let path = dir.join(file.path);
        if let Ok(existing) = std::fs::read(&path) {
            if existing != file.bytes {
                return Err(Error::User(format!(
                    "{} exists and differs from footlight's copy; nothing was written (choose \
                     an empty folder, or move the file away)",
                    path.display()
                )));
            }
        }
    }
    let mut written = Vec::new();
    for file in files {
        let path = dir.join(file.path);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        crate::atomic::write_atomic(&path, file.bytes)?;
        written.push(path);
    }
    let marker = dir.join(PROJECT_MARKER);
    if !marker.exists() {
        std::fs::write(&marker, "").map_err(|e| Error::io(&marker, e))?;
        written.push(marker);
    }
    Ok(written)
}

/// A built-in scene written to a temporary folder, removed when this is dropped.
#[derive(Debug)]
pub struct Extracted {
    dir: tempfile::TempDir,
}

impl Extracted {
    /// Writes `files` to a new temporary folder.
    pub fn new<'a>(files: impl IntoIterator<Item = &'a BuiltinFile>) -> Result<Self> {
        let dir = tempfile::Builder::new()
            .prefix("footlight-builtin-")
            .tempdir()
            .map_err(|e| Error::io(std::env::temp_dir(), e))?;
        write_files(files, dir.path())?;
        Ok(Self { dir })
    }

    /// Where a file of the repository is in the copy.
    pub fn path(&self, repository_path: &str) -> PathBuf {
        self.dir.path().join(repository_path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The compiled-in copies are the repository's files, byte for byte.
    #[test]
    fn builtin_files_equal_the_repository_files() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for file in DEMO.iter().chain(BENCH_SCENE) {
            let on_disk = std::fs::read(root.join(file.path)).unwrap();
            assert!(on_disk == file.bytes, "{} differs from its built-in copy", file.path);
        }
    }

    #[test]
    fn writing_out_keeps_a_changed_file_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let first = write_files(DEMO, dir.path()).unwrap();
        assert_eq!(first.len(), DEMO.len() + 1, "the files and footlight.toml");
        // Writing the same files again is fine.
        write_files(DEMO, dir.path()).unwrap();
        let script = dir.path().join(DEMO_SCRIPT);
        std::fs::write(&script, "// mine").unwrap();
        std::fs::remove_file(dir.path().join("assets/models/pine.mtl")).unwrap();
        let err = write_files(DEMO, dir.path()).unwrap_err().to_string();
        assert!(err.contains("exists and differs"), "{err}");
        assert_eq!(std::fs::read_to_string(&script).unwrap(), "// mine");
        assert!(!dir.path().join("assets/models/pine.mtl").exists(), "nothing written");
    }
}
