//! Shared fixtures for the integration tests: a temporary project folder, and the GPU.
#![allow(dead_code)]

pub mod browser;
pub mod peak;

use std::io::Write;
use std::path::{Path, PathBuf};

use footlight::image::ImageF32;
use footlight::render::{BackendChoice, GpuContext, GpuRenderer, ShaderSource};
use footlight::scene::Scene;
use footlight::script::{load_scene_from_source, ScriptLimits};

/// A temporary project folder (it holds a `footlight.toml`, so paths are confined to it).
pub struct TestProject {
    dir: tempfile::TempDir,
}

impl TestProject {
    pub fn new() -> Self {
        let dir = tempfile::tempdir().expect("temporary folder");
        std::fs::write(dir.path().join("footlight.toml"), "").unwrap();
        Self { dir }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    pub fn root(&self) -> &Path {
        self.dir.path()
    }

    /// Writes `text` to `name` (folders are made) and returns its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.path(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).unwrap();
        }
        std::fs::write(&path, text).unwrap();
        path
    }

    /// The error a script gets, as (line, column, whole message); fails the test if the
    /// script loads, has no position, or panics.
    pub fn script_error(&self, source: &str, limits: &ScriptLimits) -> (usize, usize, String) {
        let path = self.write("scene.rhai", source);
        let result = std::panic::catch_unwind(|| load_scene_from_source(&path, source, limits));
        match result {
            Err(_) => panic!("loading panicked:\n{source}"),
            Ok(Ok(_)) => panic!("the script should fail:\n{source}"),
            Ok(Err(e)) => {
                let loc = e.location().cloned().unwrap_or_else(|| panic!("no location: {e}"));
                assert!(loc.file.ends_with("scene.rhai"), "{loc}");
                (loc.line, loc.column, e.to_string())
            }
        }
    }

    pub fn load(&self, name: &str, text: &str) -> footlight::Result<Scene> {
        let path = self.write(name, text);
        load_scene_from_source(&path, text, &ScriptLimits::default()).map(|l| l.scene)
    }
}

/// Runs the footlight binary in `dir`, with extra environment variables. `RUST_BACKTRACE`
/// is unset (unless `env` sets it), so the messages are those a user sees by default.
pub fn run_footlight(args: &[&str], dir: &Path, env: &[(&str, &str)]) -> std::process::Output {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"));
    command.args(args).current_dir(dir).env_remove("RUST_BACKTRACE");
    for (key, value) in env {
        command.env(key, value);
    }
    command.output().expect("footlight runs")
}

