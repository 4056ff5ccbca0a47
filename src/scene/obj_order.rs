//! OBJ files that switch material face by face (as exporters write per-face materials),
//! read without tobj splitting them. tobj starts a model at every material switch, each
//! with its own vertices and its own vertex hash map, so a file that switches a million
//! times is a million models, three vertices a triangle, and a million maps, which
//! [`load_obj`](super::mesh::load_obj) then merges back by (object, material). Instead the
//! `usemtl` lines are taken out and each face's material noted here: tobj reads one model
//! per object, its vertices shared as in a file of one material, and the model's
//! triangles are then gathered by material, one run each over the shared vertices (each
//! run a [`Part`](super::Part) of one mesh). The triangles, their order within a material
//! and their vertices' values are those of the file read as it is.

use std::collections::{HashMap, HashSet};

/// Fewest material runs a file must have before it is read this way: below it tobj's
/// models cost little, and the text is read as it is.
const SPLIT_FROM: usize = 64;

/// A file read without its `usemtl` lines, and the material of each of its triangles.
pub struct PerFace<'a> {
    /// The text without its `usemtl` lines.
    pub text: String,
    /// For each model tobj makes of `text` (one per `o`/`g` that follows faces), the runs
    /// of its triangles in order: (material name, or none before any `usemtl`; count).
    pub models: Vec<Vec<(Option<&'a str>, u32)>>,
}

/// `text` without its `usemtl` lines and each triangle's material; None where the file
/// switches rarely (fewer than [`SPLIT_FROM`] runs, or fewer than two for each object and
/// material), or has a line whose meaning this would change (an empty `usemtl`, which tobj
/// refuses): then tobj reads the text as it is.
pub fn per_face(text: &str) -> Option<PerFace<'_>> {
    // Most files have a few `usemtl` lines: a quick count spares them the scan.
    if text.matches("usemtl").take(SPLIT_FROM).count() < SPLIT_FROM {
        return None;
    }
    let mut out = String::with_capacity(text.len());
    let mut models: Vec<Vec<(Option<&str>, u32)>> = vec![Vec::new()];
    let (mut name, mut material): (Option<&str>, Option<&str>) = (None, None);
    let mut faces_in_model = false;
    let mut keys: HashSet<(Option<&str>, Option<&str>)> = HashSet::new();
    let mut runs = 0;
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            // tobj's own readings: a model ends at `o`/`g` when it has faces; a material
            // is the rest of the line after the first space, trimmed.
            Some("o" | "g") => {
                if faces_in_model {
                    models.push(Vec::new());
                    faces_in_model = false;
                }
                let size = line.chars().next().map_or(0, char::len_utf8);
                name = Some(line[size..].trim());
            }
            Some("usemtl") => {
                let m = line.split_once(' ').unwrap_or_default().1.trim();
                if m.is_empty() {
                    return None;
                }
                material = Some(m);
                continue;
            }
            Some("f") => {
                faces_in_model = true;
                // tobj fans a face of n vertices into n - 2 triangles; fewer are a line.
                let triangles = words.count().saturating_sub(2) as u32;
                let model = models.last_mut().expect("a model");
                match model.last_mut() {
                    Some((m, count)) if *m == material => *count += triangles,
                    _ => {
                        model.push((material, triangles));
                        runs += 1;
                        keys.insert((name, material));
                    }
                }
            }
            Some("l") => faces_in_model = true,
            _ => {}
        }
        out.push_str(line);
        out.push('\n');
    }
    if runs < SPLIT_FROM || runs < 2 * keys.len() {
        return None;
    }
    // tobj ends its last model at the end of the file, faces or not (as `models` does).
    Some(PerFace { text: out, models })
}

/// A model of a [`per_face`] text with its triangles gathered by material: its vertices
/// as tobj read them, shared by every material, and its triangles reordered so that each
/// material's are one run, in the order the material first appears, in file order within.
pub struct Sorted {
    pub model: tobj::Model,
    /// Each run's material (an index among the libraries' materials) and its triangles.
    pub runs: Vec<(Option<usize>, u32)>,
}

