//! The script's values: `vec3` and `rgb` with their operators, numbers, and how a value is
//! named in messages.

use glam::DVec3;
use rhai::{Dynamic, Engine, EvalAltResult, NativeCallContext, Position, FLOAT, INT};

pub fn runtime_error(pos: Position, message: impl Into<String>) -> Box<EvalAltResult> {
    EvalAltResult::ErrorRuntime(Dynamic::from(message.into()), pos).into()
}

pub type Fallible<T> = Result<T, Box<EvalAltResult>>;

/// A number argument: a Rhai integer or float.
pub fn number_arg(ctx: &NativeCallContext, what: &str, value: &Dynamic) -> Fallible<f64> {
    as_number(value).ok_or_else(|| {
        runtime_error(
            ctx.call_position(),
            format!("{what}: expected a number, found {}", describe(value)),
        )
    })
}

pub fn as_number(value: &Dynamic) -> Option<f64> {
    value.as_float().ok().or_else(|| value.as_int().ok().map(|i| i as f64))
}

/// The type of a value in words, for messages.
pub fn describe(value: &Dynamic) -> String {
    if value.is::<Vec3>() {
        "a vec3".into()
    } else if value.is::<Rgb>() {
        "an rgb colour".into()
    } else if value.is_string() {
        format!("the string {value:?}")
    } else if value.is_unit() {
        "nothing (unit)".into()
    } else {
        format!("a value of type {}", value.type_name())
    }
}

/// A script vector (positions, directions, Euler angles, attenuation terms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3(pub DVec3);

/// A script colour, linear RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgb(pub DVec3);

fn finite3(
    ctx: &NativeCallContext,
    what: &str,
    x: Dynamic,
    y: Dynamic,
    z: Dynamic,
) -> Result<DVec3, Box<EvalAltResult>> {
    let v = DVec3::new(
        number_arg(ctx, what, &x)?,
        number_arg(ctx, what, &y)?,
        number_arg(ctx, what, &z)?,
    );
    if !v.is_finite() {
        return Err(runtime_error(
            ctx.call_position(),
            format!(
                "{what}: ({}, {}, {}) has a component that is NaN or infinite (a division by \
                 zero?); every number must be finite",
                v.x, v.y, v.z
            ),
        ));
    }
    Ok(v)
}

fn show(v: DVec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

pub fn register(engine: &mut Engine) {
    engine.register_type_with_name::<Vec3>("Vec3");
    engine.register_type_with_name::<Rgb>("Rgb");

    engine.register_fn("vec3", |ctx: NativeCallContext, x: Dynamic, y: Dynamic, z: Dynamic| {
        finite3(&ctx, "vec3", x, y, z).map(Vec3)
    });
    engine.register_fn("rgb", |ctx: NativeCallContext, r: Dynamic, g: Dynamic, b: Dynamic| {
        finite3(&ctx, "rgb", r, g, b).map(Rgb)
    });

    // Vectors.
    engine.register_get_set("x", |v: &mut Vec3| v.0.x, |v: &mut Vec3, x: FLOAT| v.0.x = x);
    engine.register_set("x", |v: &mut Vec3, x: INT| v.0.x = x as FLOAT);
    engine.register_get_set("y", |v: &mut Vec3| v.0.y, |v: &mut Vec3, y: FLOAT| v.0.y = y);
    engine.register_set("y", |v: &mut Vec3, y: INT| v.0.y = y as FLOAT);
    engine.register_get_set("z", |v: &mut Vec3| v.0.z, |v: &mut Vec3, z: FLOAT| v.0.z = z);
    engine.register_set("z", |v: &mut Vec3, z: INT| v.0.z = z as FLOAT);
    engine.register_fn("+", |a: Vec3, b: Vec3| Vec3(a.0 + b.0));
    engine.register_fn("-", |a: Vec3, b: Vec3| Vec3(a.0 - b.0));
    engine.register_fn("-", |a: Vec3| Vec3(-a.0));
    engine.register_fn("*", |a: Vec3, s: FLOAT| Vec3(a.0 * s));
    engine.register_fn("*", |a: Vec3, s: INT| Vec3(a.0 * s as f64));
    engine.register_fn("*", |s: FLOAT, a: Vec3| Vec3(a.0 * s));
    engine.register_fn("*", |s: INT, a: Vec3| Vec3(a.0 * s as f64));
    engine.register_fn("/", |a: Vec3, s: FLOAT| Vec3(a.0 / s));
    engine.register_fn("/", |a: Vec3, s: INT| Vec3(a.0 / s as f64));
    engine.register_fn("==", |a: Vec3, b: Vec3| a == b);
    engine.register_fn("!=", |a: Vec3, b: Vec3| a != b);
    engine.register_fn("length", |a: &mut Vec3| a.0.length());
    engine.register_fn("normalize", |ctx: NativeCallContext, a: &mut Vec3| {
        a.0.try_normalize().map(Vec3).ok_or_else(|| {
            runtime_error(ctx.call_position(), "normalize: the vector is zero and has no direction")
        })
    });
    engine.register_fn("dot", |a: Vec3, b: Vec3| a.0.dot(b.0));
    engine.register_fn("cross", |a: Vec3, b: Vec3| Vec3(a.0.cross(b.0)));
    engine.register_fn("to_string", |a: &mut Vec3| format!("vec3{}", show(a.0)));
    engine.register_fn("to_debug", |a: &mut Vec3| format!("vec3{}", show(a.0)));

    // Colours.
    engine.register_get_set("r", |c: &mut Rgb| c.0.x, |c: &mut Rgb, v: FLOAT| c.0.x = v);
    engine.register_set("r", |c: &mut Rgb, v: INT| c.0.x = v as FLOAT);
    engine.register_get_set("g", |c: &mut Rgb| c.0.y, |c: &mut Rgb, v: FLOAT| c.0.y = v);
    engine.register_set("g", |c: &mut Rgb, v: INT| c.0.y = v as FLOAT);
    engine.register_get_set("b", |c: &mut Rgb| c.0.z, |c: &mut Rgb, v: FLOAT| c.0.z = v);
    engine.register_set("b", |c: &mut Rgb, v: INT| c.0.z = v as FLOAT);
    engine.register_fn("+", |a: Rgb, b: Rgb| Rgb(a.0 + b.0));
    engine.register_fn("-", |a: Rgb, b: Rgb| Rgb(a.0 - b.0));
    engine.register_fn("*", |a: Rgb, b: Rgb| Rgb(a.0 * b.0));
    engine.register_fn("*", |a: Rgb, s: FLOAT| Rgb(a.0 * s));
    engine.register_fn("*", |a: Rgb, s: INT| Rgb(a.0 * s as f64));
    engine.register_fn("*", |s: FLOAT, a: Rgb| Rgb(a.0 * s));
    engine.register_fn("*", |s: INT, a: Rgb| Rgb(a.0 * s as f64));
    engine.register_fn("/", |a: Rgb, s: FLOAT| Rgb(a.0 / s));
    engine.register_fn("/", |a: Rgb, s: INT| Rgb(a.0 / s as f64));
    engine.register_fn("==", |a: Rgb, b: Rgb| a == b);
    engine.register_fn("!=", |a: Rgb, b: Rgb| a != b);
    engine.register_fn("to_string", |a: &mut Rgb| format!("rgb{}", show(a.0)));
    engine.register_fn("to_debug", |a: &mut Rgb| format!("rgb{}", show(a.0)));
}
