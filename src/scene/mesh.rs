//! Triangle meshes: the primitives scripts make, and OBJ/MTL files loaded through tobj.

use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

use glam::DVec3;

use super::material::Material;
use super::obj_order::Sorted;
use super::quadric::Quadric;

/// An indexed triangle mesh in object space. Normals are unit length or zero (a zero normal
/// makes the renderers fall back to the face normal, docs/shading-notes.md, "Geometry").
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub name: String,
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates, one per vertex (primitives make them; an OBJ's `vt`), or none.
    pub uvs: Vec<[f32; 2]>,
    /// Linear RGB vertex colours, one per vertex (an OBJ's `v x y z r g b`, or painted by a
    /// script), or none: then the colour is white.
    pub colors: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    /// Set on an exact sphere's or cylinder's proxy: the box the rasterizer draws, whose
    /// fragments ray-cast this quadric (docs/shading-notes.md, "Exact spheres and
    /// cylinders"). The triangles are then the box's, not the surface's.
    pub quadric: Option<Quadric>,
}

/// Which of its mesh's triangles an object draws: all of them, or a run of them. A run is
/// the triangles of one material in a mesh whose vertices several materials share (a glTF
/// mesh's primitives, an OBJ's parts), so the vertices are read, kept and uploaded once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Part {
    #[default]
    Whole,
    /// `count` triangles from triangle `first`.
    Run { first: u32, count: u32 },
}

impl Part {
    /// The range of `mesh.indices` this part draws.
    pub fn indices(self, mesh: &Mesh) -> std::ops::Range<usize> {
        match self {
            Part::Whole => 0..mesh.indices.len(),
            Part::Run { first, count } => 3 * first as usize..3 * (first + count) as usize,
        }
    }

    /// The number of triangles this part draws of `mesh`.
    pub fn triangle_count(self, mesh: &Mesh) -> usize {
        self.indices(mesh).len() / 3
    }
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    fn push(&mut self, position: DVec3, normal: DVec3, uv: [f64; 2]) -> u32 {
        let index = self.positions.len() as u32;
        self.positions.push(position.as_vec3().to_array());
        self.normals.push(normal.normalize_or_zero().as_vec3().to_array());
        self.uvs.push([uv[0] as f32, uv[1] as f32]);
        index
    }

    /// The texture coordinate of vertex `i`: (0, 0) when the mesh has none.
    pub fn uv(&self, i: usize) -> [f32; 2] {
        self.uvs.get(i).copied().unwrap_or([0.0, 0.0])
    }

    /// The colour of vertex `i`: white when the mesh has none.
    pub fn color(&self, i: usize) -> [f32; 3] {
        self.colors.get(i).copied().unwrap_or([1.0, 1.0, 1.0])
    }

    /// A square of side `size` in the XZ plane, centred on the origin, normal +Y,
    /// two counter-clockwise triangles seen from above. uv: u along +X, v along -Z (seen
    /// from above with -Z ahead, the image lies upright), (0, 0) at the corner (-h, +h).
    pub fn plane(size: f64) -> Mesh {
        let h = size / 2.0;
        let mut m = Mesh { name: "plane".into(), ..Default::default() };
        for (x, z) in [(-h, -h), (-h, h), (h, h), (h, -h)] {
            m.push(DVec3::new(x, 0.0, z), DVec3::Y, [x / size + 0.5, 0.5 - z / size]);
        }
        m.indices = vec![0, 1, 2, 0, 2, 3];
        m
    }

    /// A cube of edge `size` centred on the origin, flat faces (4 vertices each). Each
    /// face's uv spans 0..1 with u x v = the face's normal, so an image is upright on the
    /// side faces and on the top one seen from the front (+Z).
    pub fn cube(size: f64) -> Mesh {
        let h = size / 2.0;
        let mut m = Mesh { name: "cube".into(), ..Default::default() };
        for normal in [DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z] {
            // Two axes spanning the face, with u x v = normal (counter-clockwise from outside).
            let u = if normal.y.abs() > 0.5 { DVec3::NEG_Z } else { DVec3::Y }.cross(normal);
            let v = normal.cross(u);
            let base = m.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.push(
                    (normal + u * su + v * sv) * h,
                    normal,
                    [(su + 1.0) / 2.0, (sv + 1.0) / 2.0],
                );
            }
            m.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        m
    }

