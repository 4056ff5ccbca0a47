//! `settings`, `camera`, the primitives, `mesh`, `group`, and the hierarchy methods
//! `add` and `look_at`.

use std::path::Path;
use std::sync::Arc;

use glam::DVec3;
use rhai::{Dynamic, Engine, FnPtr, Map, NativeCallContext, Position};

use super::builder::{Builder, MaterialHandle, NodeHandle, Shared};
use super::cache::{Cached, LoadFiles};
use super::options::{value_to_color, Options};
use super::properties;
use super::values::Vec3;
use super::values::{runtime_error, Fallible};
use crate::image::Encoding;
use crate::numbers::{MAX_FRAMES, MAX_IMAGE_SIDE};
use crate::scene::{
    self as scene_mod, Curved, MaterialId, MeshId, NodeId, NodeKind, ObjAsset, Quadric,
};
use crate::scene::{load_obj, Mesh, ObjError, Part};
use crate::scene::{look_at_rotation, Rotation};

/// Most segments or rings of a tessellated primitive.
const MAX_TESSELLATION: u32 = 4096;

/// Applies the options left after a constructor read its own: transform keys, `material`,
/// light and camera properties. Then checks the node as a whole.
pub fn apply_remaining(b: &mut Builder, id: NodeId, options: Options) -> Fallible<()> {
    let (func, pos) = (options.func(), options.pos());
    for (key, value) in options.remaining() {
        properties::apply(b, id, &key, &value)
            .map_err(|m| runtime_error(pos, format!("{func}: {m}")))?;
    }
    properties::validate(b, id).map_err(|m| runtime_error(pos, format!("{func}: {m}")))
}

/// A primitive's size option (`size`, `radius`, `height`).
fn size(o: &mut Options, key: &str, default: f64) -> Fallible<f64> {
    Ok(o.decimal(key, scene_mod::SIZE)?.unwrap_or(default))
}

fn object_material(b: &mut Builder, o: &mut Options) -> Fallible<MaterialId> {
    match o.custom::<MaterialHandle>("material", "a handle returned by material(#{..})")? {
        Some(m) => Ok(m.id),
        None => Ok(b.default_material()),
    }
}

/// Makes an object node for a primitive mesh, then applies the remaining options.
fn primitive(
    b: &mut Builder,
    mut o: Options,
    key: String,
    curved: Option<Curved>,
    make: impl FnOnce() -> Mesh,
) -> Fallible<NodeHandle> {
    let material = object_material(b, &mut o)?;
    let mesh = b.primitive_mesh(key, curved, make);
    let id = b.add_node(o.func(), o.pos(), NodeKind::Object { mesh, material, part: Part::Whole });
    apply_remaining(b, id, o)?;
    Ok(NodeHandle { id })
}

/// Whether a sphere or cylinder is the exact surface: by default, unless the script gives it
/// a tessellation (`segments`, `rings`) or `exact: false` (docs/scripting.md, "Primitives").
fn exact(o: &mut Options, tessellation: &[&str]) -> Fallible<bool> {
    let tessellated = tessellation.iter().find(|t| o.has(t));
    match (o.custom::<bool>("exact", "true or false")?, tessellated) {
        (Some(true), Some(t)) => Err(o.error(format!(
            "`{t}` tessellates a mesh, and an exact {} has none: leave out `{t}` for the true \
             surface, or `exact` for a faceted mesh of that tessellation",
            o.func()
        ))),
        (Some(exact), _) => Ok(exact),
        (None, tessellated) => Ok(tessellated.is_none()),
    }
}

fn with_transform<'a>(own: &[&'a str]) -> Vec<&'a str> {
    own.iter().copied().chain(properties::transform_names()).collect()
}

