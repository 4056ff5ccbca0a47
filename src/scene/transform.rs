//! Local transforms: translation, rotation, scale, each keyable.

use glam::{DMat3, DMat4, DQuat, DVec3};

use super::keys::{Animated, Interpolation, Key, Keyable, Track};

/// Rotation from Euler angles in degrees, applied X first, then Y, then Z
/// (scripting.md): `q = Rz * Ry * Rx`.
pub fn quat_from_euler_degrees(degrees: DVec3) -> DQuat {
    let r = degrees * (std::f64::consts::PI / 180.0);
    DQuat::from_rotation_z(r.z) * DQuat::from_rotation_y(r.y) * DQuat::from_rotation_x(r.x)
}

/// The Euler angles (degrees, X then Y then Z) of a rotation; the inverse of
/// [`quat_from_euler_degrees`] up to the usual Euler ambiguities.
pub fn euler_degrees_from_quat(q: DQuat) -> DVec3 {
    let (z, y, x) = q.to_euler(glam::EulerRot::ZYX);
    DVec3::new(x, y, z) * (180.0 / std::f64::consts::PI)
}

/// The rotation that turns local -Z into `direction` (which must not be zero), along the
/// shortest arc. Lights and cameras look down their local -Z.
pub fn quat_from_direction(direction: DVec3) -> DQuat {
    DQuat::from_rotation_arc(DVec3::NEG_Z, direction.normalize())
}

/// Orientation whose local -Z points from `eye` to `target` with local +Y as close to `up`
/// as possible. When `up` is parallel to the view direction (or zero), another up is
/// chosen: the world axis least parallel to the view direction. `None` when `eye == target`.
pub fn look_at_rotation(eye: DVec3, target: DVec3, up: DVec3) -> Option<DQuat> {
    let forward = (target - eye).try_normalize()?;
    let right = forward.cross(up).try_normalize().filter(|_| {
        // Reject nearly parallel ups as well as exactly parallel ones.
        let up_len = up.length();
        up_len > 0.0 && forward.cross(up).length() > 1e-9 * up_len
    });
    let right = right.unwrap_or_else(|| {
        let axes = [DVec3::Y, DVec3::Z, DVec3::X];
        let fallback = axes
            .into_iter()
            .min_by(|a, b| forward.dot(*a).abs().total_cmp(&forward.dot(*b).abs()))
            .unwrap_or(DVec3::Y);
        forward.cross(fallback).normalize()
    });
    let true_up = right.cross(forward);
    Some(DQuat::from_mat3(&DMat3::from_cols(right, true_up, -forward)).normalize())
}

/// The normal matrix of `model`: the cofactor matrix of its upper 3x3, times the sign of
/// its determinant. It equals the inverse transpose up to a positive scale (the direction
/// is what matters, normals are re-normalized), and unlike the inverse it exists when a
/// scale axis is zero: a sphere flattened to a disc keeps its +-Y normals.
pub fn normal_matrix(model: &DMat4) -> DMat3 {
    let m = DMat3::from_mat4(*model);
    let (c0, c1, c2) = (m.x_axis, m.y_axis, m.z_axis);
    // Columns of the cofactor matrix: cross products of pairs of columns.
    let cofactor = DMat3::from_cols(c1.cross(c2), c2.cross(c0), c0.cross(c1));
    if m.determinant() < 0.0 {
        -cofactor
    } else {
        cofactor
    }
}

/// An orientation, with the Euler angles (degrees) it was written as, when it was: a
/// `"turns"` key interpolates those angles, so a written whole turn is not lost to the
/// quaternion, for which 0 and 360 degrees are the same.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation {
    pub quat: DQuat,
    pub degrees: Option<DVec3>,
}

impl Rotation {
    pub const IDENTITY: Self = Self { quat: DQuat::IDENTITY, degrees: None };

    pub fn from_quat(quat: DQuat) -> Self {
        Self { quat, degrees: None }
    }

    pub fn from_euler_degrees(degrees: DVec3) -> Self {
        Self { quat: quat_from_euler_degrees(degrees), degrees: Some(degrees) }
    }
}

impl Keyable for Rotation {
    fn lerp(a: Self, b: Self, s: f64) -> Self {
        Self::from_quat(<DQuat as Keyable>::lerp(a.quat, b.quat, s))
    }
    fn smooth(keys: &[Key<Self>], i: usize, s: f64) -> Self {
        let eased = s * s * (3.0 - 2.0 * s);
        Self::lerp(keys[i].value, keys[i + 1].value, eased)
    }
    /// The written angles, linear in each; the shortest arc when either end was not written
    /// as angles (a `direction` key).
    fn cubic(a: Self, ma: Self, b: Self, mb: Self, h: f64, s: f64) -> Self {
        Self::from_quat(<DQuat as Keyable>::cubic(a.quat, ma.quat, b.quat, mb.quat, h, s))
    }
    fn turns(a: Self, b: Self, s: f64) -> Self {
        match (a.degrees, b.degrees) {
            (Some(da), Some(db)) => Self::from_quat(quat_from_euler_degrees(da + (db - da) * s)),
            _ => Self::lerp(a, b, s),
        }
    }
}

