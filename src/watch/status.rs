//! `status.json`: the watch's current state, for editor plugins, CI steps and the preview.
//! It is rewritten atomically on every change of state, so a reader always sees a whole
//! file.

use std::path::{Component, Path, PathBuf};
use std::time::SystemTime;

use crate::atomic::write_atomic;
use crate::error::{read_line, Error};
use crate::Result;

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum State {
    /// A reload is being worked on.
    Rendering,
    /// The frames on disk are those of the current files.
    Ok,
    /// The current files have an error; the frames on disk are the last good ones.
    Error,
    /// The watch has ended (Ctrl-C, SIGTERM, SIGHUP, or an error it cannot go on after);
    /// the frames on disk are those of the last good reload.
    Stopped,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::Rendering => "rendering",
            State::Ok => "ok",
            State::Error => "error",
            State::Stopped => "stopped",
        }
    }
}

/// Which step of a reload failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    Script,
    Shader,
    Asset,
    Render,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Script => "script",
            Stage::Shader => "shader",
            Stage::Asset => "asset",
            Stage::Render => "render",
        }
    }
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct StatusError {
    pub stage: Stage,
    /// The file the error is in, when it is in one.
    pub file: Option<String>,
    /// 1-based; 0 when unknown.
    pub line: usize,
    pub column: usize,
    /// The message alone (its first line).
    pub message: String,
    /// The offending line of the file.
    pub source_line: Option<String>,
    /// The whole error as printed on stderr.
    pub text: String,
}

impl StatusError {
    /// The error as status.json shows it, its file relative to `folder` ([`shown_path`]).
    pub fn new(stage: Stage, error: &Error, folder: &Path) -> Self {
        let text = error.to_string();
        match error {
            Error::Located(e) => Self {
                stage,
                file: Some(shown_path(&e.loc.file, folder)),
                line: e.loc.line,
                column: e.loc.column,
                message: e.message.lines().next().unwrap_or_default().to_string(),
                source_line: e.source_line.clone().or_else(|| read_line(&e.loc.file, e.loc.line)),
                text,
            },
            _ => Self {
                stage,
                file: None,
                line: 0,
                column: 0,
                message: text.lines().next().unwrap_or_default().to_string(),
                source_line: None,
                text,
            },
        }
    }
}

/// The last reload that ended with every frame on disk.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LastGood {
    /// When it finished (RFC 3339, UTC).
    pub time: String,
    pub reload: u64,
    /// What it redid, as in the reload line.
    pub redone: Vec<String>,
    /// Wall time of the reload, from the change being seen to the last frame on disk.
    pub total_ms: f64,
    /// From the change being seen to the first new frame on disk (none when no frame
    /// changed).
    pub first_frame_ms: Option<f64>,
    pub frames: usize,
    pub rendered: usize,
    pub written: usize,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Status {
    pub state: State,
    /// The folder the watch was started in (absolute): every path here is relative to it.
    folder: PathBuf,
    pub script: String,
    /// When this file was written (RFC 3339, UTC).
    pub updated: String,
    /// The number of the reload this state belongs to (0: the first render).
    pub reload: u64,
    pub error: Option<StatusError>,
    pub last_good: Option<LastGood>,
    /// The files being watched.
    pub watching: Vec<String>,
    pub pid: u32,
}

impl Status {
    /// The status of a watch of `script` started in folder `base`.
    pub fn new(script: &Path, base: &Path) -> Self {
        Self {
            state: State::Rendering,
            folder: base.to_path_buf(),
            script: shown_path(script, base),
            updated: now(),
            reload: 0,
            error: None,
            last_good: None,
            watching: Vec::new(),
            pid: std::process::id(),
        }
    }

    /// The folder paths are shown relative to.
    pub fn base(&self) -> &Path {
        &self.folder
    }

    /// Sets the watched files, shown relative to the folder.
    pub fn set_watching(&mut self, files: &[PathBuf]) {
        let mut shown: Vec<String> = files.iter().map(|f| shown_path(f, &self.folder)).collect();
        shown.sort();
        self.watching = shown;
    }