fn settings(b: &mut Builder, map: Map, pos: Position) -> Fallible<()> {
    let allowed = [
        "width",
        "height",
        "fps",
        "frames",
        "duration",
        "background",
        "ambient",
        "encoding",
        "samples",
        "show_lights",
    ];
    let mut o = Options::new("settings", map, &allowed, pos)?;
    if b.updating.is_some() {
        return Err(o.error("settings are fixed when the script runs; call settings() there"));
    }
    let mut s = b.scene.settings.clone();
    if let Some(w) = o.count("width", 1, MAX_IMAGE_SIDE)? {
        s.width = w;
    }
    if let Some(h) = o.count("height", 1, MAX_IMAGE_SIDE)? {
        s.height = h;
    }
    frame_settings(&mut o, &mut s)?;
    // Keys made before `settings` must still fit the frame cap at the new rate.
    if let Some((time, loc)) = b.scene.key_beyond_cap(s.fps) {
        return Err(o.error(format!(
            "at {} fps the key at {time} s (made at {loc}) would be frame {}, beyond the \
             {MAX_FRAMES} frames a scene may have; keys at this rate lie within ±{} s",
            s.fps,
            (time * s.fps).floor(),
            MAX_FRAMES as f64 / s.fps
        )));
    }
    picture_settings(&mut o, &mut s)?;
    s.loc = Some(b.loc(pos));
    b.scene.settings = s;
    Ok(())
}

/// `fps`, and `frames` or `duration`.
fn frame_settings(o: &mut Options, s: &mut scene_mod::Settings) -> Fallible<()> {
    if let Some(fps) = o.decimal("fps", scene_mod::FPS)? {
        s.fps = fps;
    }
    if o.has("frames") && o.has("duration") {
        return Err(o.error("give `frames` or `duration`, not both"));
    }
    if let Some(n) = o.count("frames", 1, MAX_FRAMES)? {
        s.frames = Some(n);
    }
    if let Some(d) = o.decimal("duration", scene_mod::DURATION)? {
        s.frames = Some(scene_mod::frames_to_reach(d, s.fps, true).ok_or_else(|| {
            o.error(format!(
                "`duration` {d} s at {} fps is more than {MAX_FRAMES} frames, the most a scene \
                 may have; at {} fps `duration` goes up to {} s",
                s.fps,
                s.fps,
                MAX_FRAMES as f64 / s.fps
            ))
        })?);
    }
    Ok(())
}

/// `background`, `ambient`, `encoding`, `samples`, `show_lights`.
fn picture_settings(o: &mut Options, s: &mut scene_mod::Settings) -> Fallible<()> {
    if let Some(c) = o.color("background")? {
        s.background = c;
    }
    if let Some(c) = o.color("ambient")? {
        s.ambient = c;
    }
    if let Some(e) = o.string("encoding")? {
        s.encoding = match e.as_str() {
            "srgb" => Encoding::Srgb,
            "linear" => Encoding::Linear,
            other => {
                return Err(o.error(format!(
                    "`encoding` is \"{other}\"; it must be \"srgb\" or \"linear\""
                )))
            }
        };
    }
    if let Some(n) = o.count("samples", 1, 64)? {
        if n != 1 && n != 4 {
            return Err(o.error(format!("`samples` is {n}; it must be 1 or 4 (4x MSAA)")));
        }
        s.samples = n;
    }
    if let Some(v) = o.take("show_lights") {
        s.show_lights = v.as_bool().map_err(|_| o.error("`show_lights` must be true or false"))?;
    }
    Ok(())
}

fn camera(b: &mut Builder, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let allowed = with_transform(&["target", "up", "fov", "near", "far", "frame"]);
    let mut o = Options::new("camera", map, &allowed, pos)?;
    let frame = o.custom::<NodeHandle>("frame", "a handle of an object, group or mesh")?;
    if let Some(first) = &b.camera_made_at {
        return Err(o.error(format!(
            "the scene already has a camera (made at {first}); set its properties on that \
             handle instead"
        )));
    }
    let id = b.scene.camera;
    let loc = b.loc(pos);
    b.scene.nodes[id].loc = loc.clone();
    b.camera_made_at = Some(loc);
    apply_remaining(b, id, o)?;
    if let Some(shown) = frame {
        frame_camera(b, id, shown.id).map_err(|m| runtime_error(pos, format!("camera: {m}")))?;
    }
    Ok(NodeHandle { id })
}

