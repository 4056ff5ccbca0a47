//! Lights. Position and direction come from the light's node: its world position, and its
//! world rotation applied to local -Z.

use glam::DVec3;

use super::frame::LightType;
use super::keys::Animated;

/// A light's type with the parameters only that type has, as the script set and keyed
/// them. The type alone is [`LightType`] (what a frame and the shader need);
/// [`LightParams::light_type`] gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum LightParams {
    Directional,
    /// `attenuation` is `(kc, kl, kq)`: `a = 1 / (kc + kl*d + kq*d^2)`, `d` in scene units.
    Point {
        attenuation: Animated<DVec3>,
    },
    /// `inner` and `outer` are half-angles in degrees as the script gave them (a script
    /// reads back what it set), `0 <= inner <= outer <= 90`; frames hold them in radians.
    Spot {
        attenuation: Animated<DVec3>,
        inner: Animated<f64>,
        outer: Animated<f64>,
    },
}

impl LightParams {
    pub fn light_type(&self) -> LightType {
        match self {
            LightParams::Directional => LightType::Directional,
            LightParams::Point { .. } => LightType::Point,
            LightParams::Spot { .. } => LightType::Spot,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub kind: LightParams,
    pub ambient: Animated<DVec3>,
    pub diffuse: Animated<DVec3>,
    pub specular: Animated<DVec3>,
}

impl Light {
    pub fn new(kind: LightParams) -> Self {
        Self {
            kind,
            ambient: Animated::new(DVec3::ZERO),
            diffuse: Animated::new(DVec3::ONE),
            specular: Animated::new(DVec3::ONE),
        }
    }

    pub fn type_name(&self) -> &'static str {
        match self.kind {
            LightParams::Directional => "directional_light",
            LightParams::Point { .. } => "point_light",
            LightParams::Spot { .. } => "spot_light",
        }
    }

    pub fn is_animated(&self) -> bool {
        let colors =
            self.ambient.is_animated() || self.diffuse.is_animated() || self.specular.is_animated();
        colors
            || match &self.kind {
                LightParams::Directional => false,
                LightParams::Point { attenuation } => attenuation.is_animated(),
                LightParams::Spot { attenuation, inner, outer } => {
                    attenuation.is_animated() || inner.is_animated() || outer.is_animated()
                }
            }
    }

    /// The first and last key times of each of the light's keyed properties.
    pub fn key_spans(&self) -> Vec<Option<(f64, f64)>> {
        let mut spans: Vec<_> =
            [&self.ambient, &self.diffuse, &self.specular].iter().map(|c| c.track.span()).collect();
        match &self.kind {
            LightParams::Directional => {}
            LightParams::Point { attenuation } => spans.push(attenuation.track.span()),
            LightParams::Spot { attenuation, inner, outer } => {
                spans.extend([attenuation.track.span(), inner.track.span(), outer.track.span()])
            }
        }
        spans
    }
}
