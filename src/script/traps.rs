//! Keys that do not do what they look like they do, found once the script has run (a
//! segment exists only when both of its keys do): rotation keys whose written turns the
//! shortest arc loses, an interpolation given to a track's last key, where it governs no
//! segment, and a single key that silently replaces the value the node was made with.
//! Each is a warning at the key's `file:line:col`, saying what to write instead.

use std::collections::HashMap;

use crate::scene::keys::{Animated, Interpolation, Keyable};
use crate::scene::light::LightParams;
use crate::scene::transform::{lost_turns, LostTurn};
use crate::scene::{NodeId, NodeKind, Scene};
use crate::SourceLoc;

/// Where each key was added: by node, track and time (its bits), the key's place and the
/// property as the script wrote it (`color` keys two tracks, `direction` the rotation).
#[derive(Default)]
pub struct KeySites {
    sites: HashMap<(NodeId, &'static str, u64), (SourceLoc, String)>,
}

impl KeySites {
    pub fn add(&mut self, node: NodeId, prop: &str, time: f64, site: SourceLoc) {
        for &track in tracks_keyed_by(prop) {
            self.sites.insert((node, track, time.to_bits()), (site.clone(), prop.to_string()));
        }
    }

    fn get(&self, node: NodeId, track: &'static str, time: f64) -> Option<&(SourceLoc, String)> {
        self.sites.get(&(node, track, time.to_bits()))
    }
}

/// The tracks a keyed property writes.
fn tracks_keyed_by(prop: &str) -> &'static [&'static str] {
    match prop {
        "color" => &["diffuse", "specular"],
        "direction" | "rotation" => &["rotation"],
        "position" => &["position"],
        "scale" => &["scale"],
        "ambient" => &["ambient"],
        "diffuse" => &["diffuse"],
        "specular" => &["specular"],
        "attenuation" => &["attenuation"],
        "inner" => &["inner"],
        "outer" => &["outer"],
        "fov" => &["fov"],
        "target" => &["target"],
        _ => &[],
    }
}

/// What one track's keys look like, whatever its value type.
struct Keys {
    track: &'static str,
    /// Each key's time and interpolation, in time order.
    keys: Vec<(f64, Interpolation)>,
    /// One key, with a value other than the one the node was made with.
    replaces_base: bool,
}

fn keys_of<T: Keyable>(track: &'static str, a: &Animated<T>) -> Keys {
    let keys: Vec<_> = a.track.keys().iter().map(|k| (k.time, k.interpolation)).collect();
    let replaces_base = matches!(a.track.keys(), [only] if only.value != a.base);
    Keys { track, keys, replaces_base }
}

/// Every keyed track of a node.
fn tracks(kind: &NodeKind, t: &crate::scene::Transform) -> Vec<Keys> {
    let mut all = vec![
        keys_of("position", &t.position),
        keys_of("rotation", &t.rotation),
        keys_of("scale", &t.scale),
    ];
    match kind {
        NodeKind::Light(light) => {
            all.push(keys_of("ambient", &light.ambient));
            all.push(keys_of("diffuse", &light.diffuse));
            all.push(keys_of("specular", &light.specular));
            match &light.kind {
                LightParams::Point { attenuation } => all.push(keys_of("attenuation", attenuation)),
                LightParams::Spot { attenuation, inner, outer } => {
                    all.push(keys_of("attenuation", attenuation));
                    all.push(keys_of("inner", inner));
                    all.push(keys_of("outer", outer));
                }
                LightParams::Directional => {}
            }
        }
        NodeKind::Camera(camera) => {
            all.push(keys_of("fov", &camera.fov));
            all.extend(camera.target.as_ref().map(|target| keys_of("target", target)));
        }
        _ => {}
    }
    all.retain(|k| !k.keys.is_empty());
    all
}

/// The warnings of every node's keys, each once (a `color` key's two tracks say the same).
pub fn key_warnings(scene: &Scene, sites: &KeySites) -> Vec<String> {
    let mut warnings: Vec<String> = Vec::new();
    for (id, node) in scene.nodes.iter().enumerate() {
        let at = |track: &'static str, time: f64| -> (String, String) {
            match sites.get(id, track, time) {
                Some((site, prop)) => (site.to_string(), prop.clone()),
                None => (node.loc.to_string(), track.to_string()),
            }
        };
        let mut say = |(site, prop): (String, String), text: String| {
            let warning = format!("{site}: `{}`: {prop} {text}", node.name);
            if !warnings.contains(&warning) {
                warnings.push(warning);
            }
        };
        for lost in lost_turns(&node.transform.rotation.track) {
            say(at("rotation", lost.to), lost_turn_text(&lost));
        }
        for keys in tracks(&node.kind, &node.transform) {
            let Some(&(last, interpolation)) = keys.keys.last() else { continue };
            if keys.replaces_base {
                say(at(keys.track, last), one_key_text(last));
            } else if given_to_the_last_key_alone(&keys.keys) {
                say(at(keys.track, last), last_key_text(last, interpolation, &keys.keys));
            }
        }
    }
    warnings
}

/// Whether the last key has an interpolation of its own, other than the default: one the
/// key before it does not share (a loop that keys every point "smooth" is not a mistake).
fn given_to_the_last_key_alone(keys: &[(f64, Interpolation)]) -> bool {
    match keys {
        [.., (_, before), (_, last)] => *last != Interpolation::Linear && last != before,
        _ => false,
    }
}

/// `x` to a millionth, for a message (no 359.99999999999994 degrees).
fn short(x: f64) -> f64 {
    (x * 1e6).round() / 1e6 + 0.0
}

fn one_key_text(time: f64) -> String {
    format!(
        "has one key (at {} s), so it takes that value at every time and the value it was \
         made with is never seen: one key is a constant; to move from the value it was made \
         with, key that value too, at the time the motion starts",
        short(time)
    )
}

fn last_key_text(time: f64, interpolation: Interpolation, keys: &[(f64, Interpolation)]) -> String {
    let name = interpolation.name();
    let segment = match keys {
        [.., (before, _), _] => format!(
            "; for the segment from {} s to {} s, give \"{name}\" to the key at {} s",
            short(*before),
            short(time),
            short(*before)
        ),
        _ => String::new(),
    };
    format!(
        "is keyed \"{name}\" at {} s, its last key, where it changes nothing: an \
         interpolation governs the segment from its key to the next{segment}",
        short(time)
    )
}

fn lost_turn_text(lost: &LostTurn) -> String {
    let w = lost.written;
    let motion = if lost.arc < 1e-6 {
        "but are the same orientation, so it does not move".to_string()
    } else {
        format!("but it turns {} degrees, the shortest way", short(lost.arc))
    };
    format!(
        "keys at {} s and {} s are written {} degrees apart ({}, {}, {}) {motion}: rotation \
         keys take the shortest arc; to turn as written, key the first one \"turns\": \
         .key(\"rotation\", {}, vec3(..), \"turns\")",
        short(lost.from),
        short(lost.to),
        short(w.abs().max_element()),
        short(w.x),
        short(w.y),
        short(w.z),
        short(lost.from),
    )
}
