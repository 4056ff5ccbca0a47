//! OBJ files and their MTL materials, as footlight's plain scene data: each object of the
//! file one mesh, its triangles sorted by material so that each material draws a run of
//! it ([`Part::Run`]), all runs sharing the object's vertices. The OBJ text is read by
//! footlight's own one-pass reader (`read`: the vertex data with each `v` line's number
//! for errors, and each triangle's material), the MTL files by tobj (`mtl`).

mod mtl;
mod read;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::DVec3;

use super::{Material, Mesh, Part};
pub use mtl::MtlMaps;
pub use read::ObjError;
use read::{Corner, Object, Read, MISSING};

/// One material's share of an OBJ object: a run of the object's mesh.
#[derive(Clone, Debug)]
pub struct ObjPart {
    /// Parts of one object share its mesh (the same `Arc`), each drawing its `part`.
    pub mesh: Arc<Mesh>,
    pub part: Part,
    pub material: Option<Material>,
    /// The texture files its MTL material names (`map_Kd`, `map_Ks`).
    pub maps: MtlMaps,
}

/// What loading an OBJ found, besides its parts.
#[derive(Clone, Debug, Default)]
pub struct ObjLoad {
    pub parts: Vec<ObjPart>,
    /// Material libraries that were read.
    pub material_files: Vec<PathBuf>,
    /// Material libraries the file names that could not be read (then the default
    /// material is used): a load is as good only while they stay absent.
    pub missing_files: Vec<PathBuf>,
    /// Things that did not stop loading but that the user should know.
    pub warnings: Vec<String>,
}

/// Loads an OBJ file with its MTL materials (Ka, Kd, Ks, Ns, Ke become the Phong material;
/// `map_Kd` and `map_Ks` are returned as paths, for the caller to load). Faces are
/// triangulated. An object without normals gets flat face normals (its vertices are split
/// per face), since OBJ files without `vn` are mostly faceted models such as boxes. The
/// error says what is wrong with the file, at its line.
pub fn load_obj(path: &Path) -> Result<ObjLoad, ObjError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ObjError::file(format!("cannot read it: {e}")))?;
    let read = read::read(&text)?;
    drop(text);
    let folder = path.parent().unwrap_or(Path::new("."));
    let libraries = mtl::Libraries::read(&read.libraries, folder);
    let materials: Vec<Option<(Material, MtlMaps)>> =
        read.materials.iter().map(|name| libraries.material(name)).collect();
    let mut warnings = libraries.warnings;
    let mut parts = Vec::new();
    for object in &read.objects {
        if object.triangles.is_empty() {
            if object.has_faces {
                warnings.push(match object.name.as_str() {
                    "" => "the faces before the first `o` or `g` are only points and lines, \
                           which are not drawn"
                        .to_string(),
                    name => {
                        format!("object `{name}` has only points and lines, which are not drawn")
                    }
                });
            }
            continue;
        }
        let (mesh, runs) = mesh_of(&read, object)?;
        let mesh = Arc::new(mesh);
        let mut first = 0;
        for &(material, count) in &runs {
            let part = match runs.len() {
                1 => Part::Whole,
                _ => Part::Run { first, count },
            };
            first += count;
            let (material, maps) = match material.and_then(|m| materials[m as usize].clone()) {
                Some((material, maps)) => (Some(material), maps),
                None => (None, MtlMaps::default()),
            };
            parts.push(ObjPart { mesh: mesh.clone(), part, material, maps });
        }
    }
    if parts.is_empty() {
        return Err(ObjError::file("it has no triangles (no `f` lines, or only points and lines)"));
    }
    Ok(ObjLoad {
        parts,
        material_files: libraries.files,
        missing_files: libraries.missing,
        warnings,
    })
}

