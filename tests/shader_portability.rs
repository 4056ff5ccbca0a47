//! Every shader footlight ships, translated by naga into the language of each graphics API
//! wgpu hands it to: MSL (Metal, macOS), HLSL (Direct3D 12, Windows), SPIR-V (Vulkan) and
//! GLSL (GL). A WGSL construct one of those back ends rejects fails here, on any machine
//! and without a GPU, before a Mac or Windows user meets it (docs/architecture.md,
//! "Backends"). What is not run here: compiling the MSL with Apple's compiler and the HLSL
//! with FXC or DXC, which exist only on those platforms.
//!
//! Each entry point is translated as a pipeline translates it: override constants resolved
//! (once at their defaults, once with every feature switched on), then the back end writing
//! that one entry point, with the versions wgpu asks for at its oldest and newest.

use std::path::{Path, PathBuf};

use footlight::scene::MaterialShader;
use footlight::shader::{builtin_modules, material_module, BUILTIN_SHADER, QUADRIC_SHADER};
use naga::back::{glsl, hlsl, msl, spv, PipelineConstants};
use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use naga::{Module, ShaderStage};

/// The shaders folder of the repository.
fn shaders_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")
}

/// Every module to translate: footlight's pipelines' own, and each material shader of
/// shaders/ compiled with the built-in main shader as footlight compiles it. A file of
/// shaders/ that is none of these fails the test, so a new shader cannot go untranslated.
fn modules() -> Vec<(String, String)> {
    let mut modules: Vec<(String, String)> =
        builtin_modules().into_iter().map(|(path, text)| (path.to_string(), text)).collect();
    let mut files: Vec<PathBuf> = std::fs::read_dir(shaders_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "wgsl"))
        .collect();
    files.sort();
    for file in files {
        let name = format!("shaders/{}", file.file_name().unwrap().to_string_lossy());
        let text = std::fs::read_to_string(&file).unwrap();
        if text.contains("fn shade_material") {
            let material = MaterialShader::new(file.clone(), text);
            modules.push((name, material_module(&material, BUILTIN_SHADER)));
        } else {
            let known = modules.iter().any(|(path, _)| *path == name) || text == QUADRIC_SHADER;
            assert!(known, "{name}: neither a pipeline's module, the library nor a material");
        }
    }
    modules
}

fn parse(name: &str, text: &str) -> (Module, ModuleInfo) {
    let module = naga::front::wgsl::parse_str(text)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string_with_path(text, name)));
    let info = Validator::new(ValidationFlags::all(), Capabilities::default())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string_with_path(text, name)));
    (module, info)
}

/// The override constants of one pipeline: none (every override at its default), or every
/// feature on (each bool true, each count 2), so code behind a switch is translated too.
fn constant_sets(module: &Module) -> Vec<(&'static str, PipelineConstants)> {
    let mut on = PipelineConstants::default();
    for (_, o) in module.overrides.iter() {
        let key = o.id.map_or_else(|| o.name.clone().unwrap(), |id| id.to_string());
        let value = match module.types[o.ty].inner {
            naga::TypeInner::Scalar(s) if s.kind == naga::ScalarKind::Bool => 1.0,
            _ => 2.0,
        };
        on.insert(key, value);
    }
    vec![("defaults", PipelineConstants::default()), ("every feature on", on)]
}

/// A language and version naga writes.
#[derive(Clone, Copy, Debug)]
enum Target {
    Msl((u8, u8)),
    Hlsl(hlsl::ShaderModel),
    Spirv,
    Glsl(glsl::Version),
}

/// What footlight's shaders are translated to: for each back end the oldest version
/// footlight needs (docs/architecture.md, "Backends") and the newest wgpu asks for.
const TARGETS: [Target; 9] = [
    Target::Msl((2, 1)),
    Target::Msl((4, 0)),
    Target::Hlsl(hlsl::ShaderModel::V5_1),
    Target::Hlsl(hlsl::ShaderModel::V6_0),
    Target::Spirv,
    Target::Glsl(glsl::Version::Desktop(430)),
    Target::Glsl(glsl::Version::Desktop(450)),
    Target::Glsl(glsl::Version::Embedded { version: 310, is_webgl: false }),
    Target::Glsl(glsl::Version::Embedded { version: 320, is_webgl: false }),
];

