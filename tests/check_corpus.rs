//! The check's own test (docs/ci.md, "The corpus"): scenes the suite does not otherwise
//! have, blessed as reference goldens by the CPU reference (the default of `check
//! --update`), then checked with the default settings on each GPU backend, as they are and
//! with one small change a user would call a regression. A renderer whose unchanged scene
//! fails is a false alarm; a change that passes is a miss. Both must be none.
//!
//! The sizes of the changes, on these scenes' 320x200 frames (fov 40 degrees, the camera
//! about 6 units from the objects, so a pixel there is about 0.022 units wide): a diffuse
//! colour by 2%; the main object moved 0.044 units, 2 pixels; the point light moved so the
//! main object's highlight moves by about 2 pixels (0.46 units across, 4.2 units from a
//! sphere of radius 0.8: the highlight's normal turns by half the light's angle, 0.055 rad,
//! 0.044 units on the sphere), and by 5 cm; a spot's outer and inner angles by 1 degree; a
//! texture swapped for another; an object turned 2 degrees; shininess 32 to 40; the
//! quadratic attenuation by 0.01; toon bands 4 to 3; a key 0.05 s later; and the shader's
//! point-light specular dropped (a copy of shaders/phong.wgsl given with `--shader`).

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::TestProject;

/// A scene: its name and its text, with `{token}`s where the mutations change it.
struct Corpus {
    name: &'static str,
    text: &'static str,
}

/// What every scene begins with.
const HEADER: &str = "let floor = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.5, 0.5, 0.55), specular: rgb(0.2, 0.2, 0.2), shininess: 16 });
let other = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.3, 0.5, 0.8), specular: rgb(0.6, 0.6, 0.6), shininess: 24 });
";

