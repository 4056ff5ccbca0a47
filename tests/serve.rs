//! The browser preview (`footlight watch --serve`, `footlight serve DIR`) as a user meets
//! it: real child processes on ephemeral ports, raw HTTP requests, a real event stream, and
//! headless Chromium driven through the DevTools protocol. Every wait has a deadline and
//! every child is killed when its test ends.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::Path;
use std::process::Command;

use std::time::Duration;

use common::browser::Browser;
use common::{ChildLog, TestProject};

const DEADLINE: Duration = Duration::from_secs(60);

use common::SMALL_SCENE as SCENE;

/// A footlight child process, what it printed on stderr, and the preview's address.
struct Served {
    log: ChildLog,
    addr: String,
}

impl Served {
    fn start(dir: &Path, args: &[&str]) -> Served {
        let mut log = ChildLog::footlight(dir, args);
        let text =
            log.wait_for("the preview's address", DEADLINE, |t| t.contains("preview: http://"));
        let at = text.find("preview: http://").unwrap() + "preview: http://".len();
        let addr = text[at..].split('/').next().unwrap().to_string();
        Served { log, addr }
    }

    fn wait_for(&mut self, what: &str, done: impl Fn(&str) -> bool) -> String {
        self.log.wait_for(what, DEADLINE, done)
    }
}

/// A raw HTTP/1.1 request: (status, headers in lower case, body).
fn request(addr: &str, method: &str, path: &str) -> (u16, String, Vec<u8>) {
    common::http(addr, method, path, DEADLINE)
}

fn get(addr: &str, path: &str) -> (u16, String, Vec<u8>) {
    request(addr, "GET", path)
}

/// A project with SCENE rendered into out/.
fn rendered_project() -> TestProject {
    let project = TestProject::new();
    project.write("scene.rhai", SCENE);
    let o = Command::new(env!("CARGO_BIN_EXE_footlight"))
        .args([
            "render",
            "scene.rhai",
            "--out",
            "out",
            "-q",
            "--backend",
            common::test_backend().name(),
        ])
        .current_dir(project.root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    project
}

#[test]
fn serve_shows_a_rendered_folder_and_nothing_outside_it() {
    common::on_each_gpu("serve a folder", |_| {
        let project = rendered_project();
        project.write("secret.png", "not for the browser");
        #[cfg(unix)]
        std::os::unix::fs::symlink(project.path("secret.png"), project.path("out/link.png"))
            .unwrap();
        let served = Served::start(project.root(), &["serve", "out", "--addr", "127.0.0.1:0"]);
        let addr = &served.addr;

        let (status, head, page) = get(addr, "/");
        assert_eq!(status, 200);
        assert!(head.contains("content-type: text/html"), "{head}");
        assert!(String::from_utf8_lossy(&page).contains("footlight preview"));
        let (status, head, png) = get(addr, "/frames/frame_0000.png?v=1");
        assert_eq!(status, 200);
        assert!(head.contains("content-type: image/png"), "{head}");
        assert_eq!(png, std::fs::read(project.path("out/frame_0000.png")).unwrap());
        let (status, _, manifest) = get(addr, "/manifest.json");
        assert_eq!(status, 200);
        let manifest: serde_json::Value = serde_json::from_slice(&manifest).unwrap();
        assert_eq!(manifest["frames"][0]["file"], "frame_0000.png");
        let (status, _, list) = get(addr, "/frames.json");
        assert_eq!(status, 200);
        assert_eq!(
            serde_json::from_slice::<serde_json::Value>(&list).unwrap()["frames"][0],
            "frame_0000.png"
        );
        assert_eq!(get(addr, "/status.json").0, 404, "a render writes no status.json");

        for outside in [
            "/frames/../secret.png",
            "/frames/..%2fsecret.png",
            "/frames/%2e%2e%2fsecret.png",
            "/frames/%2E%2E%2Fsecret.png",
            "/frames/%2fetc%2fpasswd",
            "/frames//etc/passwd",
            "/../secret.png",
            "/%2e%2e/secret.png",
            "/secret.png",
            "/frames/link.png",
            "/frames/",
            "/out/",
            "/scene.rhai",
        ] {
            let (status, _, body) = get(addr, outside);
            assert_eq!(status, 404, "{outside}");
            assert!(!String::from_utf8_lossy(&body).contains("not for the browser"), "{outside}");
        }
        assert_eq!(request(addr, "POST", "/").0, 405, "read-only");
        // A page elsewhere pointing its own name at 127.0.0.1 (DNS rebinding) gets nothing.
        let mut stream = TcpStream::connect(addr.as_str()).unwrap();
        write!(
            stream,
            "GET /manifest.json HTTP/1.1\r\nHost: evil.example:80\r\nConnection: close\r\n\r\n"
        )
        .unwrap();
        let mut reply = String::new();
        stream.read_to_string(&mut reply).unwrap();
        assert!(reply.starts_with("HTTP/1.1 403"), "{reply}");
        assert_eq!(request(addr, "DELETE", "/frames/frame_0000.png").0, 405, "read-only");
        assert!(project.path("out/frame_0000.png").exists());
    });
}

#[test]
fn an_address_in_use_is_an_error_that_names_it() {
    let project = TestProject::new();
    std::fs::create_dir(project.path("out")).unwrap();
    let taken = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_footlight"))
        .args(["serve", "out", "--addr", &addr])
        .current_dir(project.root())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains(&addr) && stderr.contains("in use"), "{stderr}");
    assert!(stderr.contains("127.0.0.1:0"), "says how to get a free port: {stderr}");
}

