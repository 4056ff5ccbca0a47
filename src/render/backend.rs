//! Which renderer a job asks for: a graphics API for the GPU renderer, or the CPU
//! reference. The command line's names for them are in `cli.rs`.

/// What renders the frames: the GPU through one graphics API, or the CPU reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// The best adapter found on Vulkan or GL (`WGPU_BACKEND` narrows the search).
    #[default]
    Auto,
    /// Vulkan only (lavapipe on a machine without a GPU).
    Vulkan,
    /// OpenGL / GLES through EGL only (llvmpipe on a machine without a GPU).
    Gl,
    /// The CPU reference renderer (f64, slow): no GPU at all.
    Cpu,
}

impl BackendChoice {
    /// Every choice, in the order `--help` lists them.
    pub const ALL: [BackendChoice; 4] =
        [BackendChoice::Auto, BackendChoice::Vulkan, BackendChoice::Gl, BackendChoice::Cpu];

    /// The name the command line and the manifest use.
    pub fn name(self) -> &'static str {
        match self {
            BackendChoice::Auto => "auto",
            BackendChoice::Vulkan => "vulkan",
            BackendChoice::Gl => "gl",
            BackendChoice::Cpu => "cpu",
        }
    }

    /// The wgpu backends searched for an adapter (none for the CPU reference).
    pub fn backends(self) -> wgpu::Backends {
        match self {
            BackendChoice::Auto => {
                wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN | wgpu::Backends::GL)
            }
            BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            BackendChoice::Gl => wgpu::Backends::GL,
            BackendChoice::Cpu => wgpu::Backends::empty(),
        }
    }
}
