//! The render pipelines: the Phong shader, checked by naga first (`crate::shader`, for
//! diagnostics with file, line and column), built for a [`PipelineKey`]; the exact
//! quadrics', the shadow pass's and the light gizmos'.

use std::sync::{Arc, OnceLock};

use super::formats::{ColorTarget, DEPTH_FORMAT, EXACT_FRONT_FORMAT};
use super::gpu_types::{GizmoVertexRaw, VertexExtraRaw, VertexRaw};
use super::key::{override_constants, ExactKinds, PipelineKey};
use super::layouts::Layouts;
use crate::render::Hidden;
use crate::shader::{parse_material, parse_wgsl, with_library, GIZMO_SHADER, SHADOW_SHADER};
use crate::{Error, Result, SourceLoc};

/// Which vertex and fragment entry points a pipeline uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stages {
    /// `vs_main` and `fs_main`: the built-in shading with uv and vertex colours (or a main
    /// shader of the user's without the plain stages).
    Full,
    /// `vs_plain` and `fs_plain`: the built-in shading passing only position and normal.
    Plain,
    /// `vs_textured` and `fs_textured`: position, normal and uv (textures without vertex
    /// colours).
    Textured,
    /// `vs_main` and a material's own `fs_material`.
    Material,
}

/// The fragment entry point: footlight's shading after `vs_main` or after `vs_plain`,
/// or a material's own.
fn fragment_entry(target: ColorTarget, stages: Stages) -> &'static str {
    let bits = target == ColorTarget::Float32Bits;
    match (stages, bits) {
        (Stages::Full, false) => "fs_main",
        (Stages::Full, true) => "fs_main_bits",
        (Stages::Plain, false) => "fs_plain",
        (Stages::Plain, true) => "fs_plain_bits",
        (Stages::Textured, false) => "fs_textured",
        (Stages::Textured, true) => "fs_textured_bits",
        (Stages::Material, false) => "fs_material",
        (Stages::Material, true) => "fs_material_bits",
    }
}

/// The pipelines of one key: the shading pipeline, and the depth-only pipeline of the
/// pre-pass when hidden fragments are kept from shading that way.
#[derive(Clone)]
pub(super) struct Pipelines {
    pub shade: wgpu::RenderPipeline,
    pub prepass: Option<wgpu::RenderPipeline>,
    /// The exact spheres' and cylinders' pipelines, for the kinds the scene has.
    pub exact: ByKind,
    /// The exact front pre-pass's pipelines, when it can be drawn (built when a frame
    /// first draws it).
    pub exact_front: Option<LazyExactFront>,
    /// Whether the shader's `Object` has the `quad` an exact sphere can be drawn as, and its
    /// `vs_exact` the vertex index it picks a corner by (a user's copy of an older
    /// phong.wgsl has neither: its spheres are drawn as their box).
    pub sphere_quads: bool,
}

/// One pipeline for each kind of exact quadric the scene has (spheres', cylinders').
#[derive(Clone, Default)]
pub(super) struct ByKind([Option<wgpu::RenderPipeline>; 2]);

impl ByKind {
    /// `make(cylinder)` for each kind in `kinds`.
    fn build(kinds: ExactKinds, mut make: impl FnMut(bool) -> wgpu::RenderPipeline) -> Self {
        let sphere = kinds.spheres.then(|| make(false));
        let cylinder = kinds.cylinders.then(|| make(true));
        Self([sphere, cylinder])
    }

    /// The cylinders' pipeline, or the spheres'; None for a kind the scene has none of
    /// (so never for one of its own objects).
    pub fn get(&self, cylinder: bool) -> Option<&wgpu::RenderPipeline> {
        self.0[usize::from(cylinder)].as_ref()
    }
}

/// The exact front pre-pass's pipelines (spheres', cylinders'): the pre-pass itself, and
/// the exact shading that reads what it wrote.
#[derive(Clone)]
pub(super) struct ExactFront {
    pub prepass: ByKind,
    pub shade: ByKind,
}

