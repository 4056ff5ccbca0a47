//! `gltf(path)`, `gltf(path, #{..})` and `h.node(name)`: a glTF 2.0 file's scene as a group
//! of the script's scene (docs/scripting.md, "glTF"). The file is read by
//! [`crate::scene::gltf`]; this layer puts what it read into the scene as nodes, meshes,
//! materials and textures, and answers for the script's options.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rhai::{Engine, Map, NativeCallContext, Position};

use super::builder::{Builder, NodeHandle, Shared};
use super::cache::{Cached, LoadFiles};
use super::options::Options;
use super::scene_api::apply_remaining;
use super::values::{runtime_error, Fallible};
use crate::scene::Transform;
use crate::scene::{load_gltf, GltfCamera, GltfError, GltfLoad, SceneChoice};
use crate::scene::{Animated, Mesh, NodeId, NodeKind};
use crate::scene::{Deformed, Skin};

/// Which camera of the file becomes the scene's: none, the first, or the one named.
enum CameraChoice {
    None,
    First,
    Named(String),
}

/// What the script asked of the file.
struct Wanted {
    scene: SceneChoice,
    lights: bool,
    camera: CameraChoice,
    clips: super::gltf_clips::ClipOptions,
}

fn wanted(o: &mut Options) -> Fallible<Wanted> {
    let scene = match o.take("scene") {
        None => SceneChoice::Default,
        Some(v) if v.is_int() => match usize::try_from(v.as_int().unwrap_or(-1)) {
            Ok(i) => SceneChoice::Index(i),
            Err(_) => return Err(o.error("`scene` must be a scene's index (0 or more) or name")),
        },
        Some(v) if v.is_string() => SceneChoice::Name(v.into_string().unwrap_or_default()),
        Some(_) => return Err(o.error("`scene` must be a scene's index or name")),
    };
    let lights = match o.take("lights") {
        None => true,
        Some(v) => v.as_bool().map_err(|_| o.error("`lights` must be true or false"))?,
    };
    let camera = match o.take("camera") {
        None => CameraChoice::None,
        Some(v) if v.is_bool() => match v.as_bool().unwrap_or(false) {
            true => CameraChoice::First,
            false => CameraChoice::None,
        },
        Some(v) if v.is_string() => CameraChoice::Named(v.into_string().unwrap_or_default()),
        Some(_) => return Err(o.error("`camera` must be true, false or a camera's name")),
    };
    let clips = super::gltf_clips::clip_options(o)?;
    Ok(Wanted { scene, lights, camera, clips })
}

/// The check every file a glTF names must pass: it exists, inside the project folder.
fn resolver(b: &Builder) -> impl Fn(&Path) -> Result<PathBuf, String> + 'static {
    let root = b.project_root.clone();
    move |path: &Path| {
        let canonical =
            path.canonicalize().map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        if !canonical.starts_with(&root) {
            return Err(format!(
                "{} is outside the project folder {}; scripts may only read files inside it",
                path.display(),
                root.display()
            ));
        }
        Ok(canonical)
    }
}

fn gltf(b: &mut Builder, path: &str, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let allowed = super::properties::transform_names().into_iter().chain([
        "scene",
        "lights",
        "camera",
        "animation",
        "speed",
        "offset",
        "repeat",
        "shadows",
    ]);
    let mut o = Options::new("gltf", map, &allowed.collect::<Vec<_>>(), pos)?;
    let file = b.resolve_path(path).map_err(|m| o.error(m))?;
    let want = wanted(&mut o)?;
    let key = format!("gltf {} {:?} {:?}", file.display(), want.scene, want.clips.choice);
    let loaded = b
        .cached(&key, Cached::gltf, |b| {
            let loaded =
                Arc::new(load_gltf(&file, (&want.scene, &want.clips.choice), &resolver(b))?);
            let read = std::iter::once(file.clone()).chain(loaded.files.clone()).collect();
            Ok((loaded.clone(), Cached::Gltf(loaded), LoadFiles { read, absent: Vec::new() }))
        })
        .map_err(|e: GltfError| o.error(format!("{path}: {e}")))?;
    for w in &loaded.warnings {
        b.warnings.push(format!("{path}: {w}"));
    }
    let root = b.add_node("gltf", pos, NodeKind::Group);
    let ids = add_nodes(b, &loaded, root, want.lights, pos);
    super::gltf_clips::play(b, &loaded, &ids, &want.clips);
    if !matches!(want.camera, CameraChoice::None) {
        use_camera(b, &loaded, &ids, &want.camera, pos)
            .map_err(|m| o.error(format!("{path}: {m}")))?;
    }
    for f in std::iter::once(file).chain(loaded.files.iter().cloned()) {
        if !b.scene.assets.contains(&f) {
            b.scene.assets.push(f);
        }
    }
    apply_remaining(b, root, o)?;
    Ok(NodeHandle { id: root })
}