    /// A UV sphere with `segments` around +Y and `rings` from pole to pole, smooth normals.
    /// The vertex grid and winding are those of bench-scene.md (three.js SphereGeometry):
    /// `position = r * (-cos(phi) sin(theta), cos(theta), sin(phi) sin(theta))`, with the
    /// degenerate triangle at each pole left out.
    pub fn sphere(radius: f64, segments: u32, rings: u32) -> Mesh {
        let mut m = Mesh { name: "sphere".into(), ..Default::default() };
        for iy in 0..=rings {
            let theta = PI * iy as f64 / rings as f64;
            for ix in 0..=segments {
                let phi = 2.0 * PI * ix as f64 / segments as f64;
                let n = DVec3::new(-phi.cos() * theta.sin(), theta.cos(), phi.sin() * theta.sin());
                // v = 1 at the top pole, 0 at the bottom: an equirectangular image upright.
                let v = 1.0 - iy as f64 / rings as f64;
                m.push(n * radius, n, [ix as f64 / segments as f64, v]);
            }
        }
        let row = segments + 1;
        for iy in 0..rings {
            for ix in 0..segments {
                let a = iy * row + ix + 1;
                let b = iy * row + ix;
                let c = (iy + 1) * row + ix;
                let d = (iy + 1) * row + ix + 1;
                if iy != 0 {
                    m.indices.extend([a, b, d]);
                }
                if iy != rings - 1 {
                    m.indices.extend([b, c, d]);
                }
            }
        }
        m
    }

    /// A cylinder of `radius` and `height` along +Y, centred on the origin: a smooth side
    /// and two flat caps. uv: the side's u goes round +Y from +Z, v from the bottom (0) to
    /// the top (1); the caps are planar, as the plane's.
    pub fn cylinder(radius: f64, height: f64, segments: u32) -> Mesh {
        let mut m = Mesh { name: "cylinder".into(), ..Default::default() };
        let h = height / 2.0;
        let around = |i: u32| {
            let phi = 2.0 * PI * i as f64 / segments as f64;
            DVec3::new(phi.sin(), 0.0, phi.cos())
        };
        // Side: a column of two vertices per segment boundary.
        for i in 0..=segments {
            let n = around(i);
            let u = i as f64 / segments as f64;
            m.push(n * radius + DVec3::Y * h, n, [u, 1.0]);
            m.push(n * radius - DVec3::Y * h, n, [u, 0.0]);
        }
        for i in 0..segments {
            let (top0, bottom0, top1, bottom1) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
            m.indices.extend([top0, bottom0, bottom1, top0, bottom1, top1]);
        }
        // Caps: a centre and a ring each.
        for (y, normal) in [(h, DVec3::Y), (-h, DVec3::NEG_Y)] {
            let centre = m.push(DVec3::Y * y, normal, [0.5, 0.5]);
            for i in 0..=segments {
                let a = around(i);
                // u along +X; v along -Z on the top cap, +Z on the bottom (u x v = normal).
                let v = 0.5 - normal.y * a.z / 2.0;
                m.push(a * radius + DVec3::Y * y, normal, [0.5 + a.x / 2.0, v]);
            }
            for i in 0..segments {
                let (p, q) = (centre + 1 + i, centre + 2 + i);
                if normal.y > 0.0 {
                    m.indices.extend([centre, p, q]);
                } else {
                    m.indices.extend([centre, q, p]);
                }
            }
        }
        m
    }

    /// The proxy the rasterizer draws for an exact quadric: the box around it (so every pixel the
    /// quadric covers is covered by the box), marked with the quadric it stands for.
    pub fn proxy(quadric: Quadric) -> Mesh {
        let h = quadric.half_extent();
        let mut m = Self::cube(2.0);
        for p in &mut m.positions {
            *p = [p[0] * h.x as f32, p[1] * h.y as f32, p[2] * h.z as f32];
        }
        m.name = match quadric {
            Quadric::Sphere { .. } => "exact sphere".into(),
            Quadric::Cylinder { .. } => "exact cylinder".into(),
        };
        m.quadric = Some(quadric);
        m
    }

    /// The faceted mesh of an exact quadric's surface at the default tessellation (what `paint`
    /// colours: it needs vertices).
    pub fn faceted(quadric: Quadric) -> Mesh {
        match quadric {
            Quadric::Sphere { radius } => Self::sphere(radius, 32, 16),
            Quadric::Cylinder { radius, height } => Self::cylinder(radius, height, 32),
        }
    }
}

