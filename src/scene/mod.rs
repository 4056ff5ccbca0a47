//! The scene: plain data built by a script, with no GPU types. `frame` evaluates it at a
//! time into the state a renderer draws.
//!
//! One door, as `render` has: the submodules are private, and what the rest of footlight
//! uses is re-exported here (docs/architecture.md lists it).

mod deform;
mod frame;
mod framing;
mod gltf;
mod keys;
mod light;
mod material;
mod mesh;
mod node;
mod obj;
mod quadric;
mod ranges;
mod texture;
mod transform;

use std::path::PathBuf;
use std::sync::Arc;

use glam::DVec3;

pub use deform::{Deformed, MorphTarget, Shape, Skin};
pub use frame::{CameraState, FrameState, LightState, ObjectState};
pub use framing::{frame_box, world_bounds};
pub use gltf::{load_gltf, ChannelKeys, ClipChoice, GltfCamera, GltfError, GltfLoad, SceneChoice};
pub use keys::{Animated, Interpolation, Key, Keyable, Track};
pub use light::{Light, LightParams, LightType, ShadowFilter, ShadowSettings};
pub use material::{Material, MetalRough, Shading, Sides, TextureId};
pub use mesh::{Mesh, Part};
pub use node::{Camera, MaterialId, MeshId, Node, NodeId, NodeKind};
pub use obj::{load_obj, MtlMaps, ObjError, ObjLoad, ObjPart};
pub use quadric::{sphere_uv, Hit as QuadricHit, Quadric};
pub use ranges::{ATTENUATION, CLIP, DURATION, FPS, MAX_COORDINATE, SIZE};
pub use texture::{
    decode_limited, srgb_to_linear, Filter, Filters, Texture, Wrap, Wraps, MAX_SIDE,
};
pub use transform::{
    euler_degrees_from_quat, look_at_rotation, lost_turns, normal_matrix, quat_from_direction,
    LostTurn, Rotation, Transform,
};

use crate::image::Encoding;
use crate::numbers::MAX_FRAMES;
use crate::SourceLoc;

/// Scene-wide settings, from `settings(#{..})`. Defaults are documented in docs/scripting.md.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub width: u32,
    pub height: u32,
    pub fps: f64,
    /// The frame count the script asked for (`frames`, or `duration * fps` rounded).
    pub frames: Option<u32>,
    pub background: DVec3,
    pub ambient: DVec3,
    pub encoding: Encoding,
    /// Samples per pixel: 1, or 4 for 4x MSAA.
    pub samples: u32,
    /// Draw the light gizmos (`show_lights`, `--show-lights`).
    pub show_lights: bool,
    /// Where `settings` was called, for errors about sizes found later.
    pub loc: Option<SourceLoc>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            width: 640,
            height: 360,
            fps: 24.0,
            frames: None,
            background: DVec3::ZERO,
            ambient: DVec3::ZERO,
            encoding: Encoding::Srgb,
            samples: 1,
            show_lights: false,
            loc: None,
        }
    }
}

/// The frame count that reaches `time` seconds at `fps`: `round(time * fps)` frames for a
/// duration (`rounded`), or up to and including the frame of a key at `time`
/// (`floor(time * fps) + 1`); at least 1. `None` when that is more than [`MAX_FRAMES`].
pub fn frames_to_reach(time: f64, fps: f64, rounded: bool) -> Option<u32> {
    let frames = if rounded { (time * fps).round() } else { (time * fps).floor() + 1.0 };
    let frames = frames.max(1.0);
    // NaN fails the comparison and gives None too.
    (frames <= MAX_FRAMES as f64).then_some(frames as u32)
}

/// A scene as a script built it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub script: PathBuf,
    pub settings: Settings,
    pub nodes: Vec<Node>,
    pub meshes: Vec<Arc<Mesh>>,
    pub materials: Vec<Material>,
    pub camera: NodeId,
    /// Every file the scene read besides the script (meshes, material libraries).
    pub assets: Vec<PathBuf>,
    /// Files the scene looked for and did not find, without failing (an OBJ's missing MTL
    /// library): `watch` watches them too, so writing one loads it; a render's manifest,
    /// which hashes what was read, leaves them out.
    pub absent_assets: Vec<PathBuf>,
    /// The OBJ files among them and what the script made of each, so a changed OBJ can be
    /// reloaded without running the script again.
    pub obj_assets: Vec<ObjAsset>,
    /// The meshes that tessellate a curved primitive, and which: `footlight bench` makes
    /// them again finer or coarser.
    pub curved: Vec<(MeshId, Curved)>,
    /// The custom WGSL shaders materials use (`material(#{ shader: .. })`), each once.
    pub shaders: Vec<MaterialShader>,
    /// The image textures materials use (`diffuse_map`, MTL `map_Kd`), each file once.
    pub textures: Vec<Arc<Texture>>,
    /// The script's `fn update(t, frame)`, when it defines one: it gives the nodes of each
    /// frame (see [`FrameUpdate`]).
    pub update: Option<Arc<dyn FrameUpdate>>,
    /// The objects whose meshes skins or morph targets pose each frame.
    pub deformed: Vec<deform::Deformed>,
}

