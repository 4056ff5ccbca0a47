//! Renderers: the wgpu pipeline (gpu).

pub mod gpu;
