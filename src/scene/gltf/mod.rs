//! glTF 2.0 files (`.gltf` with its `.bin` files and images, or `.glb`), read through the
//! `gltf` crate into footlight's own scene data: triangle meshes, Phong materials, lights,
//! cameras and the node tree of one of the file's scenes. What is read and how it maps onto
//! footlight is documented in docs/scripting.md, "glTF"; the rest of footlight never sees
//! a glTF type.

mod accessors;
mod animation;
mod buffers;
mod error;
mod materials;
mod nodes;
mod skins;
mod source;

use std::collections::hash_map::Entry;
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use animation::{ChannelKeys, Clip, ClipChoice};
use error::Place;
pub use error::{GltfError, Resolve};
pub use nodes::{GltfCamera, GltfNode, SceneChoice};
pub use skins::GltfSkin;

use super::deform::Shape;
use super::material::Material;
use super::{Mesh, Part, Texture};
use accessors::AttributeKey;
use source::Source;

/// A triangle mesh of the file (one glTF primitive, or those of a mesh that share a
/// material and vertices) and its material. Primitives of one mesh over the same vertices
/// with different materials share one `Mesh` (the same `Arc`), each drawing its `part`.
#[derive(Clone, Debug)]
pub struct GltfPrimitive {
    pub mesh: Arc<Mesh>,
    /// Which of the mesh's triangles are this primitive's.
    pub part: Part,
    /// An index into [`GltfLoad::materials`].
    pub material: usize,
    /// Its joints and weights, and morph targets, when it has either.
    pub shape: Option<Arc<Shape>>,
}

/// What a glTF file holds for footlight.
#[derive(Clone, Debug, Default)]
pub struct GltfLoad {
    /// The chosen scene's nodes, each after its parent.
    pub nodes: Vec<GltfNode>,
    pub primitives: Vec<GltfPrimitive>,
    /// The file's skins, indexed as in the file.
    pub skins: Vec<GltfSkin>,
    /// Their texture ids index [`GltfLoad::textures`].
    pub materials: Vec<Material>,
    pub textures: Vec<Arc<Texture>>,
    /// The animation clips chosen, to be played.
    pub clips: Vec<Clip>,
    /// Every file read besides the glTF itself (`.bin` files, images).
    pub files: Vec<PathBuf>,
    /// What did not stop loading but is drawn otherwise than the file means.
    pub warnings: Vec<String>,
}

/// Triangles of a mesh: (material, their vertices (an index into `Loader::attributes`), the
/// material's diffuse colour, vertex indices).
type Triangles = (usize, usize, glam::DVec3, Vec<u32>);

/// The state of one load: the file, and the meshes and materials read from it so far.
struct Loader<'a> {
    source: Source<'a>,
    materials: Vec<Material>,
    /// By (glTF material, whether the primitive has vertex colours).
    material_of: HashMap<(Option<usize>, bool), (usize, glam::DVec3)>,
    primitives: Vec<GltfPrimitive>,
    /// Each glTF mesh's primitives, read once however many nodes use it.
    primitives_of_mesh: HashMap<usize, Vec<usize>>,
    /// The vertices read, each set once, and where each set of accessors was read to.
    attributes: Vec<accessors::Attributes>,
    attributes_of: HashMap<AttributeKey, usize>,
}

/// The extensions footlight reads.
const SUPPORTED_EXTENSIONS: &[&str] =
    &["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength"];

/// Loads scene `scene` of the glTF or `.glb` file `path`. Files it names are checked with
/// `resolve`. The error is located in the file (`accessors[3]: ...`).
pub fn load_gltf(
    path: &Path,
    (scene, clips): (&SceneChoice, &ClipChoice),
    resolve: &Resolve,
) -> Result<GltfLoad, GltfError> {
    let bytes = buffers::read_file(path, "the file")?;
    let mut doc = buffers::parse(&bytes)?;
    drop(bytes);
    let warnings = extension_warnings(&doc.gltf)?;
    let folder = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let mut files = Vec::new();
    let buffers = buffers::load_buffers(&mut doc, &folder, resolve, &mut files)?;
    let skins = skins::read_skins(&doc.gltf, &buffers)?;
    let clips = animation::read_clips(&doc.gltf, clips, &buffers)?;
    let source = Source {
        file: path.to_path_buf(),
        folder,
        resolve,
        buffers,
        textures: Vec::new(),
        texture_of_image: HashMap::new(),
        files,
        warnings,
        unsupported: BTreeSet::new(),
        mean_of_image: HashMap::new(),
        data_texture_of_image: HashMap::new(),
    };
    let mut loader = Loader {
        source,
        materials: Vec::new(),
        material_of: HashMap::new(),
        primitives: Vec::new(),
        primitives_of_mesh: HashMap::new(),
        attributes: Vec::new(),
        attributes_of: HashMap::new(),
    };
    let roots = nodes::scene_roots(&doc.gltf, scene)?;
    let (nodes, tree_warnings) =
        nodes::read_tree(&doc.gltf, &roots, &mut |mesh| loader.mesh_primitives(mesh))?;
    loader.source.warnings.extend(tree_warnings);
    skins::check_joints(&nodes, &|p| loader.primitives[p].shape.as_deref(), &skins)?;
    let used_meshes = nodes.iter().filter(|n| n.mesh.is_some()).count();
    if loader.primitives.is_empty()
        && (used_meshes > 0 || nodes.iter().all(|n| n.light.is_none() && n.camera.is_none()))
    {
        return Err(GltfError::file(match used_meshes {
            0 => "its scene has nothing footlight draws: no mesh, light or camera".to_string(),
            _ => format!(
                "none of its meshes has triangles to draw ({})",
                loader.source.warnings.last().map_or("", String::as_str)
            ),
        }));
    }
    if !loader.source.unsupported.is_empty() {
        let list: Vec<&str> = loader.source.unsupported.iter().map(String::as_str).collect();
        loader
            .source
            .warnings
            .push(format!("drawn without what footlight lacks: {}", list.join(", ")));
    }
    Ok(GltfLoad {
        nodes,
        primitives: loader.primitives,
        skins,
        materials: loader.materials,
        textures: loader.source.textures,
        clips,
        files: loader.source.files,
        warnings: loader.source.warnings,
    })
}

