//! shading.md's lighting model in f64, with the rules of docs/shading-notes.md. This is
//! the oracle the GPU is measured against: written from the spec, sharing no code with
//! the shader.

use glam::DVec3;

use crate::scene::LightState;
use crate::scene::LightType;
use crate::scene::Material;

/// Squared lengths below this count as zero (normalize is undefined there).
pub const MIN_LENGTH2: f64 = 1e-30;
/// A surfel closer than 1e-12 to a point or spot light is at the light.
pub const MIN_DISTANCE2: f64 = 1e-24;
/// Attenuation denominators are at least this.
pub const MIN_DENOMINATOR: f64 = 1e-12;
/// How close to a discontinuity of the model a surfel must be for f32 and f64 to be allowed
/// to land on different sides of it: `|N.L|` below this where the specular term switches on,
/// `|cos_phi - cos(outer)|` below this (plus the ramp's width) at a nearly hard cone edge.
pub const DISCONTINUITY: f64 = 1e-4;

pub fn safe_normalize(v: DVec3, fallback: DVec3) -> DVec3 {
    let length2 = v.length_squared();
    if length2 > MIN_LENGTH2 {
        v / length2.sqrt()
    } else {
        fallback
    }
}

/// `pow(x, s)` for `x` in [0, 1], `s >= 0`, with `pow(0, 0) = 1`.
pub fn phong_pow(x: f64, s: f64) -> f64 {
    if x <= 0.0 {
        if s == 0.0 {
            1.0
        } else {
            0.0
        }
    } else {
        x.powf(s)
    }
}

/// A point being shaded: position, unit normal, unit direction to the eye.
pub struct Surfel {
    pub position: DVec3,
    pub normal: DVec3,
    pub view: DVec3,
}

/// The ambient and the direct (diffuse + specular) terms of one light for direction `l`.
fn terms(light: &LightState, m: &Material, s: &Surfel, l: DVec3) -> (DVec3, DVec3) {
    let n_dot_l = s.normal.dot(l);
    let diffuse_factor = n_dot_l.max(0.0);
    let specular_factor = if n_dot_l > 0.0 {
        let r = 2.0 * n_dot_l * s.normal - l;
        phong_pow(s.view.dot(r).clamp(0.0, 1.0), m.shininess)
    } else {
        0.0
    };
    let (diffuse_factor, specular_factor) = match m.toon() {
        Some((bands, _, _)) => {
            let n = bands as f64;
            let banded = ((diffuse_factor * n).floor() / (n - 1.0)).clamp(0.0, 1.0);
            (banded, if specular_factor >= 0.5 { 1.0 } else { 0.0 })
        }
        None => (diffuse_factor, specular_factor),
    };
    let ambient = light.ambient * m.ambient;
    let direct =
        diffuse_factor * light.diffuse * m.diffuse + specular_factor * light.specular * m.specular;
    (ambient, direct)
}

/// `a = 1 / (kc + kl d + kq d^2)`.
fn attenuation(k: DVec3, d: f64) -> f64 {
    1.0 / (k.x + k.y * d + k.z * d * d).max(MIN_DENOMINATOR)
}

/// A ranged light's window at distance `d`: `clamp(1 - (d / range)^4, 0, 1)^2`, glTF's
/// `KHR_lights_punctual` rule (1 without a range; docs/shading-notes.md, "Light range").
pub fn range_window(range: Option<f64>, d: f64) -> f64 {
    match range {
        Some(r) => {
            let q = (d / r).powi(4);
            (1.0 - q).clamp(0.0, 1.0).powi(2)
        }
        None => 1.0,
    }
}

/// The spot cone factor for a light whose direction is `direction` (unit).
fn spot_factor(light: &LightState, l: DVec3) -> f64 {
    let cos_phi = l.dot(-light.direction);
    let cos_inner = light.inner.cos();
    let cos_outer = light.outer.cos();
    let width = cos_inner - cos_outer;
    if light.inner == light.outer || width <= 0.0 {
        if cos_phi >= cos_outer {
            1.0
        } else {
            0.0
        }
    } else {
        ((cos_phi - cos_outer) / width).clamp(0.0, 1.0)
    }
}

/// Whether the surfel lies within [`DISCONTINUITY`] of a place where this light's
/// contribution jumps: the specular gate at `N.L = 0` (when the light has a specular term),
/// or the edge of a hard or nearly hard spot cone.
pub fn near_discontinuity(light: &LightState, m: &Material, s: &Surfel) -> bool {
    let l = match light.kind {
        LightType::Directional => -light.direction,
        LightType::Point | LightType::Spot => {
            let to_light = light.position - s.position;
            if to_light.length_squared() < MIN_DISTANCE2 {
                return false;
            }
            to_light.normalize()
        }
    };
    let specular = (light.specular * m.specular).max_element() > 0.0;
    if specular && s.normal.dot(l).abs() < DISCONTINUITY {
        return true;
    }
    if let Some((bands, _, _)) = m.toon() {
        // The band boundaries of the diffuse factor, and the specular step at 0.5.
        let scaled = s.normal.dot(l).max(0.0) * bands as f64;
        if (scaled - scaled.round()).abs() < DISCONTINUITY * bands as f64 {
            return true;
        }
        let n_dot_l = s.normal.dot(l);
        if specular && n_dot_l > 0.0 {
            let r = 2.0 * n_dot_l * s.normal - l;
            let spec = phong_pow(s.view.dot(r).clamp(0.0, 1.0), m.shininess);
            if (spec - 0.5).abs() < DISCONTINUITY * (1.0 + m.shininess) {
                return true;
            }
        }
    }
    if light.kind == LightType::Spot {
        let cos_inner = light.inner.cos();
        let cos_outer = light.outer.cos();
        let width = cos_inner - cos_outer;
        if width < 1e-3 {
            let cos_phi = l.dot(-light.direction);
            return (cos_phi - cos_outer).abs() < DISCONTINUITY + width;
        }
    }
    false
}

