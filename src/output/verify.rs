//! `footlight verify DIR`: whether a folder gathered from a render farm holds every frame of
//! its job, each with the bytes its manifest records, all made from the same inputs and
//! settings (docs/ci.md, "Render farms").

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;

use super::manifest::{FrameRecord, Manifest};
use crate::frames::list_text;
use crate::hash::file_sha256;
use crate::{Error, Result};

/// What a folder holds, as `footlight verify` reports it.
#[derive(Debug)]
pub struct Verdict {
    /// What is missing or wrong, each naming the file or frames; empty when all is well.
    pub problems: Vec<String>,
    /// What was checked, in one line.
    pub summary: String,
    /// Things worth knowing that are not wrong (frames from several adapters).
    pub notes: Vec<String>,
}

/// The frames a folder's manifests record, by index, with the manifest that records each.
type Recorded = BTreeMap<u32, (FrameRecord, String)>;

/// Checks the folder `dir`: every manifest from the same inputs and settings (footlight
/// version, the inputs' contents, the settings), the shards of a split job all there and
/// of one split, every frame of the job recorded (the job's frames: `frames` when given,
/// else those the manifests name, which for a farm's chunks are only the chunks
/// rendered), each frame file present with its recorded SHA-256.
pub fn verify(dir: &Path, frames: Option<&[u32]>) -> Result<Verdict> {
    if !dir.is_dir() {
        return Err(Error::User(format!("{}: no such folder", dir.display())));
    }
    let manifests = Manifest::read_all(dir)?;
    let Some((first_name, first)) = manifests.first() else {
        return Err(Error::User(format!(
            "{}: no manifest (manifest.json, manifest.shard-I-of-N.json, \
             manifest.frames-LIST.json): not a footlight render's folder, or no part of the \
             job has finished a frame yet",
            dir.display()
        )));
    };
    if let Some((name, old)) = manifests.iter().find(|(_, m)| m.job.is_none() || m.inputs.is_none())
    {
        return Err(Error::User(format!(
            "{}: written by footlight {}, which recorded no hashes of its frames and inputs; \
             render the frames again to verify them",
            dir.join(name).display(),
            old.footlight_version
        )));
    }
    let mut problems: Vec<String> = manifests[1..]
        .iter()
        .filter_map(|(name, m)| {
            let why = m.frames_differ(first)?;
            Some(format!("{name}: not from the same inputs as {first_name}: {why}"))
        })
        .collect();
    problems.extend(shard_problems(&manifests));
    let expected = match frames {
        Some(frames) => frames.to_vec(),
        None => job_frames(&manifests)?,
    };
    let (recorded, conflicts) = recorded(&manifests);
    problems.extend(conflicts);
    problems.extend(missing_frames(&expected, &recorded));
    problems.extend(wrong_files(dir, &recorded));
    let summary = format!(
        "{}: {} of the job's {} frame(s) ({}) of {}, {} manifest(s)",
        dir.display(),
        recorded.len(),
        expected.len(),
        list_text(&expected),
        first.script,
        manifests.len()
    );
    Ok(Verdict { problems, summary, notes: adapter_notes(&manifests) })
}

/// The frames the manifests say their job has: every frame of a split job (each shard
/// records them all), and each chunk's own.
fn job_frames(manifests: &[(String, Manifest)]) -> Result<Vec<u32>> {
    let mut all = std::collections::BTreeSet::new();
    for (name, manifest) in manifests {
        let text = manifest.job.as_ref().map_or("", |j| j.frames.as_str());
        match crate::numbers::frames(text) {
            Ok(crate::frames::FrameSet::List(list)) => all.extend(list),
            _ => {
                return Err(Error::User(format!(
                    "{name}: its job's frames `{text}` are not a frame list; render the frames \
                     again"
                )))
            }
        }
    }
    Ok(all.into_iter().collect())
}