/// One part of an OBJ file: a model and the material its MTL gives it, if any.
#[derive(Clone, Debug)]
pub struct ObjPart {
    /// Parts of one object share its mesh (the same `Arc`), each drawing its `part`.
    pub mesh: Arc<Mesh>,
    pub part: Part,
    pub material: Option<Material>,
    /// The texture files its MTL material names (`map_Kd`, `map_Ks`).
    pub maps: MtlMaps,
}

/// The texture files of an MTL material, relative paths joined to the MTL's folder with
/// Windows `\` separators made `/`. Whether they exist is the caller's to check.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MtlMaps {
    pub diffuse: Option<std::path::PathBuf>,
    pub specular: Option<std::path::PathBuf>,
}

/// The file of an MTL map statement's value: its options (`-s 2 2 1`, `-clamp on`, ...)
/// left out, the rest (which may hold spaces) with `\` made `/`.
fn map_file(value: &str) -> Option<String> {
    let mut tokens: Vec<&str> = value.split_whitespace().collect();
    while let Some(first) = tokens.first().filter(|t| t.starts_with('-')) {
        let args = match *first {
            "-o" | "-s" | "-t" => 3,
            "-mm" => 2,
            _ => 1,
        };
        tokens.drain(..(1 + args).min(tokens.len()));
    }
    let file = tokens.join(" ").replace('\\', "/");
    (!file.is_empty()).then_some(file)
}

/// Why an OBJ file could not be loaded: the message, and the 1-based line it is about
/// (0 when it is about the whole file).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjError {
    pub line: usize,
    pub message: String,
}

impl ObjError {
    fn file(message: impl Into<String>) -> Self {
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

/// What loading an OBJ found, besides its parts.
#[derive(Clone, Debug, Default)]
pub struct ObjLoad {
    pub parts: Vec<ObjPart>,
    /// Material libraries that were read.
    pub material_files: Vec<std::path::PathBuf>,
    /// Material libraries the file names that could not be read (then the default
    /// material is used): a load is as good only while they stay absent.
    pub missing_files: Vec<std::path::PathBuf>,
    /// Things that did not stop loading but that the user should know.
    pub warnings: Vec<String>,
}

/// Loads an OBJ file with its MTL materials (Ka, Kd, Ks, Ns become the Phong material;
/// `map_Kd` and `map_Ks` are returned as paths, for the caller to load). Faces are
/// triangulated. A model without normals gets flat face normals (its vertices are split
/// per face), since OBJ files without `vn` are mostly faceted models such as boxes. The
/// error says what is wrong with the file.
pub fn load_obj(path: &Path) -> Result<ObjLoad, ObjError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ObjError::file(format!("cannot read it: {e}")))?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let (mut read, sorted) = match read_per_face(&text, folder) {
        Some(per_face) => per_face,
        None => {
            let mut read = read_obj(&text, folder)?;
            let models = merge_models(std::mem::take(&mut read.models));
            let sorted = models
                .into_iter()
                .map(|model| {
                    let runs =
                        vec![(model.mesh.material_id, (model.mesh.indices.len() / 3) as u32)];
                    Sorted { model, runs }
                })
                .collect();
            (read, sorted)
        }
    };
    let mut warnings = std::mem::take(&mut read.warnings);
    let mut parts = Vec::new();
    for Sorted { model, runs } in sorted {
        if model.mesh.indices.is_empty() {
            warnings.push(format!("object `{}` has no faces; it is left out", model.name));
            continue;
        }
        let mesh = Arc::new(mesh_of(&model, &text)?);
        let mut first = 0;
        for &(material_id, count) in &runs {
            let part = match runs.len() {
                1 => Part::Whole,
                _ => Part::Run { first, count },
            };
            first += count;
            let (material, maps) = obj_material(&read, material_id, folder);
            parts.push(ObjPart { mesh: mesh.clone(), part, material, maps });
        }
    }
    if parts.is_empty() {
        return Err(ObjError::file("it has no triangles (no `f` lines, or only points and lines)"));
    }
    Ok(ObjLoad {
        parts,
        material_files: read.material_files,
        missing_files: read.missing_files,
        warnings,
    })
}