#[test]
fn an_address_other_than_loopback_is_announced_as_reachable() {
    let project = TestProject::new();
    std::fs::create_dir(project.path("out")).unwrap();
    let mut served = Served::start(project.root(), &["serve", "out", "--addr", "0.0.0.0:0"]);
    let text = served.wait_for("the warning", |t| t.contains("other machines"));
    assert!(text.contains("warning"), "{text}");
}

/// `footlight watch --serve` on a free port over SCENE in `project`, after its first render.
fn watch_serving(project: &TestProject) -> Served {
    project.write("scene.rhai", SCENE);
    let backend = common::test_backend().name();
    let mut served = Served::start(
        project.root(),
        &["watch", "scene.rhai", "--serve", "127.0.0.1:0", "--out", "out", "--backend", backend],
    );
    served.wait_for("the first render", |t| t.contains("start: "));
    served
}

/// Reads one server-sent event (name, data) from an open `/events` stream.
fn next_event(stream: &mut BufReader<TcpStream>) -> (String, serde_json::Value) {
    let (mut name, mut data) = (String::new(), String::new());
    loop {
        let mut line = String::new();
        assert!(stream.read_line(&mut line).unwrap() > 0, "the event stream closed");
        let line = line.trim_end();
        if let Some(n) = line.strip_prefix("event: ") {
            name = n.to_string();
        } else if let Some(d) = line.strip_prefix("data: ") {
            data = d.to_string();
        } else if line.is_empty() && !name.is_empty() {
            return (name, serde_json::from_str(&data).unwrap());
        }
    }
}

fn open_events(addr: &str) -> BufReader<TcpStream> {
    let mut stream = TcpStream::connect(addr).unwrap();
    stream.set_read_timeout(Some(DEADLINE)).unwrap();
    write!(stream, "GET /events HTTP/1.1\r\nHost: {addr}\r\n\r\n").unwrap();
    let mut reader = BufReader::new(stream);
    let mut status = String::new();
    reader.read_line(&mut status).unwrap();
    assert!(status.starts_with("HTTP/1.1 200"), "{status}");
    let mut head = String::new();
    while reader.read_line(&mut head).unwrap() > 2 && !head.ends_with("\r\n\r\n") {}
    assert!(head.to_lowercase().contains("content-type: text/event-stream"), "{head}");
    reader
}

#[test]
fn watch_serve_sends_an_event_once_the_new_frames_are_on_disk() {
    common::on_each_gpu("watch --serve events", |_| {
        let project = TestProject::new();
        let served = watch_serving(&project);
        let before = std::fs::read(project.path("out/frame_0000.png")).unwrap();
        let mut events = open_events(&served.addr);

        project.write("scene.rhai", &SCENE.replace("rgb(0.8, 0.3, 0.2)", "rgb(0.2, 0.3, 0.8)"));
        // First the frame, the moment its file is in place, then the end of the reload.
        let (name, data) = next_event(&mut events);
        let after = std::fs::read(project.path("out/frame_0000.png")).unwrap();
        assert_eq!(name, "frame", "{data}");
        assert_eq!(data["frame"], "frame_0000.png", "{data}");
        assert_eq!(data["reload"], 1, "{data}");
        assert_ne!(after, before, "the frame named is already the new one on disk");
        let (name, data) = next_event(&mut events);
        assert_eq!(name, "reload");
        assert_eq!(data["state"], "ok", "{data}");
        assert_eq!(data["reload"], 1, "{data}");
        assert_eq!(data["frames"], serde_json::json!(["frame_0000.png"]), "{data}");
        assert_ne!(after, before);

        project.write("scene.rhai", &SCENE.replace("point_light(", "point_light(#{ oops"));
        let (_, data) = next_event(&mut events);
        assert_eq!(data["state"], "error", "{data}");
        assert_eq!(data["frames"], serde_json::json!([]), "{data}");
        let (_, _, status) = get(&served.addr, "/status.json");
        let status: serde_json::Value = serde_json::from_slice(&status).unwrap();
        assert_eq!(status["state"], "error");
        assert_eq!(std::fs::read(project.path("out/frame_0000.png")).unwrap(), after, "kept");
    });
}

