//! A new user's wrong names get footlight's answer, with the closest known name: a corpus of
//! misspellings (one and two letters off) of every function, method and property footlight
//! registers, each called or read or written the way a script would, and wrong argument
//! types to every known function. The names come from the engine (`registered_api`); that
//! the list is the whole API is checked against the user guide, which documents each.

mod common;

use std::collections::BTreeSet;

use common::TestProject;
use footlight::script::{registered_api, ScriptLimits, Signature};

/// Rhai's keywords and reserved words: a misspelling that is one is not a name at all.
const RHAI_WORDS: &[&str] = &[
    "let",
    "const",
    "if",
    "else",
    "switch",
    "do",
    "while",
    "loop",
    "until",
    "for",
    "in",
    "continue",
    "break",
    "return",
    "throw",
    "try",
    "catch",
    "fn",
    "private",
    "import",
    "export",
    "as",
    "true",
    "false",
    "this",
    "global",
    "var",
    "static",
    "shared",
    "goto",
    "exit",
    "match",
    "case",
    "public",
    "protected",
    "new",
    "use",
    "with",
    "module",
    "package",
    "super",
    "thread",
    "spawn",
    "go",
    "await",
    "async",
    "sync",
    "yield",
    "default",
    "void",
    "null",
    "nil",
    "eval",
    "call",
    "curry",
    "print",
    "debug",
    "type_of",
    "Fn",
    "is_def_fn",
    "is_def_var",
    "is_shared",
];

/// The handles the corpus scripts use, one of each receiver type, on line 1.
const PRELUDE: &str = "let n = spot_light(#{}); let m = material(#{}); let v = vec3(1, 2, 3); \
                       let c = rgb(0.5, 0.5, 0.5);\n";

/// What a name is: a function or method (with one form's parameter types), or a property
/// of a receiver type, readable and/or writable.
#[derive(Clone, Debug)]
enum Name {
    Call { name: String, params: Vec<String> },
    Property { receiver: String, name: String, set: bool },
}

impl Name {
    fn text(&self) -> &str {
        match self {
            Name::Call { name, .. } | Name::Property { name, .. } => name,
        }
    }

    /// A script line that uses this name, spelt `spelling`.
    fn line(&self, spelling: &str) -> String {
        match self {
            Name::Call { params, .. } => {
                let args: Vec<&str> = params.iter().map(|p| argument(p)).collect();
                match params.first().map(|p| receiver_variable(p)) {
                    Some(Some(handle)) => format!("{handle}.{spelling}({});", args[1..].join(", ")),
                    _ => format!("{spelling}({});", args.join(", ")),
                }
            }
            Name::Property { receiver, set: true, .. } => {
                format!("{}.{spelling} = 1.0;", receiver_variable(receiver).unwrap())
            }
            Name::Property { receiver, set: false, .. } => {
                format!("let value = {}.{spelling};", receiver_variable(receiver).unwrap())
            }
        }
    }
}

fn receiver_variable(ty: &str) -> Option<&'static str> {
    match ty {
        "Node" => Some("n"),
        "Material" => Some("m"),
        "Vec3" => Some("v"),
        "Rgb" => Some("c"),
        _ => None,
    }
}

/// A value of parameter type `ty`, as a script writes one.
fn argument(ty: &str) -> &'static str {
    match ty {
        "map" => "#{}",
        "string" => "\"position\"",
        "Vec3" => "v",
        "Rgb" => "c",
        "Node" => "n",
        "Material" => "m",
        "Fn" => "|p, q| c",
        "i64" => "1",
        "bool" => "true",
        "array" => "[]",
        _ => "1.0",
    }
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// footlight's names: each function and method once (its first form), each property once
/// per receiver type and direction.
fn api_names(api: &[Signature]) -> Vec<Name> {
    let mut seen = BTreeSet::new();
    let mut names = Vec::new();
    for f in api {
        let (key, name) = match f.name.split_once('$') {
            Some((dir, prop)) => (
                format!("{dir} {} {prop}", f.params[0]),
                Name::Property {
                    receiver: f.params[0].clone(),
                    name: prop.to_string(),
                    set: dir == "set",
                },
            ),
            None if is_identifier(&f.name) => {
                (f.name.clone(), Name::Call { name: f.name.clone(), params: f.params.clone() })
            }
            None => continue, // an operator
        };
        if seen.insert(key) {
            names.push(name);
        }
    }
    names
}

