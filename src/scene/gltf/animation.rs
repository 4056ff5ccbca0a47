//! glTF animation clips as footlight keys: each channel's sampler (STEP, LINEAR or
//! CUBICSPLINE) read, checked and turned into the keys of one node property. Which clips
//! play and how their time maps onto the scene's is the script's (docs/scripting.md,
//! "glTF animation").

use glam::{DQuat, DVec3};

use super::accessors::{check, Use};
use super::error::GltfError;
use crate::scene::keys::{Interpolation, Key};

/// Which of the file's clips to play.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum ClipChoice {
    None,
    /// The first clip (the default).
    #[default]
    First,
    Index(usize),
    Name(String),
    /// Every clip together.
    All,
}

/// The keys of one node property.
#[derive(Clone, Debug, PartialEq)]
pub enum ChannelKeys {
    Translation(Vec<Key<DVec3>>),
    Rotation(Vec<Key<DQuat>>),
    Scale(Vec<Key<DVec3>>),
    /// The keys of each morph target's weight.
    Weights(Vec<Vec<Key<f64>>>),
}

/// One animated property of one node (`node`: its index in the file's `nodes`).
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub node: usize,
    pub keys: ChannelKeys,
}

impl Channel {
    /// The footlight property it drives.
    pub fn property(&self) -> &'static str {
        match self.keys {
            ChannelKeys::Translation(_) => "position",
            ChannelKeys::Rotation(_) => "rotation",
            ChannelKeys::Scale(_) => "scale",
            ChannelKeys::Weights(_) => "morph weights",
        }
    }
}

/// A clip: its name, channels, and length in seconds (its last key time).
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    pub name: String,
    pub channels: Vec<Channel>,
    pub duration: f64,
}

/// The clips `choice` names, read and checked.
pub(super) fn read_clips(
    doc: &gltf::Document,
    choice: &ClipChoice,
    buffers: &[Vec<u8>],
) -> Result<Vec<Clip>, GltfError> {
    let all: Vec<gltf::Animation> = doc.animations().collect();
    let name_of = |a: &gltf::Animation| {
        a.name().map_or_else(|| format!("animations[{}]", a.index()), str::to_owned)
    };
    let chosen: Vec<&gltf::Animation> = match choice {
        ClipChoice::None => Vec::new(),
        ClipChoice::First => all.first().into_iter().collect(),
        ClipChoice::All => all.iter().collect(),
        ClipChoice::Index(i) => vec![all.get(*i).ok_or_else(|| {
            GltfError::file(format!("it has {} animation(s); there is no animation {i}", all.len()))
        })?],
        ClipChoice::Name(name) => {
            vec![all.iter().find(|a| a.name() == Some(name)).ok_or_else(|| {
                let names: Vec<String> = all.iter().map(|a| format!("`{}`", name_of(a))).collect();
                GltfError::file(format!(
                    "it has no animation named `{name}`; its animations are {}",
                    names.join(", ")
                ))
            })?]
        }
    };
    let mut clips = Vec::new();
    for animation in chosen {
        let channels: Vec<Channel> = animation
            .channels()
            .map(|channel| read_channel(&channel, buffers))
            .collect::<Result<_, _>>()?;
        let duration = channels.iter().map(last_time).fold(0.0, f64::max);
        clips.push(Clip { name: name_of(animation), channels, duration });
    }
    Ok(clips)
}

fn last_time(c: &Channel) -> f64 {
    let last = |times: &mut dyn Iterator<Item = f64>| times.fold(0.0, f64::max);
    match &c.keys {
        ChannelKeys::Translation(k) | ChannelKeys::Scale(k) => last(&mut k.iter().map(|k| k.time)),
        ChannelKeys::Rotation(k) => last(&mut k.iter().map(|k| k.time)),
        ChannelKeys::Weights(targets) => last(&mut targets.iter().flatten().map(|k| k.time)),
    }
}

/// One channel's keys.
fn read_channel(
    channel: &gltf::animation::Channel,
    buffers: &[Vec<u8>],
) -> Result<Channel, GltfError> {
    use gltf::animation::Property;
    let sampler = channel.sampler();
    let place =
        format!("animations[{}].samplers[{}]", channel.animation().index(), sampler.index());
    let property = channel.target().property();
    check(&sampler.input(), Use::Time, buffers).map_err(|e| e.within(&format!("{place}.input")))?;
    let what = match property {
        Property::Rotation => Use::Rotation,
        Property::MorphTargetWeights => Use::Weights,
        _ => Use::Position,
    };
    check(&sampler.output(), what, buffers).map_err(|e| e.within(&format!("{place}.output")))?;
    let reader = channel.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let times: Vec<f64> = reader
        .read_inputs()
        .ok_or_else(|| GltfError::at(&place, "its input cannot be read"))?
        .map(f64::from)
        .collect();
    check_times(&times, &format!("{place}.input"))?;
    let interpolation = match sampler.interpolation() {
        gltf::animation::Interpolation::Step => Interpolation::Step,
        gltf::animation::Interpolation::Linear => Interpolation::Linear,
        gltf::animation::Interpolation::CubicSpline => Interpolation::Cubic,
    };
    let outputs =
        reader.read_outputs().ok_or_else(|| GltfError::at(&place, "its output cannot be read"))?;
    let node = channel.target().node().index();
    let output_place = format!("{place}.output");
    let keys = match outputs {
        gltf::animation::util::ReadOutputs::Translations(v) => {
            ChannelKeys::Translation(keys(&times, vectors(v), interpolation, &output_place)?)
        }
        gltf::animation::util::ReadOutputs::Scales(v) => {
            ChannelKeys::Scale(keys(&times, vectors(v), interpolation, &output_place)?)
        }
        gltf::animation::util::ReadOutputs::Rotations(r) => {
            let quats = r
                .into_f32()
                .map(|[x, y, z, w]| DQuat::from_xyzw(x.into(), y.into(), z.into(), w.into()))
                .collect();
            ChannelKeys::Rotation(rotation_keys(&times, quats, interpolation, &output_place)?)
        }
        gltf::animation::util::ReadOutputs::MorphTargetWeights(w) => {
            let values: Vec<f64> = w.into_f32().map(f64::from).collect();
            ChannelKeys::Weights(weight_keys(&times, &values, interpolation, &output_place)?)
        }
    };
    Ok(Channel { node, keys })
}