/// Per-frame procedural animation: the scene's nodes as they are for frame `index` at
/// `time`, starting from the nodes the script built. Implemented by the script layer (the
/// scene knows nothing of Rhai); frames are independent of each other and of their order.
pub trait FrameUpdate: Send + Sync + std::fmt::Debug {
    fn nodes_at(&self, index: u32, time: f64) -> crate::Result<Vec<Node>>;
}

/// A material's own WGSL file (docs/shaders.md): its text, read when the script ran (or
/// again when watch sees it change).
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialShader {
    pub path: PathBuf,
    pub text: String,
    /// Decided once from the text, not on every frame: see [`MaterialShader::reads_time`].
    reads_time: bool,
}

impl MaterialShader {
    pub fn new(path: PathBuf, text: String) -> Self {
        let reads_time = text.contains(".time");
        Self { path, text, reads_time }
    }

    /// Whether the shader can read the frame's time: its only way to it is the `time`
    /// member of `Surface` (or of the frame), so a file without `.time` cannot, and frames
    /// that differ only in time are the same picture.
    pub fn reads_time(&self) -> bool {
        self.reads_time
    }
}

/// A curved primitive and the tessellation a script asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Curved {
    Sphere { radius: f64, segments: u32, rings: u32 },
    Cylinder { radius: f64, height: f64, segments: u32 },
}

/// An OBJ file a scene loaded: the meshes its parts became and the material each part's
/// MTL gave it.
#[derive(Clone, Debug)]
pub struct ObjAsset {
    pub path: PathBuf,
    pub meshes: Vec<MeshId>,
    pub materials: Vec<Option<Material>>,
    /// The texture files each part's MTL material names.
    pub maps: Vec<MtlMaps>,
    /// Which of its mesh's triangles each part is.
    pub parts: Vec<Part>,
}

/// What [`Scene::reload_obj`] did.
#[derive(Clone, Debug, PartialEq)]
pub enum ObjReload {
    /// The new geometry replaced the old; nothing else in the scene changed.
    Replaced { meshes: usize },
    /// The file's parts or their materials changed, which the script decides about: run
    /// the script again. The text says what changed.
    NeedsScript(String),
}

impl Scene {
    /// An empty scene with the default camera, at (0, 0, 5) looking down -Z.
    pub fn new(script: PathBuf) -> Self {
        let loc = SourceLoc::file_only(script.as_path());
        let mut transform = Transform::default();
        transform.position.base = DVec3::new(0.0, 0.0, 5.0);
        let camera = Node {
            name: "camera".into(),
            loc,
            parent: None,
            transform,
            kind: NodeKind::Camera(Camera::default()),
            casts_shadows: true,
        };
        Self {
            script,
            settings: Settings::default(),
            nodes: vec![camera],
            meshes: Vec::new(),
            materials: Vec::new(),
            camera: 0,
            assets: Vec::new(),
            absent_assets: Vec::new(),
            obj_assets: Vec::new(),
            curved: Vec::new(),
            shaders: Vec::new(),
            textures: Vec::new(),
            update: None,
            deformed: Vec::new(),
        }
    }

    /// Whether anything changes over time. A static scene is one frame.
    pub fn is_animated(&self) -> bool {
        self.update.is_some()
            || self.shaders.iter().any(|s| s.reads_time())
            || self.nodes.iter().any(|n| n.transform.is_animated() || n.kind.is_animated())
            || self.deformed.iter().any(deform::Deformed::is_animated)
    }

    /// The time of the last key anywhere in the scene (0 without keys, or when every key
    /// is at a negative time).
    pub fn last_key_time(&self) -> f64 {
        let weights = self.deformed.iter().filter_map(deform::Deformed::key_span);
        self.nodes
            .iter()
            .filter_map(Node::key_span)
            .chain(weights)
            .map(|(_, last)| last)
            .fold(0.0, f64::max)
    }