/// Puts the file's textures, materials, meshes and nodes into the scene under `root`;
/// returns the footlight node of each glTF node.
fn add_nodes(
    b: &mut Builder,
    loaded: &GltfLoad,
    root: NodeId,
    lights: bool,
    pos: Position,
) -> Vec<NodeId> {
    let textures: Vec<usize> = loaded.textures.iter().map(|t| scene_texture(b, t)).collect();
    let materials: Vec<usize> = loaded
        .materials
        .iter()
        .map(|m| {
            let mut m = m.clone();
            m.diffuse_map = m.diffuse_map.map(|t| textures[t]);
            m.specular_map = m.specular_map.map(|t| textures[t]);
            m.emissive_map = m.emissive_map.map(|t| textures[t]);
            b.scene.materials.push(m);
            b.scene.materials.len() - 1
        })
        .collect();
    // Each mesh once, however many primitives draw parts of it.
    let mut slot_of: HashMap<*const Mesh, usize> = HashMap::new();
    let meshes: Vec<usize> = loaded
        .primitives
        .iter()
        .map(|p| {
            *slot_of.entry(Arc::as_ptr(&p.mesh)).or_insert_with(|| {
                b.scene.meshes.push(Arc::clone(&p.mesh));
                b.scene.meshes.len() - 1
            })
        })
        .collect();
    let mut ids = Vec::with_capacity(loaded.nodes.len());
    // (object node, its mesh slot, the glTF node, the primitive) of each posed object.
    let mut posed = Vec::new();
    for (n, node) in loaded.nodes.iter().enumerate() {
        let label = match &node.name {
            Some(name) => format!("glTF node `{name}`"),
            None => format!("glTF nodes[{}]", node.index),
        };
        let id = b.add_node(&label, pos, NodeKind::Group);
        b.scene.nodes[id].transform = node.transform.clone();
        b.scene.nodes[id].parent = Some(node.parent.map_or(root, |p| ids[p]));
        for &prim in &node.primitives {
            let primitive = &loaded.primitives[prim];
            let deforms = primitive.shape.as_ref().is_some_and(|s| {
                !s.targets.is_empty() || (s.influences > 0 && node.skin.is_some())
            });
            // A posed mesh is its object's own: its vertex buffer holds that object's pose.
            let mesh = match deforms {
                true => {
                    b.scene.meshes.push(Arc::clone(&primitive.mesh));
                    b.scene.meshes.len() - 1
                }
                false => meshes[prim],
            };
            let (material, part) = (materials[primitive.material], primitive.part);
            let kind = NodeKind::Object { mesh, material, part };
            let child = b.add_node(&format!("{label} mesh"), pos, kind);
            b.scene.nodes[child].parent = Some(id);
            if deforms {
                posed.push((child, mesh, n, prim));
            }
        }
        if let (true, Some((name, light))) = (lights, &node.light) {
            let child =
                b.add_node(&format!("glTF light `{name}`"), pos, NodeKind::Light(light.clone()));
            b.scene.nodes[child].parent = Some(id);
        }
        if let Some(name) = &node.name {
            b.gltf_names.push((id, name.clone()));
        }
        ids.push(id);
    }
    for (node, mesh, n, prim) in posed {
        b.scene.deformed.push(deformed(loaded, &ids, (node, mesh), n, prim));
    }
    ids
}

/// The deformed object `node` drawing mesh slot `mesh`: primitive `prim` of glTF node `n`
/// (indices into `loaded`), with its skin's joints as the footlight nodes `ids`.
fn deformed(
    loaded: &GltfLoad,
    ids: &[NodeId],
    (node, mesh): (NodeId, usize),
    n: usize,
    prim: usize,
) -> Deformed {
    let shape = loaded.primitives[prim].shape.clone().unwrap_or_default();
    let holder = &loaded.nodes[n];
    let of_file_node =
        |j: usize| loaded.nodes.iter().position(|m| m.index == j).map(|k| ids[k]).unwrap_or(0);
    let skin = holder.skin.filter(|_| shape.influences > 0).map(|s| {
        let skin = &loaded.skins[s];
        Skin {
            joints: skin.joints.iter().map(|&j| of_file_node(j)).collect(),
            inverse_bind: skin.inverse_bind.clone(),
        }
    });
    let weights = (0..shape.targets.len())
        .map(|k| Animated::new(holder.weights.get(k).copied().unwrap_or(0.0)))
        .collect();
    Deformed { node, mesh, shape, skin, weights, looping: None }
}

