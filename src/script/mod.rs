//! The Rhai side: [`load_scene`] runs a script in a sandboxed engine and returns the scene
//! it built. Each file is one layer, using only those before it: the sandbox's `limits`,
//! the script's `values` and `options`, the `traps` its keys can fall into, the `builder` the API functions share, one file
//! per API domain (`scene_api`, `light_api`, `material_api`, `animation_api`,
//! `properties`), the `engine` that registers them, `run` (a script in it), and `update`
//! (a script whose `update` function runs per frame).

mod animation_api;
mod builder;
mod cache;
mod engine;
mod gltf_api;
mod gltf_clips;
mod key_sites;
mod light_api;
mod limits;
mod load;
mod material_api;
mod names;
mod options;
mod properties;
mod run;
mod scene_api;
mod tracks;
mod traps;
mod update;
mod values;

pub use cache::AssetCache;
pub use limits::ScriptLimits;
pub use load::{load_scene, load_scene_cached, load_scene_from_source};
pub use names::Signature;
pub use run::{registered_api, LoadedScene};
