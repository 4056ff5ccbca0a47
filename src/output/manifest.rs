//! The manifest a render writes beside its frames: what was rendered, from what, how, and
//! each frame file's SHA-256. It is rewritten (atomically) as each frame lands, so a job
//! killed part-way leaves a manifest true for the frames on disk; `render --skip-existing`
//! and `footlight verify` read it back (docs/ci.md, "Render farms").

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::format::{Compression, Format};
use crate::adapter::AdapterRecord;
use crate::atomic::write_atomic;
use crate::frames::Shard;
use crate::hash::{file_sha256, sha256_hex};
use crate::image::Encoding;
use crate::{Error, Result};

/// One frame in the manifest.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameRecord {
    pub index: u32,
    /// Seconds.
    pub time: f64,
    pub file: String,
    /// Wall time from the start of its render to its file on disk, in ms; 0 for a copy (a
    /// frame kept from an earlier run, `--skip-existing`, keeps that run's figure).
    /// Frames overlap (the next one renders while this one is encoded), so these add up to
    /// more than the total.
    pub render_ms: f64,
    /// The frame it is a byte-for-byte copy of, when the scene did not change between them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub copy_of: Option<u32>,
    /// The SHA-256 of the file's bytes, in hex (none when no file is written: a video
    /// alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SettingsRecord {
    pub width: u32,
    pub height: u32,
    pub fps: f64,
    pub frame_count: u32,
    pub background: [f64; 3],
    pub ambient: [f64; 3],
    pub encoding: Encoding,
    pub samples: u32,
    pub format: Format,
    /// The PNG compression level: the same pixels, other bytes.
    #[serde(default)]
    pub compression: Compression,
}

/// A file a render read, by its path as given and the SHA-256 of its bytes.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct FileHash {
    pub path: String,
    pub sha256: String,
}

/// Every file a render's pixels came from: the script, the shader when one was given
/// (`--shader`; none is footlight's built-in one, which its version names), and the assets
/// the script read (meshes, material libraries, textures, glTF files, material shaders).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Inputs {
    pub script: FileHash,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shader: Option<FileHash>,
    pub assets: Vec<FileHash>,
}

/// The whole job a render was part of: every frame of it, before any `--shard` took its
/// share, in the farms' list syntax (`0-47`, `1-99:2`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct JobRecord {
    pub frames: String,
    pub count: usize,
}

/// `manifest.json`: what was rendered, from what, how, and how long it took.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Manifest {
    pub footlight_version: String,
    pub script: String,
    pub adapter: AdapterRecord,
    pub settings: SettingsRecord,
    /// The inputs' hashes (absent in manifests of earlier footlight versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Inputs>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub job: Option<JobRecord>,
    /// The frames on disk, by index.
    pub frames: Vec<FrameRecord>,
    pub total_ms: f64,
    /// The shard that rendered these frames, if the render was one (`--shard I/N`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// The frames of a render given a farm's frame list (`--frames 1-30`, one chunk of a
    /// job a render farm split), in that syntax; its manifest is then named after them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part: Option<String>,
}

impl SettingsRecord {
    /// The settings a render used: the scene's (after command-line overrides), its frame
    /// count, and the file format and compression.
    pub fn new(
        s: &crate::scene::Settings,
        frame_count: u32,
        (format, compression): (Format, Compression),
    ) -> Self {
        SettingsRecord {
            width: s.width,
            height: s.height,
            fps: s.fps,
            frame_count,
            background: s.background.to_array(),
            ambient: s.ambient.to_array(),
            encoding: s.encoding,
            samples: s.samples,
            format,
            compression,
        }
    }
}

impl Inputs {
    /// The inputs of a render of `script` with `shader`, which read `assets`.
    pub fn of(script: &Path, shader: Option<&Path>, assets: &[PathBuf]) -> Result<Self> {
        let hash = |path: &Path| -> Result<FileHash> {
            Ok(FileHash {
                path: path.display().to_string(),
                sha256: file_sha256(path).map_err(|e| Error::io(path, e))?,
            })
        };
        Ok(Inputs {
            script: hash(script)?,
            shader: shader.map(hash).transpose()?,
            assets: assets.iter().map(|a| hash(a)).collect::<Result<_>>()?,
        })
    }