    /// A key whose time is beyond the frame cap at `fps` (frame index `floor(t * fps)` at
    /// or past [`MAX_FRAMES`] either way), with the node it belongs to.
    pub fn key_beyond_cap(&self, fps: f64) -> Option<(f64, SourceLoc)> {
        let beyond = |t: f64| (t * fps).abs() >= MAX_FRAMES as f64;
        self.nodes.iter().find_map(|node| {
            let (first, last) = node.key_span()?;
            let time = [first, last].into_iter().find(|&t| beyond(t))?;
            Some((time, node.loc.clone()))
        })
    }

    /// How many frames the scene has: one when static (however many `frames` say, so
    /// identical frames are never rendered twice), else the `frames` / `duration` setting,
    /// else enough frames to reach the last key, and with `update` and no keys one second.
    /// Never more than [`MAX_FRAMES`]: the script API refuses settings and keys beyond it.
    pub fn frame_count(&self) -> u32 {
        if !self.is_animated() {
            return 1;
        }
        match self.settings.frames {
            Some(n) => n.clamp(1, MAX_FRAMES),
            None if self.update.is_some() && self.last_key_time() == 0.0 => {
                frames_to_reach(1.0, self.settings.fps, true).unwrap_or(MAX_FRAMES)
            }
            None => frames_to_reach(self.last_key_time(), self.settings.fps, false)
                .unwrap_or(MAX_FRAMES),
        }
    }

    /// Tessellates every curved primitive again with `factor` times its segments and rings
    /// (at least 3 segments and 2 rings).
    pub fn retessellate(&mut self, factor: f64) {
        let scaled = |n: u32, min: u32| ((n as f64 * factor).round() as u32).clamp(min, 4096);
        for (id, curved) in &self.curved {
            let mesh = match *curved {
                Curved::Sphere { radius, segments, rings } => {
                    Mesh::sphere(radius, scaled(segments, 3), scaled(rings, 2))
                }
                Curved::Cylinder { radius, height, segments } => {
                    Mesh::cylinder(radius, height, scaled(segments, 3))
                }
            };
            self.meshes[*id] = Arc::new(mesh);
        }
    }

    /// Makes every curved primitive the exact surface it tessellates (`footlight bench`'s
    /// reference and its exact points).
    pub fn make_exact(&mut self) {
        for (id, curved) in &self.curved {
            let quadric = match *curved {
                Curved::Sphere { radius, .. } => Quadric::Sphere { radius },
                Curved::Cylinder { radius, height, .. } => Quadric::Cylinder { radius, height },
            };
            self.meshes[*id] = Arc::new(Mesh::proxy(quadric));
        }
    }

    /// Loads the OBJ file `path` again and puts its new geometry in place of the old, when
    /// the file still has the same parts with the same materials. The error is located in
    /// the OBJ file.
    pub fn reload_obj(&mut self, path: &std::path::Path) -> crate::Result<ObjReload> {
        let Some(asset) = self.obj_assets.iter().find(|a| a.path == path) else {
            return Ok(ObjReload::NeedsScript(format!(
                "{} is not an OBJ of this scene",
                path.display()
            )));
        };
        let loaded = load_obj(path).map_err(|e| {
            crate::Error::located(crate::error::SourceLoc::new(path, e.line, 0), e.message)
        })?;
        if loaded.parts.len() != asset.meshes.len() {
            return Ok(ObjReload::NeedsScript(format!(
                "it has {} part(s) now, {} before",
                loaded.parts.len(),
                asset.meshes.len()
            )));
        }
        if loaded.parts.iter().zip(&asset.materials).any(|(p, m)| p.material != *m)
            || loaded.parts.iter().zip(&asset.maps).any(|(p, m)| p.maps != *m)
        {
            return Ok(ObjReload::NeedsScript("its parts' materials changed".into()));
        }
        // The objects draw the parts they drew: each its run of the same triangles.
        let same_runs = loaded.parts.iter().zip(&asset.parts).all(|(p, q)| p.part == *q);
        let same_sharing = loaded
            .parts
            .windows(2)
            .zip(asset.meshes.windows(2))
            .all(|(p, id)| Arc::ptr_eq(&p[0].mesh, &p[1].mesh) == (id[0] == id[1]));
        if !same_runs || !same_sharing {
            return Ok(ObjReload::NeedsScript("its parts' triangles changed".into()));
        }
        let ids = asset.meshes.clone();
        for (id, part) in ids.iter().zip(loaded.parts) {
            self.meshes[*id] = part.mesh;
        }
        let mut meshes = ids;
        meshes.dedup();
        Ok(ObjReload::Replaced { meshes: meshes.len() })
    }

