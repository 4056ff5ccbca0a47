//! Keyframe tracks: values keyed at times, sampled at any time.
//!
//! Conventions (scripting.md, "Animation"):
//! - The interpolation given with a key governs the segment from that key to the next one.
//! - Outside the keyed range a track holds its first or last value; one key is a constant.
//! - Two keys at the same time: the later-added one replaces the earlier.
//! - `Linear` is linear in each component; rotations are slerped along the shortest arc.
//! - `Step` holds the key's value until the next key.
//! - `Smooth` is a monotone cubic Hermite curve (Fritsch–Carlson tangents, zero tangents at
//!   the first and last key): C1 everywhere, including where the track starts and stops
//!   holding, and it never overshoots the keyed values, so a smooth track of valid values
//!   (non-negative colours, angles in range) stays valid. Rotations ease in and out of each
//!   key (slerp with a smoothstep parameter), which is also C1.
//! - `Turns` is for rotations only: the segment follows the Euler angles as written, linear
//!   in each angle, so keys at 0 and 360 degrees about Y make one whole turn (the shortest
//!   arc between them is no motion at all).
//! - `Cubic` is glTF's CUBICSPLINE, for keys that come from a file: the Hermite curve of
//!   each key's own in and out tangents (per second), scaled by the segment's length; a
//!   rotation's four components so, then normalized.
//! - A glTF clip played with `repeat: true` loops its node's whole transform
//!   (`Transform::looping`), not a track.

use glam::{DQuat, DVec3};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interpolation {
    #[default]
    Linear,
    Step,
    Smooth,
    Turns,
    /// glTF's CUBICSPLINE: the keys carry their tangents. Not a name scripts give.
    Cubic,
}

impl Interpolation {
    pub const NAMES: &'static [&'static str] = &["linear", "step", "smooth", "turns"];

    /// The name a script gives it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Step => "step",
            Self::Smooth => "smooth",
            Self::Turns => "turns",
            Self::Cubic => "cubic",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "linear" => Some(Self::Linear),
            "step" => Some(Self::Step),
            "smooth" => Some(Self::Smooth),
            "turns" => Some(Self::Turns),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key<T> {
    pub time: f64,
    pub value: T,
    pub interpolation: Interpolation,
    /// A `Cubic` key's in and out tangents (value per second).
    pub tangents: Option<(T, T)>,
}

/// A value that can be keyed.
pub trait Keyable: Copy + PartialEq + std::fmt::Debug {
    fn lerp(a: Self, b: Self, s: f64) -> Self;
    /// The smooth curve through `keys` inside segment `i .. i + 1`, at `s` in [0, 1].
    fn smooth(keys: &[Key<Self>], i: usize, s: f64) -> Self;
    /// The `Turns` interpolation; only rotations are keyed with it (the script refuses it
    /// elsewhere), so other values interpolate linearly.
    fn turns(a: Self, b: Self, s: f64) -> Self {
        Self::lerp(a, b, s)
    }
    /// glTF's cubic Hermite spline at `s` between `a` and `b` over a segment of `h`
    /// seconds, with `a`'s out tangent and `b`'s in tangent (per second).
    fn cubic(a: Self, out_tangent: Self, b: Self, in_tangent: Self, h: f64, s: f64) -> Self;
}

/// The cubic Hermite basis at `s`: the weights of (a, a's out tangent, b, b's in tangent).
fn hermite_basis(s: f64) -> [f64; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2]
}

fn cubic_components<T: Components>(a: T, ma: T, b: T, mb: T, h: f64, s: f64) -> T {
    let [h00, h10, h01, h11] = hermite_basis(s);
    T::from_fn(|c| h00 * a.get(c) + h10 * h * ma.get(c) + h01 * b.get(c) + h11 * h * mb.get(c))
}

/// Components of values interpolated per component.
trait Components: Copy {
    fn get(&self, c: usize) -> f64;
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
}

impl Components for f64 {
    fn get(&self, _: usize) -> f64 {
        *self
    }
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
}

impl Components for DQuat {
    fn get(&self, c: usize) -> f64 {
        self.to_array()[c]
    }
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        DQuat::from_xyzw(f(0), f(1), f(2), f(3))
    }
}

impl Components for DVec3 {
    fn get(&self, c: usize) -> f64 {
        self[c]
    }
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        DVec3::new(f(0), f(1), f(2))
    }
}

/// Fritsch–Carlson tangent at key `k` of one component (slope per second).
fn monotone_tangent<T: Components>(keys: &[Key<T>], k: usize, c: usize) -> f64 {
    if k == 0 || k + 1 == keys.len() {
        return 0.0;
    }
    let h0 = keys[k].time - keys[k - 1].time;
    let h1 = keys[k + 1].time - keys[k].time;
    let d0 = (keys[k].value.get(c) - keys[k - 1].value.get(c)) / h0;
    let d1 = (keys[k + 1].value.get(c) - keys[k].value.get(c)) / h1;
    if d0 * d1 <= 0.0 {
        return 0.0;
    }
    // Weighted harmonic mean of the two secants (the PCHIP formula for uneven spacing).
    let w0 = 2.0 * h1 + h0;
    let w1 = h1 + 2.0 * h0;
    (w0 + w1) / (w0 / d0 + w1 / d1)
}

