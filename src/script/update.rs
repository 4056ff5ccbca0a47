//! `fn update(t, frame)`: procedural animation called before each frame (scripting.md,
//! "Animation").
//!
//! Rhai's engine cannot leave the thread that made it, and frames are evaluated wherever
//! the scene is (the render thread, watch, check). So a script that defines `update` runs
//! on a thread of its own, which keeps the engine and then answers one request per frame:
//! start again from the nodes the script built, call `update(t, frame)` with the script's
//! top-level variables in scope, return the nodes. Every frame starts from the same state,
//! so frames do not depend on each other or on the order they are asked for, and each call
//! gets the sandbox's limits afresh (operations, time).

use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use rhai::{CallFnOptions, Dynamic, Engine};

use super::cache::AssetCache;
use super::limits::ScriptLimits;
use super::run::{locate, run_script, runtime_message, LoadedScene, Ran};
use crate::error::panic_text;
use crate::scene::{FrameUpdate, Node};
use crate::{Error, Result};

/// Whether the script defines `update` with two parameters. A script that does not compile
/// says no here and gets its syntax error from the normal path.
pub fn defines_update(source: &str) -> bool {
    // Most scripts never mention it: they are not compiled an extra time to find out.
    if !source.contains("update") {
        return false;
    }
    Engine::new_raw()
        .compile(source)
        .is_ok_and(|ast| ast.iter_functions().any(|f| f.name == "update" && f.params.len() == 2))
}

struct Request {
    index: u32,
    time: f64,
    reply: Sender<Result<Vec<Node>>>,
}

/// The handle the scene keeps: a line to the thread that runs `update`. The thread ends
/// when the last scene holding this handle is dropped.
pub struct UpdateScript {
    script: PathBuf,
    requests: Mutex<Sender<Request>>,
}

impl std::fmt::Debug for UpdateScript {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "UpdateScript({})", self.script.display())
    }
}

impl FrameUpdate for UpdateScript {
    fn nodes_at(&self, index: u32, time: f64) -> Result<Vec<Node>> {
        let gone = || {
            Error::User(format!(
                "{}: internal: the thread running update() has stopped",
                self.script.display()
            ))
        };
        let (reply, answer) = mpsc::channel();
        self.requests
            .lock()
            .map_err(|_| gone())?
            .send(Request { index, time, reply })
            .map_err(|_| gone())?;
        answer.recv().map_err(|_| gone())?
    }
}

/// Runs the script on its own thread and returns the scene, whose `update` asks that thread
/// for each frame's nodes.
pub fn load(
    path: &Path,
    source: &str,
    limits: &ScriptLimits,
    cache: Option<AssetCache>,
) -> Result<LoadedScene> {
    let (loaded_tx, loaded_rx) = mpsc::channel();
    let (requests, requests_rx) = mpsc::channel::<Request>();
    let (thread_path, thread_source, thread_limits) =
        (path.to_path_buf(), source.to_string(), limits.clone());
    std::thread::Builder::new()
        .name("footlight-update".into())
        // Rhai evaluates recursively; give it the main thread's usual stack.
        .stack_size(8 << 20)
        .spawn(move || {
            let script = (thread_path.as_path(), thread_source.as_str(), &thread_limits);
            serve(script, cache, loaded_tx, requests_rx)
        })
        .map_err(|e| Error::User(format!("cannot start the thread for update(): {e}")))?;
    let mut loaded = loaded_rx.recv().map_err(|_| {
        Error::Internal(format!("{}: the script's thread ended early", path.display()))
    })??;
    loaded.scene.update =
        Some(Arc::new(UpdateScript { script: path.to_path_buf(), requests: Mutex::new(requests) }));
    if loaded.scene.settings.frames.is_none() && loaded.scene.last_key_time() == 0.0 {
        loaded.warnings.push(format!(
            "{}: update() is defined but settings() gives neither `frames` nor `duration`: \
             rendering one second ({} frames); set one of them to choose",
            path.display(),
            loaded.scene.frame_count()
        ));
    }
    Ok(loaded)
}

