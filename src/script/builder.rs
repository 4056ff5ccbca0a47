//! What the script functions share while a script runs: the scene being built, the
//! handles scripts hold on its nodes and materials, and the paths a script may read.

use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

use rhai::Position;

use super::cache::{AssetCache, Cached, LoadFiles};
use super::key_sites::KeySites;
use crate::scene::{MaterialId, MeshId, Node, NodeId, NodeKind, Part, Scene, Transform};
use crate::SourceLoc;

/// A handle on a node of the scene (object, group, light or camera).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeHandle {
    pub id: NodeId,
}

/// A handle on a material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialHandle {
    pub id: MaterialId,
}

/// What the script functions share while a script runs: the scene being built.
pub struct Builder {
    pub scene: Scene,
    pub file: Arc<Path>,
    pub script_dir: PathBuf,
    /// Files that scripts may read lie inside this folder (canonical).
    pub project_root: PathBuf,
    pub camera_made_at: Option<SourceLoc>,
    default_material: Option<MaterialId>,
    primitive_meshes: HashMap<String, MeshId>,
    pub obj_files: HashMap<PathBuf, Vec<(MeshId, Part, Option<MaterialId>)>>,
    /// The OBJ and glTF models of earlier runs (`footlight watch`), when kept.
    pub cache: Option<AssetCache>,
    /// The named nodes of the glTF files loaded, in file order, for `h.node(name)`.
    pub gltf_names: Vec<(NodeId, String)>,
    /// The node properties glTF clips play, and the clip of each.
    pub clip_driven: Vec<(NodeId, &'static str, String)>,
    pub warnings: Vec<String>,
    /// Where each key was added, for the warnings of `traps::warnings_at_end`.
    pub key_sites: KeySites,
    /// The frame's time while `update` runs; `None` while the script itself runs.
    pub updating: Option<f64>,
    /// When the current run (the script, or one frame's `update`) started, for the timeout.
    pub clock: Rc<Cell<Instant>>,
}

pub type Shared = Rc<RefCell<Builder>>;

impl Builder {
    /// An empty scene for the script at `path`, its files confined to its project folder.
    pub fn new(path: &Path) -> Self {
        let script_dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Builder {
            scene: Scene::new(path.to_path_buf()),
            file: Arc::from(path),
            project_root: project_root(&script_dir),
            script_dir,
            camera_made_at: None,
            default_material: None,
            primitive_meshes: HashMap::new(),
            obj_files: HashMap::new(),
            cache: None,
            gltf_names: Vec::new(),
            clip_driven: Vec::new(),
            warnings: Vec::new(),
            key_sites: KeySites::default(),
            updating: None,
            clock: Rc::new(Cell::new(Instant::now())),
        }
    }

    pub fn loc(&self, pos: Position) -> SourceLoc {
        SourceLoc::new(self.file.clone(), pos.line().unwrap_or(0), pos.position().unwrap_or(0))
    }

    pub fn add_node(&mut self, name: &str, pos: Position, kind: NodeKind) -> NodeId {
        self.scene.nodes.push(Node {
            name: name.into(),
            loc: self.loc(pos),
            parent: None,
            transform: Transform::default(),
            kind,
            casts_shadows: true,
        });
        self.scene.nodes.len() - 1
    }

    /// Parents `child` to `parent`; refuses a link that would make a cycle.
    pub fn set_parent(&mut self, child: NodeId, parent: Option<NodeId>) -> Result<(), String> {
        if let Some(p) = parent {
            let mut at = Some(p);
            while let Some(n) = at {
                if n == child {
                    return Err(format!(
                        "parenting {} to {} would make a loop in the hierarchy",
                        self.describe(child),
                        self.describe(p)
                    ));
                }
                at = self.scene.nodes[n].parent;
            }
        }
        self.scene.nodes[child].parent = parent;
        Ok(())
    }

    /// An error when a glTF clip plays property `prop` of node `id`: the clip's keys and a
    /// script's would fight, so the script is told whose the property is.
    pub fn check_not_played(&self, id: NodeId, prop: &str) -> Result<(), String> {
        let prop = if prop == "direction" { "rotation" } else { prop };
        match self.clip_driven.iter().find(|(n, p, _)| *n == id && *p == prop) {
            Some((_, _, clip)) => Err(format!(
                "its `{prop}` is played by the file's animation `{clip}`; load the file with \
                 `animation: false` to key or set it yourself, or move a group around it"
            )),
            None => Ok(()),
        }
    }

