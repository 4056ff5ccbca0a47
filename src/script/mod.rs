//! The Rhai side: one function builds the sandboxed engine, [`load_scene`] runs a script
//! and returns the scene it built. One file per API domain registers its functions.

mod animation_api;
mod light_api;
mod material_api;
mod options;
mod properties;
mod scene_api;
mod update;
pub mod values;

use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use rhai::packages::Package;
use rhai::{Dynamic, Engine, EvalAltResult, Position};

use crate::error::{panic_text, LocatedError};
use crate::numbers::{Decimal, Whole};
use crate::scene::{MaterialId, MeshId, Node, NodeId, NodeKind, Scene, Transform};
use crate::{Error, Result, SourceLoc};

/// Sandbox limits. Each is set explicitly (Rhai's own defaults differ between debug and
/// release builds) and each can be changed from the command line.
#[derive(Clone, Debug)]
pub struct ScriptLimits {
    pub max_operations: u64,
    /// Wall-clock time a script may run.
    pub timeout: Duration,
    pub max_call_levels: usize,
    pub max_expr_depth: usize,
    pub max_string_size: usize,
    pub max_array_size: usize,
    pub max_map_size: usize,
}

impl ScriptLimits {
    /// The ranges the command line accepts (0 would mean "no limit" to Rhai, so it is
    /// refused; the call depth stays well inside the script thread's stack).
    pub const OPERATIONS: Whole = Whole::new(1, 1_000_000_000_000);
    pub const TIMEOUT: Decimal = Decimal::above(0.0, 86_400.0);
    pub const CALL_DEPTH: Whole = Whole::new(1, 1000);
    pub const SIZE: Whole = Whole::new(1, 1_000_000_000);
}

impl Default for ScriptLimits {
    fn default() -> Self {
        Self {
            max_operations: 50_000_000,
            timeout: Duration::from_secs(10),
            max_call_levels: 64,
            max_expr_depth: 64,
            // Rhai checks sizes by walking the value, so a loop that grows an array costs
            // quadratic time; 65536 keeps such a runaway loop to a few seconds.
            max_string_size: 1 << 16,
            max_array_size: 1 << 16,
            max_map_size: 1 << 16,
        }
    }
}

/// A handle on a node of the scene (object, group, light or camera).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeHandle {
    pub id: NodeId,
}

/// A handle on a material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialHandle {
    pub id: MaterialId,
}

/// What the script functions share while a script runs: the scene being built.
pub struct Builder {
    pub scene: Scene,
    pub file: Arc<Path>,
    pub script_dir: PathBuf,
    /// Files that scripts may read lie inside this folder (canonical).
    pub project_root: PathBuf,
    camera_made_at: Option<SourceLoc>,
    default_material: Option<MaterialId>,
    primitive_meshes: HashMap<String, MeshId>,
    obj_files: HashMap<PathBuf, Vec<(MeshId, Option<MaterialId>)>>,
    pub warnings: Vec<String>,
    /// The frame's time while `update` runs; `None` while the script itself runs.
    pub updating: Option<f64>,
    /// When the current run (the script, or one frame's `update`) started, for the timeout.
    clock: Rc<Cell<Instant>>,
}

pub type Shared = Rc<RefCell<Builder>>;

impl Builder {
    pub fn loc(&self, pos: Position) -> SourceLoc {
        SourceLoc::new(self.file.clone(), pos.line().unwrap_or(0), pos.position().unwrap_or(0))
    }

    pub fn add_node(&mut self, name: &str, pos: Position, kind: NodeKind) -> NodeId {
        self.scene.nodes.push(Node {
            name: name.into(),
            loc: self.loc(pos),
            parent: None,
            transform: Transform::default(),
            kind,
            casts_shadows: true,
        });
        self.scene.nodes.len() - 1
    }

    /// Parents `child` to `parent`; refuses a link that would make a cycle.
    pub fn set_parent(&mut self, child: NodeId, parent: Option<NodeId>) -> Result<(), String> {
        if let Some(p) = parent {
            let mut at = Some(p);
            while let Some(n) = at {
                if n == child {
                    return Err(format!(
                        "parenting {} to {} would make a loop in the hierarchy",
                        self.describe(child),
                        self.describe(p)
                    ));
                }
                at = self.scene.nodes[n].parent;
            }
        }
        self.scene.nodes[child].parent = parent;
        Ok(())
    }