/// Morph weight keys, one list for each target: the output holds, for each key, one
/// weight for each target (for CUBICSPLINE: the in tangents, the weights, the out
/// tangents, each one for each target).
fn weight_keys(
    times: &[f64],
    values: &[f64],
    interpolation: Interpolation,
    place: &str,
) -> Result<Vec<Vec<Key<f64>>>, GltfError> {
    let per_key = if interpolation == Interpolation::Cubic { 3 } else { 1 };
    let slots = times.len() * per_key;
    if values.is_empty() || values.len() % slots != 0 {
        return Err(GltfError::at(
            place,
            format!(
                "{} weights for {} keys; morph weights need the same number of targets at each \
                 key ({per_key} values a key and target)",
                values.len(),
                times.len()
            ),
        ));
    }
    let targets = values.len() / slots;
    (0..targets)
        .map(|t| {
            let of_target: Vec<f64> = (0..slots).map(|k| values[k * targets + t]).collect();
            keys(times, of_target, interpolation, place)
        })
        .collect()
}

fn vectors(v: impl Iterator<Item = [f32; 3]>) -> Vec<DVec3> {
    v.map(|p| DVec3::from_array(p.map(f64::from))).collect()
}

/// Key times are finite, at least 0 and strictly increasing (the spec's rule).
fn check_times(times: &[f64], place: &str) -> Result<(), GltfError> {
    if let Some(k) = times.iter().position(|t| !t.is_finite() || *t < 0.0) {
        return Err(GltfError::at(
            place,
            format!("time {k} ({}) is not a number of seconds >= 0", times[k]),
        ));
    }
    if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(GltfError::at(place, format!("times not increasing at key {}", k + 1)));
    }
    Ok(())
}

/// The keys of `values` at `times`: one value a key, or for CUBICSPLINE three (in tangent,
/// value, out tangent). Every value must be finite.
fn keys<T: Copy + IsFinite>(
    times: &[f64],
    values: Vec<T>,
    interpolation: Interpolation,
    place: &str,
) -> Result<Vec<Key<T>>, GltfError> {
    let per_key = if interpolation == Interpolation::Cubic { 3 } else { 1 };
    if values.len() != times.len() * per_key {
        return Err(GltfError::at(
            place,
            format!(
                "{} values for {} keys; {} needs {per_key} a key",
                values.len(),
                times.len(),
                if per_key == 3 { "CUBICSPLINE" } else { "STEP and LINEAR" }
            ),
        ));
    }
    if let Some(k) = values.iter().position(|v| !v.finite()) {
        return Err(GltfError::at(place, format!("value {k} is not a finite number")));
    }
    Ok(times
        .iter()
        .enumerate()
        .map(|(k, &time)| match per_key {
            3 => Key {
                time,
                value: values[3 * k + 1],
                interpolation,
                tangents: Some((values[3 * k], values[3 * k + 2])),
            },
            _ => Key { time, value: values[k], interpolation, tangents: None },
        })
        .collect())
}

/// Rotation keys: as [`keys`], each value made a unit quaternion (a zero one is an error).
fn rotation_keys(
    times: &[f64],
    quats: Vec<DQuat>,
    interpolation: Interpolation,
    place: &str,
) -> Result<Vec<Key<DQuat>>, GltfError> {
    let mut keys = keys(times, quats, interpolation, place)?;
    for (k, key) in keys.iter_mut().enumerate() {
        if key.value.length() < 1e-12 {
            return Err(GltfError::at(place, format!("rotation {k} is a zero quaternion")));
        }
        key.value = key.value.normalize();
    }
    Ok(keys)
}

/// Values whose components can be checked for NaN and infinity.
trait IsFinite {
    fn finite(&self) -> bool;
}

impl IsFinite for DVec3 {
    fn finite(&self) -> bool {
        self.is_finite()
    }
}

impl IsFinite for f64 {
    fn finite(&self) -> bool {
        self.is_finite()
    }
}

impl IsFinite for DQuat {
    fn finite(&self) -> bool {
        self.is_finite()
    }
}
