//! The files a watch depends on, and the file watcher that tells when they change.
//!
//! Editors save in three ways: in place, by truncating and writing again (so the file is
//! empty for a moment), and by writing a temporary file and renaming it over the original
//! (vim, many IDEs; the original inode disappears). A watch on the file itself goes silent
//! after the first rename, so footlight watches each file's *folder* (not recursively) and
//! keeps the events whose path is one of its inputs. Whether a file really changed is
//! decided by a hash of its content, never by an event or a modification time alone.
//!
//! Events are passed on the moment they arrive (leading edge), stamped with when they did:
//! the watch loop reloads on the first and decides itself which later ones belong to the
//! same save (docs/watch.md, "Latency"). A trailing-edge debouncer would make every
//! reload wait for the quiet period first.

use std::collections::{BTreeMap, BTreeSet, HashSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Arc, RwLock};
use std::time::{Duration, Instant};

use notify::{EventKind, PollWatcher, RecommendedWatcher, RecursiveMode, Watcher};

use crate::hash::content_hash;
use crate::{Error, Result};

/// What an input is to the scene, which decides what a change to it redoes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum InputKind {
    Script,
    Shader,
    /// An OBJ mesh: reloaded on its own when its parts stay the same.
    Obj,
    /// A material's own WGSL shader: read again and its pipeline rebuilt; no script run.
    MaterialShader,
    /// A texture image: decoded again and uploaded; no script run.
    Texture,
    /// Anything else the script read (MTL libraries): the script runs again.
    Other,
}

/// One input file and what its content was when last read.
#[derive(Clone, Debug)]
struct Input {
    /// The path as footlight was given it (for messages).
    shown: PathBuf,
    kind: InputKind,
    /// The content's hash; `None` when the file could not be read (missing).
    hash: Option<u64>,
    empty: bool,
}

/// How an input looks now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Looks {
    Present,
    /// Empty: maybe an editor's truncate-then-write, half done.
    Empty,
    /// Gone: maybe an editor's delete-then-create, half done.
    Missing,
}

/// The key of a file for matching events: its folder made absolute and canonical (events
/// carry canonical paths) and its name. The file itself need not exist.
pub fn watch_key(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match (absolute.parent(), absolute.file_name()) {
        (Some(dir), Some(name)) => {
            dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf()).join(name)
        }
        _ => absolute,
    }
}

/// The set of input files and their last seen contents.
#[derive(Default)]
pub struct Inputs {
    files: BTreeMap<PathBuf, Input>,
    /// The keys, shared with the watcher's thread so it forwards only events about inputs.
    keys: Arc<RwLock<HashSet<PathBuf>>>,
}

impl Inputs {
    /// Makes `wanted` the inputs. Files already known keep their last seen content; new
    /// ones are read now, so a change is measured from this moment.
    pub fn set(&mut self, wanted: &[(PathBuf, InputKind)]) {
        let mut files = BTreeMap::new();
        for (path, kind) in wanted {
            let key = watch_key(path);
            let input = match self.files.remove(&key) {
                Some(known) => Input { kind: (*kind).min(known.kind), ..known },
                None => {
                    let (hash, empty) = read_hash(&key);
                    Input { shown: path.clone(), kind: *kind, hash, empty }
                }
            };
            files
                .entry(key)
                .and_modify(|i: &mut Input| i.kind = i.kind.min(*kind))
                .or_insert(input);
        }
        self.files = files;
        if let Ok(mut keys) = self.keys.write() {
            *keys = self.files.keys().cloned().collect();
        }
    }

    /// The folders to watch.
    pub fn folders(&self) -> BTreeSet<PathBuf> {
        self.files.keys().filter_map(|k| k.parent().map(Path::to_path_buf)).collect()
    }

    pub fn shown(&self) -> Vec<PathBuf> {
        self.files.values().map(|i| i.shown.clone()).collect()
    }

    /// The current hashes of the inputs at `keys`, without remembering them.
    pub fn snapshot(&self, keys: &BTreeSet<PathBuf>) -> BTreeMap<PathBuf, Option<u64>> {
        keys.iter().filter_map(|k| Some((k.clone(), self.files.get(k)?.hash))).collect()
    }

    /// Reads the inputs at `keys` again and remembers what they hold now; says how each
    /// looks.
    pub fn reread(&mut self, keys: &BTreeSet<PathBuf>) -> Vec<(PathBuf, Looks)> {
        let mut looks = Vec::new();
        for key in keys {
            if let Some(input) = self.files.get_mut(key) {
                let (hash, empty) = read_hash(key);
                input.hash = hash;
                input.empty = empty;
                let now = match (hash, empty) {
                    (None, _) => Looks::Missing,
                    (Some(_), true) => Looks::Empty,
                    _ => Looks::Present,
                };
                looks.push((key.clone(), now));
            }
        }
        looks
    }

