//! Renderers: the wgpu pipeline (gpu) and the f64 CPU reference (reference).

pub mod frames;
pub mod gizmos;
pub mod gpu;
pub mod reference;
pub mod shadow;