/// Misspellings of `name`: a letter dropped, two neighbours swapped, a letter changed, a
/// letter doubled, and for names of five letters or more, two of those at once. None is a
/// known name or a word of Rhai's.
fn misspellings(name: &str, known: &BTreeSet<String>) -> Vec<String> {
    let chars: Vec<char> = name.chars().collect();
    let n = chars.len();
    let mid = n / 2;
    let with = |f: &dyn Fn(&mut Vec<char>)| {
        let mut c = chars.clone();
        f(&mut c);
        c.into_iter().collect::<String>()
    };
    let change = |c: char| if c == 'e' { 'a' } else { 'e' };
    let mut out = vec![with(&|c| c.insert(mid, c[mid])), with(&|c| c[mid] = change(c[mid]))];
    if n > 1 {
        out.push(with(&|c| {
            c.remove(mid);
        }));
        out.push(with(&|c| c.swap(mid - 1, mid)));
    }
    if n >= 5 {
        out.push(with(&|c| {
            c.swap(0, 1);
            c.remove(n - 1);
        }));
        out.push(with(&|c| {
            c[n - 1] = change(c[n - 1]);
            c.insert(1, c[1]);
        }));
    }
    out.sort();
    out.dedup();
    out.retain(|s| {
        s != name && is_identifier(s) && !known.contains(s) && !RHAI_WORDS.contains(&s.as_str())
    });
    out
}

fn error_of(project: &TestProject, source: &str) -> String {
    project.script_error(source, &ScriptLimits::default()).2
}

#[test]
fn every_registered_name_is_in_the_user_guide() {
    let guide =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scripting.md")).unwrap();
    let api = registered_api();
    let missing: Vec<String> = api_names(&api)
        .iter()
        .map(|n| n.text().to_string())
        .filter(|name| !name.starts_with("to_"))
        .filter(|name| !guide.contains(&format!("`{name}")) && !guide.contains(&format!(".{name}")))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    assert_eq!(missing, Vec::<String>::new(), "registered, but not in docs/scripting.md");
    // The list is the API, not a part of it: the corpus below covers these at least.
    let calls = ["sphere", "spot_light", "key", "look_at", "paint", "settings", "vec3", "dot"];
    for name in calls {
        assert!(api.iter().any(|f| f.name == name), "`{name}` is not in the registered list");
    }
}

#[test]
fn every_misspelt_function_method_and_property_gets_a_suggestion() {
    let api = registered_api();
    let names = api_names(&api);
    let known: BTreeSet<String> = names.iter().map(|n| n.text().to_string()).collect();
    let project = TestProject::new();
    let (mut tried, mut right, mut without, mut others) = (0, 0, Vec::new(), Vec::new());
    for name in &names {
        for spelling in misspellings(name.text(), &known) {
            let source = format!("{PRELUDE}{}\n", name.line(&spelling));
            let message = error_of(&project, &source);
            tried += 1;
            if !message.contains("did you mean") {
                without.push(format!("{spelling} (for {}): {message}", name.text()));
            } else if message.contains(&format!("`{}`", name.text())) {
                right += 1;
            } else {
                others.push(format!("{spelling} (for {}): {message}", name.text()));
            }
            assert!(message.contains("scene.rhai:2:"), "{spelling}: {message}");
            assert!(!message.contains("Function not found"), "{spelling}: {message}");
            assert!(!message.contains("No writable property"), "{spelling}: {message}");
        }
    }
    println!(
        "{tried} misspellings of {} names: {right} answered with the name meant, {} with \
         another close one, {} without a suggestion",
        names.len(),
        others.len(),
        without.len()
    );
    for other in &others {
        println!("  {}", other.lines().next().unwrap_or_default());
    }
    assert!(tried > 300, "only {tried} misspellings");
    assert_eq!(without, Vec::<String>::new(), "answered without a suggestion");
    // Another close name is fair only where two known names are that close to each other
    // (today none are: all 518 of 518 get the name meant).
    assert!(right * 100 >= tried * 98, "{right} of {tried} suggested the name meant");
}