/// The shards of a split job: all of one split and one job's frames, each manifest there.
fn shard_problems(manifests: &[(String, Manifest)]) -> Vec<String> {
    let shards: Vec<&(String, Manifest)> =
        manifests.iter().filter(|(_, m)| m.shard.is_some()).collect();
    let Some((first_name, first)) = shards.first() else { return Vec::new() };
    let count = first.shard.map_or(1, |s| s.count);
    let mut problems: Vec<String> = shards[1..]
        .iter()
        .filter_map(|(name, m)| {
            let n = m.shard.map_or(1, |s| s.count);
            let why = if n != count {
                format!("a job split {n} ways, not {count}")
            } else if m.job != first.job {
                "another job's frames".to_string()
            } else {
                return None;
            };
            Some(format!("{name}: not the same job as {first_name}: {why}"))
        })
        .collect();
    problems.extend(missing_shards(manifests, count));
    problems
}

/// Frames from more than one adapter: worth saying, not wrong.
fn adapter_notes(manifests: &[(String, Manifest)]) -> Vec<String> {
    let adapters: std::collections::BTreeSet<String> =
        manifests.iter().map(|(_, m)| m.adapter.name.clone()).collect();
    match adapters.len() {
        1 => Vec::new(),
        n => vec![format!(
            "the frames come from {n} adapters ({}): a frame of one may differ from another's \
             by a code value",
            adapters.into_iter().collect::<Vec<_>>().join(", ")
        )],
    }
}

/// A job split N ways has a manifest for each shard: those absent, named.
fn missing_shards(manifests: &[(String, Manifest)], count: u32) -> Vec<String> {
    if count <= 1 {
        return Vec::new();
    }
    (0..count)
        .map(|index| Manifest::shard_file_name(crate::frames::Shard { index, count }))
        .filter(|name| !manifests.iter().any(|(n, _)| n == name))
        .map(|name| format!("{name} is missing: that shard has not finished a frame here"))
        .collect()
}

/// Every frame the manifests record, and the frames two of them record with other bytes.
fn recorded(manifests: &[(String, Manifest)]) -> (Recorded, Vec<String>) {
    let mut recorded = Recorded::new();
    let mut conflicts = Vec::new();
    for (name, manifest) in manifests {
        for frame in &manifest.frames {
            match recorded.get(&frame.index) {
                Some((other, by)) if other.sha256 != frame.sha256 => conflicts.push(format!(
                    "frame {} is recorded with other bytes by {name} than by {by}",
                    frame.index
                )),
                Some(_) => {}
                None => {
                    recorded.insert(frame.index, (frame.clone(), name.clone()));
                }
            }
        }
    }
    (recorded, conflicts)
}

/// The job's frames no manifest records, and recorded frames that are not the job's.
fn missing_frames(frames: &[u32], recorded: &Recorded) -> Vec<String> {
    let mut problems = Vec::new();
    let missing: Vec<u32> = frames.iter().copied().filter(|f| !recorded.contains_key(f)).collect();
    if !missing.is_empty() {
        problems.push(format!(
            "{} frame(s) of the job are not recorded, so not rendered (or their manifest is \
             elsewhere): {}",
            missing.len(),
            list_text(&missing)
        ));
    }
    let job: std::collections::HashSet<u32> = frames.iter().copied().collect();
    let extra: Vec<u32> = recorded.keys().copied().filter(|f| !job.contains(f)).collect();
    if !extra.is_empty() {
        problems.push(format!("frames recorded that are not the job's: {}", list_text(&extra)));
    }
    problems
}

/// The recorded frames whose file is absent or holds other bytes than recorded.
fn wrong_files(dir: &Path, recorded: &Recorded) -> Vec<String> {
    let frames: Vec<&(FrameRecord, String)> = recorded.values().collect();
    let mut problems: Vec<(u32, String)> = frames
        .into_par_iter()
        .filter_map(|(frame, by)| {
            let path = dir.join(&frame.file);
            let problem = match file_sha256(&path) {
                Err(_) if !path.exists() => format!("{}: missing (recorded by {by})", frame.file),
                Err(e) => format!("{}: cannot be read: {e}", frame.file),
                Ok(sha) if Some(&sha) != frame.sha256.as_ref() => format!(
                    "{}: its bytes are not those {by} records (SHA-256 {} on disk, {} \
                     recorded): truncated, altered, or from another render",
                    frame.file,
                    short(&sha),
                    frame.sha256.as_deref().map_or("none", short)
                ),
                Ok(_) => return None,
            };
            Some((frame.index, problem))
        })
        .collect();
    problems.sort();
    problems.into_iter().map(|(_, p)| p).collect()
}

fn short(sha: &str) -> &str {
    &sha[..sha.len().min(12)]
}
