//! `footlight info`: adapters and backends, the one that would be used and why.

use crate::cli::InfoArgs;
use crate::render::{describe_adapter, enumerate_adapters};
use crate::render::{BackendChoice, GpuContext};
use crate::Error;

pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let choice = args.backend.backend;
    println!("footlight {}", env!("CARGO_PKG_VERSION"));
    for (name, backends) in [("Vulkan", wgpu::Backends::VULKAN), ("GL", wgpu::Backends::GL)] {
        let adapters = enumerate_adapters(backends);
        println!("{name}: {} adapter(s)", adapters.len());
        for a in &adapters {
            println!("  - {}", describe_adapter(a));
        }
    }
    if let Ok(value) = std::env::var("WGPU_BACKEND") {
        println!("WGPU_BACKEND={value} narrows --backend auto to those backends");
    }
    if choice == BackendChoice::Cpu {
        println!("--backend cpu uses the CPU reference renderer (f64, no GPU)");
        return Ok(());
    }
    println!(
        "--backend {} searches {:?} and takes the highest-performance adapter \
         (WGPU_POWER_PREF changes the preference):",
        choice.name(),
        choice.backends()
    );
    match GpuContext::new(choice) {
        Ok(ctx) => println!("  would use {}", ctx.describe()),
        Err(Error::NoAdapter(why)) if choice == BackendChoice::Auto => {
            println!("  no adapter: {why}");
            println!("  would fall back to the CPU reference renderer (f64, slow)");
        }
        Err(e) => return Err(e.into()),
    }
    Ok(())
}