#[test]
fn a_known_function_given_the_wrong_arguments_says_how_it_is_called() {
    let api = registered_api();
    let project = TestProject::new();
    for name in api_names(&api) {
        let Name::Call { name, params } = name else { continue };
        if name.starts_with("to_") || params.iter().any(|p| p == "Dynamic") {
            continue; // every value is a Dynamic; footlight's own checks answer those
        }
        // Every argument a boolean: no footlight function takes one.
        let wrong = vec!["true"; params.len().max(1)].join(", ");
        let source = match params.first().and_then(|p| receiver_variable(p)) {
            Some(handle) => {
                format!("{PRELUDE}{handle}.{name}({});\n", vec!["true"; params.len()].join(", "))
            }
            None => format!("{PRELUDE}{name}({wrong});\n"),
        };
        let message = error_of(&project, &source);
        assert!(
            message.contains(&format!("`{name}` cannot take (")) && message.contains("a boolean"),
            "{source}{message}"
        );
        assert!(message.contains("it is called"), "{source}{message}");
        assert!(!message.contains("Function not found"), "{message}");
    }
}

#[test]
fn rhai_words_do_not_reach_the_user_for_wrong_names() {
    let project = TestProject::new();
    for (source, want) in [
        (
            "sphree(#{ radius: 1 });",
            "there is no function `sphree` (did you mean `sphere`? it is called sphere(#{ .. }))",
        ),
        ("let b = cube(#{}); b.postion = vec3(0, 1, 0);", "did you mean `position`?"),
        ("let b = cube(#{}); b.look_att(vec3(0, 0, 0));", "did you mean `look_at`?"),
        ("let b = box(#{});", "did you mean `cube`?"),
        (
            "light(\"directional\", #{});",
            "did you mean `directional_light` or `point_light` or `spot_light`?",
        ),
        ("let b = vec3(1, 2, 3); let l = b.len();", "did you mean `length`?"),
        ("let m = material(#{}); m.shinyness = 3;", "did you mean `shininess`?"),
        ("let bal = 1; let x = ball + 1;", "there is no variable `ball` (did you mean `bal`?)"),
    ] {
        let message = error_of(&project, source);
        assert!(message.contains(want), "{source}\n{message}");
        assert!(!message.contains("(map)") && !message.contains("ImmutableString"), "{message}");
    }
}

#[test]
fn a_misspelt_variable_inside_update_gets_the_closest_top_level_name() {
    let project = TestProject::new();
    let source = "settings(#{ fps: 4, duration: 1 });\nlet ball = sphere(#{});\n\
                  fn update(t, frame) {\n    bal.position = vec3(0, t, 0);\n}\n";
    let scene = project.load("scene.rhai", source).unwrap_or_else(|e| panic!("{e}"));
    let message = scene.frame(0).expect_err("update reads a variable never made").to_string();
    assert!(message.contains("scene.rhai:4:5: in update(t = 0, frame 0): there is no variable `bal` (did you mean `ball`?)"), "{message}");
    // A one-letter name is not guessed at: any other one-letter name is one edit away.
    let message = error_of(&project, "let b = sphere(#{});\nb.position = vec3(0, y, 0);\n");
    assert!(message.contains("there is no variable `y`;"), "{message}");
}