/// `camera(#{ frame: h })`: moves camera `id` so that everything `shown` holds fills the
/// view as the scene stands now, looking along the camera's direction (from `position` to
/// `target` when the script gave a target, else from the front and a little above), with
/// near and far fitted to it.
fn frame_camera(b: &mut Builder, id: NodeId, shown: NodeId) -> Result<(), String> {
    let scene = &b.scene;
    if scene.nodes[id].parent.is_some() {
        return Err("`frame` places the camera in the world; give the camera no parent".into());
    }
    let bounds =
        scene_mod::world_bounds((&scene.nodes, &scene.meshes, &scene.deformed), shown, 0.0)
            .ok_or_else(|| format!("`frame`: {} holds no object to frame", b.describe(shown)))?;
    let NodeKind::Camera(camera) = &scene.nodes[id].kind else {
        return Err("internal: the camera node is not a camera".into());
    };
    let position = scene.nodes[id].transform.position.base;
    let given = camera.target.as_ref().map(|t| t.base - position);
    let direction = given
        .and_then(|d| d.try_normalize())
        .unwrap_or_else(|| DVec3::new(0.0, -0.3, -1.0).normalize());
    let rotation = look_at_rotation(DVec3::ZERO, direction, camera.up)
        .ok_or_else(|| "internal: no view direction".to_string())?;
    let basis = (direction, rotation * DVec3::X, rotation * DVec3::Y);
    let aspect = scene.settings.width as f64 / scene.settings.height as f64;
    let fit = scene_mod::frame_box(bounds, basis, camera.fov.base, aspect, 0.05);
    let node = &mut b.scene.nodes[id];
    node.transform.position = scene_mod::Animated::new(fit.position);
    if let NodeKind::Camera(camera) = &mut node.kind {
        camera.target = Some(scene_mod::Animated::new(fit.target));
        camera.near = fit.near;
        camera.far = fit.far;
    }
    Ok(())
}

/// The texture an MTL map names (`what`: `map_Kd` or `map_Ks`), for the OBJ `obj`: none,
/// with a warning, when the file is missing (as a missing MTL is); an error when it lies
/// outside the project or is not an image footlight reads.
fn mtl_map(
    b: &mut Builder,
    obj: &std::path::Path,
    map: Option<&std::path::Path>,
    what: &str,
) -> Result<Option<scene_mod::TextureId>, String> {
    let Some(path) = map else { return Ok(None) };
    let Ok(canonical) = path.canonicalize() else {
        b.warnings.push(format!(
            "{}: {what} texture {} not found; the material is drawn without it",
            obj.display(),
            path.display()
        ));
        return Ok(None);
    };
    if !b.in_project(&canonical) {
        return Err(format!(
            "{}: the {what} texture {} is outside the project folder {}; scripts may only read \
             files inside it",
            obj.display(),
            path.display(),
            b.project_root.display()
        ));
    }
    b.texture(&canonical)
        .map(Some)
        .map_err(|e| format!("{}: the {what} texture {}: {e}", obj.display(), path.display()))
}

fn mesh(b: &mut Builder, path: &str, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let allowed = with_transform(&["material", "shadows"]);
    let mut o = Options::new("mesh", map, &allowed, pos)?;
    let file = b.resolve_path(path).map_err(|m| o.error(m))?;
    let parts = match b.obj_files.get(&file) {
        Some(parts) => parts.clone(),
        None => obj_parts(b, &file, &o)?,
    };
    let chosen = o.custom::<MaterialHandle>("material", "a handle returned by material(#{..})")?;
    let material_of = |b: &mut Builder, mtl: Option<MaterialId>| match (chosen, mtl) {
        (Some(m), _) => m.id,
        (None, Some(m)) => m,
        (None, None) => b.default_material(),
    };
    let id = if let [(mesh, part, mtl)] = parts[..] {
        let material = material_of(b, mtl);
        b.add_node("mesh", pos, NodeKind::Object { mesh, material, part })
    } else {
        let group = b.add_node("mesh", pos, NodeKind::Group);
        for (mesh, part, mtl) in parts {
            let material = material_of(b, mtl);
            let child = b.add_node("mesh part", pos, NodeKind::Object { mesh, material, part });
            b.scene.nodes[child].parent = Some(group);
        }
        group
    };
    apply_remaining(b, id, o)?;
    Ok(NodeHandle { id })
}