/// [`ExactFront`], built the first time a frame draws the pre-pass: most scenes never do,
/// and lavapipe compiles a pipeline when it is made (made with the renderer and never
/// used, the four cost the demo and bench_exact 60-80 ms and 13 MiB on Vulkan).
#[derive(Clone)]
pub(super) struct LazyExactFront {
    recipe: Arc<ExactFrontRecipe>,
    /// None inside: the device refused them (the pre-pass is then not drawn).
    built: Arc<OnceLock<Option<ExactFront>>>,
}

/// What [`LazyExactFront`] builds its pipelines from.
struct ExactFrontRecipe {
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    exact_layout: wgpu::PipelineLayout,
    stages: Stages,
    constants: Vec<(&'static str, f64)>,
    key: PipelineKey,
}

impl LazyExactFront {
    /// The pipelines, built now if they are not yet; None where the device refused them.
    pub fn get(&self, device: &wgpu::Device) -> Option<&ExactFront> {
        let built = self.built.get_or_init(|| {
            let r = &*self.recipe;
            let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
            let pipelines = |role| {
                let layout = if role == ExactRole::Front { &r.layout } else { &r.exact_layout };
                let shader = Compiled {
                    module: &r.module,
                    layout,
                    stages: r.stages,
                    constants: &r.constants,
                };
                ByKind::build(r.key.features.exact, |cylinder| {
                    exact_pipeline(device, &r.key, &shader, cylinder, role)
                })
            };
            let front = ExactFront {
                prepass: pipelines(ExactRole::Front),
                shade: pipelines(ExactRole::ShadeFront),
            };
            match pollster::block_on(scope.pop()) {
                None => Some(front),
                Some(e) => {
                    // Frames stay right without it; say why they are slower. What to do
                    // on the first line; wgpu's report, over several lines, after it.
                    eprintln!(
                        "warning: {}: the GPU refused the exact front pre-pass's pipelines, so \
                         exact objects are drawn without it (check fs_exact_front against \
                         footlight's shaders/phong.wgsl); the GPU said: {e}",
                        r.key.shader.path.display()
                    );
                    None
                }
            }
        });
        built.as_ref()
    }

    /// The pipelines, if they were built.
    pub fn built(&self) -> Option<&ExactFront> {
        self.built.get().and_then(Option::as_ref)
    }
}

/// What an exact pipeline draws.
#[derive(Clone, Copy, PartialEq, Eq)]
enum ExactRole {
    /// The shading.
    Shade,
    /// The shading after the exact front pre-pass (`EXACT_FRONT`).
    ShadeFront,
    /// The pre-pass: the nearest hit's object index and depth.
    Front,
}

/// Builds the pipelines from the key's WGSL (named by its path in errors).
pub(super) fn create_pipeline(
    device: &wgpu::Device,
    layouts: &Layouts,
    key: &PipelineKey,
) -> Result<Pipelines> {
    let plan = ShaderPlan::of(key)?;
    let (stages, constants) = (plan.stages, plan.constants);
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("phong shader"),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(plan.module)),
    });
    let (layout, exact_layout) = pipeline_layouts(device, layouts);
    let shader = Compiled { module: &module, layout: &layout, stages, constants: &constants };
    let exact_shader = Compiled { layout: &exact_layout, ..shader };
    let (shade, exact, exact_error) = shading_beside_exact(device, key, &shader, &exact_shader);
    // The pre-pass only writes depth, the same for every material: only the main key's.
    let prepass = key.hidden == Hidden::DepthPrepass && key.material_shader.is_none();
    let pipelines = Pipelines {
        shade,
        prepass: prepass.then(|| render_pipeline(device, key, &shader, true)),
        exact,
        exact_front: (key.features.exact.any() && plan.exact_front).then(|| LazyExactFront {
            recipe: Arc::new(ExactFrontRecipe {
                module: module.clone(),
                layout: layout.clone(),
                exact_layout: exact_layout.clone(),
                stages,
                constants: constants.clone(),
                key: key.clone(),
            }),
            built: Arc::new(OnceLock::new()),
        }),
        sphere_quads: plan.sphere_quads,
    };
    if let Some(e) = pollster::block_on(scope.pop()).or(exact_error) {
        // naga accepted the file, wgpu did not (a binding or entry point that does not
        // match footlight's layout): still the shader file's error.
        let file = key.material_shader.as_ref().map_or(&key.shader.path, |m| &m.path);
        return Err(Error::located(
            SourceLoc::file_only(file.as_path()),
            format!("the GPU refused the pipeline built from this shader: {e}"),
        ));
    }
    Ok(pipelines)
}