    /// "sphere (line 4)": a node as the user wrote it.
    pub fn describe(&self, id: NodeId) -> String {
        let node = &self.scene.nodes[id];
        if node.loc.line > 0 {
            format!("the {} made on line {}", node.name, node.loc.line)
        } else {
            format!("the {}", node.name)
        }
    }

    pub fn default_material(&mut self) -> MaterialId {
        *self.default_material.get_or_insert_with(|| {
            self.scene.materials.push(crate::scene::Material::default());
            self.scene.materials.len() - 1
        })
    }

    /// A primitive's mesh, shared by every primitive made with the same parameters.
    pub fn primitive_mesh(
        &mut self,
        key: String,
        curved: Option<crate::scene::Curved>,
        make: impl FnOnce() -> crate::scene::Mesh,
    ) -> MeshId {
        if let Some(&id) = self.primitive_meshes.get(&key) {
            return id;
        }
        self.scene.meshes.push(Arc::new(make()));
        let id = self.scene.meshes.len() - 1;
        self.primitive_meshes.insert(key, id);
        if let Some(curved) = curved {
            self.scene.curved.push((id, curved));
        }
        id
    }

    /// The texture in the file at `path` (canonical, checked), read once however many
    /// materials use it. The error says what is wrong with the image.
    pub fn texture(&mut self, path: &Path) -> Result<crate::scene::material::TextureId, String> {
        if let Some(i) = self.scene.textures.iter().position(|t| t.path == path) {
            return Ok(i);
        }
        let texture = crate::scene::Texture::load(path)?;
        self.scene.textures.push(texture);
        self.scene.assets.push(path.to_path_buf());
        Ok(self.scene.textures.len() - 1)
    }

    /// Whether `path` (canonical) lies inside the project folder.
    pub fn in_project(&self, path: &Path) -> bool {
        path.starts_with(&self.project_root)
    }

    /// A path from the script, relative to the script's folder, that must stay inside the
    /// project folder. Returns the canonical path of an existing file.
    pub fn resolve_path(&self, path: &str) -> Result<PathBuf, String> {
        let joined = self.script_dir.join(path);
        let canonical = joined
            .canonicalize()
            .map_err(|e| format!("cannot open `{path}` (looked for {}): {e}", joined.display()))?;
        if !canonical.starts_with(&self.project_root) {
            return Err(format!(
                "`{path}` is outside the project folder {}; scripts may only read files \
                 inside it",
                self.project_root.display()
            ));
        }
        Ok(canonical)
    }
}

/// The folder a script's files must stay in: the nearest folder above the script that
/// holds `footlight.toml`, `Cargo.toml` or `.git`, else the script's own folder.
pub fn project_root(script_dir: &Path) -> PathBuf {
    let start = script_dir.canonicalize().unwrap_or_else(|_| script_dir.to_path_buf());
    for dir in start.ancestors() {
        if ["footlight.toml", "Cargo.toml", ".git"].iter().any(|m| dir.join(m).exists()) {
            return dir.to_path_buf();
        }
    }
    start
}

/// Builds the sandboxed engine with every limit set and the scene API registered, bound to
/// `builder`. Every engine that runs a script is made here, for the binary and the tests alike;
/// [`update::defines_update`] compiles with a bare engine only to see whether a script
/// defines `update`, and runs nothing.
pub fn build_engine(limits: &ScriptLimits, builder: Shared) -> Engine {
    let mut engine = Engine::new_raw();
    engine.register_global_module(rhai::packages::StandardPackage::new().as_shared_module());
    engine.set_max_operations(limits.max_operations);
    engine.set_max_call_levels(limits.max_call_levels);
    engine.set_max_expr_depths(limits.max_expr_depth, limits.max_expr_depth);
    engine.set_max_string_size(limits.max_string_size);
    engine.set_max_array_size(limits.max_array_size);
    engine.set_max_map_size(limits.max_map_size);
    engine.set_strict_variables(true);
    // No code from strings: `eval` would run text the sandbox never parsed up front.
    engine.disable_symbol("eval");

    let clock = builder.borrow().clock.clone();
    let timeout = limits.timeout;
    engine
        .on_progress(move |_| (clock.get().elapsed() > timeout).then(|| Dynamic::from("timeout")));
    let file = builder.borrow().file.clone();
    engine.on_print(move |text| eprintln!("{}: print: {text}", file.display()));
    let file = builder.borrow().file.clone();
    engine.on_debug(move |text, _, pos| {
        eprintln!("{}:{}: debug: {text}", file.display(), pos.line().unwrap_or(0))
    });

    values::register(&mut engine);
    scene_api::register(&mut engine, &builder);
    light_api::register(&mut engine, &builder);
    material_api::register(&mut engine, &builder);
    animation_api::register(&mut engine, &builder);
    properties::register(&mut engine, &builder);
    engine
}