/// The page says which frame it shows (`POST /focus?frame=N`); after an edit, watch renders
/// that frame first and tells the page as soon as its file is in place, then the others.
#[test]
fn watch_serve_renders_the_frame_the_page_shows_first() {
    common::on_each_gpu("watch --serve focus", |_| {
        let project = TestProject::new();
        // Six frames (an `update` makes the scene an animation; they look alike, so all but
        // the first rendered are copies).
        let scene = SCENE.replace("settings(#{ ", "settings(#{ frames: 6, fps: 1, ")
            + "fn update(t, frame) { }\n";
        assert!(scene.contains("frames: 6"));
        project.write("scene.rhai", &scene);
        let backend = common::test_backend().name();
        let mut served = Served::start(
            project.root(),
            &[
                "watch",
                "scene.rhai",
                "--serve",
                "127.0.0.1:0",
                "--out",
                "out",
                "--backend",
                backend,
            ],
        );
        served.wait_for("the first render", |t| t.contains("start: "));
        assert_eq!(request(&served.addr, "POST", "/focus?frame=x").0, 400);
        assert_eq!(request(&served.addr, "GET", "/focus?frame=4").0, 405);
        assert_eq!(request(&served.addr, "POST", "/focus?frame=4").0, 204);
        let mut events = open_events(&served.addr);

        project.write("scene.rhai", &scene.replace("rgb(0.8, 0.3, 0.2)", "rgb(0.2, 0.3, 0.8)"));
        let (name, data) = next_event(&mut events);
        assert_eq!(
            (name.as_str(), &data["frame"]),
            ("frame", &serde_json::json!("frame_0004.png"))
        );
        let mut told = vec![data["frame"].as_str().unwrap().to_string()];
        let reload = loop {
            let (name, data) = next_event(&mut events);
            match name.as_str() {
                "frame" => told.push(data["frame"].as_str().unwrap().to_string()),
                _ => break data,
            }
        };
        assert_eq!(reload["state"], "ok", "{reload}");
        let expected: Vec<String> =
            [4, 0, 1, 2, 3, 5].iter().map(|i| format!("frame_{i:04}.png")).collect();
        assert_eq!(told, expected, "the frame on screen first, then the rest in order");
        assert_eq!(reload["frames"], serde_json::json!(expected), "{reload}");
    });
}

/// A child process killed when dropped, so a test that fails half-way leaves none behind.
/// What the page shows: its identity, updates, image and a hash of the image's pixels as
/// the browser decoded them.
const PAGE_STATE: &str = r#"(() => {
  const f = window.footlight || {};
  const img = document.getElementById("frame");
  let hash = null;
  if (img && img.complete && img.naturalWidth > 0) {
    const c = document.createElement("canvas");
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    hash = 0;
    for (let k = 0; k < d.length; k++) hash = (Math.imul(hash, 31) + d[k]) >>> 0;
  }
  return { loadId: f.loadId, updates: f.updates, loaded: f.loaded, shown: f.shown, error: f.error,
           frameEvents: f.frameEvents || 0, focus: f.focus === undefined ? null : f.focus,
           dimmed: img ? img.classList.contains("dimmed") : null, hash, width: img ? img.naturalWidth : 0 };
})()"#;

