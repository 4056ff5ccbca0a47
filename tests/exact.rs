//! Exact spheres and cylinders (docs/shading-notes.md, "Exact spheres and cylinders"): the
//! script option and its errors, the reference's true silhouette against one computed here
//! from the geometry alone, and what the GPU refuses or leaves out.

mod common;

use common::TestProject;
use footlight::render::{Coverage, ReferenceRenderer};
use footlight::render::{GpuRenderer, ShaderSource};
use footlight::scene::{Quadric, Scene};
use footlight::script::ScriptLimits;
use glam::{DVec2, DVec3};

const HEADER: &str = r#"settings(#{ width: 96, height: 64, background: rgb(0.0, 0.0, 0.0) });
camera(#{ position: vec3(0.0, 0.0, 4.0), target: vec3(0.0, 0.0, 0.0), fov: 40.0 });
directional_light(#{ direction: vec3(-0.3, -0.4, -1.0) });
"#;

fn mesh_of(scene: &Scene, index: usize) -> &footlight::scene::Mesh {
    &scene.meshes[common::object_meshes(scene)[index]]
}

#[test]
fn spheres_and_cylinders_are_exact_unless_tessellated_and_bad_uses_name_their_line() {
    let project = TestProject::new();
    let source = format!(
        "{HEADER}sphere(#{{ radius: 0.7 }});\n\
         cylinder(#{{ radius: 0.3, height: 2.0, exact: true }});\n\
         sphere(#{{ radius: 0.7, exact: false }});\n\
         let p = sphere(#{{ radius: 0.7 }});\n\
         p.paint(|position, normal| rgb(1.0, 0.0, 0.0));\n\
         sphere(#{{ radius: 0.7, segments: 8 }});\n\
         cylinder(#{{ segments: 6 }});\n\
         cylinder(#{{}});\n"
    );
    let scene = project.load("scene.rhai", &source).unwrap();
    // By default (or with `exact: true`), the true surface.
    assert_eq!(mesh_of(&scene, 0).quadric, Some(Quadric::Sphere { radius: 0.7 }));
    assert_eq!(mesh_of(&scene, 1).quadric, Some(Quadric::Cylinder { radius: 0.3, height: 2.0 }));
    assert_eq!(mesh_of(&scene, 6).quadric, Some(Quadric::Cylinder { radius: 0.5, height: 1.0 }));
    // `exact: false`: the faceted 32x16 mesh.
    assert_eq!(mesh_of(&scene, 2).quadric, None);
    assert_eq!(mesh_of(&scene, 2).triangle_count(), 32 * 16 * 2 - 2 * 32);
    // A tessellation: a mesh of it (a low-poly look is a choice).
    assert_eq!(mesh_of(&scene, 4).quadric, None);
    assert_eq!(mesh_of(&scene, 4).triangle_count(), 8 * 16 * 2 - 2 * 8);
    assert_eq!(mesh_of(&scene, 5).quadric, None);
    // Painted, an exact sphere becomes its faceted mesh with the colours.
    let painted = mesh_of(&scene, 3);
    assert_eq!(painted.quadric, None);
    assert_eq!(painted.colors.len(), painted.positions.len());
    assert!(painted.positions.len() > 100);

    let cases = [
        ("sphere(#{ exact: true, segments: 8 });", "`segments` tessellates a mesh"),
        ("sphere(#{ exact: true, rings: 8 });", "`rings` tessellates a mesh"),
        ("cylinder(#{ exact: true, segments: 8 });", "`segments` tessellates a mesh"),
        ("sphere(#{ exact: 1 });", "`exact`"),
    ];
    for (line, expected) in cases {
        let source = format!("{HEADER}{line}\n");
        let (at, _, message) = project.script_error(&source, &ScriptLimits::default());
        assert!(at >= 4, "{line}: line {at}: {message}");
        assert!(message.contains(expected), "{line}: {message}");
    }
}

/// How far (in scene units) the ray from `eye` through screen point `(x, y)` passes outside
/// a sphere of `radius` around `centre` (negative inside): the true coverage of a sphere,
/// from the camera's geometry alone.
fn covers(
    x: f64,
    y: f64,
    size: (u32, u32),
    fov_y: f64,
    eye: DVec3,
    centre: DVec3,
    radius: f64,
) -> f64 {
    let (w, h) = (size.0 as f64, size.1 as f64);
    let tan = (fov_y.to_radians() / 2.0).tan();
    let ndc = DVec2::new(2.0 * x / w - 1.0, 1.0 - 2.0 * y / h);
    // The camera looks down -Z from `eye`.
    let d = DVec3::new(ndc.x * tan * w / h, ndc.y * tan, -1.0).normalize();
    let to_centre = centre - eye;
    let closest = (to_centre - d * to_centre.dot(d)).length();
    closest - radius
}

#[test]
fn the_reference_silhouette_of_an_exact_sphere_is_the_true_one_and_a_mesh_misses_it() {
    let project = TestProject::new();
    let centre = DVec3::new(0.3, -0.2, 0.0);
    let body = "position: vec3(0.3, -0.2, 0.0), radius: 1.1";
    let exact = project
        .load("exact.rhai", &format!("{HEADER}sphere(#{{ {body}, exact: true }});\n"))
        .unwrap();
    let mesh = project
        .load("mesh.rhai", &format!("{HEADER}sphere(#{{ {body}, exact: false }});\n"))
        .unwrap();
    let count = |scene: &Scene| {
        let image = ReferenceRenderer::render(scene, &scene.frame(0).unwrap());
        let mut wrong = 0;
        let mut checked = 0;
        for y in 0..image.height {
            for x in 0..image.width {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let margin = covers(px, py, (96, 64), 40.0, DVec3::new(0.0, 0.0, 4.0), centre, 1.1);
                if margin.abs() < 1e-9 {
                    continue; // on the silhouette to within rounding: either answer is right
                }
                checked += 1;
                let covered =
                    image.coverage[(y * image.width + x) as usize] != Coverage::Background;
                wrong += usize::from(covered != (margin < 0.0));
            }
        }
        (wrong, checked)
    };
    let (wrong, checked) = count(&exact);
    assert_eq!(checked, 96 * 64);
    assert_eq!(wrong, 0, "the exact sphere's coverage is the true disc");
    // The 32x16 mesh is inside the true sphere: some silhouette pixels are missed.
    let (wrong, _) = count(&mesh);
    assert!(wrong > 0, "the faceted sphere should miss pixels of the true disc");
}

#[test]
fn an_exact_sphere_scaled_to_zero_on_an_axis_draws_nothing_on_either_renderer() {
    let project = TestProject::new();
    let source =
        format!("{HEADER}sphere(#{{ radius: 1.0, exact: true, scale: vec3(1.0, 0.0, 1.0) }});\n");
    let scene = project.load("flat.rhai", &source).unwrap();
    let frame = scene.frame(0).unwrap();
    let reference = ReferenceRenderer::render(&scene, &frame);
    assert!(reference.coverage.iter().all(|c| *c == Coverage::Background));
    common::on_each_gpu("an_exact_sphere_scaled_to_zero_draws_nothing", |ctx| {
        let image = common::render_frame(ctx, &scene, 0);
        assert!(image.pixels.iter().all(|p| *p == [0.0, 0.0, 0.0]), "the GPU drew the flat sphere");
    });
}

#[test]
fn with_msaa_each_sample_of_an_exact_sphere_is_covered_as_its_own_ray_says() {
    common::on_each_gpu("with_msaa_each_sample_of_an_exact_sphere", |ctx| {
        // A white sphere lit by the scene ambient alone on black, in linear encoding: a pixel's
        // value is the share of its 4 samples the sphere covers (k / 4 is exact in f16).
        let project = TestProject::new();
        let source = "settings(#{ width: 96, height: 64, samples: 4, encoding: \"linear\", \
                      ambient: rgb(1, 1, 1), background: rgb(0, 0, 0) });\n\
                      camera(#{ position: vec3(0.0, 0.0, 4.0), target: vec3(0.0, 0.0, 0.0), fov: 40.0 });\n\
                      sphere(#{ radius: 1.1, exact: true, position: vec3(0.3, -0.2, 0.0), \
                      material: material(#{ ambient: rgb(1, 1, 1), diffuse: rgb(0, 0, 0), \
                      specular: rgb(0, 0, 0) }) });\n";
        let scene = project.load("msaa.rhai", source).unwrap();
        let image = common::render_frame(ctx, &scene, 0);
        // The standard 4x sample positions.
        let offsets = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];
        let (eye, centre) = (DVec3::new(0.0, 0.0, 4.0), DVec3::new(0.3, -0.2, 0.0));
        let (mut partial, mut wrong) = (0, Vec::new());
        for y in 0..64u32 {
            for x in 0..96u32 {
                let margins: Vec<f64> = offsets
                    .iter()
                    .map(|&(ox, oy)| {
                        covers(x as f64 + ox, y as f64 + oy, (96, 64), 40.0, eye, centre, 1.1)
                    })
                    .collect();
                if margins.iter().any(|m| m.abs() < 1e-5) {
                    continue; // a sample on the silhouette to within f32: either answer is right
                }
                let expected = margins.iter().filter(|&&m| m < 0.0).count();
                let got = (image.pixels[(y * 96 + x) as usize][0] * 4.0).round() as usize;
                partial += usize::from(expected > 0 && expected < 4);
                if got != expected {
                    wrong.push((x, y, got, expected));
                }
            }
        }
        assert!(partial > 40, "the silhouette should cross pixels: {partial}");
        assert!(wrong.is_empty(), "samples covered otherwise than their rays say: {wrong:?}");
    });
}

#[test]
fn a_material_shader_on_an_exact_sphere_gets_the_true_surface_s_uv() {
    common::on_each_gpu("a_material_shader_on_an_exact_sphere", |ctx| {
        let project = TestProject::new();
        project.write(
            "uv.wgsl",
            "fn shade_material(s: Surface) -> vec3<f32> {\n    return vec3<f32>(s.uv, 0.0);\n}\n",
        );
        let source = format!(
            "{HEADER}sphere(#{{ radius: 1.0, exact: true, material: material(#{{ shader: \"uv.wgsl\" }}) }});\n"
        );
        let scene = project.load("s.rhai", &source).unwrap();
        let image = common::render_frame(ctx, &scene, 0);
        // The pixel at (48, 32) sees the sphere where the ray through its centre meets it: the
        // uv of docs/scripting.md there (u around +Y from -X towards +Z, v from the bottom).
        let eye = DVec3::new(0.0, 0.0, 4.0);
        let tan = (20.0f64).to_radians().tan();
        let ndc = DVec2::new(2.0 * 48.5 / 96.0 - 1.0, 1.0 - 2.0 * 32.5 / 64.0);
        let d = DVec3::new(ndc.x * tan * 1.5, ndc.y * tan, -1.0).normalize();
        let t = -eye.dot(d) - (eye.dot(d).powi(2) - eye.dot(eye) + 1.0).sqrt();
        let expected = footlight::scene::sphere_uv((eye + t * d).normalize());
        let got = image.pixels[32 * 96 + 48];
        assert!(
            (got[0] as f64 - expected.x).abs() < 1e-4 && (got[1] as f64 - expected.y).abs() < 1e-4,
            "uv {got:?}, the true surface's {expected}"
        );
        // And the material's pixels are its own: no Phong shading (blue stays 0 on the sphere).
        assert_eq!(got[2], 0.0);
    });
}

#[test]
fn a_main_shader_without_the_exact_stages_is_an_error_naming_it() {
    common::on_each_gpu("a_main_shader_without_the_exact_stages_is_an_error_naming_it", |ctx| {
        let project = TestProject::new();
        let scene =
            project.load("s.rhai", &format!("{HEADER}sphere(#{{ exact: true }});\n")).unwrap();
        // A user's copy of the main shader from before exact quadrics: no fs_exact.
        let text = footlight::shader::BUILTIN_SHADER.replace("fn fs_exact(", "fn fs_exact_old(");
        let path = project.write("old.wgsl", &text);
        let shader = ShaderSource { text, path };
        let Err(e) = GpuRenderer::new(ctx, &scene, &shader) else {
            panic!("a shader without fs_exact cannot draw exact spheres");
        };
        let message = e.to_string();
        assert!(message.contains("old.wgsl") && message.contains("fs_exact"), "{message}");
    });
}

/// A main shader that naga accepts but whose exact stage the GPU refuses (an input no
/// vertex buffer gives) is an error naming the file, the same as for the shading stage,
/// though the exact pipelines are compiled on a thread of their own.
#[test]
fn a_main_shader_whose_exact_stage_the_gpu_refuses_is_an_error_naming_it() {
    common::on_each_gpu("a_main_shader_whose_exact_stage_the_gpu_refuses", |ctx| {
        let project = TestProject::new();
        let scene =
            project.load("s.rhai", &format!("{HEADER}sphere(#{{ radius: 1.0 }});\n")).unwrap();
        let text = footlight::shader::BUILTIN_SHADER.replace(
            "fn vs_exact(v: VertexIn, @builtin(vertex_index) index: u32)",
            "fn vs_exact(v: VertexIn, @location(7) stray: vec4<f32>, @builtin(vertex_index) index: u32)",
        );
        assert_ne!(text, footlight::shader::BUILTIN_SHADER);
        let path = project.write("refused.wgsl", &text);
        let Err(e) = GpuRenderer::new(ctx, &scene, &ShaderSource { text, path }) else {
            panic!("the GPU cannot build vs_exact with an input no vertex buffer gives");
        };
        let message = e.to_string();
        assert!(
            message.contains("refused.wgsl") && message.contains("refused the pipeline"),
            "{message}"
        );
    });
}

#[test]
fn an_exact_sphere_is_drawn_as_its_screen_quad_and_as_its_box_where_it_must_with_the_same_pixels() {
    common::on_each_gpu("an_exact_sphere_is_drawn_as_its_screen_quad", |ctx| {
        let project = TestProject::new();
        let scene = project
            .load(
                "s.rhai",
                &format!("{HEADER}sphere(#{{ radius: 1.1, position: vec3(0.3, -0.2, 0.0) }});\n"),
            )
            .unwrap();
        let mut quad = GpuRenderer::new(ctx.clone(), &scene, &ShaderSource::builtin()).unwrap();
        let with_quad = quad.render(&scene, &scene.frame(0).unwrap()).unwrap();
        assert_eq!(quad.sphere_quads(), 1, "a sphere beyond the near plane gets its quad");
        // A user's copy of the main shader from before the quad: its Object has no `quad`, and
        // its spheres are drawn as their box.
        let text = footlight::shader::BUILTIN_SHADER
            .replace("    quad: array<vec4<f32>, 4>,\n", "")
            .replace("object.quad[index & 3u].xyz", "v.position");
        assert_ne!(text, footlight::shader::BUILTIN_SHADER);
        let path = project.write("old.wgsl", &text);
        let mut boxed =
            GpuRenderer::new(ctx.clone(), &scene, &ShaderSource { text, path }).unwrap();
        let with_box = boxed.render(&scene, &scene.frame(0).unwrap()).unwrap();
        assert_eq!(boxed.sphere_quads(), 0);
        // A copy with the field but a vs_exact that does not read the vertex index: the box too.
        let text = footlight::shader::BUILTIN_SHADER
            .replace(
                "fn vs_exact(v: VertexIn, @builtin(vertex_index) index: u32)",
                "fn vs_exact(v: VertexIn)",
            )
            .replace("object.quad[index & 3u].xyz", "v.position");
        assert!(
            text.contains("quad: array<vec4<f32>, 4>") && !text.contains("vertex_index) index")
        );
        let path = project.write("field_only.wgsl", &text);
        let mut field_only =
            GpuRenderer::new(ctx.clone(), &scene, &ShaderSource { text, path }).unwrap();
        let with_field_only = field_only.render(&scene, &scene.frame(0).unwrap()).unwrap();
        assert_eq!(field_only.sphere_quads(), 0);
        assert_eq!(with_field_only.pixels, with_box.pixels, "both copies draw the box");
        // The same rays meet the same surface: a pixel differs at most by f32 rounding (its ray
        // starts on the quad's plane or on the box), and coverage not at all.
        let covered = |p: &[f32; 3]| p.iter().any(|c| *c > 0.0);
        let mut lit = 0;
        for (a, b) in with_quad.pixels.iter().zip(&with_box.pixels) {
            assert_eq!(covered(a), covered(b), "coverage differs");
            lit += usize::from(covered(a));
            assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-4), "{a:?} against {b:?}");
        }
        assert!(lit > 1000, "the sphere fills part of the image: {lit} pixels");
        // The camera inside a sphere (lit by the scene ambient alone, so every pixel that sees
        // it is white): its box, from inside.
        let source = "settings(#{ width: 96, height: 64, ambient: rgb(1, 1, 1), background: rgb(0, 0, 0) });\n\
                      camera(#{ position: vec3(0.0, 0.0, 4.0), target: vec3(0.0, 0.0, 0.0), fov: 40.0 });\n\
                      sphere(#{ radius: 8.0, position: vec3(0.0, 0.0, 3.0), material: material(#{ \
                      ambient: rgb(1, 1, 1), diffuse: rgb(0, 0, 0), specular: rgb(0, 0, 0) }) });\n";
        let inside = project.load("in.rhai", source).unwrap();
        let mut renderer = GpuRenderer::new(ctx, &inside, &ShaderSource::builtin()).unwrap();
        let image = renderer.render(&inside, &inside.frame(0).unwrap()).unwrap();
        assert_eq!(renderer.sphere_quads(), 0);
        assert!(image.pixels.iter().all(covered), "from inside, the sphere fills the view");
    });
}

