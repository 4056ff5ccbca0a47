//! Names a script can get wrong, answered in footlight's words: the closest known name
//! ("did you mean"), and what the known one takes. The functions, methods and properties
//! are read from the engine itself (Rhai's signatures of what is registered), so a name
//! registered anywhere is known here without a list to keep in step.

use rhai::Engine;

/// The edit distance between two short strings: insertions, deletions, substitutions, and
/// the swap of two neighbouring letters, each one step (optimal string alignment).
pub fn distance(a: &str, b: &str) -> usize {
    strsim::osa_distance(a, b)
}

/// Words other tools use for what footlight names otherwise, with footlight's name.
const OTHER_WORDS: &[(&str, &str)] =
    &[("box", "cube"), ("ball", "sphere"), ("quad", "plane"), ("color", "rgb"), ("vec", "vec3")];

/// The known name closest to `name`, if it is close enough to be a typo: one edit for a
/// name of three letters, two up to eight letters, a third of the length beyond; else the
/// one known name that begins with it (`len`, `length`); else footlight's name for another
/// tool's word (`box` is `cube`).
pub fn suggestion<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    let closest = known
        .iter()
        .map(|k| (distance(name, k), *k))
        .filter(|(d, k)| {
            let letters = k.chars().count();
            let allowed = if letters <= 3 { 1 } else { 2.max(letters / 3) };
            // One letter for another is a different name, not a typo (`w` is not `b`).
            let other_letter = letters == 1 && name.chars().count() == 1;
            *d <= allowed && *d < letters.max(2) && !other_letter
        })
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k);
    // `len` for `length`: the one known name the name begins.
    let begun = || {
        let mut longer = known.iter().copied().filter(|k| name.len() >= 3 && k.starts_with(name));
        longer.next().filter(|_| longer.next().is_none())
    };
    closest.or_else(begun).or_else(|| {
        let (_, ours) = OTHER_WORDS.iter().find(|(other, _)| *other == name)?;
        known.iter().copied().find(|k| k == ours)
    })
}

/// " (did you mean `x`?)", or nothing.
pub fn did_you_mean(name: &str, known: &[&str]) -> String {
    suggestion(name, known).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
}

/// One registered function: its name and its parameters' types, as Rhai names them
/// (`Node`, `Vec3`, `map`, `string`...; a method's first is its receiver's).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Signature {
    pub name: String,
    pub params: Vec<String>,
}

/// What the engine has registered: functions (and methods), and properties by type.
pub struct Catalogue {
    pub functions: Vec<Signature>,
    /// How many of `functions` are footlight's (they come first; Rhai's follow).
    ours: usize,
}

impl Catalogue {
    /// footlight's API as registered in `engine`, and Rhai's standard functions after it.
    pub fn of(engine: &Engine) -> Self {
        let sorted = |include_packages: bool| {
            let mut list: Vec<Signature> = engine
                .gen_fn_signatures(include_packages)
                .iter()
                .filter_map(|s| parse_signature(s))
                .collect();
            // The engine's order is its hash maps'; sorted, the answers do not vary by run.
            list.sort();
            list.dedup();
            list
        };
        let mut functions = sorted(false);
        let ours = functions.len();
        // Ours first, so a name ours and Rhai's share is described as ours.
        let own: std::collections::HashSet<Signature> = functions.iter().cloned().collect();
        functions.extend(sorted(true).into_iter().filter(|f| !own.contains(f)));
        Self { functions, ours }
    }

    /// footlight's own functions (and methods and property accessors).
    pub fn ours(&self) -> &[Signature] {
        &self.functions[..self.ours]
    }

    /// The names a call can use: every function that is not an operator or a property.
    pub fn function_names(&self) -> Vec<&str> {
        Self::callable(&self.functions)
    }

    /// footlight's own names a call can use.
    pub fn our_function_names(&self) -> Vec<&str> {
        Self::callable(self.ours())
    }

