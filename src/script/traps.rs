//! Keys that do not do what they look like they do, found once the script has run (a
//! segment exists only when both of its keys do): rotation keys whose written turns the
//! shortest arc loses, an interpolation given to a track's last key, where it governs no
//! segment, and a single key that silently replaces the value the node was made with.
//! Each is a warning at the key's `file:line:col`, saying what to write instead.

use std::collections::HashMap;

use super::builder::Builder;
use super::key_sites::KeySites;
use super::properties::tracks_keyed_by;
use super::tracks::Track;
use crate::scene::Interpolation;
use crate::scene::{lost_turns, LostTurn};
use crate::scene::{NodeId, Scene};
use crate::SourceLoc;

/// What the script's run noticed, with what only the whole script shows: keys that do not
/// do what they look like they do.
pub fn warnings_at_end(b: &Builder) -> Vec<String> {
    let mut warnings = b.warnings.clone();
    warnings.extend(key_warnings(&b.scene, &b.key_sites));
    warnings
}

/// Where each track's keys were added: by node, track and time (its bits), the key's place
/// and the property as the script wrote it (`color` keys two tracks, `direction` the
/// rotation); a later key at the same time replaces the earlier.
type TrackSites = HashMap<(NodeId, Track, u64), (SourceLoc, String)>;

fn track_sites(sites: &KeySites) -> TrackSites {
    let mut by_track = TrackSites::new();
    for (node, prop, time, site) in sites.iter() {
        for &track in tracks_keyed_by(prop) {
            by_track.insert((node, track, time.to_bits()), (site.clone(), prop.to_string()));
        }
    }
    by_track
}

/// The warnings of every node's keys, each once (a `color` key's two tracks say the same).
fn key_warnings(scene: &Scene, sites: &KeySites) -> Vec<String> {
    let sites = track_sites(sites);
    let mut warnings: Vec<String> = Vec::new();
    for (id, node) in scene.nodes.iter().enumerate() {
        let at = |track: Track, time: f64| -> (String, String) {
            match sites.get(&(id, track, time.to_bits())) {
                Some((site, prop)) => (site.to_string(), prop.clone()),
                None => (node.loc.to_string(), track.name().to_string()),
            }
        };
        let mut say = |(site, prop): (String, String), text: String| {
            let warning = format!("{site}: `{}`: {prop} {text}", node.name);
            if !warnings.contains(&warning) {
                warnings.push(warning);
            }
        };
        for lost in lost_turns(&node.transform.rotation.track) {
            say(at(Track::Rotation, lost.to), lost_turn_text(&lost));
        }
        for keys in Track::ALL.iter().filter_map(|track| track.keys(node)) {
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