/// What a key's shader offers, read off naga's module before wgpu sees it.
struct ShaderPlan {
    module: naga::Module,
    stages: Stages,
    /// The override constants the shader declares, with the key's values.
    constants: Vec<(&'static str, f64)>,
    /// The exact front pre-pass can be drawn: the main shader has its entry point, at one
    /// sample a pixel.
    exact_front: bool,
    /// Exact spheres can be drawn as their screen-space quad.
    sphere_quads: bool,
}

impl ShaderPlan {
    /// Parses and validates the key's shader once (for errors with file, line and column);
    /// wgpu then gets naga's module rather than the text, so it does not parse it again.
    /// Both get footlight's own functions appended (`with_library`; `parse_material`
    /// appends them).
    fn of(key: &PipelineKey) -> Result<Self> {
        let path = &key.shader.path;
        let main = key.light_binding.specialize(&key.shader.text);
        let module = match &key.material_shader {
            None => parse_wgsl(&with_library(&main), path)?,
            Some(material) => parse_material(material, &main, path)?,
        };
        let has = |name: &str| module.entry_points.iter().any(|e| e.name == name);
        let exact_entries = match key.material_shader {
            None => has("fs_exact") && has("fs_exact_bits"),
            Some(_) => has("fs_exact_material") && has("fs_exact_material_bits"),
        };
        if key.features.exact.any() && !(has("vs_exact") && exact_entries) {
            return Err(Error::located(
                SourceLoc::file_only(path.as_path()),
                "the scene has exact spheres or cylinders, and this shader has no vs_exact, \
                 fs_exact and fs_exact_bits (nor exact_surface, for materials' own shaders) to \
                 draw them: copy them (and the Object fields to_local and quadric) from \
                 footlight's shaders/phong.wgsl, or give the spheres and cylinders `exact: false`",
            ));
        }
        // Only the constants the shader declares: a user's shader need not have them all.
        let declared: Vec<String> =
            module.overrides.iter().filter_map(|(_, o)| o.name.clone()).collect();
        let constants = override_constants(key.light_counts, key.features)
            .into_iter()
            .chain([("EXACT_SAMPLES", key.samples as f64)])
            .filter(|(name, _)| declared.iter().any(|d| d == name))
            .collect();
        let exact_front = key.features.exact_front
            && key.samples == 1
            && key.material_shader.is_none()
            && has("fs_exact_front");
        let stages = Stages::of(key, has);
        let sphere_quads = has_sphere_quads(&module);
        Ok(Self { module, stages, constants, exact_front, sphere_quads })
    }
}

impl Stages {
    /// The stages a key's pipeline uses: the second vertex buffer only when it reads it;
    /// a main shader without the plain stages (a user's copy of an older phong.wgsl)
    /// always reads it. `has` says whether the shader has an entry point.
    fn of(key: &PipelineKey, has: impl Fn(&str) -> bool) -> Self {
        if key.material_shader.is_some() {
            Stages::Material
        } else if !key.features.vertex_extras && has("vs_plain") && has("fs_plain") {
            Stages::Plain
        } else if !key.features.vertex_colors && has("vs_textured") && has("fs_textured") {
            Stages::Textured
        } else {
            Stages::Full
        }
    }
}

/// Whether the shader can draw exact spheres as their quad: its `Object` has the `quad`
/// field, and its `vs_exact` reads the vertex index it picks a corner by.
fn has_sphere_quads(module: &naga::Module) -> bool {
    let has_quad = module.types.iter().any(|(_, t)| match &t.inner {
        naga::TypeInner::Struct { members, .. } => {
            t.name.as_deref() == Some("Object")
                && members.iter().any(|m| m.name.as_deref() == Some("quad"))
        }
        _ => false,
    });
    let reads_vertex_index = module.entry_points.iter().any(|e| {
        e.name == "vs_exact"
            && e.function
                .arguments
                .iter()
                .any(|a| a.binding == Some(naga::Binding::BuiltIn(naga::BuiltIn::VertexIndex)))
    });
    has_quad && reads_vertex_index
}

/// The pipeline layouts: the shading's (groups 0 to 2), and the exact stages', which also
/// read the exact front pre-pass's indices (group 3; the pre-pass itself writes them).
fn pipeline_layouts(
    device: &wgpu::Device,
    layouts: &Layouts,
) -> (wgpu::PipelineLayout, wgpu::PipelineLayout) {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("phong pipeline layout"),
        bind_group_layouts: &[Some(&layouts.frame), Some(&layouts.material), Some(&layouts.object)],
        immediate_size: 0,
    });
    let exact_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("exact pipeline layout"),
        bind_group_layouts: &[
            Some(&layouts.frame),
            Some(&layouts.material),
            Some(&layouts.object),
            Some(&layouts.exact_front),
        ],
        immediate_size: 0,
    });
    (layout, exact_layout)
}

