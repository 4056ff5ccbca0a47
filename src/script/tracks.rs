//! The keyed values of a node: each [`Track`] is one `Animated` value of the scene (a
//! transform's position, a light's diffuse colour, a camera's field of view), which a
//! property writes (`color` writes two) and a key adds to. The properties (properties.rs)
//! and the key traps (traps.rs) both name tracks through this one list.

use glam::DVec3;

use crate::scene::Rotation;
use crate::scene::{Animated, Interpolation, Keyable};
use crate::scene::{LightParams, Node, NodeKind};

/// One keyed value of a node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Track {
    Position,
    Rotation,
    Scale,
    Ambient,
    Diffuse,
    Specular,
    Attenuation,
    Inner,
    Outer,
    Fov,
    Target,
}

/// A track's value, checked: the three kinds of value a track holds.
#[derive(Clone, Copy, Debug)]
pub enum Value {
    Vector(DVec3),
    Rotation(Rotation),
    Number(f64),
}

/// A track of a node, writable.
enum Channel<'a> {
    Vector(&'a mut Animated<DVec3>),
    Rotation(&'a mut Animated<Rotation>),
    Number(&'a mut Animated<f64>),
}

/// A track of a node, to read.
enum ChannelRef<'a> {
    Vector(&'a Animated<DVec3>),
    Rotation(&'a Animated<Rotation>),
    Number(&'a Animated<f64>),
}

/// The track `$track` of `$node` as a `$channel`, borrowed `&` or (given `mut`) `&mut`:
/// one list of where each track lives, for both.
macro_rules! select {
    ($track:expr, $node:expr, $channel:ident, $($mutability:tt)?) => {{
        let node = $node;
        let t = & $($mutability)? node.transform;
        match ($track, & $($mutability)? node.kind) {
            (Track::Position, _) => Some($channel::Vector(& $($mutability)? t.position)),
            (Track::Rotation, _) => Some($channel::Rotation(& $($mutability)? t.rotation)),
            (Track::Scale, _) => Some($channel::Vector(& $($mutability)? t.scale)),
            (Track::Ambient, NodeKind::Light(l)) => Some($channel::Vector(& $($mutability)? l.ambient)),
            (Track::Diffuse, NodeKind::Light(l)) => Some($channel::Vector(& $($mutability)? l.diffuse)),
            (Track::Specular, NodeKind::Light(l)) => Some($channel::Vector(& $($mutability)? l.specular)),
            (Track::Attenuation, NodeKind::Light(l)) => match & $($mutability)? l.kind {
                LightParams::Point { attenuation } | LightParams::Spot { attenuation, .. } => {
                    Some($channel::Vector(attenuation))
                }
                LightParams::Directional => None,
            },
            (Track::Inner, NodeKind::Light(l)) => match & $($mutability)? l.kind {
                LightParams::Spot { inner, .. } => Some($channel::Number(inner)),
                _ => None,
            },
            (Track::Outer, NodeKind::Light(l)) => match & $($mutability)? l.kind {
                LightParams::Spot { outer, .. } => Some($channel::Number(outer)),
                _ => None,
            },
            (Track::Fov, NodeKind::Camera(c)) => Some($channel::Number(& $($mutability)? c.fov)),
            (Track::Target, NodeKind::Camera(c)) => match & $($mutability)? c.target {
                Some(target) => Some($channel::Vector(target)),
                None => None,
            },
            _ => None,
        }
    }};
}

/// What one track's keys look like, whatever its value type.
pub struct Keys {
    pub track: Track,
    /// Each key's time and interpolation, in time order.
    pub keys: Vec<(f64, Interpolation)>,
    /// One key, with a value other than the one the node was made with.
    pub replaces_base: bool,
}

impl Track {
    /// Every track, in the order their keys are reported.
    pub const ALL: [Track; 11] = [
        Track::Position,
        Track::Rotation,
        Track::Scale,
        Track::Ambient,
        Track::Diffuse,
        Track::Specular,
        Track::Attenuation,
        Track::Inner,
        Track::Outer,
        Track::Fov,
        Track::Target,
    ];

    /// The track's name, as warnings about its keys say it.
    pub fn name(self) -> &'static str {
        match self {
            Track::Position => "position",
            Track::Rotation => "rotation",
            Track::Scale => "scale",
            Track::Ambient => "ambient",
            Track::Diffuse => "diffuse",
            Track::Specular => "specular",
            Track::Attenuation => "attenuation",
            Track::Inner => "inner",
            Track::Outer => "outer",
            Track::Fov => "fov",
            Track::Target => "target",
        }
    }

    /// The node's track, when it has it; a camera's target is made (from `made_with`)
    /// when a value is written to a camera without one.
    fn channel(self, node: &mut Node, made_with: Option<DVec3>) -> Option<Channel<'_>> {
        if let (Track::Target, NodeKind::Camera(c), Some(v)) = (self, &mut node.kind, made_with) {
            c.target.get_or_insert_with(|| Animated::new(v));
        }
        select!(self, node, Channel, mut)
    }

    /// The node's track, read-only.
    fn channel_ref(self, node: &Node) -> Option<ChannelRef<'_>> {
        select!(self, node, ChannelRef,)
    }

    /// Writes `value` as the track's value (its base, which keys override).
    pub fn set(self, node: &mut Node, value: Value) -> Result<(), String> {
        match (self.channel(node, vector(value)), value) {
            (Some(Channel::Vector(a)), Value::Vector(v)) => a.base = v,
            (Some(Channel::Rotation(a)), Value::Rotation(q)) => a.base = q,
            (Some(Channel::Number(a)), Value::Number(n)) => a.base = n,
            _ => return Err(self.mismatch()),
        }
        Ok(())
    }

    /// Adds a key: the track takes `value` at `time` (seconds).
    pub fn key(
        self,
        node: &mut Node,
        time: f64,
        value: Value,
        interpolation: Interpolation,
    ) -> Result<(), String> {
        match (self.channel(node, vector(value)), value) {
            (Some(Channel::Vector(a)), Value::Vector(v)) => a.track.insert(time, v, interpolation),
            (Some(Channel::Rotation(a)), Value::Rotation(q)) => {
                a.track.insert(time, q, interpolation)
            }
            (Some(Channel::Number(a)), Value::Number(n)) => a.track.insert(time, n, interpolation),
            _ => return Err(self.mismatch()),
        }
        Ok(())
    }

    /// Removes the track's keys (the node is a copy made for one frame's `update`).
    pub fn drop_keys(self, node: &mut Node) {
        match self.channel(node, None) {
            Some(Channel::Vector(a)) => a.track = Default::default(),
            Some(Channel::Rotation(a)) => a.track = Default::default(),
            Some(Channel::Number(a)) => a.track = Default::default(),
            None => {}
        }
    }

    /// What the node's keys of this track look like; none where it has no keys of it.
    pub fn keys(self, node: &Node) -> Option<Keys> {
        let keys = match self.channel_ref(node)? {
            ChannelRef::Vector(a) => keys_of(self, a),
            ChannelRef::Rotation(a) => keys_of(self, a),
            ChannelRef::Number(a) => keys_of(self, a),
        };
        (!keys.keys.is_empty()).then_some(keys)
    }

    fn mismatch(self) -> String {
        format!("internal: a value of the wrong kind for the `{}` track", self.name())
    }
}

/// The vector a value holds, which makes a camera's target where it has none.
fn vector(value: Value) -> Option<DVec3> {
    match value {
        Value::Vector(v) => Some(v),
        _ => None,
    }
}

fn keys_of<T: Keyable>(track: Track, a: &Animated<T>) -> Keys {
    let keys: Vec<_> = a.track.keys().iter().map(|k| (k.time, k.interpolation)).collect();
    let replaces_base = matches!(a.track.keys(), [only] if only.value != a.base);
    Keys { track, keys, replaces_base }
}