    /// What differs between two renders' inputs, by content (paths may differ between the
    /// machines of a farm); none when they are the same.
    fn differ(&self, other: &Inputs) -> Option<String> {
        if self.script.sha256 != other.script.sha256 {
            let (a, b) = (&self.script.path, &other.script.path);
            return Some(match a == b {
                true => format!("the script {a} was another when they were rendered"),
                false => format!("the scripts' bytes differ ({a} against {b})"),
            });
        }
        let shader = |s: &Inputs| s.shader.as_ref().map(|h| h.sha256.clone());
        if shader(self) != shader(other) {
            return Some("the shader differs (--shader)".into());
        }
        let assets = |s: &Inputs| s.assets.iter().map(|a| a.sha256.clone()).collect::<Vec<_>>();
        if assets(self) != assets(other) {
            let changed = self
                .assets
                .iter()
                .find(|a| !other.assets.iter().any(|b| b.sha256 == a.sha256))
                .map_or_else(|| "their number or order".into(), |a| a.path.clone());
            return Some(format!("the assets differ ({changed})"));
        }
        None
    }
}

impl Manifest {
    /// The manifest of `frames`, rendered from `script` on `adapter` with `settings`.
    pub fn new(
        script: &Path,
        adapter: AdapterRecord,
        settings: SettingsRecord,
        frames: Vec<FrameRecord>,
        total_ms: f64,
    ) -> Self {
        Manifest {
            footlight_version: env!("CARGO_PKG_VERSION").into(),
            script: script.display().to_string(),
            adapter,
            settings,
            inputs: None,
            job: None,
            frames,
            total_ms,
            shard: None,
            part: None,
        }
    }

    /// The manifest's file: `manifest.json`; for a shard `manifest.shard-I-of-N.json`;
    /// for a farm's chunk of frames `manifest.frames-1-30.json` (its list, `,` as `+` and
    /// `:` as `_`; a long one as its first frame and a hash of the list). Renders
    /// of parts of one job writing into one folder thus never share a manifest: none can
    /// lose another's records, and nothing needs a lock.
    pub fn file_name(&self) -> String {
        match (self.shard, &self.part) {
            (Some(s), _) => Self::shard_file_name(s),
            (None, Some(part)) => {
                let name = part.replace(',', "+").replace(':', "_");
                if name.len() <= 96 {
                    format!("manifest.frames-{name}.json")
                } else {
                    let first = part.split(|c: char| !c.is_ascii_digit()).next().unwrap_or("");
                    let hash = &sha256_hex(part.as_bytes())[..12];
                    format!("manifest.frames-{first}-and-more-{hash}.json")
                }
            }
            (None, None) => "manifest.json".into(),
        }
    }

    /// The manifest file of shard `shard`.
    pub fn shard_file_name(shard: Shard) -> String {
        format!("manifest.shard-{}-of-{}.json", shard.index, shard.count)
    }

    /// Writes the manifest into `dir`, under [`Manifest::file_name`].
    pub fn write(&self, dir: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::Internal(format!("serializing the manifest: {e}")))?;
        let path = dir.join(self.file_name());
        write_atomic(&path, format!("{text}\n").as_bytes())
    }

    /// Every manifest in `dir` ([`Manifest::file_name`]), by file name, in name order. A manifest that cannot be read is an error naming it.
    pub fn read_all(dir: &Path) -> Result<Vec<(String, Manifest)>> {
        let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
        let mut names: Vec<String> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| {
                let part = n.starts_with("manifest.shard-") || n.starts_with("manifest.frames-");
                n == "manifest.json" || (part && n.ends_with(".json"))
            })
            .collect();
        names.sort();
        names
            .into_iter()
            .map(|name| {
                let path = dir.join(&name);
                let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
                let manifest = serde_json::from_str(&text).map_err(|e| {
                    Error::User(format!(
                        "{}: not a footlight manifest ({e}); move it away, or render the \
                         frames again",
                        path.display()
                    ))
                })?;
                Ok((name, manifest))
            })
            .collect()
    }

    /// What makes these frames' bytes other than `other`'s, if anything: footlight's
    /// version, the inputs' contents, the settings. The adapter is not among them (its
    /// frames may differ by a code, but are the same job's). None when the frames of one
    /// may stand for the other's; a manifest without inputs (an older footlight's) never
    /// matches.
    pub fn frames_differ(&self, other: &Manifest) -> Option<String> {
        if self.footlight_version != other.footlight_version {
            return Some(format!(
                "footlight {} against {}",
                self.footlight_version, other.footlight_version
            ));
        }
        if self.settings != other.settings {
            return Some(format!(
                "the settings differ ({})",
                settings_difference(&self.settings, &other.settings)
            ));
        }
        match (&self.inputs, &other.inputs) {
            (Some(a), Some(b)) => a.differ(b),
            _ => Some("a manifest without input hashes (an older footlight's)".into()),
        }
    }
}