/// The parts of the OBJ `file` (canonical, checked) as the scene's meshes and materials,
/// loaded (or found kept from the last run) and recorded as one of the scene's assets:
/// each part's mesh slot, run of triangles and MTL material.
fn obj_parts(b: &mut Builder, file: &Path, o: &Options) -> Fallible<Vec<ObjPartSlot>> {
    let key = format!("obj {}", file.display());
    let loaded = b
        .cached(&key, Cached::obj, |_| {
            let loaded = Arc::new(load_obj(file)?);
            let read = std::iter::once(file.to_path_buf()).chain(loaded.material_files.clone());
            let files = LoadFiles { read: read.collect(), absent: loaded.missing_files.clone() };
            Ok((loaded.clone(), Cached::Obj(loaded), files))
        })
        .map_err(|m: ObjError| o.error(format!("{}: {m}", file.display())))?;
    for w in &loaded.warnings {
        b.warnings.push(format!("{}: {w}", file.display()));
    }
    let mut parts = Vec::new();
    let mut asset = ObjAsset {
        path: file.to_path_buf(),
        meshes: Vec::new(),
        materials: Vec::new(),
        maps: Vec::new(),
        parts: Vec::new(),
    };
    let mut last: Option<(Arc<Mesh>, MeshId)> = None;
    for part in &loaded.parts {
        asset.materials.push(part.material.clone());
        asset.maps.push(part.maps.clone());
        asset.parts.push(part.part);
        // Parts of one object share its mesh: one slot, one upload.
        let mesh = match &last {
            Some((m, id)) if Arc::ptr_eq(m, &part.mesh) => *id,
            _ => {
                b.scene.meshes.push(part.mesh.clone());
                b.scene.meshes.len() - 1
            }
        };
        last = Some((part.mesh.clone(), mesh));
        asset.meshes.push(mesh);
        let material = match part.material.clone() {
            Some(mut m) => {
                m.diffuse_map = mtl_map(b, file, part.maps.diffuse.as_deref(), "map_Kd")
                    .map_err(|e| o.error(e))?;
                m.specular_map = mtl_map(b, file, part.maps.specular.as_deref(), "map_Ks")
                    .map_err(|e| o.error(e))?;
                b.scene.materials.push(m);
                Some(b.scene.materials.len() - 1)
            }
            None => None,
        };
        parts.push((mesh, part.part, material));
    }
    b.scene.obj_assets.push(asset);
    b.scene.assets.push(file.to_path_buf());
    b.scene.assets.extend(loaded.material_files.iter().cloned());
    for missing in &loaded.missing_files {
        if !b.scene.absent_assets.contains(missing) {
            b.scene.absent_assets.push(missing.clone());
        }
    }
    b.obj_files.insert(file.to_path_buf(), parts.clone());
    Ok(parts)
}

/// A part of an OBJ in the scene: its mesh slot, its run of the mesh, its MTL material.
type ObjPartSlot = (MeshId, Part, Option<MaterialId>);

/// Most vertices `paint` colours (each is one call of the script's function).
const MAX_PAINTED_VERTICES: usize = 1 << 20;

/// `h.paint(|position, normal| rgb(..))`: gives the object a copy of its mesh whose vertex
/// colours the function decides, from each vertex's position and normal in the object's own
/// coordinates. A material with `vertex_colors: true` then shows them.
fn paint(ctx: &NativeCallContext, b: &Shared, id: NodeId, f: &FnPtr) -> Fallible<()> {
    let pos = ctx.call_position();
    let error = |m: String| runtime_error(pos, format!("paint: {m}"));
    let mesh = {
        let b = b.borrow();
        if b.updating.is_some() {
            return Err(error(
                "vertex colours cannot change inside update(); paint when the script runs".into(),
            ));
        }
        match &b.scene.nodes[id].kind {
            // An exact surface has no vertices: painted, it becomes its faceted mesh.
            NodeKind::Object { mesh, .. } => match b.scene.meshes[*mesh].quadric {
                Some(q) => Arc::new(Mesh::faceted(q)),
                None => b.scene.meshes[*mesh].clone(),
            },
            _ => return Err(error(format!("{} has no vertices to paint", b.describe(id)))),
        }
    };
    let count = mesh.positions.len();
    if count > MAX_PAINTED_VERTICES {
        return Err(error(format!(
            "the mesh has {count} vertices; paint colours at most {MAX_PAINTED_VERTICES}"
        )));
    }
    // The builder is not borrowed while the script's function runs: it may call anything.
    let mut colors = Vec::with_capacity(count);
    for i in 0..count {
        let p = Vec3(DVec3::from(mesh.positions[i].map(f64::from)));
        let n = Vec3(DVec3::from(mesh.normals[i].map(f64::from)));
        let value: Dynamic = f.call_within_context(ctx, (p, n))?;
        let c = value_to_color(&value).map_err(|m| {
            error(format!(
                "the function must return a colour (rgb(r, g, b)); for vertex {i} it gave {m}"
            ))
        })?;
        colors.push(c.as_vec3().to_array());
    }
    let painted = Mesh { colors, ..(*mesh).clone() };
    let mut b = b.borrow_mut();
    b.scene.meshes.push(Arc::new(painted));
    let new = b.scene.meshes.len() - 1;
    if let NodeKind::Object { mesh, .. } = &mut b.scene.nodes[id].kind {
        *mesh = new;
    }
    Ok(())
}