    /// Reads the material shader at `path` again; says whether its text changed. Whether
    /// it compiles is the renderer's to find when it builds the shader's pipeline (the
    /// error is located in the file there).
    pub fn reload_shader(&mut self, path: &std::path::Path) -> crate::Result<bool> {
        let Some(shader) = self.shaders.iter_mut().find(|s| s.path == path) else {
            return Ok(false);
        };
        let text = std::fs::read_to_string(path).map_err(|e| crate::Error::io(path, e))?;
        let new = MaterialShader::new(path.to_path_buf(), text);
        let changed = *shader != new;
        *shader = new;
        Ok(changed)
    }

    /// Reads the texture at `path` again; says whether its texels changed. A broken image
    /// is an error located in its file, and the scene keeps the old texture.
    pub fn reload_texture(&mut self, path: &std::path::Path) -> crate::Result<bool> {
        let Some(slot) = self.textures.iter_mut().find(|t| t.path == path) else {
            return Ok(false);
        };
        let new = Texture::load(path).map_err(|e| {
            crate::Error::located(SourceLoc::file_only(path), format!("texture: {e}"))
        })?;
        if Arc::ptr_eq(slot, &new) || **slot == *new {
            return Ok(false);
        }
        *slot = new;
        Ok(true)
    }

    /// Evaluates the scene at frame `index` (time `index / fps`): camera, objects and
    /// lights in world space (`frame.rs`). With an `update` function, the nodes it gives
    /// for the frame are evaluated instead of the script's.
    pub fn frame(&self, index: u32) -> crate::Result<FrameState> {
        let time = self.frame_time(index);
        let updated;
        let nodes = match &self.update {
            Some(update) => {
                updated = update.nodes_at(index, time)?;
                &updated
            }
            None => &self.nodes,
        };
        let frame::Evaluated { camera, mut objects, lights, world } =
            frame::evaluate(nodes, self.camera, time)?;
        let posed = self.pose(&world, time, &mut objects);
        Ok(FrameState {
            index,
            time,
            camera,
            objects,
            lights,
            posed,
            ambient: self.settings.ambient,
            background: self.settings.background,
            time_matters: self.shaders.iter().any(|s| s.reads_time()),
        })
    }

    /// The posed mesh of each deformed object at `time` (`deform.rs`); a skinned object's
    /// model becomes the identity, its vertices being posed in world space.
    fn pose(
        &self,
        world: &[glam::DMat4],
        time: f64,
        objects: &mut [ObjectState],
    ) -> Vec<(MeshId, Arc<Mesh>)> {
        let mut posed = Vec::with_capacity(self.deformed.len());
        for d in &self.deformed {
            if d.skin.is_some() {
                for o in objects.iter_mut().filter(|o| o.mesh == d.mesh) {
                    o.model = glam::DMat4::IDENTITY;
                }
            }
            posed.push((d.mesh, Arc::new(d.pose(&self.meshes[d.mesh], world, time))));
        }
        posed
    }

    /// World matrix of every node at `time` (the script's nodes).
    pub fn world_matrices(&self, time: f64) -> Vec<glam::DMat4> {
        frame::world_matrices(&self.nodes, time)
    }

    /// The time of frame `index`, in seconds: `index / fps`.
    pub fn frame_time(&self, index: u32) -> f64 {
        index as f64 / self.settings.fps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn retessellating_scales_the_segments_of_curved_primitives_only() {
        let mut scene = Scene::new("s.rhai".into());
        scene.meshes.push(Arc::new(Mesh::sphere(1.0, 16, 8)));
        scene.meshes.push(Arc::new(Mesh::cube(1.0)));
        scene.curved.push((0, Curved::Sphere { radius: 1.0, segments: 16, rings: 8 }));
        scene.retessellate(2.0);
        assert_eq!(*scene.meshes[0], Mesh::sphere(1.0, 32, 16));
        assert_eq!(*scene.meshes[1], Mesh::cube(1.0));
        scene.retessellate(0.01);
        assert_eq!(*scene.meshes[0], Mesh::sphere(1.0, 3, 2), "never below 3 segments, 2 rings");
        scene.make_exact();
        assert_eq!(scene.meshes[0].quadric, Some(Quadric::Sphere { radius: 1.0 }));
        assert_eq!(*scene.meshes[1], Mesh::cube(1.0));
    }
}