/// A rotation segment that does not turn as its keys were written: the written Euler angles
/// change by more than half a turn about some axis, but a `linear` or `smooth` segment
/// takes the shortest arc between the two orientations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LostTurn {
    /// The times of the segment's two keys (seconds).
    pub from: f64,
    pub to: f64,
    /// The written change of the Euler angles (degrees).
    pub written: DVec3,
    /// The angle the segment does turn (degrees): 0 when the ends are the same orientation.
    pub arc: f64,
}

/// The segments of `track` that lose turns the script wrote (see [`LostTurn`]).
pub fn lost_turns(track: &Track<Rotation>) -> Vec<LostTurn> {
    track
        .keys()
        .windows(2)
        .filter(|pair| {
            matches!(pair[0].interpolation, Interpolation::Linear | Interpolation::Smooth)
        })
        .filter_map(|pair| {
            let (a, b) = (&pair[0], &pair[1]);
            let written = b.value.degrees? - a.value.degrees?;
            // A tolerance for angles computed in the script (a half turn is ambiguous anyway).
            if written.abs().max_element() <= 180.0 + 1e-6 {
                return None;
            }
            let cos_half = a.value.quat.dot(b.value.quat).abs().min(1.0);
            let arc = 2.0 * cos_half.acos().to_degrees();
            Some(LostTurn { from: a.time, to: b.time, written, arc })
        })
        .collect()
}

#[derive(Clone, Debug, PartialEq)]
pub struct Transform {
    pub position: Animated<DVec3>,
    pub rotation: Animated<Rotation>,
    pub scale: Animated<DVec3>,
    /// `(start, period)`: after `start + period` the keys repeat from `start` on with that
    /// period (a glTF clip played with `repeat: true`).
    pub looping: Option<(f64, f64)>,
}

impl Default for Transform {
    fn default() -> Self {
        Self {
            position: Animated::new(DVec3::ZERO),
            rotation: Animated::new(Rotation::IDENTITY),
            scale: Animated::new(DVec3::ONE),
            looping: None,
        }
    }
}

/// The time keys are read at for scene time `time` under `looping` (`(start, period)`):
/// the same, or inside the period once `start + period` has passed.
pub fn looped_time(looping: Option<(f64, f64)>, time: f64) -> f64 {
    match looping {
        Some((start, period)) if period > 0.0 && time > start + period => {
            start + (time - start).rem_euclid(period)
        }
        _ => time,
    }
}

impl Transform {
    /// The time the keys are read at for scene time `time`: the same, or inside the
    /// looping period once it has passed.
    pub fn key_time(&self, time: f64) -> f64 {
        looped_time(self.looping, time)
    }

    /// `T * R * S` at `time`.
    pub fn matrix_at(&self, time: f64) -> DMat4 {
        let time = self.key_time(time);
        DMat4::from_scale_rotation_translation(
            self.scale.at(time),
            self.rotation.at(time).quat,
            self.position.at(time),
        )
    }

    pub fn is_animated(&self) -> bool {
        self.position.is_animated() || self.rotation.is_animated() || self.scale.is_animated()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-9
    }

    fn rotation_track(keys: &[(f64, f64, Interpolation)]) -> Track<Rotation> {
        let mut track = Track::default();
        for &(time, y, interpolation) in keys {
            track.insert(
                time,
                Rotation::from_euler_degrees(DVec3::new(0.0, y, 0.0)),
                interpolation,
            );
        }
        track
    }

    #[test]
    fn a_turns_segment_follows_the_written_angles_through_a_whole_turn() {
        let track = rotation_track(&[
            (0.0, 0.0, Interpolation::Turns),
            (4.0, 360.0, Interpolation::Linear),
        ]);
        for (time, y) in [(1.0, 90.0), (2.0, 180.0), (3.0, 270.0)] {
            let q = track.sample(time).unwrap().quat;
            let want = DQuat::from_rotation_y(f64::to_radians(y));
            assert!(q.dot(want).abs() > 1.0 - 1e-12, "at {time} s: {q:?}, want {y} degrees");
        }
    }

    #[test]
    fn a_linear_segment_takes_the_shortest_arc_and_is_reported_when_that_loses_turns() {
        let whole = rotation_track(&[
            (0.0, 0.0, Interpolation::Linear),
            (4.0, 360.0, Interpolation::Linear),
        ]);
        let q = whole.sample(2.0).unwrap().quat;
        assert!(q.dot(DQuat::IDENTITY).abs() > 1.0 - 1e-12, "0 to 360 slerps to no motion");
        let lost = lost_turns(&whole);
        assert_eq!(lost.len(), 1);
        assert_eq!((lost[0].from, lost[0].to, lost[0].written.y), (0.0, 4.0, 360.0));
        assert!(lost[0].arc.abs() < 1e-6, "arc {}", lost[0].arc);

        let three_quarters = rotation_track(&[
            (0.0, 0.0, Interpolation::Smooth),
            (1.0, 270.0, Interpolation::Linear),
        ]);
        let lost = lost_turns(&three_quarters);
        assert_eq!(lost.len(), 1);
        assert!((lost[0].arc - 90.0).abs() < 1e-6, "arc {}", lost[0].arc);
    }