fn hermite_components<T: Components>(keys: &[Key<T>], i: usize, s: f64) -> T {
    let h = keys[i + 1].time - keys[i].time;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    T::from_fn(|c| {
        let m0 = monotone_tangent(keys, i, c);
        let m1 = monotone_tangent(keys, i + 1, c);
        h00 * keys[i].value.get(c) + h10 * h * m0 + h01 * keys[i + 1].value.get(c) + h11 * h * m1
    })
}

impl Keyable for f64 {
    fn lerp(a: Self, b: Self, s: f64) -> Self {
        a + (b - a) * s
    }
    fn smooth(keys: &[Key<Self>], i: usize, s: f64) -> Self {
        hermite_components(keys, i, s)
    }
    fn cubic(a: Self, ma: Self, b: Self, mb: Self, h: f64, s: f64) -> Self {
        cubic_components(a, ma, b, mb, h, s)
    }
}

impl Keyable for DVec3 {
    fn lerp(a: Self, b: Self, s: f64) -> Self {
        a + (b - a) * s
    }
    fn smooth(keys: &[Key<Self>], i: usize, s: f64) -> Self {
        hermite_components(keys, i, s)
    }
    fn cubic(a: Self, ma: Self, b: Self, mb: Self, h: f64, s: f64) -> Self {
        cubic_components(a, ma, b, mb, h, s)
    }
}

impl Keyable for DQuat {
    /// Spherical interpolation along the shortest arc: `q` and `-q` are the same
    /// orientation, so the end is negated when the two are more than 180 degrees apart.
    fn lerp(a: Self, b: Self, s: f64) -> Self {
        let b = if a.dot(b) < 0.0 { -b } else { b };
        a.slerp(b, s).normalize()
    }
    fn smooth(keys: &[Key<Self>], i: usize, s: f64) -> Self {
        let eased = s * s * (3.0 - 2.0 * s);
        Self::lerp(keys[i].value, keys[i + 1].value, eased)
    }
    /// The components' spline, normalized (glTF's rule; a zero result holds `a`).
    fn cubic(a: Self, ma: Self, b: Self, mb: Self, h: f64, s: f64) -> Self {
        let q = cubic_components(a, ma, b, mb, h, s);
        let length = q.length();
        if length.is_finite() && length > 1e-12 {
            q / length
        } else {
            a
        }
    }
}

/// Keys sorted by time, at most one per time.
#[derive(Clone, Debug, PartialEq)]
pub struct Track<T> {
    keys: Vec<Key<T>>,
}

impl<T> Default for Track<T> {
    fn default() -> Self {
        Self { keys: Vec::new() }
    }
}

impl<T: Keyable> Track<T> {
    /// Adds a key; a key already at exactly `time` is replaced (the later-added one wins).
    pub fn insert(&mut self, time: f64, value: T, interpolation: Interpolation) {
        self.insert_key(Key { time, value, interpolation, tangents: None });
    }