/// The models of one object and one material as one: tobj starts a model at every
/// `usemtl`, so a file that switches material per face (as exporters write per-face
/// materials) would be a part, a node and a draw per face. Each merged model is where its
/// (object, material) first appears. Only models with the same attributes merge (a model
/// without normals gets flat ones, one without uvs none).
fn merge_models(models: Vec<tobj::Model>) -> Vec<tobj::Model> {
    type Key = (String, Option<usize>, [bool; 3]);
    let mut merged: Vec<tobj::Model> = Vec::new();
    let mut place: std::collections::HashMap<Key, usize> = std::collections::HashMap::new();
    for model in models {
        let m = &model.mesh;
        let has = [!m.normals.is_empty(), !m.texcoords.is_empty(), !m.vertex_color.is_empty()];
        match place.entry((model.name.clone(), m.material_id, has)) {
            std::collections::hash_map::Entry::Occupied(at) => {
                append_mesh(&mut merged[*at.get()].mesh, model.mesh)
            }
            std::collections::hash_map::Entry::Vacant(at) => {
                at.insert(merged.len());
                merged.push(model);
            }
        }
    }
    merged
}

/// Appends `from`'s vertices and triangles to `to` (both single-indexed by tobj).
fn append_mesh(to: &mut tobj::Mesh, from: tobj::Mesh) {
    let base = (to.positions.len() / 3) as u32;
    to.positions.extend(from.positions);
    to.normals.extend(from.normals);
    to.texcoords.extend(from.texcoords);
    to.vertex_color.extend(from.vertex_color);
    to.indices.extend(from.indices.iter().map(|i| i + base));
    to.face_arities.extend(from.face_arities);
}

/// A file that switches material face by face, read without its `usemtl` lines and its
/// triangles gathered by material afterwards ([`super::obj_order`]); None when it does not
/// switch so, or the sort does not find the triangles it counted (then the file is read
/// as it is).
fn read_per_face(text: &str, folder: &Path) -> Option<(ObjRead, Vec<Sorted>)> {
    let per_face = super::obj_order::per_face(text)?;
    let mut read = read_obj(&per_face.text, folder).ok()?;
    // tobj's own rule: a name's last definition among the libraries.
    let ids: std::collections::HashMap<&str, usize> =
        read.materials.iter().enumerate().map(|(i, m)| (m.name.as_str(), i)).collect();
    let models = std::mem::take(&mut read.models);
    let sorted = super::obj_order::sort(models, &per_face, |name| ids.get(name).copied())?;
    Some((read, sorted))
}

/// The material and texture files of MTL material `material_id` (an index among the
/// libraries' materials), or none.
fn obj_material(
    read: &ObjRead,
    material_id: Option<usize>,
    folder: &Path,
) -> (Option<Material>, MtlMaps) {
    let mtl = material_id.and_then(|id| read.materials.get(id).map(|m| (id, m)));
    let material = mtl.map(|(_, mat)| material_from_mtl(mat));
    let maps = mtl.map_or_else(MtlMaps::default, |(id, mat)| {
        let library = library_of(&read.material_counts, id);
        let mtl_folder = library.as_deref().and_then(Path::parent).unwrap_or(folder);
        let map = |value: &Option<String>| {
            value.as_deref().and_then(map_file).map(|f| mtl_folder.join(f))
        };
        MtlMaps { diffuse: map(&mat.diffuse_texture), specular: map(&mat.specular_texture) }
    });
    (material, maps)
}

/// What tobj read of an OBJ file and its material libraries.
struct ObjRead {
    models: Vec<tobj::Model>,
    materials: Vec<tobj::Material>,
    /// Material libraries that were read.
    material_files: Vec<std::path::PathBuf>,
    /// How many materials each library gave, in order: a material's index says its file.
    material_counts: Vec<(std::path::PathBuf, usize)>,
    /// Material libraries that could not be read.
    missing_files: Vec<std::path::PathBuf>,
    /// The libraries that could not be read, as warnings.
    warnings: Vec<String>,
}

