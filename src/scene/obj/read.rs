//! The OBJ text, read in one pass into what footlight needs of it: the vertex data with
//! each `v` line's number, and each object's triangles with the material each was drawn
//! with. A file that switches material face by face (as exporters write per-face
//! materials) costs what the same faces under one material do: an object's triangles
//! stay one list, whatever `usemtl` lines fall between them.
//!
//! The statements read: `v x y z [w]` and `v x y z r g b`, `vt u v [w]`, `vn x y z`, `f`
//! (its corners `v`, `v/vt`, `v//vn` or `v/vt/vn`, negative ones counted back from the
//! last read; a face of n corners is a fan of n - 2 triangles), `o` and `g` (an object,
//! its faces wherever they stand under its name), `usemtl`, `mtllib`. Points and lines
//! (`l`, faces of fewer than three corners) are not drawn; the rest (`s`, `#`, ...) is
//! passed over.

use std::collections::HashMap;

/// Why an OBJ file could not be loaded: the message, and the 1-based line it is about
/// (0 when it is about the whole file).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjError {
    pub line: usize,
    pub message: String,
}

impl ObjError {
    pub(super) fn file(message: impl Into<String>) -> Self {
        Self { line: 0, message: message.into() }
    }
}

impl std::fmt::Display for ObjError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            0 => write!(f, "{}", self.message),
            line => write!(f, "line {line}: {}", self.message),
        }
    }
}

/// A corner of a face: its position, texture coordinate and normal, as indices into the
/// file's lists (0-based; [`MISSING`] where the corner gives none).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Corner {
    pub v: u32,
    pub vt: u32,
    pub vn: u32,
}

/// A corner's index that the face does not give.
pub const MISSING: u32 = u32::MAX;

/// An object of the file: its name, and its triangles in file order, each with its
/// material (an index into [`Read::materials`], or none before any `usemtl`).
#[derive(Debug, Default)]
pub struct Object {
    pub name: String,
    pub triangles: Vec<([Corner; 3], Option<u32>)>,
    /// Whether it has a face of any kind, drawn or not (lines, points).
    pub has_faces: bool,
}

/// What the file holds.
#[derive(Debug, Default)]
pub struct Read {
    pub positions: Vec<[f32; 3]>,
    /// Each position's 1-based line.
    pub position_lines: Vec<u32>,
    /// The colours of the `v` lines that give one (six values), in order: one a position
    /// where any line gives one (else the file is refused, [`Read::check_colors`]).
    pub colors: Vec<[f32; 3]>,
    /// The first `v` line that gives a colour, and the first that gives none.
    colored: Option<u32>,
    uncolored: Option<u32>,
    pub texcoords: Vec<[f32; 2]>,
    pub normals: Vec<[f32; 3]>,
    /// The objects, in the order their names first appear.
    pub objects: Vec<Object>,
    /// The material names `usemtl` gives, in the order they first appear.
    pub materials: Vec<String>,
    /// The `mtllib` libraries, as written, in order.
    pub libraries: Vec<String>,
}

/// Reads the OBJ text `text`. The error names the line and what is wrong with it.
pub fn read(text: &str) -> Result<Read, ObjError> {
    let mut read = Read::default();
    let mut reader = Reader::default();
    for (number, line) in text.lines().enumerate() {
        let line_number = number + 1;
        reader
            .line(&mut read, line, line_number as u32)
            .map_err(|message| ObjError { line: line_number, message })?;
    }
    read.check_colors()?;
    read.check_corners()?;
    Ok(read)
}

/// The reader's place in the file: the object and material faces go to.
#[derive(Default)]
struct Reader {
    object: Option<usize>,
    material: Option<u32>,
    objects: HashMap<String, usize>,
    materials: HashMap<String, u32>,
}

