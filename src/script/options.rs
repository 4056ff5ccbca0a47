//! Reading option maps (`sphere(#{ radius: 1.0 })`) and arguments, with the checks every
//! value must pass. Errors name the function, the key and what to change.

use glam::DVec3;
use rhai::{Dynamic, EvalAltResult, Map, Position};

use super::names::did_you_mean;
use super::values::{as_number, describe, runtime_error, Fallible, Rgb, Vec3};
use crate::numbers::{Decimal, Whole};
use crate::scene::MAX_COORDINATE;

/// Colours and light terms above this are refused, so that sums of products of them stay
/// finite in 32-bit floats (the shading model only asks that values above 10^4 work; docs/shading-notes.md).
pub const MAX_COLOR: f64 = 1e6;
/// Largest accepted specular exponent.
pub const MAX_SHININESS: f64 = 1e6;

/// An option map being read. Unknown keys are refused when it is made.
pub struct Options {
    func: &'static str,
    map: Map,
    pos: Position,
}

impl Options {
    pub fn new(func: &'static str, map: Map, allowed: &[&str], pos: Position) -> Fallible<Self> {
        for key in map.keys() {
            if !allowed.contains(&key.as_str()) {
                let hint = did_you_mean(key, allowed);
                return Err(runtime_error(
                    pos,
                    format!(
                        "{func}: unknown option `{key}`{hint}; the options are: {}",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(Self { func, map, pos })
    }

    pub fn func(&self) -> &'static str {
        self.func
    }

    pub fn pos(&self) -> Position {
        self.pos
    }

    pub fn error(&self, message: impl std::fmt::Display) -> Box<EvalAltResult> {
        runtime_error(self.pos, format!("{}: {message}", self.func))
    }

    /// The keys not read yet, with their values.
    pub fn remaining(self) -> Map {
        self.map
    }

    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    pub fn take(&mut self, key: &str) -> Option<Dynamic> {
        self.map.remove(key)
    }

    fn expected(&self, key: &str, what: &str, value: &Dynamic) -> Box<EvalAltResult> {
        self.error(format!("`{key}` must be {what}, not {}", describe(value)))
    }

    pub fn number(&mut self, key: &str) -> Fallible<Option<f64>> {
        let Some(value) = self.take(key) else {
            return Ok(None);
        };
        let n = as_number(&value).ok_or_else(|| self.expected(key, "a number", &value))?;
        check_finite(n).map_err(|m| self.error(format!("`{key}` {m}")))?;
        Ok(Some(n))
    }

    /// A number in the range `range` allows (the error uses the range's own words).
    pub fn decimal(&mut self, key: &str, range: Decimal) -> Fallible<Option<f64>> {
        let Some(n) = self.number(key)? else {
            return Ok(None);
        };
        in_range(key, n, range).map_err(|m| self.error(m))?;
        Ok(Some(n))
    }

    /// A whole number in `min ..= max`.
    pub fn count(&mut self, key: &str, min: u32, max: u32) -> Fallible<Option<u32>> {
        let Some(value) = self.take(key) else {
            return Ok(None);
        };
        let n = match value.as_int() {
            Ok(n) => n as f64,
            Err(_) => match value.as_float() {
                Ok(f) if f.fract() == 0.0 => f,
                _ => return Err(self.expected(key, "a whole number", &value)),
            },
        };
        let range = Whole::new(min as u64, max as u64);
        if n < min as f64 || n > max as f64 {
            let why = if n < min as f64 { format!("below {min}") } else { format!("above {max}") };
            return Err(self.error(format!("`{key}` ({n}) is {why}; expected {}", range.range())));
        }
        Ok(Some(n as u32))
    }

    pub fn color(&mut self, key: &str) -> Fallible<Option<DVec3>> {
        let Some(value) = self.take(key) else {
            return Ok(None);
        };
        let c = value_to_color(&value).map_err(|m| self.error(format!("`{key}` {m}")))?;
        Ok(Some(c))
    }

    pub fn string(&mut self, key: &str) -> Fallible<Option<String>> {
        let Some(value) = self.take(key) else {
            return Ok(None);
        };
        if !value.is_string() {
            return Err(self.expected(key, "a string", &value));
        }
        Ok(Some(value.to_string()))
    }

    pub fn custom<T: Clone + 'static>(&mut self, key: &str, what: &str) -> Fallible<Option<T>> {
        let Some(value) = self.take(key) else {
            return Ok(None);
        };
        match value.clone().try_cast::<T>() {
            Some(v) => Ok(Some(v)),
            None => Err(self.expected(key, what, &value)),
        }
    }
}

/// `n` (finite) in `range`, or the message: "`edge` (1.5) is above 1; expected a number
/// from 0 to 1", in the words of the command line's errors and the docs.
pub fn in_range(key: &str, n: f64, range: Decimal) -> Result<(), String> {
    range.check(n).map_err(|why| format!("`{key}` ({n}) {why}; expected {}", range.range()))
}

pub fn check_finite(n: f64) -> Result<(), String> {
    if n.is_finite() {
        Ok(())
    } else {
        Err(format!("is {n}; every number must be finite (a division by zero?)"))
    }
}

/// A colour value: `rgb(..)`; each component finite, `>= 0` and at most [`MAX_COLOR`].
pub fn value_to_color(value: &Dynamic) -> Result<DVec3, String> {
    let Some(c) = value.clone().try_cast::<Rgb>() else {
        return Err(format!("must be a colour rgb(r, g, b), not {}", describe(value)));
    };
    check_color(c.0)?;
    Ok(c.0)
}

pub fn check_color(c: DVec3) -> Result<(), String> {
    let shown = format!("rgb({}, {}, {})", c.x, c.y, c.z);
    if !c.is_finite() {
        return Err(format!("{shown} is not finite"));
    }
    if c.min_element() < 0.0 {
        return Err(format!("{shown} has a negative component; colours are linear RGB, each >= 0"));
    }
    if c.max_element() > MAX_COLOR {
        return Err(format!("{shown} has a component above the largest allowed, {MAX_COLOR:e}"));
    }
    Ok(())
}

/// A vector value, each component finite (arithmetic on vectors can make NaN or infinity:
/// `vec3(1, 0, 0) * (1.0 / 0.0)`, so this is checked where the value is used).
pub fn value_to_vec3(value: &Dynamic) -> Result<DVec3, String> {
    let v = value
        .clone()
        .try_cast::<Vec3>()
        .map(|v| v.0)
        .ok_or_else(|| format!("must be a vec3(x, y, z), not {}", describe(value)))?;
    check_finite_vec3(v)?;
    Ok(v)
}

/// A vector a node takes: finite, each component within [`MAX_COORDINATE`].
fn check_finite_vec3(v: DVec3) -> Result<(), String> {
    if !v.is_finite() {
        return Err(format!(
            "is vec3({}, {}, {}); every number must be finite (a division by zero?)",
            v.x, v.y, v.z
        ));
    }
    if v.abs().max_element() > MAX_COORDINATE {
        return Err(format!(
            "is vec3({}, {}, {}); each component must be from -{MAX_COORDINATE:e} to \
             {MAX_COORDINATE:e}",
            v.x, v.y, v.z
        ));
    }
    Ok(())
}

pub fn value_to_scale(value: &Dynamic) -> Result<DVec3, String> {
    if let Some(n) = as_number(value) {
        return check_finite_vec3(DVec3::splat(n)).map(|_| DVec3::splat(n));
    }
    let v = value
        .clone()
        .try_cast::<Vec3>()
        .map(|v| v.0)
        .ok_or_else(|| format!("must be a vec3 or a number, not {}", describe(value)))?;
    check_finite_vec3(v)?;
    Ok(v)
}

pub fn value_to_number(value: &Dynamic) -> Result<f64, String> {
    let n = as_number(value).ok_or_else(|| format!("must be a number, not {}", describe(value)))?;
    check_finite(n)?;
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::super::names::suggestion;

    #[test]
    fn suggestions_catch_typos_but_not_unrelated_words() {
        let allowed = ["radius", "segments", "rings", "material"];
        assert_eq!(suggestion("radus", &allowed), Some("radius"));
        assert_eq!(suggestion("materail", &allowed), Some("material"));
        assert_eq!(suggestion("colour", &allowed), None);
    }
}
