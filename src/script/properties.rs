//! Node properties: what `h.prop = value`, `h.prop`, constructor options and `h.key(..)`
//! all go through, so a value is checked the same way wherever it is given. Each property
//! is declared once, in [`PROPERTIES`]: its name, the nodes that have it, how its value is
//! checked, the tracks it writes (a property with tracks is keyable), and how it is read.
//! Registering the setters and getters, the light functions' options, the key traps and
//! the answers to misspelt names all read that table.

use glam::DVec3;
use rhai::{Dynamic, Engine, NativeCallContext};

use super::builder::{Builder, MaterialHandle, NodeHandle, Shared};
use super::names::did_you_mean;
use super::options::{in_range, value_to_color, value_to_number, value_to_scale, value_to_vec3};
use super::tracks::{Track, Value};
use super::values::{describe, runtime_error, Fallible, Rgb, Vec3};
use crate::numbers::{Decimal, MAX_FRAMES};
use crate::scene::{euler_degrees_from_quat, quat_from_direction, Rotation};
use crate::scene::{Animated, Interpolation, Keyable};
use crate::scene::{
    Camera, Light, LightParams, Node, NodeId, NodeKind, ShadowFilter, ShadowSettings, ATTENUATION,
    CLIP, MAX_COORDINATE,
};

/// One node property.
pub struct Property {
    pub name: &'static str,
    /// Which of the option lists it belongs to, in the order they are listed.
    pub group: Group,
    /// Whether a node of this kind has it.
    has: fn(&NodeKind) -> bool,
    /// How a value is checked and written.
    write: Write,
    /// Its value now: the value set, or at `time` inside `update` (keys included).
    read: fn(&Node, Option<f64>) -> Dynamic,
}

/// The groups a property is listed in (a light function's options list its own first).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// Position, rotation, scale, parent: every node's.
    Transform,
    /// An object's or a group's material and shadows.
    Node,
    /// A light's colours.
    LightColor,
    /// What a light of one type has of its own: direction, attenuation, its cone.
    LightOwn,
    /// A light's shadow settings (docs/scripting.md, "Shadows"); set, never keyed.
    Shadow,
    /// The camera's.
    Camera,
}