    /// Remembers `bytes` as what the input at `path` holds: the text a reload read and
    /// used. The hash taken when the event came may be older (the editor still writing),
    /// and a change is measured from what was used, not from that.
    pub fn saw(&mut self, path: &Path, bytes: &[u8]) {
        self.saw_hash(path, content_hash(bytes));
        if let Some(input) = self.files.get_mut(&watch_key(path)) {
            input.empty = bytes.is_empty();
        }
    }

    /// [`Inputs::saw`] with the hash of the bytes already taken.
    pub fn saw_hash(&mut self, path: &Path, hash: u64) {
        if let Some(input) = self.files.get_mut(&watch_key(path)) {
            input.hash = Some(hash);
        }
    }

    /// The inputs whose content differs from `before`, with their kind and shown path.
    pub fn changed_since(
        &self,
        before: &BTreeMap<PathBuf, Option<u64>>,
    ) -> Vec<(PathBuf, InputKind, PathBuf)> {
        before
            .iter()
            .filter_map(|(key, old)| {
                let input = self.files.get(key)?;
                (input.hash != *old).then(|| (key.clone(), input.kind, input.shown.clone()))
            })
            .collect()
    }

    /// Whether any input's content on disk differs from what was last read: an event
    /// that comes during a reload may be the rest of the save being applied (an editor's
    /// second write of the same bytes, a close), which is no reason to stop.
    pub fn differ_on_disk(&self) -> bool {
        self.files.iter().any(|(key, input)| read_hash(key).0 != input.hash)
    }

    /// [`Inputs::differ_on_disk`] for the inputs at `keys` only (those an event named).
    pub fn any_differs_on_disk(&self, keys: &[PathBuf]) -> bool {
        keys.iter().any(|k| self.files.get(k).is_some_and(|i| read_hash(k).0 != i.hash))
    }

    pub fn shared_keys(&self) -> Arc<RwLock<HashSet<PathBuf>>> {
        self.keys.clone()
    }
}

fn read_hash(path: &Path) -> (Option<u64>, bool) {
    match crate::hash::file_hash(path) {
        Ok((hash, len)) => (Some(hash), len == 0),
        Err(_) => (None, false),
    }
}

/// What the watcher's thread tells the watch loop.
#[derive(Debug)]
pub enum Message {
    /// These inputs were touched (created, written, renamed, removed), at this moment.
    Touched(Vec<PathBuf>, Instant),
    /// The watcher reported a problem.
    WatchError(String),
    /// Ctrl-C.
    Stop,
}

enum Backend {
    Native(RecommendedWatcher),
    Poll(PollWatcher),
}

impl Backend {
    fn watcher(&mut self) -> &mut dyn Watcher {
        match self {
            Backend::Native(w) => w,
            Backend::Poll(w) => w,
        }
    }
}

/// A watch on the inputs' folders.
pub struct FileWatcher {
    backend: Backend,
    watched: BTreeSet<PathBuf>,
    sender: Sender<Message>,
    keys: Arc<RwLock<HashSet<PathBuf>>>,
    /// Set as soon as an input is touched, so a long render can stop early for it.
    touched: Arc<AtomicBool>,
}

/// How often the polling watcher looks at the files.
const POLL_INTERVAL: Duration = Duration::from_millis(100);

impl FileWatcher {
    /// A watcher sending [`Message`]s to `sender`; `poll` uses polling instead of the OS's
    /// file events (network file systems, some containers and VMs).
    pub fn new(
        poll: bool,
        sender: Sender<Message>,
        keys: Arc<RwLock<HashSet<PathBuf>>>,
        touched: Arc<AtomicBool>,
    ) -> Result<Self> {
        // inotify reports closes; the polling watcher sees contents, not writers.
        let native_closes = cfg!(target_os = "linux");
        let handler =
            self::handler(sender.clone(), keys.clone(), touched.clone(), native_closes && !poll);
        let backend = if poll {
            Backend::Poll(poll_watcher(handler)?)
        } else {
            match RecommendedWatcher::new(handler, notify::Config::default()) {
                Ok(w) => Backend::Native(w),
                Err(e) => {
                    eprintln!(
                        "warning: the OS file watcher could not start ({}); polling the files \
                         every {} ms instead",
                        describe_notify_error(&e),
                        POLL_INTERVAL.as_millis()
                    );
                    let handler =
                        self::handler(sender.clone(), keys.clone(), touched.clone(), false);
                    Backend::Poll(poll_watcher(handler)?)
                }
            }
        };
        Ok(Self { backend, watched: BTreeSet::new(), sender, keys, touched })
    }