/// The unit direction from a surfel to a light, and the distance to it (infinite for a
/// directional light); `None` at a point or spot light's position.
pub fn to_light(light: &LightState, position: DVec3) -> Option<(DVec3, f64)> {
    match light.kind {
        LightType::Directional => Some((-light.direction, f64::INFINITY)),
        LightType::Point | LightType::Spot => {
            let to_light = light.position - position;
            let d2 = to_light.length_squared();
            (d2 >= MIN_DISTANCE2).then(|| (to_light / d2.sqrt(), d2.sqrt()))
        }
    }
}

/// One light's contribution at a surfel, `visible` of it reaching the surfel (1 lit, 0 in
/// shadow): a shadow takes the diffuse and specular terms and keeps the ambient one.
pub fn light_contribution(light: &LightState, m: &Material, s: &Surfel, visible: f64) -> DVec3 {
    match light.kind {
        LightType::Directional => {
            let (ambient, direct) = terms(light, m, s, -light.direction);
            ambient + visible * direct
        }
        LightType::Point | LightType::Spot => {
            let to_light = light.position - s.position;
            let d2 = to_light.length_squared();
            if d2 < MIN_DISTANCE2 {
                return light.ambient * m.ambient / light.attenuation.x.max(MIN_DENOMINATOR);
            }
            let d = d2.sqrt();
            let l = to_light / d;
            let (ambient, direct) = terms(light, m, s, l);
            let cone = if light.kind == LightType::Spot { spot_factor(light, l) } else { 1.0 };
            let falloff = attenuation(light.attenuation, d) * range_window(light.range, d);
            falloff * (ambient + visible * cone * direct)
        }
    }
}

/// The colour of a surfel: scene ambient plus the lights `reaching` it (indices into
/// `lights`, ascending; `visible[i]` of light `i` reaching it), then toon shading's edge
/// darkening where `N.V < edge`. A light left out of `reaching` must add nothing there
/// (a ranged light beyond its range), so the sum is the one over every light.
pub fn shade(
    lights: &[LightState],
    reaching: &[u32],
    visible: &[f64],
    scene_ambient: DVec3,
    m: &Material,
    s: &Surfel,
) -> DVec3 {
    let mut color = m.ambient * scene_ambient;
    for &i in reaching {
        color += light_contribution(&lights[i as usize], m, s, visible[i as usize]);
    }
    let color = match m.toon() {
        Some((_, edge, edge_color)) if s.normal.dot(s.view) < edge => color * edge_color,
        _ => color,
    };
    color + m.emissive
}

/// Whether the surfel lies within [`DISCONTINUITY`] of toon shading's edge threshold,
/// where the colour jumps to the edge colour.
pub fn near_edge(m: &Material, s: &Surfel) -> bool {
    m.toon().is_some_and(|(_, edge, _)| (s.normal.dot(s.view) - edge).abs() < DISCONTINUITY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ranged_lights_window_is_gltfs_and_reaches_zero_at_its_range() {
        // KHR_lights_punctual's recommended window, clamp(1 - (d / r)^4, 0, 1)^2, worked
        // out by hand at r = 2: (1 - 1/16)^2 = 225/256 halfway, 0 at and beyond r.
        assert_eq!(range_window(Some(2.0), 0.0), 1.0);
        assert_eq!(range_window(Some(2.0), 1.0), 225.0 / 256.0);
        assert_eq!(range_window(Some(2.0), 2.0), 0.0);
        assert_eq!(range_window(Some(2.0), 5.0), 0.0);
        assert_eq!(range_window(None, 1e9), 1.0, "no range: no window");
    }

    #[test]
    fn pow_of_zero_follows_the_spec() {
        assert_eq!(phong_pow(0.0, 0.0), 1.0);
        assert_eq!(phong_pow(0.0, 8.0), 0.0);
        assert_eq!(phong_pow(0.5, 0.0), 1.0);
        assert_eq!(phong_pow(0.5, 2.0), 0.25);
    }

    #[test]
    fn a_surfel_at_a_point_light_gets_only_its_ambient_over_kc() {
        let light = LightState {
            node: 0,
            kind: LightType::Point,
            position: DVec3::ZERO,
            direction: DVec3::NEG_Y,
            ambient: DVec3::splat(0.5),
            diffuse: DVec3::ONE,
            specular: DVec3::ONE,
            attenuation: DVec3::new(2.0, 1.0, 1.0),
            inner: std::f64::consts::FRAC_PI_2,
            outer: std::f64::consts::FRAC_PI_2,
            shadow: None,
            range: None,
        };
        let m = Material::default();
        let s = Surfel { position: DVec3::ZERO, normal: DVec3::Y, view: DVec3::Y };
        let c = light_contribution(&light, &m, &s, 1.0);
        assert_eq!(c, 0.5 * m.ambient / 2.0);
    }
}
