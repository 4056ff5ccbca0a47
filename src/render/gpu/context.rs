//! Finding an adapter and opening a device, and what the device's limits allow. GPU errors
//! are collected instead of panicking (wgpu's default handler panics), so every failure
//! reaches the user as an error.

use std::sync::{Arc, Mutex};

use super::readback;
use crate::render::backend::{built_backends, pick_adapter, set_list};
use crate::render::BackendChoice;
use crate::scene::Scene;
use crate::{Error, Result};

fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    desc.backends = backends;
    wgpu::Instance::new(desc)
}

/// Every adapter wgpu finds on `backends`.
pub fn enumerate_adapters(backends: wgpu::Backends) -> Vec<wgpu::AdapterInfo> {
    let instance = instance(backends);
    pollster::block_on(instance.enumerate_adapters(backends)).iter().map(|a| a.get_info()).collect()
}

/// One line about an adapter: name, backend, type, driver.
pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    let driver = [info.driver.as_str(), info.driver_info.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(" ");
    let driver = if driver.is_empty() { String::new() } else { format!(", driver {driver}") };
    format!("{} ({:?}, {:?}{driver})", info.name, info.backend, info.device_type)
}

/// The adapter `choice` renders on: among those its backends offer, the best device type
/// for the power preference (`WGPU_POWER_PREF`, default high performance), the platform's
/// native API first on a tie ([`pick_adapter`]).
pub fn choose_adapter(choice: BackendChoice) -> Result<wgpu::Adapter> {
    let backends = choice.backends();
    let mut adapters = pollster::block_on(instance(backends).enumerate_adapters(backends));
    let found: Vec<_> = adapters
        .iter()
        .map(|a| {
            let info = a.get_info();
            (info.backend, info.device_type)
        })
        .collect();
    match pick_adapter(&found, power_preference(), built_backends()) {
        Some(i) => Ok(adapters.swap_remove(i)),
        None => Err(Error::NoAdapter(no_adapter_message(choice))),
    }
}

/// The power preference adapters are ranked by: `WGPU_POWER_PREF`, else high performance.
pub fn power_preference() -> wgpu::PowerPreference {
    wgpu::PowerPreference::from_env().unwrap_or(wgpu::PowerPreference::HighPerformance)
}

/// What to tell a user whose machine offers no adapter.
pub fn no_adapter_message(choice: BackendChoice) -> String {
    let found = enumerate_adapters(wgpu::Backends::all());
    let list = if found.is_empty() {
        "  (none)".to_string()
    } else {
        found.iter().map(|a| format!("  - {}", describe_adapter(a))).collect::<Vec<_>>().join("\n")
    };
    format!(
        "no GPU adapter found for --backend {} (searched: {}).\nAdapters found on any \
         backend:\n{list}\n{}; then check with `footlight info`.",
        choice.name(),
        set_list(choice.backends()),
        install_hint(),
    )
}

/// What to install for an adapter, on the platform of this build.
fn install_hint() -> &'static str {
    if cfg!(target_vendor = "apple") {
        "Metal comes with macOS; footlight's shaders need macOS 10.14 or later (MSL 2.1)"
    } else if cfg!(windows) {
        "install the GPU vendor's driver (DX12 comes with Windows 10 and later; without a GPU, \
         Windows' WARP rasterizer is a DX12 adapter)"
    } else {
        "on a machine without a GPU, install a software rasterizer: Mesa's lavapipe for Vulkan \
         (Debian/Ubuntu: apt-get install mesa-vulkan-drivers) or llvmpipe for GL (libegl-mesa0)"
    }
}

/// An open device and where errors it reports go. Clones share the device (wgpu handles
/// are reference-counted), so a rebuilt renderer keeps the device of the one it replaces.
#[derive(Clone)]
pub struct GpuContext {
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    errors: Arc<Mutex<Vec<String>>>,
}

impl GpuContext {
    pub fn new(choice: BackendChoice) -> Result<Self> {
        if choice == BackendChoice::Cpu {
            return Err(Error::NoAdapter("--backend cpu uses no GPU adapter".into()));
        }
        if let Some(why) = choice.not_built() {
            return Err(Error::NoAdapter(why));
        }
        let adapter = choose_adapter(choice)?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("footlight device"),
            required_features: wgpu::Features::empty(),
            // The adapter's own limits, so large scenes work wherever the hardware allows.
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| {
            Error::Gpu(format!("cannot open a device on {}: {e}", describe_adapter(&info)))
        })?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut errors) = sink.lock() {
                errors.push(e.to_string());
            }
        }));
        Ok(Self { adapter, device, queue, info, errors })
    }

    /// Errors the device reported since the last call; an error when there were any.
    pub fn check_errors(&self, what: &str) -> Result<()> {
        let errors = match self.errors.lock() {
            Ok(mut e) => std::mem::take(&mut *e),
            Err(_) => return Err(Error::Gpu("internal: the GPU error log is poisoned".into())),
        };
        if errors.is_empty() {
            Ok(())
        } else {
            Err(Error::Gpu(format!("{what} failed on the GPU: {}", errors.join("; "))))
        }
    }

    pub fn describe(&self) -> String {
        describe_adapter(&self.info)
    }
}

/// An error about the scene's size, at the `settings` call when there is one.
pub fn size_error(scene: &Scene, message: String) -> Error {
    match &scene.settings.loc {
        Some(loc) => Error::located(loc.clone(), message),
        None => Error::User(format!("{}: {message}", scene.script.display())),
    }
}

/// Whether the scene's image fits the device: its side and its readback buffer.
pub fn check_image_size(ctx: &GpuContext, scene: &Scene) -> Result<()> {
    let limits = ctx.device.limits();
    let s = &scene.settings;
    let max = limits.max_texture_dimension_2d;
    if s.width > max || s.height > max {
        return Err(size_error(
            scene,
            format!(
                "settings: {}x{} is larger than {} allows ({max} pixels a side); use a smaller \
                 width and height",
                s.width,
                s.height,
                ctx.describe()
            ),
        ));
    }
    let bytes_per_pixel = if s.samples > 1 { 8 } else { 16 };
    let readback =
        readback::padded_bytes_per_row(s.width, bytes_per_pixel) as u64 * s.height as u64;
    if readback > limits.max_buffer_size {
        return Err(size_error(
            scene,
            format!(
                "settings: a {}x{} frame needs a {readback}-byte readback buffer, more than {} \
                 allows ({} bytes)",
                s.width,
                s.height,
                ctx.describe(),
                limits.max_buffer_size
            ),
        ));
    }
    Ok(())
}
