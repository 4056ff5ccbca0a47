//! The scripting API (scripting.md) through real scripts: what they build, how keys and
//! hierarchies evaluate, and the errors bad input gets (message and position).

mod common;

use common::TestProject;
use footlight::scene::LightType;
use footlight::scene::{NodeKind, Scene};
use footlight::script::ScriptLimits;
use glam::{DQuat, DVec3};

fn load(source: &str) -> Scene {
    TestProject::new().load("scene.rhai", source).unwrap_or_else(|e| panic!("{e}"))
}

/// The error a script gets: (line, column, whole message).
fn error_of(source: &str) -> (usize, usize, String) {
    let project = TestProject::new();
    error_in(&project, source, &ScriptLimits::default())
}

fn error_in(project: &TestProject, source: &str, limits: &ScriptLimits) -> (usize, usize, String) {
    project.script_error(source, limits)
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-9
}

/// World position of the first object at frame `index`.
fn object_position(scene: &Scene, index: u32) -> DVec3 {
    scene.frame(index).unwrap().objects[0].model.w_axis.truncate()
}

const TEN_FPS: &str = "settings(#{ fps: 10, frames: 30 });\n";

#[test]
fn linear_step_and_smooth_keys_through_a_script() {
    for (interpolation, at_half, at_fifth) in
        [("linear", 5.0, 2.0), ("step", 0.0, 0.0), ("smooth", 5.0, 1.04)]
    {
        let scene = load(&format!(
            "{TEN_FPS} let c = cube(#{{}});
             c.key(\"position\", 0, vec3(0, 0, 0), \"{interpolation}\");
             c.key(\"position\", 1, vec3(10, 0, 0), \"{interpolation}\");"
        ));
        assert!((object_position(&scene, 5).x - at_half).abs() < 1e-9, "{interpolation}");
        assert!((object_position(&scene, 2).x - at_fifth).abs() < 1e-9, "{interpolation}");
        // Outside the keyed range the last value holds.
        assert!((object_position(&scene, 25).x - 10.0).abs() < 1e-12);
    }
}

#[test]
fn keys_at_the_same_time_keep_the_later_one_and_the_first_key_holds_before() {
    let scene = load(&format!(
        "{TEN_FPS} let c = cube(#{{}});
         c.key(\"position\", 0.5, vec3(1, 0, 0));
         c.key(\"position\", 1.5, vec3(2, 0, 0));
         c.key(\"position\", 1.5, vec3(3, 0, 0));"
    ));
    assert!(close(object_position(&scene, 0), DVec3::X));
    assert!(close(object_position(&scene, 15), DVec3::new(3.0, 0.0, 0.0)));
}

#[test]
fn rotation_keys_slerp_along_the_shortest_arc() {
    // 350 degrees about Y is -10 degrees: halfway is -5, not 175.
    let scene = load(&format!(
        "{TEN_FPS} let c = cube(#{{}});
         c.key(\"rotation\", 0, vec3(0, 0, 0));
         c.key(\"rotation\", 1, vec3(0, 350, 0));"
    ));
    let (_, rotation, _) = scene.frame(5).unwrap().objects[0].model.to_scale_rotation_translation();
    let expected = DQuat::from_rotation_y((-5.0f64).to_radians());
    assert!(rotation.dot(expected).abs() > 1.0 - 1e-12, "{rotation:?}");
}

/// The warnings a script's loading gives.
fn warnings_of(source: &str) -> Vec<String> {
    let project = TestProject::new();
    let path = project.write("scene.rhai", source);
    footlight::script::load_scene_from_source(&path, source, &ScriptLimits::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .warnings
}

#[test]
fn turns_keys_follow_the_written_angles_through_whole_turns() {
    // 0 to 720 degrees in 2 s: two turns, 36 degrees per tenth of a second.
    let scene = load(&format!(
        "{TEN_FPS} let c = cube(#{{}});
         c.key(\"rotation\", 0, vec3(0, 0, 0), \"turns\");
         c.key(\"rotation\", 2, vec3(0, 720, 0));"
    ));
    for (frame, degrees) in [(1, 36.0), (5, 180.0), (7, 252.0), (12, 72.0), (15, 180.0)] {
        let (_, rotation, _) =
            scene.frame(frame).unwrap().objects[0].model.to_scale_rotation_translation();
        let expected = DQuat::from_rotation_y(f64::to_radians(degrees));
        assert!(rotation.dot(expected).abs() > 1.0 - 1e-12, "frame {frame}: {rotation:?}");
    }
}

#[test]
fn a_rotation_segment_that_loses_its_written_turns_is_warned_about_at_its_key() {
    let warnings = warnings_of(
        "let arm = group(#{});\narm.key(\"rotation\", 0, vec3(0, 0, 0));\n\
         arm.key(\"rotation\", 4, vec3(0, 360, 0));\n",
    );
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("scene.rhai:3:5: `group`: rotation keys at 0 s and 4 s"),
        "{warnings:?}"
    );
    assert!(warnings[0].contains("same orientation, so it does not move"), "{warnings:?}");
    assert!(warnings[0].contains("\"turns\""), "{warnings:?}");

    let warnings = warnings_of(
        "let c = cube(#{});\nc.key(\"rotation\", 0, vec3(0, 0, 0), \"smooth\");\n\
         c.key(\"rotation\", 1, vec3(0, -270, 0), \"smooth\");\n",
    );
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("turns 90 degrees, the shortest way"), "{warnings:?}");

    for fine in [
        "let c = cube(#{}); c.key(\"rotation\", 0, vec3(0, 0, 0), \"turns\"); c.key(\"rotation\", 4, vec3(0, 360, 0));",
        "let c = cube(#{}); c.key(\"rotation\", 0, vec3(0, 0, 0)); c.key(\"rotation\", 4, vec3(0, 170, 0));",
        "let c = cube(#{}); c.key(\"rotation\", 0, vec3(0, 0, 0), \"step\"); c.key(\"rotation\", 4, vec3(0, 360, 0));",
    ] {
        assert_eq!(warnings_of(fine), Vec::<String>::new(), "{fine}");
    }
}

#[test]
fn turns_is_for_rotation_keys_only() {
    let (line, column, message) =
        error_of("let c = cube(#{});\nc.key(\"position\", 0, vec3(0, 0, 0), \"turns\");");
    assert_eq!((line, column), (2, 3));
    assert!(message.contains("\"turns\" follows the Euler angles of `rotation` keys"), "{message}");
}

#[test]
fn keys_that_change_nothing_are_warned_about() {
    // One key replaces the value the node was made with at every time.
    let warnings = warnings_of(
        "let cam = camera(#{ position: vec3(0, 3, 8) });\ncam.key(\"position\", 4, vec3(6, 3, 6));\n",
    );
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("scene.rhai:2:5: `camera`: position has one key (at 4 s)"),
        "{warnings:?}"
    );
    // An interpolation given to the last key alone governs no segment.
    let warnings = warnings_of(
        "let b = sphere(#{});\nb.key(\"position\", 0, vec3(0, 0, 0));\n\
         b.key(\"position\", 2, vec3(1, 0, 0), \"smooth\");\n",
    );
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains(
            "scene.rhai:3:3: `sphere`: position is keyed \"smooth\" at 2 s, its last key"
        ),
        "{warnings:?}"
    );
    assert!(warnings[0].contains("give \"smooth\" to the key at 0 s"), "{warnings:?}");
    // A colour key writes two tracks and is reported once, by the name the script used.
    let warnings = warnings_of(
        "let l = point_light(#{});\nl.key(\"color\", 0, rgb(1, 0, 0));\nl.key(\"color\", 1, rgb(0, 0, 1), \"step\");\n",
    );
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("color is keyed \"step\""), "{warnings:?}");
    // Keys in any order make the same track, and every key of a loop "smooth" is fine.
    for fine in [
        "let b = sphere(#{}); b.key(\"position\", 2, vec3(1, 0, 0)); b.key(\"position\", 0, vec3(0, 0, 0), \"smooth\");",
        "let b = sphere(#{}); for i in 0..4 { b.key(\"position\", i, vec3(i, 0, 0), \"smooth\"); }",
        "let b = sphere(#{ position: vec3(1, 0, 0) }); b.key(\"position\", 3, vec3(1, 0, 0));",
    ] {
        assert_eq!(warnings_of(fine), Vec::<String>::new(), "{fine}");
    }
}

/// Where the corners of the box (lo, hi) land in normalized device coordinates, seen by
/// the scene's camera at frame 0 (x, y in -1..1 inside the view; depth in front).
fn corners_on_screen(scene: &Scene, lo: DVec3, hi: DVec3) -> Vec<(f64, f64, f64)> {
    let frame = scene.frame(0).unwrap();
    let c = &frame.camera;
    let aspect = scene.settings.width as f64 / scene.settings.height as f64;
    let tan = (c.fov_y / 2.0).tan();
    (0..8)
        .map(|k| {
            let p = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let v = c.rotation.inverse() * (p - c.position);
            let depth = -v.z;
            (v.x / (depth * tan * aspect), v.y / (depth * tan), depth)
        })
        .collect()
}

#[test]
fn a_camera_framing_a_handle_shows_all_of_it_and_fills_the_view() {
    for (size, position, fov, width) in [
        (2.0, "vec3(10, 0, 0)", 90, 100),
        (0.01, "vec3(0, 5, -3)", 30, 320),
        (500.0, "vec3(0, 0, 0)", 60, 90),
    ] {
        let scene = load(&format!(
            "settings(#{{ width: {width}, height: 100 }});
             let c = cube(#{{ size: {size}, position: {position} }});
             camera(#{{ frame: c, fov: {fov} }});"
        ));
        let centre = scene.nodes.iter().find(|n| n.name == "cube").unwrap().transform.position.base;
        let half = DVec3::splat(size / 2.0);
        let corners = corners_on_screen(&scene, centre - half, centre + half);
        let camera = match &scene.nodes[scene.camera].kind {
            NodeKind::Camera(camera) => camera.clone(),
            _ => unreachable!(),
        };
        let widest = corners.iter().map(|&(x, y, _)| x.abs().max(y.abs())).fold(0.0, f64::max);
        assert!(widest <= 1.0 && widest > 0.85, "size {size}: widest {widest}, {corners:?}");
        for &(_, _, depth) in &corners {
            assert!(depth > camera.near && depth < camera.far, "size {size}: {depth} {camera:?}");
        }
    }
}

#[test]
fn a_camera_frames_a_group_along_its_own_view_direction() {
    let scene = load(
        "let g = group(#{ position: vec3(0, 0, -20) });
         g.add(cube(#{ position: vec3(-3, 0, 0) }));
         g.add(sphere(#{ radius: 1, position: vec3(3, 1, 0) }));
         camera(#{ position: vec3(0, 10, 0), target: vec3(0, 0, -0.001), frame: g });",
    );
    let corners =
        corners_on_screen(&scene, DVec3::new(-3.5, -0.5, -20.5), DVec3::new(4.0, 2.0, -19.5));
    assert!(
        corners.iter().all(|&(x, y, d)| x.abs() <= 1.0 && y.abs() <= 1.0 && d > 0.0),
        "{corners:?}"
    );
    // Looking down, as position and target said: the camera is straight above the group.
    let frame = scene.frame(0).unwrap();
    let forward = frame.camera.rotation * DVec3::NEG_Z;
    assert!(forward.dot(DVec3::NEG_Y) > 0.999, "{forward:?}");
    assert!((frame.camera.position.x - 0.25).abs() < 1e-9 && frame.camera.position.y > 2.0);
}

#[test]
fn framing_nothing_or_not_a_handle_is_an_error() {
    let (line, _, message) = error_of("let g = group();\ncamera(#{ frame: g });");
    assert_eq!(line, 2);
    assert!(
        message.contains("`frame`: the group made on line 1 holds no object to frame"),
        "{message}"
    );
    let (_, _, message) = error_of("camera(#{ frame: 3 });");
    assert!(
        message.contains("`frame`") && message.contains("a handle of an object, group or mesh"),
        "{message}"
    );
}

#[test]
fn numbers_may_be_integers_or_floats_everywhere() {
    let scene = load(
        "settings(#{ width: 32, height: 16.0, fps: 12 });
         sphere(#{ radius: 1, segments: 8, rings: 4, position: vec3(1, 2.5, 3) });
         point_light(#{ position: vec3(0, 1, 0), attenuation: vec3(1, 0, 0) });",
    );
    assert_eq!((scene.settings.width, scene.settings.height), (32, 16));
    assert!(close(object_position(&scene, 0), DVec3::new(1.0, 2.5, 3.0)));
}

#[test]
fn a_child_world_transform_is_parent_world_times_child_local() {
    let scene = load(
        "let g = group(#{ position: vec3(1, 0, 0), rotation: vec3(0, 90, 0), scale: 2 });
         let c = cube(#{ position: vec3(0, 0, -1) });
         g.add(c);",
    );
    // R_y(90) turns local -Z into world -X; scale 2 doubles the offset: 1 + 2 * (-1) = -1.
    assert!(close(object_position(&scene, 0), DVec3::new(-1.0, 0.0, 0.0)));
    let scale = scene.frame(0).unwrap().objects[0].model.to_scale_rotation_translation().0;
    assert!(close(scale, DVec3::splat(2.0)));
}

#[test]
fn a_light_parented_to_a_moving_group_follows_it() {
    let scene = load(&format!(
        "{TEN_FPS} let lamp = group(#{{}});
         lamp.key(\"position\", 0, vec3(0, 0, 0));
         lamp.key(\"position\", 1, vec3(4, 0, 0));
         lamp.key(\"rotation\", 0, vec3(0, 0, 0));
         lamp.key(\"rotation\", 1, vec3(0, 0, 90));
         let s = spot_light(#{{ position: vec3(0, 2, 0), direction: vec3(0, -1, 0), parent: lamp }});"
    ));
    let start = &scene.frame(0).unwrap().lights[0];
    let end = &scene.frame(10).unwrap().lights[0];
    assert_eq!(start.kind, LightType::Spot);
    assert!(close(start.position, DVec3::new(0.0, 2.0, 0.0)));
    assert!(close(start.direction, DVec3::NEG_Y));
    // At t = 1 the group is at (4, 0, 0) turned 90 degrees about Z: local +Y -> world -X.
    assert!(close(end.position, DVec3::new(2.0, 0.0, 0.0)), "{}", end.position);
    assert!(close(end.direction, DVec3::X), "{}", end.direction);
}

#[test]
fn parenting_keeps_the_childs_local_values() {
    let scene = load(
        "let g = group(#{ position: vec3(0, 5, 0) });
         let c = cube(#{ position: vec3(1, 0, 0) });
         c.parent = g;
         print(c.position);",
    );
    assert!(close(object_position(&scene, 0), DVec3::new(1.0, 5.0, 0.0)));
}

#[test]
fn look_at_with_up_parallel_to_the_direction_is_finite() {
    let scene = load(
        "let s = spot_light(#{ position: vec3(0, 5, 0) });
         s.look_at(vec3(0, 0, 0));
         let d = directional_light(#{});
         d.look_at(vec3(0, 1, 0), vec3(0, 1, 0));
         camera(#{ position: vec3(0, 10, 0), target: vec3(0, 0, 0) });",
    );
    let frame = scene.frame(0).unwrap();
    assert!(close(frame.lights[0].direction, DVec3::NEG_Y));
    assert!(close(frame.lights[1].direction, DVec3::Y));
    assert!(frame.camera.rotation.is_finite());
    assert!(close(frame.camera.rotation * DVec3::NEG_Z, DVec3::NEG_Y));
}

#[test]
fn light_color_sets_diffuse_and_specular_but_not_ambient() {
    let scene = load("point_light(#{ ambient: rgb(0.1, 0.1, 0.1), color: rgb(1, 0.5, 0) });");
    let light = &scene.frame(0).unwrap().lights[0];
    assert!(close(light.diffuse, DVec3::new(1.0, 0.5, 0.0)));
    assert!(close(light.specular, DVec3::new(1.0, 0.5, 0.0)));
    assert!(close(light.ambient, DVec3::splat(0.1)));
}

#[test]
fn a_static_scene_is_one_frame_however_many_frames_it_asks_for() {
    assert_eq!(load("settings(#{ frames: 48 }); cube(#{});").frame_count(), 1);
    let animated = load(&format!("{TEN_FPS} let c = cube(#{{}}); c.key(\"scale\", 1, 2);"));
    assert_eq!(animated.frame_count(), 30);
    let by_keys = load("settings(#{ fps: 10 }); let c = cube(#{}); c.key(\"scale\", 2, 3);");
    assert_eq!(by_keys.frame_count(), 21, "frames 0..=20 reach the last key at t = 2");
}

#[test]
fn vector_and_color_operators_work() {
    let scene = load(
        "let v = (vec3(1, 2, 3) + vec3(1, 0, 0)) * 2 - vec3(0, 0, 6);
         let n = cross(vec3(1, 0, 0), vec3(0, 1, 0)).normalize();
         let c = rgb(0.5, 0.5, 0.5) * rgb(1, 0.5, 0) * 2;
         if dot(n, vec3(0, 0, 1)) != 1.0 || v.length() != 4.0 * 2.0.sqrt() { throw \"math\"; }
         point_light(#{ position: v, color: c });",
    );
    let light = &scene.frame(0).unwrap().lights[0];
    assert!(close(light.position, DVec3::new(4.0, 4.0, 0.0)));
    assert!(close(light.diffuse, DVec3::new(1.0, 0.5, 0.0)));
}

#[test]
fn handles_change_their_object_after_it_is_made() {
    let scene = load(
        "let m = material(#{ diffuse: rgb(1, 0, 0) });
         let s = sphere(#{ material: m });
         m.diffuse = rgb(0, 1, 0);
         s.position = vec3(0, 3, 0);
         let l = spot_light(#{});
         l.outer = 40; l.inner = 35;",
    );
    let NodeKind::Object { material, .. } = scene.nodes[1].kind else { panic!("a sphere") };
    assert!(close(scene.materials[material].diffuse, DVec3::Y));
    assert!(close(object_position(&scene, 0), DVec3::new(0.0, 3.0, 0.0)));
    let light = &scene.frame(0).unwrap().lights[0];
    assert_eq!((light.inner, light.outer), (35f64.to_radians(), 40f64.to_radians()));
}

// ---- Errors: every rejection of scripting.md, with its message and position. ----

#[test]
fn spot_with_inner_larger_than_outer_is_refused_with_file_line_and_column() {
    let (line, col, message) =
        error_of("settings(#{ width: 10 });\nlet spot = spot_light(#{ inner: 30, outer: 25 });\n");
    assert_eq!((line, col), (2, 12));
    assert!(
        message.contains("scene.rhai:2:12: spot_light: inner (30) is larger than outer (25)"),
        "{message}"
    );
    // The source line and a caret under the column follow.
    assert!(message.contains("2 | let spot = spot_light"), "{message}");
    assert!(message.ends_with("|            ^"), "{message}");
}

#[test]
fn bad_values_are_refused_with_a_message_that_says_what_to_change() {
    let cases: &[(&str, &str)] = &[
        ("sphere(#{ radius: 0.0 / 0.0 });", "every number must be finite"),
        ("let v = vec3(1.0 / 0.0, 0, 0);", "NaN or infinite"),
        ("material(#{ diffuse: rgb(-0.1, 0, 0) });", "negative component"),
        (
            "material(#{ shininess: -1 });",
            "`shininess` (-1) is below 0; expected a number from 0 to 1000000",
        ),
        ("spot_light(#{ outer: 95 });", "`outer` (95) is above 90; expected a number from 0 to 90"),
        ("spot_light(#{ inner: -5 });", "`inner` (-5) is below 0; expected a number from 0 to 90"),
        ("point_light(#{ attenuation: vec3(1, -0.1, 0) });", "negative term"),
        ("point_light(#{ attenuation: vec3(0, 1, 0) });", "kc = 0"),
        ("directional_light(#{ direction: vec3(0, 0, 0) });", "zero vector"),
        ("spot_light(#{ direction: vec3(0, 0, 0) });", "zero vector"),
        (
            "settings(#{ width: 0 });",
            "`width` (0) is below 1; expected a whole number from 1 to 16384",
        ),
        (
            "settings(#{ height: 100000 });",
            "`height` (100000) is above 16384; expected a whole number from 1 to 16384",
        ),
        (
            "settings(#{ fps: 0 });",
            "`fps` (0) is below 0.001; expected a number from 0.001 to 1000",
        ),
        ("settings(#{ samples: 2 });", "must be 1 or 4"),
        ("settings(#{ encoding: \"gamma\" });", "\"srgb\" or \"linear\""),
        ("sphere(#{ radus: 1 });", "unknown option `radus` (did you mean `radius`?)"),
        ("camera(#{ near: 10, far: 1 });", "near (10) must be less than far (1)"),
        ("let c = cube(#{}); c.key(\"inner\", 0, 10);", "cannot be keyed"),
        (
            "let c = cube(#{}); c.key(\"position\", 0, vec3(0,0,0), \"cubic\");",
            "\"cubic\" is not one of",
        ),
        ("let l = point_light(#{}); l.inner = 3;", "has no property `inner`"),
        ("let g = group(#{}); let h = group(#{}); g.add(h); h.add(g);", "loop in the hierarchy"),
        ("cube(#{ material: 3 });", "`material` must be a handle"),
        ("material(#{ shading: \"cel\" });", "`shading` must be \"phong\" or \"toon\""),
        (
            "material(#{ shading: \"toon\", bands: 1 });",
            "`bands` (1) must be a whole number from 2",
        ),
        ("material(#{ bands: 2.5 });", "whole number"),
        ("material(#{ edge: 1.5 });", "`edge` (1.5) is above 1; expected a number from 0 to 1"),
        ("material(#{ vertex_colors: 1 });", "`vertex_colors` must be true or false"),
        ("material(#{ shader: 3 });", "`shader` must be the path of a WGSL file"),
        ("material(#{ shader: \"missing.wgsl\" });", "cannot open `missing.wgsl`"),
        ("material(#{ shader: \"../../x.wgsl\" });", "cannot open"),
        ("let c = cube(#{}); c.paint(|p, n| 3);", "must return a colour"),
        ("let l = point_light(#{}); l.paint(|p, n| rgb(1, 1, 1));", "has no vertices to paint"),
    ];
    for (source, expected) in cases {
        let source = format!("let pad = 1;\n  {source}\n");
        let (line, col, message) = error_of(&source);
        assert!(message.contains(expected), "`{source}` gave: {message}");
        assert_eq!(line, 2, "`{source}` gave: {message}");
        assert!(col >= 3, "`{source}` gave column {col}: {message}");
    }
}

#[test]
fn unknown_keys_name_the_keys_allowed() {
    let (_, _, message) = error_of("point_light(#{ colour: rgb(1, 1, 1) });");
    assert!(message.contains("unknown option `colour` (did you mean `color`?)"), "{message}");
    assert!(
        message.contains(
            "the options are: attenuation, range, ambient, diffuse, specular, color, \
                       cast_shadows, shadow_resolution, shadow_bias, shadow_filter, position"
        ),
        "{message}"
    );
}

#[test]
fn keyed_values_that_break_a_rule_at_some_time_are_reported() {
    let scene = load(
        "settings(#{ fps: 1, frames: 3 });
         let s = spot_light(#{ inner: 10, outer: 20 });
         s.key(\"inner\", 0, 10);
         s.key(\"inner\", 2, 40);
         s.key(\"outer\", 0, 20);
         s.key(\"outer\", 2, 45);
         s.key(\"outer\", 1, 25);",
    );
    // At t = 1: inner is 25 (halfway from 10 to 40), outer 25: fine. Nothing breaks.
    assert!(scene.frame(1).is_ok());
    let bad = load(
        "settings(#{ fps: 1, frames: 3 });
         let s = spot_light(#{ inner: 10, outer: 20 });
         s.key(\"inner\", 0, 10);
         s.key(\"inner\", 2, 30);",
    );
    assert!(bad.frame(1).is_ok());
    let e = bad.frame(2).unwrap_err().to_string();
    assert!(e.contains("scene.rhai:2:18: spot_light: at t = 2 s its keys give inner (30) larger than outer (20)"), "{e}");
}

#[test]
fn syntax_errors_have_positions() {
    let (line, col, message) = error_of("let a = 1;\nlet b = (2 + ;\n");
    assert_eq!(line, 2, "{message}");
    assert!(col > 0, "{message}");
    assert!(message.contains("syntax error"), "{message}");
}

#[test]
fn import_and_eval_are_refused() {
    let (_, _, message) = error_of("import \"other\" as o;");
    assert!(message.contains("cannot load other script files"), "{message}");
    let (_, _, message) = error_of("let x = eval(\"1 + 1\");");
    assert!(message.contains("eval"), "{message}");
}

// ---- Meshes ----

#[test]
fn mesh_paths_may_not_leave_the_project_folder() {
    let project = TestProject::new();
    let (line, _, message) = error_in(
        &project,
        "let m = mesh(\"../../../../../../etc/passwd\");",
        &ScriptLimits::default(),
    );
    assert_eq!(line, 1);
    assert!(message.contains("outside the project folder"), "{message}");
}

#[test]
fn a_missing_mesh_file_is_an_error_naming_it() {
    let (_, _, message) = error_of("mesh(\"models/nope.obj\");");
    assert!(message.contains("cannot open `models/nope.obj`"), "{message}");
}

#[test]
fn a_mesh_with_nan_coordinates_is_an_error_naming_the_line() {
    let project = TestProject::new();
    project.write("bad.obj", "# bad\nv 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
    let (_, _, message) = error_in(&project, "mesh(\"bad.obj\");", &ScriptLimits::default());
    assert!(
        message.contains("line 4: vertex 3 has a coordinate that is not a finite number"),
        "{message}"
    );
}

#[test]
fn an_empty_obj_is_an_error() {
    let project = TestProject::new();
    project.write("empty.obj", "");
    let (_, _, message) = error_in(&project, "mesh(\"empty.obj\");", &ScriptLimits::default());
    assert!(message.contains("no triangles"), "{message}");
}

/// Copies a third-party model from ../shared/assets/ext into the project.
fn with_external(project: &TestProject, files: &[&str], test: &str) -> bool {
    let Some(dir) = common::external_assets(test) else {
        return false;
    };
    for f in files {
        std::fs::copy(dir.join(f), project.path(f)).unwrap();
    }
    true
}

#[test]
fn obj_with_mtl_materials_loads_every_part_with_its_material() {
    let project = TestProject::new();
    let files = ["cornell_box.obj", "cornell_box.mtl", "cornell_box2.mtl"];
    if !with_external(&project, &files, "cornell box") {
        return;
    }
    let scene = project
        .load("scene.rhai", "let box = mesh(\"cornell_box.obj\", #{ scale: 0.01 });")
        .unwrap();
    let parts: Vec<_> = scene
        .nodes
        .iter()
        .filter_map(|n| match n.kind {
            NodeKind::Object { mesh, material, .. } => Some((mesh, material)),
            _ => None,
        })
        .collect();
    // 8 objects with faces (front_wall has none), 36 triangles in all.
    assert_eq!(parts.len(), 8);
    let triangles: usize = parts.iter().map(|(m, _)| scene.meshes[*m].triangle_count()).sum();
    assert_eq!(triangles, 36);
    // The "light" material has Ka 20 20 20; "red" has Kd 1 0 0 (cornell_box.mtl).
    let materials: Vec<_> = parts.iter().map(|(_, m)| &scene.materials[*m]).collect();
    assert!(materials.iter().any(|m| m.ambient == DVec3::splat(20.0)));
    assert!(materials.iter().any(|m| m.diffuse.x > 0.5 && m.diffuse.y < 0.1));
    // Flat normals (the file has no vn): unit length.
    let mesh = &scene.meshes[parts[0].0];
    for n in &mesh.normals {
        let len = DVec3::from(n.map(f64::from)).length();
        assert!((len - 1.0).abs() < 1e-6 || len == 0.0);
    }
    assert!(scene.assets.iter().any(|a| a.ends_with("cornell_box.mtl")));
}

#[test]
fn obj_without_mtl_gets_the_default_material_and_keeps_its_normals() {
    let project = TestProject::new();
    if !with_external(&project, &["teapot.obj"], "teapot") {
        return;
    }
    let scene = project.load("scene.rhai", "mesh(\"teapot.obj\");").unwrap();
    let NodeKind::Object { mesh, material, .. } = scene.nodes[1].kind else { panic!("one object") };
    assert_eq!(scene.meshes[mesh].triangle_count(), 15704);
    assert_eq!(scene.meshes[mesh].positions.len(), 8671);
    assert_eq!(scene.materials[material], footlight::scene::Material::default());
}

#[test]
fn malformed_third_party_objs_are_errors_not_panics() {
    let project = TestProject::new();
    let files = [
        "invalid_index.obj",
        "triangle_scaled_by_zero.obj",
        "triangle_with_two_additional_floats.obj",
        "lines.obj",
    ];
    if !with_external(&project, &files, "malformed objs") {
        return;
    }
    let expected = ["does not exist", "w = 0", "number of values", "no triangles"];
    for (file, expected) in files.iter().zip(expected) {
        let source = format!("mesh(\"{file}\");");
        let (line, _, message) = error_in(&project, &source, &ScriptLimits::default());
        assert_eq!(line, 1);
        assert!(message.contains(file) && message.contains(expected), "{file}: {message}");
    }
}

/// The error frame `index` of a scene gets: (line, column, whole message).
fn frame_error(scene: &Scene, index: u32) -> (usize, usize, String) {
    let e = scene.frame(index).err().unwrap_or_else(|| panic!("frame {index} should fail"));
    let loc = e.location().cloned().unwrap_or_else(|| panic!("no location: {e}"));
    assert!(loc.file.ends_with("scene.rhai"), "{loc}");
    (loc.line, loc.column, e.to_string())
}

#[test]
fn update_moves_an_object_between_frames_with_the_frames_time_and_index() {
    let scene = load(&format!(
        "{TEN_FPS} let ball = sphere(#{{}});
         fn update(t, frame) {{ ball.position = vec3(frame, t * 100, 0); }}"
    ));
    assert_eq!(scene.frame_count(), 30);
    for index in [0, 7, 29] {
        let p = object_position(&scene, index);
        assert!(close(p, DVec3::new(index as f64, index as f64 * 10.0, 0.0)), "{index}: {p}");
    }
}

#[test]
fn update_starts_every_frame_from_the_scene_the_script_built() {
    // `n += 1` and `ball.position +=` would accumulate if a frame saw the one before; asked
    // in any order, every frame gives the same answer.
    let scene = load(&format!(
        "{TEN_FPS} let ball = sphere(#{{ position: vec3(1, 0, 0) }}); let n = 0;
         fn update(t, frame) {{ n += 1; ball.position = ball.position + vec3(n, frame, 0); }}"
    ));
    for index in [3, 1, 3, 0] {
        let p = object_position(&scene, index);
        assert!(close(p, DVec3::new(2.0, index as f64, 0.0)), "{index}: {p}");
    }
}

#[test]
fn a_property_set_in_update_wins_over_its_keys_and_reads_give_the_keyed_value() {
    // x is keyed 0 -> 10 over one second; update reads it (keyed value at t) and writes
    // y from it; the scale keys nobody sets in update still apply.
    let scene = load(&format!(
        "{TEN_FPS} let c = cube(#{{}});
         c.key(\"position\", 0, vec3(0, 0, 0)); c.key(\"position\", 1, vec3(10, 0, 0));
         c.key(\"scale\", 0, 1); c.key(\"scale\", 1, 3);
         fn update(t, frame) {{ let p = c.position; c.position = vec3(p.x, p.x * 2, 0); }}"
    ));
    let model = scene.frame(5).unwrap().objects[0].model;
    assert!(close(model.w_axis.truncate(), DVec3::new(5.0, 10.0, 0.0)), "{model}");
    assert!((model.x_axis.length() - 2.0).abs() < 1e-9, "the scale keys still apply: {model}");
}

#[test]
fn update_can_move_lights_and_switch_materials() {
    let scene = load(&format!(
        "{TEN_FPS} let red = material(#{{ diffuse: rgb(1, 0, 0) }});
         let blue = material(#{{ diffuse: rgb(0, 0, 1) }});
         let c = cube(#{{ material: red }});
         let l = point_light(#{{ position: vec3(0, 1, 0) }});
         fn update(t, frame) {{
             l.position = vec3(0, 1 + frame, 0);
             if frame % 2 == 1 {{ c.material = blue; }}
         }}"
    ));
    let (f0, f3) = (scene.frame(0).unwrap(), scene.frame(3).unwrap());
    assert!(close(f3.lights[0].position, DVec3::new(0.0, 4.0, 0.0)));
    assert_ne!(f0.objects[0].material, f3.objects[0].material);
    assert!(!f0.same_picture(&f3));
}

#[test]
fn update_without_frames_or_duration_is_one_second_with_a_warning() {
    let project = TestProject::new();
    let source = "let b = cube(#{}); fn update(t, frame) { b.position = vec3(t, 0, 0); }";
    let path = project.write("scene.rhai", source);
    let loaded =
        footlight::script::load_scene_from_source(&path, source, &ScriptLimits::default()).unwrap();
    assert_eq!(loaded.scene.frame_count(), 24);
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.contains("update() is defined") && w.contains("24 frames")),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn errors_inside_update_name_the_line_and_the_frame() {
    let scene = load(&format!(
        "{TEN_FPS} let b = cube(#{{}});\nfn update(t, frame) {{\n  if frame == 4 {{ b.position = vec3(0, 0, 1/0); }}\n}}"
    ));
    assert!(scene.frame(3).is_ok());
    let (line, _, message) = frame_error(&scene, 4);
    assert_eq!(line, 4, "{message}");
    assert!(message.contains("update(t = 0.4, frame 4)"), "{message}");
}

#[test]
fn update_may_not_make_objects_materials_or_keys() {
    for (body, expect) in [
        ("sphere(#{});", "are made when the script runs"),
        ("material(#{});", "materials cannot be made or changed inside update()"),
        ("m.diffuse = rgb(1, 0, 0);", "materials cannot be made or changed inside update()"),
        ("b.key(\"position\", 1, vec3(0, 0, 0));", "keys cannot be added inside update()"),
        ("settings(#{ fps: 30 });", "settings are fixed when the script runs"),
        ("b.paint(|p, n| rgb(1, 1, 1));", "vertex colours cannot change inside update()"),
        ("mesh(\"missing.obj\");", "cannot open `missing.obj`"),
    ] {
        let scene = load(&format!(
            "{TEN_FPS} let m = material(#{{}}); let b = cube(#{{ material: m }});\nfn update(t, frame) {{\n {body}\n}}"
        ));
        let (line, _, message) = frame_error(&scene, 0);
        assert_eq!(line, 4, "{body}: {message}");
        assert!(message.contains(expect), "{body}: {message}");
    }
}

#[test]
fn a_runaway_update_stops_at_the_sandbox_limit_for_each_frame() {
    let limits = ScriptLimits { max_operations: 100_000, ..ScriptLimits::default() };
    let project = TestProject::new();
    let source = format!("{TEN_FPS} let b = cube(#{{}});\nfn update(t, frame) {{\n  loop {{}}\n}}");
    let path = project.write("scene.rhai", &source);
    let scene = footlight::script::load_scene_from_source(&path, &source, &limits).unwrap().scene;
    for index in [0, 1] {
        let started = std::time::Instant::now();
        let (line, _, message) = frame_error(&scene, index);
        assert_eq!(line, 3, "at `fn update`: {message}");
        assert!(message.contains("more than 100000 operations"), "{message}");
        assert!(started.elapsed().as_secs() < 5, "stopped within seconds");
    }
}

#[test]
fn paint_colors_the_vertices_of_one_object_from_position_and_normal() {
    let scene = load(
        "let m = material(#{ vertex_colors: true });
         let a = cube(#{ material: m });
         let b = cube(#{ material: m });
         a.paint(|p, n| rgb(p.x + 0.5, n.y.abs(), 0.25));",
    );
    assert!(scene.materials.iter().any(|m| m.vertex_colors));
    let frame = scene.frame(0).unwrap();
    let (a, b) = (&scene.meshes[frame.objects[0].mesh], &scene.meshes[frame.objects[1].mesh]);
    assert!(b.colors.is_empty(), "the other cube keeps the shared, unpainted mesh");
    assert_eq!(a.colors.len(), a.positions.len());
    for ((p, n), c) in a.positions.iter().zip(&a.normals).zip(&a.colors) {
        assert_eq!(*c, [p[0] + 0.5, n[1].abs(), 0.25]);
    }
}

#[test]
fn a_lights_range_is_a_property_set_read_and_cleared_after_it_is_made() {
    let scene = load(
        "let l = point_light(#{ range: 3 });
         if l.range != 3.0 { throw \"made with range 3, read back \" + l.range; }
         l.range = 5;
         let s = spot_light(#{});
         s.range = 2; s.range = ();
         if s.range != () { throw \"cleared range read back \" + s.range; }",
    );
    let ranges: Vec<Option<f64>> = scene
        .nodes
        .iter()
        .filter_map(|n| match &n.kind {
            NodeKind::Light(l) => Some(l.range),
            _ => None,
        })
        .collect();
    assert_eq!(ranges, [Some(5.0), None]);
    let (line, _, message) = error_of("let d = directional_light(#{});\nd.range = 2;");
    assert_eq!(line, 2, "{message}");
    assert!(message.contains("has no property `range`"), "{message}");
    let (_, _, message) = error_of("let l = point_light(#{});\nl.range = 0;");
    assert!(message.contains("`range` (0) is not above 0"), "{message}");
}