    /// Adds a key with its own interpolation and tangents (a glTF key); one already at
    /// its time is replaced.
    pub fn insert_key(&mut self, key: Key<T>) {
        let time = key.time;
        match self.keys.binary_search_by(|k| k.time.total_cmp(&time)) {
            Ok(i) => self.keys[i] = key,
            Err(i) => self.keys.insert(i, key),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    pub fn keys(&self) -> &[Key<T>] {
        &self.keys
    }

    /// The value at `time`, or `None` for an empty track.
    pub fn sample(&self, time: f64) -> Option<T> {
        let keys = &self.keys;
        let first = keys.first()?;
        let last = keys.last()?;
        if time <= first.time {
            return Some(first.value);
        }
        if time >= last.time {
            return Some(last.value);
        }
        // keys[i].time <= time < keys[i + 1].time
        let i = keys.partition_point(|k| k.time <= time) - 1;
        let (a, b) = (&keys[i], &keys[i + 1]);
        let s = (time - a.time) / (b.time - a.time);
        Some(match a.interpolation {
            Interpolation::Step => a.value,
            Interpolation::Linear => T::lerp(a.value, b.value, s),
            Interpolation::Smooth => T::smooth(keys, i, s),
            Interpolation::Turns => T::turns(a.value, b.value, s),
            Interpolation::Cubic => match (a.tangents, b.tangents) {
                (Some((_, out_a)), Some((in_b, _))) => {
                    T::cubic(a.value, out_a, b.value, in_b, b.time - a.time, s)
                }
                _ => T::lerp(a.value, b.value, s),
            },
        })
    }

    /// The time of the last key, if any.
    pub fn end_time(&self) -> Option<f64> {
        self.keys.last().map(|k| k.time)
    }

    /// The times of the first and the last key, if any.
    pub fn span(&self) -> Option<(f64, f64)> {
        Some((self.keys.first()?.time, self.keys.last()?.time))
    }
}

/// A property with a base value (set when the scene is built) and an optional track that,
/// once it has keys, decides the value at every time.
#[derive(Clone, Debug, PartialEq)]
pub struct Animated<T> {
    pub base: T,
    pub track: Track<T>,
}

impl<T: Keyable> Animated<T> {
    pub fn new(base: T) -> Self {
        Self { base, track: Track::default() }
    }

    pub fn at(&self, time: f64) -> T {
        self.track.sample(time).unwrap_or(self.base)
    }

    pub fn is_animated(&self) -> bool {
        !self.track.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn track(keys: &[(f64, f64, Interpolation)]) -> Track<f64> {
        let mut t = Track::default();
        for &(time, value, i) in keys {
            t.insert(time, value, i);
        }
        t
    }

    #[test]
    fn linear_keys_interpolate_linearly() {
        let t = track(&[(0.0, 0.0, Interpolation::Linear), (2.0, 10.0, Interpolation::Linear)]);
        assert_eq!(t.sample(0.5), Some(2.5));
        assert_eq!(t.sample(1.0), Some(5.0));
    }

    #[test]
    fn step_keys_hold_until_the_next_key() {
        let t = track(&[(0.0, 1.0, Interpolation::Step), (1.0, 3.0, Interpolation::Step)]);
        assert_eq!(t.sample(0.999), Some(1.0));
        assert_eq!(t.sample(1.0), Some(3.0));
    }

    #[test]
    fn outside_the_keyed_range_the_first_and_last_values_hold() {
        let t = track(&[(1.0, 4.0, Interpolation::Linear), (2.0, 8.0, Interpolation::Linear)]);
        assert_eq!(t.sample(-5.0), Some(4.0));
        assert_eq!(t.sample(99.0), Some(8.0));
        assert_eq!(track(&[(3.0, 7.0, Interpolation::Smooth)]).sample(0.0), Some(7.0));
        assert_eq!(Track::<f64>::default().sample(0.0), None);
    }

    #[test]
    fn a_key_at_an_existing_time_replaces_it() {
        let t = track(&[
            (0.0, 0.0, Interpolation::Linear),
            (1.0, 5.0, Interpolation::Linear),
            (1.0, 9.0, Interpolation::Linear),
        ]);
        assert_eq!(t.keys().len(), 2);
        assert_eq!(t.sample(1.0), Some(9.0));
    }

    #[test]
    fn keys_added_out_of_order_are_sorted() {
        let t = track(&[(2.0, 20.0, Interpolation::Linear), (0.0, 0.0, Interpolation::Linear)]);
        assert_eq!(t.sample(1.0), Some(10.0));
    }

    #[test]
    fn smooth_keys_pass_through_the_keys_and_are_c1() {
        let s = Interpolation::Smooth;
        let t = track(&[(0.0, 0.0, s), (1.0, 1.0, s), (3.0, 4.0, s), (4.0, 4.5, s)]);
        for k in t.keys() {
            assert!((t.sample(k.time).unwrap() - k.value).abs() < 1e-12);
        }
        // One-sided slopes agree at every interior key (C1), and at the ends (zero slope,
        // matching the held value outside the range).
        let h = 1e-6;
        for time in [0.0, 1.0, 3.0, 4.0] {
            let left = (t.sample(time).unwrap() - t.sample(time - h).unwrap()) / h;
            let right = (t.sample(time + h).unwrap() - t.sample(time).unwrap()) / h;
            assert!((left - right).abs() < 1e-4, "slope jumps at {time}: {left} vs {right}");
        }
    }

    #[test]
    fn smooth_keys_never_overshoot() {
        let s = Interpolation::Smooth;
        // A flat stretch after a rise: a Catmull-Rom curve would overshoot 1.0 here.
        let t = track(&[(0.0, 0.0, s), (1.0, 1.0, s), (2.0, 1.0, s), (3.0, 0.0, s)]);
        for i in 0..=300 {
            let v = t.sample(i as f64 / 100.0).unwrap();
            assert!((0.0..=1.0).contains(&v), "overshoot {v} at {}", i as f64 / 100.0);
        }
    }

    #[test]
    fn rotation_keys_take_the_shortest_arc() {
        let a = DQuat::from_rotation_y(0.0);
        // -q is the same orientation as q; a naive slerp to it would spin a full turn.
        let b = -DQuat::from_rotation_y(PI / 2.0);
        let mut t = Track::default();
        t.insert(0.0, a, Interpolation::Linear);
        t.insert(1.0, b, Interpolation::Linear);
        let mid = t.sample(0.5).unwrap();
        let expected = DQuat::from_rotation_y(PI / 4.0);
        assert!(mid.dot(expected).abs() > 1.0 - 1e-12, "{mid:?}");
    }

    #[test]
    fn nearly_equal_rotation_keys_give_finite_unit_quaternions() {
        let a = DQuat::from_rotation_x(1e-9);
        let b = DQuat::from_rotation_x(2e-9);
        for s in [0.0, 0.3, 1.0] {
            let q = <DQuat as Keyable>::lerp(a, b, s);
            assert!(q.is_finite() && (q.length() - 1.0).abs() < 1e-12);
        }
    }
}
