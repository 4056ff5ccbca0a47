//! Numerical stability: random valid scenes, with their parameters drawn across the whole
//! valid range and its extremes, rendered on the GPU and by the reference. Every pixel of
//! both must be finite and non-negative, and the GPU must agree with the reference.
//!
//! Agreement is relative (`|gpu - ref| <= tol * max(1, |ref|)`, since values reach 1e10
//! here) on interior pixels, with `tol = 2e-3 + 4e-7 * s` for the scene's largest shininess
//! `s`: f32's `pow(x, s) = exp2(s * log2(x))` carries an error of about 3.3e-7 * s. Up to 1% of interior pixels may exceed it: those on
//! discontinuities that f32 and f64 may resolve to different sides (a hard cone's edge, the
//! terminator where N.L changes sign and the specular term switches on, two surfaces that
//! meet, where the depth test picks by a hair); the accuracy rules of docs/accuracy.md exclude such
//! pixels, and the bound keeps a systematic error from hiding among them.

mod common;

use std::fmt::Write as _;

use footlight::accuracy::interior_mask;
use footlight::render::ReferenceRenderer;
use footlight::render::{GpuContext, GpuRenderer, ShaderSource};
use proptest::prelude::*;

/// A number spread over many orders of magnitude: 10^[lo, hi].
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| 10f64.powf(e))
}

fn v3(x: f64, y: f64, z: f64) -> String {
    format!("vec3({x:e}, {y:e}, {z:e})")
}

fn color() -> impl Strategy<Value = String> {
    prop_oneof![
        (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(r, g, b)| format!("rgb({r}, {g}, {b})")),
        log_uniform(-6.0, 4.0).prop_map(|c| format!("rgb({c:e}, {c:e}, 0)")),
        Just("rgb(0, 0, 0)".to_string()),
    ]
}

fn shininess() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(1e-4), Just(1.0), 1.0..512.0f64, Just(1e4)]
}

fn material() -> impl Strategy<Value = String> {
    (color(), color(), color(), shininess()).prop_map(|(a, d, s, n)| {
        format!("material(#{{ ambient: {a}, diffuse: {d}, specular: {s}, shininess: {n} }})")
    })
}

fn scale() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("1".to_string()),
        Just("vec3(1, 0, 1)".to_string()),
        Just("vec3(0, 1, 1)".to_string()),
        (log_uniform(-3.0, 1.0), log_uniform(-3.0, 1.0), log_uniform(-3.0, 1.0))
            .prop_map(|(x, y, z)| v3(x, y, z)),
        Just("vec3(-1, 1, 1)".to_string()),
    ]
}

fn object() -> impl Strategy<Value = String> {
    let shape = prop_oneof![
        (3u32..24, 2u32..12).prop_map(|(s, r)| format!("sphere(#{{ segments: {s}, rings: {r},")),
        Just("cube(#{".to_string()),
        (3u32..24).prop_map(|s| format!("cylinder(#{{ segments: {s},")),
        Just("mesh(\"degenerate.obj\", #{".to_string()),
    ];
    (shape, -3.0..3.0f64, 0.05..2.0f64, -3.0..3.0f64, -180.0..180.0f64, -90.0..90.0f64, scale(), material())
        .prop_map(|(shape, x, y, z, ry, rx, scale, m)| {
            format!(
                "{shape} position: {}, rotation: vec3({rx}, {ry}, 0), scale: {scale}, material: {m} }});",
                v3(x, y, z)
            )
        })
}

fn attenuation() -> impl Strategy<Value = String> {
    let term = prop_oneof![Just(0.0), log_uniform(-9.0, 3.0)];
    (log_uniform(-6.0, 3.0), term.clone(), term).prop_map(|(c, l, q)| v3(c, l, q))
}

fn direction() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1.0..1.0f64, -1.0..-0.01f64, -1.0..1.0f64).prop_map(|(x, y, z)| v3(x, y, z)),
        Just("vec3(0, -1, 0)".to_string()),
        Just("vec3(1e-9, -1, 0)".to_string()),
        Just("vec3(1, 0, 0)".to_string()),
    ]
}

fn light_position() -> impl Strategy<Value = String> {
    prop_oneof![
        (-4.0..4.0f64, -0.5..4.0f64, -4.0..4.0f64).prop_map(|(x, y, z)| v3(x, y, z)),
        // On the ground plane (surfels at and around the light) and touching a surface.
        Just("vec3(0, 0, 0)".to_string()),
        Just("vec3(0.25, 0, -0.5)".to_string()),
    ]
}

