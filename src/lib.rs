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

/// Digests of bytes and files: the quick hash that tells a change, the manifest's SHA-256.
pub mod hash;

/// Files written whole or not at all (a temporary name, then a rename).
pub mod atomic;

/// The record of the adapter a render ran on.
pub mod adapter;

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

/// The sinks frames go to: frame files and their names, encoders, the manifest, resuming
/// and verifying a job's folder, and video (animated PNG, GIF, ffmpeg's MP4 and WebM).
pub mod output;

// What ties the layers together.
/// The one orchestrator: a render job (script -> frames in the sinks) and the frame loop
/// that drives a renderer over frames, for every command and test.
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
