//! Speed of the CPU reference renderer, so the GPU path's speed can be quoted against it at
//! equal error. `cargo bench --bench reference` prints the machine, then criterion's
//! figures per frame for the bench scene and the demo at two sizes.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use footlight::render::reference::ReferenceRenderer;
use footlight::script::{load_scene, ScriptLimits};

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{cpu}, {} rayon threads", rayon::current_num_threads())
}

fn reference(c: &mut Criterion) {
    println!("machine: {}", machine());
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
