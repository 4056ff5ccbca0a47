//! `status.json`: the watch's current state, for editor plugins, CI steps and the preview.
//! It is rewritten atomically on every change of state, so a reader always sees a whole
//! file.

use std::path::Path;
use std::time::SystemTime;

use crate::error::{read_line, Error};
use crate::output::write_atomic;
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
    pub fn new(stage: Stage, error: &Error) -> Self {
        let text = error.to_string();
        match error {
            Error::Located(e) => Self {
                stage,
                file: Some(e.loc.file.display().to_string()),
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
    pub fn new(script: &Path) -> Self {
        Self {
            state: State::Rendering,
            script: script.display().to_string(),
            updated: now(),
            reload: 0,
            error: None,
            last_good: None,
            watching: Vec::new(),
            pid: std::process::id(),
        }
    }

    pub fn write(&mut self, dir: &Path) -> Result<()> {
        self.updated = now();
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::User(format!("writing status.json failed: {e}")))?;
        write_atomic(&dir.join("status.json"), format!("{text}\n").as_bytes())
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
        let e = StatusError::new(Stage::Shader, &error);
        assert_eq!(e.file.as_deref(), Some(shader.display().to_string().as_str()));
        assert_eq!((e.line, e.column), (2, 17));
        assert_eq!(e.message, "expected expression, found ';'");
        assert_eq!(e.source_line.as_deref(), Some("    return 1.0 +;"));
        assert!(e.text.contains("report"));
    }

    #[test]
    fn the_status_file_is_json_with_the_state_in_lowercase() {
        let dir = tempfile::tempdir().unwrap();
        let mut status = Status::new(Path::new("s.rhai"));
        status.state = State::Error;
        status.error = Some(StatusError::new(Stage::Script, &Error::User("boom".into())));
        status.write(dir.path()).unwrap();
        let text = std::fs::read_to_string(dir.path().join("status.json")).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["state"], "error");
        assert_eq!(value["error"]["stage"], "script");
        assert_eq!(value["error"]["message"], "boom");
        assert!(value["updated"].as_str().unwrap().ends_with('Z'));
    }
}