/// The models of the OBJ text `text` (triangulated, one index per vertex) and the
/// materials of its libraries, which lie relative to `folder`.
fn read_obj(text: &str, folder: &Path) -> Result<ObjRead, ObjError> {
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let material_files = std::cell::RefCell::new(Vec::new());
    let material_counts = std::cell::RefCell::new(Vec::new());
    let material_errors = std::cell::RefCell::new(Vec::new());
    let (models, materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |mtl_path| {
        let full = folder.join(mtl_path);
        match std::fs::read_to_string(&full) {
            Ok(mtl) => {
                let loaded = tobj::load_mtl_buf(&mut mtl.as_bytes());
                let count = loaded.as_ref().map_or(0, |(m, _)| m.len());
                material_counts.borrow_mut().push((full.clone(), count));
                material_files.borrow_mut().push(full);
                loaded
            }
            Err(e) => {
                material_errors.borrow_mut().push((full.clone(), e.to_string()));
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    })
    .map_err(|e| ObjError::file(obj_error_message(&e)))?;
    let (missing_files, errors): (Vec<_>, Vec<_>) =
        material_errors.into_inner().into_iter().unzip();
    let warnings = missing_files
        .iter()
        .zip(errors)
        .map(|(f, e)| {
            format!(
                "material library not loaded ({}: {e}); using the default material",
                f.display()
            )
        })
        .collect();
    Ok(ObjRead {
        models,
        materials: materials.unwrap_or_default(),
        material_files: material_files.into_inner(),
        material_counts: material_counts.into_inner(),
        missing_files,
        warnings,
    })
}

/// A model's mesh: its vertices (checked finite; `text` is the file, for the line of a
/// bad one), with the file's normals or flat face normals, its uvs and colours.
fn mesh_of(model: &tobj::Model, text: &str) -> Result<Mesh, ObjError> {
    let m = &model.mesh;
    if let Some(i) = m.positions.iter().position(|c| !c.is_finite()) {
        let vertex = i / 3;
        return Err(ObjError {
            line: vertex_line(text, vertex).unwrap_or(0),
            message: format!("vertex {} has a coordinate that is not a finite number", vertex + 1),
        });
    }
    let has_colors = m.vertex_color.len() == m.positions.len();
    if has_colors {
        if let Some(i) = m.vertex_color.iter().position(|c| !c.is_finite() || *c < 0.0) {
            return Err(ObjError {
                line: vertex_line(text, i / 3).unwrap_or(0),
                message: format!(
                    "vertex {} has a colour that is negative or not a finite number",
                    i / 3 + 1
                ),
            });
        }
    }
    let position = |i: u32| {
        let i = i as usize * 3;
        DVec3::new(m.positions[i] as f64, m.positions[i + 1] as f64, m.positions[i + 2] as f64)
    };
    let uv = |i: u32| {
        let i = i as usize;
        match m.texcoords.get(2 * i..2 * i + 2) {
            Some(t) if t.iter().all(|c| c.is_finite()) => [t[0] as f64, t[1] as f64],
            _ => [0.0, 0.0],
        }
    };
    let color = |i: u32| {
        let i = i as usize * 3;
        [m.vertex_color[i], m.vertex_color[i + 1], m.vertex_color[i + 2]]
    };
    let mut mesh = Mesh { name: model.name.clone(), ..Default::default() };
    if m.normals.len() == m.positions.len() {
        for i in 0..(m.positions.len() / 3) as u32 {
            let k = 3 * i as usize;
            let n =
                DVec3::new(m.normals[k] as f64, m.normals[k + 1] as f64, m.normals[k + 2] as f64);
            mesh.push(position(i), if n.is_finite() { n } else { DVec3::ZERO }, uv(i));
            if has_colors {
                mesh.colors.push(color(i));
            }
        }
        mesh.indices = m.indices.clone();
    } else {
        for tri in m.indices.chunks_exact(3) {
            let [a, b, c] = [position(tri[0]), position(tri[1]), position(tri[2])];
            let n = (b - a).cross(c - a);
            let base = mesh.positions.len() as u32;
            for (&i, p) in tri.iter().zip([a, b, c]) {
                mesh.push(p, n, uv(i));
                if has_colors {
                    mesh.colors.push(color(i));
                }
            }
            mesh.indices.extend([base, base + 1, base + 2]);
        }
    }
    if m.texcoords.is_empty() {
        mesh.uvs.clear();
    }
    Ok(mesh)
}

/// The library material `index` came from, given each library's material count in order.
fn library_of(counts: &[(std::path::PathBuf, usize)], index: usize) -> Option<std::path::PathBuf> {
    let mut first = 0;
    for (path, count) in counts {
        if index < first + count {
            return Some(path.clone());
        }
        first += count;
    }
    None
}

fn material_from_mtl(m: &tobj::Material) -> Material {
    let default = Material::default();
    let color = |c: Option<[f32; 3]>, d: DVec3| {
        c.map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .filter(|c| c.is_finite() && c.min_element() >= 0.0)
            .unwrap_or(d)
    };
    Material {
        ambient: color(m.ambient, default.ambient),
        diffuse: color(m.diffuse, default.diffuse),
        specular: color(m.specular, default.specular),
        shininess: m
            .shininess
            .map(f64::from)
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(default.shininess),
        emissive: color(m.emissive, default.emissive),
        ..default
    }
}

/// The 1-based line of the `vertex`-th (0-based) `v` line.
fn vertex_line(text: &str, vertex: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("v ") || l.trim_start().starts_with("v\t"))
        .nth(vertex)
        .map(|(i, _)| i + 1)
}

fn obj_error_message(e: &tobj::LoadError) -> String {
    use tobj::LoadError::*;
    match e {
        OpenFileFailed | ReadError => "it could not be read".into(),
        UnrecognizedCharacter => "it has a character that is not valid OBJ".into(),
        PositionParseError => "a `v` line has a coordinate that is not a number".into(),
        NormalParseError => "a `vn` line has a component that is not a number".into(),
        TexcoordParseError => "a `vt` line has a component that is not a number".into(),
        FaceParseError => "an `f` line could not be parsed".into(),
        FaceVertexOutOfBounds | FaceTexCoordOutOfBounds | FaceNormalOutOfBounds => {
            "a face refers to a vertex, normal or texture coordinate that does not exist".into()
        }
        ScalingByZeroError => {
            "a vertex has w = 0 (homogeneous coordinate), so it is at infinity".into()
        }
        ColorParseError => {
            "a `v` line has a number of values that is neither x y z [w] nor x y z r g b".into()
        }
        other => format!("it is not a valid OBJ file ({other})"),
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    /// Every triangle's winding agrees with its vertex normals (counter-clockwise seen
    /// from the side the normals point to).
    fn assert_outward_winding(m: &Mesh) {
        for tri in m.indices.chunks_exact(3) {
            let p = |i: u32| DVec3::from(m.positions[i as usize].map(f64::from));
            let n = |i: u32| DVec3::from(m.normals[i as usize].map(f64::from));
            let face = (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0]));
            let normal = n(tri[0]) + n(tri[1]) + n(tri[2]);
            assert!(face.dot(normal) > 0.0, "{} triangle {tri:?} winds inward", m.name);
        }
    }

    #[test]
    fn sphere_matches_the_bench_scene_counts() {
        let m = Mesh::sphere(0.4, 64, 32);
        assert_eq!(m.positions.len(), 2145);
        assert_eq!(m.triangle_count(), 3968);
        assert_outward_winding(&m);
        for p in &m.positions {
            assert!((DVec3::from(p.map(f64::from)).length() - 0.4).abs() < 1e-6);
        }
    }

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
            .map(|p| (p.mesh.indices.len() / 3, p.material.as_ref().unwrap().diffuse.to_array()))
            .collect();
        assert_eq!(summary, [(2, [1.0, 0.0, 0.0]), (2, [0.0, 0.0, 1.0]), (1, [1.0, 0.0, 0.0])]);
        // Each triangle keeps its own vertices: the faces of material b start at x = 1 and 3.
        let b = &parts[1].mesh;
        let starts: Vec<f32> = b.indices.chunks(3).map(|t| b.positions[t[0] as usize][0]).collect();
        assert_eq!(starts, [1.0, 3.0]);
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
        assert_eq!(map_file("wood.png").as_deref(), Some("wood.png"));
        assert_eq!(
            map_file("-s 2 2 1 -clamp on tex\\wood grain.png").as_deref(),
            Some("tex/wood grain.png")
        );
        assert_eq!(map_file("-bm"), None);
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

    /// Every triangle's texture frame agrees with its normal: the directions of growing u
    /// and growing v across it, crossed, point outwards (an image lies upright, unmirrored).
    fn assert_upright_uvs(m: &Mesh) {
        for tri in m.indices.chunks_exact(3) {
            let p = |i: u32| DVec3::from(m.positions[i as usize].map(f64::from));
            let uv = |i: u32| m.uvs[i as usize].map(f64::from);
            let (e1, e2) = (p(tri[1]) - p(tri[0]), p(tri[2]) - p(tri[0]));
            let (a, b, c) = (uv(tri[0]), uv(tri[1]), uv(tri[2]));
            let (du1, dv1, du2, dv2) = (b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
            let det = du1 * dv2 - du2 * dv1;
            if det.abs() < 1e-12 {
                continue;
            }
            // dP/du and dP/dv from the two edges.
            let dp_du = (e1 * dv2 - e2 * dv1) / det;
            let dp_dv = (e2 * du1 - e1 * du2) / det;
            let n = DVec3::from(m.normals[tri[0] as usize].map(f64::from));
            assert!(dp_du.cross(dp_dv).dot(n) > 0.0, "{} triangle {tri:?}: uvs mirrored", m.name);
        }
    }

    #[test]
    fn primitive_uvs_are_upright_with_v_up() {
        assert_upright_uvs(&Mesh::plane(2.0));
        assert_upright_uvs(&Mesh::cube(1.0));
        assert_upright_uvs(&Mesh::sphere(1.0, 16, 8));
        assert_upright_uvs(&Mesh::cylinder(0.5, 2.0, 12));
        // v = 1 at the top: the sphere's north pole, the cylinder's top rim, the plane's far edge.
        let sphere = Mesh::sphere(1.0, 16, 8);
        assert_eq!(sphere.uvs[0][1], 1.0);
        assert!(sphere.positions[0][1] > 0.99);
        let plane = Mesh::plane(2.0);
        let far = plane.positions.iter().position(|p| p[0] < 0.0 && p[2] < 0.0).unwrap();
        assert_eq!(plane.uvs[far], [0.0, 1.0]);
    }

    #[test]
    fn primitives_wind_counter_clockwise_seen_from_outside() {
        assert_outward_winding(&Mesh::plane(2.0));
        assert_outward_winding(&Mesh::cube(1.0));
        assert_outward_winding(&Mesh::cylinder(0.5, 2.0, 12));
        assert_eq!(Mesh::cube(1.0).triangle_count(), 12);
    }

    #[test]
    fn the_sphere_uv_is_that_of_the_mesh_vertices() {
        let m = Mesh::sphere(1.0, 8, 4);
        for (p, uv) in m.positions.iter().zip(&m.uvs) {
            let n = DVec3::from(p.map(f64::from)).normalize();
            // Off the poles and the seam (u = 0 and u = 1 are the same point).
            if n.y.abs() > 0.99 || uv[0] == 1.0 {
                continue;
            }
            let got = crate::scene::quadric::sphere_uv(n);
            assert!((got.x - uv[0] as f64).abs() < 1e-6, "{n} {got} {uv:?}");
            assert!((got.y - uv[1] as f64).abs() < 1e-6, "{n} {got} {uv:?}");
        }
    }

    #[test]
    fn the_cylinder_uv_is_that_of_the_mesh_vertices() {
        let c = Quadric::Cylinder { radius: 0.5, height: 2.0 };
        // Off the seam, where u = 1 is u = 0.
        let m = Mesh::cylinder(0.5, 2.0, 8);
        for ((p, n), uv) in m.positions.iter().zip(&m.normals).zip(&m.uvs) {
            let (p, n) = (DVec3::from(p.map(f64::from)), DVec3::from(n.map(f64::from)));
            if uv[0] == 1.0 {
                continue;
            }
            let got = c.uv_at(p, n);
            assert!((got - DVec2::new(uv[0] as f64, uv[1] as f64)).length() < 1e-6, "{p} {got}");
        }
    }

    #[test]
    fn the_proxy_box_holds_the_surface() {
        for q in [Quadric::Sphere { radius: 0.7 }, Quadric::Cylinder { radius: 0.3, height: 2.0 }] {
            let proxy = Mesh::proxy(q);
            let h = q.half_extent();
            let max = proxy
                .positions
                .iter()
                .fold(DVec3::ZERO, |m, p| m.max(DVec3::from(p.map(f64::from)).abs()));
            assert!(max.abs_diff_eq(h, 1e-6), "{max} {h}");
            assert_eq!(proxy.quadric, Some(q));
        }
    }
}
