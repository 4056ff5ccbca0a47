//! Shadows (docs/shading-notes.md, "Shadows"): the script settings and their errors, the
//! traced shadow rays of the reference, and the GPU's shadow maps measured against them.

mod common;

use common::TestProject;
use footlight::accuracy::against_reference;
use footlight::render::ReferenceRenderer;
use footlight::scene::{NodeKind, ShadowFilter};
use footlight::script::ScriptLimits;

/// A sphere over a plane, a cube beside it, and one light of `light`'s kind (its options
/// spliced in).
fn scene_with(light: &str) -> String {
    format!(
        r#"settings(#{{ width: 160, height: 90, frames: 1, background: rgb(0.0, 0.0, 0.0),
                      ambient: rgb(0.0, 0.0, 0.0) }});
camera(#{{ position: vec3(0.0, 3.0, 6.0), target: vec3(0.0, 0.5, 0.0), fov: 45.0 }});
plane(#{{ size: 8.0, material: material(#{{ ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8),
                                            specular: rgb(0.0, 0.0, 0.0) }}) }});
sphere(#{{ radius: 0.6, position: vec3(0.0, 1.0, 0.0),
           material: material(#{{ diffuse: rgb(0.8, 0.3, 0.2), specular: rgb(0.0, 0.0, 0.0) }}) }});
cube(#{{ size: 0.5, position: vec3(1.5, 0.25, 0.5) }});
{light}
"#
    )
}

const SPOT: &str = r#"spot_light(#{ position: vec3(-1.5, 3.0, 1.5), direction: vec3(0.5, -1.0, -0.5),
    inner: 20.0, outer: 30.0, ambient: rgb(0.1, 0.1, 0.1), specular: rgb(0.0, 0.0, 0.0) OPTIONS });"#;

fn spot(options: &str) -> String {
    scene_with(&SPOT.replace("OPTIONS", options))
}

#[test]
fn shadow_settings_are_read_back_and_bad_ones_name_their_line() {
    let project = TestProject::new();
    let scene = project
        .load(
            "scene.rhai",
            &spot(
                ", cast_shadows: true, shadow_resolution: 512, shadow_filter: \"hard\", \
                   shadow_bias: #{ constant: 0.5, slope: 2.0 }",
            ),
        )
        .unwrap();
    let light = scene
        .nodes
        .iter()
        .find_map(|n| match &n.kind {
            NodeKind::Light(l) => Some(l.clone()),
            _ => None,
        })
        .unwrap();
    assert!(light.cast_shadows);
    assert_eq!(light.shadow.resolution, 512);
    assert_eq!(light.shadow.filter, ShadowFilter::Hard);
    assert_eq!((light.shadow.constant_bias, light.shadow.slope()), (0.5, 2.0));
    // The defaults: off, hard, 1024 texels, and the filter's own slope bias.
    let plain = project.load("plain.rhai", &spot("")).unwrap();
    let NodeKind::Light(light) = &plain.nodes.last().unwrap().kind else { panic!() };
    assert!(!light.cast_shadows);
    assert_eq!((light.shadow.filter, light.shadow.resolution), (ShadowFilter::Hard, 1024));
    assert_eq!((light.shadow.constant_bias, light.shadow.slope()), (1.0, 1.5));
    let pcf = project.load("pcf.rhai", &spot(", shadow_filter: \"pcf\"")).unwrap();
    let NodeKind::Light(light) = &pcf.nodes.last().unwrap().kind else { panic!() };
    assert_eq!(light.shadow.slope(), 3.0);

    for (options, expected) in [
        (", cast_shadows: 1", "`cast_shadows` must be true or false"),
        (", shadow_resolution: 8", "`shadow_resolution` (8) must be a whole number"),
        (", shadow_resolution: 100.5", "must be a whole number"),
        (", shadow_filter: \"soft\"", "`shadow_filter` \"soft\" is not a filter"),
        (", shadow_bias: -1", "`shadow_bias`"),
        (", shadow_bias: #{ offset: 1.0 }", "`shadow_bias` has no `offset`"),
    ] {
        let source = spot(options);
        let (line, _, message) = project.script_error(&source, &ScriptLimits::default());
        assert_eq!(line, 9, "{message}");
        assert!(message.contains(expected), "{options}: {message}");
    }
    let source = scene_with("cube(#{ shadows: 2 });");
    let (_, _, message) = project.script_error(&source, &ScriptLimits::default());
    assert!(message.contains("`shadows` must be true or false"), "{message}");
}

#[test]
fn exact_shadows_darken_what_the_light_cannot_reach() {
    let project = TestProject::new();
    let lit = project.load("lit.rhai", &spot("")).unwrap();
    let shadowed = project.load("shadowed.rhai", &spot(", cast_shadows: true")).unwrap();
    let (a, b) = (lit.frame(0).unwrap(), shadowed.frame(0).unwrap());
    let (a, b) = (ReferenceRenderer::render(&lit, &a), ReferenceRenderer::render(&shadowed, &b));
    let mut darker = 0;
    for i in 0..a.pixels.len() {
        let (p, q) = (a.pixels[i], b.pixels[i]);
        if b.shadowed[i] {
            assert!(q.cmple(p).all(), "a shadowed pixel is never brighter");
            darker += usize::from(q.max_element() < p.max_element());
        } else {
            assert_eq!(p, q, "pixel {i}: no shadow, no change");
        }
    }
    // The sphere's and the cube's shadows on the plane.
    assert!(darker > 200, "{darker} pixels in shadow");
    // Nothing casts: the same picture as no shadows at all.
    let none = project
        .load(
            "none.rhai",
            &spot(", cast_shadows: true")
                .replace("radius: 0.6,", "radius: 0.6, shadows: false,")
                .replace("cube(#{ size: 0.5,", "cube(#{ size: 0.5, shadows: false,")
                .replace("plane(#{ size: 8.0,", "plane(#{ size: 8.0, shadows: false,"),
        )
        .unwrap();
    let c = ReferenceRenderer::render(&none, &none.frame(0).unwrap());
    assert_eq!(a.pixels, c.pixels);
}