/// A finished run's stderr, as text.
pub fn stderr_of(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The seed of the property tests: fixed (2026) so CI is deterministic;
/// `PROPTEST_RNG_SEED=random` (or a number) explores.
pub fn proptest_seed() -> proptest::test_runner::RngSeed {
    match std::env::var("PROPTEST_RNG_SEED").as_deref() {
        Ok("random") => proptest::test_runner::RngSeed::Random,
        Ok(n) => proptest::test_runner::RngSeed::Fixed(n.parse().unwrap_or(2026)),
        Err(_) => proptest::test_runner::RngSeed::Fixed(2026),
    }
}

/// The backends the GPU tests run on: `FOOTLIGHT_TEST_BACKEND`, a comma-separated list of
/// vulkan, metal, dx12, gl and auto (default auto: the one `--backend auto` picks). CI gives
/// `vulkan,gl`: every GPU test runs on both in one run, sharing the build, the tests that
/// need no GPU, and each test's own work that does not depend on the backend.
pub fn test_backends() -> Vec<BackendChoice> {
    let list = std::env::var("FOOTLIGHT_TEST_BACKEND").unwrap_or_default();
    let backends: Vec<BackendChoice> = list
        .split(',')
        .filter_map(|name| match name.trim() {
            "" => None,
            other => Some(
                BackendChoice::ALL
                    .into_iter()
                    .find(|c| c.name() == other && *c != BackendChoice::Cpu)
                    .unwrap_or_else(|| {
                        panic!(
                            "FOOTLIGHT_TEST_BACKEND: `{other}` is not vulkan, metal, dx12, gl \
                             or auto"
                        )
                    }),
            ),
        })
        .collect();
    if backends.is_empty() {
        vec![BackendChoice::Auto]
    } else {
        backends
    }
}

thread_local! {
    /// The backend the test on this thread is running on ([`on_each_gpu`]).
    static CURRENT: std::cell::Cell<Option<BackendChoice>> = const { std::cell::Cell::new(None) };
}

/// The backend of the GPU test running on this thread (inside [`on_each_gpu`]), else the
/// first of [`test_backends`]: what `--backend` is given when a test runs the binary.
pub fn test_backend() -> BackendChoice {
    CURRENT.with(|c| c.get()).unwrap_or_else(|| test_backends()[0])
}

/// Runs `body` once on each backend of [`test_backends`], with a GPU context of it (and
/// [`test_backend`] saying which). Without an adapter for one: in CI (`CI` set) the test
/// fails; on a developer's machine it says loudly that it was not run there.
pub fn on_each_gpu(test: &str, mut body: impl FnMut(GpuContext)) {
    for backend in test_backends() {
        let ctx = match GpuContext::new(backend) {
            Ok(ctx) => ctx,
            Err(e) => {
                not_run::<()>(test, &format!("no GPU adapter for {} ({e})", backend.name()));
                continue;
            }
        };
        // Shown with the test's output when it fails: which backend it failed on.
        eprintln!("{test}: on {} ({})", backend.name(), ctx.describe());
        CURRENT.with(|c| c.set(Some(backend)));
        let _reset = ResetCurrent;
        body(ctx);
    }
}

/// Clears the thread's current backend when [`on_each_gpu`]'s body ends, or panics.
struct ResetCurrent;

impl Drop for ResetCurrent {
    fn drop(&mut self) {
        CURRENT.with(|c| c.set(None));
    }
}

/// A GPU context on each backend of [`test_backends`] that has an adapter, for a test
/// that keeps them (property tests, which would otherwise open devices case by case).
/// Without an adapter for one: a failure in CI, else a loud note.
pub fn gpus(test: &str) -> Vec<GpuContext> {
    let open = |backend: BackendChoice| match GpuContext::new(backend) {
        Ok(ctx) => Some(ctx),
        Err(e) => not_run(test, &format!("no GPU adapter for {} ({e})", backend.name())),
    };
    test_backends().into_iter().filter_map(open).collect()
}

/// Renders frame `index` of a scene on the GPU, in linear float.
pub fn render_frame(ctx: GpuContext, scene: &Scene, index: u32) -> ImageF32 {
    let mut renderer =
        GpuRenderer::new(ctx, scene, &ShaderSource::builtin()).expect("renderer for the scene");
    let frame = scene.frame(index).expect("frame state");
    renderer.render(scene, &frame).expect("rendered frame")
}

/// Where the third-party test models live (../shared/assets/ext from the repository).
/// `None`, with a loud note, when that folder is absent (a user's clone has none).
pub fn external_assets(test: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/assets/ext");
    if dir.is_dir() {
        return Some(dir);
    }
    not_run(test, "../shared/assets/ext (third-party OBJ models) is absent")
}

/// A test that cannot run here: a failure in CI (`CI` set); elsewhere a loud note on the
/// real stderr (which the test harness does not capture), and `None`.
pub fn not_run<T>(test: &str, why: &str) -> Option<T> {
    if std::env::var_os("CI").is_some() {
        panic!("{test}: {why}; in CI that is a failure");
    }
    let _ = writeln!(std::io::stderr(), "\n*** TEST NOT RUN: {test}: {why} ***\n");
    None
}

/// The small lit scene the watch and preview tests edit: a red sphere under a point light.
pub const SMALL_SCENE: &str = r#"
settings(#{ width: 64, height: 48, background: rgb(0.1, 0.1, 0.1) });
camera(#{ position: vec3(0, 0, 4), target: vec3(0, 0, 0), fov: 50 });
sphere(#{ radius: 1, material: material(#{ diffuse: rgb(0.8, 0.3, 0.2) }) });
point_light(#{ position: vec3(2, 2, 3) });
"#;

/// Chromium for the browser tests: /usr/bin/chromium (Debian package chromium). `None`,
/// loudly (a failure in CI), when it is absent.
pub fn chromium(test: &str) -> Option<&'static str> {
    let path = "/usr/bin/chromium";
    if Path::new(path).exists() {
        return Some(path);
    }
    not_run(test, "/usr/bin/chromium (Debian package chromium) is absent")
}

/// Headless Chromium with a profile of its own in `profile` and nothing that reaches out
/// to the network by itself; the caller adds what to do (`--dump-dom URL`, a debugging
/// port).
pub fn headless_chromium(path: &str, profile: &Path) -> std::process::Command {
    let mut command = std::process::Command::new(path);
    command
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
        ])
        .arg(format!("--user-data-dir={}", profile.display()));
    command
}

/// A footlight child process whose stderr is collected line by line on a thread, killed
/// when dropped (so a test that fails half-way leaves no process behind).
pub struct ChildLog {
    pub child: std::process::Child,
    lines: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
}

impl ChildLog {
    /// Starts `footlight <args>` in `dir`, stdin and stdout closed.
    pub fn footlight(dir: &Path, args: &[&str]) -> ChildLog {
        use std::io::BufRead;
        use std::process::Stdio;
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"))
            .args(args)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("footlight starts");
        let lines = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let stderr = child.stderr.take().expect("piped stderr");
        let sink = lines.clone();
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stderr).lines().map_while(Result::ok) {
                sink.lock().unwrap().push(line);
            }
        });
        ChildLog { child, lines }
    }

    /// Everything printed on stderr so far.
    pub fn text(&self) -> String {
        self.lines.lock().unwrap().join("\n")
    }

    pub fn lines(&self) -> Vec<String> {
        self.lines.lock().unwrap().clone()
    }

    /// Waits until `done` holds for everything printed so far and returns that text; fails
    /// the test after `deadline`, or at once if the process ends first.
    pub fn wait_for(
        &mut self,
        what: &str,
        deadline: std::time::Duration,
        done: impl Fn(&str) -> bool,
    ) -> String {
        let start = std::time::Instant::now();
        loop {
            let text = self.text();
            if done(&text) {
                return text;
            }
            if let Some(status) = self.child.try_wait().expect("try_wait") {
                panic!("footlight ended ({status}) before {what}; stderr:\n{text}");
            }
            assert!(start.elapsed() < deadline, "timed out waiting for {what}; stderr:\n{text}");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    }
}

