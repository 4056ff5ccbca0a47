//! The Phong render pipeline: shader checked by naga first (for diagnostics with file, line
//! and column), then the bind group layouts of the fixed convention and the pipeline.

use std::num::NonZeroU64;
use std::path::Path;

use super::gpu_types::{FrameRaw, LightRaw, MaterialRaw, ObjectRaw, VertexRaw};
use crate::error::LocatedError;
use crate::{Error, Result, SourceLoc};

/// The shader that ships with footlight, and its name in messages.
pub const BUILTIN_SHADER: &str = include_str!("../../../shaders/phong.wgsl");
pub const BUILTIN_SHADER_PATH: &str = "shaders/phong.wgsl";

/// The colour target a frame is rendered into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorTarget {
    /// `Rgba32Float`: one sample, exact f32 (what accuracy is measured on).
    Float32,
    /// `Rgba32Uint` holding the bits of the f32 colour, where the adapter cannot render to
    /// `Rgba32Float` (wgpu's GL backend): one sample, the same exact values.
    Float32Bits,
    /// `Rgba16Float`, multisampled and resolved (multisampled `Rgba32Float` is optional in
    /// WebGPU; `Rgba16Float` is not).
    Float16Msaa,
}

impl ColorTarget {
    /// The target for `samples` samples on `adapter`.
    pub fn choose(adapter: &wgpu::Adapter, samples: u32) -> Self {
        if samples > 1 {
            return ColorTarget::Float16Msaa;
        }
        let features = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba32Float);
        if features
            .allowed_usages
            .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
        {
            ColorTarget::Float32
        } else {
            ColorTarget::Float32Bits
        }
    }

    pub fn format(self) -> wgpu::TextureFormat {
        match self {
            ColorTarget::Float32 => wgpu::TextureFormat::Rgba32Float,
            ColorTarget::Float32Bits => wgpu::TextureFormat::Rgba32Uint,
            ColorTarget::Float16Msaa => wgpu::TextureFormat::Rgba16Float,
        }
    }

    fn fragment_entry(self) -> &'static str {
        match self {
            ColorTarget::Float32Bits => "fs_main_bits",
            _ => "fs_main",
        }
    }

    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            ColorTarget::Float16Msaa => 8,
            _ => 16,
        }
    }
}

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Parses and validates WGSL with naga, turning its diagnostics into a located error that
/// carries naga's own report (with the offending line) as its message.
pub fn check_wgsl(source: &str, path: &Path) -> Result<()> {
    let shown = path.display().to_string();
    let module = naga::front::wgsl::parse_str(source).map_err(|e| {
        let loc = e.location(source);
        located(
            path,
            loc,
            e.message().to_string(),
            e.emit_to_string_with_path(source, &shown),
        )
    })?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    validator.validate(&module).map_err(|e| {
        let loc = e.location(source);
        located(
            path,
            loc,
            e.as_inner().to_string(),
            e.emit_to_string_with_path(source, &shown),
        )
    })?;
    Ok(())
}

fn located(
    path: &Path,
    loc: Option<naga::SourceLocation>,
    message: String,
    report: String,
) -> Error {
    let (line, column) = loc.map_or((0, 0), |l| {
        (l.line_number as usize, l.line_position as usize)
    });
    let mut e = LocatedError::new(SourceLoc::new(path, line, column), message);
    // naga's report already shows the source line with markers; keep it whole.
    e.source_line = None;
    e.message = format!("{}\n{}", e.message, report.trim_end());
    Error::Located(e)
}

/// How many lights of each type a scene has: the shader's override constants.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LightCounts {
    pub directional: u32,
    pub point: u32,
    pub spot: u32,
}

impl LightCounts {
    fn constants(&self) -> [(&'static str, f64); 3] {
        [
            ("DIRECTIONAL_COUNT", self.directional as f64),
            ("POINT_COUNT", self.point as f64),
            ("SPOT_COUNT", self.spot as f64),
        ]
    }
}

/// Bind group layouts: 0 frame + lights, 1 material, 2 object (dynamic offsets).
pub struct Layouts {
    pub frame: wgpu::BindGroupLayout,
    pub material: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
}

fn uniform_entry(binding: u32, size: usize, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: NonZeroU64::new(size as u64),
        },
        count: None,
    }
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Self {
        let frame = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame + lights layout"),
            entries: &[
                uniform_entry(0, size_of::<FrameRaw>(), false),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: NonZeroU64::new(size_of::<LightRaw>() as u64),
                    },
                    count: None,
                },
            ],
        });
        let material = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material layout"),
            entries: &[uniform_entry(0, size_of::<MaterialRaw>(), true)],
        });
        let object = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object layout"),
            entries: &[uniform_entry(0, size_of::<ObjectRaw>(), true)],
        });
        Self {
            frame,
            material,
            object,
        }
    }
}

/// Builds the pipeline from WGSL `source` (named `path` in errors), for `samples` samples.
pub fn create_pipeline(
    device: &wgpu::Device,
    layouts: &Layouts,
    source: &str,
    path: &Path,
    samples: u32,
    target: ColorTarget,
    light_counts: LightCounts,
) -> Result<wgpu::RenderPipeline> {
    check_wgsl(source, path)?;
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("phong shader"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("phong pipeline layout"),
        bind_group_layouts: &[
            Some(&layouts.frame),
            Some(&layouts.material),
            Some(&layouts.object),
        ],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("phong pipeline"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<VertexRaw>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &VertexRaw::ATTRIBUTES,
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            // No back-face culling (shading.md).
            cull_mode: None,
            ..Default::default()
        },
        // Reverse Z: depth 1 at the near plane, 0 at the far plane, cleared to 0 and tested
        // with Greater, which spreads f32 depth precision evenly over distance.
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some(target.fragment_entry()),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &light_counts.constants(),
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format: target.format(),
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(Error::Gpu(format!(
            "{}: the GPU refused the pipeline: {e}",
            path.display()
        )));
    }
    Ok(pipeline)
}