/// The shading pipeline, and the exact shading pipelines of the kinds the key has with
/// the error their thread's scope caught. The exact pipelines are compiled beside the
/// shading one, on a thread of their own: lavapipe compiles a pipeline when it is made,
/// on the thread that makes it, and the two side by side put the demo's first frame on
/// disk ~20 ms sooner on Vulkan (docs/performance.md). Error scopes are per thread, so
/// that thread has its own.
fn shading_beside_exact(
    device: &wgpu::Device,
    key: &PipelineKey,
    shader: &Compiled<'_>,
    exact_shader: &Compiled<'_>,
) -> (wgpu::RenderPipeline, ByKind, Option<wgpu::Error>) {
    std::thread::scope(|threads| {
        let exact_thread = key.features.exact.any().then(|| {
            threads.spawn(|| {
                let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
                let pipelines = ByKind::build(key.features.exact, |cylinder| {
                    exact_pipeline(device, key, exact_shader, cylinder, ExactRole::Shade)
                });
                (pipelines, pollster::block_on(scope.pop()))
            })
        });
        let shade = render_pipeline(device, key, shader, false);
        let (exact, error) = match exact_thread {
            // A panic there is a bug: it goes on up.
            Some(t) => t.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            None => (ByKind::default(), None),
        };
        (shade, exact, error)
    })
}

/// A shader module ready for pipelines: its layout, entry points and override constants.
#[derive(Clone, Copy)]
struct Compiled<'a> {
    module: &'a wgpu::ShaderModule,
    layout: &'a wgpu::PipelineLayout,
    stages: Stages,
    constants: &'a [(&'a str, f64)],
}