const SCENES: &[Corpus] = &[
    Corpus {
        name: "quadrics",
        text: "settings(#{ width: 320, height: 200, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.5, 6), target: vec3(0, 0.6, 0), fov: 40 });
plane(#{ size: 14, material: floor });
{main}
sphere(#{ radius: 0.8, exact: true, position: {object}, material: main });
cylinder(#{ radius: 0.45, height: 1.4, exact: true, position: vec3(1.7, 0.7, -0.3), rotation: {turn}, material: other });
sphere(#{ radius: 0.5, exact: true, position: vec3(-1.8, 0.5, 0.4), material: other });
{lights}
",
    },
    Corpus {
        name: "spot_shadow",
        text: "settings(#{ width: 320, height: 200, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 2.5, 6), target: vec3(0, 0.5, 0), fov: 40 });
plane(#{ size: 14, material: floor });
{main}
sphere(#{ radius: 0.8, segments: 64, rings: 32, position: {object}, material: main });
cube(#{ size: 0.9, position: vec3(1.6, 0.45, -0.2), rotation: {turn}, material: other });
spot_light(#{ position: vec3(-1.5, 4.5, 2), direction: vec3(0.35, -1, -0.45), inner: {inner}, outer: {cone}, attenuation: vec3(1, 0.02, {kq}),
              ambient: rgb(0.1, 0.1, 0.1), color: rgb(0.9, 0.9, 0.9), cast_shadows: true, shadow_filter: \"pcf\" });
point_light(#{ position: {light}, attenuation: vec3(1, 0.1, 0.05), ambient: rgb(0, 0, 0), diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0.8, 0.8, 0.8) });
",
    },
    Corpus {
        name: "toon_meshes",
        text: "settings(#{ width: 320, height: 200, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.5, 6), target: vec3(0, 0.6, 0), fov: 40 });
plane(#{ size: 14, material: floor });
let main = material(#{ shading: \"toon\", bands: {bands}, edge: 0.3, edge_color: rgb(0.1, 0.1, 0.1), ambient: rgb(0.2, 0.2, 0.2),
                       diffuse: {colour}, specular: rgb(0.6, 0.6, 0.6), shininess: {shininess} });
sphere(#{ radius: 0.8, segments: 64, rings: 32, position: {object}, material: main });
cube(#{ size: 0.9, position: vec3(1.6, 0.45, -0.2), rotation: {turn}, material: main });
point_light(#{ position: {light}, attenuation: vec3(1, 0.05, {kq}), ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(1, 1, 1) });
directional_light(#{ direction: vec3(-0.5, -1, -0.7), ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.3, 0.3, 0.3), specular: rgb(0, 0, 0) });
",
    },
    Corpus {
        name: "msaa_animated",
        text: "// check: frames=0,5,11
settings(#{ width: 320, height: 200, samples: 4, fps: 12, frames: 12, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.5, 6), target: vec3(0, 0.6, 0), fov: 40 });
plane(#{ size: 14, material: floor });
{main}
sphere(#{ radius: 0.8, segments: 64, rings: 32, position: {object}, material: main });
let c = cube(#{ size: 0.9, material: other });
c.key(\"position\", 0, vec3(-1.8, 0.45, 0.6)); c.key(\"position\", {key_time}, vec3(1.8, 0.45, 0.2));
c.key(\"rotation\", 0, vec3(0, 0, 0)); c.key(\"rotation\", 1, vec3(0, 90, 0));
{lights}
",
    },
    Corpus {
        name: "textured",
        text: "settings(#{ width: 320, height: 200, background: rgb(0.05, 0.05, 0.08) });
camera(#{ position: vec3(0, 1.8, 6), target: vec3(0, 0.6, 0), fov: 40 });
plane(#{ size: 14, material: material(#{ diffuse_map: \"textures/checker64.png\", uv_scale: 4, ambient: rgb(0.2, 0.2, 0.2), specular: rgb(0.2, 0.2, 0.2), shininess: 16 }) });
let main = material(#{ diffuse_map: {texture}, ambient: rgb(0.2, 0.2, 0.2), diffuse: {colour}, specular: rgb(0.8, 0.8, 0.8), shininess: {shininess} });
sphere(#{ radius: 0.8, segments: 64, rings: 32, position: {object}, rotation: vec3(0, 30, 0), material: main });
cube(#{ size: 0.9, position: vec3(1.6, 0.45, -0.2), rotation: {turn}, material: material(#{ diffuse_map: \"textures/tiles4.png\", ambient: rgb(0.2, 0.2, 0.2), specular: rgb(0.5, 0.5, 0.5), shininess: 30 }) });
{lights}
",
    },
];

/// The point and directional lights most scenes share (`{lights}`).
const LIGHTS: &str = "point_light(#{ position: {light}, attenuation: vec3(1, 0.05, {kq}), ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(1, 1, 1) });
directional_light(#{ direction: vec3(-0.5, -1, -0.7), ambient: rgb(0.05, 0.05, 0.05), diffuse: rgb(0.4, 0.4, 0.4), specular: rgb(0.5, 0.5, 0.5) });";

/// The main object's Phong material (`{main}`).
const MAIN: &str = "let main = material(#{ ambient: rgb(0.2, 0.2, 0.2), diffuse: {colour}, specular: rgb(0.8, 0.8, 0.8), shininess: {shininess} });";

/// Each token's value as blessed.
const BLESSED: &[(&str, &str)] = &[
    ("colour", "rgb(0.8, 0.45, 0.3)"),
    ("shininess", "32"),
    ("object", "vec3(0, 0.8, 0)"),
    ("turn", "vec3(0, 30, 0)"),
    ("light", "vec3(2, 3, 3)"),
    ("kq", "0.02"),
    ("inner", "20"),
    ("cone", "35"),
    ("bands", "4"),
    ("key_time", "0.75"),
    ("texture", "\"textures/checker8.png\""),
];

/// The changes: a name, the token, its changed value.
const MUTATIONS: &[(&str, &str, &str)] = &[
    ("colour by 2%", "colour", "rgb(0.784, 0.441, 0.294)"),
    ("object moved 2 px", "object", "vec3(0.044, 0.8, 0)"),
    ("light moved, highlight 2 px", "light", "vec3(2.46, 3, 3)"),
    ("light moved 5 cm", "light", "vec3(2.05, 3, 3)"),
    ("cone angle by 1 degree", "cone", "36"),
    ("inner angle by 1 degree", "inner", "21"),
    ("texture swapped", "texture", "\"textures/tiles4.png\""),
    ("object turned 2 degrees", "turn", "vec3(2, 30, 0)"),
    ("shininess 32 to 40", "shininess", "40"),
    ("kq by 0.01", "kq", "0.03"),
    ("toon bands 4 to 3", "bands", "3"),
    ("a key 0.05 s later", "key_time", "0.8"),
];

/// The scene's whole text, its shared parts in place, with its `{token}`s.
fn template(scene: &Corpus) -> String {
    let text = format!("{HEADER}{}", scene.text);
    text.replace("{lights}", LIGHTS).replace("{main}", MAIN)
}

/// The scene's text with each token given `values`' value (a mutation's first).
fn text_of(scene: &Corpus, values: &[(&str, &str)]) -> String {
    let mut text = template(scene);
    for (token, value) in values.iter().chain(BLESSED) {
        text = text.replace(&format!("{{{token}}}"), value);
    }
    for (token, _) in BLESSED {
        assert!(!text.contains(&format!("{{{token}}}")), "{{{token}}} left in {}", scene.name);
    }
    text
}

/// Writes the scenes that have `token` (all without one) into `dir`, with its value
/// changed to `value`; their names.
fn write_scenes(p: &TestProject, dir: &str, change: Option<(&str, &str)>) -> Vec<&'static str> {
    let textures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/textures");
    for file in ["checker8.png", "checker64.png", "tiles4.png"] {
        let bytes = std::fs::read(textures.join(file)).unwrap();
        std::fs::create_dir_all(p.path(&format!("{dir}/textures"))).unwrap();
        std::fs::write(p.path(&format!("{dir}/textures/{file}")), bytes).unwrap();
    }
    let mut names = Vec::new();
    for scene in SCENES {
        let values: Vec<(&str, &str)> = change.into_iter().collect();
        if let Some((token, _)) = change {
            if !template(scene).contains(&format!("{{{token}}}")) {
                continue;
            }
        }
        let text = text_of(scene, &values);
        p.write(&format!("{dir}/{}.rhai", scene.name), &text);
        names.push(scene.name);
    }
    names
}

/// `footlight check` of `scenes` on the current backend, `extra` naming the goldens: the
/// scenes with a failing frame (a FAIL line), and the output.
fn failing(p: &TestProject, scenes: &str, extra: &[&str]) -> (Vec<String>, String) {
    let backend = common::test_backend().name();
    let mut args = vec!["check", "--scenes", scenes, "--backend", backend];
    args.extend_from_slice(extra);
    let o = common::run_footlight(&args, p.root(), &[]);
    let err = common::stderr_of(&o);
    let setup_failed = err.lines().any(|l| l.starts_with("MISSING ") || l.starts_with("ERROR "));
    assert!(matches!(o.status.code(), Some(0 | 1)) && !setup_failed, "not a result: {err}");
    let mut failed: Vec<String> = err
        .lines()
        .filter_map(|l| l.strip_prefix("FAIL  "))
        .filter_map(|l| l.split('/').next())
        .map(str::to_string)
        .collect();
    failed.dedup();
    (failed, err)
}

/// shaders/phong.wgsl with the point lights' specular term dropped (their light's specular
/// colour taken as black), as a shader edit gone wrong would.
fn shader_without_point_specular() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/phong.wgsl");
    let text = std::fs::read_to_string(path).unwrap();
    let (point, rest) = text.split_once("fn point_light(").unwrap();
    let (body, after) = rest.split_once("// The cone:").unwrap();
    let call = "let t = phong_terms(light, s, to.l);";
    assert_eq!(body.matches(call).count(), 2, "both point-light functions call phong_terms so");
    let dark = "var dark = light;\n    dark.specular = vec3<f32>(0.0);\n    let t = phong_terms(dark, s, to.l);";
    format!("{point}fn point_light({}// The cone:{after}", body.replace(call, dark))
}

/// What one kind of golden does on the corpus, on one backend.
#[derive(Default)]
struct Tally {
    false_alarms: Vec<String>,
    misses: Vec<String>,
    tried: usize,
    /// (change, scene) -> "backend: caught" or "backend: MISSED".
    table: BTreeMap<(String, String), Vec<String>>,
}

/// The corpus's changed scenes: (name, folder, the scenes changed); the last is the
/// shader's change, on the blessed scenes.
type Variants = Vec<(&'static str, String, Vec<&'static str>)>;

/// Checks the unchanged scenes and every change against `golden` on the current backend
/// (with `extra` arguments), adding to `tally`.
fn tally(p: &TestProject, golden: &str, variants: &Variants, extra: &[&str], tally: &mut Tally) {
    let backend = common::test_backend().name();
    let mut args = vec!["--golden", golden];
    args.extend_from_slice(extra);
    let (failed, err) = failing(p, "scenes", &args);
    for scene in &failed {
        tally.false_alarms.push(format!("{backend}: {scene} unchanged fails\n{err}"));
    }
    for (k, (name, dir, scenes)) in variants.iter().enumerate() {
        let shader: &[&str] =
            if k + 1 == variants.len() { &["--shader", "dark_point_specular.wgsl"] } else { &[] };
        let (failed, err) = failing(p, dir, &[&args[..], shader].concat());
        for scene in scenes {
            tally.tried += 1;
            let caught = failed.iter().any(|f| f == scene);
            let row = tally.table.entry((name.to_string(), scene.to_string())).or_default();
            row.push(format!("{backend}: {}", if caught { "caught" } else { "MISSED" }));
            if !caught {
                tally.misses.push(format!("{backend}: {name} on {scene} passes\n{err}"));
            }
        }
    }
}

/// The kinds of golden to try: `reference` (always, and asserted), and those
/// `FOOTLIGHT_CORPUS_GOLDENS` adds for their figures (plain goldens blessed on `vulkan`,
/// `gl` or `cpu`, optionally `:` an edge budget, as `vulkan:0.5%`), comma-separated.
fn kinds() -> Vec<(String, Option<String>)> {
    let extra = std::env::var("FOOTLIGHT_CORPUS_GOLDENS").unwrap_or_default();
    let more = extra.split(',').filter(|k| !k.trim().is_empty()).map(|k| {
        let (kind, edge) = k.trim().split_once(':').map_or((k.trim(), None), |(k, e)| (k, Some(e)));
        assert!(["vulkan", "gl", "cpu"].contains(&kind), "FOOTLIGHT_CORPUS_GOLDENS: {kind}?");
        (kind.to_string(), edge.map(str::to_string))
    });
    std::iter::once(("reference".to_string(), None)).chain(more).collect()
}

#[test]
fn reference_goldens_pass_on_every_backend_and_every_small_change_fails() {
    let p = TestProject::new();
    let blessed = write_scenes(&p, "scenes", None);
    let mut variants: Variants = Vec::new();
    for (k, (name, token, value)) in MUTATIONS.iter().enumerate() {
        let dir = format!("mutation{k}");
        let scenes = write_scenes(&p, &dir, Some((token, value)));
        assert!(!scenes.is_empty(), "{name}: no scene has {{{token}}}");
        variants.push((name, dir, scenes));
    }
    variants.push(("point specular dropped (shader)", "scenes".to_string(), blessed.clone()));
    p.write("dark_point_specular.wgsl", &shader_without_point_specular());
    for (kind, edge) in kinds() {
        let golden = format!("golden-{kind}");
        let mut bless = vec!["check", "--scenes", "scenes", "--golden", &golden, "--update"];
        if kind != "reference" {
            bless.extend(["--bless-with", "backend", "--backend", &kind]);
        }
        let o = common::run_footlight(&bless, p.root(), &[]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr_of(&o));
        let bounds = p.path(&format!("{golden}/quadrics/frame_0000.high.png")).is_file();
        assert_eq!(bounds, kind == "reference", "reference goldens have bounds, plain ones none");
        let extra: Vec<&str> =
            edge.iter().flat_map(|e| ["--max-edge-pixels", e.as_str()]).collect();
        let mut t = Tally::default();
        common::on_each_gpu("check corpus", |_| tally(&p, &golden, &variants, &extra, &mut t));
        println!(
            "check corpus, goldens blessed by {kind}{}: {} scenes, {} changed scenes checked",
            edge.as_ref().map(|e| format!(", --max-edge-pixels {e}")).unwrap_or_default(),
            blessed.len(),
            t.tried
        );
        for ((mutation, scene), results) in &t.table {
            println!("  {mutation:32} {scene:14} {}", results.join(", "));
        }
        println!("false alarms: {}, misses: {}", t.false_alarms.len(), t.misses.len());
        if kind == "reference" {
            assert!(t.false_alarms.is_empty(), "false alarms:\n{}", t.false_alarms.join("\n"));
            assert!(t.misses.is_empty(), "misses:\n{}", t.misses.join("\n"));
        } else {
            for line in t.false_alarms.iter().chain(&t.misses) {
                println!("  {}", line.lines().next().unwrap_or_default());
            }
        }
    }
}
