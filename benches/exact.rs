//! What exact spheres cost against meshes: the bench scene as it is (25 spheres of 64x32
//! segments), with 32x16 spheres (footlight's default mesh until spheres became exact),
//! and with exact spheres
//! (scripts/bench_exact.rhai), 48 frames at 640x360, on Vulkan and on GL.
//!
//!     cargo bench --bench exact      (FOOTLIGHT_BENCH_ROUNDS=N: rounds, default 7)
//!
//! The figures are those of `cargo bench --bench textures` (benches/common/timing.rs):
//! the renderer alone (milliseconds a frame), its CPU time, and a whole `footlight
//! render`, the scenes alternating round by round, medians.

mod common;

use std::path::Path;

use footlight::render::{BackendChoice, Skips};

use common::timing::{compare, script, Variant};

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(7);
    println!("machine: {}", common::machine());
    let dense = script("bench_scene.rhai");
    let exact = script("bench_exact.rhai");
    // The mesh a sphere was by default before exact ones (32x16), written beside the
    // scripts' build folder from the scene.
    let coarse = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_scene_32x16.rhai");
    let text = std::fs::read_to_string(&dense).unwrap();
    let coarse_spheres = text.replace("segments: 64, rings: 32,", "segments: 32, rings: 16,");
    assert_ne!(text, coarse_spheres, "the spheres are where this bench expects them");
    std::fs::write(&coarse, coarse_spheres).unwrap();
    let skips = Skips::default();
    let variants = [
        Variant { label: "64x32 meshes", script: &dense, extra: &[], skips },
        Variant { label: "32x16 meshes", script: &coarse, extra: &[], skips },
        Variant { label: "exact spheres", script: &exact, extra: &[], skips },
    ];
    for backend in BackendChoice::built() {
        compare(&variants, backend, rounds);
    }
}
