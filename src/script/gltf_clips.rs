//! A glTF file's animation clips played in the script's scene: `gltf(path, #{ animation,
//! speed, offset, repeat })` (docs/scripting.md, "glTF animation"). A clip's keys become the
//! keys of the nodes they drive, at `offset + clip time / speed`; the properties a clip
//! drives are the clip's, and a script that keys or sets one is told so.

use std::collections::HashMap;

use super::builder::Builder;
use super::options::Options;
use super::values::Fallible;
use crate::scene::NodeId;
use crate::scene::Rotation;
use crate::scene::{ChannelKeys, ClipChoice, GltfLoad};
use crate::scene::{Key, Keyable, Track};

/// How the chosen clips play.
pub struct ClipOptions {
    pub choice: ClipChoice,
    pub speed: f64,
    pub offset: f64,
    pub looping: bool,
}

/// The options `animation`, `speed`, `offset` and `repeat`.
pub fn clip_options(o: &mut Options) -> Fallible<ClipOptions> {
    let choice = match o.take("animation") {
        None => ClipChoice::First,
        Some(v) if v.is_bool() => match v.as_bool().unwrap_or(false) {
            true => ClipChoice::First,
            false => ClipChoice::None,
        },
        Some(v) if v.is_int() => match usize::try_from(v.as_int().unwrap_or(-1)) {
            Ok(i) => ClipChoice::Index(i),
            Err(_) => return Err(o.error(
                "`animation` must be true, false, \"all\", a clip's index (0 or more) or its name",
            )),
        },
        Some(v) if v.is_string() => match v.into_string().unwrap_or_default() {
            all if all == "all" => ClipChoice::All,
            name => ClipChoice::Name(name),
        },
        Some(_) => {
            return Err(
                o.error("`animation` must be true, false, \"all\", a clip's index or its name")
            )
        }
    };
    let speed = o.decimal("speed", crate::numbers::Decimal::above(0.0, 1e6))?.unwrap_or(1.0);
    let offset = o.decimal("offset", crate::numbers::Decimal::new(-1e7, 1e7))?.unwrap_or(0.0);
    // `repeat`, not `loop`: Rhai's keyword cannot be a map key unquoted.
    let looping = match o.take("repeat") {
        None => false,
        Some(v) => v.as_bool().map_err(|_| o.error("`repeat` must be true or false"))?,
    };
    Ok(ClipOptions { choice, speed, offset, looping })
}

/// Puts the clips of `loaded` on the footlight nodes `ids` (one per glTF node of `loaded`).
pub fn play(b: &mut Builder, loaded: &GltfLoad, ids: &[NodeId], options: &ClipOptions) {
    let node_of: HashMap<usize, NodeId> =
        loaded.nodes.iter().zip(ids).map(|(n, &id)| (n.index, id)).collect();
    let time = |t: f64| options.offset + t / options.speed;
    for clip in &loaded.clips {
        let period = clip.duration / options.speed;
        for channel in &clip.channels {
            // A channel to a node outside the chosen scene has nothing to move.
            let Some(&id) = node_of.get(&channel.node) else { continue };
            if let ChannelKeys::Weights(targets) = &channel.keys {
                play_weights(b, id, targets, options, period);
                continue;
            }
            let transform = &mut b.scene.nodes[id].transform;
            match &channel.keys {
                ChannelKeys::Translation(keys) => {
                    put(&mut transform.position.track, keys, |v| v, time, options.speed)
                }
                ChannelKeys::Scale(keys) => {
                    put(&mut transform.scale.track, keys, |v| v, time, options.speed)
                }
                ChannelKeys::Rotation(keys) => put(
                    &mut transform.rotation.track,
                    keys,
                    Rotation::from_quat,
                    time,
                    options.speed,
                ),
                ChannelKeys::Weights(_) => {}
            }
            if options.looping && period > 0.0 {
                let t = &mut b.scene.nodes[id].transform;
                let longest = t.looping.map_or(period, |(_, p)| p.max(period));
                t.looping = Some((options.offset, longest));
            }
            b.clip_driven.push((id, channel.property(), clip.name.clone()));
        }
    }
}

/// Puts the morph weight keys of a clip (`targets`: one list a target) on the deformed
/// objects of glTF node `id` (the objects drawing its mesh).
fn play_weights(
    b: &mut Builder,
    id: NodeId,
    targets: &[Vec<Key<f64>>],
    options: &ClipOptions,
    period: f64,
) {
    let time = |t: f64| options.offset + t / options.speed;
    let nodes = &b.scene.nodes;
    for d in b.scene.deformed.iter_mut().filter(|d| nodes[d.node].parent == Some(id)) {
        for (weight, keys) in d.weights.iter_mut().zip(targets) {
            put(&mut weight.track, keys, |v| v, time, options.speed);
        }
        if options.looping && period > 0.0 {
            let longest = d.looping.map_or(period, |(_, p)| p.max(period));
            d.looping = Some((options.offset, longest));
        }
    }
}

/// Inserts `keys` into `track`, each value made by `make` and its time by `time`; a cubic
/// key's tangents (per second of the clip) are per `1 / speed` of the scene's.
fn put<S, T: Keyable>(
    track: &mut Track<T>,
    keys: &[Key<S>],
    make: impl Fn(S) -> T,
    time: impl Fn(f64) -> f64,
    speed: f64,
) where
    S: Copy + std::ops::Mul<f64, Output = S>,
{
    for k in keys {
        track.insert_key(Key {
            time: time(k.time),
            value: make(k.value),
            interpolation: k.interpolation,
            tangents: k.tangents.map(|(a, b)| (make(a * speed), make(b * speed))),
        });
    }
}