fn look_at(b: &mut Builder, id: NodeId, target: DVec3, up: DVec3) -> Result<(), String> {
    if !target.is_finite() || !up.is_finite() {
        return Err(format!(
            "look_at: the target {target} or up {up} is not finite (a division by zero?)"
        ));
    }
    if let NodeKind::Camera(camera) = &mut b.scene.nodes[id].kind {
        camera.target = Some(crate::scene::Animated::new(target));
        camera.up = up;
        return Ok(());
    }
    b.check_not_played(id, "rotation").map_err(|m| format!("look_at: {m}"))?;
    let world = b.scene.world_matrices(0.0);
    let eye = world[id].w_axis.truncate();
    let world_rotation = look_at_rotation(eye, target, up)
        .ok_or_else(|| format!("look_at: the target {target} is where the node is"))?;
    let parent_rotation = match b.scene.nodes[id].parent {
        Some(p) => world[p].to_scale_rotation_translation().1,
        None => glam::DQuat::IDENTITY,
    };
    b.scene.nodes[id].transform.rotation.base =
        Rotation::from_quat((parent_rotation.inverse() * world_rotation).normalize());
    Ok(())
}

pub fn register(engine: &mut Engine, builder: &Shared) {
    let b = builder.clone();
    engine.register_fn(
        "paint",
        move |ctx: NativeCallContext, h: &mut NodeHandle, f: FnPtr| -> Fallible<()> {
            paint(&ctx, &b, h.id, &f)
        },
    );
    let b = builder.clone();
    engine.register_fn("settings", move |ctx: NativeCallContext, map: Map| {
        settings(&mut b.borrow_mut(), map, ctx.call_position())
    });
    let b = builder.clone();
    engine.register_fn("camera", move |ctx: NativeCallContext, map: Map| {
        camera(&mut b.borrow_mut(), map, ctx.call_position())
    });
    register_objects(engine, builder);
    register_hierarchy(engine, builder);
}

/// A function of the script API that makes a node from its option map.
type Maker = fn(&mut Builder, Map, Position) -> Fallible<NodeHandle>;

/// The objects: the primitives and meshes from files.
fn register_objects(engine: &mut Engine, builder: &Shared) {
    let makers: [(&str, Maker); 4] =
        [("plane", plane), ("cube", cube), ("sphere", sphere), ("cylinder", cylinder)];
    for (name, make) in makers {
        let b = builder.clone();
        engine.register_fn(name, move |ctx: NativeCallContext, map: Map| {
            make(&mut b.borrow_mut(), map, ctx.call_position())
        });
    }
    let b = builder.clone();
    engine.register_fn("mesh", move |ctx: NativeCallContext, path: &str, map: Map| {
        mesh(&mut b.borrow_mut(), path, map, ctx.call_position())
    });
    let b = builder.clone();
    engine.register_fn("mesh", move |ctx: NativeCallContext, path: &str| {
        mesh(&mut b.borrow_mut(), path, Map::new(), ctx.call_position())
    });
}

