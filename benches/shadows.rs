//! What shadows cost: the bench scene against the same scene with its directional and spot
//! lights casting shadows (scripts/bench_shadows.rhai, default settings: the hard filter),
//! that scene with PCF, and that scene with its maps drawn again every frame
//! (`--no-skip=shadows`), 48 frames at 640x360, on Vulkan and on GL.
//!
//!     cargo bench --bench shadows      (FOOTLIGHT_BENCH_ROUNDS=N: rounds, default 7)
//!
//! The bench scene's casting lights and objects never move (only the two point lights do,
//! and they cast none), so by default the maps are drawn in the first frame only; the last
//! variant shows what each frame would cost without that skip. Three figures for each,
//! the variants alternating round by round, medians: the renderer alone in this process
//! (ms a frame), its CPU time, and a whole `footlight render` (the release binary).

mod common;

use std::path::Path;

use footlight::render::{BackendChoice, Skips};

use common::timing::{compare, script, Variant};

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(7);
    println!("machine: {}", common::machine());
    let plain = script("bench_scene.rhai");
    let shadowed = script("bench_shadows.rhai");
    let pcf = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench_shadows_pcf.rhai");
    let text = std::fs::read_to_string(&shadowed).unwrap();
    let with_pcf =
        text.replace("cast_shadows: true,", "cast_shadows: true, shadow_filter: \"pcf\",");
    assert_ne!(text, with_pcf, "the lights are where this bench expects them");
    std::fs::write(&pcf, with_pcf).unwrap();
    let skips = Skips::default();
    let variants = [
        Variant { label: "no shadows", script: &plain, extra: &[], skips },
        Variant { label: "shadows (hard)", script: &shadowed, extra: &[], skips },
        Variant { label: "shadows (PCF)", script: &pcf, extra: &[], skips },
        Variant {
            label: "hard, maps drawn every frame",
            script: &shadowed,
            extra: &["--no-skip=shadows"],
            skips: Skips { shadow_maps: false, ..skips },
        },
    ];
    for backend in BackendChoice::built() {
        compare(&variants, backend, rounds);
    }
}