/// The thread's body: run the script, send back the scene, then answer frame requests
/// until every handle is gone.
fn serve(
    (path, source, limits): (&Path, &str, &ScriptLimits),
    cache: Option<AssetCache>,
    loaded: Sender<Result<LoadedScene>>,
    requests: Receiver<Request>,
) {
    let ran = match run_script(path, source, limits, false, cache) {
        Ok(ran) => ran,
        Err(e) => {
            let _ = loaded.send(Err(e));
            return;
        }
    };
    let (scene, warnings) = {
        let b = ran.builder.borrow();
        (b.scene.clone(), super::traps::warnings_at_end(&b))
    };
    let base = Base {
        nodes: scene.nodes.clone(),
        materials: scene.materials.clone(),
        settings: scene.settings.clone(),
        meshes: scene.meshes.len(),
    };
    if loaded.send(Ok(LoadedScene { scene, warnings })).is_err() {
        return;
    }
    for request in requests {
        let nodes = call_update(&ran, &base, path, source, limits, request.index, request.time);
        let _ = request.reply.send(nodes);
    }
}

/// What the script built, which every frame starts from.
struct Base {
    nodes: Vec<Node>,
    materials: Vec<crate::scene::Material>,
    settings: crate::scene::Settings,
    meshes: usize,
}

fn call_update(
    ran: &Ran,
    base: &Base,
    path: &Path,
    source: &str,
    limits: &ScriptLimits,
    index: u32,
    time: f64,
) -> Result<Vec<Node>> {
    {
        let mut b = ran.builder.borrow_mut();
        b.scene.nodes.clone_from(&base.nodes);
        b.scene.materials.clone_from(&base.materials);
        b.scene.settings = base.settings.clone();
        b.scene.meshes.truncate(base.meshes);
        b.updating = Some(time);
        b.clock.set(Instant::now());
    }
    // A fresh copy of the top-level variables each frame: an assignment to one inside
    // `update` must not leak into the next frame.
    let mut scope = ran.scope.clone();
    let options = CallFnOptions::new().eval_ast(false).rewind_scope(true);
    let args = (time, index as rhai::INT);
    let call = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        ran.engine.call_fn_with_options::<Dynamic>(options, &mut scope, &ran.ast, "update", args)
    }));
    let mut b = ran.builder.borrow_mut();
    b.updating = None;
    let in_frame = format!("in update(t = {time}, frame {index})");
    let result = call.map_err(|panic| {
        Error::Internal(format!("{}: a panic {in_frame}: {}", path.display(), panic_text(&*panic)))
    })?;
    let _returned = result.map_err(|e| {
        let (pos, message) = runtime_message(&e, limits, &ran.engine, source);
        // A limit stops the call with no position: point at `fn update` itself.
        let pos = if pos.is_none() { update_position(source) } else { pos };
        locate(path, source, pos, format!("{in_frame}: {message}"))
    })?;
    if let Some(new) = b.scene.nodes.get(base.nodes.len()) {
        return Err(Error::located(
            new.loc.clone(),
            format!(
                "{} made {in_frame}: objects, groups and lights are made when the script \
                 runs; make it there and set its properties in update()",
                new.name
            ),
        ));
    }
    if b.scene.settings != base.settings || b.scene.meshes.len() != base.meshes {
        return Err(Error::User(format!(
            "{}: settings() or a mesh was called {in_frame}; settings and meshes are fixed \
             when the script runs",
            path.display()
        )));
    }
    Ok(std::mem::take(&mut b.scene.nodes))
}

/// Where `fn update` is written in the script.
fn update_position(source: &str) -> rhai::Position {
    for (i, line) in source.lines().enumerate() {
        if let Some(column) = line.find("fn update") {
            return rhai::Position::new(i as u16 + 1, column as u16 + 1);
        }
    }
    rhai::Position::NONE
}
