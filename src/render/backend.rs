//! Which renderer a job asks for: a graphics API for the GPU renderer, or the CPU
//! reference; which APIs each platform's build has; and how `auto` picks an adapter among
//! them (docs/architecture.md, "Backends"). The command line's names are in `cli.rs`.

use wgpu::{Backend, DeviceType, PowerPreference};

/// What renders the frames: the GPU through one graphics API, or the CPU reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// The best adapter of this build's APIs, the platform's native one first on a tie
    /// (`WGPU_BACKEND` narrows the search).
    #[default]
    Auto,
    /// Vulkan only (lavapipe on a machine without a GPU).
    Vulkan,
    /// Metal only (macOS builds).
    Metal,
    /// Direct3D 12 only (Windows builds).
    Dx12,
    /// OpenGL / GLES only (EGL on Linux, WGL on Windows; llvmpipe without a GPU).
    Gl,
    /// The CPU reference renderer (f64, slow): no GPU at all.
    Cpu,
}

/// The platforms footlight is built for and the graphics APIs each build has, native first:
/// the order `auto` prefers on a tie. Cargo.toml enables the same APIs per target.
pub const PLATFORMS: [(&str, &[Backend]); 3] = [
    ("Linux", &[Backend::Vulkan, Backend::Gl]),
    ("Windows", &[Backend::Dx12, Backend::Vulkan, Backend::Gl]),
    ("macOS", &[Backend::Metal]),
];

/// The platform this build is for, as [`PLATFORMS`] names it.
pub const THIS_PLATFORM: &str = if cfg!(target_vendor = "apple") {
    "macOS"
} else if cfg!(windows) {
    "Windows"
} else {
    "Linux"
};

/// The graphics APIs this build has, native first.
pub fn built_backends() -> &'static [Backend] {
    PLATFORMS.iter().find(|(name, _)| *name == THIS_PLATFORM).map_or(&[], |(_, apis)| apis)
}

/// The name footlight's messages use for a graphics API.
pub fn api_name(backend: Backend) -> &'static str {
    match backend {
        Backend::Vulkan => "Vulkan",
        Backend::Metal => "Metal",
        Backend::Dx12 => "DX12",
        Backend::Gl => "GL",
        Backend::BrowserWebGpu => "WebGPU",
        Backend::Noop => "no-op",
    }
}

/// `apis` as a list for a sentence: "Vulkan, GL".
pub fn api_list(apis: &[Backend]) -> String {
    apis.iter().map(|&b| api_name(b)).collect::<Vec<_>>().join(", ")
}

/// The APIs of `set` this build has, native first, as a list for a sentence.
pub fn set_list(set: wgpu::Backends) -> String {
    let apis: Vec<Backend> =
        built_backends().iter().copied().filter(|&b| set.contains(b.into())).collect();
    if apis.is_empty() {
        "no API of this build".into()
    } else {
        api_list(&apis)
    }
}

fn as_set(apis: &[Backend]) -> wgpu::Backends {
    apis.iter().fold(wgpu::Backends::empty(), |set, &b| set | wgpu::Backends::from(b))
}

impl BackendChoice {
    /// Every choice, in the order `--help` lists them.
    pub const ALL: [BackendChoice; 6] = [
        BackendChoice::Auto,
        BackendChoice::Vulkan,
        BackendChoice::Metal,
        BackendChoice::Dx12,
        BackendChoice::Gl,
        BackendChoice::Cpu,
    ];

    /// The name the command line and the manifest use.
    pub fn name(self) -> &'static str {
        match self {
            BackendChoice::Auto => "auto",
            BackendChoice::Vulkan => "vulkan",
            BackendChoice::Metal => "metal",
            BackendChoice::Dx12 => "dx12",
            BackendChoice::Gl => "gl",
            BackendChoice::Cpu => "cpu",
        }
    }

    /// The one graphics API this choice names (none for `auto` and `cpu`).
    pub fn api(self) -> Option<Backend> {
        match self {
            BackendChoice::Vulkan => Some(Backend::Vulkan),
            BackendChoice::Metal => Some(Backend::Metal),
            BackendChoice::Dx12 => Some(Backend::Dx12),
            BackendChoice::Gl => Some(Backend::Gl),
            BackendChoice::Auto | BackendChoice::Cpu => None,
        }
    }

    /// The choice of one graphics API.
    pub fn of_api(backend: Backend) -> Option<BackendChoice> {
        BackendChoice::ALL.into_iter().find(|c| c.api() == Some(backend))
    }

    /// The GPU choices this build has, native first (what a benchmark runs on each of).
    pub fn built() -> Vec<BackendChoice> {
        built_backends().iter().filter_map(|&b| BackendChoice::of_api(b)).collect()
    }

    /// The wgpu backends searched for an adapter: this build's APIs (for `auto`, those
    /// `WGPU_BACKEND` names); none for the CPU reference or an API this build lacks.
    pub fn backends(self) -> wgpu::Backends {
        let built = as_set(built_backends());
        match self {
            BackendChoice::Auto => wgpu::Backends::from_env().unwrap_or(built) & built,
            BackendChoice::Cpu => wgpu::Backends::empty(),
            one => one.api().map_or(wgpu::Backends::empty(), |b| wgpu::Backends::from(b) & built),
        }
    }

    /// Why this build cannot use the API this choice names, when it cannot.
    pub fn not_built(self) -> Option<String> {
        let api = self.api()?;
        if built_backends().contains(&api) {
            return None;
        }
        let builds: Vec<&str> = PLATFORMS
            .iter()
            .filter(|(_, apis)| apis.contains(&api))
            .map(|(name, _)| *name)
            .collect();
        Some(format!(
            "--backend {}: this {THIS_PLATFORM} build of footlight has no {} (it has {}); \
             footlight builds {} for {} only",
            self.name(),
            api_name(api),
            api_list(built_backends()),
            api_name(api),
            builds.join(" and "),
        ))
    }
}