/// One render pipeline of `key`: the shading one, or (`depth_only`) the pre-pass's.
fn render_pipeline(
    device: &wgpu::Device,
    key: &PipelineKey,
    shader: &Compiled<'_>,
    depth_only: bool,
) -> wgpu::RenderPipeline {
    let extras = shader.stages != Stages::Plain;
    let vertex_entry = match shader.stages {
        Stages::Plain => "vs_plain",
        Stages::Textured => "vs_textured",
        Stages::Full | Stages::Material => "vs_main",
    };
    let buffers = [
        Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<VertexRaw>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &VertexRaw::ATTRIBUTES,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<VertexExtraRaw>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &VertexExtraRaw::ATTRIBUTES,
        }),
    ];
    // Reverse Z: depth 1 at the near plane, 0 at the far plane, cleared to 0 and tested
    // with Greater, which spreads f32 depth precision evenly over distance. After a
    // pre-pass, the shading pass shades only the fragment that won it (Equal).
    let prepass = key.hidden == Hidden::DepthPrepass;
    let (depth_write, compare) = match (prepass, depth_only) {
        (true, false) => (false, wgpu::CompareFunction::Equal),
        _ => (true, wgpu::CompareFunction::Greater),
    };
    let targets = [Some(wgpu::ColorTargetState {
        format: key.target.format(),
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    })];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if depth_only { "depth pre-pass pipeline" } else { "phong pipeline" }),
        layout: Some(shader.layout),
        vertex: wgpu::VertexState {
            module: shader.module,
            entry_point: Some(vertex_entry),
            compilation_options: Default::default(),
            buffers: if extras { &buffers[..] } else { &buffers[..1] },
        },
        primitive: both_faces(),
        depth_stencil: Some(depth_state(depth_write, compare)),
        multisample: wgpu::MultisampleState { count: key.samples, ..Default::default() },
        fragment: (!depth_only).then(|| wgpu::FragmentState {
            module: shader.module,
            entry_point: Some(fragment_entry(key.target, shader.stages)),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: shader.constants,
                ..Default::default()
            },
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// An exact sphere's (`cylinder` false) or cylinder's pipeline: the proxy box drawn with
/// the ray-casting fragment stage, which writes its own depth. Never part of the pre-pass:
/// its fragments test Greater and write depth in the shading pass, so where an exact
/// surface is nearer than the pre-pass's depth it replaces it, and a mesh behind it then
/// fails its Equal test (docs/performance.md, "Exact spheres and cylinders").
///
/// `role`: the shading, that after the exact front pre-pass, or the pre-pass, which
/// writes the object's index and the hit's depth (`fs_exact_front`).
fn exact_pipeline(
    device: &wgpu::Device,
    key: &PipelineKey,
    shader: &Compiled<'_>,
    cylinder: bool,
    role: ExactRole,
) -> wgpu::RenderPipeline {
    let mut constants = shader.constants.to_vec();
    constants.push(("EXACT_CYLINDER", if cylinder { 1.0 } else { 0.0 }));
    if role == ExactRole::ShadeFront {
        constants.push(("EXACT_FRONT", 1.0));
    }
    let front = role == ExactRole::Front;

    let targets = [Some(wgpu::ColorTargetState {
        format: if front { EXACT_FRONT_FORMAT } else { key.target.format() },
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    })];
    let bits = key.target == ColorTarget::Float32Bits;
    let label = match (role, cylinder) {
        (ExactRole::Shade, false) => "exact sphere pipeline",
        (ExactRole::Shade, true) => "exact cylinder pipeline",
        (ExactRole::ShadeFront, false) => "exact sphere pipeline after the front pre-pass",
        (ExactRole::ShadeFront, true) => "exact cylinder pipeline after the front pre-pass",
        (ExactRole::Front, false) => "exact front pre-pass sphere pipeline",
        (ExactRole::Front, true) => "exact front pre-pass cylinder pipeline",
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(shader.layout),
        vertex: wgpu::VertexState {
            module: shader.module,
            entry_point: Some("vs_exact"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<VertexRaw>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &VertexRaw::ATTRIBUTES,
            })],
        },
        // Both faces of the box: from inside it, only its back faces are in view.
        primitive: both_faces(),
        depth_stencil: Some(depth_state(true, wgpu::CompareFunction::Greater)),
        multisample: wgpu::MultisampleState { count: key.samples, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module: shader.module,
            entry_point: Some(match (key.material_shader.is_some(), bits) {
                _ if front => "fs_exact_front",
                (false, false) => "fs_exact",
                (false, true) => "fs_exact_bits",
                (true, false) => "fs_exact_material",
                (true, true) => "fs_exact_material_bits",
            }),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            },
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Triangle lists, counter-clockwise front faces, both faces drawn: no back-face culling
/// (docs/shading-notes.md), and shadows cast by both faces, as in the reference.
fn both_faces() -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face: wgpu::FrontFace::Ccw,
        cull_mode: None,
        ..Default::default()
    }
}

