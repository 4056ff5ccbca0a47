//! Speed of the CPU reference renderer, so the GPU path's speed can be quoted against it at
//! equal error. `cargo bench --bench reference` prints the machine, then criterion's
//! figures per frame for the bench scene and the demo at two sizes.

mod common;

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use footlight::render::ReferenceRenderer;
use footlight::script::{load_scene, ScriptLimits};

fn reference(c: &mut Criterion) {
    println!("machine: {}, {} rayon threads", common::machine(), rayon::current_num_threads());
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for script in ["scripts/bench_scene.rhai", "scripts/demo.rhai"] {
        let mut scene = load_scene(&root.join(script), &ScriptLimits::default()).unwrap().scene;
        for (w, h) in [(160, 90), (640, 360)] {
            scene.settings.width = w;
            scene.settings.height = h;
            let frame = scene.frame(0).unwrap();
            let name = format!("reference {} {w}x{h}", script.trim_start_matches("scripts/"));
            c.bench_function(&name, |b| b.iter(|| ReferenceRenderer::render(&scene, &frame)));
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = reference
}
criterion_main!(benches);