/// wgpu's rank of a device type for a power preference (lower is preferred): a real GPU
/// before one of unknown type ("Other", as GL reports), before a virtual one, before a CPU
/// rasterizer.
fn type_rank(device_type: DeviceType, preference: PowerPreference) -> u8 {
    let low_power = preference == PowerPreference::LowPower;
    match device_type {
        DeviceType::DiscreteGpu if low_power => 2,
        DeviceType::IntegratedGpu if low_power => 1,
        DeviceType::DiscreteGpu => 1,
        DeviceType::IntegratedGpu => 2,
        DeviceType::Other => 3,
        DeviceType::VirtualGpu => 4,
        DeviceType::Cpu => 5,
    }
}

/// The adapter `auto` takes among `found` (their backend and device type): the best device
/// type for `preference` (as wgpu ranks them; `None` ranks none), and on a tie the API
/// earliest in `order` (the platform's native one first), then the first found.
pub fn pick_adapter(
    found: &[(Backend, DeviceType)],
    preference: PowerPreference,
    order: &[Backend],
) -> Option<usize> {
    let api_rank = |b: Backend| order.iter().position(|&o| o == b).unwrap_or(order.len());
    let by_type = |t: DeviceType| match preference {
        PowerPreference::None => 0,
        p => type_rank(t, p),
    };
    (0..found.len()).min_by_key(|&i| (by_type(found[i].1), api_rank(found[i].0), i))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_build_has_the_apis_the_platform_table_names() {
        // Cargo.toml's per-target wgpu features against PLATFORMS: what wgpu was compiled
        // with on this target is the table's row for it.
        let compiled = wgpu::Instance::enabled_backend_features();
        assert_eq!(compiled, as_set(built_backends()), "Cargo.toml and PLATFORMS disagree");
        assert_eq!(BackendChoice::built().len(), built_backends().len());
    }

    #[test]
    fn a_real_gpu_wins_and_a_tie_goes_to_the_native_api() {
        use Backend::*;
        use DeviceType::*;
        let windows = [Dx12, Vulkan, Gl];
        let high = PowerPreference::HighPerformance;
        // The same discrete GPU through Vulkan and DX12: DX12, Windows' native API.
        assert_eq!(
            pick_adapter(&[(Vulkan, DiscreteGpu), (Dx12, DiscreteGpu)], high, &windows),
            Some(1)
        );
        // A discrete GPU beats an integrated one whatever the API's rank.
        let mixed = [(Dx12, IntegratedGpu), (Vulkan, DiscreteGpu), (Gl, Other)];
        assert_eq!(pick_adapter(&mixed, high, &windows), Some(1));
        assert_eq!(pick_adapter(&mixed, PowerPreference::LowPower, &windows), Some(0));
        // GL's "Other" beats a CPU rasterizer on Vulkan (wgpu's rule); two CPU
        // rasterizers (lavapipe, llvmpipe) tie and Vulkan, first on Linux, wins.
        let linux = [Vulkan, Gl];
        assert_eq!(pick_adapter(&[(Vulkan, Cpu), (Gl, Other)], high, &linux), Some(1));
        assert_eq!(pick_adapter(&[(Gl, Cpu), (Vulkan, Cpu)], high, &linux), Some(1));
        assert_eq!(
            pick_adapter(&[(Gl, Cpu), (Vulkan, DiscreteGpu)], PowerPreference::None, &linux),
            Some(1)
        );
        assert_eq!(pick_adapter(&[], high, &linux), None);
    }

    #[test]
    fn an_api_of_another_platform_is_refused_by_name() {
        for choice in BackendChoice::ALL {
            let Some(api) = choice.api() else { continue };
            if built_backends().contains(&api) {
                assert!(choice.not_built().is_none());
                assert_eq!(choice.backends(), wgpu::Backends::from(api));
            } else {
                let why = choice.not_built().unwrap();
                assert!(why.contains(api_name(api)) && why.contains(THIS_PLATFORM), "{why}");
                assert!(choice.backends().is_empty());
            }
        }
        assert!(BackendChoice::Cpu.backends().is_empty());
    }
}