/// How a property's value is checked and written.
enum Write {
    /// Checked into a [`Value`] (with the property's name for its errors), then written to
    /// each of `tracks`, which makes it keyable.
    Checked { check: fn(&str, &Dynamic) -> Result<Value, String>, tracks: &'static [Track] },
    /// Checked and set on the camera (with the property's name for its errors), not keyed.
    Camera(fn(&str, &Dynamic, &mut Camera) -> Result<(), String>),
    /// Written as given (with the property's name for its errors), never keyed: a handle,
    /// a flag, a light's shadow setting.
    Unkeyed(fn(&mut Builder, NodeId, &str, &Dynamic) -> Result<(), String>),
}

/// The property whose keys may turn by their Euler angles (`"turns"`).
const ROTATION: &str = "rotation";

/// Every node property, in the order error messages list them.
pub const PROPERTIES: &[Property] = &[
    Property {
        name: "position",
        group: Group::Transform,
        has: every,
        write: Write::Checked { check: vector, tracks: &[Track::Position] },
        read: |n, t| vec3(now(&n.transform.position, t)),
    },
    Property {
        name: ROTATION,
        group: Group::Transform,
        has: every,
        write: Write::Checked { check: rotation, tracks: &[Track::Rotation] },
        read: |n, t| vec3(euler_degrees_from_quat(now(&n.transform.rotation, t).quat)),
    },
    Property {
        name: "scale",
        group: Group::Transform,
        has: every,
        write: Write::Checked { check: scale, tracks: &[Track::Scale] },
        read: |n, t| vec3(now(&n.transform.scale, t)),
    },
    Property {
        name: "parent",
        group: Group::Transform,
        has: every,
        write: Write::Unkeyed(set_parent),
        read: |n, _| n.parent.map_or(Dynamic::UNIT, |id| Dynamic::from(NodeHandle { id })),
    },
    Property {
        name: "material",
        group: Group::Node,
        has: |k| matches!(k, NodeKind::Object { .. }),
        write: Write::Unkeyed(set_material),
        read: |n, _| match &n.kind {
            NodeKind::Object { material, .. } => Dynamic::from(MaterialHandle { id: *material }),
            _ => Dynamic::UNIT,
        },
    },
    Property {
        name: "shadows",
        group: Group::Node,
        has: |k| matches!(k, NodeKind::Object { .. } | NodeKind::Group),
        write: Write::Unkeyed(|b, id, prop, value| {
            b.scene.nodes[id].casts_shadows = flag(prop, value)?;
            Ok(())
        }),
        read: |n, _| Dynamic::from(n.casts_shadows),
    },
    Property {
        name: "ambient",
        group: Group::LightColor,
        has: is_light,
        write: Write::Checked { check: color, tracks: &[Track::Ambient] },
        read: |n, t| light_color(n, t, |l| &l.ambient),
    },
    Property {
        name: "diffuse",
        group: Group::LightColor,
        has: is_light,
        write: Write::Checked { check: color, tracks: &[Track::Diffuse] },
        read: |n, t| light_color(n, t, |l| &l.diffuse),
    },
    Property {
        name: "specular",
        group: Group::LightColor,
        has: is_light,
        write: Write::Checked { check: color, tracks: &[Track::Specular] },
        read: |n, t| light_color(n, t, |l| &l.specular),
    },
    Property {
        name: "color",
        group: Group::LightColor,
        has: is_light,
        write: Write::Checked { check: color, tracks: &[Track::Diffuse, Track::Specular] },
        read: |n, t| light_color(n, t, |l| &l.diffuse),
    },
    Property {
        name: "direction",
        group: Group::LightOwn,
        has: |k| light_of(k).is_some_and(|l| !matches!(l.kind, LightParams::Point { .. })),
        write: Write::Checked { check: direction, tracks: &[Track::Rotation] },
        read: |n, t| vec3(now(&n.transform.rotation, t).quat * DVec3::NEG_Z),
    },
    Property {
        name: "attenuation",
        group: Group::LightOwn,
        has: |k| light_of(k).is_some_and(|l| !matches!(l.kind, LightParams::Directional)),
        write: Write::Checked { check: attenuation, tracks: &[Track::Attenuation] },
        read: |n, t| match light_of(&n.kind).map(|l| &l.kind) {
            Some(LightParams::Point { attenuation } | LightParams::Spot { attenuation, .. }) => {
                vec3(now(attenuation, t))
            }
            _ => Dynamic::UNIT,
        },
    },
    Property {
        name: "inner",
        group: Group::LightOwn,
        has: is_spot,
        write: Write::Checked { check: cone_angle, tracks: &[Track::Inner] },
        read: |n, t| match light_of(&n.kind).map(|l| &l.kind) {
            Some(LightParams::Spot { inner, .. }) => Dynamic::from(now(inner, t)),
            _ => Dynamic::UNIT,
        },
    },
    Property {
        name: "outer",
        group: Group::LightOwn,
        has: is_spot,
        write: Write::Checked { check: cone_angle, tracks: &[Track::Outer] },
        read: |n, t| match light_of(&n.kind).map(|l| &l.kind) {
            Some(LightParams::Spot { outer, .. }) => Dynamic::from(now(outer, t)),
            _ => Dynamic::UNIT,
        },
    },
    Property {
        name: "range",
        group: Group::LightOwn,
        has: |k| light_of(k).is_some_and(|l| !matches!(l.kind, LightParams::Directional)),
        write: Write::Unkeyed(|b, id, prop, value| {
            let range = light_range(prop, value)?;
            light_mut(b, id)?.range = range;
            Ok(())
        }),
        read: |n, _| light_of(&n.kind).and_then(|l| l.range).map_or(Dynamic::UNIT, Dynamic::from),
    },
    Property {
        name: "cast_shadows",
        group: Group::Shadow,
        has: is_light,
        write: Write::Unkeyed(|b, id, prop, value| {
            let casts = flag(prop, value)?;
            light_mut(b, id)?.cast_shadows = casts;
            Ok(())
        }),
        read: |n, _| light_of(&n.kind).map_or(Dynamic::UNIT, |l| Dynamic::from(l.cast_shadows)),
    },
    Property {
        name: "shadow_resolution",
        group: Group::Shadow,
        has: is_light,
        write: Write::Unkeyed(|b, id, prop, value| {
            let resolution = shadow_resolution(prop, value)?;
            light_mut(b, id)?.shadow.resolution = resolution;
            Ok(())
        }),
        read: |n, _| {
            light_of(&n.kind).map_or(Dynamic::UNIT, |l| Dynamic::from(l.shadow.resolution as i64))
        },
    },
    Property {
        name: "shadow_bias",
        group: Group::Shadow,
        has: is_light,
        write: Write::Unkeyed(|b, id, prop, value| {
            set_shadow_bias(prop, &mut light_mut(b, id)?.shadow, value)
        }),
        read: |n, _| light_of(&n.kind).map_or(Dynamic::UNIT, |l| shadow_bias(&l.shadow)),
    },
    Property {
        name: "shadow_filter",
        group: Group::Shadow,
        has: is_light,
        write: Write::Unkeyed(|b, id, prop, value| {
            let filter = shadow_filter(prop, value)?;
            light_mut(b, id)?.shadow.filter = filter;
            Ok(())
        }),
        read: |n, _| {
            light_of(&n.kind).map_or(Dynamic::UNIT, |l| Dynamic::from(l.shadow.filter.name()))
        },
    },
    Property {
        name: "target",
        group: Group::Camera,
        has: is_camera,
        write: Write::Checked { check: vector, tracks: &[Track::Target] },
        read: |n, t| match &n.kind {
            NodeKind::Camera(c) => c.target.as_ref().map_or(Dynamic::UNIT, |a| vec3(now(a, t))),
            _ => Dynamic::UNIT,
        },
    },
    Property {
        name: "up",
        group: Group::Camera,
        has: is_camera,
        write: Write::Camera(|prop, v, c| {
            c.up = up(prop, v)?;
            Ok(())
        }),
        read: |n, _| camera_of(n).map_or(Dynamic::UNIT, |c| vec3(c.up)),
    },
    Property {
        name: "fov",
        group: Group::Camera,
        has: is_camera,
        write: Write::Checked { check: fov, tracks: &[Track::Fov] },
        read: |n, t| camera_of(n).map_or(Dynamic::UNIT, |c| Dynamic::from(now(&c.fov, t))),
    },
    Property {
        name: "near",
        group: Group::Camera,
        has: is_camera,
        write: Write::Camera(|prop, v, c| {
            c.near = clip_plane(prop, v)?;
            Ok(())
        }),
        read: |n, _| camera_of(n).map_or(Dynamic::UNIT, |c| Dynamic::from(c.near)),
    },
    Property {
        name: "far",
        group: Group::Camera,
        has: is_camera,
        write: Write::Camera(|prop, v, c| {
            c.far = clip_plane(prop, v)?;
            Ok(())
        }),
        read: |n, _| camera_of(n).map_or(Dynamic::UNIT, |c| Dynamic::from(c.far)),
    },
];

impl Property {
    /// The tracks it writes: none where it cannot be keyed.
    pub fn tracks(&self) -> &'static [Track] {
        match self.write {
            Write::Checked { tracks, .. } => tracks,
            Write::Camera(_) | Write::Unkeyed(_) => &[],
        }
    }

