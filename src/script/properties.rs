//! Node properties: what `h.prop = value`, `h.prop`, constructor options and `h.key(..)`
//! all go through, so a value is checked the same way wherever it is given.

use glam::DVec3;
use rhai::{Dynamic, Engine, NativeCallContext};

use super::builder::{Builder, MaterialHandle, NodeHandle, Shared};
use super::names::did_you_mean;
use super::options::{in_range, value_to_color, value_to_number, value_to_scale, value_to_vec3};
use super::values::{describe, runtime_error, Fallible};
use crate::numbers::{Decimal, MAX_FRAMES};
use crate::scene::keys::{Animated, Interpolation};
use crate::scene::transform::{euler_degrees_from_quat, quat_from_direction, Rotation};
use crate::scene::{
    Camera, Light, LightParams, NodeId, NodeKind, ShadowFilter, ShadowSettings, ATTENUATION, CLIP,
};

pub const TRANSFORM: &[&str] = &["position", "rotation", "scale", "parent"];
/// Every light's shadow settings (docs/scripting.md, "Shadows"); set, never keyed.
pub const SHADOW: &[&str] = &["cast_shadows", "shadow_resolution", "shadow_bias", "shadow_filter"];
const LIGHT_COLORS: &[&str] = &["ambient", "diffuse", "specular", "color"];
/// Every settable node property, for registering `h.prop = value`.
const ALL: &[&str] = &[
    "position",
    "rotation",
    "scale",
    "parent",
    "material",
    "ambient",
    "diffuse",
    "specular",
    "color",
    "direction",
    "attenuation",
    "inner",
    "outer",
    "target",
    "up",
    "fov",
    "near",
    "far",
    "cast_shadows",
    "shadow_resolution",
    "shadow_bias",
    "shadow_filter",
    "shadows",
];

/// A light's own properties, every one of them settable and keyable (the shadow settings,
/// [`SHADOW`], are settable only).
fn light_properties(light: &Light) -> Vec<&'static str> {
    let mut props = LIGHT_COLORS.to_vec();
    props.extend_from_slice(match light.kind {
        LightParams::Directional => &["direction"],
        LightParams::Point { .. } => &["attenuation"],
        LightParams::Spot { .. } => &["direction", "attenuation", "inner", "outer"],
    });
    props
}

/// The properties a node can be given (as options or by assignment).
pub fn settable(kind: &NodeKind) -> Vec<&'static str> {
    let mut props = TRANSFORM.to_vec();
    match kind {
        NodeKind::Group => props.push("shadows"),
        NodeKind::Object { .. } => props.extend(["material", "shadows"]),
        NodeKind::Light(light) => {
            props.extend(light_properties(light));
            props.extend(SHADOW);
        }
        NodeKind::Camera(_) => props.extend(["target", "up", "fov", "near", "far"]),
    }
    props
}

/// The properties of a node that can be keyed.
pub fn keyable(kind: &NodeKind) -> Vec<&'static str> {
    let mut props = vec!["position", "rotation", "scale"];
    match kind {
        NodeKind::Light(light) => props.extend(light_properties(light)),
        NodeKind::Camera(_) => props.extend(["fov", "target"]),
        NodeKind::Group | NodeKind::Object { .. } => {}
    }
    props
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

/// The error for a property node kind `kind` does not have: the closest one it does, and
/// all of them.
fn no_property(kind: &NodeKind, prop: &str) -> String {
    format!(
        "{} has no property `{prop}`{}; its properties are: {}",
        with_article(kind_name(kind)),
        did_you_mean(prop, &settable(kind)),
        settable(kind).join(", ")
    )
}

/// A property value, checked.
enum Value {
    Vector(DVec3),
    Rotation(Rotation),
    Number(f64),
}