#[test]
fn the_preview_page_updates_itself_after_an_edit_and_shows_an_error_over_the_last_frame() {
    let test = "preview in chromium";
    common::on_each_gpu(test, |_| {
        let Some(path) = common::chromium(test) else { return };
        let project = TestProject::new();
        let served = watch_serving(&project);
        let mut browser = Browser::start(path);
        browser.call(
            "Page.navigate",
            serde_json::json!({ "url": format!("http://{}/", served.addr) }),
        );
        let first = browser.wait_until(
            "the first frame",
            &format!(
                "(() => {{ const s = {PAGE_STATE}; return s.loaded >= 1 && s.width === 64; }})()"
            ),
            PAGE_STATE,
        );
        assert!(first["hash"].is_u64(), "{first}");

        // A script edit: the image changes, with no page reload (same loadId).
        project.write("scene.rhai", &SCENE.replace("rgb(0.8, 0.3, 0.2)", "rgb(0.2, 0.3, 0.8)"));
        let hash = first["hash"].clone();
        let updated = browser.wait_until(
            "the new frame",
            &format!(
                "(() => {{ const s = {PAGE_STATE}; return s.updates >= 1 && s.hash !== null && s.hash !== {hash}; }})()"
            ), PAGE_STATE
        );
        assert_eq!(updated["loadId"], first["loadId"], "the page was not reloaded: {updated}");
        assert_ne!(updated["hash"], first["hash"], "{updated}");
        // It told watch the frame it shows, and heard of the new frame before the reload's end.
        assert_eq!(updated["focus"], 0, "{updated}");
        assert!(updated["frameEvents"].as_u64() >= Some(1), "{updated}");

        // A broken script: the error text over the last good frame, dimmed.
        project.write("scene.rhai", &SCENE.replace("point_light(", "point_light(#{ oops"));
        let broken = browser.wait_until(
            "the error",
            "window.footlight.error.includes('scene.rhai:') && document.getElementById('frame').classList.contains('dimmed')", PAGE_STATE
        );
        let error = broken["error"].as_str().unwrap_or_default().to_string();
        assert!(error.contains("script error at"), "{error}");
        assert!(error.contains("point_light(#{ oops"), "the offending line: {error}");
        assert_eq!(broken["loadId"], first["loadId"]);
        assert_eq!(broken["hash"], updated["hash"], "the last good frame stays shown");

        // Fixed: the error goes.
        project.write("scene.rhai", SCENE);
        browser.wait_until(
            "the error cleared",
            "window.footlight.error === '' && !document.getElementById('frame').classList.contains('dimmed')", PAGE_STATE
        );
    });
}

/// 24 frames of a sphere crossing the view, at 12 fps.
const MOVING: &str = r#"
settings(#{ width: 64, height: 48, frames: 24, fps: 12, background: rgb(0.1, 0.1, 0.1) });
camera(#{ position: vec3(0, 0, 4), target: vec3(0, 0, 0), fov: 50 });
let s = sphere(#{ radius: 0.5, material: material(#{ diffuse: rgb(0.8, 0.3, 0.2) }) });
s.key("position", 0, vec3(-1.5, 0, 0));
s.key("position", 2, vec3(1.5, 0, 0));
point_light(#{ position: vec3(2, 2, 3) });
"#;

#[test]
fn the_preview_plays_an_animation_and_pause_stops_it_on_a_frame() {
    let test = "preview plays in chromium";
    common::on_each_gpu(test, |_| {
        let Some(path) = common::chromium(test) else { return };
        let project = TestProject::new();
        project.write("moving.rhai", MOVING);
        let backend = common::test_backend().name();
        let o = Command::new(env!("CARGO_BIN_EXE_footlight"))
            .args(["render", "moving.rhai", "--out", "out", "-q", "--backend", backend])
            .current_dir(project.root())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let served = Served::start(project.root(), &["serve", "out", "--addr", "127.0.0.1:0"]);
        let mut browser = Browser::start(path);
        browser.call(
            "Page.navigate",
            serde_json::json!({ "url": format!("http://{}/", served.addr) }),
        );
        let label = "document.getElementById('label').textContent";
        browser.wait_until(
            "the first frame",
            &format!("{label}.startsWith('frame_0000.png (1 / 24)')"),
            PAGE_STATE,
        );
        let shown =
            |b: &mut Browser| b.eval("window.footlight.shown").as_str().unwrap_or("").to_string();
        let first = shown(&mut browser);
        browser.eval("document.getElementById('play').click()");
        browser.wait_until(
            "a later frame while playing",
            &format!("window.footlight.shown !== '{first}'"),
            PAGE_STATE,
        );
        // Still playing: it goes on advancing.
        let playing = shown(&mut browser);
        browser.wait_until(
            "the frame after",
            &format!("window.footlight.shown !== '{playing}'"),
            PAGE_STATE,
        );
        browser.eval("document.getElementById('play').click()");
        let paused = shown(&mut browser);
        std::thread::sleep(Duration::from_millis(600));
        assert_eq!(
            shown(&mut browser),
            paused,
            "paused, the frame stays (12 fps would have moved it 7 frames)"
        );
        let text = browser.eval(label);
        assert!(
            text.as_str().is_some_and(|t| t.contains(" / 24)") && t.contains("t = ")),
            "{text}"
        );
    });
}