    fn keyable(&self) -> bool {
        !self.tracks().is_empty()
    }
}

/// The property named `name`.
pub fn property(name: &str) -> Option<&'static Property> {
    PROPERTIES.iter().find(|p| p.name == name)
}

/// The names of `group` that a node of `kind` has, in the table's order.
pub fn names_of(kind: &NodeKind, group: Group) -> Vec<&'static str> {
    PROPERTIES.iter().filter(|p| p.group == group && (p.has)(kind)).map(|p| p.name).collect()
}

/// The transform's properties, which every node has and every constructor takes.
pub fn transform_names() -> Vec<&'static str> {
    names_of(&NodeKind::Group, Group::Transform)
}

/// The properties a node can be given (as options or by assignment).
pub fn settable(kind: &NodeKind) -> Vec<&'static str> {
    PROPERTIES.iter().filter(|p| (p.has)(kind)).map(|p| p.name).collect()
}

/// The properties of a node that can be keyed.
pub fn keyable(kind: &NodeKind) -> Vec<&'static str> {
    PROPERTIES.iter().filter(|p| p.keyable() && (p.has)(kind)).map(|p| p.name).collect()
}

/// The tracks a keyed property writes (`color`: two; `direction`: the rotation).
pub fn tracks_keyed_by(name: &str) -> &'static [Track] {
    property(name).map_or(&[], Property::tracks)
}

