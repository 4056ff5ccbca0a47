//! What textures cost: the bench scene against the same scene with every material textured
//! (scripts/bench_textured.rhai: diffuse maps), and that scene with a specular map on every
//! sphere too, 48 frames at 640x360, on Vulkan and on GL.
//!
//!     cargo bench --bench textures      (FOOTLIGHT_BENCH_ROUNDS=N: rounds, default 7)
//!
//! Three figures for each backend, the scenes alternating round by round, medians:
//! - render: the renderer alone in this process (submit, draw, read back the float image;
//!   no encoding, no files), milliseconds a frame;
//! - its CPU time (every thread of the process, the rasterizer's too), which moves less
//!   than wall time on a busy machine;
//! - process: a whole `footlight render` of the 48 frames (the release binary), which also
//!   loads the textures and encodes the PNGs (the textured frames hold more detail, so they
//!   compress more slowly).

mod common;

use std::path::Path;

use footlight::render::{BackendChoice, Skips};

use common::timing::{compare, script, Variant};

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(7);
    println!("machine: {}", common::machine());
    let plain = script("bench_scene.rhai");
    let textured = script("bench_textured.rhai");
    // The specular variant beside the scripts' folder (target/ is one level down too, so
    // its relative texture paths hold), written from the textured one.
    let specular =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_textured_specular.rhai");
    let text = std::fs::read_to_string(&textured).unwrap();
    let with_specular = text.replace(
        "diffuse_map: \"../assets/textures/snow.png\",",
        "diffuse_map: \"../assets/textures/snow.png\", \
         specular_map: \"../assets/textures/snow_sparkle.png\",",
    );
    assert_ne!(text, with_specular, "the spheres' material is where this bench expects it");
    std::fs::write(&specular, with_specular).unwrap();
    let skips = Skips::default();
    let variants = [
        Variant { label: "untextured", script: &plain, extra: &[], skips },
        Variant { label: "diffuse maps", script: &textured, extra: &[], skips },
        Variant { label: "diffuse and specular maps", script: &specular, extra: &[], skips },
    ];
    for backend in BackendChoice::built() {
        compare(&variants, backend, rounds);
    }
}
