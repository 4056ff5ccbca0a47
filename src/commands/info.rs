//! `footlight info`: the graphics APIs of this build and of the other platforms' builds,
//! the adapters found on each, the one that would be used and why.

use crate::cli::InfoArgs;
use crate::render::backend::{api_list, api_name, built_backends, set_list};
use crate::render::backend::{PLATFORMS, THIS_PLATFORM};
use crate::render::{describe_adapter, enumerate_adapters};
use crate::render::{BackendChoice, GpuContext};
use crate::Error;

pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let choice = args.backend.backend;
    println!("footlight {} ({THIS_PLATFORM} build)", env!("CARGO_PKG_VERSION"));
    for &api in built_backends() {
        let adapters = enumerate_adapters(wgpu::Backends::from(api));
        println!("{}: {} adapter(s)", api_name(api), adapters.len());
        for a in &adapters {
            println!("  - {}", describe_adapter(a));
        }
    }
    for (platform, apis) in PLATFORMS.iter().filter(|(p, _)| *p != THIS_PLATFORM) {
        println!("the {platform} build has {} (native first; not this build)", api_list(apis));
    }
    if let Ok(value) = std::env::var("WGPU_BACKEND") {
        println!("WGPU_BACKEND={value} narrows --backend auto to those backends");
    }
    if choice == BackendChoice::Cpu {
        println!("--backend cpu uses the CPU reference renderer (f64, no GPU)");
        return Ok(());
    }
    if let Some(why) = choice.not_built() {
        println!("{why}");
        return Ok(());
    }
    println!(
        "--backend {} searches {}: the highest-performance adapter (a discrete GPU, then an \
         integrated one, then one of unknown type, a virtual one, a CPU rasterizer; \
         WGPU_POWER_PREF=low puts integrated first), and on a tie the API listed first:",
        choice.name(),
        set_list(choice.backends()),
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