/// The property `name` of a node of `kind`, or the error that it has none: the closest
/// one it does, and all of them.
fn of_kind(kind: &NodeKind, name: &str) -> Result<&'static Property, String> {
    property(name).filter(|p| (p.has)(kind)).ok_or_else(|| {
        let all = settable(kind);
        format!(
            "{} has no property `{name}`{}; its properties are: {}",
            with_article(kind_name(kind)),
            did_you_mean(name, &all),
            all.join(", ")
        )
    })
}

fn kind_name(kind: &NodeKind) -> &'static str {
    match kind {
        NodeKind::Group => "group",
        NodeKind::Object { .. } => "object",
        NodeKind::Light(l) => l.type_name(),
        NodeKind::Camera(_) => "camera",
    }
}

/// "an object", "a spot_light".
fn with_article(name: &str) -> String {
    let vowel = name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {name}", if vowel { "an" } else { "a" })
}

/// Sets property `prop` of node `id` (no cross-property checks; see [`validate`]).
pub fn apply(b: &mut Builder, id: NodeId, prop: &str, value: &Dynamic) -> Result<(), String> {
    let property = of_kind(&b.scene.nodes[id].kind, prop)?;
    match property.write {
        Write::Unkeyed(set) => set(b, id, prop, value),
        Write::Checked { check, tracks } => {
            b.check_not_played(id, prop)?;
            let checked = check(prop, value)?;
            let in_update = b.updating.is_some();
            let node = &mut b.scene.nodes[id];
            for track in tracks {
                if in_update {
                    // Inside `update` a value set is the value of this frame, whatever the
                    // keys say.
                    track.drop_keys(node);
                }
                track.set(node, checked)?;
            }
            Ok(())
        }
        Write::Camera(set) => {
            b.check_not_played(id, prop)?;
            match &mut b.scene.nodes[id].kind {
                NodeKind::Camera(camera) => set(prop, value, camera),
                _ => Err(format!("`{prop}` belongs to the camera")),
            }
        }
    }
}

/// Checks that hold between properties: a spot's inner angle within its outer one, the
/// camera's near plane before its far plane.
pub fn validate(b: &Builder, id: NodeId) -> Result<(), String> {
    match &b.scene.nodes[id].kind {
        NodeKind::Light(Light { kind: LightParams::Spot { inner, outer, .. }, .. })
            if inner.base > outer.base =>
        {
            Err(format!(
                "inner ({}) is larger than outer ({}); the inner cone must lie within the outer \
                 one",
                inner.base, outer.base
            ))
        }
        NodeKind::Camera(camera) if camera.near >= camera.far => {
            Err(format!("near ({}) must be less than far ({})", camera.near, camera.far))
        }
        _ => Ok(()),
    }
}

/// The current value of a property: the value set, or inside `update` the value of the
/// frame (keys included).
pub fn get(b: &Builder, id: NodeId, prop: &str) -> Result<Dynamic, String> {
    let node = &b.scene.nodes[id];
    Ok((of_kind(&node.kind, prop)?.read)(node, b.updating))
}

/// Adds a key: property `prop` takes `value` at `time` (seconds).
pub fn key(
    b: &mut Builder,
    id: NodeId,
    prop: &str,
    time: f64,
    value: &Dynamic,
    interpolation: Interpolation,
) -> Result<(), String> {
    let property = check_key(b, id, prop, time, interpolation)?;
    b.check_not_played(id, prop)?;
    let Write::Checked { check, tracks } = property.write else {
        return Err(format!("internal: `{prop}` has no tracks to key"));
    };
    let checked = check(prop, value)?;
    let node = &mut b.scene.nodes[id];
    for track in tracks {
        track.key(node, time, checked, interpolation)?;
    }
    Ok(())
}

