//! What renders a job's frames: the GPU pipeline, or the CPU reference when asked for or
//! when `auto` finds no adapter. Both give linear float images of the same frame states.

use crate::adapter::AdapterRecord;
use crate::image::ImageF32;
use crate::render::ReferenceRenderer;
use crate::render::{BackendChoice, GpuContext, GpuRenderer, PendingFrame, ShaderSource, Skips};
use crate::scene::{FrameState, Scene};
use crate::shader;
use crate::{Error, Result};

/// A renderer just opened: what it runs on, and what the user should be told about it.
pub struct Opened {
    pub renderer: FrameRenderer,
    pub adapter: AdapterRecord,
    /// Said once, by the caller (a fallback to the CPU, gizmos the CPU cannot draw).
    pub warnings: Vec<String>,
}

/// A frame started by [`FrameRenderer::submit`].
pub enum Submitted {
    Gpu(PendingFrame),
    Ready(ImageF32),
}

/// What renders the frames: the GPU, or the CPU reference.
pub enum FrameRenderer {
    Gpu(Box<GpuRenderer>),
    Cpu,
}

impl FrameRenderer {
    /// The renderer `choice` asks for; `auto` falls back to the CPU reference, with a
    /// warning, when there is no adapter.
    pub fn open(choice: BackendChoice, scene: &Scene, shader: &ShaderSource) -> Result<Opened> {
        Self::open_with(choice, scene, shader, Skips::default())
    }

    /// [`FrameRenderer::open`] with the skips chosen.
    pub fn open_with(
        choice: BackendChoice,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
    ) -> Result<Opened> {
        let cpu = |mut warnings: Vec<String>| -> Result<Opened> {
            ReferenceRenderer::check_size(scene)?;
            if scene.settings.show_lights {
                warnings.push(
                    "the CPU reference renderer draws no light gizmos (show_lights); render on \
                     a GPU backend to see them"
                        .into(),
                );
            }
            Ok(Opened { renderer: FrameRenderer::Cpu, adapter: cpu_adapter(), warnings })
        };
        let ctx = match choice {
            BackendChoice::Cpu => return cpu(Vec::new()),
            BackendChoice::Auto => match GpuContext::new(choice) {
                Ok(ctx) => ctx,
                Err(Error::NoAdapter(_)) => {
                    return cpu(vec![
                        "no GPU adapter found; rendering with the CPU reference renderer (slow; \
                         `footlight info` says why)"
                            .into(),
                    ]);
                }
                Err(e) => return Err(e),
            },
            _ => GpuContext::new(choice)?,
        };
        let adapter = AdapterRecord {
            name: ctx.info.name.clone(),
            backend: format!("{:?}", ctx.info.backend),
            device_type: format!("{:?}", ctx.info.device_type),
            driver: ctx.info.driver.clone(),
            driver_info: ctx.info.driver_info.clone(),
        };
        let renderer = GpuRenderer::with_skips(ctx, scene, shader, skips)?;
        Ok(Opened {
            renderer: FrameRenderer::Gpu(Box::new(renderer)),
            adapter,
            warnings: Vec::new(),
        })
    }

    /// A renderer for a changed scene or shader, on the same device, keeping what did not
    /// change (see [`GpuRenderer::rebuild`]); `self` is untouched on error.
    pub fn rebuild(&self, scene: &Scene, shader: &ShaderSource) -> Result<Self> {
        match self {
            FrameRenderer::Gpu(gpu) => {
                Ok(FrameRenderer::Gpu(Box::new(gpu.rebuild(scene, shader)?)))
            }
            FrameRenderer::Cpu => {
                ReferenceRenderer::check_size(scene)?;
                Ok(FrameRenderer::Cpu)
            }
        }
    }

    /// Rebuilds the pipeline from new shader text (the CPU reference only checks it); on
    /// error the old pipeline stays.
    pub fn set_shader(&mut self, shader: &ShaderSource) -> Result<()> {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.set_shader(shader),
            FrameRenderer::Cpu => {
                shader::check_wgsl(&shader::with_library(&shader.text), &shader.path)
            }
        }
    }

    /// Whether the last build or `set_shader` compiled a GPU pipeline.
    pub fn compiled_pipeline(&self) -> bool {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.compiled_pipeline(),
            FrameRenderer::Cpu => false,
        }
    }

    pub fn render(&mut self, scene: &Scene, frame: &FrameState) -> Result<ImageF32> {
        let submitted = self.submit(scene, frame)?;
        self.finish(submitted)
    }

    /// Starts a frame: on the GPU, submitted and not waited for (see
    /// [`GpuRenderer::submit`]); the CPU reference renders it at once.
    pub fn submit(&mut self, scene: &Scene, frame: &FrameState) -> Result<Submitted> {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.submit(scene, frame).map(Submitted::Gpu),
            FrameRenderer::Cpu => {
                Ok(Submitted::Ready(ReferenceRenderer::render(scene, frame).to_f32()))
            }
        }
    }

    pub fn finish(&mut self, submitted: Submitted) -> Result<ImageF32> {
        match (self, submitted) {
            (FrameRenderer::Gpu(gpu), Submitted::Gpu(p)) => gpu.finish(p),
            (_, Submitted::Ready(image)) => Ok(image),
            (FrameRenderer::Cpu, Submitted::Gpu(_)) => {
                Err(Error::Internal("a GPU frame finished on the CPU renderer".into()))
            }
        }
    }

    pub fn describe(&self) -> String {
        match self {
            FrameRenderer::Gpu(gpu) => gpu.context().describe(),
            FrameRenderer::Cpu => "the CPU reference renderer".into(),
        }
    }
}

fn cpu_adapter() -> AdapterRecord {
    AdapterRecord {
        name: "footlight CPU reference renderer (f64)".into(),
        backend: "cpu".into(),
        device_type: "Cpu".into(),
        driver: format!("footlight {}", env!("CARGO_PKG_VERSION")),
        driver_info: format!("{} threads", rayon::current_num_threads()),
    }
}
