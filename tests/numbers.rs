//! Every number a user can type: on the command line (every numeric flag of every
//! subcommand, enumerated from clap's own definition), in a script (a generated corpus of
//! option maps for every scripting function), and the boundaries where a number becomes a
//! frame index, a duration or a frame count.

mod common;

use std::any::TypeId;
use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{CommandFactory, Parser};
use footlight::cli::{Cli, SkipList};
use footlight::numbers::MAX_FRAMES;
use footlight::render::{GpuRenderer, ShaderSource};
use footlight::script::{load_scene_from_source, ScriptLimits};
use proptest::prelude::*;

use common::TestProject;

// ---------------------------------------------------------------------------------------
// The command line.

/// What every numeric flag must refuse, in every part of its value.
const REFUSED: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "",
    "abc",
    "0x10",
    "-1",
    "1e400",
    "1e300",
    "-1e300",
    "99999999999999999999999",
    "18446744073709551616",
];
/// Values a flag may accept or refuse, but must never panic on.
const EDGES: &[&str] = &["0", "-0", "1", "0.5", "255", "256", "65535", "65536", "4294967295"];

/// The values to give a flag for one test value: the value alone and in each part of the
/// flag's structured form (`A..B`, `I/N`, `IP:PORT`, `N|P%`).
fn forms(value_name: &str, v: &str) -> Vec<String> {
    let mut forms = vec![v.to_string()];
    match value_name {
        "A..B" => forms.extend([format!("{v}..5"), format!("0..{v}")]),
        "I/N" => forms.extend([format!("{v}/3"), format!("0/{v}")]),
        "ADDR" => forms.push(format!("127.0.0.1:{v}")),
        "N|P%" => forms.push(format!("{v}%")),
        _ => {}
    }
    forms
}

/// The range phrases of a message: "from 1 to 16384", "above 0, up to 1".
fn range_phrases(text: &str) -> Vec<String> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let clean = |w: &str| w.trim_end_matches([';', ')', ',', '.', '%']).to_string();
    let mut phrases = Vec::new();
    for i in 0..words.len() {
        if words[i] == "from" && i + 3 < words.len() + 1 && words.get(i + 2) == Some(&"to") {
            if let Some(end) = words.get(i + 3) {
                phrases.push(format!("from {} to {}", clean(words[i + 1]), clean(end)));
            }
        }
        if words[i] == "above" && words.get(i + 2) == Some(&"up") && words.get(i + 3) == Some(&"to")
        {
            if let Some(end) = words.get(i + 4) {
                phrases.push(format!("above {}, up to {}", clean(words[i + 1]), clean(end)));
            }
        }
    }
    phrases
}

/// The command line up to the flag: the subcommand and its required positional values.
fn base_args(sub: &clap::Command) -> Vec<String> {
    let mut args = vec!["footlight".to_string(), sub.get_name().to_string()];
    for p in sub.get_positionals() {
        if p.is_required_set() || sub.get_name() == "watch" {
            args.push("x.rhai".into());
        }
    }
    // Required options that take words (encode's --video), so the numbers are what fails.
    for a in sub.get_arguments().filter(|a| a.is_required_set() && a.get_long().is_some()) {
        args.push(format!("--{}=x.gif", a.get_long().unwrap_or_default()));
    }
    args
}

/// Whether an argument takes a number (or a structure of numbers) and so must be covered.
/// Paths, enums and the skip list take words; every other value type is numeric, so a
/// flag added later is covered here without anyone remembering to add it.
fn is_numeric(arg: &clap::Arg) -> bool {
    let takes_value = arg.get_num_args().is_none_or(|n| n.takes_values());
    let parser = arg.get_value_parser();
    takes_value
        && arg.get_long().is_some()
        && parser.possible_values().is_none()
        && parser.type_id() != TypeId::of::<PathBuf>()
        && parser.type_id() != TypeId::of::<SkipList>()
        && parser.type_id() != TypeId::of::<bool>()
}

