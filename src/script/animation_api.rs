//! `h.key(property, time, value)` and `h.key(property, time, value, interpolation)`.

use rhai::{Dynamic, Engine, NativeCallContext};

use super::builder::{NodeHandle, Shared};
use super::names::did_you_mean;
use super::properties;
use super::values::{number_arg, runtime_error, Fallible};
use crate::scene::Interpolation;

pub fn register(engine: &mut Engine, builder: &Shared) {
    let add_key = {
        let b = builder.clone();
        move |ctx: &NativeCallContext,
              h: &NodeHandle,
              prop: &str,
              time: Dynamic,
              value: Dynamic,
              interpolation: &str|
              -> Fallible<()> {
            let time = number_arg(ctx, "key", &time)?;
            let interpolation = Interpolation::parse(interpolation).ok_or_else(|| {
                runtime_error(
                    ctx.call_position(),
                    format!(
                        "key: interpolation \"{interpolation}\" is not one of: {}{}",
                        Interpolation::NAMES.join(", "),
                        did_you_mean(interpolation, Interpolation::NAMES)
                    ),
                )
            })?;
            let mut b = b.borrow_mut();
            let name = b.scene.nodes[h.id].name.clone();
            properties::key(&mut b, h.id, prop, time, &value, interpolation)
                .map_err(|m| runtime_error(ctx.call_position(), format!("{name}: key: {m}")))?;
            let site = b.loc(ctx.call_position());
            b.key_sites.add(h.id, prop, time, site);
            Ok(())
        }
    };
    let f = add_key.clone();
    engine.register_fn(
        "key",
        move |ctx: NativeCallContext,
              h: &mut NodeHandle,
              prop: &str,
              time: Dynamic,
              value: Dynamic| { f(&ctx, h, prop, time, value, "linear") },
    );
    engine.register_fn(
        "key",
        move |ctx: NativeCallContext,
              h: &mut NodeHandle,
              prop: &str,
              time: Dynamic,
              value: Dynamic,
              interpolation: &str| { add_key(&ctx, h, prop, time, value, interpolation) },
    );
}