/// The first field two settings records differ in, as `name: a against b`.
fn settings_difference(a: &SettingsRecord, b: &SettingsRecord) -> String {
    let (a, b) =
        (serde_json::to_value(a).unwrap_or_default(), serde_json::to_value(b).unwrap_or_default());
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else { return String::new() };
    a.iter().find(|(k, v)| b.get(*k) != Some(v)).map_or_else(String::new, |(k, v)| {
        format!("{k}: {v} against {}", b.get(k).map_or("none".into(), |w| w.to_string()))
    })
}

/// The manifest of a render in progress: rewritten as frames land (at most every
/// [`REWRITE_EVERY`], so a long job does not spend its time rewriting a growing file), and
/// once more at the end or when a signal stops it. What it lists is on disk with those
/// bytes whenever the job stops; a job killed outright leaves the frames of its last
/// moments unlisted, and `--skip-existing` renders those again. The first error writing it
/// is kept for [`LiveManifest::finish`]; the frames go on.
pub struct LiveManifest {
    /// Where it is written; none when the job writes no files (a video alone).
    dir: Option<PathBuf>,
    state: Mutex<LiveState>,
}

/// How often at most a render's manifest is rewritten while frames land.
pub const REWRITE_EVERY: std::time::Duration = std::time::Duration::from_millis(250);

struct LiveState {
    manifest: Manifest,
    error: Option<Error>,
    /// When the manifest was last written (none: not yet).
    written: Option<std::time::Instant>,
}

impl LiveManifest {
    /// The manifest `base`, holding `kept` (frames from an earlier run found on disk as
    /// recorded) until this run's frames join them, written into `dir` if any.
    pub fn new(dir: Option<&Path>, mut base: Manifest, kept: Vec<FrameRecord>) -> Self {
        base.frames = kept;
        base.frames.sort_by_key(|f| f.index);
        let state = LiveState { manifest: base, error: None, written: None };
        Self { dir: dir.map(Path::to_path_buf), state: Mutex::new(state) }
    }

    /// Adds a frame now on disk (replacing an older record of it), and writes the manifest
    /// unless it was written less than [`REWRITE_EVERY`] ago.
    pub fn add(&self, record: &FrameRecord) {
        let Ok(mut state) = self.state.lock() else { return };
        let frames = &mut state.manifest.frames;
        match frames.binary_search_by_key(&record.index, |f| f.index) {
            Ok(k) => frames[k] = record.clone(),
            Err(k) => frames.insert(k, record.clone()),
        }
        let due = state.written.is_none_or(|t| t.elapsed() >= REWRITE_EVERY);
        if let (None, Some(dir), true) = (&state.error, &self.dir, due) {
            state.error = state.manifest.write(dir).err();
            state.written = Some(std::time::Instant::now());
        }
    }

    /// The manifest as it stands, with the job's total time, written once more.
    pub fn finish(self, total_ms: f64) -> Result<Manifest> {
        let LiveState { mut manifest, error, .. } =
            self.state.into_inner().map_err(|_| Error::Internal("the manifest's lock".into()))?;
        if let Some(error) = error {
            return Err(error);
        }
        manifest.total_ms = total_ms;
        if let Some(dir) = &self.dir {
            manifest.write(dir)?;
        }
        Ok(manifest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_part_of_a_job_has_a_manifest_of_its_own() {
        let settings = SettingsRecord::new(
            &crate::scene::Settings::default(),
            1,
            (Format::Png, Compression::Fast),
        );
        let mut m =
            Manifest::new(Path::new("s.rhai"), AdapterRecord::default(), settings, vec![], 0.0);
        assert_eq!(m.file_name(), "manifest.json");
        m.part = Some("1-3,5,7-20:2".into());
        assert_eq!(m.file_name(), "manifest.frames-1-3+5+7-20_2.json");
        m.part = Some((0..200).map(|i| (i * 2).to_string()).collect::<Vec<_>>().join(","));
        let long = m.file_name();
        assert!(long.starts_with("manifest.frames-0-and-more-") && long.len() < 64, "{long}");
        m.shard = Some(Shard { index: 2, count: 4 });
        assert_eq!(m.file_name(), "manifest.shard-2-of-4.json");
    }
}
