//! footlight: run Rhai scripts that build and animate lit 3D scenes, render their frames
//! offscreen through a wgpu Phong pipeline, and write them as image files.
//!
//! Data flows one way, and each module knows only the one before it:
//!
//! ```text
//! script (Rhai) -> scene (plain data) -> frame (state at time t) -> render -> image -> output
//! ```

pub mod accuracy;
pub mod bench;
pub mod builtin;
pub mod check;
pub mod cli;
pub mod commands;
pub mod error;
pub mod gallery;
pub mod image;
pub mod job;
pub mod numbers;
pub mod output;
pub mod process;
pub mod render;
pub mod scene;
pub mod script;
pub mod serve;
pub mod shader;
pub mod watch;

pub use error::{Error, Result, SourceLoc};
