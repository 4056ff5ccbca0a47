//! Rendered pixels against values computed by hand from the shading model (docs/shading-notes.md).
//!
//! Each scene is a ground plane (y = 0, normal +Y) seen from straight above. For a pixel,
//! the test casts the ray through the pixel centre itself (f64), finds the surfel on the
//! plane and evaluates the Phong formulas of the shading model there, written out again below,
//! independently of the shader, and compares with the GPU's linear float output.

mod common;

use footlight::image::Encoding;
use footlight::image::{encode_channel, ImageF32};
use glam::DVec3;

const SIZE: u32 = 64;
const HEIGHT: f64 = 10.0;
const FOV: f64 = 60.0;

/// The scene header: a camera 10 above the origin looking down (-Z up the image), a plane.
fn scene(material: &str, lights: &str, extra_settings: &str) -> String {
    format!(
        "settings(#{{ width: {SIZE}, height: {SIZE}, background: rgb(0.1, 0.2, 0.3) {extra_settings} }});
         camera(#{{ position: vec3(0, {HEIGHT}, 0), target: vec3(0, 0, 0), up: vec3(0, 0, -1), fov: {FOV} }});
         plane(#{{ size: 100, material: material(#{{ {material} }}) }});
         {lights}"
    )
}

/// The point of the plane seen through the centre of pixel (x, y).
fn surfel(x: u32, y: u32) -> DVec3 {
    let t = (FOV.to_radians() / 2.0).tan();
    let ndc_x = (x as f64 + 0.5) / SIZE as f64 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f64 + 0.5) / SIZE as f64 * 2.0;
    // Camera looks down -Y; its right is +X, its up is -Z.
    let dir = DVec3::new(ndc_x * t, -1.0, -ndc_y * t);
    DVec3::new(0.0, HEIGHT, 0.0) + dir * (HEIGHT / -dir.y)
}

struct Mat {
    ka: DVec3,
    kd: DVec3,
    ks: DVec3,
    shininess: f64,
}

enum Light {
    Directional { direction: DVec3 },
    Point { position: DVec3, att: DVec3 },
    Spot { position: DVec3, direction: DVec3, inner: f64, outer: f64, att: DVec3 },
}

struct Lit {
    light: Light,
    la: DVec3,
    ld: DVec3,
    ls: DVec3,
}

/// The shading model (docs/shading-notes.md, "Lighting"), for a surfel on the plane (N = +Y).
fn phong(p: DVec3, m: &Mat, lights: &[Lit]) -> DVec3 {
    let n = DVec3::Y;
    let v = (DVec3::new(0.0, HEIGHT, 0.0) - p).normalize();
    let terms = |l: DVec3, lit: &Lit| {
        let n_dot_l = n.dot(l);
        let diffuse_factor = n_dot_l.max(0.0);
        let r = 2.0 * n_dot_l * n - l;
        let specular_factor =
            if n_dot_l > 0.0 { v.dot(r).clamp(0.0, 1.0).powf(m.shininess) } else { 0.0 };
        (lit.la * m.ka, diffuse_factor * lit.ld * m.kd + specular_factor * lit.ls * m.ks)
    };
    let mut color = DVec3::ZERO;
    for lit in lights {
        color += match &lit.light {
            Light::Directional { direction } => {
                let (ambient, direct) = terms(-direction.normalize(), lit);
                ambient + direct
            }
            Light::Point { position, att } => {
                let d = (*position - p).length();
                let a = 1.0 / (att.x + att.y * d + att.z * d * d);
                let (ambient, direct) = terms((*position - p) / d, lit);
                a * (ambient + direct)
            }
            Light::Spot { position, direction, inner, outer, att } => {
                let d = (*position - p).length();
                let l = (*position - p) / d;
                let a = 1.0 / (att.x + att.y * d + att.z * d * d);
                let cos_phi = l.dot(-direction.normalize());
                let (ci, co) = (inner.to_radians().cos(), outer.to_radians().cos());
                let spot = if inner == outer {
                    if cos_phi >= co {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    ((cos_phi - co) / (ci - co)).clamp(0.0, 1.0)
                };
                let (ambient, direct) = terms(l, lit);
                a * (ambient + spot * direct)
            }
        };
    }
    color
}

fn pixel(image: &ImageF32, x: u32, y: u32) -> DVec3 {
    DVec3::from(image.pixel(x, y).map(f64::from))
}

/// Every pixel of the image against the formulas; returns the largest difference.
fn max_error(image: &ImageF32, m: &Mat, lights: &[Lit], skip: impl Fn(DVec3) -> bool) -> f64 {
    assert_eq!(image.non_finite_count(), 0);
    let mut worst: f64 = 0.0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let p = surfel(x, y);
            if skip(p) {
                continue;
            }
            let expected = phong(p, m, lights);
            let got = pixel(image, x, y);
            worst = worst.max((expected - got).abs().max_element());
        }
    }
    worst
}