    /// "sphere (line 4)": a node as the user wrote it.
    pub fn describe(&self, id: NodeId) -> String {
        let node = &self.scene.nodes[id];
        if node.loc.line > 0 {
            format!("the {} made on line {}", node.name, node.loc.line)
        } else {
            format!("the {}", node.name)
        }
    }

    pub fn default_material(&mut self) -> MaterialId {
        *self.default_material.get_or_insert_with(|| {
            self.scene.materials.push(crate::scene::Material::default());
            self.scene.materials.len() - 1
        })
    }

    /// A primitive's mesh, shared by every primitive made with the same parameters.
    pub fn primitive_mesh(
        &mut self,
        key: String,
        curved: Option<crate::scene::Curved>,
        make: impl FnOnce() -> crate::scene::Mesh,
    ) -> MeshId {
        if let Some(&id) = self.primitive_meshes.get(&key) {
            return id;
        }
        self.scene.meshes.push(Arc::new(make()));
        let id = self.scene.meshes.len() - 1;
        self.primitive_meshes.insert(key, id);
        if let Some(curved) = curved {
            self.scene.curved.push((id, curved));
        }
        id
    }

    /// The texture in the file at `path` (canonical, checked), read once however many
    /// materials use it. The error says what is wrong with the image.
    pub fn texture(&mut self, path: &Path) -> Result<crate::scene::TextureId, String> {
        if let Some(i) = self.scene.textures.iter().position(|t| t.path == path) {
            return Ok(i);
        }
        let texture = crate::scene::Texture::load(path)?;
        self.scene.textures.push(texture);
        self.scene.assets.push(path.to_path_buf());
        Ok(self.scene.textures.len() - 1)
    }

    /// What `load` gives, from the cache when an earlier run loaded it under `key` and none
    /// of its files changed (`from` reads it back); else loaded, and kept. `load` returns
    /// the value, what to keep of it, and the files it read and missed.
    pub fn cached<T, E>(
        &mut self,
        key: &str,
        from: fn(&Cached) -> Option<T>,
        load: impl FnOnce(&mut Self) -> Result<(T, Cached, LoadFiles), E>,
    ) -> Result<T, E> {
        if let Some(found) = self.cache.as_ref().and_then(|c| c.get(key)).as_ref().and_then(from) {
            return Ok(found);
        }
        let started = std::time::SystemTime::now();
        let (value, kept, inputs) = load(self)?;
        if let Some(cache) = &self.cache {
            cache.put(key.to_string(), &inputs, kept, started);
        }
        Ok(value)
    }

    /// Whether `path` (canonical) lies inside the project folder.
    pub fn in_project(&self, path: &Path) -> bool {
        path.starts_with(&self.project_root)
    }

    /// A path from the script, relative to the script's folder, that must stay inside the
    /// project folder. Returns the canonical path of an existing file.
    pub fn resolve_path(&self, path: &str) -> Result<PathBuf, String> {
        let joined = self.script_dir.join(path);
        let canonical = joined
            .canonicalize()
            .map_err(|e| format!("cannot open `{path}` (looked for {}): {e}", joined.display()))?;
        if !canonical.starts_with(&self.project_root) {
            return Err(format!(
                "`{path}` is outside the project folder {}; scripts may only read files \
                 inside it",
                self.project_root.display()
            ));
        }
        Ok(canonical)
    }
}

/// The folder a script's files must stay in: the nearest folder above the script that
/// holds `footlight.toml`, `Cargo.toml` or `.git`, else the script's own folder.
pub fn project_root(script_dir: &Path) -> PathBuf {
    let start = script_dir.canonicalize().unwrap_or_else(|_| script_dir.to_path_buf());
    for dir in start.ancestors() {
        if ["footlight.toml", "Cargo.toml", ".git"].iter().any(|m| dir.join(m).exists()) {
            return dir.to_path_buf();
        }
    }
    start
}
