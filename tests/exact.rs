//! Exact spheres and cylinders (docs/shading-notes.md, "Exact spheres and cylinders"): the
//! script option and its errors, the reference's true silhouette against one computed here
//! from the geometry alone, and what the GPU refuses or leaves out.

mod common;

use common::TestProject;
use footlight::render::gpu::{GpuRenderer, ShaderSource};
use footlight::render::reference::{Coverage, ReferenceRenderer};
use footlight::scene::{NodeKind, Quadric, Scene};
use footlight::script::ScriptLimits;
use glam::{DVec2, DVec3};

const HEADER: &str = r#"settings(#{ width: 96, height: 64, background: rgb(0.0, 0.0, 0.0) });
camera(#{ position: vec3(0.0, 0.0, 4.0), target: vec3(0.0, 0.0, 0.0), fov: 40.0 });
directional_light(#{ direction: vec3(-0.3, -0.4, -1.0) });
"#;

fn mesh_of(scene: &Scene, index: usize) -> &footlight::scene::Mesh {
    let objects: Vec<usize> = scene
        .nodes
        .iter()
        .filter_map(|n| match n.kind {
            NodeKind::Object { mesh, .. } => Some(mesh),
            _ => None,
        })
        .collect();
    &scene.meshes[objects[index]]
}

#[test]
fn exact_is_an_option_of_spheres_and_cylinders_and_bad_uses_name_their_line() {
    let project = TestProject::new();
    let source = format!(
        "{HEADER}sphere(#{{ radius: 0.7, exact: true }});\n\
         cylinder(#{{ radius: 0.3, height: 2.0, exact: true }});\n\
         sphere(#{{ radius: 0.7, exact: false }});\n\
         let p = sphere(#{{ radius: 0.7, exact: true }});\n\
         p.paint(|position, normal| rgb(1.0, 0.0, 0.0));\n"
    );
    let scene = project.load("scene.rhai", &source).unwrap();
    assert_eq!(mesh_of(&scene, 0).quadric, Some(Quadric::Sphere { radius: 0.7 }));
    assert_eq!(mesh_of(&scene, 1).quadric, Some(Quadric::Cylinder { radius: 0.3, height: 2.0 }));
    // Without it (or false), the faceted 32x16 mesh as before.
    assert_eq!(mesh_of(&scene, 2).quadric, None);
    assert_eq!(mesh_of(&scene, 2).triangle_count(), 32 * 16 * 2 - 2 * 32);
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
        (
            "sphere(#{ exact: true, material: material(#{ diffuse_map: \"t.png\" }) });",
            "cannot wear a material with maps",
        ),
        (
            "let s = sphere(#{ exact: true });\ns.material = material(#{ diffuse_map: \"t.png\" });",
            "cannot wear a material with maps",
        ),
    ];
    image::RgbImage::new(2, 2).save(project.path("t.png")).unwrap();
    for (line, expected) in cases {
        let source = format!("{HEADER}{line}\n");
        let (at, _, message) = project.script_error(&source, &ScriptLimits::default());
        assert!(at >= 4, "{line}: line {at}: {message}");
        assert!(message.contains(expected), "{line}: {message}");
    }
}

/// Whether the ray from `eye` through pixel centre `(x, y)` passes within `radius` of
/// `centre`: the true coverage of a sphere, from the camera's geometry alone.
fn covers(
    x: u32,
    y: u32,
    size: (u32, u32),
    fov_y: f64,
    eye: DVec3,
    centre: DVec3,
    radius: f64,
) -> f64 {
    let (w, h) = (size.0 as f64, size.1 as f64);
    let tan = (fov_y.to_radians() / 2.0).tan();
    let ndc = DVec2::new(2.0 * (x as f64 + 0.5) / w - 1.0, 1.0 - 2.0 * (y as f64 + 0.5) / h);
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
    let mesh = project.load("mesh.rhai", &format!("{HEADER}sphere(#{{ {body} }});\n")).unwrap();
    let count = |scene: &Scene| {
        let image = ReferenceRenderer::render(scene, &scene.frame(0).unwrap());
        let mut wrong = 0;
        let mut checked = 0;
        for y in 0..image.height {
            for x in 0..image.width {
                let margin = covers(x, y, (96, 64), 40.0, DVec3::new(0.0, 0.0, 4.0), centre, 1.1);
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
    let Some(ctx) = common::gpu("an_exact_sphere_scaled_to_zero_draws_nothing") else { return };
    let image = common::render_frame(ctx, &scene, 0);
    assert!(image.pixels.iter().all(|p| *p == [0.0, 0.0, 0.0]), "the GPU drew the flat sphere");
}

#[test]
fn the_gpu_refuses_exact_objects_with_msaa_at_the_object() {
    let Some(ctx) = common::gpu("the_gpu_refuses_exact_objects_with_msaa_at_the_object") else {
        return;
    };
    let project = TestProject::new();
    let source = format!(
        "{}cube(#{{}});\nsphere(#{{ exact: true }});\n",
        HEADER.replace("height: 64,", "height: 64, samples: 4,")
    );
    let scene = project.load("msaa.rhai", &source).unwrap();
    let Err(e) = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin()) else {
        panic!("MSAA with an exact sphere should be refused");
    };
    assert_eq!(e.location().map(|l| l.line), Some(5), "{e}");
    assert!(e.to_string().contains("`samples: 4`"), "{e}");
    // The reference renders it (it casts a ray per sample).
    let reference = ReferenceRenderer::render(&scene, &scene.frame(0).unwrap());
    assert!(reference.coverage.iter().any(|c| matches!(c, Coverage::Surface { .. })));
}

#[test]
fn a_main_shader_without_the_exact_stages_is_an_error_naming_it() {
    let Some(ctx) = common::gpu("a_main_shader_without_the_exact_stages_is_an_error_naming_it")
    else {
        return;
    };
    let project = TestProject::new();
    let scene = project.load("s.rhai", &format!("{HEADER}sphere(#{{ exact: true }});\n")).unwrap();
    // A user's copy of the main shader from before exact quadrics: no fs_exact.
    let text = footlight::shader::BUILTIN_SHADER.replace("fn fs_exact(", "fn fs_exact_old(");
    let path = project.write("old.wgsl", &text);
    let shader = ShaderSource { text, path };
    let Err(e) = GpuRenderer::new(ctx, &scene, &shader) else {
        panic!("a shader without fs_exact cannot draw exact spheres");
    };
    let message = e.to_string();
    assert!(message.contains("old.wgsl") && message.contains("fs_exact"), "{message}");
}