    pub fn is_polling(&self) -> bool {
        matches!(self.backend, Backend::Poll(_))
    }

    /// Watches exactly `folders`: starts on new ones, stops on ones no longer needed. When
    /// the OS runs out of watches, says which setting to raise and falls back to polling.
    pub fn watch(&mut self, folders: &BTreeSet<PathBuf>) -> Result<()> {
        for gone in self.watched.difference(folders).cloned().collect::<Vec<_>>() {
            let _ = self.backend.watcher().unwatch(&gone);
            self.watched.remove(&gone);
        }
        for folder in folders.difference(&self.watched.clone()) {
            let result = self.backend.watcher().watch(folder, RecursiveMode::NonRecursive);
            match result {
                Ok(()) => {
                    self.watched.insert(folder.clone());
                }
                Err(e)
                    if matches!(e.kind, notify::ErrorKind::MaxFilesWatch) && !self.is_polling() =>
                {
                    eprintln!(
                        "warning: {}; polling the files every {} ms instead",
                        describe_notify_error(&e),
                        POLL_INTERVAL.as_millis()
                    );
                    self.fall_back_to_polling()?;
                    return self.watch(folders);
                }
                Err(e) => {
                    return Err(Error::User(format!(
                        "cannot watch {}: {}",
                        folder.display(),
                        describe_notify_error(&e)
                    )))
                }
            }
        }
        Ok(())
    }

    fn fall_back_to_polling(&mut self) -> Result<()> {
        let handler = handler(self.sender.clone(), self.keys.clone(), self.touched.clone(), false);
        self.backend = Backend::Poll(poll_watcher(handler)?);
        self.watched.clear();
        Ok(())
    }
}

/// The polling watcher: looks at the files every [`POLL_INTERVAL`], comparing contents.
fn poll_watcher(handler: impl notify::EventHandler) -> Result<PollWatcher> {
    let config =
        notify::Config::default().with_poll_interval(POLL_INTERVAL).with_compare_contents(true);
    PollWatcher::new(handler, config)
        .map_err(|e| Error::User(format!("cannot start the polling file watcher: {e}")))
}

/// The watcher thread's handler: passes on the events that touch an input. Reading a
/// file is an event too, so access events are dropped (footlight would wake itself up),
/// except a writer's close. Where the OS reports that close (inotify: Linux), a write is
/// taken at the close rather than at each write call: a save is whole by then, so the
/// leading edge does not read an editor's file half-written, and an `O_TRUNC` is not an
/// empty file seen. Elsewhere (other OSs, polling) each write is the event.
fn handler(
    sender: Sender<Message>,
    keys: Arc<RwLock<HashSet<PathBuf>>>,
    touched: Arc<AtomicBool>,
    closes: bool,
) -> impl FnMut(notify::Result<notify::Event>) + Send + 'static {
    move |result: notify::Result<notify::Event>| match result {
        Ok(event) => {
            if !counts(&event.kind, closes) {
                return;
            }
            let Ok(keys) = keys.read() else { return };
            let paths: Vec<PathBuf> =
                event.paths.iter().filter(|p| keys.contains(*p)).cloned().collect();
            if !paths.is_empty() {
                touched.store(true, Ordering::SeqCst);
                let _ = sender.send(Message::Touched(paths, Instant::now()));
            }
        }
        Err(error) => {
            let _ = sender.send(Message::WatchError(describe_notify_error(&error)));
        }
    }
}

/// Whether an event of `kind` may change an input's content; `closes`: the OS reports a
/// writer's close, which then stands for its writes.
fn counts(kind: &EventKind, closes: bool) -> bool {
    use notify::event::{AccessKind, AccessMode, ModifyKind};
    match kind {
        EventKind::Access(AccessKind::Close(AccessMode::Write)) => true,
        EventKind::Access(_) => false,
        EventKind::Modify(ModifyKind::Data(_) | ModifyKind::Metadata(_) | ModifyKind::Any) => {
            !closes
        }
        _ => true,
    }
}