/// A pipeline is built for each kind of exact quadric the scene has and for no other
/// (lavapipe compiles a pipeline when it is made), and a scene rebuilt with a new kind
/// (what `watch` does after an edit) gets that kind's pipeline and draws it.
#[test]
fn exact_pipelines_are_built_for_the_kinds_the_scene_has() {
    common::on_each_gpu("exact_pipelines_are_built_for_the_kinds_the_scene_has", |ctx| {
        let project = TestProject::new();
        let sphere = "sphere(#{ radius: 0.8, position: vec3(-0.9, 0.0, 0.0) });\n";
        let cylinder = "cylinder(#{ radius: 0.6, height: 1.2, position: vec3(0.9, 0.0, 0.0) });\n";
        let tessellated = "cylinder(#{ radius: 0.6, height: 1.2, segments: 12 });\n";
        let built = |source: String| {
            let scene = project.load("kinds.rhai", &source).unwrap();
            let renderer = GpuRenderer::new(ctx.clone(), &scene, &ShaderSource::builtin()).unwrap();
            renderer.exact_pipelines_built()
        };
        assert_eq!(built(format!("{HEADER}{sphere}")), [true, false], "spheres alone");
        assert_eq!(built(format!("{HEADER}{cylinder}")), [false, true], "cylinders alone");
        assert_eq!(built(format!("{HEADER}{sphere}{cylinder}")), [true, true], "both");
        assert_eq!(built(format!("{HEADER}{tessellated}")), [false, false], "a mesh only");
        // Spheres first, then the script edited to add a cylinder: the rebuilt renderer draws
        // it, with the pixels of a renderer made for the new scene at once.
        let before = project.load("edit.rhai", &format!("{HEADER}{sphere}")).unwrap();
        let renderer = GpuRenderer::new(ctx.clone(), &before, &ShaderSource::builtin()).unwrap();
        let after = project.load("edit.rhai", &format!("{HEADER}{sphere}{cylinder}")).unwrap();
        let mut rebuilt = renderer.rebuild(&after, &ShaderSource::builtin()).unwrap();
        assert_eq!(rebuilt.exact_pipelines_built(), [true, true]);
        let image = rebuilt.render(&after, &after.frame(0).unwrap()).unwrap();
        let fresh = common::render_frame(ctx, &after, 0);
        assert_eq!(image.pixels, fresh.pixels);
        // The cylinder's half of the image is drawn.
        let width = image.width as usize;
        let right =
            image.pixels.iter().enumerate().filter(|(i, p)| i % width > width / 2 && p[0] > 0.0);
        assert!(right.count() > 200, "the cylinder is drawn after the rebuild");
    });
}

