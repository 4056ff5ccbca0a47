//! Light gizmos (`show_lights`): drawn where the lights are, in their colour, dimmed where
//! the scene hides them, and changing no other pixel (they light and shadow nothing).

mod common;

use common::TestProject;
use footlight::image::ImageF32;
use footlight::scene::Scene;
use glam::{DVec2, DVec3};

const W: u32 = 160;
const H: u32 = 120;

/// The scene, its sphere exact (the default) or a 48x24 mesh: gizmos hidden by either are
/// dimmed the same way, since an exact surface writes its true depth.
fn scene(show: bool, exact: bool) -> String {
    let sphere = if exact { "" } else { ", segments: 48, rings: 24" };
    format!(
        "settings(#{{ width: {W}, height: {H}, background: rgb(0.05, 0.05, 0.05), show_lights: {show} }});
         camera(#{{ position: vec3(0, 0, 8), target: vec3(0, 0, 0), fov: 50 }});
         sphere(#{{ radius: 1{sphere} }});
         plane(#{{ size: 20, position: vec3(0, -2, 0) }});
         point_light(#{{ position: vec3(-2.5, 1.5, 0), diffuse: rgb(0.5, 0, 0), specular: rgb(0, 0, 0) }});
         spot_light(#{{ position: vec3(2.5, 1.5, 0), direction: vec3(0, -1, 0), inner: 15, outer: 25,
                        diffuse: rgb(0, 0.8, 0) }});
         point_light(#{{ position: vec3(0, 0, -2), diffuse: rgb(0, 0, 0.3) }});
         directional_light(#{{ position: vec3(-2.5, -1.2, 0), direction: vec3(1, 0, 0),
                               diffuse: rgb(0.2, 0.2, 0.2) }});"
    )
}

/// Where a world point lands on the image, in pixels (x right, y down).
fn project(scene: &Scene, p: DVec3) -> DVec2 {
    let frame = scene.frame(0).unwrap();
    let clip = frame.camera.projection(W as f64 / H as f64) * frame.camera.view() * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    DVec2::new((ndc.x + 1.0) / 2.0 * W as f64, (1.0 - ndc.y) / 2.0 * H as f64)
}

fn pixel(image: &ImageF32, x: usize, y: usize) -> [f32; 3] {
    let p = image.pixels[y * W as usize + x];
    [p[0], p[1], p[2]]
}

/// Whether some pixel within `radius` of `centre` is exactly `color`.
fn has_color_near(image: &ImageF32, centre: DVec2, radius: f64, color: [f32; 3]) -> bool {
    (0..H as usize).any(|y| {
        (0..W as usize).any(|x| {
            let d = (DVec2::new(x as f64 + 0.5, y as f64 + 0.5) - centre).length();
            d <= radius && pixel(image, x, y) == color
        })
    })
}

#[test]
fn gizmos_are_drawn_at_the_lights_and_change_nothing_else() {
    common::on_each_gpu("light gizmos", |ctx| {
        for exact in [true, false] {
            gizmos_over(ctx.clone(), exact);
        }
    });
}

fn gizmos_over(ctx: footlight::render::GpuContext, exact: bool) {
    let project_dir = TestProject::new();
    let with = project_dir.load("with.rhai", &scene(true, exact)).unwrap();
    let without = project_dir.load("without.rhai", &scene(false, exact)).unwrap();
    let shown = common::render_frame(ctx.clone(), &with, 0);
    let plain = common::render_frame(ctx, &without, 0);

    let red = project(&with, DVec3::new(-2.5, 1.5, 0.0));
    let green = project(&with, DVec3::new(2.5, 1.5, 0.0));
    let hidden_blue = project(&with, DVec3::new(0.0, 0.0, -2.0));
    let arrow = project(&with, DVec3::new(-2.5, -1.2, 0.0));
    // A marker's radius is 4% of the half-height of the view (2.4 px here); a spot's cones
    // reach 10 radii, an arrow 8: the gizmos must lie within these disks.
    let allowed =
        [(red, 6.0), (hidden_blue, 6.0), (green, 0.3 * H as f64), (arrow, 0.25 * H as f64)];
    let mut changed = 0;
    for y in 0..H as usize {
        for x in 0..W as usize {
            if pixel(&shown, x, y) == pixel(&plain, x, y) {
                continue;
            }
            changed += 1;
            let at = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            assert!(
                allowed.iter().any(|(c, r)| (at - *c).length() <= *r),
                "pixel ({x}, {y}) changed away from every light (exact sphere: {exact})"
            );
        }
    }
    assert!(changed > 40, "only {changed} pixels show gizmos");
    // Unlit, in the light's diffuse hue at full brightness.
    assert!(has_color_near(&shown, red, 3.0, [1.0, 0.0, 0.0]), "red point marker");
    assert!(has_color_near(&shown, green, 3.0, [0.0, 1.0, 0.0]), "green spot apex");
    // Behind the sphere: drawn dimmed (0.35) over it.
    assert!(
        has_color_near(&shown, hidden_blue, 3.0, [0.0, 0.0, 0.35]),
        "hidden blue marker (exact sphere: {exact})"
    );
    assert_eq!(shown.non_finite_count(), 0);
}

#[test]
fn gizmos_follow_a_moving_light() {
    common::on_each_gpu("light gizmos, moving", |ctx| {
        let project_dir = TestProject::new();
        let source = format!(
            "settings(#{{ width: {W}, height: {H}, fps: 10, frames: 11, show_lights: true }});
             camera(#{{ position: vec3(0, 0, 8), target: vec3(0, 0, 0), fov: 50 }});
             let l = point_light(#{{ diffuse: rgb(1, 1, 0) }});
             l.key(\"position\", 0, vec3(-2, 0, 0)); l.key(\"position\", 1, vec3(2, 0, 0));"
        );
        let scene = project_dir.load("moving.rhai", &source).unwrap();
        for (index, x) in [(0, -2.0), (10, 2.0)] {
            let image = common::render_frame(ctx.clone(), &scene, index);
            let at = project(&scene, DVec3::new(x, 0.0, 0.0));
            assert!(has_color_near(&image, at, 3.0, [1.0, 1.0, 0.0]), "frame {index} at {at}");
            let other = project(&scene, DVec3::new(-x, 0.0, 0.0));
            assert!(!has_color_near(&image, other, 6.0, [1.0, 1.0, 0.0]), "frame {index}");
        }
    });
}