/// The scene's first frame on each GPU backend the tests run on, each given to `check`.
fn render(source: &str, test: &str, mut check: impl FnMut(ImageF32)) {
    let project = common::TestProject::new();
    let scene = project.load("scene.rhai", source).expect("scene loads");
    common::on_each_gpu(test, |ctx| check(common::render_frame(ctx, &scene, 0)));
}

const GREY: &str = "ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(0.6, 0.5, 0.4), \
                    specular: rgb(0.3, 0.3, 0.3), shininess: 16";

fn grey() -> Mat {
    Mat {
        ka: DVec3::splat(0.2),
        kd: DVec3::new(0.6, 0.5, 0.4),
        ks: DVec3::splat(0.3),
        shininess: 16.0,
    }
}

#[test]
fn plane_under_one_directional_light_matches_the_formula() {
    let lights = "directional_light(#{ direction: vec3(1, -2, 0.5), ambient: rgb(0.1, 0.1, 0.1), \
                  diffuse: rgb(0.9, 0.8, 0.7), specular: rgb(1, 1, 1) });";
    render(&scene(GREY, lights, ""), "directional", |image| {
        let lit = [Lit {
            light: Light::Directional { direction: DVec3::new(1.0, -2.0, 0.5) },
            la: DVec3::splat(0.1),
            ld: DVec3::new(0.9, 0.8, 0.7),
            ls: DVec3::ONE,
        }];
        let err = max_error(&image, &grey(), &lit, |_| false);
        assert!(err < 1e-4, "max error {err}");
    });
}

#[test]
fn emission_adds_to_the_lit_colour_whatever_the_lights() {
    let lights = "directional_light(#{ direction: vec3(1, -2, 0.5), ambient: rgb(0.1, 0.1, 0.1), \
                  diffuse: rgb(0.9, 0.8, 0.7), specular: rgb(1, 1, 1) });";
    let emissive = DVec3::new(0.3, 0.1, 0.05);
    let material = format!("{GREY}, emissive: rgb(0.3, 0.1, 0.05)");
    render(&scene(&material, lights, ""), "emission, lit", |image| {
        let lit = [Lit {
            light: Light::Directional { direction: DVec3::new(1.0, -2.0, 0.5) },
            la: DVec3::splat(0.1),
            ld: DVec3::new(0.9, 0.8, 0.7),
            ls: DVec3::ONE,
        }];
        for (x, y) in [(0, 0), (32, 32), (63, 17)] {
            let expected = phong(surfel(x, y), &grey(), &lit) + emissive;
            let got = pixel(&image, x, y);
            assert!(
                (expected - got).abs().max_element() < 1e-4,
                "({x}, {y}): {got} for {expected}"
            );
        }
    });
    // With no light at all, the emission alone (the ambient term has no light to take).
    render(&scene(&material, "", ""), "emission, no light", |image| {
        let got = pixel(&image, 32, 32);
        assert!((got - emissive).abs().max_element() < 1e-6, "{got}");
    });
}