/// A main shader whose exact front pre-pass the GPU refuses (its index written as a float
/// into the integer target) is drawn without the pre-pass, with the same frame, and one
/// warning names the file and says, on its first line, what to check (wgpu's own report,
/// over several lines, follows it).
#[test]
fn a_refused_exact_front_pre_pass_is_a_warning_naming_the_shader_and_the_frame_stays_right() {
    let test = "a_refused_exact_front_pre_pass_is_a_warning";
    common::on_each_gpu(test, |_| {
        let project = TestProject::new();
        project.write("rows.rhai", &overlapping_rows(24));
        let text = footlight::shader::BUILTIN_SHADER
            .replace("    @location(0) index: u32,", "    @location(0) index: f32,")
            .replace(
                "ExactFrontFragment(u32(object.quadric.w), e.depth)",
                "ExactFrontFragment(object.quadric.w, e.depth)",
            );
        assert_eq!(text.matches("index: f32").count(), 1);
        assert!(text.contains("ExactFrontFragment(object.quadric.w, e.depth)"));
        project.write("front_as_float.wgsl", &text);
        let backend = common::test_backend().name();
        let render = |out: &str, extra: &[&str]| {
            let mut args =
                vec!["render", "rows.rhai", "--frame", "0", "--backend", backend, "--out", out];
            args.extend_from_slice(extra);
            common::run_footlight(&args, project.root(), &[])
        };
        let refused = render("refused", &["--shader", "front_as_float.wgsl"]);
        let message = common::stderr_of(&refused);
        assert!(refused.status.success(), "{message}");
        let warnings: Vec<&str> = message.lines().filter(|l| l.starts_with("warning:")).collect();
        assert_eq!(warnings.len(), 1, "{message}");
        let line = warnings[0];
        assert!(
            line.contains("front_as_float.wgsl: the GPU refused the exact front pre-pass"),
            "{line}"
        );
        assert!(
            line.contains("exact objects are drawn without it") && line.contains("fs_exact_front"),
            "{line}"
        );
        assert!(!line.contains("  "), "no run of spaces: {line}");
        // Without the pre-pass the picture is the same: the built-in shader with it switched off.
        let reference = render("reference", &["--no-skip=exact-front"]);
        assert!(reference.status.success(), "{}", common::stderr_of(&reference));
        let frame =
            |dir: &str| std::fs::read(project.path(&format!("{dir}/frame_0000.png"))).unwrap();
        assert_eq!(frame("refused"), frame("reference"));
    });
}