/// Sorts tobj's `models` of a [`per_face`] text by their triangles' materials ([`Sorted`]).
/// `material_id` gives a material name's index among the libraries' materials. None when
/// the models are not the ones `per_face` counted (then the caller reads the file as it
/// is).
pub fn sort(
    models: Vec<tobj::Model>,
    per_face: &PerFace,
    material_id: impl Fn(&str) -> Option<usize>,
) -> Option<Vec<Sorted>> {
    if models.len() != per_face.models.len() {
        return None;
    }
    let mut out = Vec::new();
    for (mut model, runs) in models.into_iter().zip(&per_face.models) {
        let triangles: usize = runs.iter().map(|r| r.1 as usize).sum();
        if model.mesh.indices.len() != 3 * triangles {
            return None;
        }
        // Each material's runs of triangles (index ranges), in the order it first appears.
        let mut parts: Vec<(Option<&str>, Vec<std::ops::Range<usize>>)> = Vec::new();
        let mut place: HashMap<Option<&str>, usize> = HashMap::new();
        let mut first = 0;
        for &(material, count) in runs {
            let range = 3 * first..3 * (first + count as usize);
            first += count as usize;
            let k = *place.entry(material).or_insert_with(|| {
                parts.push((material, Vec::new()));
                parts.len() - 1
            });
            parts[k].1.push(range);
        }
        let mut indices = Vec::with_capacity(model.mesh.indices.len());
        let mut sorted_runs = Vec::with_capacity(parts.len());
        for (material, ranges) in parts {
            let start = indices.len();
            for range in ranges {
                indices.extend_from_slice(&model.mesh.indices[range]);
            }
            sorted_runs
                .push((material.and_then(&material_id), ((indices.len() - start) / 3) as u32));
        }
        model.mesh.indices = indices;
        model.mesh.material_id = None;
        out.push(Sorted { model, runs: sorted_runs });
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` triangles in a strip, each with the material `m{k % materials}`, one `usemtl`
    /// before every face.
    fn switching(n: usize, materials: usize) -> String {
        let mut text = String::from("mtllib m.mtl\n");
        for k in 0..n + 2 {
            text += &format!("v {} {} 0\n", k / 2, k % 2);
        }
        for k in 0..n {
            text += &format!("usemtl m{}\nf {} {} {}\n", k % materials, k + 1, k + 2, k + 3);
        }
        text
    }

    #[test]
    fn each_triangles_material_is_noted_and_the_usemtl_lines_taken_out() {
        let text = switching(100, 3);
        let read = per_face(&text).expect("100 switches");
        assert!(!read.text.contains("usemtl"));
        assert_eq!(read.text.lines().filter(|l| l.starts_with("f ")).count(), 100);
        assert_eq!(read.models.len(), 1);
        assert_eq!(read.models[0].len(), 100);
        assert_eq!(read.models[0][..3], [(Some("m0"), 1), (Some("m1"), 1), (Some("m2"), 1)]);
    }

    #[test]
    fn a_quad_is_two_triangles_and_an_object_with_faces_a_model() {
        let mut text = switching(100, 2);
        text += "o second\nusemtl m0\nf 1 2 3 4\nusemtl m1\nf 1 2 3\n";
        let read = per_face(&text).unwrap();
        assert_eq!(read.models.len(), 2);
        assert_eq!(read.models[1], [(Some("m0"), 2), (Some("m1"), 1)]);
    }

    #[test]
    fn files_that_switch_rarely_are_read_as_they_are() {
        assert!(per_face(&switching(40, 3)).is_none(), "40 runs");
        let one_run_each: String = (0..200).map(|k| format!("o part{k}\nf 1 2 3\n")).collect();
        assert!(per_face(&one_run_each).is_none(), "one run an object: nothing to gain");
        assert!(per_face(&format!("{}usemtl \nf 1 2 3\n", switching(100, 3))).is_none());
    }
}