/// The library settings each parsed command line turns into: they must never panic for a
/// value the parser accepted.
fn convert(cli: Cli) {
    use footlight::cli::Command as C;
    match cli.command {
        C::Render(r) => {
            let _ = (r.scene.frame_set(), r.limits.limits(), r.tolerances.tolerances());
            let _ = (r.skips.skips(), r.skips.copy_identical(), r.video.options());
        }
        C::Encode(e) => {
            let _ = e.video.options();
        }
        C::Watch(w) => {
            let _ = (w.scene.frame_set(), w.limits.limits());
        }
        C::Check(c) => {
            let _ = (c.limits.limits(), c.max_pixels.pixels(640 * 360));
        }
        C::Compare(c) => {
            let _ = c.tolerances.tolerances();
        }
        C::Bench(_) | C::Gallery(_) | C::Serve(_) | C::Info(_) | C::Verify(_) => {}
    }
}

#[test]
fn every_numeric_flag_refuses_what_is_out_of_range_naming_the_flag_and_its_range() {
    let cli = Cli::command();
    let mut covered = Vec::new();
    for sub in cli.get_subcommands() {
        let base = base_args(sub);
        for arg in sub.get_arguments().filter(|a| is_numeric(a)) {
            let flag = format!("--{}", arg.get_long().unwrap());
            let value_name = arg
                .get_value_names()
                .and_then(|n| n.first())
                .map(|n| n.to_string())
                .unwrap_or_default();
            let help = arg
                .get_long_help()
                .or(arg.get_help())
                .map(|h| h.to_string().split_whitespace().collect::<Vec<_>>().join(" "))
                .unwrap_or_default();
            covered.push(format!("{} {flag}", sub.get_name()));
            for v in REFUSED.iter().chain(EDGES) {
                for form in forms(&value_name, v) {
                    let mut args = base.clone();
                    args.push(format!("{flag}={form}"));
                    let what = format!("{} {flag}={form}", sub.get_name());
                    let parsed = std::panic::catch_unwind(|| Cli::try_parse_from(&args))
                        .unwrap_or_else(|_| panic!("{what}: parsing panicked"));
                    match parsed {
                        Ok(cli) => {
                            assert!(!REFUSED.contains(v), "{what}: accepted");
                            std::panic::catch_unwind(|| convert(cli))
                                .unwrap_or_else(|_| panic!("{what}: accepted, then panicked"));
                        }
                        Err(e) => {
                            let text = e.to_string();
                            assert_eq!(e.exit_code(), 2, "{what}: {text}");
                            assert!(
                                text.contains(&flag),
                                "{what}: the message names no flag: {text}"
                            );
                            let phrases = range_phrases(&text);
                            assert!(
                                phrases.iter().any(|p| help.contains(p.as_str())),
                                "{what}: the message's range ({phrases:?}) is not the one \
                                 --help gives ({help}): {text}"
                            );
                        }
                    }
                }
            }
        }
    }
    // The flags the issue lists are among those found (the enumeration itself works).
    for expected in [
        "render --width",
        "render --frame",
        "render --frames",
        "render --shard",
        "render --encoders",
        "render --light-cutoff",
        "render --max-error",
        "render --max-code-share",
        "render --script-timeout",
        "render --script-max-operations",
        "render --script-max-call-depth",
        "render --script-max-size",
        "watch --debounce",
        "watch --serve",
        "check --tolerance",
        "check --max-pixels",
        "check --flip-mean",
        "check --gain",
        "check --shard",
        "bench --frames",
        "bench --width",
        "serve --addr",
        "compare --gain",
        "gallery --height",
    ] {
        assert!(covered.iter().any(|c| c == expected), "{expected} is not covered: {covered:?}");
    }
}

// ---------------------------------------------------------------------------------------
// The regressions the issue lists, through the binary.

use common::{run_footlight as footlight, stderr_of as stderr};

const TINY: &str = "settings(#{ width: 16, height: 16 });\ncamera(#{});\nlet c = cube(#{});\n";