/// An object's mesh and its runs, each a material (an index into the file's material
/// names) and its count of triangles: the triangles gathered by material, in the order
/// each material first appears, in file order within it. With normals on every corner the
/// vertices are the file's (one per distinct corner, in the order the file first uses
/// it), shared by every run; else each triangle has its own three, with the face's normal.
fn mesh_of(read: &Read, object: &Object) -> Result<(Mesh, Runs), ObjError> {
    let (order, runs) = by_material(&object.triangles);
    let mut mesh = Mesh { name: object.name.clone(), ..Default::default() };
    let corners = object.triangles.iter().flat_map(|t| t.0);
    let has_normals = corners.clone().all(|c| c.vn != MISSING);
    let has_uvs = corners.clone().any(|c| c.vt != MISSING);
    let vertex = Vertices { read, colors: !read.colors.is_empty() };
    if has_normals {
        let mut index_of: HashMap<Corner, u32> = HashMap::new();
        let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(object.triangles.len());
        for (corners, _) in &object.triangles {
            let mut triangle = [0; 3];
            for (slot, &c) in triangle.iter_mut().zip(corners) {
                *slot = match index_of.get(&c) {
                    Some(&i) => i,
                    None => {
                        let i = vertex.add(&mut mesh, c, None)?;
                        index_of.insert(c, i);
                        i
                    }
                };
            }
            triangles.push(triangle);
        }
        mesh.indices = order.iter().flat_map(|&t| triangles[t]).collect();
    } else {
        for &t in &order {
            let corners = object.triangles[t].0;
            let [a, b, c] = corners.map(|c| finite_position(read, c.v));
            let (a, b, c) = (a?, b?, c?);
            let normal = (b - a).cross(c - a);
            for corner in corners {
                let index = vertex.add(&mut mesh, corner, Some(normal))?;
                mesh.indices.push(index);
            }
        }
    }
    if !has_uvs {
        mesh.uvs.clear();
    }
    Ok((mesh, runs))
}

/// Each run of an object's mesh: its material (an index into the file's material names, or
/// none) and its count of triangles.
type Runs = Vec<(Option<u32>, u32)>;

/// Makes a mesh's vertices of a file's corners.
struct Vertices<'a> {
    read: &'a Read,
    /// Whether the file's vertices have colours (then every one has).
    colors: bool,
}

impl Vertices<'_> {
    /// Adds corner `c`'s vertex to `mesh`, with its normal from the file or `normal`; its
    /// index.
    fn add(&self, mesh: &mut Mesh, c: Corner, normal: Option<DVec3>) -> Result<u32, ObjError> {
        let read = self.read;
        let position = finite_position(read, c.v)?;
        let normal = normal.unwrap_or_else(|| {
            let n = DVec3::from(read.normals[c.vn as usize].map(f64::from));
            if n.is_finite() {
                n
            } else {
                DVec3::ZERO
            }
        });
        let uv = match c.vt {
            MISSING => [0.0, 0.0],
            vt => read.texcoords[vt as usize].map(f64::from),
        };
        let uv = if uv.iter().all(|t| t.is_finite()) { uv } else { [0.0, 0.0] };
        let index = mesh.push(position, normal, uv);
        if self.colors {
            mesh.colors.push(color(read, c.v)?);
        }
        Ok(index)
    }
}

/// The triangles' order gathered by material (their indices: each material's in file
/// order, the materials in the order they first appear), and each run's material and
/// count.
fn by_material(triangles: &[([Corner; 3], Option<u32>)]) -> (Vec<usize>, Runs) {
    let mut materials: Vec<(Option<u32>, Vec<usize>)> = Vec::new();
    let mut place: HashMap<Option<u32>, usize> = HashMap::new();
    for (t, &(_, material)) in triangles.iter().enumerate() {
        let k = *place.entry(material).or_insert_with(|| {
            materials.push((material, Vec::new()));
            materials.len() - 1
        });
        materials[k].1.push(t);
    }
    let runs = materials.iter().map(|(m, t)| (*m, t.len() as u32)).collect();
    (materials.into_iter().flat_map(|(_, t)| t).collect(), runs)
}

/// Position `v`, refused (at its line) when a coordinate is not finite.
fn finite_position(read: &Read, v: u32) -> Result<DVec3, ObjError> {
    let p = DVec3::from(read.positions[v as usize].map(f64::from));
    if p.is_finite() {
        return Ok(p);
    }
    Err(ObjError {
        line: read.position_lines[v as usize] as usize,
        message: format!("vertex {} has a coordinate that is not a finite number", v + 1),
    })
}