/// Writes one resolved entry point in `target`'s language.
fn write(
    target: Target,
    m: &Module,
    i: &ModuleInfo,
    stage: ShaderStage,
    entry: &str,
) -> Result<(), String> {
    let failed = |e: &dyn std::fmt::Display| format!("{target:?}: {e}");
    match target {
        Target::Msl(lang_version) => {
            let options =
                msl::Options { lang_version, fake_missing_bindings: true, ..Default::default() };
            let pipeline = msl::PipelineOptions {
                entry_point: Some((stage, entry.into())),
                ..Default::default()
            };
            msl::write_string(m, i, &options, &pipeline).map(|_| ()).map_err(|e| failed(&e))
        }
        Target::Hlsl(shader_model) => {
            let options =
                hlsl::Options { shader_model, fake_missing_bindings: true, ..Default::default() };
            let pipeline = hlsl::PipelineOptions { entry_point: Some((stage, entry.into())) };
            let mut out = String::new();
            let mut writer = hlsl::Writer::new(&mut out, &options, &pipeline);
            writer.write(m, i, None).map(|_| ()).map_err(|e| failed(&e))
        }
        Target::Spirv => {
            let pipeline = spv::PipelineOptions { shader_stage: stage, entry_point: entry.into() };
            spv::write_vec(m, i, &spv::Options::default(), Some(&pipeline))
                .map(|_| ())
                .map_err(|e| failed(&e))
        }
        Target::Glsl(version) => {
            let options = glsl::Options {
                version,
                writer_flags: glsl::WriterFlags::ADJUST_COORDINATE_SPACE,
                ..Default::default()
            };
            let pipeline = glsl::PipelineOptions {
                shader_stage: stage,
                entry_point: entry.into(),
                multiview: None,
            };
            let mut out = String::new();
            glsl::Writer::new(&mut out, m, i, &options, &pipeline, Default::default())
                .and_then(|mut w| w.write())
                .map(|_| ())
                .map_err(|e| failed(&e))
        }
    }
}

/// Each entry point of each module, resolved with each constant set and written for
/// `target`: how many were written, and the failures, named.
fn translate_all(targets: &[Target]) -> (usize, Vec<String>) {
    let mut failures = Vec::new();
    let mut written = 0;
    for (name, text) in modules() {
        let (module, info) = parse(&name, &text);
        assert!(!module.entry_points.is_empty(), "{name}: no entry points");
        for (set, constants) in constant_sets(&module) {
            for ep in &module.entry_points {
                let at = Some((ep.stage, ep.name.as_str()));
                let resolved = naga::back::pipeline_constants::process_overrides(
                    &module, &info, at, &constants,
                );
                for &target in targets {
                    let outcome = match &resolved {
                        Ok((m, i)) => write(target, m, i, ep.stage, &ep.name),
                        Err(e) => Err(format!("override constants: {e:?}")),
                    };
                    match outcome {
                        Ok(()) => written += 1,
                        Err(e) => failures.push(format!("{name} `{}` ({set}): {e}", ep.name)),
                    }
                }
            }
        }
    }
    (written, failures)
}

#[test]
fn every_shader_translates_to_msl_hlsl_spirv_and_glsl() {
    let (written, failures) = translate_all(&TARGETS);
    let n = failures.len();
    assert!(failures.is_empty(), "{n} translation(s) failed:\n{}", failures.join("\n"));
    // phong's 13 entry points, the shadow pass's 3, the gizmos' 5 and water's 17, twice.
    let entry_points = 2 * (13 + 3 + 5 + 17);
    assert_eq!(written, entry_points * TARGETS.len(), "entry points lost");
    println!("{written} translations ({entry_points} entry points) to {TARGETS:?}: all written");
}

#[test]
fn older_versions_than_the_named_ones_do_not_translate() {
    // docs/architecture.md names MSL 2.1 (macOS 10.14) and GL 4.3 / GLES 3.1 as what
    // footlight needs. MSL 2.0 cannot take the `@invariant` positions; GLSL 3.30 (GL 3.3,
    // wgpu's oldest GL) cannot take the exact quadrics' storage buffer and sample index.
    // (GL 4.0 to 4.2 have them only as extensions, and wgpu offers storage buffers to
    // fragment shaders from GL 4.3 and GLES 3.1.)
    let (_, failures) = translate_all(&[Target::Msl((2, 0))]);
    assert!(failures.iter().any(|f| f.contains("invariant")), "MSL 2.0: {failures:?}");
    let (_, failures) = translate_all(&[Target::Glsl(glsl::Version::Desktop(330))]);
    assert!(failures.iter().any(|f| f.contains("fs_exact")), "GLSL 3.30: {failures:?}");
}

#[test]
fn a_construct_a_back_end_rejects_fails_the_translation() {
    // The check must be able to fail on a shader a back end cannot take: a 64-bit float,
    // which MSL has no type for.
    let text = "@fragment fn fs() -> @location(0) vec4<f32> { let x: f64 = 1.0lf; return vec4<f32>(f32(x)); }";
    let module = naga::front::wgsl::parse_str(text).unwrap();
    let info =
        Validator::new(ValidationFlags::all(), Capabilities::FLOAT64).validate(&module).unwrap();
    let outcome = write(Target::Msl((2, 1)), &module, &info, ShaderStage::Fragment, "fs");
    assert!(outcome.is_err(), "f64 written as MSL: {outcome:?}");
}
