//! Models kept from one run of a script to the next (`footlight watch`): the script run
//! again after an edit finds each OBJ and glTF it loads already read, as long as every
//! file that load read (the model, its MTL libraries, `.bin` files and images) has the
//! same bytes (and every file it looked for and did not find, a missing MTL library, is
//! still absent). The bytes are read and hashed again on every run (reading is cheap beside
//! parsing), not trusted to a modification time, which a quick editor can leave unchanged.
//! The renderer then finds the same meshes and textures (the same `Arc`s) and keeps their
//! GPU buffers. (An image file a script names is found decoded by `Texture::load` itself,
//! by its bytes, while a scene holds it; a model has no such owner between runs, so the
//! watch owns this cache.)

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, SystemTime};

use crate::scene::GltfLoad;
use crate::scene::ObjLoad;

/// What a load gave.
#[derive(Clone)]
pub enum Cached {
    Obj(Arc<ObjLoad>),
    Gltf(Arc<GltfLoad>),
}

impl Cached {
    pub fn obj(&self) -> Option<Arc<ObjLoad>> {
        match self {
            Cached::Obj(o) => Some(o.clone()),
            _ => None,
        }
    }

    pub fn gltf(&self) -> Option<Arc<GltfLoad>> {
        match self {
            Cached::Gltf(g) => Some(g.clone()),
            _ => None,
        }
    }
}

/// The files a load read, and those it looked for and did not find.
#[derive(Default)]
pub struct LoadFiles {
    pub read: Vec<PathBuf>,
    pub absent: Vec<PathBuf>,
}

struct Entry {
    /// Every file the load read, with the hash of its bytes then; None for a file it
    /// looked for and did not find.
    files: Vec<(PathBuf, Option<u64>)>,
    value: Cached,
    /// The last run that used it.
    run: u64,
}

#[derive(Default)]
struct Entries {
    by_key: HashMap<String, Entry>,
    run: u64,
}

/// The loads of earlier runs, by what was asked for (a file and its options). Clones share
/// one cache.
#[derive(Clone, Default)]
pub struct AssetCache {
    entries: Arc<Mutex<Entries>>,
}

/// The hash of a file's bytes; None when it cannot be read (then nothing is reused).
fn file_hash(path: &Path) -> Option<u64> {
    crate::hash::file_hash(path).ok().map(|(hash, _)| hash)
}

impl AssetCache {
    /// Starts a run: what it does not use again is dropped when the next run starts.
    pub fn start_run(&self) {
        if let Ok(mut e) = self.entries.lock() {
            let last = e.run;
            e.by_key.retain(|_, entry| entry.run == last);
            e.run += 1;
        }
    }

    /// The load kept under `key`, if every file it read still has the bytes it had. The
    /// files are read and hashed without holding the lock.
    pub fn get(&self, key: &str) -> Option<Cached> {
        let (files, value) = {
            let e = self.entries.lock().ok()?;
            let entry = e.by_key.get(key)?;
            (entry.files.clone(), entry.value.clone())
        };
        if !files.iter().all(|(path, hash)| file_hash(path) == *hash) {
            return None;
        }
        let mut e = self.entries.lock().ok()?;
        let run = e.run;
        if let Some(entry) = e.by_key.get_mut(key) {
            entry.run = run;
        }
        Some(value)
    }

    /// Keeps `value`, the load asked for as `key`, which read and missed the files of
    /// `inputs` and started at `started`. Not kept when a file it read was written while
    /// the load ran (or just before: a file's time is the kernel's coarse clock), since
    /// the bytes hashed now may not be the bytes the load read, nor when a file it missed
    /// exists now.
    pub fn put(&self, key: String, inputs: &LoadFiles, value: Cached, started: SystemTime) {
        let settled =
            started.checked_sub(Duration::from_millis(100)).unwrap_or(SystemTime::UNIX_EPOCH);
        let written = |f: &PathBuf| std::fs::metadata(f).and_then(|m| m.modified()).ok();
        if inputs.read.iter().any(|f| written(f).is_none_or(|t| t > settled)) {
            return;
        }
        let read: Option<Vec<(PathBuf, Option<u64>)>> =
            inputs.read.iter().map(|f| file_hash(f).map(|h| (f.clone(), Some(h)))).collect();
        let Some(mut files) = read else { return };
        for f in &inputs.absent {
            if std::fs::symlink_metadata(f).is_ok() {
                return;
            }
            files.push((f.clone(), None));
        }
        let Ok(mut e) = self.entries.lock() else { return };
        let run = e.run;
        e.by_key.insert(key, Entry { files, value, run });
    }

    /// How many loads are kept.
    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.by_key.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
