//! Lights. Position and direction come from the light's node: its world position, and its
//! world rotation applied to local -Z.

use glam::DVec3;

use super::keys::Animated;

/// A light's type: directional, point or spot (with its parameters: [`LightParams`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightType {
    Directional,
    Point,
    Spot,
}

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

/// How a shadow map is filtered when the GPU reads it (docs/shading-notes.md, "Shadows").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ShadowFilter {
    /// One comparison at the texel under the point: hard edges, the closest to the exact
    /// shadow (docs/accuracy.md, "Shadows").
    #[default]
    Hard,
    /// Percentage-closer filtering: 3x3 bilinear comparisons a texel apart, edges about
    /// four texels wide.
    Pcf,
}

impl ShadowFilter {
    /// Its name in scripts and settings: `"hard"`, `"pcf"`.
    pub fn name(self) -> &'static str {
        match self {
            ShadowFilter::Hard => "hard",
            ShadowFilter::Pcf => "pcf",
        }
    }

    /// The filter named `name`.
    pub fn parse(name: &str) -> Option<Self> {
        [ShadowFilter::Hard, ShadowFilter::Pcf].into_iter().find(|f| f.name() == name)
    }
}

/// A shadow-casting light's shadow settings (docs/shading-notes.md, "Shadows").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Texels along each side of each of the light's maps.
    pub resolution: u32,
    /// The receiver's offset in texels of its own map: `constant` towards the light, and
    /// `slope` along the normal, scaled by sin of the angle between normal and light.
    pub constant_bias: f64,
    /// `None`: the filter's default ([`ShadowSettings::slope`]).
    pub slope_bias: Option<f64>,
    pub filter: ShadowFilter,
}

impl ShadowSettings {
    pub const MIN_RESOLUTION: u32 = 16;
    pub const MAX_RESOLUTION: u32 = 8192;
    /// The largest bias (texels) a script may give.
    pub const MAX_BIAS: f64 = 64.0;

    /// The slope bias in effect: the one set, or the filter's default: 1.5 texels for the
    /// hard filter, 3 for PCF, whose 4-texel footprint spans more of a sloped receiver's
    /// depth (docs/accuracy.md, "Shadows", has the measurements behind both).
    pub fn slope(&self) -> f64 {
        self.slope_bias.unwrap_or(match self.filter {
            ShadowFilter::Hard => 1.5,
            ShadowFilter::Pcf => 3.0,
        })
    }
}

impl Default for ShadowSettings {
    fn default() -> Self {
        Self { resolution: 1024, constant_bias: 1.0, slope_bias: None, filter: ShadowFilter::Hard }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub kind: LightParams,
    pub ambient: Animated<DVec3>,
    pub diffuse: Animated<DVec3>,
    pub specular: Animated<DVec3>,
    /// Whether the light casts shadows (`cast_shadows`); off by default.
    pub cast_shadows: bool,
    /// Its shadow settings, kept when it does not cast (a script reads back what it set).
    pub shadow: ShadowSettings,
    /// Point and spot lights: the distance where the light's window reaches zero
    /// (`range`, glTF's `KHR_lights_punctual` rule; docs/shading-notes.md, "Light range"),
    /// none by default.
    pub range: Option<f64>,
}

impl Light {
    pub fn new(kind: LightParams) -> Self {
        Self {
            kind,
            ambient: Animated::new(DVec3::ZERO),
            diffuse: Animated::new(DVec3::ONE),
            specular: Animated::new(DVec3::ONE),
            cast_shadows: false,
            shadow: ShadowSettings::default(),
            range: None,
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