/// Property `prop` of node `id`, when it may be keyed at `time` with `interpolation`.
fn check_key(
    b: &Builder,
    id: NodeId,
    prop: &str,
    time: f64,
    interpolation: Interpolation,
) -> Result<&'static Property, String> {
    if b.updating.is_some() {
        return Err("keys cannot be added inside update(); key properties when the script \
                    runs, or set their value for the frame (`h.position = ..`)"
            .into());
    }
    let kind = &b.scene.nodes[id].kind;
    let Some(property) = property(prop).filter(|p| p.keyable() && (p.has)(kind)) else {
        return Err(format!(
            "`{prop}` of {} cannot be keyed{}; its keyable properties are: {}",
            with_article(kind_name(kind)),
            did_you_mean(prop, &keyable(kind)),
            keyable(kind).join(", ")
        ));
    };
    if interpolation == Interpolation::Turns && prop != ROTATION {
        return Err(format!(
            "\"turns\" follows the Euler angles of `{ROTATION}` keys; `{prop}` keys take \
             \"linear\", \"step\" or \"smooth\""
        ));
    }
    if !time.is_finite() {
        return Err(format!("the key time ({time}) must be a finite number of seconds"));
    }
    let fps = b.scene.settings.fps;
    let reach = MAX_FRAMES as f64 / fps;
    if (time * fps).abs() >= MAX_FRAMES as f64 {
        return Err(format!(
            "the key time ({time} s) would be frame {} at {fps} fps, beyond the {MAX_FRAMES} \
             frames a scene may have; at this rate key times lie within ±{reach} s",
            (time * fps).floor()
        ));
    }
    Ok(property)
}

/// Registers `h.prop = value` and `h.prop` for every node property, and the same for
/// materials (in material_api).
pub fn register(engine: &mut Engine, builder: &Shared) {
    engine.register_type_with_name::<NodeHandle>("Node");
    for property in PROPERTIES {
        let prop = property.name;
        let b = builder.clone();
        engine.register_fn(
            format!("set${prop}"),
            move |ctx: NativeCallContext, h: &mut NodeHandle, value: Dynamic| -> Fallible<()> {
                let mut b = b.borrow_mut();
                let name = b.scene.nodes[h.id].name.clone();
                apply(&mut b, h.id, prop, &value)
                    .and_then(|()| validate(&b, h.id))
                    .map_err(|m| runtime_error(ctx.call_position(), format!("{name}: {m}")))
            },
        );
        let b = builder.clone();
        engine.register_fn(
            format!("get${prop}"),
            move |ctx: NativeCallContext, h: &mut NodeHandle| -> Fallible<Dynamic> {
                let b = b.borrow();
                let name = b.scene.nodes[h.id].name.clone();
                get(&b, h.id, prop)
                    .map_err(|m| runtime_error(ctx.call_position(), format!("{name}: {m}")))
            },
        );
    }
    let b = builder.clone();
    engine.register_fn("to_string", move |h: &mut NodeHandle| b.borrow().describe(h.id));
    let b = builder.clone();
    engine.register_fn("to_debug", move |h: &mut NodeHandle| b.borrow().describe(h.id));
    engine.register_fn("==", |a: NodeHandle, b: NodeHandle| a == b);
}

// Which nodes have a property.

fn every(_: &NodeKind) -> bool {
    true
}

fn is_light(kind: &NodeKind) -> bool {
    matches!(kind, NodeKind::Light(_))
}

fn is_spot(kind: &NodeKind) -> bool {
    light_of(kind).is_some_and(|l| matches!(l.kind, LightParams::Spot { .. }))
}

fn is_camera(kind: &NodeKind) -> bool {
    matches!(kind, NodeKind::Camera(_))
}

fn light_of(kind: &NodeKind) -> Option<&Light> {
    match kind {
        NodeKind::Light(l) => Some(l),
        _ => None,
    }
}

fn camera_of(node: &Node) -> Option<&Camera> {
    match &node.kind {
        NodeKind::Camera(c) => Some(c),
        _ => None,
    }
}

fn light_mut(b: &mut Builder, id: NodeId) -> Result<&mut Light, String> {
    match &mut b.scene.nodes[id].kind {
        NodeKind::Light(l) => Ok(l),
        _ => Err("not a light".into()),
    }
}

// Reading values.

