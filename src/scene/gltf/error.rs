//! Why a glTF file cannot be loaded, and the check every file it names must pass.

use std::path::{Path, PathBuf};

/// Checks a file a glTF refers to (a `.bin`, an image) and gives its canonical path: the
/// caller's rules (it must exist, inside the project folder).
pub type Resolve = dyn Fn(&Path) -> Result<PathBuf, String>;

/// Why a glTF file cannot be loaded: where in the file (`accessors[3]`, empty for the
/// whole file) and what is wrong there.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfError {
    pub place: String,
    pub message: String,
}

impl GltfError {
    pub(super) fn file(message: impl Into<String>) -> Self {
        Self { place: String::new(), message: message.into() }
    }

    pub(super) fn at(place: impl Into<String>, message: impl Into<String>) -> Self {
        Self { place: place.into(), message: message.into() }
    }

    /// The same error, said of `place` when it has no place of its own.
    pub(super) fn within(self, place: &str) -> Self {
        match self.place.is_empty() {
            true => Self { place: place.into(), ..self },
            false => self,
        }
    }
}

/// Where in a file, written out only when an error says it (a file of a hundred thousand
/// primitives that loads formats none).
#[derive(Clone, Copy, Debug)]
pub(super) enum Place<'a> {
    Accessor(usize),
    Primitive { mesh: usize, primitive: usize },
    Text(&'a str),
}

impl std::fmt::Display for Place<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Place::Accessor(a) => write!(f, "accessors[{a}]"),
            Place::Primitive { mesh, primitive } => {
                write!(f, "meshes[{mesh}].primitives[{primitive}]")
            }
            Place::Text(text) => f.write_str(text),
        }
    }
}

impl From<Place<'_>> for String {
    fn from(place: Place<'_>) -> String {
        place.to_string()
    }
}

impl std::fmt::Display for GltfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.place.as_str() {
            "" => write!(f, "{}", self.message),
            place => write!(f, "{place}: {}", self.message),
        }
    }
}