/// The scene's texture id of a texture the file uses: one already in the scene with the
/// same file, or a new one.
fn scene_texture(b: &mut Builder, texture: &Arc<crate::scene::Texture>) -> usize {
    if let Some(i) = b.scene.textures.iter().position(|t| t.path == texture.path) {
        return i;
    }
    b.scene.textures.push(Arc::clone(texture));
    b.scene.textures.len() - 1
}

/// Makes the file's camera (`choice`) the scene's: the scene's camera becomes a child of
/// the camera's node, with its projection.
fn use_camera(
    b: &mut Builder,
    loaded: &GltfLoad,
    ids: &[NodeId],
    choice: &CameraChoice,
    pos: Position,
) -> Result<(), String> {
    let with_camera = || {
        loaded.nodes.iter().enumerate().filter_map(|(i, n)| n.camera.as_ref().map(|c| (i, n, c)))
    };
    let found = match choice {
        CameraChoice::Named(name) => with_camera()
            .find(|(_, n, c)| c.name() == name || n.name.as_deref() == Some(name.as_str())),
        _ => with_camera().next(),
    };
    let Some((index, _, camera)) = found else {
        let names: Vec<String> = with_camera().map(|(_, _, c)| format!("`{}`", c.name())).collect();
        return Err(match names.is_empty() {
            true => "its scene has no camera; leave `camera` out and place footlight's".into(),
            false => format!("it has no camera of that name; its cameras are {}", names.join(", ")),
        });
    };
    let GltfCamera::Perspective { fov, near, far, .. } = camera else {
        return Err(format!(
            "camera `{}` is orthographic; footlight has perspective cameras only",
            camera.name()
        ));
    };
    if let Some(first) = &b.camera_made_at {
        return Err(format!(
            "the scene already has a camera (made at {first}); leave `camera` out"
        ));
    }
    let id = b.scene.camera;
    b.camera_made_at = Some(b.loc(pos));
    let node = &mut b.scene.nodes[id];
    node.parent = Some(ids[index]);
    node.transform = Transform::default();
    if let NodeKind::Camera(c) = &mut node.kind {
        c.fov = crate::scene::Animated::new(*fov);
        (c.near, c.far, c.target) = (*near, *far, None);
    }
    Ok(())
}

/// `h.node(name)`: the first node named `name` (in the file's order) under `h`.
fn node(b: &Builder, h: NodeId, name: &str) -> Result<NodeId, String> {
    let under = |mut id: NodeId| loop {
        if id == h {
            return true;
        }
        match b.scene.nodes[id].parent {
            Some(p) => id = p,
            None => return false,
        }
    };
    let names: Vec<&(NodeId, String)> = b.gltf_names.iter().filter(|(id, _)| under(*id)).collect();
    if let Some((id, _)) = names.iter().find(|(_, n)| n == name) {
        return Ok(*id);
    }
    if names.is_empty() {
        return Err(format!("{} holds no named glTF node", b.describe(h)));
    }
    let near = names.iter().map(|(_, n)| n.as_str()).min_by_key(|n| strsim::osa_distance(n, name));
    let listed: Vec<String> = names.iter().take(12).map(|(_, n)| format!("`{n}`")).collect();
    let more =
        if names.len() > 12 { format!(" and {} more", names.len() - 12) } else { String::new() };
    Err(format!(
        "no glTF node named `{name}` under {}{}; its nodes are {}{more}",
        b.describe(h),
        near.map_or(String::new(), |n| format!(" (did you mean `{n}`?)")),
        listed.join(", ")
    ))
}

pub fn register(engine: &mut Engine, builder: &Shared) {
    let b = builder.clone();
    engine.register_fn("gltf", move |ctx: NativeCallContext, path: &str, map: Map| {
        gltf(&mut b.borrow_mut(), path, map, ctx.call_position())
    });
    let b = builder.clone();
    engine.register_fn("gltf", move |ctx: NativeCallContext, path: &str| {
        gltf(&mut b.borrow_mut(), path, Map::new(), ctx.call_position())
    });
    let b = builder.clone();
    engine.register_fn(
        "node",
        move |ctx: NativeCallContext, h: &mut NodeHandle, name: &str| -> Fallible<NodeHandle> {
            node(&b.borrow(), h.id, name)
                .map(|id| NodeHandle { id })
                .map_err(|m| runtime_error(ctx.call_position(), format!("node: {m}")))
        },
    );
}
