//! Shaders as text: the WGSL a pipeline is built from, parsed and validated with naga, and
//! a material's own shader spliced into the main one (docs/shaders.md). Nothing here needs a
//! device, so the script layer and the CPU path check shaders without one; the GPU
//! pipeline (`render/gpu/pipeline.rs`) builds from what this module checked.

use std::path::{Path, PathBuf};

use crate::error::LocatedError;
use crate::scene::MaterialShader;
use crate::{Error, Result, SourceLoc};

/// The built-in shader, compiled into footlight.
pub const BUILTIN_SHADER: &str = include_str!("../shaders/phong.wgsl");
/// Where the built-in shader lives in the repository, for its errors.
pub const BUILTIN_SHADER_PATH: &str = "shaders/phong.wgsl";

/// Footlight's own WGSL functions that every main shader is compiled with, appended after
/// its text (so its line numbers stay its own): the exact quadrics' intersection
/// (docs/shading-notes.md, "Exact spheres and cylinders"), which the built-in shader's
/// `fs_exact` and the shadow pass call.
pub const QUADRIC_SHADER: &str = include_str!("../shaders/quadric.wgsl");

/// The shadow pass's depth-only shader (compiled with footlight's functions); not
/// user-editable.
pub const SHADOW_SHADER: &str = include_str!("../shaders/shadow.wgsl");
/// The light gizmos' fixed shader; not user-editable.
pub const GIZMO_SHADER: &str = include_str!("../shaders/gizmo.wgsl");

/// Every module footlight builds pipelines from with its own shaders, whole, as the
/// pipelines are built from them: (the file, its WGSL). A material's own shader is compiled
/// in a [`material_module`] of its own.
pub fn builtin_modules() -> [(&'static str, String); 3] {
    [
        (BUILTIN_SHADER_PATH, with_library(BUILTIN_SHADER)),
        ("shaders/shadow.wgsl", with_library(SHADOW_SHADER)),
        ("shaders/gizmo.wgsl", GIZMO_SHADER.to_string()),
    ]
}

/// `text` with footlight's functions ([`QUADRIC_SHADER`]) appended.
pub fn with_library(text: &str) -> String {
    format!("{text}\n{QUADRIC_SHADER}")
}

/// The WGSL the pipeline is built from, and the file it came from (for errors).
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderSource {
    pub text: String,
    pub path: PathBuf,
}

impl ShaderSource {
    /// The shader compiled into footlight (a copy of shaders/phong.wgsl).
    pub fn builtin() -> Self {
        Self { text: BUILTIN_SHADER.into(), path: BUILTIN_SHADER_PATH.into() }
    }

    /// Whether this is the built-in shader's text (what the CPU reference renders).
    pub fn is_builtin(&self) -> bool {
        self.text == BUILTIN_SHADER
    }

    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Ok(Self { text, path: path.to_path_buf() })
    }
}

/// Parses and validates WGSL with naga, turning its diagnostics into a located error that
/// carries naga's own report (with the offending line) as its message.
pub fn check_wgsl(source: &str, path: &Path) -> Result<()> {
    parse_wgsl(source, path).map(|_| ())
}

/// [`check_wgsl`], returning naga's module.
pub fn parse_wgsl(source: &str, path: &Path) -> Result<naga::Module> {
    let shown = path.display().to_string();
    let module = naga::front::wgsl::parse_str(source).map_err(|e| {
        let loc = e.location(source);
        located(path, loc, e.message().to_string(), e.emit_to_string_with_path(source, &shown))
    })?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    validator.validate(&module).map_err(|e| {
        let loc = e.location(source);
        located(path, loc, e.as_inner().to_string(), e.emit_to_string_with_path(source, &shown))
    })?;
    Ok(module)
}

/// The fragment entry points of a material with its own shader: its `shade_material`,
/// made finite, as a float colour or as the bits of one (see `fs_main_bits`).
const MATERIAL_ENTRIES: &str = "
@fragment
fn fs_material(in: VertexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(finite_or_zero(shade_material(surface_of(in, front_facing))), 1.0);
}

