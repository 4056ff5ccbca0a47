//! The one function that builds a script engine: sandboxed, every limit set, the scene
//! API registered (one file per domain).

use rhai::packages::Package;
use rhai::{Dynamic, Engine};

use super::builder::Shared;
use super::limits::ScriptLimits;
use super::{animation_api, gltf_api, light_api, material_api, properties, scene_api, values};

/// Builds the sandboxed engine with every limit set and the scene API registered, bound to
/// `builder`. Every engine that runs a script is made here, for the binary and the tests alike;
/// [`update::defines_update`] compiles with a bare engine only to see whether a script
/// defines `update`, and runs nothing.
pub fn build_engine(limits: &ScriptLimits, builder: Shared) -> Engine {
    let mut engine = Engine::new_raw();
    engine.register_global_module(rhai::packages::StandardPackage::new().as_shared_module());
    engine.set_max_operations(limits.max_operations);
    engine.set_max_call_levels(limits.max_call_levels);
    engine.set_max_expr_depths(limits.max_expr_depth, limits.max_expr_depth);
    engine.set_max_string_size(limits.max_string_size);
    engine.set_max_array_size(limits.max_array_size);
    engine.set_max_map_size(limits.max_map_size);
    engine.set_strict_variables(true);
    // No code from strings: `eval` would run text the sandbox never parsed up front.
    engine.disable_symbol("eval");

    let clock = builder.borrow().clock.clone();
    let timeout = limits.timeout;
    engine
        .on_progress(move |_| (clock.get().elapsed() > timeout).then(|| Dynamic::from("timeout")));
    let file = builder.borrow().file.clone();
    engine.on_print(move |text| eprintln!("{}: print: {text}", file.display()));
    let file = builder.borrow().file.clone();
    engine.on_debug(move |text, _, pos| {
        eprintln!("{}:{}: debug: {text}", file.display(), pos.line().unwrap_or(0))
    });

    values::register(&mut engine);
    scene_api::register(&mut engine, &builder);
    gltf_api::register(&mut engine, &builder);
    light_api::register(&mut engine, &builder);
    material_api::register(&mut engine, &builder);
    animation_api::register(&mut engine, &builder);
    properties::register(&mut engine, &builder);
    engine
}
