//! Bad input: a corpus of invalid scripts and files, each of which must give a clear error
//! with its position (and never a panic), and runaway scripts, which must stop with an
//! error in bounded time.

mod common;

use std::time::{Duration, Instant};

use common::TestProject;
use footlight::script::ScriptLimits;

fn error_in(project: &TestProject, source: &str, limits: &ScriptLimits) -> (usize, usize, String) {
    project.script_error(source, limits)
}

fn error_of(source: &str) -> (usize, usize, String) {
    error_in(&TestProject::new(), source, &ScriptLimits::default())
}

#[test]
fn nan_and_infinity_from_script_arithmetic_are_refused_where_they_appear() {
    let cases = [
        ("let v = vec3(1.0 / 0.0, 0, 0);", "NaN or infinite"),
        ("let c = rgb(0.0 / 0.0, 0, 0);", "NaN or infinite"),
        ("sphere(#{ radius: 1.0 / 0.0 });", "every number must be finite"),
        ("point_light(#{ attenuation: vec3(1, 0, 0) * (1.0 / 0.0) });", "must be finite"),
        ("let s = spot_light(#{}); s.inner = 0.0 / 0.0;", "must be finite"),
        (
            "let c = cube(#{}); c.key(\"position\", 1.0 / 0.0, vec3(0, 0, 0));",
            "finite number of seconds",
        ),
        ("material(#{ shininess: 1e400 });", "must be finite"),
        ("settings(#{ fps: 1.0 / 0.0 });", "must be finite"),
        ("let c = cube(#{}); c.look_at(vec3(1, 0, 0) * (1.0 / 0.0));", "not finite"),
        ("let c = cube(#{}); c.scale = vec3(1, 1, 1) / 0.0;", "must be finite"),
    ];
    for (source, expected) in cases {
        let (line, col, message) = error_of(&format!("// bad\n{source}\n"));
        assert!(message.contains(expected), "{source}: {message}");
        assert_eq!(line, 2, "{source}: {message}");
        assert!(col > 0, "{source}: {message}");
    }
}

#[test]
fn invalid_light_and_material_values_are_refused() {
    let cases = [
        ("material(#{ diffuse: rgb(0.5, -0.5, 0) });", "negative component"),
        ("point_light(#{ color: rgb(-1, 0, 0) });", "negative component"),
        ("spot_light(#{ inner: 40, outer: 30 });", "inner (40) is larger than outer (30)"),
        ("point_light(#{ attenuation: vec3(0, 0, 0) });", "kc = 0"),
        ("spot_light(#{ attenuation: vec3(1e-50, 0, 1) });", "kc = 0"),
        ("directional_light(#{ direction: vec3(0, 0, 0) });", "zero vector"),
        ("let d = directional_light(#{}); d.key(\"direction\", 1, vec3(0, 0, 0));", "zero vector"),
        ("material(#{ diffuse: rgb(1e7, 0, 0) });", "above the largest allowed"),
        ("camera(#{ fov: 180 });", "between 0 and 180"),
    ];
    for (source, expected) in cases {
        let (line, _, message) = error_of(&format!("// bad\n{source}\n"));
        assert!(message.contains(expected), "{source}: {message}");
        assert_eq!(line, 2, "{source}: {message}");
    }
}

#[test]
fn malformed_obj_files_are_errors_that_name_the_file() {
    let cases = [
        ("missing_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "does not exist"),
        ("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: vertex 2"),
        ("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "line 3: vertex 3"),
        ("lines_only.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n", "no triangles"),
        ("empty.obj", "", "no triangles"),
        ("garbage.obj", "v one two three\nf 1 2 3\n", "not a number"),
    ];
    for (file, text, expected) in cases {
        let project = TestProject::new();
        project.write(file, text);
        let (line, _, message) =
            error_in(&project, &format!("mesh(\"{file}\");"), &ScriptLimits::default());
        assert_eq!(line, 1, "{file}: {message}");
        assert!(message.contains(file) && message.contains(expected), "{file}: {message}");
    }
}

#[test]
fn an_infinite_loop_stops_with_an_error_within_seconds() {
    let started = Instant::now();
    let (line, _, message) = error_of("let x = 0;\nloop { x += 1; }");
    assert!(message.contains("loop forever"), "{message}");
    assert_eq!(line, 2);
    assert!(started.elapsed() < Duration::from_secs(30), "{:?}", started.elapsed());

    // The wall-clock limit stops it too when the operation limit is out of reach.
    let limits = ScriptLimits {
        max_operations: u64::MAX,
        timeout: Duration::from_millis(300),
        ..ScriptLimits::default()
    };
    let started = Instant::now();
    let (_, _, message) = error_in(&TestProject::new(), "loop { }", &limits);
    assert!(message.contains("ran longer than 0.3 s"), "{message}");
    assert!(started.elapsed() < Duration::from_secs(5), "{:?}", started.elapsed());
}

#[test]
fn deep_recursion_stops_with_an_error() {
    let (_, _, message) = error_of("fn f(n) { f(n + 1) }\nf(0);");
    assert!(message.contains("nested deeper than 64 levels"), "{message}");
}

#[test]
fn a_huge_array_stops_with_an_error() {
    let (_, _, message) = error_of("let a = [];\nloop { a.push(1); }");
    assert!(message.contains("went beyond the sandbox's limit"), "{message}");
    let (_, _, message) = error_of("let s = \"x\";\nloop { s += s; }");
    assert!(message.contains("went beyond the sandbox's limit"), "{message}");
}

#[test]
fn scripts_have_no_clock_so_frames_are_deterministic() {
    let (_, _, message) = error_of("let t = timestamp();");
    assert!(message.contains("timestamp"), "{message}");
}
