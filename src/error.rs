//! The library's error type. Every error a user can cause names what to change; errors that
//! come from a script carry the file, line and column, and print the offending source line
//! with a caret under the column.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A place in a source file: 1-based line and column. `line == 0` means "the whole file"
/// (for errors that belong to a file but to no line in it).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SourceLoc {
    pub file: Arc<Path>,
    pub line: usize,
    pub column: usize,
}

impl SourceLoc {
    pub fn new(file: impl Into<Arc<Path>>, line: usize, column: usize) -> Self {
        Self { file: file.into(), line, column }
    }

    pub fn file_only(file: impl Into<Arc<Path>>) -> Self {
        Self::new(file, 0, 0)
    }
}

impl fmt::Display for SourceLoc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (0, _) => write!(f, "{}", self.file.display()),
            (line, 0) => write!(f, "{}:{line}", self.file.display()),
            (line, column) => write!(f, "{}:{line}:{column}", self.file.display()),
        }
    }
}

/// An error located in a source file (a script, a shader, a mesh), printed as
/// `file:line:col: message`, then the source line and a caret when the line is known.
#[derive(Clone, Debug, PartialEq)]
pub struct LocatedError {
    pub loc: SourceLoc,
    pub message: String,
    /// The text of line `loc.line`, when it could be read.
    pub source_line: Option<String>,
}

impl LocatedError {
    pub fn new(loc: SourceLoc, message: impl Into<String>) -> Self {
        let source_line = read_line(&loc.file, loc.line);
        Self { loc, message: message.into(), source_line }
    }

    /// Like [`LocatedError::new`], with the source text already in hand.
    pub fn with_source(loc: SourceLoc, message: impl Into<String>, source: &str) -> Self {
        let source_line = (loc.line > 0).then(|| source.lines().nth(loc.line - 1)).flatten();
        Self { loc, message: message.into(), source_line: source_line.map(str::to_owned) }
    }
}

/// Line `line` (1-based) of `file`, if it can be read.
pub fn read_line(file: &Path, line: usize) -> Option<String> {
    if line == 0 {
        return None;
    }
    let text = std::fs::read_to_string(file).ok()?;
    text.lines().nth(line - 1).map(str::to_owned)
}

impl fmt::Display for LocatedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)?;
        if let Some(text) = &self.source_line {
            let gutter = self.loc.line.to_string();
            write!(f, "\n {gutter} | {text}")?;
            if self.loc.column > 0 {
                // Tabs keep their width so the caret lines up under the column.
                let pad: String = text
                    .chars()
                    .take(self.loc.column - 1)
                    .map(|c| if c == '\t' { '\t' } else { ' ' })
                    .collect();
                write!(f, "\n {} | {pad}^", " ".repeat(gutter.len()))?;
            }
        }
        Ok(())
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A script, shader or asset error with its position.
    #[error("{0}")]
    Located(LocatedError),
    /// The GPU could not be used or reported a failure.
    #[error("{0}")]
    Gpu(String),
    /// No adapter was found for the backend asked for (the message lists what was found).
    #[error("{0}")]
    NoAdapter(String),
    /// A file could not be read or written.
    // Not a `#[source]`: the message already says it, and the `{:#}` that prints an error
    // chain would say it twice ("No such file or directory (os error 2): No such ...").
    #[error("{path}: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    /// `footlight check` could not check some scenes (they do not load or render): the
    /// setup is broken, which is not a regression ([`EXIT_UNCHECKED`]).
    #[error("{0}")]
    Unchecked(String),
    /// Anything else the user can fix, with the message saying how.
    #[error("{0}")]
    User(String),
    /// The machine failed the job, not the job itself (a helper process killed by a
    /// signal): another machine, or a later try, may succeed ([`EXIT_MACHINE`]).
    #[error("{0}")]
    Machine(String),
    /// Stopped by a signal (Ctrl-C, SIGTERM, SIGHUP) before the job was done; what was
    /// written is kept and true ([`EXIT_STOPPED`]).
    #[error("{0}")]
    Stopped(String),
    /// A bug in footlight: a state the code should never reach. Its message says so, and
    /// how to report it.
    #[error(
        "internal error (a bug in footlight {version}; please report it with the command line \
         and the script): {0}",
        version = env!("CARGO_PKG_VERSION")
    )]
    Internal(String),
}