/// Groups, parenting and aiming.
fn register_hierarchy(engine: &mut Engine, builder: &Shared) {
    let b = builder.clone();
    engine.register_fn("group", move |ctx: NativeCallContext, map: Map| -> Fallible<NodeHandle> {
        let allowed = with_transform(&["shadows"]);
        let o = Options::new("group", map, &allowed, ctx.call_position())?;
        let mut b = b.borrow_mut();
        let id = b.add_node("group", ctx.call_position(), NodeKind::Group);
        apply_remaining(&mut b, id, o)?;
        Ok(NodeHandle { id })
    });
    let b = builder.clone();
    engine.register_fn("group", move |ctx: NativeCallContext| {
        let id = b.borrow_mut().add_node("group", ctx.call_position(), NodeKind::Group);
        NodeHandle { id }
    });
    let b = builder.clone();
    engine.register_fn(
        "add",
        move |ctx: NativeCallContext, parent: &mut NodeHandle, child: NodeHandle| -> Fallible<()> {
            b.borrow_mut()
                .set_parent(child.id, Some(parent.id))
                .map_err(|m| runtime_error(ctx.call_position(), format!("add: {m}")))
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "look_at",
        move |ctx: NativeCallContext, h: &mut NodeHandle, target: Vec3| -> Fallible<()> {
            look_at(&mut b.borrow_mut(), h.id, target.0, DVec3::Y)
                .map_err(|m| runtime_error(ctx.call_position(), m))
        },
    );
    let b = builder.clone();
    engine.register_fn(
        "look_at",
        move |ctx: NativeCallContext, h: &mut NodeHandle, target: Vec3, up: Vec3| -> Fallible<()> {
            look_at(&mut b.borrow_mut(), h.id, target.0, up.0)
                .map_err(|m| runtime_error(ctx.call_position(), m))
        },
    );
}

fn plane(b: &mut Builder, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let mut o = Options::new("plane", map, &with_transform(&["size", "material", "shadows"]), pos)?;
    let size = size(&mut o, "size", 10.0)?;
    primitive(b, o, format!("plane:{size}"), None, || Mesh::plane(size))
}

fn cube(b: &mut Builder, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let mut o = Options::new("cube", map, &with_transform(&["size", "material", "shadows"]), pos)?;
    let size = size(&mut o, "size", 1.0)?;
    primitive(b, o, format!("cube:{size}"), None, || Mesh::cube(size))
}

/// An exact sphere, or one tessellated when the script gives `segments` or `rings`.
fn sphere(b: &mut Builder, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let allowed = with_transform(&["radius", "segments", "rings", "exact", "material", "shadows"]);
    let mut o = Options::new("sphere", map, &allowed, pos)?;
    let radius = size(&mut o, "radius", 0.5)?;
    if exact(&mut o, &["segments", "rings"])? {
        let quadric = Quadric::Sphere { radius };
        return primitive(b, o, format!("exact sphere:{radius}"), None, || Mesh::proxy(quadric));
    }
    let segments = o.count("segments", 3, MAX_TESSELLATION)?.unwrap_or(32);
    let rings = o.count("rings", 2, MAX_TESSELLATION)?.unwrap_or(16);
    let key = format!("sphere:{radius}:{segments}:{rings}");
    let curved = Curved::Sphere { radius, segments, rings };
    primitive(b, o, key, Some(curved), || Mesh::sphere(radius, segments, rings))
}

/// An exact cylinder, or one tessellated when the script gives `segments`.
fn cylinder(b: &mut Builder, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let allowed = with_transform(&["radius", "height", "segments", "exact", "material", "shadows"]);
    let mut o = Options::new("cylinder", map, &allowed, pos)?;
    let radius = size(&mut o, "radius", 0.5)?;
    let height = size(&mut o, "height", 1.0)?;
    if exact(&mut o, &["segments"])? {
        let quadric = Quadric::Cylinder { radius, height };
        let key = format!("exact cylinder:{radius}:{height}");
        return primitive(b, o, key, None, || Mesh::proxy(quadric));
    }
    let segments = o.count("segments", 3, MAX_TESSELLATION)?.unwrap_or(32);
    let key = format!("cylinder:{radius}:{height}:{segments}");
    let curved = Curved::Cylinder { radius, height, segments };
    primitive(b, o, key, Some(curved), || Mesh::cylinder(radius, height, segments))
}
