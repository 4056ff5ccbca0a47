//! Running a script: compile, run in the sandbox, and turn what Rhai reports into
//! footlight's located errors.

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;
use std::time::Instant;

use rhai::{Engine, EvalAltResult, Position};

use super::builder::{Builder, Shared};
use super::cache::AssetCache;
use super::engine::build_engine;
use super::limits::ScriptLimits;
use super::names;
use crate::error::{panic_text, LocatedError};
use crate::scene::Scene;
use crate::{Error, Result, SourceLoc};

/// A loaded scene and what loading it noticed.
pub struct LoadedScene {
    pub scene: Scene,
    pub warnings: Vec<String>,
}

/// A script that has run: its engine, compiled text and top-level variables, and what it
/// built.
pub struct Ran {
    pub engine: Engine,
    pub ast: rhai::AST,
    pub scope: rhai::Scope<'static>,
    pub builder: Shared,
}

impl Ran {
    pub fn finish(self, path: &Path) -> Result<LoadedScene> {
        let Ran { engine, ast, scope, builder } = self;
        drop((engine, ast, scope));
        let builder = Rc::try_unwrap(builder)
            .map_err(|_| {
                Error::User(format!(
                    "{}: internal: the script engine outlived the script",
                    path.display()
                ))
            })?
            .into_inner();
        let warnings = super::traps::warnings_at_end(&builder);
        Ok(LoadedScene { scene: builder.scene, warnings })
    }
}

/// footlight's own functions, methods and property accessors (`get$name`, `set$name`) as
/// the engine registers them, each with its parameters' types: what a script can call.
pub fn registered_api() -> Vec<names::Signature> {
    let builder = Rc::new(RefCell::new(Builder::new(Path::new("api.rhai"))));
    let engine = build_engine(&ScriptLimits::default(), builder);
    names::Catalogue::of(&engine).ours().to_vec()
}

/// An error of the script at `pos`, with its source line.
pub fn locate(path: &Path, source: &str, pos: Position, message: String) -> Error {
    let loc = SourceLoc::new(path, pos.line().unwrap_or(0), pos.position().unwrap_or(0));
    Error::Located(LocatedError::with_source(loc, message, source))
}

/// Compiles and runs the script. `strict` refuses undefined variables when compiling; a
/// script with `update` is compiled without it, because `update` reads the script's
/// top-level variables (its handles), which strict mode would call undefined.
/// `cache`, when given, holds the OBJ and glTF models of earlier runs ([`AssetCache`]).
pub fn run_script(
    path: &Path,
    source: &str,
    limits: &ScriptLimits,
    strict: bool,
    cache: Option<AssetCache>,
) -> Result<Ran> {
    let mut builder = Builder::new(path);
    builder.cache = cache;
    let builder = Rc::new(RefCell::new(builder));
    let mut engine = build_engine(limits, builder.clone());
    engine.set_strict_variables(strict);
    let ast = engine
        .compile(source)
        .map_err(|e| locate(path, source, e.1, parse_message(&e.0, source)))?;
    let mut scope = rhai::Scope::new();
    builder.borrow().clock.set(Instant::now());
    // Defence in depth: a panic inside Rhai or a host function is a bug, but it must reach
    // the user as an error about this script, not abort the process.
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        engine.run_ast_with_scope(&mut scope, &ast)
    }));
    let result = run.map_err(|panic| {
        Error::Internal(format!(
            "{}: a panic while running the script: {}",
            path.display(),
            panic_text(&*panic)
        ))
    })?;
    result.map_err(|e| {
        let (pos, message) = runtime_message(&e, limits, &engine, source);
        locate(path, source, pos, message)
    })?;
    Ok(Ran { engine, ast, scope, builder })
}

fn parse_message(e: &rhai::ParseErrorType, source: &str) -> String {
    use rhai::ParseErrorType as P;
    match e {
        P::VariableUndefined(name) => unknown_variable(name, source),
        P::Reserved(word) if word == "import" || word == "export" => {
            format!("`{word}` is not available: scripts cannot load other script files")
        }
        P::Reserved(word) if word == "eval" => {
            "`eval` is not available: scripts cannot run code from strings".into()
        }
        other => format!("syntax error: {other}"),
    }
}

/// A variable the script never made, with the closest name it did make (a one-letter name
/// is not guessed at: any other letter is one edit away).
fn unknown_variable(name: &str, source: &str) -> String {
    let guess = match name.chars().count() {
        1 => String::new(),
        _ => names::did_you_mean(name, &names::declared_names(source)),
    };
    format!(
        "there is no variable `{name}`{guess}; a variable is made with `let {name} = ..` \
         before it is used"
    )
}

/// The innermost error's position and a message for it; a name the engine does not know is
/// answered with the closest one it does (`names`), a variable with the closest one the
/// script (`source`) makes.
pub fn runtime_message(
    e: &EvalAltResult,
    limits: &ScriptLimits,
    engine: &Engine,
    source: &str,
) -> (Position, String) {
    let inner = e.unwrap_inner();
    let pos = if inner.position().is_none() { e.position() } else { inner.position() };
    let message = match inner {
        EvalAltResult::ErrorRuntime(value, _) => value.to_string(),
        EvalAltResult::ErrorTooManyOperations(_) => format!(
            "the script ran more than {} operations and was stopped; does it loop forever? \
             (raise the limit with --script-max-operations)",
            limits.max_operations
        ),
        EvalAltResult::ErrorTerminated(_, _) => format!(
            "the script ran longer than {:.1} s and was stopped; does it loop forever? \
             (raise the limit with --script-timeout)",
            limits.timeout.as_secs_f64()
        ),
        EvalAltResult::ErrorStackOverflow(_) => format!(
            "function calls nested deeper than {} levels (endless recursion?)",
            limits.max_call_levels
        ),
        EvalAltResult::ErrorDataTooLarge(what, _) => format!(
            "{what} went beyond the sandbox's limit (strings {} bytes, arrays {} items, \
             maps {} entries; raise it with --script-max-size)",
            limits.max_string_size, limits.max_array_size, limits.max_map_size
        ),
        EvalAltResult::ErrorVariableNotFound(name, _) => unknown_variable(name, source),
        EvalAltResult::ErrorFunctionNotFound(sig, _) if sig.starts_with("eval") => {
            "`eval` is not available: scripts cannot run code from strings".into()
        }
        EvalAltResult::ErrorFunctionNotFound(sig, _) => {
            names::unknown_call(sig, &names::Catalogue::of(engine))
        }
        EvalAltResult::ErrorDotExpr(text, _) => {
            names::unknown_property(text, &names::Catalogue::of(engine))
                .unwrap_or_else(|| rhai_words(inner))
        }
        other => rhai_words(other),
    };
    (pos, message)
}

/// Rhai's own message for an error, without the " (line L, position C)" it appends (the
/// location is printed separately).
fn rhai_words(e: &EvalAltResult) -> String {
    let text = e.to_string();
    match text.rfind(" (line ") {
        Some(i) if text.ends_with(')') => text[..i].to_string(),
        _ => text,
    }
}