    pub fn write(&mut self, dir: &Path) -> Result<()> {
        self.updated = now();
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::User(format!("writing status.json failed: {e}")))?;
        write_atomic(&dir.join("status.json"), format!("{text}\n").as_bytes())
    }
}

/// `path` relative to `folder` (with `..` where it lies outside), `/` between its parts;
/// `path` itself when it cannot be (another drive). Both are made absolute and `.` and `..`
/// taken out first, as written: symbolic links are not followed.
pub fn shown_path(path: &Path, folder: &Path) -> String {
    let clean = |p: &Path| -> PathBuf {
        let absolute = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        let mut out = PathBuf::new();
        for part in absolute.components() {
            match part {
                Component::CurDir => {}
                Component::ParentDir => {
                    out.pop();
                }
                other => out.push(other),
            }
        }
        out
    };
    let relative = pathdiff::diff_paths(clean(path), clean(folder));
    let shown = relative.unwrap_or_else(|| path.to_path_buf());
    let parts: Vec<String> =
        shown.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    parts.join("/")
}

/// Rewrites `dir`'s status.json with `"state": "stopped"`, the rest as it was; nothing when
/// there is none or it cannot be read. For a process that ends at once (a second Ctrl-C),
/// without the watch's own state: best effort, the process is going anyway.
pub fn mark_stopped(dir: &Path) {
    let path = dir.join("status.json");
    let Ok(text) = std::fs::read_to_string(&path) else { return };
    let Ok(mut value) = serde_json::from_str::<serde_json::Value>(&text) else { return };
    value["state"] = State::Stopped.name().into();
    value["updated"] = now().into();
    if let Ok(text) = serde_json::to_string_pretty(&value) {
        let _ = write_atomic(&path, format!("{text}\n").as_bytes());
    }
}

pub fn now() -> String {
    humantime::format_rfc3339_millis(SystemTime::now()).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::{LocatedError, SourceLoc};

    #[test]
    fn a_located_error_gives_file_line_column_message_and_source_line() {
        let dir = tempfile::tempdir().unwrap();
        let shader = dir.path().join("bad.wgsl");
        std::fs::write(&shader, "fn f() -> f32 {\n    return 1.0 +;\n}\n").unwrap();
        let error = Error::Located(LocatedError {
            loc: SourceLoc::new(shader.as_path(), 2, 17),
            message: "expected expression, found ';'\nerror: ...report...".into(),
            source_line: None,
        });
        let e = StatusError::new(Stage::Shader, &error, dir.path());
        assert_eq!(e.file.as_deref(), Some("bad.wgsl"));
        assert_eq!((e.line, e.column), (2, 17));
        assert_eq!(e.message, "expected expression, found ';'");
        assert_eq!(e.source_line.as_deref(), Some("    return 1.0 +;"));
        assert!(e.text.contains("report"));
    }

    #[test]
    fn the_status_file_is_json_with_the_state_in_lowercase() {
        let dir = tempfile::tempdir().unwrap();
        let mut status = Status::new(Path::new("s.rhai"), dir.path());
        status.state = State::Error;
        let error = Error::User("boom".into());
        status.error = Some(StatusError::new(Stage::Script, &error, dir.path()));
        status.write(dir.path()).unwrap();
        let text = std::fs::read_to_string(dir.path().join("status.json")).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["state"], "error");
        assert_eq!(value["error"]["stage"], "script");
        assert_eq!(value["error"]["message"], "boom");
        assert!(value["updated"].as_str().unwrap().ends_with('Z'));
    }

    #[test]
    fn paths_are_shown_relative_to_the_folder_the_watch_started_in() {
        let base = Path::new("/work/project");
        assert_eq!(shown_path(Path::new("/work/project/scripts/a.rhai"), base), "scripts/a.rhai");
        assert_eq!(shown_path(Path::new("/work/assets/pine.obj"), base), "../assets/pine.obj");
        assert_eq!(shown_path(Path::new("/work/project/scripts/../x.obj"), base), "x.obj");
        assert_eq!(shown_path(Path::new("/work/project/./b.wgsl"), base), "b.wgsl");
        let here = std::env::current_dir().unwrap();
        assert_eq!(shown_path(Path::new("scripts/a.rhai"), &here), "scripts/a.rhai");
    }
}