impl Reader {
    fn line(&mut self, read: &mut Read, line: &str, number: u32) -> Result<(), String> {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => vertex(read, words, number)?,
            Some("vt") => read.texcoords.push(floats(words, "vt", "texture coordinate")?),
            Some("vn") => read.normals.push(floats(words, "vn", "normal")?),
            Some("f") => self.face(read, words)?,
            Some("l") => {
                let object = self.object(read);
                read.objects[object].has_faces = true;
            }
            Some("o" | "g") => {
                // The name is the rest of the line (it may hold spaces).
                let name = rest(line);
                let name = if name.is_empty() { "unnamed_object" } else { name };
                self.object = Some(self.object_named(read, name));
            }
            Some("usemtl") => {
                let name = rest(line);
                if name.is_empty() {
                    return Err("`usemtl` names no material".into());
                }
                let next = read.materials.len() as u32;
                let id = *self.materials.entry(name.to_string()).or_insert(next);
                if id == next {
                    read.materials.push(name.to_string());
                }
                self.material = Some(id);
            }
            Some("mtllib") => read.libraries.push(rest(line).to_string()),
            _ => {}
        }
        Ok(())
    }

    /// The object faces go to: the one named last, or an unnamed one before any name.
    fn object(&mut self, read: &mut Read) -> usize {
        match self.object {
            Some(object) => object,
            None => {
                let object = self.object_named(read, "");
                self.object = Some(object);
                object
            }
        }
    }

    fn object_named(&mut self, read: &mut Read, name: &str) -> usize {
        *self.objects.entry(name.to_string()).or_insert_with(|| {
            read.objects.push(Object { name: name.to_string(), ..Default::default() });
            read.objects.len() - 1
        })
    }

    /// An `f` line: its corners, and the fan of triangles they make.
    fn face<'a>(
        &mut self,
        read: &mut Read,
        words: impl Iterator<Item = &'a str>,
    ) -> Result<(), String> {
        let counts = [read.positions.len(), read.texcoords.len(), read.normals.len()];
        let corners = words.map(|w| corner(w, counts)).collect::<Result<Vec<_>, _>>()?;
        let material = self.material;
        let object = self.object(read);
        let object = &mut read.objects[object];
        object.has_faces = true;
        if let [first, rest @ ..] = corners.as_slice() {
            for pair in rest.windows(2) {
                object.triangles.push(([*first, pair[0], pair[1]], material));
            }
        }
        Ok(())
    }
}

impl Read {
    /// Every `v` line gives a colour, or none does.
    fn check_colors(&self) -> Result<(), ObjError> {
        match (self.colored, self.uncolored) {
            (Some(colored), Some(uncolored)) => Err(ObjError {
                line: colored.max(uncolored) as usize,
                message: format!(
                    "line {} gives its vertex a colour (six values) and line {} does not; \
                     give every `v` line a colour or none",
                    colored, uncolored
                ),
            }),
            _ => Ok(()),
        }
    }