/// An error for an extension the file requires and footlight does not read; a warning for
/// one it only uses.
fn extension_warnings(doc: &gltf::Document) -> Result<Vec<String>, GltfError> {
    let unknown = |name: &&str| !SUPPORTED_EXTENSIONS.contains(name);
    let required: Vec<&str> = doc.extensions_required().filter(unknown).collect();
    if !required.is_empty() {
        return Err(GltfError::at(
            "extensionsRequired",
            format!(
                "the file requires {}, which footlight does not read (it reads {})",
                required.join(", "),
                SUPPORTED_EXTENSIONS.join(", ")
            ),
        ));
    }
    let used: Vec<&str> = doc.extensions_used().filter(unknown).collect();
    Ok(match used.is_empty() {
        true => Vec::new(),
        false => {
            vec![format!("extensions footlight does not read are left out: {}", used.join(", "))]
        }
    })
}

impl Loader<'_> {
    /// The primitives of glTF mesh `mesh`, read on its first use, those with the same
    /// material and vertices merged into one mesh (one draw), whatever order the file
    /// lists them in.
    fn mesh_primitives(&mut self, mesh: &gltf::Mesh) -> Result<Vec<usize>, GltfError> {
        if let Some(ids) = self.primitives_of_mesh.get(&mesh.index()) {
            return Ok(ids.clone());
        }
        let name = mesh.name().map_or_else(|| format!("meshes[{}]", mesh.index()), str::to_owned);
        let mut groups: Vec<Triangles> = Vec::new();
        let mut slot: HashMap<(usize, usize), usize> = HashMap::new();
        let mut left_out: BTreeSet<String> = BTreeSet::new();
        for prim in mesh.primitives() {
            let Some((material, key, diffuse, triangles)) =
                self.primitive(mesh, &prim, &mut left_out)?
            else {
                continue;
            };
            match slot.get(&(material, key)) {
                Some(&s) => groups[s].3.extend(triangles),
                None => {
                    slot.insert((material, key), groups.len());
                    groups.push((material, key, diffuse, triangles));
                }
            }
        }
        if !left_out.is_empty() {
            let what: Vec<&str> = left_out.iter().map(String::as_str).collect();
            self.source.warnings.push(format!(
                "mesh `{name}` (meshes[{}]): primitives left out, as footlight draws triangles \
                 only: {}",
                mesh.index(),
                what.join(", ")
            ));
        }
        let mut ids = Vec::new();
        for (key, groups) in by_vertices(groups) {
            ids.extend(self.push_primitives(&name, key, groups));
        }
        self.primitives_of_mesh.insert(mesh.index(), ids.clone());
        Ok(ids)
    }

    /// The primitives of `groups` (one per material, all over vertex set `key`) of the mesh
    /// `name`: one mesh of their vertices, each group a part of it, where the vertices are
    /// plain (with vertex colours, each group's are multiplied by its material's diffuse;
    /// a skinned or morphed mesh is posed per object); else a mesh per group.
    fn push_primitives(&mut self, name: &str, key: usize, groups: Vec<Triangles>) -> Vec<usize> {
        let a = &self.attributes[key];
        let plain = a.colors.is_empty() && a.shape.influences == 0 && a.shape.targets.is_empty();
        let first = self.primitives.len();
        if plain && groups.len() > 1 {
            let all: Vec<u32> = groups.iter().flat_map(|g| g.3.iter().copied()).collect();
            let (mut read, _) = accessors::mesh_of(a, &all);
            read.name = name.to_string();
            let mesh = Arc::new(read);
            let mut next = 0;
            for (material, _, _, triangles) in groups {
                let count = (triangles.len() / 3) as u32;
                let part = Part::Run { first: next, count };
                next += count;
                self.primitives.push(GltfPrimitive {
                    mesh: mesh.clone(),
                    part,
                    material,
                    shape: None,
                });
            }
        } else {
            for (material, key, diffuse, triangles) in groups {
                let (mut read, shape) = accessors::mesh_of(&self.attributes[key], &triangles);
                read.name = name.to_string();
                let d = diffuse.as_vec3();
                for c in &mut read.colors {
                    *c = (glam::Vec3::from_array(*c) * d).to_array();
                }
                let (mesh, shape) = (Arc::new(read), shape.map(Arc::new));
                self.primitives.push(GltfPrimitive { mesh, part: Part::Whole, material, shape });
            }
        }
        (first..self.primitives.len()).collect()
    }

    /// One primitive's material, vertices (read once for every primitive that shares
    /// them), the material's diffuse colour (which vertex colours are multiplied by) and
    /// its triangles; `None` (noted in `left_out`) when it has no triangles.
    fn primitive(
        &mut self,
        mesh: &gltf::Mesh,
        prim: &gltf::Primitive,
        left_out: &mut BTreeSet<String>,
    ) -> Result<Option<Triangles>, GltfError> {
        let place = Place::Primitive { mesh: mesh.index(), primitive: prim.index() };
        let gltf_material = prim.material();
        let source = gltf_material.index().map(|_| gltf_material.clone());
        let uv_set = source.as_ref().map_or(0, materials::uv_set);
        let key = match self.attributes_of.entry(accessors::attribute_key(prim, uv_set)) {
            Entry::Occupied(found) => *found.get(),
            Entry::Vacant(slot) => {
                let read = accessors::read_attributes(prim, place, uv_set, &self.source.buffers)?;
                self.attributes.push(read);
                *slot.insert(self.attributes.len() - 1)
            }
        };
        let attributes = &self.attributes[key];
        let (count, has_colors) = (attributes.positions.len(), !attributes.colors.is_empty());
        let Some(triangles) = accessors::read_triangles(prim, place, count, &self.source.buffers)?
        else {
            left_out.insert(format!("{:?}", prim.mode()).to_uppercase());
            return Ok(None);
        };
        if triangles.is_empty() {
            left_out.insert("triangles with fewer than 3 vertices".into());
            return Ok(None);
        }
        let (material, diffuse) = self.material(source.as_ref(), has_colors)?;
        Ok(Some((material, key, diffuse, triangles)))
    }

    /// The footlight material for glTF material `source` on a primitive with or without
    /// vertex colours, and the diffuse colour the colours are to be multiplied by.
    fn material(
        &mut self,
        source: Option<&gltf::Material>,
        vertex_colors: bool,
    ) -> Result<(usize, glam::DVec3), GltfError> {
        let key = (source.and_then(|m| m.index()), vertex_colors);
        if let Some(&found) = self.material_of.get(&key) {
            return Ok(found);
        }
        let (mut material, diffuse) = materials::material(&mut self.source, source)?;
        material.vertex_colors = vertex_colors;
        self.materials.push(material);
        let found = (self.materials.len() - 1, diffuse);
        self.material_of.insert(key, found);
        Ok(found)
    }
}