/// The depth buffer's test (reverse Z: nearer is greater), writing depth when `write`.
fn depth_state(write: bool, compare: wgpu::CompareFunction) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// The shadow-map pass: depth alone from a light's view (reverse depth, tested Greater),
/// every casting object with the object layout of the main pipeline.
pub(super) fn create_shadow_pipeline(
    device: &wgpu::Device,
    pass_layout: &wgpu::BindGroupLayout,
    object_layout: &wgpu::BindGroupLayout,
    exact: ExactKinds,
) -> ShadowPipelines {
    let source = with_library(SHADOW_SHADER);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("shadow shader"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shadow pipeline layout"),
        bind_group_layouts: &[Some(pass_layout), Some(object_layout)],
        immediate_size: 0,
    });
    // None: meshes; Some(cylinder): exact quadrics, ray-cast by the fragment stage.
    let build = |exact: Option<bool>| {
        let constants = [("EXACT_CYLINDER", if exact == Some(true) { 1.0 } else { 0.0 })];
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(if exact.is_some() { "traced shadow pipeline" } else { "shadow pipeline" }),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(if exact.is_some() { "vs_shadow_exact" } else { "vs_shadow" }),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<VertexRaw>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &VertexRaw::ATTRIBUTES[..1],
                })],
            },
            // Both faces cast, as in the reference.
            primitive: both_faces(),
            depth_stencil: Some(depth_state(true, wgpu::CompareFunction::Greater)),
            multisample: Default::default(),
            fragment: exact.map(|_| wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_shadow_exact"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                targets: &[],
            }),
            multiview_mask: None,
            cache: None,
        })
    };
    ShadowPipelines {
        mesh: build(None),
        exact: ByKind::build(exact, |cylinder| build(Some(cylinder))),
    }
}

/// The shadow pass's pipelines: meshes', and exact spheres' and cylinders'.
pub(super) struct ShadowPipelines {
    pub mesh: wgpu::RenderPipeline,
    /// For the kinds of exact quadric the scene has.
    pub exact: ByKind,
}

/// The gizmo pipelines: lines where the scene's depth leaves them visible, and dimmed
/// where it hides them. Neither writes depth, so gizmos change no other pixel.
pub(super) struct GizmoPipelines {
    pub visible: wgpu::RenderPipeline,
    pub hidden: wgpu::RenderPipeline,
}

pub(super) fn create_gizmo_pipelines(
    device: &wgpu::Device,
    samples: u32,
    target: ColorTarget,
) -> GizmoPipelines {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("gizmo shader"),
        source: wgpu::ShaderSource::Wgsl(GIZMO_SHADER.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("gizmo pipeline layout"),
        bind_group_layouts: &[],
        immediate_size: 0,
    });
    let attributes = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x3];
    let bits = target == ColorTarget::Float32Bits;
    let build = |visible: bool| {
        let entry = match (visible, bits) {
            (true, false) => "fs_visible",
            (false, false) => "fs_hidden",
            (true, true) => "fs_visible_bits",
            (false, true) => "fs_hidden_bits",
        };
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(if visible { "gizmo pipeline" } else { "hidden gizmo pipeline" }),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_gizmo"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<GizmoVertexRaw>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::LineList,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                // Reverse Z: in front of (or at) the scene's depth is visible.
                depth_compare: Some(if visible {
                    wgpu::CompareFunction::GreaterEqual
                } else {
                    wgpu::CompareFunction::Less
                }),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState { count: samples, ..Default::default() },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target.format(),
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    };
    GizmoPipelines { visible: build(true), hidden: build(false) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader::check_wgsl;
    use std::path::Path;

    #[test]
    fn the_gizmo_shader_is_valid_wgsl() {
        check_wgsl(GIZMO_SHADER, Path::new("shaders/gizmo.wgsl")).unwrap();
    }

    #[test]
    fn the_shadow_shader_is_valid_wgsl() {
        check_wgsl(&with_library(SHADOW_SHADER), Path::new("shaders/shadow.wgsl")).unwrap();
    }

    #[test]
    fn a_broken_shader_reports_file_line_and_column() {
        let source = "fn f() -> f32 {\n    return 1.0 +;\n}\n";
        let err = check_wgsl(source, Path::new("shaders/bad.wgsl")).unwrap_err().to_string();
        assert!(err.starts_with("shaders/bad.wgsl:2:"), "{err}");
    }
}
