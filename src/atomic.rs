//! Files written whole or not at all: a temporary name in the same folder, then a rename.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader sees the old file or the new one, never half of one. On error the temporary file
/// is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = Unfinished(dir.join(format!(".{name}.{}.tmp", std::process::id())));
    let result = (|| {
        let mut file = std::fs::File::create(&temp.0)?;
        if injected_panic(&name) {
            file.write_all(&bytes[..bytes.len() / 2])?;
            panic!("FOOTLIGHT_INJECT_PANIC: writing {name}");
        }
        file.write_all(bytes)?;
        file.flush()?;
        drop(file);
        std::fs::rename(&temp.0, path)
    })();
    result.map_err(|e| Error::io(path, e))
}

/// A temporary file not yet renamed into place; removed when dropped, so neither an error
/// nor a panic (its unwinding drops this) leaves half a file behind. After the rename the
/// removal finds nothing.
struct Unfinished(PathBuf);

impl Drop for Unfinished {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// Fault injection for the tests of what a panic leaves on disk: with
/// `FOOTLIGHT_INJECT_PANIC=frame_0002.png` in the environment, writing that file panics
/// half-way. Unset, this is one look at an environment variable read once.
fn injected_panic(name: &str) -> bool {
    static TARGET: std::sync::OnceLock<Option<String>> = std::sync::OnceLock::new();
    TARGET.get_or_init(|| std::env::var("FOOTLIGHT_INJECT_PANIC").ok()).as_deref() == Some(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame_0000.png");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let names: Vec<_> =
            std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn failed_atomic_write_leaves_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frame_0000.png");
        write_atomic(&path, b"old").unwrap();
        // A folder where the temporary file should go makes the write fail.
        let blocked = dir.path().join("missing").join("frame_0000.png");
        assert!(write_atomic(&blocked, b"new").is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
    }
}