fn light() -> impl Strategy<Value = String> {
    let cone = prop_oneof![
        (0.0..90.0f64, 0.0..1.0f64).prop_map(|(o, f)| (o * f, o)),
        (0.0..90.0f64).prop_map(|o| (o, o)),
        Just((0.0, 0.0)),
        Just((90.0, 90.0)),
        Just((0.0, 90.0)),
    ];
    prop_oneof![
        (direction(), color(), color()).prop_map(|(d, a, c)| {
            format!("directional_light(#{{ direction: {d}, ambient: {a}, color: {c} }});")
        }),
        (light_position(), attenuation(), color(), color()).prop_map(|(p, k, a, c)| {
            format!(
                "point_light(#{{ position: {p}, attenuation: {k}, ambient: {a}, color: {c} }});"
            )
        }),
        (light_position(), direction(), cone, attenuation(), color()).prop_map(
            |(p, d, (inner, outer), k, c)| {
                format!(
                    "spot_light(#{{ position: {p}, direction: {d}, inner: {inner}, outer: {outer}, \
                     attenuation: {k}, color: {c} }});"
                )
            }
        ),
    ]
}

fn camera() -> impl Strategy<Value = String> {
    let eye = prop_oneof![
        (-8.0..8.0f64, 0.5..8.0f64, 2.0..10.0f64).prop_map(|(x, y, z)| v3(x, y, z)),
        // Looking (almost) straight down, parallel to the default up.
        Just("vec3(0, 8, 1e-7)".to_string()),
        Just("vec3(0, 8, 0)".to_string()),
    ];
    (eye, log_uniform(-3.0, -0.5), 1.0..6.0f64, 20.0..100.0f64).prop_map(|(eye, near, ratio, fov)| {
        let far = near * 10f64.powf(ratio);
        format!("camera(#{{ position: {eye}, target: vec3(0, 0.5, 0), near: {near:e}, far: {far:e}, fov: {fov} }});")
    })
}

fn scene() -> impl Strategy<Value = String> {
    (camera(), prop::collection::vec(object(), 0..4), prop::collection::vec(light(), 1..6), color())
        .prop_map(|(camera, objects, lights, ambient)| {
            let mut s =
                format!("settings(#{{ width: 48, height: 27, ambient: {ambient} }});\n{camera}\n");
            s += "plane(#{ size: 12 });\n";
            for line in objects.iter().chain(&lights) {
                let _ = writeln!(s, "{line}");
            }
            s
        })
}

/// Degenerate geometry: a zero-area face, a sliver, and a triangle whose normals are n, -n.
const DEGENERATE_OBJ: &str = "\
v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1e-7 0\nv 0 0 1\n\
vn 0 1 0\nvn 0 -1 0\nvn 0 0 0\n\
f 1//1 2//1 3//1\nf 1//1 5//1 2//1\nf 1//1 4//2 6//1\nf 2//3 4//3 6//3\n";

fn check(source: &str, ctx: GpuContext) -> Result<(), TestCaseError> {
    let project = common::TestProject::new();
    project.write("degenerate.obj", DEGENERATE_OBJ);
    let scene = project
        .load("scene.rhai", source)
        .map_err(|e| TestCaseError::fail(format!("a valid scene was refused: {e}")))?;
    let frame = scene.frame(0).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let mut gpu = GpuRenderer::new(ctx, &scene, &ShaderSource::builtin())
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let image = gpu.render(&scene, &frame).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let reference = ReferenceRenderer::render(&scene, &frame);
    for (name, pixels) in [("gpu", image.pixels.clone()), ("reference", reference.to_f32().pixels)]
    {
        for p in pixels {
            prop_assert!(p.iter().all(|c| c.is_finite() && *c >= 0.0), "{name} pixel {p:?}");
        }
    }
    let mask = interior_mask(&reference, &scene, &frame);
    let shininess = scene.materials.iter().map(|m| m.shininess).fold(0.0, f64::max);
    let tolerance = 2e-3 + 4e-7 * shininess;
    let (mut interior, mut beyond, mut worst) = (0usize, 0usize, 0.0f64);
    for ((g, r), inside) in image.pixels.iter().zip(&reference.pixels).zip(&mask) {
        if !inside {
            continue;
        }
        interior += 1;
        let err =
            (0..3).map(|c| (g[c] as f64 - r[c]).abs() / r[c].abs().max(1.0)).fold(0.0, f64::max);
        worst = worst.max(err);
        beyond += usize::from(err > tolerance);
    }
    prop_assert!(
        beyond as f64 <= 1.0 + 0.01 * interior as f64,
        "{beyond} of {interior} interior pixels beyond {tolerance:.1e} (worst {worst:.3e})"
    );
    Ok(())
}

proptest! {
    // A fixed seed keeps CI deterministic; PROPTEST_RNG_SEED=random (or a number) explores.
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_valid_scenes_stay_finite_and_match_the_reference(source in scene()) {
        static GPUS: std::sync::OnceLock<Vec<GpuContext>> = std::sync::OnceLock::new();
        for ctx in GPUS.get_or_init(|| common::gpus("stability")) {
            check(&source, ctx.clone()).map_err(|e| {
                TestCaseError::fail(format!("{e}\nscene (on {}):\n{source}", ctx.describe()))
            })?;
        }
    }
}