/// A loaded scene and what loading it noticed.
pub struct LoadedScene {
    pub scene: Scene,
    pub warnings: Vec<String>,
}

/// Runs the script at `path` and returns the scene it built.
pub fn load_scene(path: &Path, limits: &ScriptLimits) -> Result<LoadedScene> {
    let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    load_scene_from_source(path, &source, limits)
}

/// Like [`load_scene`], with the script's text already read (`path` names it in errors and
/// decides where relative paths point).
///
/// A script that defines `fn update(t, frame)` keeps its engine: it runs on a thread of its
/// own (Rhai's engine cannot move between threads) that then calls `update` for each frame
/// the scene is asked for ([`update::UpdateScript`]).
pub fn load_scene_from_source(
    path: &Path,
    source: &str,
    limits: &ScriptLimits,
) -> Result<LoadedScene> {
    if !update::defines_update(source) {
        let ran = run_script(path, source, limits, true)?;
        return ran.finish(path);
    }
    update::load(path, source, limits)
}

/// A script that has run: its engine, compiled text and top-level variables, and what it
/// built.
struct Ran {
    engine: Engine,
    ast: rhai::AST,
    scope: rhai::Scope<'static>,
    builder: Shared,
}

impl Ran {
    fn finish(self, path: &Path) -> Result<LoadedScene> {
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
        Ok(LoadedScene { scene: builder.scene, warnings: builder.warnings })
    }
}

/// An error of the script at `pos`, with its source line.
fn locate(path: &Path, source: &str, pos: Position, message: String) -> Error {
    let loc = SourceLoc::new(path, pos.line().unwrap_or(0), pos.position().unwrap_or(0));
    Error::Located(LocatedError::with_source(loc, message, source))
}

/// Compiles and runs the script. `strict` refuses undefined variables when compiling; a
/// script with `update` is compiled without it, because `update` reads the script's
/// top-level variables (its handles), which strict mode would call undefined.
fn run_script(path: &Path, source: &str, limits: &ScriptLimits, strict: bool) -> Result<Ran> {
    let file: Arc<Path> = Arc::from(path);
    let script_dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let builder = Rc::new(RefCell::new(Builder {
        scene: Scene::new(path.to_path_buf()),
        file: file.clone(),
        project_root: project_root(&script_dir),
        script_dir,
        camera_made_at: None,
        default_material: None,
        primitive_meshes: HashMap::new(),
        obj_files: HashMap::new(),
        warnings: Vec::new(),
        updating: None,
        clock: Rc::new(Cell::new(Instant::now())),
    }));
    let mut engine = build_engine(limits, builder.clone());
    engine.set_strict_variables(strict);
    let ast = engine.compile(source).map_err(|e| locate(path, source, e.1, parse_message(&e.0)))?;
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
        let (pos, message) = runtime_message(&e, limits);
        locate(path, source, pos, message)
    })?;
    Ok(Ran { engine, ast, scope, builder })
}

fn parse_message(e: &rhai::ParseErrorType) -> String {
    use rhai::ParseErrorType as P;
    match e {
        P::Reserved(word) if word == "import" || word == "export" => {
            format!("`{word}` is not available: scripts cannot load other script files")
        }
        P::Reserved(word) if word == "eval" => {
            "`eval` is not available: scripts cannot run code from strings".into()
        }
        other => format!("syntax error: {other}"),
    }
}

/// The innermost error's position and a message for it.
fn runtime_message(e: &EvalAltResult, limits: &ScriptLimits) -> (Position, String) {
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
        EvalAltResult::ErrorFunctionNotFound(sig, _) if sig.starts_with("eval") => {
            "`eval` is not available: scripts cannot run code from strings".into()
        }
        other => {
            // Rhai appends " (line L, position C)"; the location is printed separately.
            let text = other.to_string();
            match text.rfind(" (line ") {
                Some(i) if text.ends_with(')') => text[..i].to_string(),
                _ => text,
            }
        }
    };
    (pos, message)
}
