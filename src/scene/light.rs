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
        let colors =
            self.ambient.is_animated() || self.diffuse.is_animated() || self.specular.is_animated();
        colors
            || match &self.kind {
                LightKind::Directional => false,
                LightKind::Point { attenuation } => attenuation.is_animated(),
                LightKind::Spot { attenuation, inner, outer } => {
                    attenuation.is_animated() || inner.is_animated() || outer.is_animated()
                }
            }
    }

    /// The first and last key times of each of the light's keyed properties.
    pub fn key_spans(&self) -> Vec<Option<(f64, f64)>> {
        let mut spans: Vec<_> =
            [&self.ambient, &self.diffuse, &self.specular].iter().map(|c| c.track.span()).collect();
        match &self.kind {
            LightKind::Directional => {}
            LightKind::Point { attenuation } => spans.push(attenuation.track.span()),
            LightKind::Spot { attenuation, inner, outer } => {
                spans.extend([attenuation.track.span(), inner.track.span(), outer.track.span()])
            }
        }
        spans
    }
}