    /// Every corner's indices lie within the file's lists.
    fn check_corners(&self) -> Result<(), ObjError> {
        let counts = [self.positions.len(), self.texcoords.len(), self.normals.len()];
        for object in &self.objects {
            for (corners, _) in &object.triangles {
                for c in corners {
                    for ((index, count), what) in [c.v, c.vt, c.vn].into_iter().zip(counts).zip([
                        "vertex",
                        "texture coordinate",
                        "normal",
                    ]) {
                        if index != MISSING && index as usize >= count {
                            let of = match object.name.as_str() {
                                "" => String::new(),
                                name => format!(" of object `{name}`"),
                            };
                            return Err(ObjError::file(format!(
                                "a face{of} refers to {what} {}, which does not exist (the \
                                 file has {count})",
                                index as u64 + 1
                            )));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// A `v` line: three coordinates, then nothing, a `w` that divides them, or a colour.
fn vertex<'a>(
    read: &mut Read,
    mut words: impl Iterator<Item = &'a str>,
    line: u32,
) -> Result<(), String> {
    let mut position: [f32; 3] = floats(&mut words, "v", "coordinate")?;
    let more: Vec<&str> = words.collect();
    match more.as_slice() {
        [] | [_] => {
            read.uncolored.get_or_insert(line);
        }
        _ => {}
    }
    match more.as_slice() {
        [] => {}
        [w] => {
            let w: f32 = w.parse().map_err(|_| not_a_number("v", "coordinate", w))?;
            if w == 0.0 {
                return Err(
                    "the vertex has w = 0 (homogeneous coordinate), so it is at infinity".into()
                );
            }
            position = position.map(|c| c / w);
        }
        [r, g, b] => {
            let color = [r, g, b].map(|c| c.parse::<f32>());
            match color {
                [Ok(r), Ok(g), Ok(b)] => {
                    read.colors.push([r, g, b]);
                    read.colored.get_or_insert(line);
                }
                _ => return Err("a `v` line has a colour component that is not a number".into()),
            }
        }
        _ => {
            return Err(format!(
                "a `v` line has {} values; the number of values must be 3 (x y z), 4 (x y z w) \
                 or 6 (x y z r g b)",
                3 + more.len()
            ))
        }
    }
    read.positions.push(position);
    read.position_lines.push(line);
    Ok(())
}

/// The first `N` numbers of a `statement` line (its `what`s); what follows them is passed
/// over.
fn floats<'a, const N: usize>(
    words: impl Iterator<Item = &'a str>,
    statement: &str,
    what: &str,
) -> Result<[f32; N], String> {
    let mut out = [0.0; N];
    let mut words = words;
    for slot in &mut out {
        let word = words
            .next()
            .ok_or_else(|| format!("a `{statement}` line has fewer than {N} numbers"))?;
        *slot = word.parse().map_err(|_| not_a_number(statement, what, word))?;
    }
    Ok(out)
}

fn not_a_number(statement: &str, what: &str, word: &str) -> String {
    format!("a `{statement}` line has a {what} that is not a number: `{word}`")
}

/// A face's corner `v`, `v/vt`, `v//vn` or `v/vt/vn`; a negative index counts back from
/// the last of its kind read so far (`counts`).
fn corner(word: &str, counts: [usize; 3]) -> Result<Corner, String> {
    let bad = || format!("a face's corner `{word}` is not v, v/vt, v//vn or v/vt/vn");
    let mut indices = [MISSING; 3];
    let parts: Vec<&str> = word.split('/').collect();
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(bad());
    }
    for (k, part) in parts.iter().enumerate().filter(|(_, p)| !p.is_empty()) {
        let n: i64 = part.parse().map_err(|_| bad())?;
        let index = match n {
            0 => return Err(format!("a face's corner `{word}` has index 0; OBJ counts from 1")),
            n if n < 0 => counts[k] as i64 + n,
            n => n - 1,
        };
        if index < 0 || index >= MISSING as i64 {
            return Err(format!("a face's corner `{word}` counts back past the first of its kind"));
        }
        indices[k] = index as u32;
    }
    Ok(Corner { v: indices[0], vt: indices[1], vn: indices[2] })
}

/// The rest of a statement's line after its keyword, trimmed.
fn rest(line: &str) -> &str {
    let line = line.trim_start();
    line.split_once(char::is_whitespace).map_or("", |(_, rest)| rest.trim())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_is_a_fan_and_its_corners_count_back_from_the_last_read() {
        let read = read("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n").unwrap();
        let corners: Vec<[u32; 3]> =
            read.objects[0].triangles.iter().map(|(c, _)| c.map(|c| c.v)).collect();
        assert_eq!(corners, [[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn an_objects_faces_stay_one_list_whatever_materials_come_between() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\no a\nusemtl red\nf 1 2 3\nusemtl blue\n\
                    f 1 2 3\no b\nf 1 2 3\no a\nusemtl red\nf 1 2 3\n";
        let read = read(text).unwrap();
        let names: Vec<&str> = read.objects.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(names, ["a", "b"]);
        let materials: Vec<Option<u32>> = read.objects[0].triangles.iter().map(|t| t.1).collect();
        assert_eq!(materials, [Some(0), Some(1), Some(0)]);
        assert_eq!(read.materials, ["red", "blue"]);
    }

    #[test]
    fn each_error_names_its_line() {
        for (text, line, says) in [
            ("v 0 0\n", 1, "fewer than 3"),
            ("v 0 0 0\nv 0 x 0\n", 2, "not a number: `x`"),
            ("v 0 0 0 0\n", 1, "w = 0"),
            ("v 0 0 0 1 1\n", 1, "number of values must be 3"),
            ("v 0 0 0\n\nf 1 0 1\n", 3, "index 0"),
            ("v 0 0 0\nf 1/1/1/1 1 1\n", 2, "is not v, v/vt"),
            ("v 0 0 0\nf -2 1 1\n", 2, "counts back past"),
            ("usemtl\n", 1, "names no material"),
        ] {
            let e = read(text).unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.message.contains(says), "{text:?}: {e}");
        }
        let e = read("v 0 0 0\nf 1 2 3\n").unwrap_err();
        assert!(e.message.starts_with("a face refers to vertex 2, which does not exist"), "{e}");
        let e = read("o box\nv 0 0 0\nf 1 1 -1/-1\n").unwrap_err();
        assert!(e.message.contains("a face's corner `-1/-1` counts back past"), "{e}");
        let e = read("o box\nv 0 0 0\nf 1 1 1/4\n").unwrap_err();
        assert!(
            e.message.starts_with("a face of object `box` refers to texture coordinate 4"),
            "{e}"
        );
        let e = read("v 0 0 0 1 1 1\nv 1 0 0\n").unwrap_err();
        assert_eq!(e.line, 2, "{e}");
        assert!(e.message.contains("a colour or none"), "{e}");
    }

    #[test]
    fn a_w_divides_the_coordinates_and_six_values_are_a_colour() {
        let divided = read("v 2 4 6 2\n").unwrap();
        assert_eq!(divided.positions, [[1.0, 2.0, 3.0]]);
        let colored = read("\nv 1 2 3 0.5 0.25 1\n").unwrap();
        assert_eq!(colored.positions, [[1.0, 2.0, 3.0]]);
        assert_eq!(colored.colors, [[0.5, 0.25, 1.0]]);
        assert_eq!(colored.position_lines, [2]);
    }
}
