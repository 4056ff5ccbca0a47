//! `render --skip-existing`: which of a job's frames are on disk already, as a manifest
//! there records them, made from the same inputs and settings. A frame counts only when its
//! file's SHA-256 is the one recorded, so a missing, truncated or altered frame, or one
//! from another script, is rendered again; a frame on disk that no manifest records is
//! rendered again too (nothing says what made it).

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;

use super::manifest::{FrameRecord, Manifest};
use crate::adapter::AdapterRecord;
use crate::hash::file_sha256;
use crate::Result;

/// The frames found on disk as recorded, and the adapter that rendered them (for a
/// manifest when nothing is left to render).
#[derive(Debug, Default)]
pub struct Kept {
    pub frames: Vec<FrameRecord>,
    pub adapter: Option<AdapterRecord>,
    /// Manifests in the folder whose frames cannot stand for this job's, and why.
    pub other_jobs: Vec<(String, String)>,
}

/// The frames of `indices` that `dir` holds as one of its manifests records them, from a
/// render whose frames `job` may stand for ([`Manifest::frames_differ`]).
pub fn kept(dir: &Path, job: &Manifest, indices: &[u32]) -> Result<Kept> {
    let mut found = Kept::default();
    if !dir.is_dir() {
        return Ok(found);
    }
    let wanted: std::collections::HashSet<u32> = indices.iter().copied().collect();
    let mut candidates: BTreeMap<u32, FrameRecord> = BTreeMap::new();
    for (name, manifest) in Manifest::read_all(dir)? {
        if let Some(why) = manifest.frames_differ(job) {
            found.other_jobs.push((name, why));
            continue;
        }
        found.adapter.get_or_insert(manifest.adapter.clone());
        for frame in manifest.frames {
            if wanted.contains(&frame.index) && frame.sha256.is_some() {
                candidates.entry(frame.index).or_insert(frame);
            }
        }
    }
    let checked: Vec<Option<FrameRecord>> = candidates
        .into_values()
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|frame| {
            let on_disk = file_sha256(&dir.join(&frame.file)).ok();
            (on_disk.is_some() && on_disk == frame.sha256).then_some(frame)
        })
        .collect();
    found.frames = checked.into_iter().flatten().collect();
    Ok(found)
}
