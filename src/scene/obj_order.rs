//! OBJ files that switch material face by face (as exporters write per-face materials),
//! read without tobj splitting them. tobj starts a model at every material switch, each
//! with its own vertices and its own vertex hash map, so a file that switches a million
//! times is a million models, three vertices a triangle, and a million maps, which
//! [`load_obj`](super::mesh::load_obj) then merges back by (object, material). Instead the
//! `usemtl` lines are taken out and each face's material noted here: tobj reads one model
//! per object, its vertices shared as in a file of one material, and the model's
//! triangles are then split by material, each part's vertices compacted by an array, not
//! a hash. The triangles, their order within a material and their vertices' values are
//! those of the file read as it is.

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

/// Splits tobj's `models` of a [`per_face`] text by their triangles' materials: for each
/// model, one model per material in the order each first appears, its triangles in file
/// order, its vertices those they use, in order of first use. `material_id` gives a
/// material name's index among the libraries' materials. None when the models are not the
/// ones `per_face` counted (then the caller reads the file as it is).
pub fn split(
    models: Vec<tobj::Model>,
    per_face: &PerFace,
    material_id: impl Fn(&str) -> Option<usize>,
) -> Option<Vec<tobj::Model>> {
    if models.len() != per_face.models.len() {
        return None;
    }
    let mut out = Vec::new();
    for (model, runs) in models.into_iter().zip(&per_face.models) {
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
        let mut remap = vec![u32::MAX; model.mesh.positions.len() / 3];
        let mut used = Vec::new();
        for (material, ranges) in parts {
            let mut part = tobj::Model { name: model.name.clone(), mesh: tobj::Mesh::default() };
            part.mesh.material_id = material.and_then(&material_id);
            for range in ranges {
                let indices = &model.mesh.indices[range];
                take(&model.mesh, indices, &mut part.mesh, (&mut remap, &mut used));
            }
            // The next part numbers its vertices afresh.
            used.drain(..).for_each(|v: u32| remap[v as usize] = u32::MAX);
            out.push(part);
        }
    }
    Some(out)
}

/// Appends the triangles `indices` of `from` to `to`, each vertex of `from` copied the
/// first time one of them uses it (`remap`: its index in `to`, or `u32::MAX`; `used`:
/// the vertices given one).
fn take(
    from: &tobj::Mesh,
    indices: &[u32],
    to: &mut tobj::Mesh,
    (remap, used): (&mut [u32], &mut Vec<u32>),
) {
    for &i in indices {
        let v = i as usize;
        if remap[v] == u32::MAX {
            remap[v] = (to.positions.len() / 3) as u32;
            used.push(i);
            to.positions.extend_from_slice(&from.positions[3 * v..3 * v + 3]);
            if !from.normals.is_empty() {
                to.normals.extend_from_slice(&from.normals[3 * v..3 * v + 3]);
            }
            if !from.texcoords.is_empty() {
                to.texcoords.extend_from_slice(&from.texcoords[2 * v..2 * v + 2]);
            }
            if !from.vertex_color.is_empty() {
                to.vertex_color.extend_from_slice(&from.vertex_color[3 * v..3 * v + 3]);
            }
        }
        to.indices.push(remap[v]);
    }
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
