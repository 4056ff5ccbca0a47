//! `directional_light`, `point_light`, `spot_light`.

use glam::DVec3;
use rhai::{Engine, Map, NativeCallContext, Position};

use super::builder::{Builder, NodeHandle, Shared};
use super::options::Options;
use super::properties::{names_of, Group};
use super::scene_api::apply_remaining;
use super::values::Fallible;
use crate::scene::Animated;
use crate::scene::{quat_from_direction, Rotation};
use crate::scene::{Light, LightParams, NodeKind};

/// Defaults: white diffuse and specular, no ambient, pointing straight down, attenuation
/// (1, 0, 0) (none), a spot cone of 20 to 30 degrees.
fn light(b: &mut Builder, func: &'static str, map: Map, pos: Position) -> Fallible<NodeHandle> {
    let kind = match func {
        "directional_light" => LightParams::Directional,
        "point_light" => {
            LightParams::Point { attenuation: Animated::new(DVec3::new(1.0, 0.0, 0.0)) }
        }
        _ => LightParams::Spot {
            attenuation: Animated::new(DVec3::new(1.0, 0.0, 0.0)),
            inner: Animated::new(20.0),
            outer: Animated::new(30.0),
        },
    };
    let directed = !matches!(kind, LightParams::Point { .. });
    // Its own properties first, then its colours, its shadow settings and the transform.
    let node = NodeKind::Light(Light::new(kind));
    let mut allowed = names_of(&node, Group::LightOwn);
    for group in [Group::LightColor, Group::Shadow, Group::Transform] {
        allowed.extend(names_of(&node, group));
    }
    let o = Options::new(func, map, &allowed, pos)?;
    if o.has("direction") && o.has("rotation") {
        return Err(o.error("give `direction` or `rotation`, not both (both set the orientation)"));
    }
    if o.has("color") && (o.has("diffuse") || o.has("specular")) {
        return Err(o.error("`color` sets diffuse and specular; give it or them, not both"));
    }
    let id = b.add_node(func, pos, node);
    if directed {
        b.scene.nodes[id].transform.rotation.base =
            Rotation::from_quat(quat_from_direction(DVec3::NEG_Y));
    }
    apply_remaining(b, id, o)?;
    Ok(NodeHandle { id })
}

pub fn register(engine: &mut Engine, builder: &Shared) {
    for func in ["directional_light", "point_light", "spot_light"] {
        let b = builder.clone();
        engine.register_fn(func, move |ctx: NativeCallContext, map: Map| {
            light(&mut b.borrow_mut(), func, map, ctx.call_position())
        });
    }
}