fn describe_notify_error(e: &notify::Error) -> String {
    match &e.kind {
        notify::ErrorKind::MaxFilesWatch => "the OS limit on watched folders is reached; raise \
             it with `sudo sysctl fs.inotify.max_user_watches=524288` (and \
             fs.inotify.max_user_instances), or use --poll"
            .into(),
        _ => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_known_by_its_canonical_folder_and_name_even_when_missing() {
        let dir = tempfile::tempdir().unwrap();
        let canonical = dir.path().canonicalize().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        let odd = dir.path().join("sub").join("..").join("scene.rhai");
        assert_eq!(watch_key(&odd), canonical.join("scene.rhai"));
    }

    #[test]
    fn changes_are_content_changes_not_writes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.rhai");
        std::fs::write(&path, "plane(#{});").unwrap();
        let mut inputs = Inputs::default();
        inputs.set(&[(path.clone(), InputKind::Script)]);
        let keys: BTreeSet<_> = [watch_key(&path)].into();

        let before = inputs.snapshot(&keys);
        std::fs::write(&path, "plane(#{});").unwrap();
        assert_eq!(inputs.reread(&keys), vec![(watch_key(&path), Looks::Present)]);
        assert!(inputs.changed_since(&before).is_empty(), "same bytes rewritten");

        std::fs::write(&path, "").unwrap();
        assert_eq!(inputs.reread(&keys)[0].1, Looks::Empty);
        std::fs::write(&path, "cube(#{});").unwrap();
        inputs.reread(&keys);
        let changed = inputs.changed_since(&before);
        assert_eq!(changed.len(), 1);
        assert_eq!(changed[0].1, InputKind::Script);

        std::fs::remove_file(&path).unwrap();
        assert_eq!(inputs.reread(&keys)[0].1, Looks::Missing);
    }

    /// The editor's second half lands between the event's read and the reload's: the
    /// reload used the whole file, so the whole file is what a later event is measured
    /// against (the race that once gave a save two reloads under load).
    #[test]
    fn what_a_reload_used_is_what_changes_are_measured_from() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.rhai");
        std::fs::write(&path, "plane(#{").unwrap();
        let mut inputs = Inputs::default();
        inputs.set(&[(path.clone(), InputKind::Script)]);
        let keys: BTreeSet<_> = [watch_key(&path)].into();

        // The event's read saw the first half; the reload then read the whole save.
        inputs.reread(&keys);
        std::fs::write(&path, "plane(#{});").unwrap();
        assert!(inputs.differ_on_disk(), "the disk holds more than the event's read");
        inputs.saw(&path, b"plane(#{});");
        assert!(!inputs.differ_on_disk(), "the close that follows is no newer change");
        let before = inputs.snapshot(&keys);
        inputs.reread(&keys);
        assert!(inputs.changed_since(&before).is_empty());

        // Written after the reload read it: a change.
        std::fs::write(&path, "cube(#{});").unwrap();
        assert!(inputs.differ_on_disk());
        assert!(inputs.any_differs_on_disk(&[watch_key(&path)]));
        inputs.saw_hash(&path, content_hash(b"cube(#{});"));
        assert!(!inputs.differ_on_disk());
    }

    /// Where closes are reported, a write counts at its close; elsewhere at each write.
    /// Reads never count, renames, creations and removals always do.
    #[test]
    fn which_events_count_as_a_possible_change() {
        use notify::event::{
            AccessKind, AccessMode, CreateKind, DataChange, ModifyKind, RemoveKind, RenameMode,
        };
        let close_write = EventKind::Access(AccessKind::Close(AccessMode::Write));
        let write = EventKind::Modify(ModifyKind::Data(DataChange::Any));
        let reads = [
            EventKind::Access(AccessKind::Open(AccessMode::Any)),
            EventKind::Access(AccessKind::Close(AccessMode::Read)),
            EventKind::Access(AccessKind::Read),
        ];
        let always = [
            EventKind::Modify(ModifyKind::Name(RenameMode::To)),
            EventKind::Create(CreateKind::File),
            EventKind::Remove(RemoveKind::File),
        ];
        for closes in [true, false] {
            assert!(counts(&close_write, closes));
            assert_eq!(counts(&write, closes), !closes);
            assert!(reads.iter().all(|k| !counts(k, closes)), "{closes}");
            assert!(always.iter().all(|k| counts(k, closes)), "{closes}");
        }
    }

    #[test]
    fn a_file_used_two_ways_keeps_the_kind_that_redoes_most() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.obj");
        std::fs::write(&path, "").unwrap();
        let mut inputs = Inputs::default();
        inputs.set(&[(path.clone(), InputKind::Obj), (path.clone(), InputKind::Script)]);
        let before = inputs.snapshot(&[watch_key(&path)].into());
        std::fs::write(&path, "x").unwrap();
        inputs.reread(&[watch_key(&path)].into());
        assert_eq!(inputs.changed_since(&before)[0].1, InputKind::Script);
        assert_eq!(inputs.folders().len(), 1);
    }
}
