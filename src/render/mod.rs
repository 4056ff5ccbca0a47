//! Rendering, behind one door: what the rest of footlight and its tests use is re-exported
//! here, and the GPU renderer (`gpu`) and the CPU reference (`reference`) are private to
//! this module, so the compiler keeps every caller on this side of it.
//!
//! - [`FrameRenderer`] renders a job's frames on the backend a [`BackendChoice`] picks;
//! - [`GpuRenderer`] and [`ReferenceRenderer`] are the two renderers it chooses between
//!   (benchmarks and tests open one directly), with the [`Skips`] and [`Precision`] that
//!   tune the GPU's;
//! - `gizmos` (the light gizmos' lines) and `shadow_views` (each casting light's views,
//!   fitted in f64) are shared by both renderers.

pub mod backend;
mod frame_renderer;
mod gizmos;
mod gpu;
mod reference;
mod shadow_views;
mod skips;

pub use crate::shader::ShaderSource;
pub use backend::BackendChoice;
pub use frame_renderer::{FrameRenderer, Opened, Submitted};
pub use gpu::{
    describe_adapter, enumerate_adapters, tile_lists, GpuContext, GpuRenderer, PendingFrame,
    Precision,
};
pub use reference::{ColorRange, Coverage, ReferenceImage, ReferenceRenderer};
pub use skips::{ranged_lights, Hidden, Skips, RANGED_TILES_FROM};