#[test]
fn a_bulb_of_emission_alone_shows_its_colour_lit_or_not() {
    // An exact sphere whose other colours are black, under two lights and under none.
    let bulb = "material(#{ ambient: rgb(0, 0, 0), diffuse: rgb(0, 0, 0), specular: rgb(0, 0, 0), \
                emissive: rgb(0.9, 0.6, 0.2) })";
    let lights = "directional_light(#{ direction: vec3(-1, -1, -1), ambient: rgb(0.2, 0.2, 0.2) });
                  point_light(#{ position: vec3(1, 1, 2), attenuation: vec3(1, 0.1, 0.05) });";
    for (what, lights) in [("lit", lights), ("without a light", "")] {
        let source = format!(
            "settings(#{{ width: 64, height: 48, ambient: rgb(0.3, 0.3, 0.3) }});
             camera(#{{ position: vec3(0, 0, 4), target: vec3(0, 0, 0), fov: 40 }});
             sphere(#{{ radius: 1, material: {bulb} }});
             {lights}"
        );
        render(&source, &format!("bulb, {what}"), |image| {
            for (x, y) in [(32, 24), (32, 10), (20, 30)] {
                let got = pixel(&image, x, y);
                let want = DVec3::new(0.9, 0.6, 0.2);
                assert!((got - want).abs().max_element() < 1e-6, "{what}: ({x}, {y}) is {got}");
            }
        });
    }
}

#[test]
fn point_light_attenuation_at_known_distances() {
    // Light 3 above the origin: d = 3 under it, d = 5 at 4 units away on the plane.
    let lights = "point_light(#{ position: vec3(0, 3, 0), attenuation: vec3(1, 0.2, 0.05), \
                  ambient: rgb(0.2, 0.2, 0.2), diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });";
    render(&scene(GREY, lights, ""), "point attenuation", |image| {
        let lit = [Lit {
            light: Light::Point {
                position: DVec3::new(0.0, 3.0, 0.0),
                att: DVec3::new(1.0, 0.2, 0.05),
            },
            la: DVec3::splat(0.2),
            ld: DVec3::ONE,
            ls: DVec3::ZERO,
        }];
        let err = max_error(&image, &grey(), &lit, |_| false);
        assert!(err < 1e-4, "max error {err}");
        // By hand, under the light: d = 3, a = 1 / (1 + 0.6 + 0.45) = 1 / 2.05, N.L = 1:
        // red = a * (0.2 * 0.2 + 0.6) = 0.64 / 2.05.
        let centre = surfel(SIZE / 2, SIZE / 2);
        let l = DVec3::new(0.0, 3.0, 0.0) - centre;
        let d = l.length();
        let by_hand = (0.04 + 0.6 * l.y / d) / (1.0 + 0.2 * d + 0.05 * d * d);
        assert!((pixel(&image, SIZE / 2, SIZE / 2).x - by_hand).abs() < 1e-4);
        assert!((by_hand - 0.64 / 2.05).abs() < 2e-3, "the centre pixel is almost under the light");
    });
}

fn spot_scene(inner: f64, outer: f64) -> (String, [Lit; 1]) {
    let lights = format!(
        "spot_light(#{{ position: vec3(0, 4, 0), direction: vec3(0, -1, 0), inner: {inner}, \
         outer: {outer}, attenuation: vec3(1, 0, 0), ambient: rgb(0.5, 0.5, 0.5), \
         diffuse: rgb(1, 1, 1), specular: rgb(0.5, 0.5, 0.5) }});"
    );
    let lit = [Lit {
        light: Light::Spot {
            position: DVec3::new(0.0, 4.0, 0.0),
            direction: DVec3::NEG_Y,
            inner,
            outer,
            att: DVec3::new(1.0, 0.0, 0.0),
        },
        la: DVec3::splat(0.5),
        ld: DVec3::ONE,
        ls: DVec3::splat(0.5),
    }];
    (scene(GREY, &lights, ""), lit)
}

/// The angle between the spot's axis and the direction from it to `p`, in degrees.
fn spot_angle(p: DVec3) -> f64 {
    (DVec3::new(0.0, 4.0, 0.0) - p).normalize().dot(DVec3::Y).acos().to_degrees()
}

#[test]
fn smooth_spot_cone_inside_penumbra_and_outside() {
    let (source, lit) = spot_scene(15.0, 30.0);
    render(&source, "smooth spot", |image| {
        let err = max_error(&image, &grey(), &lit, |_| false);
        assert!(err < 1e-4, "max error {err}");
        // The image must show all three regions (so the test covers them).
        let angles: Vec<f64> =
            (0..SIZE).flat_map(|y| (0..SIZE).map(move |x| spot_angle(surfel(x, y)))).collect();
        assert!(angles.iter().any(|&a| a < 15.0));
        assert!(angles.iter().any(|&a| a > 15.0 && a < 30.0));
        assert!(angles.iter().any(|&a| a > 30.0));
        // Outside the cone only the ambient term remains: a * La * Ka = 0.5 * 0.2.
        let corner = pixel(&image, 0, 0);
        assert!((corner.x - 0.1).abs() < 1e-6, "{corner}");
    });
}

#[test]
fn hard_spot_cone_is_a_step_at_the_outer_angle() {
    let (source, lit) = spot_scene(25.0, 25.0);
    render(&source, "hard spot", |image| {
        // Pixels whose angle is within 0.05 degrees of the edge may fall either side in f32.
        let err = max_error(&image, &grey(), &lit, |p| (spot_angle(p) - 25.0).abs() < 0.05);
        assert!(err < 1e-4, "max error {err}");
        let (mut inside, mut outside) = (0, 0);
        for y in 0..SIZE {
            for x in 0..SIZE {
                let angle = spot_angle(surfel(x, y));
                let red = pixel(&image, x, y).x;
                if angle < 24.9 {
                    inside += 1;
                    assert!(red > 0.5, "lit inside the cone at {x},{y}: {red}");
                } else if angle > 25.1 {
                    outside += 1;
                    assert!((red - 0.1).abs() < 1e-6, "only ambient outside at {x},{y}: {red}");
                }
            }
        }
        assert!(inside > 100 && outside > 100, "{inside} inside, {outside} outside");
    });
}

#[test]
fn two_lights_add_up() {
    let lights = "directional_light(#{ direction: vec3(0, -1, 0), diffuse: rgb(0.3, 0.3, 0.3), \
                  specular: rgb(0, 0, 0) });
                  point_light(#{ position: vec3(2, 2, 1), attenuation: vec3(1, 0, 0.1), \
                  diffuse: rgb(0.5, 0.2, 0.1), specular: rgb(0.4, 0.4, 0.4) });";
    render(&scene(GREY, lights, ""), "two lights", |image| {
        let lit = [
            Lit {
                light: Light::Directional { direction: DVec3::NEG_Y },
                la: DVec3::ZERO,
                ld: DVec3::splat(0.3),
                ls: DVec3::ZERO,
            },
            Lit {
                light: Light::Point {
                    position: DVec3::new(2.0, 2.0, 1.0),
                    att: DVec3::new(1.0, 0.0, 0.1),
                },
                la: DVec3::ZERO,
                ld: DVec3::new(0.5, 0.2, 0.1),
                ls: DVec3::splat(0.4),
            },
        ];
        let err = max_error(&image, &grey(), &lit, |_| false);
        assert!(err < 1e-4, "max error {err}");
    });
}

#[test]
fn scene_ambient_and_background() {
    let source = format!(
        "settings(#{{ width: {SIZE}, height: {SIZE}, background: rgb(0.1, 0.2, 0.3), ambient: rgb(0.5, 0.25, 1) }});
         camera(#{{ position: vec3(0, 10, 0), target: vec3(0, 0, 0), up: vec3(0, 0, -1), fov: {FOV} }});
         plane(#{{ size: 4, material: material(#{{ ambient: rgb(0.4, 0.4, 0.4) }}) }});"
    );
    render(&source, "scene ambient", |image| {
        // No lights: the plane is Ka * scene_ambient; outside it, the background.
        let centre = pixel(&image, SIZE / 2, SIZE / 2);
        assert!((centre - DVec3::new(0.2, 0.1, 0.4)).abs().max_element() < 1e-6, "{centre}");
        let corner = pixel(&image, 0, 0);
        assert!((corner - DVec3::new(0.1, 0.2, 0.3)).abs().max_element() < 1e-6, "{corner}");
    });
}

#[test]
fn srgb_and_linear_encodings_of_the_same_pixels() {
    let lights = "directional_light(#{ direction: vec3(1, -2, 0.5), ambient: rgb(0.1, 0.1, 0.1), \
                  diffuse: rgb(0.9, 0.8, 0.7), specular: rgb(1, 1, 1) });";
    common::on_each_gpu("encodings", |_| {
        let project = common::TestProject::new();
        let mut decoded = Vec::new();
        for encoding in ["srgb", "linear"] {
            let source = scene(GREY, lights, &format!(", encoding: \"{encoding}\""));
            let script = project.write(&format!("{encoding}.rhai"), &source);
            let mut job = footlight::job::RenderJob::new(&script, project.path(encoding));
            job.backend = common::test_backend();
            footlight::job::render(&job).expect("render");
            let png = image::open(project.path(encoding).join("frame_0000.png")).unwrap().to_rgb8();
            decoded.push(png);
        }
        let lit = [Lit {
            light: Light::Directional { direction: DVec3::new(1.0, -2.0, 0.5) },
            la: DVec3::splat(0.1),
            ld: DVec3::new(0.9, 0.8, 0.7),
            ls: DVec3::ONE,
        }];
        for y in (0..SIZE).step_by(7) {
            for x in (0..SIZE).step_by(5) {
                let expected = phong(surfel(x, y), &grey(), &lit);
                for (png, encoding) in decoded.iter().zip([Encoding::Srgb, Encoding::Linear]) {
                    let got = png.get_pixel(x, y).0;
                    for c in 0..3 {
                        let want = encode_channel(expected[c] as f32, encoding) as i32;
                        // One code value of slack: f32 shading may round the other way.
                        assert!(
                            (got[c] as i32 - want).abs() <= 1,
                            "{encoding:?} at {x},{y}: {got:?}"
                        );
                    }
                }
            }
        }
        // The two encodings differ where it matters: sRGB brightens mid-tones.
        let (s, l) = (decoded[0].get_pixel(32, 32).0, decoded[1].get_pixel(32, 32).0);
        assert!(s[0] > l[0] + 20, "srgb {s:?} vs linear {l:?}");
    });
}

/// Toon bands by hand (docs/shading-notes.md, "Toon shading"): with N.L = 0.6 everywhere on the plane,
/// n bands give floor(0.6 n) / (n - 1): 2 bands 1, 3 bands 0.5, 4 bands 2/3.
#[test]
fn toon_bands_quantize_the_diffuse_factor_as_the_spec_says() {
    let light = "directional_light(#{ direction: vec3(0.8, -0.6, 0), ambient: rgb(0, 0, 0), \
                 diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });";
    for (bands, factor) in [(2, 1.0), (3, 0.5), (4, 2.0 / 3.0)] {
        let material = format!(
            "shading: \"toon\", bands: {bands}, ambient: rgb(0, 0, 0), \
             diffuse: rgb(0.9, 0.6, 0.3), specular: rgb(0, 0, 0)"
        );
        render(&scene(&material, light, ""), "toon bands", |image| {
            let want = DVec3::new(0.9, 0.6, 0.3) * factor;
            for y in 0..SIZE {
                for x in 0..SIZE {
                    let got = pixel(&image, x, y);
                    assert!(
                        (got - want).abs().max_element() < 1e-5,
                        "{bands} bands at ({x}, {y}): {got}"
                    );
                }
            }
        });
    }
}

/// Edge darkening by hand: with edge 0.99 the centre pixel (N.V = 1) keeps its colour and
/// a corner pixel (N.V = 0.775 at a 60-degree view) is multiplied by the edge colour.
#[test]
fn toon_edges_multiply_the_color_where_n_dot_v_is_below_the_edge() {
    let light = "directional_light(#{ direction: vec3(0, -1, 0), ambient: rgb(0, 0, 0), \
                 diffuse: rgb(1, 1, 1), specular: rgb(0, 0, 0) });";
    let material = "shading: \"toon\", bands: 2, edge: 0.99, edge_color: rgb(0.5, 0.25, 1), \
                    ambient: rgb(0, 0, 0), diffuse: rgb(0.8, 0.8, 0.8), specular: rgb(0, 0, 0)";
    render(&scene(material, light, ""), "toon edges", |image| {
        let lit = DVec3::splat(0.8);
        let centre = pixel(&image, SIZE / 2, SIZE / 2);
        assert!((centre - lit).abs().max_element() < 1e-5, "centre {centre}");
        let corner = pixel(&image, 0, 0);
        let edged = lit * DVec3::new(0.5, 0.25, 1.0);
        assert!((corner - edged).abs().max_element() < 1e-5, "corner {corner}");
    });
}