/// Rows of overlapping exact spheres and a cylinder among them, lit by `lights` point lights:
/// enough overlap, for that many lights, for the exact front pre-pass to be drawn.
fn overlapping_rows(lights: usize) -> String {
    let mut s = String::from(
        "settings(#{ width: 96, height: 64, background: rgb(0.0, 0.0, 0.0) });\n\
         camera(#{ position: vec3(0.0, 0.6, 6.0), target: vec3(0.0, 0.3, 0.0), fov: 45.0 });\n",
    );
    for row in 0..4 {
        for k in 0..5 {
            let (x, z) = (-2.0 + k as f64, -1.2 * row as f64);
            if (row, k) == (1, 2) {
                s += &format!(
                    "cylinder(#{{ radius: 0.4, height: 1.4, position: vec3({x}, 0.3, {z}) }});\n"
                );
            } else {
                s += &format!("sphere(#{{ radius: 0.6, position: vec3({x}, 0.3, {z}) }});\n");
            }
        }
    }
    for k in 0..lights {
        let x = -3.0 + k as f64 * 0.25;
        s += &format!(
            "point_light(#{{ position: vec3({x}, 2.0, 1.0), diffuse: rgb(0.2, 0.2, 0.2) }});\n"
        );
    }
    s
}

#[test]
fn the_exact_front_pre_pass_shades_only_the_nearest_exact_fragment_of_each_pixel() {
    common::on_each_gpu("the_exact_front_pre_pass_shades_only", |ctx| {
        use footlight::render::Skips;
        let project = TestProject::new();
        let scene = project.load("rows.rhai", &overlapping_rows(24)).unwrap();
        let frame = scene.frame(0).unwrap();
        let render = |shader: &ShaderSource, skips: Skips| {
            let mut r = GpuRenderer::with_skips(ctx.clone(), &scene, shader, skips).unwrap();
            let image = r.render(&scene, &frame).unwrap();
            (image, r.drew_exact_front())
        };
        let builtin = ShaderSource::builtin();
        let without = Skips { exact_front: false, ..Skips::default() };
        let (truth, drawn) = render(&builtin, without);
        assert!(!drawn, "--no-skip=exact-front draws no pre-pass");
        let (with_pre_pass, drawn) = render(&builtin, Skips::default());
        assert!(drawn, "overlapping rows under 24 lights get the pre-pass");
        assert_eq!(with_pre_pass.pixels, truth.pixels, "the pre-pass changes no pixel");
        // A copy of the shader whose exact shading writes depth backwards (the farthest wins
        // the test): without the pre-pass, every shaded fragment takes part in the depth test
        // and the farthest exact surfaces show; with it, no fragment but the nearest of its
        // pixel is shaded, so the picture is the true one whatever depth the shading writes.
        let text = footlight::shader::BUILTIN_SHADER
            .replace(
                "vec4<f32>(e.color, 1.0)), e.depth)",
                "vec4<f32>(e.color, 1.0)), 1.0 - e.depth)",
            )
            .replace(
                "vec4<f32>(e.color, 1.0), e.depth)",
                "vec4<f32>(e.color, 1.0), 1.0 - e.depth)",
            );
        assert_eq!(text.matches("1.0 - e.depth").count(), 2, "both exact shading stages changed");
        let backwards = ShaderSource { path: project.write("backwards.wgsl", &text), text };
        let (farthest, drawn) = render(&backwards, without);
        assert!(!drawn);
        let differ = farthest.pixels.iter().zip(&truth.pixels).filter(|(a, b)| a != b).count();
        assert!(differ > 200, "without the pre-pass the farthest surfaces show: {differ} pixels");
        let (nearest, drawn) = render(&backwards, Skips::default());
        assert!(drawn);
        assert_eq!(nearest.pixels, truth.pixels, "only the nearest exact fragments were shaded");
    });
}

#[test]
fn the_exact_front_pre_pass_is_left_out_where_it_would_not_pay() {
    common::on_each_gpu("the_exact_front_pre_pass_is_left_out", |ctx| {
        let project = TestProject::new();
        let drawn = |source: &str| {
            let scene = project.load("s.rhai", source).unwrap();
            let mut r = GpuRenderer::new(ctx.clone(), &scene, &ShaderSource::builtin()).unwrap();
            r.render(&scene, &scene.frame(0).unwrap()).unwrap();
            r.drew_exact_front()
        };
        assert!(drawn(&overlapping_rows(24)));
        // The same overlap under one light: the lighting it saves costs less than the pass.
        assert!(!drawn(&overlapping_rows(1)));
        // 24 lights, and spheres side by side that do not overlap on screen.
        let apart = overlapping_rows(24)
            .lines()
            .filter(|l| !l.starts_with("sphere") && !l.starts_with("cylinder"))
            .chain([
                "sphere(#{ radius: 0.3, position: vec3(-1.5, 0.3, 0.0) });",
                "sphere(#{ radius: 0.3, position: vec3(1.5, 0.3, 0.0) });",
            ])
            .collect::<Vec<_>>()
            .join("\n");
        assert!(!drawn(&apart));
    });
}