/// What a panic carried (its message), for the internal-error reports of the panic hook,
/// the script runner and watch.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// The exit status of a failure of the machine rather than of the job (no adapter, the GPU
/// failing, a full or read-only disk, a network file system gone): a scheduler may run the
/// same job again elsewhere. A job's own failure exits 1.
pub const EXIT_MACHINE: u8 = 3;

/// The exit status of a `footlight check` that could not check every scene (a scene does
/// not load or render): a broken setup, apart from a regression (1).
pub const EXIT_UNCHECKED: u8 = 4;

/// The exit status of a job stopped by a signal (the shell's 128 + SIGINT): its frames on
/// disk and its manifest are kept, so `render --skip-existing` goes on from there.
pub const EXIT_STOPPED: u8 = 130;

impl Error {
    /// The exit status for this error: [`EXIT_MACHINE`], [`EXIT_UNCHECKED`] or 1.
    pub fn exit_status(&self) -> u8 {
        match self {
            _ if self.is_the_machines() => EXIT_MACHINE,
            Error::Unchecked(_) => EXIT_UNCHECKED,
            Error::Stopped(_) => EXIT_STOPPED,
            _ => 1,
        }
    }

    /// Whether the failure is the machine's, not the job's ([`EXIT_MACHINE`]).
    pub fn is_the_machines(&self) -> bool {
        use std::io::ErrorKind as K;
        match self {
            Error::NoAdapter(_) | Error::Gpu(_) | Error::Machine(_) => true,
            Error::Io { error, .. } => matches!(
                error.kind(),
                K::StorageFull
                    | K::QuotaExceeded
                    | K::ReadOnlyFilesystem
                    | K::StaleNetworkFileHandle
                    | K::TimedOut
                    | K::ResourceBusy
                    | K::NetworkDown
                    | K::NetworkUnreachable
                    | K::HostUnreachable
            ),
            _ => false,
        }
    }

    pub fn located(loc: SourceLoc, message: impl Into<String>) -> Self {
        Error::Located(LocatedError::new(loc, message))
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), error: source }
    }

    /// The position of the error in a source file, if it has one.
    pub fn location(&self) -> Option<&SourceLoc> {
        match self {
            Error::Located(e) => Some(&e.loc),
            _ => None,
        }
    }
}

impl From<LocatedError> for Error {
    fn from(e: LocatedError) -> Self {
        Error::Located(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_machines_failures_are_told_apart_from_the_jobs() {
        use std::io::{Error as IoError, ErrorKind};
        let io = |kind| Error::io("out/frame_0000.png", IoError::from(kind));
        assert!(io(ErrorKind::StorageFull).is_the_machines());
        assert!(io(ErrorKind::ReadOnlyFilesystem).is_the_machines());
        assert!(Error::NoAdapter("none".into()).is_the_machines());
        assert!(!io(ErrorKind::NotFound).is_the_machines(), "a wrong path is the job's");
        assert!(!io(ErrorKind::PermissionDenied).is_the_machines());
        assert!(!Error::User("bad script".into()).is_the_machines());
        assert!(!Error::Internal("a bug".into()).is_the_machines());
    }

    #[test]
    fn located_error_prints_position_source_line_and_caret() {
        let err = LocatedError::with_source(
            SourceLoc::new(Path::new("s.rhai"), 2, 5),
            "spot_light: inner (30) is larger than outer (25)",
            "let a = 1;\nlet spot = spot_light(#{});\n",
        );
        let text = err.to_string();
        assert_eq!(
            text,
            "s.rhai:2:5: spot_light: inner (30) is larger than outer (25)\n \
             2 | let spot = spot_light(#{});\n   |     ^"
        );
    }

    #[test]
    fn whole_file_location_prints_only_the_path() {
        let loc = SourceLoc::file_only(Path::new("m.obj"));
        assert_eq!(loc.to_string(), "m.obj");
    }
}
