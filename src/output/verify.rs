//! `footlight verify DIR`: whether a folder gathered from a render farm holds every frame of
//! its job, each with the bytes its manifest records, all made from the same inputs and
//! settings (docs/ci.md, "Render farms").

use std::collections::BTreeMap;
use std::path::Path;

use rayon::prelude::*;

use super::manifest::{file_sha256, FrameRecord, Manifest};
use crate::frames::list_text;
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

/// Checks the folder `dir`: every manifest from the same job (footlight version, inputs,
/// settings, the job's frames and shard count), one manifest per shard, every frame of the
/// job recorded, each frame file present with its recorded SHA-256.
pub fn verify(dir: &Path) -> Result<Verdict> {
    if !dir.is_dir() {
        return Err(Error::User(format!("{}: no such folder", dir.display())));
    }
    let manifests = Manifest::read_all(dir)?;
    let Some((first_name, first)) = manifests.first() else {
        return Err(Error::User(format!(
            "{}: no manifest (manifest.json, or manifest.shard-I-of-N.json for a shard): not \
             a footlight render's folder, or no shard of the job has finished a frame yet",
            dir.display()
        )));
    };
    let (Some(job), Some(_)) = (&first.job, &first.inputs) else {
        return Err(Error::User(format!(
            "{}: written by footlight {}, which recorded no hashes of its frames and inputs; \
             render the frames again to verify them",
            dir.join(first_name).display(),
            first.footlight_version
        )));
    };
    let mut problems = Vec::new();
    let count = first.shard.map_or(1, |s| s.count);
    for (name, manifest) in &manifests[1..] {
        let why = manifest.frames_differ(first).or_else(|| {
            (manifest.job.as_ref() != Some(job)).then(|| "another job's frames".to_string())
        });
        let why = why.or_else(|| {
            (manifest.shard.map_or(1, |s| s.count) != count).then(|| {
                format!("a job split {} way(s), not {count}", manifest.shard.map_or(1, |s| s.count))
            })
        });
        if let Some(why) = why {
            problems.push(format!("{name}: not from the same job as {first_name}: {why}"));
        }
    }
    problems.extend(missing_shards(&manifests, count));
    let (recorded, conflicts) = recorded(&manifests);
    problems.extend(conflicts);
    problems.extend(missing_frames(job, &recorded)?);
    problems.extend(wrong_files(dir, &recorded));
    let adapters: std::collections::BTreeSet<String> =
        manifests.iter().map(|(_, m)| m.adapter.name.clone()).collect();
    let notes = match adapters.len() {
        1 => Vec::new(),
        n => vec![format!(
            "the frames come from {n} adapters ({}): a frame of one may differ from another's \
             by a code value",
            adapters.into_iter().collect::<Vec<_>>().join(", ")
        )],
    };
    let summary = format!(
        "{}: {} of the job's {} frame(s) ({}) of {}, {} manifest(s)",
        dir.display(),
        recorded.len(),
        job.count,
        job.frames,
        first.script,
        manifests.len()
    );
    Ok(Verdict { problems, summary, notes })
}

/// A job split N ways has a manifest for each shard: those absent, named.
fn missing_shards(manifests: &[(String, Manifest)], count: u32) -> Vec<String> {
    if count <= 1 {
        return Vec::new();
    }
    (0..count)
        .map(|index| Manifest::file_name(Some(crate::frames::Shard { index, count })))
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
fn missing_frames(
    job: &crate::output::manifest::JobRecord,
    recorded: &Recorded,
) -> Result<Vec<String>> {
    let frames = match crate::numbers::frames(&job.frames) {
        Ok(crate::frames::FrameSet::List(list)) => list,
        _ => {
            return Err(Error::User(format!(
                "the manifest's job frames `{}` are not a frame list; render the frames again",
                job.frames
            )))
        }
    };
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
    let job: std::collections::HashSet<u32> = frames.into_iter().collect();
    let extra: Vec<u32> = recorded.keys().copied().filter(|f| !job.contains(f)).collect();
    if !extra.is_empty() {
        problems.push(format!("frames recorded that are not the job's: {}", list_text(&extra)));
    }
    Ok(problems)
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