/// `groups` gathered by the vertices they draw, in the order each vertex set first appears
/// (a map, not a search, so a mesh of many primitives over many vertex sets stays linear).
fn by_vertices(groups: Vec<Triangles>) -> Vec<(usize, Vec<Triangles>)> {
    let mut sets: Vec<(usize, Vec<Triangles>)> = Vec::new();
    let mut slot_of: HashMap<usize, usize> = HashMap::new();
    for group in groups {
        let key = group.1;
        match slot_of.get(&key) {
            Some(&slot) => sets[slot].1.push(group),
            None => {
                slot_of.insert(key, sets.len());
                sets.push((key, vec![group]));
            }
        }
    }
    sets
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(material: usize, vertices: usize) -> Triangles {
        (material, vertices, glam::DVec3::ONE, vec![material as u32])
    }

    #[test]
    fn groups_are_gathered_by_vertex_set_in_the_order_each_set_first_appears() {
        let groups = vec![group(0, 7), group(1, 3), group(2, 7), group(3, 9), group(4, 3)];
        let sets = by_vertices(groups);
        let shape: Vec<(usize, Vec<usize>)> =
            sets.iter().map(|(key, gs)| (*key, gs.iter().map(|g| g.0).collect())).collect();
        assert_eq!(shape, vec![(7, vec![0, 2]), (3, vec![1, 4]), (9, vec![3])]);
    }
}