/// A value's value at `time`, or the value set when there is no time.
fn now<T: Keyable>(a: &Animated<T>, time: Option<f64>) -> T {
    time.map_or(a.base, |t| a.at(t))
}

fn vec3(v: DVec3) -> Dynamic {
    Dynamic::from(Vec3(v))
}

fn light_color(node: &Node, time: Option<f64>, of: fn(&Light) -> &Animated<DVec3>) -> Dynamic {
    light_of(&node.kind).map_or(Dynamic::UNIT, |l| Dynamic::from(Rgb(now(of(l), time))))
}

fn shadow_bias(shadow: &ShadowSettings) -> Dynamic {
    let mut map = rhai::Map::new();
    map.insert("constant".into(), Dynamic::from(shadow.constant_bias));
    map.insert("slope".into(), Dynamic::from(shadow.slope()));
    Dynamic::from(map)
}

// Checking values; each error names the property (`prop`).

fn vector(prop: &str, value: &Dynamic) -> Result<Value, String> {
    value_to_vec3(value).map(Value::Vector).map_err(|m| format!("`{prop}` {m}"))
}

fn rotation(prop: &str, value: &Dynamic) -> Result<Value, String> {
    let degrees = value_to_vec3(value).map_err(|m| format!("`{prop}` {m}"))?;
    Ok(Value::Rotation(Rotation::from_euler_degrees(degrees)))
}

fn scale(prop: &str, value: &Dynamic) -> Result<Value, String> {
    value_to_scale(value).map(Value::Vector).map_err(|m| format!("`{prop}` {m}"))
}

fn color(prop: &str, value: &Dynamic) -> Result<Value, String> {
    value_to_color(value).map(Value::Vector).map_err(|m| format!("`{prop}` {m}"))
}

fn direction(prop: &str, value: &Dynamic) -> Result<Value, String> {
    let d = value_to_vec3(value).map_err(|m| format!("`{prop}` {m}"))?;
    if d.length_squared() == 0.0 || !d.normalize().is_finite() {
        return Err(format!("`{prop}` is the zero vector; a light must point somewhere"));
    }
    Ok(Value::Rotation(Rotation::from_quat(quat_from_direction(d))))
}

fn up(prop: &str, value: &Dynamic) -> Result<DVec3, String> {
    let d = value_to_vec3(value).map_err(|m| format!("`{prop}` {m}"))?;
    if d.length_squared() == 0.0 {
        return Err(format!("`{prop}` is the zero vector"));
    }
    Ok(d)
}

fn attenuation(prop: &str, value: &Dynamic) -> Result<Value, String> {
    let a = value_to_vec3(value).map_err(|m| format!("`{prop}` {m}"))?;
    check_attenuation(a)?;
    Ok(Value::Vector(a))
}

fn cone_angle(prop: &str, value: &Dynamic) -> Result<Value, String> {
    let n = value_to_number(value).map_err(|m| format!("`{prop}` {m}"))?;
    in_range(prop, n, Decimal::new(0.0, 90.0))
        .map_err(|m| format!("{m} (degrees, a half-angle of the cone)"))?;
    Ok(Value::Number(n))
}

fn fov(prop: &str, value: &Dynamic) -> Result<Value, String> {
    let n = value_to_number(value).map_err(|m| format!("`{prop}` {m}"))?;
    if !(n > 0.0 && n < 180.0) {
        return Err(format!("`{prop}` ({n}) must be between 0 and 180 degrees"));
    }
    Ok(Value::Number(n))
}

fn clip_plane(prop: &str, value: &Dynamic) -> Result<f64, String> {
    let n = value_to_number(value).map_err(|m| format!("`{prop}` {m}"))?;
    in_range(prop, n, CLIP)?;
    Ok(n)
}

/// A light's range: a distance above 0, or `()` for none (it reaches everywhere).
fn light_range(prop: &str, value: &Dynamic) -> Result<Option<f64>, String> {
    if value.is_unit() {
        return Ok(None);
    }
    let n = value_to_number(value).map_err(|m| format!("`{prop}` {m}"))?;
    in_range(prop, n, Decimal::above(0.0, MAX_COORDINATE))?;
    Ok(Some(n))
}