/// Vertex `v`'s colour, refused (at its line) when negative or not finite.
fn color(read: &Read, v: u32) -> Result<[f32; 3], ObjError> {
    let c = read.colors[v as usize];
    if c.iter().all(|c| c.is_finite() && *c >= 0.0) {
        return Ok(c);
    }
    Err(ObjError {
        line: read.position_lines[v as usize] as usize,
        message: format!("vertex {} has a colour that is negative or not a finite number", v + 1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_mtl_ke_is_the_material_emission() {
        let dir = tempfile::tempdir().unwrap();
        let mtl = "newmtl lamp\nKd 0 0 0\nKe 1 0.5 0.25\nnewmtl plain\nKd 1 1 1\n";
        std::fs::write(dir.path().join("m.mtl"), mtl).unwrap();
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lamp\nf 1 2 3\n\
                   o other\nusemtl plain\nf 1 2 3\n";
        std::fs::write(dir.path().join("lamp.obj"), obj).unwrap();
        let parts = load_obj(&dir.path().join("lamp.obj")).unwrap().parts;
        let emissive: Vec<[f64; 3]> =
            parts.iter().map(|p| p.material.as_ref().unwrap().emissive.to_array()).collect();
        assert_eq!(emissive, [[1.0, 0.5, 0.25], [0.0, 0.0, 0.0]]);
    }

    #[test]
    fn faces_of_one_object_and_one_material_are_one_part_whatever_their_order() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.mtl"), "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 0 1\n")
            .unwrap();
        // Four triangles, the material switching at every face (as exporters write
        // per-face materials), then a second object with material a again.
        let mut obj = String::from("mtllib m.mtl\nvn 0 0 1\n");
        for k in 0..4 {
            obj += &format!("v {k} 0 0\nv {k} 1 0\nv {k}.5 0 0\n");
        }
        for k in 0..4 {
            let v = 3 * k + 1;
            let material = if k % 2 == 0 { "a" } else { "b" };
            obj += &format!("usemtl {material}\nf {v}//1 {}//1 {}//1\n", v + 1, v + 2);
        }
        obj += "o other\nusemtl a\nf 1//1 2//1 3//1\n";
        let path = dir.path().join("faces.obj");
        std::fs::write(&path, obj).unwrap();
        let parts = load_obj(&path).unwrap().parts;
        let summary: Vec<(usize, [f64; 3])> = parts
            .iter()
            .map(|p| {
                (p.part.triangle_count(&p.mesh), p.material.as_ref().unwrap().diffuse.to_array())
            })
            .collect();
        assert_eq!(summary, [(2, [1.0, 0.0, 0.0]), (2, [0.0, 0.0, 1.0]), (1, [1.0, 0.0, 0.0])]);
        // The faces of material b are its run of the object's mesh: those at x = 1 and 3.
        let (b, mesh) = (&parts[1], &parts[1].mesh);
        let starts: Vec<f32> = mesh.indices[b.part.indices(mesh)]
            .chunks(3)
            .map(|t| mesh.positions[t[0] as usize][0])
            .collect();
        assert_eq!(starts, [1.0, 3.0]);
        assert!(Arc::ptr_eq(&parts[0].mesh, &parts[1].mesh), "one object, one mesh");
    }

    #[test]
    fn a_file_switching_material_at_every_face_loads_as_its_faces_grouped_by_hand() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.mtl"), "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 0 1\n")
            .unwrap();
        // 300 triangles of a strip, materials a, b, b in turn, the second half in another
        // object, every face with relative indices: regrouped (300 runs).
        let mut vertices = String::from("mtllib m.mtl\nvn 0 0 1\n");
        let mut faces = Vec::new();
        for k in 0..302 {
            vertices += &format!("v {} {} 0\n", k / 2, k % 2);
        }
        for k in 0..300 {
            let (object, material) = (if k < 150 { "one" } else { "two" }, ["a", "b", "b"][k % 3]);
            faces.push((object, material, format!("f {}//1 {}//1 {}//1", k + 1, k + 2, k + 3)));
        }
        let mut per_face = vertices.clone();
        for (k, (object, material, face)) in faces.iter().enumerate() {
            if k % 150 == 0 {
                per_face += &format!("o {object}\n");
            }
            // Relative: -1 is the last vertex, 302.
            let relative = face
                .split(' ')
                .skip(1)
                .map(|w| {
                    let v: i64 = w.split('/').next().unwrap().parse().unwrap();
                    format!("{}//1", v - 303)
                })
                .collect::<Vec<_>>()
                .join(" ");
            per_face += &format!("usemtl {material}\nf {relative}\n");
        }
        let mut by_hand = vertices;
        for object in ["one", "two"] {
            by_hand += &format!("o {object}\n");
            for material in ["a", "b"] {
                by_hand += &format!("usemtl {material}\n");
                for (_, _, face) in faces.iter().filter(|f| f.0 == object && f.1 == material) {
                    by_hand += &format!("{face}\n");
                }
            }
        }
        let load = |name: &str, text: &str| {
            let path = dir.path().join(name);
            std::fs::write(&path, text).unwrap();
            load_obj(&path).unwrap().parts
        };
        let (regrouped, grouped) = (load("per_face.obj", &per_face), load("by_hand.obj", &by_hand));
        assert_eq!(regrouped.len(), 4, "one part per object and material");
        // What each part draws: its triangles' corners (position and normal), in order.
        let corners = |p: &ObjPart| -> Vec<([f32; 3], [f32; 3])> {
            p.mesh.indices[p.part.indices(&p.mesh)]
                .iter()
                .map(|&i| (p.mesh.positions[i as usize], p.mesh.normals[i as usize]))
                .collect()
        };
        for (a, b) in regrouped.iter().zip(&grouped) {
            assert_eq!(corners(a), corners(b));
            assert_eq!(a.material, b.material);
        }
        assert_eq!(regrouped[0].part, Part::Run { first: 0, count: 50 }, "object one, material a");
        assert_eq!(
            regrouped[1].part,
            Part::Run { first: 50, count: 100 },
            "object one, material b"
        );
        // An object's materials share its vertices: one mesh, read once, of its 152.
        assert!(Arc::ptr_eq(&regrouped[0].mesh, &regrouped[1].mesh));
        assert!(!Arc::ptr_eq(&regrouped[1].mesh, &regrouped[2].mesh), "another object");
        assert_eq!(regrouped[0].mesh.positions.len(), 152);
    }

    #[test]
    fn obj_vertex_colors_and_texture_coordinates_are_read_per_vertex() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tri.obj");
        let obj = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n\
                   f 1/1 2/2 3/3\n";
        std::fs::write(&path, obj).unwrap();
        let mesh = &load_obj(&path).unwrap().parts[0].mesh;
        // No normals: the vertices are split per face, in face order, keeping their colours.
        assert_eq!(mesh.colors, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        assert_eq!(mesh.uvs, [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        // Without colours or uvs, none are stored and the defaults apply.
        std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let mesh = &load_obj(&path).unwrap().parts[0].mesh;
        assert!(mesh.colors.is_empty() && mesh.uvs.is_empty());
        assert_eq!((mesh.color(0), mesh.uv(0)), ([1.0, 1.0, 1.0], [0.0, 0.0]));
        // A negative colour is an input error on its line.
        std::fs::write(&path, "v 0 0 0 1 0 0\nv 1 0 0 0 -1 0\nv 0 1 0 0 0 1\nf 1 2 3\n").unwrap();
        let e = load_obj(&path).unwrap_err();
        assert_eq!(e.line, 2, "{e}");
    }

    #[test]
    fn mtl_maps_are_relative_to_the_mtl_without_options_and_with_forward_slashes() {
        assert_eq!(mtl::map_file("wood.png").as_deref(), Some("wood.png"));
        assert_eq!(
            mtl::map_file("-s 2 2 1 -clamp on tex\\wood grain.png").as_deref(),
            Some("tex/wood grain.png")
        );
        assert_eq!(mtl::map_file("-bm"), None);
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("mtl")).unwrap();
        std::fs::write(
            dir.path().join("mtl/a.mtl"),
            "newmtl a\nKd 1 1 1\nmap_Kd tex\\a.png\nmap_Ks b.jpg\n",
        )
        .unwrap();
        let obj = "mtllib mtl/a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
        std::fs::write(dir.path().join("m.obj"), obj).unwrap();
        let part = &load_obj(&dir.path().join("m.obj")).unwrap().parts[0];
        assert_eq!(part.maps.diffuse, Some(dir.path().join("mtl").join("tex/a.png")));
        assert_eq!(part.maps.specular, Some(dir.path().join("mtl").join("b.jpg")));
    }

    #[test]
    fn a_material_library_that_is_missing_or_malformed_is_a_warning_and_the_default() {
        let dir = tempfile::tempdir().unwrap();
        let obj = "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
        let path = dir.path().join("m.obj");
        std::fs::write(&path, obj).unwrap();
        let load = load_obj(&path).unwrap();
        assert_eq!(load.missing_files, [dir.path().join("none.mtl")]);
        assert!(load.warnings[0].contains("none.mtl"), "{:?}", load.warnings);
        assert_eq!(load.parts[0].material, None);
    }

    #[test]
    fn an_object_of_lines_alone_is_left_out_with_a_warning_that_names_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.obj");
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\no wire\nl 2 3\no tri\nf 1 2 3\n";
        std::fs::write(&path, obj).unwrap();
        let load = load_obj(&path).unwrap();
        assert_eq!(load.parts.len(), 1);
        assert_eq!(load.parts[0].mesh.name, "tri");
        assert_eq!(load.warnings.len(), 2, "{:?}", load.warnings);
        assert!(
            load.warnings[0].starts_with("the faces before the first `o`"),
            "{:?}",
            load.warnings
        );
        assert!(
            load.warnings[1].starts_with("object `wire` has only points"),
            "{:?}",
            load.warnings
        );
    }

    #[test]
    fn a_vertex_that_is_not_finite_is_refused_at_its_own_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.obj");
        // The second object's first vertex is the file's fifth: its line is 6.
        let obj = "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv inf 0 0\no b\nf 4 2 3\n";
        std::fs::write(&path, obj).unwrap();
        let e = load_obj(&path).unwrap_err();
        assert_eq!((e.line, e.message.contains("vertex 4")), (6, true), "{e}");
    }
}
