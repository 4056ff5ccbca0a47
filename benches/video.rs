//! What a video costs beside the PNG frames: whole `footlight render` runs of the bench
//! scene (scripts/bench_scene.rhai, 48 frames at 640x360) writing PNG frames, against the
//! same render writing only `--video` (.mp4 through ffmpeg, .apng, .gif), on Vulkan and GL;
//! the animated PNG's size against the PNG frames'; and the GIF of the demo against its PNG
//! frames (PSNR of every frame, decoded by the `gif` crate; its total duration).
//!
//!     cargo bench --bench video   (FOOTLIGHT_BENCH_ROUNDS=N, default 3; needs ffmpeg)

mod common;

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use common::timing::{median, script};

/// Seconds for `footlight render SCRIPT` with `args`.
fn run(script: &Path, backend: &str, args: &[&str]) -> f64 {
    let started = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_footlight"))
        .arg("render")
        .arg(script)
        .args(["--backend", backend, "-q"])
        .args(args)
        .status()
        .expect("footlight starts");
    assert!(status.success(), "footlight render {} {args:?} failed", script.display());
    started.elapsed().as_secs_f64()
}

fn psnr(a: &[u8], b: &[u8]) -> f64 {
    let mse =
        a.iter().zip(b).map(|(x, y)| (*x as f64 - *y as f64).powi(2)).sum::<f64>() / a.len() as f64;
    10.0 * (255.0f64 * 255.0 / mse.max(1e-12)).log10()
}

fn frame_sizes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
        .map(|e| e.metadata().unwrap().len())
        .sum()
}

/// The demo as PNG frames and as a GIF: the lowest PSNR of a GIF frame against its PNG
/// frame, and the GIF's duration against `frames / fps`.
fn gif_of_the_demo(dir: &Path) {
    let demo = script("demo.rhai");
    let frames = dir.join("demo_frames");
    let gif = dir.join("demo.gif");
    let first = footlight::render::BackendChoice::built()[0].name();
    run(&demo, first, &["--out", frames.to_str().unwrap(), "--video", gif.to_str().unwrap()]);
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    let (mut k, mut lowest, mut centiseconds) = (0, f64::INFINITY, 0u32);
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        let png = image::open(frames.join(format!("frame_{k:04}.png"))).unwrap().to_rgb8();
        let rgb: Vec<u8> = frame.buffer.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        lowest = lowest.min(psnr(png.as_raw(), &rgb));
        centiseconds += frame.delay as u32;
        k += 1;
    }
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(frames.join("manifest.json")).unwrap())
            .unwrap();
    let fps = manifest["settings"]["fps"].as_f64().unwrap();
    println!(
        "demo GIF: {k} frames, lowest PSNR {lowest:.1} dB, {} ms long against {:.1} ms for \
         {k} frames at {fps} fps, {} bytes",
        centiseconds * 10,
        k as f64 * 1e3 / fps,
        std::fs::metadata(&gif).unwrap().len()
    );
}

fn main() {
    let rounds: usize =
        std::env::var("FOOTLIGHT_BENCH_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(3);
    println!("machine: {}", common::machine());
    let dir = std::env::temp_dir().join("footlight-bench-video");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bench = script("bench_scene.rhai");
    let out = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let variants: [(&str, Vec<String>); 4] = [
        ("PNG frames", vec!["--out".into(), out("frames")]),
        (".mp4 only", vec!["--video".into(), out("bench.mp4")]),
        (".apng only", vec!["--video".into(), out("bench.apng")]),
        (".gif only", vec!["--video".into(), out("bench.gif")]),
    ];
    for backend in footlight::render::BackendChoice::built().iter().map(|b| b.name()) {
        let mut times = vec![Vec::new(); variants.len()];
        for round in 0..rounds {
            for k in (0..variants.len()).map(|i| (i + round) % variants.len()) {
                let args: Vec<&str> = variants[k].1.iter().map(String::as_str).collect();
                times[k].push(run(&bench, backend, &args));
            }
        }
        let times: Vec<f64> = times.into_iter().map(median).collect();
        println!("{backend}: bench scene, 48 frames at 640x360, whole render, median of {rounds}:");
        for (k, (what, _)) in variants.iter().enumerate() {
            println!("  {what:<12} {:.2} s ({:.2}x the PNG frames)", times[k], times[k] / times[0]);
        }
    }
    let pngs = frame_sizes(&dir.join("frames"));
    let apng = std::fs::metadata(dir.join("bench.apng")).unwrap().len();
    println!(
        "bench scene: animated PNG {apng} bytes, the 48 PNG frames {pngs} bytes ({:.3}x)",
        apng as f64 / pngs as f64
    );
    gif_of_the_demo(&dir);
}
