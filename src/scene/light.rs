//! Lights. Position and direction come from the light's node: its world position, and its
//! world rotation applied to local -Z.

use glam::DVec3;

use super::keys::Animated;

#[derive(Clone, Debug, PartialEq)]
pub enum LightKind {
    Directional,
    /// `attenuation` is `(kc, kl, kq)`: `a = 1 / (kc + kl*d + kq*d^2)`, `d` in scene units.
    Point {
        attenuation: Animated<DVec3>,
    },
    /// `inner` and `outer` are half-angles in degrees, `0 <= inner <= outer <= 90`.
    Spot {
        attenuation: Animated<DVec3>,
        inner: Animated<f64>,
        outer: Animated<f64>,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    pub ambient: Animated<DVec3>,
    pub diffuse: Animated<DVec3>,
    pub specular: Animated<DVec3>,
}

impl Light {
    pub fn new(kind: LightKind) -> Self {
        Self {
            kind,
            ambient: Animated::new(DVec3::ZERO),
            diffuse: Animated::new(DVec3::ONE),
            specular: Animated::new(DVec3::ONE),
        }
    }

    pub fn type_name(&self) -> &'static str {
        match self.kind {
            LightKind::Directional => "directional_light",
            LightKind::Point { .. } => "point_light",
            LightKind::Spot { .. } => "spot_light",
        }
    }

    pub fn is_animated(&self) -> bool {
        let colours =
            self.ambient.is_animated() || self.diffuse.is_animated() || self.specular.is_animated();
        colours
            || match &self.kind {
                LightKind::Directional => false,
                LightKind::Point { attenuation } => attenuation.is_animated(),
                LightKind::Spot { attenuation, inner, outer } => {
                    attenuation.is_animated() || inner.is_animated() || outer.is_animated()
                }
            }
    }

    pub fn last_key_time(&self) -> f64 {
        let mut end: f64 = [&self.ambient, &self.diffuse, &self.specular]
            .iter()
            .filter_map(|c| c.track.end_time())
            .fold(0.0, f64::max);
        match &self.kind {
            LightKind::Directional => {}
            LightKind::Point { attenuation } => {
                end = end.max(attenuation.track.end_time().unwrap_or(0.0))
            }
            LightKind::Spot { attenuation, inner, outer } => {
                end = end.max(attenuation.track.end_time().unwrap_or(0.0));
                end = end.max(inner.track.end_time().unwrap_or(0.0));
                end = end.max(outer.track.end_time().unwrap_or(0.0));
            }
        }
        end
    }
}