/// Checks `value` for property `prop` of a node of `kind`.
fn parse(kind: &NodeKind, prop: &str, value: &Dynamic) -> Result<Value, String> {
    let what = |m: String| format!("`{prop}` {m}");
    Ok(match prop {
        "position" => Value::Vector(value_to_vec3(value).map_err(what)?),
        "rotation" => {
            Value::Rotation(Rotation::from_euler_degrees(value_to_vec3(value).map_err(what)?))
        }
        "scale" => Value::Vector(value_to_scale(value).map_err(what)?),
        "ambient" | "diffuse" | "specular" | "color" => {
            Value::Vector(value_to_color(value).map_err(what)?)
        }
        "direction" => {
            let d = value_to_vec3(value).map_err(what)?;
            if d.length_squared() == 0.0 || !d.normalize().is_finite() {
                return Err("`direction` is the zero vector; a light must point somewhere".into());
            }
            Value::Rotation(Rotation::from_quat(quat_from_direction(d)))
        }
        "up" => {
            let d = value_to_vec3(value).map_err(what)?;
            if d.length_squared() == 0.0 {
                return Err("`up` is the zero vector".into());
            }
            Value::Vector(d)
        }
        "target" => Value::Vector(value_to_vec3(value).map_err(what)?),
        "attenuation" => {
            let a = value_to_vec3(value).map_err(what)?;
            check_attenuation(a)?;
            Value::Vector(a)
        }
        "inner" | "outer" => {
            let n = value_to_number(value).map_err(what)?;
            in_range(prop, n, Decimal::new(0.0, 90.0))
                .map_err(|m| format!("{m} (degrees, a half-angle of the cone)"))?;
            Value::Number(n)
        }
        "fov" => {
            let n = value_to_number(value).map_err(what)?;
            if !(n > 0.0 && n < 180.0) {
                return Err(format!("`fov` ({n}) must be between 0 and 180 degrees"));
            }
            Value::Number(n)
        }
        "near" | "far" => {
            let n = value_to_number(value).map_err(what)?;
            in_range(prop, n, CLIP)?;
            Value::Number(n)
        }
        other => return Err(no_property(kind, other)),
    })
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

fn light_mut(kind: &mut NodeKind) -> Option<&mut Light> {
    match kind {
        NodeKind::Light(l) => Some(l),
        _ => None,
    }
}

/// Sets property `prop` of node `id` (no cross-property checks; see [`validate`]).
pub fn apply(b: &mut Builder, id: NodeId, prop: &str, value: &Dynamic) -> Result<(), String> {
    let kind = &b.scene.nodes[id].kind;
    if !settable(kind).contains(&prop) {
        return Err(no_property(kind, prop));
    }
    if let Some(done) = apply_unkeyed(b, id, prop, value) {
        return done;
    }
    b.check_not_played(id, prop)?;
    let parsed = parse(&b.scene.nodes[id].kind, prop, value)?;
    let in_update = b.updating.is_some();
    let node = &mut b.scene.nodes[id];
    if in_update {
        // Inside `update` a value set is the value of this frame, whatever the keys say.
        drop_keys(node, prop);
    }
    match (prop, parsed) {
        ("position", Value::Vector(v)) => node.transform.position.base = v,
        ("scale", Value::Vector(v)) => node.transform.scale.base = v,
        ("rotation" | "direction", Value::Rotation(q)) => node.transform.rotation.base = q,
        (
            light_prop @ ("ambient" | "diffuse" | "specular" | "color" | "attenuation" | "inner"
            | "outer"),
            value,
        ) => {
            let light = light_mut(&mut node.kind).ok_or("not a light")?;
            set_light(light, light_prop, value)?;
        }
        (camera_prop, value) => {
            let NodeKind::Camera(camera) = &mut node.kind else {
                return Err(format!("`{camera_prop}` belongs to the camera"));
            };
            set_camera(camera, camera_prop, value)?;
        }
    }
    Ok(())
}

/// Sets a property that has no keys (`parent`, `shadows`, a light's shadow settings,
/// `material`); `None` for a property that has keys.
fn apply_unkeyed(
    b: &mut Builder,
    id: NodeId,
    prop: &str,
    value: &Dynamic,
) -> Option<Result<(), String>> {
    let done = match prop {
        "parent" => {
            let parent = if value.is_unit() {
                None
            } else {
                match value.clone().try_cast::<NodeHandle>() {
                    Some(h) => Some(h.id),
                    None => {
                        return Some(Err(
                            "`parent` must be a handle returned by an object, group, \
                                         light or camera function"
                                .into(),
                        ))
                    }
                }
            };
            b.set_parent(id, parent)
        }
        "shadows" => value
            .as_bool()
            .map(|casts| b.scene.nodes[id].casts_shadows = casts)
            .map_err(|_| format!("`shadows` must be true or false, not {}", describe(value))),
        "cast_shadows" | "shadow_resolution" | "shadow_bias" | "shadow_filter" => {
            match light_mut(&mut b.scene.nodes[id].kind) {
                Some(light) => set_shadow(light, prop, value),
                None => Err("not a light".into()),
            }
        }
        "material" => match value.clone().try_cast::<MaterialHandle>() {
            Some(m) => {
                if let NodeKind::Object { material, .. } = &mut b.scene.nodes[id].kind {
                    *material = m.id;
                }
                Ok(())
            }
            None => Err("`material` must be a handle returned by material(#{..})".into()),
        },
        _ => return None,
    };
    Some(done)
}

/// Sets one of a light's keyed values: a colour, the attenuation, a cone angle.
fn set_light(light: &mut Light, prop: &str, value: Value) -> Result<(), String> {
    match (prop, value) {
        ("ambient", Value::Vector(c)) => light.ambient.base = c,
        ("diffuse", Value::Vector(c)) => light.diffuse.base = c,
        ("specular", Value::Vector(c)) => light.specular.base = c,
        ("color", Value::Vector(c)) => {
            light.diffuse.base = c;
            light.specular.base = c;
        }
        ("attenuation", Value::Vector(a)) => match &mut light.kind {
            LightParams::Point { attenuation } | LightParams::Spot { attenuation, .. } => {
                attenuation.base = a
            }
            LightParams::Directional => {
                return Err("only point and spot lights have attenuation".into())
            }
        },
        (angle @ ("inner" | "outer"), Value::Number(n)) => match &mut light.kind {
            LightParams::Spot { inner, outer, .. } => {
                if angle == "inner" {
                    inner.base = n
                } else {
                    outer.base = n
                }
            }
            _ => return Err("only spot lights have a cone".into()),
        },
        _ => return Err(format!("internal: unexpected value for `{prop}`")),
    }
    Ok(())
}

/// Sets one of the camera's values.
fn set_camera(camera: &mut Camera, prop: &str, value: Value) -> Result<(), String> {
    match (prop, value) {
        ("target", Value::Vector(t)) => match &mut camera.target {
            Some(target) => target.base = t,
            None => camera.target = Some(Animated::new(t)),
        },
        ("up", Value::Vector(u)) => camera.up = u,
        ("fov", Value::Number(n)) => camera.fov.base = n,
        ("near", Value::Number(n)) => camera.near = n,
        ("far", Value::Number(n)) => camera.far = n,
        _ => return Err(format!("internal: unexpected value for `{prop}`")),
    }
    Ok(())
}

/// Sets one of a light's shadow settings ([`SHADOW`]).
fn set_shadow(light: &mut Light, prop: &str, value: &Dynamic) -> Result<(), String> {
    let shadow = &mut light.shadow;
    match prop {
        "cast_shadows" => {
            light.cast_shadows = value.as_bool().map_err(|_| {
                format!("`cast_shadows` must be true or false, not {}", describe(value))
            })?
        }
        "shadow_resolution" => {
            let (min, max) = (ShadowSettings::MIN_RESOLUTION, ShadowSettings::MAX_RESOLUTION);
            let n = value_to_number(value).map_err(|m| format!("`shadow_resolution` {m}"))?;
            if n.fract() != 0.0 || n < min as f64 || n > max as f64 {
                return Err(format!(
                    "`shadow_resolution` ({n}) must be a whole number of texels from {min} to \
                     {max} (each side of the light's map)"
                ));
            }
            shadow.resolution = n as u32;
        }
        "shadow_bias" => {
            let bias = |key: &str, v: &Dynamic| -> Result<f64, String> {
                let n = value_to_number(v).map_err(|m| format!("`shadow_bias` {key} {m}"))?;
                in_range("shadow_bias", n, Decimal::new(0.0, ShadowSettings::MAX_BIAS))
                    .map_err(|m| format!("{m} (texels of the shadow map)"))?;
                Ok(n)
            };
            if let Some(map) = value.read_lock::<rhai::Map>() {
                for (key, v) in map.iter() {
                    match key.as_str() {
                        "constant" => shadow.constant_bias = bias("constant", v)?,
                        "slope" => shadow.slope_bias = Some(bias("slope", v)?),
                        other => {
                            return Err(format!(
                            "`shadow_bias` has no `{other}`; give #{{ constant: .., slope: .. }} \
                                 (texels) or one number (the constant bias)"
                        ))
                        }
                    }
                }
            } else {
                shadow.constant_bias = bias("", value).map_err(|m| m.replace("  ", " "))?;
            }
        }
        _ => {
            let name = value.clone().into_string().map_err(|_| {
                format!("`shadow_filter` must be \"hard\" or \"pcf\", not {}", describe(value))
            })?;
            shadow.filter = match name.as_str() {
                "hard" => ShadowFilter::Hard,
                "pcf" => ShadowFilter::Pcf,
                other => {
                    return Err(format!(
                        "`shadow_filter` \"{other}\" is not a filter; use \"hard\" or \"pcf\""
                    ))
                }
            };
        }
    }
    Ok(())
}

/// Removes the keys of `prop` on `node` (the node is a copy made for one frame's `update`).
fn drop_keys(node: &mut crate::scene::Node, prop: &str) {
    let t = &mut node.transform;
    match prop {
        "position" => t.position.track = Default::default(),
        "scale" => t.scale.track = Default::default(),
        "rotation" | "direction" => t.rotation.track = Default::default(),
        _ => {}
    }
    match &mut node.kind {
        NodeKind::Light(light) => {
            match prop {
                "ambient" => light.ambient.track = Default::default(),
                "diffuse" => light.diffuse.track = Default::default(),
                "specular" => light.specular.track = Default::default(),
                "color" => {
                    light.diffuse.track = Default::default();
                    light.specular.track = Default::default();
                }
                _ => {}
            }
            match (&mut light.kind, prop) {
                (
                    LightParams::Point { attenuation } | LightParams::Spot { attenuation, .. },
                    "attenuation",
                ) => attenuation.track = Default::default(),
                (LightParams::Spot { inner, .. }, "inner") => inner.track = Default::default(),
                (LightParams::Spot { outer, .. }, "outer") => outer.track = Default::default(),
                _ => {}
            }
        }
        NodeKind::Camera(camera) => match prop {
            "fov" => camera.fov.track = Default::default(),
            "target" => {
                if let Some(target) = &mut camera.target {
                    target.track = Default::default()
                }
            }
            _ => {}
        },
        NodeKind::Group | NodeKind::Object { .. } => {}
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
    use super::values::{Rgb, Vec3};
    let node = &b.scene.nodes[id];
    let t = &node.transform;
    let light = match &node.kind {
        NodeKind::Light(l) => Some(l),
        _ => None,
    };
    let time = b.updating;
    Ok(match (prop, light, &node.kind) {
        ("position", ..) => Dynamic::from(Vec3(now(&t.position, time))),
        ("rotation", ..) => {
            Dynamic::from(Vec3(euler_degrees_from_quat(now(&t.rotation, time).quat)))
        }
        ("scale", ..) => Dynamic::from(Vec3(now(&t.scale, time))),
        ("parent", ..) => match node.parent {
            Some(p) => Dynamic::from(NodeHandle { id: p }),
            None => Dynamic::UNIT,
        },
        ("material", _, NodeKind::Object { material, .. }) => {
            Dynamic::from(MaterialHandle { id: *material })
        }
        ("shadows", _, NodeKind::Object { .. } | NodeKind::Group) => {
            Dynamic::from(node.casts_shadows)
        }
        ("cast_shadows", Some(l), _) => Dynamic::from(l.cast_shadows),
        ("shadow_resolution", Some(l), _) => Dynamic::from(l.shadow.resolution as i64),
        ("shadow_bias", Some(l), _) => {
            let mut map = rhai::Map::new();
            map.insert("constant".into(), Dynamic::from(l.shadow.constant_bias));
            map.insert("slope".into(), Dynamic::from(l.shadow.slope()));
            Dynamic::from(map)
        }
        ("shadow_filter", Some(l), _) => Dynamic::from(match l.shadow.filter {
            ShadowFilter::Hard => "hard",
            ShadowFilter::Pcf => "pcf",
        }),
        ("ambient", Some(l), _) => Dynamic::from(Rgb(now(&l.ambient, time))),
        ("diffuse" | "color", Some(l), _) => Dynamic::from(Rgb(now(&l.diffuse, time))),
        ("specular", Some(l), _) => Dynamic::from(Rgb(now(&l.specular, time))),
        ("direction", Some(_), _) => {
            Dynamic::from(Vec3(now(&t.rotation, time).quat * DVec3::NEG_Z))
        }
        ("attenuation", Some(l), _) => match &l.kind {
            LightParams::Point { attenuation } | LightParams::Spot { attenuation, .. } => {
                Dynamic::from(Vec3(now(attenuation, time)))
            }
            LightParams::Directional => return Err("a directional light has no attenuation".into()),
        },
        ("inner" | "outer", Some(l), _) => match &l.kind {
            LightParams::Spot { inner, outer, .. } => {
                Dynamic::from(now(if prop == "inner" { inner } else { outer }, time))
            }
            _ => return Err(format!("only spot lights have `{prop}`")),
        },
        (_, _, NodeKind::Camera(c)) => match prop {
            "fov" => Dynamic::from(now(&c.fov, time)),
            "near" => Dynamic::from(c.near),
            "far" => Dynamic::from(c.far),
            "up" => Dynamic::from(Vec3(c.up)),
            "target" => {
                c.target.as_ref().map_or(Dynamic::UNIT, |t| Dynamic::from(Vec3(now(t, time))))
            }
            _ => return Err(format!("the camera has no property `{prop}`")),
        },
        _ => return Err(no_property(&node.kind, prop)),
    })
}

/// A property's value at `time`, or the value set when there is no time.
fn now<T: crate::scene::keys::Keyable>(a: &Animated<T>, time: Option<f64>) -> T {
    time.map_or(a.base, |t| a.at(t))
}

/// Whether property `prop` of node `id` may be keyed at `time` with `interpolation`.
fn check_key(
    b: &Builder,
    id: NodeId,
    prop: &str,
    time: f64,
    interpolation: Interpolation,
) -> Result<(), String> {
    if b.updating.is_some() {
        return Err("keys cannot be added inside update(); key properties when the script \
                    runs, or set their value for the frame (`h.position = ..`)"
            .into());
    }
    let kind = &b.scene.nodes[id].kind;
    if !keyable(kind).contains(&prop) {
        return Err(format!(
            "`{prop}` of {} cannot be keyed{}; its keyable properties are: {}",
            with_article(kind_name(kind)),
            did_you_mean(prop, &keyable(kind)),
            keyable(kind).join(", ")
        ));
    }
    if interpolation == Interpolation::Turns && prop != "rotation" {
        return Err(format!(
            "\"turns\" follows the Euler angles of `rotation` keys; `{prop}` keys take \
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
    Ok(())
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
    check_key(b, id, prop, time, interpolation)?;
    b.check_not_played(id, prop)?;
    let kind = &b.scene.nodes[id].kind;
    let parsed = parse(kind, prop, value)?;
    let node = &mut b.scene.nodes[id];
    let t = &mut node.transform;
    match (prop, parsed) {
        ("position", Value::Vector(v)) => t.position.track.insert(time, v, interpolation),
        ("scale", Value::Vector(v)) => t.scale.track.insert(time, v, interpolation),
        ("rotation" | "direction", Value::Rotation(q)) => {
            t.rotation.track.insert(time, q, interpolation)
        }
        (_, value) => match (&mut node.kind, value) {
            (NodeKind::Light(light), Value::Vector(v)) => match prop {
                "ambient" => light.ambient.track.insert(time, v, interpolation),
                "diffuse" => light.diffuse.track.insert(time, v, interpolation),
                "specular" => light.specular.track.insert(time, v, interpolation),
                "color" => {
                    light.diffuse.track.insert(time, v, interpolation);
                    light.specular.track.insert(time, v, interpolation);
                }
                _ => match &mut light.kind {
                    LightParams::Point { attenuation } | LightParams::Spot { attenuation, .. } => {
                        attenuation.track.insert(time, v, interpolation)
                    }
                    LightParams::Directional => {}
                },
            },
            (NodeKind::Light(light), Value::Number(n)) => {
                if let LightParams::Spot { inner, outer, .. } = &mut light.kind {
                    let angle = if prop == "inner" { inner } else { outer };
                    angle.track.insert(time, n, interpolation);
                }
            }
            (NodeKind::Camera(camera), Value::Number(n)) => {
                camera.fov.track.insert(time, n, interpolation)
            }
            (NodeKind::Camera(camera), Value::Vector(v)) => camera
                .target
                .get_or_insert_with(|| Animated::new(v))
                .track
                .insert(time, v, interpolation),
            _ => return Err(format!("internal: unexpected key value for `{prop}`")),
        },
    }
    Ok(())
}

/// Registers `h.prop = value` and `h.prop` for every node property, and the same for
/// materials (in material_api).
pub fn register(engine: &mut Engine, builder: &Shared) {
    engine.register_type_with_name::<NodeHandle>("Node");
    for &prop in ALL {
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