#[test]
fn spot_light_shadow_maps_match_the_exact_shadows_in_the_interior() {
    common::on_each_gpu("spot_light_shadow_maps_match_the_exact_shadows_in_the_interior", |ctx| {
        let project = TestProject::new();
        for filter in ["hard", "pcf"] {
            let options = format!(", cast_shadows: true, shadow_filter: \"{filter}\"");
            let scene = project.load("scene.rhai", &spot(&options)).unwrap();
            let frame = scene.frame(0).unwrap();
            let image = common::render_frame(ctx.clone(), &scene, 0);
            let reference = ReferenceRenderer::render(&scene, &frame);
            let f = against_reference(&image, &reference, &scene, &frame);
            println!("{filter}: {f}");
            assert!(f.shadowed > 100, "{filter}: {f}");
            // Interior pixels, lit and shadowed, are exact with either filter at its default bias.
            assert_eq!(f.codes_differ_by_more_than_one, 0, "{filter}: {f}");
            assert!(f.max_error < 1e-3, "{filter}: {f}");
            // At most half the edge pixels disagree (a guard taken from the measured 11-28%, not
            // a derived bound).
            assert!(f.shadow_edge_differ * 2 <= f.shadow_edge, "{filter}: {f}");
        }
    });
}

#[test]
fn every_light_type_casts_on_the_gpu_where_the_reference_does() {
    common::on_each_gpu("every_light_type_casts_on_the_gpu_where_the_reference_does", |ctx| {
        let project = TestProject::new();
        for light in [
            "directional_light(#{ direction: vec3(-1.0, -2.0, -0.5), specular: rgb(0.0, 0.0, 0.0), cast_shadows: true });",
            "point_light(#{ position: vec3(1.0, 2.5, 1.0), specular: rgb(0.0, 0.0, 0.0), cast_shadows: true });",
            &SPOT.replace("OPTIONS", ", cast_shadows: true"),
        ] {
            let scene = project.load("scene.rhai", &scene_with(light)).unwrap();
            let frame = scene.frame(0).unwrap();
            let image = common::render_frame(ctx.clone(), &scene, 0);
            let reference = ReferenceRenderer::render(&scene, &frame);
            // Away from shadow edges, a pixel the traced ray shadows is dark on the GPU too: its
            // colour is within 5% of the reference's, never the lit colour.
            let (mut inside, mut agree) = (0, 0);
            for i in 0..image.pixels.len() {
                if reference.shadowed[i] && !reference.shadow_edge[i] {
                    inside += 1;
                    let want = reference.pixels[i];
                    let got = glam::DVec3::from(image.pixels[i].map(f64::from));
                    agree += usize::from((got - want).abs().max_element() < 0.05 * want.max_element().max(0.02));
                }
            }
            assert!(inside > 50, "{light}: {inside}");
            assert!(agree * 100 >= inside * 99, "{light}: {agree} of {inside} shadowed pixels agree");
        }
    });
}

#[test]
fn textured_and_toon_receivers_shadow_like_the_reference() {
    common::on_each_gpu("textured_and_toon_receivers_shadow_like_the_reference", |ctx| {
        let project = TestProject::new();
        let wood =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/textures/wood.png");
        std::fs::copy(wood, project.path("wood.png")).unwrap();
        let source = scene_with(
            "directional_light(#{ direction: vec3(-1.0, -2.0, -0.5), ambient: rgb(0.1, 0.1, 0.1), \
             cast_shadows: true });",
        )
        .replace(
            "ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.8, 0.8, 0.8),",
            "diffuse_map: \"wood.png\", uv_scale: 0.1, ambient: rgb(0.2, 0.2, 0.2), \
             diffuse: rgb(0.8, 0.8, 0.8),",
        )
        .replace(
            "material: material(#{ diffuse: rgb(0.8, 0.3, 0.2), specular: rgb(0.0, 0.0, 0.0) })",
            "material: material(#{ diffuse: rgb(0.8, 0.3, 0.2), specular: rgb(0.0, 0.0, 0.0), \
             shading: \"toon\", bands: 3 })",
        );
        assert!(source.contains("wood.png") && source.contains("toon"), "{source}");
        let scene = project.load("scene.rhai", &source).unwrap();
        let frame = scene.frame(0).unwrap();
        let image = common::render_frame(ctx, &scene, 0);
        let reference = ReferenceRenderer::render(&scene, &frame);
        let f = against_reference(&image, &reference, &scene, &frame);
        println!("{f}");
        assert!(f.shadowed > 50, "{f}");
        assert_eq!(f.codes_differ_by_more_than_one, 0, "{f}");
    });
}
