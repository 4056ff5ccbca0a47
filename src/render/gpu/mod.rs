//! The wgpu renderer, in layers: each file uses only those listed before it.
//!
//! - `gpu_types`: the shader's structs, the only `Pod` types (checked against the WGSL);
//! - `readback`, `formats`: row padding; the colour and depth formats and their decoding;
//! - `context`: the adapter, the device, its errors and its limits;
//! - `culling`: what a frame leaves out and which faces of a proxy are drawn (pure);
//! - `key`, `layouts`, `pipeline`, `cache`: what a pipeline is built from, the bind group
//!   layouts, building the pipelines, and keeping them across rebuilds;
//! - `resources`, `targets`: what a scene uploads once; the render targets;
//! - `passes`, `shadows`: recording the passes; the shadow atlas and its passes;
//! - `renderer`: [`GpuRenderer`], which ties them together for each frame.

mod cache;
mod context;
mod culling;
mod formats;
mod gpu_types;
mod key;
mod layouts;
mod passes;
mod pipeline;
mod readback;
mod renderer;
mod resources;
mod shadows;
mod targets;

pub use context::{describe_adapter, enumerate_adapters, GpuContext};
pub use culling::tile_lists;
pub use formats::Precision;
pub use renderer::{GpuRenderer, PendingFrame};