    fn callable(functions: &[Signature]) -> Vec<&str> {
        let mut names: Vec<&str> = functions
            .iter()
            .map(|f| f.name.as_str())
            .filter(|n| n.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_'))
            .filter(|n| !n.contains('$'))
            .collect();
        names.dedup();
        names
    }

    /// The names of the methods of type `ty` (functions whose first parameter it is).
    pub fn methods_of(&self, ty: &str) -> Vec<&str> {
        let mut methods: Vec<&str> = self
            .functions
            .iter()
            .filter(|f| f.params.first().is_some_and(|p| p == ty) && !f.name.contains('$'))
            .map(|f| f.name.as_str())
            .filter(|n| n.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_'))
            .collect();
        methods.sort();
        methods.dedup();
        methods
    }

    /// The forms of function `name`.
    pub fn forms(&self, name: &str) -> Vec<&Signature> {
        self.functions.iter().filter(|f| f.name == name).collect()
    }

    /// The properties of type `ty` that can be read (`get`) or written (`set`), with the
    /// type a setter takes.
    pub fn properties(&self, ty: &str, set: bool) -> Vec<(&str, &str)> {
        let prefix = if set { "set$" } else { "get$" };
        let mut props: Vec<(&str, &str)> = self
            .functions
            .iter()
            .filter(|f| f.params.first().is_some_and(|p| p == ty))
            .filter_map(|f| {
                let prop = f.name.strip_prefix(prefix)?;
                Some((prop, f.params.get(1).map_or("", String::as_str)))
            })
            .collect();
        props.sort();
        props.dedup();
        props
    }
}

/// `sphere(_: map) -> ...` as a name and parameter types; `&mut Node` is `Node`.
fn parse_signature(text: &str) -> Option<Signature> {
    let open = text.find('(')?;
    let close = text[open..].find(')')? + open;
    let name = text[..open].trim().to_string();
    let params = text[open + 1..close]
        .split(", ")
        .filter(|p| !p.is_empty())
        .map(|p| {
            let ty = p.split_once(": ").map_or(p, |(_, t)| t);
            let ty = ty.trim_start_matches("&mut ");
            ty.rsplit("::").next().unwrap_or(ty).to_string()
        })
        .collect();
    Some(Signature { name, params })
}

/// One name for each of the ways Rhai names a type in its signatures and errors
/// (`&str | ImmutableString | String` is a string, `INT` an `i64`...).
fn plain(ty: &str) -> &str {
    match ty.trim() {
        t if t.contains("ImmutableString") || t == "&str" || t == "String" => "string",
        "INT" => "i64",
        "FLOAT" => "f64",
        "Map" => "map",
        "Array" => "array",
        "FnPtr" => "Fn",
        "char" => "char",
        t => t,
    }
}

/// A parameter's type in words, as a script writes such a value.
pub fn written(ty: &str) -> &str {
    match plain(ty) {
        "map" => "#{ .. }",
        "string" => "\"..\"",
        "Fn" => "|..| ..",
        "Dynamic" => "value",
        "Vec3" => "vec3(..)",
        "Rgb" => "rgb(..)",
        "Node" => "node",
        "Material" => "material",
        "f64" => "number",
        "i64" => "integer",
        "bool" => "true or false",
        "Array" | "array" => "[..]",
        other => other,
    }
}

/// A value's type in words, for "it was given ...".
pub fn given(ty: &str) -> String {
    match plain(ty) {
        "map" => "a map".into(),
        "string" => "a string".into(),
        "f64" => "a number (a float, like 1.0)".into(),
        "i64" => "an integer".into(),
        "bool" => "a boolean".into(),
        "()" => "nothing".into(),
        "Fn" => "a function".into(),
        "array" => "an array".into(),
        "char" => "a character".into(),
        "Node" => "a node".into(),
        "Material" => "a material".into(),
        "Vec3" => "a vector (vec3)".into(),
        "Rgb" => "a colour (rgb)".into(),
        other => format!("a {other}"),
    }
}

/// How function `name` is called, each form: `sphere(#{ .. })`, or for a method
/// `node.look_at(vec3(..))`.
pub fn calls(forms: &[&Signature]) -> String {
    let show = |f: &Signature| {
        let method = f
            .params
            .first()
            .is_some_and(|p| matches!(p.as_str(), "Node" | "Material" | "Vec3" | "Rgb"));
        let (receiver, args) = match method {
            true => (format!("{}.", written(&f.params[0])), &f.params[1..]),
            false => (String::new(), &f.params[..]),
        };
        let args: Vec<&str> = args.iter().map(|a| written(a)).collect();
        format!("{receiver}{}({})", f.name, args.join(", "))
    };
    let mut shown: Vec<String> = forms.iter().map(|f| show(f)).collect();
    shown.dedup();
    if shown.len() > 3 {
        let more = shown.len() - 3;
        shown.truncate(3);
        shown.push(format!("{more} more form{}", if more == 1 { "" } else { "s" }));
    }
    shown.join(" or ")
}

/// The message for a call Rhai found no function for: `signature` is Rhai's, the name then
/// the given types, `sphree (map)`. Says the closest known name and how it is called, or,
/// when the name is known, what it takes.
pub fn unknown_call(signature: &str, catalogue: &Catalogue) -> String {
    let (name, args) = match signature.split_once(" (") {
        Some((name, args)) => (name, args.trim_end_matches(')')),
        None => (signature, ""),
    };
    let args: Vec<&str> = args.split(", ").filter(|a| !a.is_empty()).collect();
    let given_args: Vec<String> = args.iter().map(|a| given(a)).collect();
    let receiver = args
        .first()
        .map(|a| plain(a))
        .filter(|a| matches!(*a, "Node" | "Material" | "Vec3" | "Rgb"));
    // A method call's receiver is its first argument: look among that type's methods first.
    let methods = receiver.map_or_else(Vec::new, |ty| catalogue.methods_of(ty));
    let closest = suggestion(name, &methods).filter(|m| *m != name);
    let forms = catalogue.forms(name);
    if !forms.is_empty() {
        let method = closest.map_or_else(String::new, |known| {
            format!("; did you mean `{known}`? it is called {}", calls(&catalogue.forms(known)))
        });
        return format!(
            "`{name}` cannot take ({}): it is called {}{method}",
            given_args.join(", "),
            calls(&forms)
        );
    }
    let closest = closest
        .or_else(|| suggestion(name, &catalogue.our_function_names()))
        .or_else(|| suggestion(name, &catalogue.function_names()));
    // `light(..)` for `point_light(..)`: the known names that have the name as a part.
    let containing: Vec<&str> = catalogue
        .our_function_names()
        .into_iter()
        .filter(|known| name.len() >= 3 && known.split('_').any(|part| part == name))
        .collect();
    let what = match receiver {
        Some(ty) => {
            format!("{} has no method `{name}`, and there is no function `{name}`", given(ty))
        }
        None => format!("there is no function `{name}`"),
    };
    match closest {
        Some(known) => {
            format!(
                "{what} (did you mean `{known}`? it is called {})",
                calls(&catalogue.forms(known))
            )
        }
        None if !containing.is_empty() && containing.len() <= 4 => format!(
            "{what} (did you mean {}?)",
            containing.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(" or ")
        ),
        None => format!(
            "{what} taking ({}); footlight's functions are in docs/scripting.md",
            given_args.join(", ")
        ),
    }
}

/// The message for a property Rhai found no getter or setter for (its `ErrorDotExpr`
/// text), or `None` for another dot error.
pub fn unknown_property(text: &str, catalogue: &Catalogue) -> Option<String> {
    let quoted = |after: &str| -> Option<String> {
        let start = text.find(after)? + after.len();
        let end = text[start..].find('\'')? + start;
        Some(text[start..end].to_string())
    };
    let set = text.starts_with("No writable property");
    if !set && !text.starts_with("Unknown property") {
        return None;
    }
    let prop = quoted("property '")?;
    let ty = quoted("for type '")?;
    let props = catalogue.properties(&ty, set);
    if let Some((_, takes)) = props.iter().find(|(p, _)| *p == prop) {
        // The property exists: the value was of a type its setter does not take.
        let value = quoted("to handle '").unwrap_or_default();
        return Some(format!(
            "`{prop}` of {} takes {}, not {}",
            given(&ty),
            given(takes),
            given(&value)
        ));
    }
    let mut names: Vec<&str> = props.iter().map(|(p, _)| *p).collect();
    names.dedup();
    let verb = if set { "set" } else { "read" };
    let what = format!("{} has no property `{prop}` to {verb}", given(&ty));
    if suggestion(&prop, &names).is_none() && names.len() <= 4 {
        // A vector's or a colour's few: name them all as the answer.
        let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        let (last, rest) = quoted.split_last()?;
        return Some(format!("{what} (did you mean one of {} or {last}?)", rest.join(", ")));
    }
    Some(format!("{what}{}; its properties are: {}", did_you_mean(&prop, &names), names.join(", ")))
}

/// The names a script declares (`let`, `const`, `fn` and its parameters), for a variable
/// the compiler does not know.
pub fn declared_names(source: &str) -> Vec<&str> {
    let mut names = Vec::new();
    let words: Vec<&str> = source
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect();
    for pair in words.windows(2) {
        if matches!(pair[0], "let" | "const" | "fn") {
            names.push(pair[1]);
        }
    }
    // A closure's or function's parameters: the words between `|..|` or after `fn name(`.
    for part in source.split('|').skip(1).step_by(2) {
        names.extend(part.split(',').map(str::trim).filter(|w| !w.is_empty()));
    }
    names.sort();
    names.dedup();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_or_two_letters_off_is_a_typo_and_a_different_word_is_not() {
        let known = ["sphere", "spot_light", "position", "material", "x", "y", "z"];
        assert_eq!(suggestion("sphree", &known), Some("sphere"), "a swap is one edit");
        assert_eq!(suggestion("sphre", &known), Some("sphere"));
        assert_eq!(suggestion("postion", &known), Some("position"));
        assert_eq!(suggestion("materail", &known), Some("material"));
        assert_eq!(suggestion("spotlight", &known), Some("spot_light"));
        assert_eq!(suggestion("xx", &known), Some("x"));
        assert_eq!(suggestion("teapot", &known), None);
        assert_eq!(distance("ab", "ba"), 1);
        assert_eq!(distance("kitten", "sitting"), 3);
    }

    #[test]
    fn signatures_read_as_names_and_types() {
        let s = parse_signature("look_at(_: &mut Node, _: Vec3) -> core::result::Result<(),E>");
        assert_eq!(
            s,
            Some(Signature { name: "look_at".into(), params: vec!["Node".into(), "Vec3".into()] })
        );
        let s = parse_signature("vec3(_: types::dynamic::Dynamic) -> V").unwrap();
        assert_eq!(s.params, ["Dynamic"]);
        let forms = [&s];
        assert_eq!(calls(&forms), "vec3(value)");
    }
}