#[test]
fn a_nan_script_timeout_is_a_command_line_error_not_a_panic() {
    let project = TestProject::new();
    project.write("s.rhai", TINY);
    for value in ["nan", "inf", "-1", "0", "1e30"] {
        let flag = format!("--script-timeout={value}");
        let o = footlight(&["render", "s.rhai", &flag, "--backend", "cpu"], project.root(), &[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(err.contains("--script-timeout") && err.contains("above 0, up to 86400"), "{err}");
    }
}

#[test]
fn a_key_beyond_the_frame_cap_is_a_script_error_at_its_line() {
    let project = TestProject::new();
    let source = format!(
        "{TINY}c.key(\"position\", 0, vec3(0, 0, 0));\nc.key(\"position\", 2e8, vec3(1, 0, 0));\n"
    );
    project.write("s.rhai", &source);
    for command in ["render", "bench"] {
        let args: &[&str] = match command {
            "render" => &["render", "s.rhai", "--backend", "cpu"],
            _ => &["bench", "--scenes", "s.rhai", "--frames", "2", "--out", "b"],
        };
        let o = footlight(args, project.root(), &[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{command}: {err}");
        assert!(err.contains("s.rhai:5:3: cube: key: the key time (200000000 s)"), "{err}");
        assert!(err.contains("10000000 frames"), "{err}");
        assert!(!err.contains("panicked") && !err.contains("wrote"), "{err}");
    }
    // Keys made before `settings` are checked against the new rate where it is set.
    let source = "camera(#{});\nlet c = cube(#{});\nc.key(\"position\", 100000, vec3(1, 0, 0));\n\
                  settings(#{ fps: 1000 });\n";
    let (line, _, message) = project.script_error(source, &ScriptLimits::default());
    assert_eq!(line, 4, "{message}");
    assert!(
        message.contains("the key at 100000 s (made at") && message.contains("frame 100000000"),
        "{message}"
    );
}

#[test]
fn frame_counts_from_frames_duration_and_keys_share_one_cap_and_one_error() {
    let project = TestProject::new();
    let limits = ScriptLimits::default();
    let cap = MAX_FRAMES.to_string();
    let cases = [
        format!("settings(#{{ frames: {} }});", MAX_FRAMES + 1),
        "settings(#{ duration: 1e7, fps: 24 });".to_string(),
        "settings(#{ fps: 1000, duration: 10001 });".to_string(),
        "let c = cube(#{}); c.key(\"position\", 416667, vec3(1, 0, 0));".to_string(),
        "let c = cube(#{}); c.key(\"position\", -1e300, vec3(1, 0, 0));".to_string(),
        "let c = cube(#{}); c.key(\"position\", 1e300, vec3(1, 0, 0));".to_string(),
    ];
    for case in &cases {
        let (line, column, message) =
            project.script_error(&format!("camera(#{{}});\n{case}\n"), &limits);
        assert_eq!(line, 2, "{case}: {message}");
        assert!(column > 0, "{case}: {message}");
        assert!(message.contains(&cap), "{case}: the message names no cap: {message}");
    }
    // Just inside the cap is accepted, and the frame count is what was asked.
    let inside = [
        (format!("settings(#{{ frames: {MAX_FRAMES} }});"), MAX_FRAMES),
        ("settings(#{ fps: 1000, duration: 10000 });".to_string(), MAX_FRAMES),
        ("let c = cube(#{}); c.key(\"position\", 416666, vec3(1, 0, 0));".to_string(), 9_999_985),
    ];
    for (case, frames) in inside {
        let animated =
            format!("camera(#{{}});\nlet k = cube(#{{}}); k.key(\"scale\", 0, 1);\n{case}\n");
        let scene =
            project.load("inside.rhai", &animated).unwrap_or_else(|e| panic!("{case}: {e}"));
        assert_eq!(scene.frame_count(), frames, "{case}");
        let last = scene.frame(frames - 1).unwrap_or_else(|e| panic!("{case}: {e}"));
        assert!(last.time.is_finite());
    }
    // fps has a range too: 1e-300 frames a second is refused where it is set.
    let (_, _, message) = project.script_error("settings(#{ fps: 1e-300 });\n", &limits);
    assert!(message.contains("`fps`") && message.contains("from 0.001 to 1000"), "{message}");
}

#[test]
fn a_frame_index_past_the_cap_is_a_command_line_error() {
    let project = TestProject::new();
    project.write("s.rhai", TINY);
    for args in [&["--frame", "4294967295"][..], &["--frames", "0..4294967295"], &["--frame=-1"]] {
        let mut all = vec!["render", "s.rhai", "--backend", "cpu"];
        all.extend_from_slice(args);
        let o = footlight(&all, project.root(), &[]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("to 9999999") || err.contains("to 10000000"), "{args:?}: {err}");
        assert!(!project.path("out").exists(), "{args:?}: nothing is written");
    }
}

#[test]
fn rendering_or_checking_nothing_is_never_a_success() {
    let project = TestProject::new();
    project.write(
        "s.rhai",
        &format!("{TINY}c.key(\"position\", 0, vec3(0, 0, 0));\nc.key(\"position\", 1, vec3(1, 0, 0));\n"),
    );
    // 25 frames; the shard 30/40 takes none of them.
    let o = footlight(
        &["render", "s.rhai", "--backend", "cpu", "--shard", "30/40"],
        project.root(),
        &[],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("nothing to render: --shard 30/40") && err.contains("0..25"), "{err}");
    let o = footlight(
        &["render", "s.rhai", "--backend", "cpu", "--frames", "0..2", "--shard", "2/3"],
        project.root(),
        &[],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("none of frames 0..2"), "{err}");

    // check: a folder without scenes, and a shard that leaves no (scene, frame) pair.
    std::fs::create_dir_all(project.path("empty")).unwrap();
    let o = footlight(&["check", "--scenes", "empty", "--golden", "g"], project.root(), &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no scenes"), "{}", stderr(&o));
    project.write("scenes/one.rhai", TINY);
    let o = footlight(
        &[
            "check",
            "--scenes",
            "scenes",
            "--golden",
            "g",
            "--update",
            "--shard",
            "1/2",
            "--backend",
            "cpu",
        ],
        project.root(),
        &[],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("nothing to check: --shard 1/2"), "{err}");
}

#[test]
fn a_panic_is_one_line_exit_101_and_leaves_no_half_written_frame() {
    let project = TestProject::new();
    project.write(
        "s.rhai",
        &format!("{TINY}c.key(\"position\", 0, vec3(0, 0, 0));\nc.key(\"position\", 0.2, vec3(1, 0, 0));\n"),
    );
    let inject = [("FOOTLIGHT_INJECT_PANIC", "frame_0002.png")];
    let args = ["render", "s.rhai", "--backend", "cpu", "--out", "frames", "-q"];
    let o = footlight(&args, project.root(), &inject);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(101), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(lines[0].starts_with("footlight: internal error at src/"), "{err}");
    assert!(
        lines[0].contains("This is a bug in footlight") && lines[0].contains("report it"),
        "{err}"
    );
    assert!(lines[0].contains("RUST_BACKTRACE=1"), "{err}");
    // On disk: whole frames before the panic, nothing of the frame being written, no
    // temporary file.
    let mut names: Vec<String> = std::fs::read_dir(project.path("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.iter().any(|n| n.contains("tmp") || n == "frame_0002.png"), "{names:?}");
    for name in names.iter().filter(|n| n.ends_with(".png")) {
        image::open(project.path("frames").join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    // With RUST_BACKTRACE the backtrace follows the line.
    let o = footlight(&args, project.root(), &[inject[0], ("RUST_BACKTRACE", "1")]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(101), "{err}");
    assert!(err.lines().count() > 3 && !err.contains("RUST_BACKTRACE=1 adds"), "{err}");
}

// ---------------------------------------------------------------------------------------
// The script corpus.

/// The value of one option: the type the option takes (mostly) with extreme numbers, or
/// another type.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Number,
    Whole,
    Vec3,
    Colour,
    Word(&'static [&'static str]),
    Bool,
    ScaleOrNumber,
}

const COLORS: [(&str, Kind); 4] = [
    ("ambient", Kind::Colour),
    ("diffuse", Kind::Colour),
    ("specular", Kind::Colour),
    ("color", Kind::Colour),
];
const TRANSFORM: [(&str, Kind); 3] =
    [("position", Kind::Vec3), ("rotation", Kind::Vec3), ("scale", Kind::ScaleOrNumber)];

/// Every scripting function that takes an option map, with its options and their types.
fn functions() -> Vec<(&'static str, Vec<(&'static str, Kind)>)> {
    let with = |own: &[(&'static str, Kind)], extra: &[(&'static str, Kind)]| {
        own.iter().chain(extra).copied().collect::<Vec<_>>()
    };
    vec![
        (
            "settings",
            vec![
                ("width", Kind::Whole),
                ("height", Kind::Whole),
                ("fps", Kind::Number),
                ("frames", Kind::Whole),
                ("duration", Kind::Number),
                ("background", Kind::Colour),
                ("ambient", Kind::Colour),
                ("encoding", Kind::Word(&["srgb", "linear", "hdr"])),
                ("samples", Kind::Whole),
                ("show_lights", Kind::Bool),
            ],
        ),
        (
            "camera",
            with(
                &[
                    ("target", Kind::Vec3),
                    ("up", Kind::Vec3),
                    ("fov", Kind::Number),
                    ("near", Kind::Number),
                    ("far", Kind::Number),
                ],
                &TRANSFORM,
            ),
        ),
        (
            "material",
            vec![
                ("ambient", Kind::Colour),
                ("diffuse", Kind::Colour),
                ("specular", Kind::Colour),
                ("shininess", Kind::Number),
                ("shading", Kind::Word(&["phong", "toon", "flat"])),
                ("bands", Kind::Whole),
                ("edge", Kind::Number),
                ("edge_color", Kind::Colour),
                ("vertex_colors", Kind::Bool),
            ],
        ),
        ("plane", with(&[("size", Kind::Number)], &TRANSFORM)),
        ("cube", with(&[("size", Kind::Number)], &TRANSFORM)),
        (
            "sphere",
            with(
                &[("radius", Kind::Number), ("segments", Kind::Whole), ("rings", Kind::Whole)],
                &TRANSFORM,
            ),
        ),
        (
            "cylinder",
            with(
                &[("radius", Kind::Number), ("height", Kind::Number), ("segments", Kind::Whole)],
                &TRANSFORM,
            ),
        ),
        ("group", TRANSFORM.to_vec()),
        ("mesh", TRANSFORM.to_vec()),
        ("directional_light", with(&[("direction", Kind::Vec3)], &COLORS)),
        ("point_light", with(&[("position", Kind::Vec3), ("attenuation", Kind::Vec3)], &COLORS)),
        (
            "spot_light",
            with(
                &[
                    ("position", Kind::Vec3),
                    ("direction", Kind::Vec3),
                    ("inner", Kind::Number),
                    ("outer", Kind::Number),
                    ("attenuation", Kind::Vec3),
                ],
                &COLORS,
            ),
        ),
    ]
}

/// What can be keyed on the node each function makes, with the value's type.
fn keyable(function: &str) -> Vec<(&'static str, Kind)> {
    let mut props = TRANSFORM.to_vec();
    match function {
        "camera" => props.extend([("fov", Kind::Number), ("target", Kind::Vec3)]),
        "directional_light" => {
            props.extend(COLORS.iter().copied().chain([("direction", Kind::Vec3)]))
        }
        "point_light" => props.extend(COLORS.iter().copied().chain([("attenuation", Kind::Vec3)])),
        "spot_light" => props.extend(COLORS.iter().copied().chain([
            ("direction", Kind::Vec3),
            ("attenuation", Kind::Vec3),
            ("inner", Kind::Number),
            ("outer", Kind::Number),
        ])),
        _ => {}
    }
    props
}

/// Numbers from the extremes: zero, signs, the smallest and largest doubles, values just
/// inside and outside documented ranges, NaN and infinity (as the expressions that make
/// them), and ordinary values so that some scripts succeed.
fn number() -> impl Strategy<Value = String> {
    let ordinary = prop::sample::select(vec!["0", "0.5", "1", "2", "3", "10", "24", "30", "45"]);
    let extreme = prop::sample::select(vec![
        "-0.0",
        "-1",
        "90",
        "90.5",
        "179.9",
        "180",
        "1e-300",
        "-1e-300",
        "1e-7",
        "1e-6",
        "1e6",
        "1e6 + 1.0",
        "1e9",
        "1e10",
        "1e300",
        "-1e300",
        "16384",
        "16385",
        "4096",
        "4097",
        "1000",
        "1001",
        "0.001",
        "1e7",
        "2e8",
        "256",
        "257",
        "9223372036854775807",
        "-9223372036854775807",
        "1.0 / 0.0",
        "-1.0 / 0.0",
        "0.0 / 0.0",
    ]);
    prop_oneof![5 => ordinary, 1 => extreme].prop_map(str::to_string)
}

fn value(kind: Kind) -> BoxedStrategy<String> {
    let v3 = |f: &'static str| {
        (number(), number(), number()).prop_map(move |(x, y, z)| format!("{f}({x}, {y}, {z})"))
    };
    let typed: BoxedStrategy<String> = match kind {
        Kind::Number | Kind::Whole => number().boxed(),
        Kind::Vec3 => {
            prop_oneof![v3("vec3"), number().prop_map(|n| format!("vec3({n}, 1, 0)"))].boxed()
        }
        Kind::Colour => v3("rgb").boxed(),
        Kind::ScaleOrNumber => prop_oneof![number(), v3("vec3")].boxed(),
        Kind::Word(words) => {
            prop::sample::select(words.to_vec()).prop_map(|w| format!("\"{w}\"")).boxed()
        }
        Kind::Bool => prop::sample::select(vec!["true", "false"]).prop_map(str::to_string).boxed(),
    };
    let other =
        prop::sample::select(vec!["\"text\"", "()", "true", "[1, 2]", "#{}", "rgb(1, 1, 1)"])
            .prop_map(str::to_string);
    prop_oneof![19 => typed, 1 => other].boxed()
}

/// One statement: a call with an option map (and maybe a key on what it made), and the
/// words its error may name.
fn statement() -> impl Strategy<Value = (String, Vec<String>)> {
    let all = functions();
    (0..all.len()).prop_flat_map(move |f| {
        let (name, options) = all[f].clone();
        let chosen = prop::sample::subsequence(options.clone(), 0..=options.len().min(4));
        let keyed = prop::option::of((
            prop::sample::select(keyable(name)),
            number(),
            prop::sample::select(vec!["linear", "smooth", "step"]),
        ));
        let mut settable = keyable(name);
        if name == "camera" {
            settable.extend([("near", Kind::Number), ("far", Kind::Number), ("up", Kind::Vec3)]);
        }
        let assigned = prop::option::of(
            prop::sample::select(settable)
                .prop_flat_map(|(prop, kind)| value(kind).prop_map(move |v| (prop, v))),
        );
        (chosen, keyed, assigned).prop_flat_map(move |(chosen, keyed, assigned)| {
            let values: Vec<_> = chosen.iter().map(|(_, kind)| value(*kind)).collect();
            let key_value: BoxedStrategy<Option<String>> = match keyed {
                Some(((_, kind), _, _)) => value(kind).prop_map(Some).boxed(),
                None => Just(None).boxed(),
            };
            (Just(chosen), values, Just(keyed), key_value, Just(assigned)).prop_map(
                move |(chosen, values, keyed, key_value, assigned)| {
                    let map: Vec<String> =
                        chosen.iter().zip(&values).map(|((k, _), v)| format!("{k}: {v}")).collect();
                    let path = if name == "mesh" { "\"m.obj\", " } else { "" };
                    let mut line = format!("let h = {name}({path}#{{ {} }});", map.join(", "));
                    let mut names: Vec<String> =
                        chosen.iter().map(|(k, _)| k.to_string()).collect();
                    names.push(name.to_string());
                    if let (Some(((prop, _), time, how)), Some(v)) = (keyed, key_value) {
                        if name != "settings" && name != "material" {
                            let _ = write!(line, " h.key(\"{prop}\", {time}, {v}, \"{how}\");");
                            names.extend(["key".to_string(), prop.to_string()]);
                        }
                    }
                    if let Some((prop, v)) = assigned {
                        if name != "settings" && name != "material" {
                            let _ = write!(line, " h.{prop} = {v};");
                            names.push(prop.to_string());
                        }
                    }
                    (line, names)
                },
            )
        })
    })
}

/// A script of a few statements, one per line, with a camera unless one was generated.
fn script() -> impl Strategy<Value = Vec<(String, Vec<String>)>> {
    prop::collection::vec(statement(), 1..5).prop_map(|mut lines| {
        // One `settings` and one camera at most; the camera comes first when missing.
        let mut seen = (false, false);
        lines.retain(|(line, _)| {
            let flag = if line.starts_with("let h = settings(") {
                &mut seen.0
            } else if line.starts_with("let h = camera(") {
                &mut seen.1
            } else {
                return true;
            };
            !std::mem::replace(flag, true)
        });
        if !seen.1 {
            lines.insert(0, ("camera(#{});".to_string(), vec!["camera".to_string()]));
        }
        lines
    })
}

fn check_script(
    lines: &[(String, Vec<String>)],
    gpus: &[footlight::render::GpuContext],
) -> Result<(), TestCaseError> {
    let project = TestProject::new();
    let source: String = lines.iter().map(|(l, _)| format!("{{ {l} }}\n")).collect();
    project.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
    let path = project.write("scene.rhai", &source);
    let loaded = std::panic::catch_unwind(|| {
        load_scene_from_source(&path, &source, &ScriptLimits::default())
    });
    let loaded = loaded.map_err(|_| TestCaseError::fail("loading panicked"))?;
    let scene = match loaded {
        Ok(loaded) => loaded.scene,
        Err(e) => return located_and_named(&e, lines),
    };
    // Every frame a render could ask for is evaluated without a panic: an error is located.
    let count = scene.frame_count();
    prop_assert!((1..=MAX_FRAMES).contains(&count), "{count} frames");
    let mut states = Vec::new();
    for index in [0, count / 2, count - 1, MAX_FRAMES - 1] {
        let state = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| scene.frame(index)))
            .map_err(|_| TestCaseError::fail(format!("frame {index} panicked")))?;
        match state {
            Ok(state) => states.push(state),
            Err(e) => return located_and_named(&e, lines),
        }
    }
    // What loads renders: no NaN or infinity reaches a pixel, on the GPU and the reference.
    let mut small = scene.clone();
    small.settings.width = 16;
    small.settings.height = 12;
    for state in &states[..2] {
        let reference = footlight::render::ReferenceRenderer::render(&small, state).to_f32();
        prop_assert!(reference.pixels.iter().flatten().all(|c| c.is_finite()), "reference pixel");
        for ctx in gpus {
            let on = ctx.describe();
            let mut renderer = GpuRenderer::new(ctx.clone(), &small, &ShaderSource::builtin())
                .map_err(|e| TestCaseError::fail(format!("GPU ({on}): {e}")))?;
            let image = renderer
                .render(&small, state)
                .map_err(|e| TestCaseError::fail(format!("GPU ({on}): {e}")))?;
            prop_assert!(image.pixels.iter().flatten().all(|c| c.is_finite()), "GPU pixel ({on})");
        }
    }
    Ok(())
}

/// The error of a generated script is at `file:line:col` of one of its lines and names the
/// function or an option of that line.
fn located_and_named(
    e: &footlight::Error,
    lines: &[(String, Vec<String>)],
) -> Result<(), TestCaseError> {
    let footlight::Error::Located(located) = e else {
        return Err(TestCaseError::fail(format!("no location: {e}")));
    };
    // The message alone: the printed error also echoes the source line, which names
    // everything on it.
    let (loc, text) = (&located.loc, &located.message);
    prop_assert!(loc.file.ends_with("scene.rhai") && loc.column > 0, "{text}");
    prop_assert!((1..=lines.len()).contains(&loc.line), "line {}: {text}", loc.line);
    let (line, names) = &lines[loc.line - 1];
    // A NaN made by `vec3(..)` or `rgb(..)` is refused at that call, which the error names.
    let mut names = names.clone();
    names.extend(["vec3", "rgb"].iter().filter(|f| line.contains(*f)).map(|f| format!("{f}:")));
    prop_assert!(
        names.iter().any(|n| text.contains(n.as_str())),
        "the error names none of {names:?}: {text}"
    );
    Ok(())
}

proptest! {
    // A fixed seed and a bounded count keep CI deterministic; PROPTEST_RNG_SEED=random (or a
    // number) and PROPTEST_CASES explore further.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|n| n.parse().ok()).unwrap_or(1500),
        failure_persistence: None,
        rng_seed: common::proptest_seed(),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_option_maps_for_every_function_never_panic_and_errors_are_located(lines in script()) {
        static GPUS: std::sync::OnceLock<Vec<footlight::render::GpuContext>> = std::sync::OnceLock::new();
        let gpus = GPUS.get_or_init(|| common::gpus("script corpus"));
        let source: String = lines.iter().map(|(l, _)| format!("{l}\n")).collect();
        check_script(&lines, gpus).map_err(|e| TestCaseError::fail(format!("{e}\nscript:\n{source}")))?;
    }
}