fn flag(prop: &str, value: &Dynamic) -> Result<bool, String> {
    value.as_bool().map_err(|_| format!("`{prop}` must be true or false, not {}", describe(value)))
}

/// `(kc, kl, kq)`: each finite and `>= 0`, and `kc > 0` so that `a = 1 / (kc + kl d + kq d^2)`
/// is finite everywhere, at the light's position too.
pub fn check_attenuation(a: DVec3) -> Result<(), String> {
    let shown = format!("vec3({}, {}, {})", a.x, a.y, a.z);
    if a.min_element() < 0.0 {
        return Err(format!(
            "attenuation {shown} has a negative term; kc, kl and kq must each be >= 0"
        ));
    }
    if a.max_element() > ATTENUATION.max {
        return Err(format!(
            "attenuation {shown} has a term above {:e}; kc, kl and kq must each be {}",
            ATTENUATION.max,
            ATTENUATION.range()
        ));
    }
    if a.x <= 0.0 || (a.x as f32) <= 0.0 {
        return Err(format!(
            "attenuation {shown} has kc = 0, so the light would be infinitely bright at its \
             position; use kc > 0 (1 is usual)"
        ));
    }
    Ok(())
}

// The properties written as given.

fn set_parent(b: &mut Builder, id: NodeId, prop: &str, value: &Dynamic) -> Result<(), String> {
    let parent = match value.clone().try_cast::<NodeHandle>() {
        Some(h) => Some(h.id),
        None if value.is_unit() => None,
        None => {
            return Err(format!(
                "`{prop}` must be a handle returned by an object, group, light or camera \
                 function"
            ))
        }
    };
    b.set_parent(id, parent)
}

fn set_material(b: &mut Builder, id: NodeId, prop: &str, value: &Dynamic) -> Result<(), String> {
    let Some(m) = value.clone().try_cast::<MaterialHandle>() else {
        return Err(format!("`{prop}` must be a handle returned by material(#{{..}})"));
    };
    if let NodeKind::Object { material, .. } = &mut b.scene.nodes[id].kind {
        *material = m.id;
    }
    Ok(())
}

fn shadow_resolution(prop: &str, value: &Dynamic) -> Result<u32, String> {
    let (min, max) = (ShadowSettings::MIN_RESOLUTION, ShadowSettings::MAX_RESOLUTION);
    let n = value_to_number(value).map_err(|m| format!("`{prop}` {m}"))?;
    if n.fract() != 0.0 || n < min as f64 || n > max as f64 {
        return Err(format!(
            "`{prop}` ({n}) must be a whole number of texels from {min} to {max} \
             (each side of the light's map)"
        ));
    }
    Ok(n as u32)
}

fn set_shadow_bias(prop: &str, shadow: &mut ShadowSettings, value: &Dynamic) -> Result<(), String> {
    let bias = |key: &str, v: &Dynamic| -> Result<f64, String> {
        let n = value_to_number(v).map_err(|m| format!("`{prop}` {key} {m}"))?;
        in_range(prop, n, Decimal::new(0.0, ShadowSettings::MAX_BIAS))
            .map_err(|m| format!("{m} (texels of the shadow map)"))?;
        Ok(n)
    };
    let Some(map) = value.read_lock::<rhai::Map>() else {
        shadow.constant_bias = bias("", value).map_err(|m| m.replace("  ", " "))?;
        return Ok(());
    };
    for (key, v) in map.iter() {
        match key.as_str() {
            "constant" => shadow.constant_bias = bias("constant", v)?,
            "slope" => shadow.slope_bias = Some(bias("slope", v)?),
            other => {
                return Err(format!(
                    "`{prop}` has no `{other}`; give #{{ constant: .., slope: .. }} \
                     (texels) or one number (the constant bias)"
                ))
            }
        }
    }
    Ok(())
}

fn shadow_filter(prop: &str, value: &Dynamic) -> Result<ShadowFilter, String> {
    let name = value
        .clone()
        .into_string()
        .map_err(|_| format!("`{prop}` must be \"hard\" or \"pcf\", not {}", describe(value)))?;
    ShadowFilter::parse(&name)
        .ok_or_else(|| format!("`{prop}` \"{name}\" is not a filter; use \"hard\" or \"pcf\""))
}