@fragment
fn fs_material_bits(in: VertexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<u32> {
    let color = finite_or_zero(shade_material(surface_of(in, front_facing)));
    return bitcast<vec4<u32>>(vec4<f32>(color, 1.0));
}
";

/// The same for exact spheres and cylinders wearing the material, added where the main
/// shader has their `exact_surface` (docs/shaders.md).
const MATERIAL_EXACT_ENTRIES: &str = "
@fragment
fn fs_exact_material(in: ExactOut, @builtin(sample_index) sample: u32) -> ExactFragment {
    let e = exact_surface(in, sample);
    if (!e.hit) {
        discard;
    }
    return ExactFragment(vec4<f32>(finite_or_zero(shade_material(e.surface)), 1.0), e.depth);
}

@fragment
fn fs_exact_material_bits(in: ExactOut, @builtin(sample_index) sample: u32) -> ExactBitsFragment {
    let e = exact_surface(in, sample);
    if (!e.hit) {
        discard;
    }
    let color = finite_or_zero(shade_material(e.surface));
    return ExactBitsFragment(bitcast<vec4<u32>>(vec4<f32>(color, 1.0)), e.depth);
}
";

/// The module a material's own shader is compiled in: its file first (so naga's line
/// numbers are the file's), then the main shader, then the entry points that call it, then
/// footlight's own functions ([`with_library`]).
pub fn material_module(material: &MaterialShader, main: &str) -> String {
    let exact = if main.contains("fn exact_surface") { MATERIAL_EXACT_ENTRIES } else { "" };
    with_library(&format!("{}\n{main}\n{MATERIAL_ENTRIES}{exact}", material.text))
}

/// Checks a material's own shader (docs/shaders.md) against the main shader: it defines
/// `fn shade_material(s: Surface) -> vec3<f32>`, and the two compile together. Errors are
/// located in the material's file.
pub fn check_material_shader(material: &MaterialShader, main: &ShaderSource) -> Result<()> {
    parse_material(material, &main.text, &main.path).map(|_| ())
}

pub fn parse_material(
    material: &MaterialShader,
    main: &str,
    main_path: &Path,
) -> Result<naga::Module> {
    let path = material.path.as_path();
    if !material.text.contains("fn shade_material") {
        return Err(Error::located(
            SourceLoc::file_only(path),
            "a material's shader must define `fn shade_material(s: Surface) -> vec3<f32>`, \
             which returns the linear color of the surface point `s` (docs/shaders.md)",
        ));
    }
    if !main.contains("fn surface_of") || !main.contains("fn finite_or_zero") {
        return Err(Error::located(
            SourceLoc::file_only(main_path),
            format!(
                "{} uses its own shader, which needs footlight's interface in the main \
                 shader (`surface_of`, `finite_or_zero`, `Surface`; see shaders/phong.wgsl and \
                 docs/shaders.md)",
                path.display()
            ),
        ));
    }
    let source = material_module(material, main);
    let own_lines = material.text.lines().count();
    let shown = path.display().to_string();
    // An error past the file's own lines is where it meets footlight's shader: a name both
    // define, or a `shade_material` of the wrong type. It stays the file's error.
    let place = |loc: Option<naga::SourceLocation>, message: String, report: String| match loc {
        Some(l) if (l.line_number as usize) <= own_lines => located(path, loc, message, report),
        _ => located(
            path,
            None,
            format!(
                "{message} (where this shader meets footlight's: `shade_material` must be \
                     `fn shade_material(s: Surface) -> vec3<f32>`, and the file must not \
                     define a name the main shader defines; the report's lines past {own_lines} \
                     are the main shader's)"
            ),
            report,
        ),
    };
    let module = naga::front::wgsl::parse_str(&source).map_err(|e| {
        place(
            e.location(&source),
            e.message().to_string(),
            e.emit_to_string_with_path(&source, &shown),
        )
    })?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    validator.validate(&module).map_err(|e| {
        place(
            e.location(&source),
            e.as_inner().to_string(),
            e.emit_to_string_with_path(&source, &shown),
        )
    })?;
    Ok(module)
}

fn located(
    path: &Path,
    loc: Option<naga::SourceLocation>,
    message: String,
    report: String,
) -> Error {
    let (line, column) = loc.map_or((0, 0), |l| (l.line_number as usize, l.line_position as usize));
    // naga's report already shows the source line with markers; it follows the message
    // whole, so no source line of our own.
    Error::Located(LocatedError {
        loc: SourceLoc::new(path, line, column),
        message: format!("{message}\n{}", report.trim_end()),
        source_line: None,
    })
}
