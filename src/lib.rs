//! footlight: run Rhai scripts that build and animate lit 3D scenes, render their frames
//! offscreen through a wgpu Phong pipeline, and write them as image files.
//!
//! Data flows one way, and each module knows only those before it; docs/architecture.md
//! follows one frame through them.
//!
//! ```text
//! script (Rhai) -> scene (plain data) -> frame (state at time t) -> render -> image -> output
//! ```

// Foundations every layer uses.
/// The one error type: located user errors, GPU, I/O, internal bugs.
pub mod error;

/// Numbers typed by users: decimal, finite, ranged; the frame cap.
pub mod numbers;

/// WGSL as text: parsed and validated with naga, no device needed.
pub mod shader;

/// Linear float images and their encodings (a scene's settings choose one; renderers
/// produce them; output encodes them).
pub mod image;

// The layers, in the order a frame passes through them.
/// Rhai: runs a script, checks every value, builds the scene.
pub mod script;

/// Plain data; `scene::frame` evaluates it at one time.
pub mod scene;

/// Which frames a job renders: the frames asked for, and a shard's share.
pub mod frames;

/// The wgpu pipeline, the f64 CPU reference, and the choice between them.
pub mod render;

/// Frame files (atomic), the encoder pool and writer, the manifest.
pub mod output;

/// Animations as one file: animated PNG, GIF, and ffmpeg's MP4 and WebM.
pub mod video;

// What ties the layers together.
/// A render job: script -> frames on disk, for every command and test.
pub mod job;

/// GPU frames against the reference: the error figures.
pub mod accuracy;

/// The demo and bench scene compiled into the binary.
pub mod builtin;

// The tools built on jobs.
/// Time against error over the quality settings.
pub mod bench;

/// Golden-image regression checks.
pub mod check;

/// One picture per example script, and the page.
pub mod gallery;

/// The live preview page.
pub mod serve;

/// Re-render on every change of the script, shader or assets.
pub mod watch;

// The binary's side: the command line and its adapters to the library.
pub mod cli;

pub mod commands;

pub mod process;

pub use error::{Error, Result, SourceLoc};