impl Drop for ChildLog {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The largest difference of any colour channel between two images of the same size.
pub fn largest_difference(a: &ImageF32, b: &ImageF32) -> f32 {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs()))
        .fold(0.0f32, f32::max)
}

/// The Khronos glTF sample models (../shared/assets/gltf from the repository). `None`,
/// with a loud note, when that folder is absent (a user's clone has none).
pub fn gltf_samples(test: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/assets/gltf");
    if dir.is_dir() {
        return Some(dir);
    }
    not_run(test, "../shared/assets/gltf (the Khronos glTF sample models) is absent")
}

/// Copies folder `from` (recursively) to `to`.
pub fn copy_folder(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_folder(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// The mesh of every object of `scene`, in node order.
pub fn object_meshes(scene: &Scene) -> Vec<usize> {
    scene
        .nodes
        .iter()
        .filter_map(|n| match n.kind {
            footlight::scene::NodeKind::Object { mesh, .. } => Some(mesh),
            _ => None,
        })
        .collect()
}

/// ffmpeg and ffprobe for the video tests (Debian package ffmpeg). `None`, loudly (a
/// failure in CI), when either is absent.
pub fn ffmpeg(test: &str) -> Option<()> {
    let runs = |p: &str| {
        std::process::Command::new(p)
            .arg("-version")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    if runs("ffmpeg") && runs("ffprobe") {
        return Some(());
    }
    not_run(test, "ffmpeg or ffprobe (Debian package ffmpeg) is absent")
}

/// A raw HTTP/1.1 request: (status, headers in lower case, body).
pub fn http(
    addr: &str,
    method: &str,
    path: &str,
    deadline: std::time::Duration,
) -> (u16, String, Vec<u8>) {
    use std::io::Read;
    let mut stream = std::net::TcpStream::connect(addr).expect("connects");
    stream.set_read_timeout(Some(deadline)).unwrap();
    write!(stream, "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n")
        .unwrap();
    // Read to the end of the body: Content-Length when given (a server may keep the
    // connection open despite `Connection: close`), else to the end of the stream.
    let mut bytes = Vec::new();
    let mut chunk = [0u8; 8192];
    loop {
        if let Some(split) = bytes.windows(4).position(|w| w == b"\r\n\r\n") {
            let head = String::from_utf8_lossy(&bytes[..split]).to_lowercase();
            let length = head
                .lines()
                .find_map(|l| l.strip_prefix("content-length:"))
                .and_then(|v| v.trim().parse::<usize>().ok());
            if length.is_some_and(|n| bytes.len() >= split + 4 + n) {
                break;
            }
        }
        let n = stream.read(&mut chunk).unwrap();
        if n == 0 {
            break;
        }
        bytes.extend_from_slice(&chunk[..n]);
    }
    let split = bytes.windows(4).position(|w| w == b"\r\n\r\n").expect("a response head");
    let head = String::from_utf8_lossy(&bytes[..split]).to_lowercase();
    let status = head.split(' ').nth(1).and_then(|s| s.parse().ok()).expect("a status");
    (status, head, bytes[split + 4..].to_vec())
}

/// Each (file, message) of `cases`: `gltf("b.gltf")` of that file fails at line 1 with a
/// message that names the file and says `message`.
pub fn each_gltf_error(project: &TestProject, cases: &[(String, &str)]) {
    for (file, said) in cases {
        project.write("b.gltf", file);
        let (line, _, message) =
            project.script_error("gltf(\"b.gltf\");", &ScriptLimits::default());
        assert_eq!(line, 1);
        assert!(message.contains("b.gltf: ") && message.contains(said), "{message}");
    }
}

/// That frame 0 of `scene`, rendered on each GPU of the test's backends, matches the
/// reference's `reference` of it (`frame`) within the default tolerances; `what` names it.
pub fn each_gpu_matches_reference(
    what: &str,
    scene: &Scene,
    frame: &footlight::scene::FrameState,
    reference: &footlight::render::ReferenceImage,
) {
    on_each_gpu(what, |ctx| {
        let image = render_frame(ctx, scene, 0);
        assert_matches_reference(what, &image, reference, (scene, frame));
    });
}

/// That a GPU `image` of `frame` matches the reference's within the default tolerances;
/// the figures in the failure, named `what`.
pub fn assert_matches_reference(
    what: &str,
    image: &ImageF32,
    reference: &footlight::render::ReferenceImage,
    (scene, frame): (&Scene, &footlight::scene::FrameState),
) {
    let figures = footlight::accuracy::against_reference(image, reference, scene, frame);
    if let Err(why) = figures.check(&footlight::accuracy::Tolerances::default()) {
        panic!("{what} against the reference: {why}\n{figures}");
    }
}

/// The PNG frames of a folder: file name -> (inode, bytes), to tell a frame rewritten from
/// one left alone.
pub fn frame_files(dir: &Path) -> std::collections::BTreeMap<String, (u64, Vec<u8>)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, (std::fs::metadata(&p).unwrap().ino(), std::fs::read(&p).unwrap()))
        })
        .collect()
}