    #[test]
    fn segments_that_turn_as_written_are_not_reported() {
        let cases = [
            rotation_track(&[
                (0.0, 0.0, Interpolation::Linear),
                (1.0, 180.0, Interpolation::Linear),
            ]),
            rotation_track(&[
                (0.0, 0.0, Interpolation::Linear),
                (1.0, -90.0, Interpolation::Linear),
            ]),
            rotation_track(&[
                (0.0, 0.0, Interpolation::Turns),
                (1.0, 720.0, Interpolation::Linear),
            ]),
            rotation_track(&[(0.0, 0.0, Interpolation::Step), (1.0, 360.0, Interpolation::Linear)]),
        ];
        for track in cases {
            assert_eq!(lost_turns(&track), vec![], "{track:?}");
        }
        let mut direction = Track::default();
        direction.insert(
            0.0,
            Rotation::from_quat(quat_from_direction(DVec3::X)),
            Interpolation::Linear,
        );
        direction.insert(
            1.0,
            Rotation::from_euler_degrees(DVec3::new(0.0, 400.0, 0.0)),
            Interpolation::Linear,
        );
        assert_eq!(lost_turns(&direction), vec![], "a direction key has no written angles");
    }

    #[test]
    fn euler_rotation_applies_x_then_y_then_z() {
        let q = quat_from_euler_degrees(DVec3::new(90.0, 90.0, 0.0));
        // X by 90 turns +Y into +Z; then Y by 90 turns +Z into +X.
        assert!(close(q * DVec3::Y, DVec3::X));
        let back = quat_from_euler_degrees(euler_degrees_from_quat(q));
        assert!(back.dot(q).abs() > 1.0 - 1e-12);
    }

    #[test]
    fn direction_rotation_points_local_minus_z_along_the_direction() {
        for d in [DVec3::new(1.0, -2.0, 0.5), DVec3::Z, DVec3::NEG_Z, DVec3::NEG_Y] {
            let q = quat_from_direction(d);
            assert!(close(q * DVec3::NEG_Z, d.normalize()), "{d}");
        }
    }

    #[test]
    fn look_at_with_up_parallel_to_the_view_direction_is_finite_and_correct() {
        let eye = DVec3::new(0.0, 10.0, 0.0);
        for up in [DVec3::Y, DVec3::NEG_Y, DVec3::ZERO, DVec3::new(0.0, 1.0, 1e-12)] {
            let q = look_at_rotation(eye, DVec3::ZERO, up).unwrap();
            assert!(q.is_finite());
            assert!(close(q * DVec3::NEG_Z, DVec3::NEG_Y), "up {up}");
        }
        assert!(look_at_rotation(eye, eye, DVec3::Y).is_none());
    }

    #[test]
    fn look_at_keeps_up_when_it_can() {
        let q = look_at_rotation(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
        assert!(close(q * DVec3::Y, DVec3::Y));
        assert!(close(q * DVec3::NEG_Z, DVec3::NEG_Z));
    }

    #[test]
    fn normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale() {
        let model = DMat4::from_scale_rotation_translation(
            DVec3::new(4.0, 1.0, 0.5),
            DQuat::from_rotation_y(0.3),
            DVec3::new(1.0, 2.0, 3.0),
        );
        // A tangent of the unit sphere at p, and the normal there.
        let p = DVec3::new(1.0, 1.0, 1.0).normalize();
        let tangent = DVec3::new(1.0, -1.0, 0.0);
        let n = normal_matrix(&model) * p;
        let t = model.transform_vector3(tangent);
        assert!(n.dot(t).abs() < 1e-12);
        // Same direction as the inverse transpose.
        let inv_t = DMat3::from_mat4(model).inverse().transpose() * p;
        assert!(close(n.normalize(), inv_t.normalize()));
    }

    #[test]
    fn normal_matrix_of_a_mirror_keeps_the_inverse_transpose_direction() {
        let model = DMat4::from_scale(DVec3::new(-1.0, 2.0, 1.0));
        let p = DVec3::new(1.0, 1.0, 0.0);
        let inv_t = DMat3::from_mat4(model).inverse().transpose() * p;
        assert!(close((normal_matrix(&model) * p).normalize(), inv_t.normalize()));
    }

    #[test]
    fn normal_matrix_with_a_zero_scale_axis_is_finite() {
        let model = DMat4::from_scale(DVec3::new(1.0, 0.0, 1.0));
        let n = normal_matrix(&model) * DVec3::new(0.3, 0.8, 0.1);
        assert!(n.is_finite());
        assert!(close(n.normalize(), DVec3::Y));
    }
}
