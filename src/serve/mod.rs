//! The browser preview (`footlight watch --serve`, `footlight serve DIR`): a small,
//! read-only HTTP server over one output folder, with the page compiled into the binary
//! and Server-Sent Events that say when frames changed.
//!
//! The HTTP side is `http.rs`: one request per connection, each on a thread of its own, at
//! most [`http::MAX_CONNECTIONS`] at once. An event stream holds its connection and a
//! bounded queue, and a client whose queue is full (a stalled tab) is dropped, never waited
//! for: publishing an event never blocks the reload loop. The browser's EventSource
//! reconnects by itself and the page then reads everything again.
//!
//! Only these are served: `/` (the page), `/frames/<name>.png` (a PNG file directly in the
//! folder), `/frames.json` (the frames' names), `/status.json`, `/manifest.json`,
//! `/events`. Any other path, and any frame name that is not a plain file name inside the
//! folder after percent-decoding and resolving symlinks, is 404. The one request that is
//! not a read is `POST /focus?frame=N`: the page says which frame it shows, and `watch`
//! renders that frame first after a change. It changes nothing on disk.

mod http;

use std::io::Write;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, SystemTime};

use percent_encoding::percent_decode_str;

use crate::{Error, Result};
use http::{Answer, Request, Response};

/// The page, compiled in: no CDN, no build step, works offline.
const PAGE: &str = include_str!("page.html");
/// Event streams open at once (preview tabs); more get 503.
pub const MAX_EVENT_CLIENTS: usize = 16;
/// Events queued for one client before it counts as stalled and is dropped.
pub const CLIENT_QUEUE: usize = 8;
/// A comment line on an idle stream this often, so a closed tab is noticed.
const KEEP_ALIVE: Duration = Duration::from_secs(15);

/// The default address: loopback only.
pub const DEFAULT_ADDR: &str = "127.0.0.1:7878";

/// The event streams' subscribers.
#[derive(Default)]
pub struct Events {
    clients: Mutex<Vec<SyncSender<Arc<str>>>>,
}

impl Events {
    /// A new subscriber's queue, or `None` when [`MAX_EVENT_CLIENTS`] are connected.
    pub fn subscribe(&self) -> Option<Receiver<Arc<str>>> {
        let mut clients = self.clients.lock().unwrap_or_else(|p| p.into_inner());
        if clients.len() >= MAX_EVENT_CLIENTS {
            return None;
        }
        let (sender, receiver) = mpsc::sync_channel(CLIENT_QUEUE);
        clients.push(sender);
        Some(receiver)
    }

    /// Sends `event` (name) with `data` (one line of JSON) to every subscriber without
    /// waiting: a subscriber whose queue is full or that has gone is dropped.
    pub fn publish(&self, event: &str, data: &str) {
        let text: Arc<str> = Arc::from(format!("event: {event}\ndata: {data}\n\n"));
        let mut clients = self.clients.lock().unwrap_or_else(|p| p.into_inner());
        clients.retain(|c| match c.try_send(text.clone()) {
            Ok(()) => true,
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => false,
        });
    }

    pub fn subscribers(&self) -> usize {
        self.clients.lock().unwrap_or_else(|p| p.into_inner()).len()
    }
}

/// What a path asks for.
#[derive(Debug, PartialEq)]
pub enum Route {
    Page,
    /// A PNG in the folder (its checked, canonical path).
    Frame(PathBuf),
    FrameList,
    /// `status.json` or `manifest.json`.
    Json(&'static str),
    Events,
    /// `/focus?frame=N`: the frame the page shows (`None`: the number is missing or not a
    /// frame number).
    Focus(Option<u32>),
    NotFound,
}

/// Routes a request path (query string included) over the canonical folder `dir`.
pub fn route(dir: &Path, url: &str) -> Route {
    let path = url.split(['?', '#']).next().unwrap_or("");
    match path {
        "/" | "/index.html" => Route::Page,
        "/frames.json" => Route::FrameList,
        "/status.json" => Route::Json("status.json"),
        "/manifest.json" => Route::Json("manifest.json"),
        "/events" => Route::Events,
        "/focus" => Route::Focus(
            url.split_once('?')
                .and_then(|(_, query)| query.split('&').find_map(|p| p.strip_prefix("frame=")))
                .and_then(|n| n.parse::<u32>().ok())
                .filter(|&n| n < crate::numbers::MAX_FRAMES),
        ),
        _ => match path.strip_prefix("/frames/").and_then(|name| frame_path(dir, name)) {
            Some(file) => Route::Frame(file),
            None => Route::NotFound,
        },
    }
}

/// The file a `/frames/<name>` request may read: `name`, percent-decoded, must be a plain
/// PNG file name (letters, digits, `_ - .`, not starting with a dot), and the file, with
/// symlinks resolved, must be a regular file directly in `dir` (canonical).
pub fn frame_path(dir: &Path, encoded: &str) -> Option<PathBuf> {
    let name = percent_decode_str(encoded).decode_utf8().ok()?;
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && !name.contains("..")
        && name.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if !plain || !name.ends_with(".png") {
        return None;
    }
    let file = dir.join(name.as_ref()).canonicalize().ok()?;
    (file.parent() == Some(dir) && file.is_file()).then_some(file)
}

/// The frames' file names: from manifest.json when the folder has one, else every PNG
/// directly in it (a check report, frames copied by hand), sorted.
pub fn frame_names(dir: &Path) -> Vec<String> {
    let from_manifest = std::fs::read_to_string(dir.join("manifest.json"))
        .ok()
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
        .and_then(|m| {
            m["frames"].as_array().map(|frames| {
                frames.iter().filter_map(|f| f["file"].as_str().map(String::from)).collect()
            })
        });
    if let Some(names) = from_manifest {
        return names;
    }
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .filter_map(|e| e.file_name().into_string().ok())
                .filter(|n| frame_path(dir, n).is_some())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// The frame the page shows, as it last said (`NO_FOCUS`: none yet).
type Focus = Arc<AtomicU32>;
const NO_FOCUS: u32 = u32::MAX;

/// A running preview server.
pub struct Preview {
    addr: SocketAddr,
    events: Arc<Events>,
    focus: Focus,
}

impl Preview {
    /// Binds `addr` and serves `dir` on threads of its own until the process ends.
    pub fn start(addr: SocketAddr, dir: &Path) -> Result<Preview> {
        let dir = dir.canonicalize().map_err(|e| Error::io(dir, e))?;
        let listener = TcpListener::bind(addr).map_err(|e| bind_error(addr, &e))?;
        let addr = http::bound(&listener, addr);
        let events = Arc::new(Events::default());
        let focus: Focus = Arc::new(AtomicU32::new(NO_FOCUS));
        let (shared_events, shared_focus) = (events.clone(), focus.clone());
        let handler =
            move |request: &Request| handle(request, &dir, (&shared_events, &shared_focus), addr);
        std::thread::Builder::new()
            .name("footlight-preview".into())
            .spawn(move || http::serve(listener, Arc::new(handler)))
            .map_err(|e| Error::User(format!("cannot start the preview server: {e}")))?;
        Ok(Preview { addr, events, focus })
    }

    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's address, to print.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    pub fn events(&self) -> &Events {
        &self.events
    }

    /// The frame number the page last said it shows, if any page did.
    pub fn focus(&self) -> Option<u32> {
        Some(self.focus.load(Ordering::SeqCst)).filter(|&f| f != NO_FOCUS)
    }

    /// Says that frame file `file` of reload `reload` is in place, before the reload ends
    /// (the page shows the new frame at once if it is the one on screen).
    pub fn publish_frame(&self, reload: u64, file: &str) {
        let data = serde_json::json!({ "reload": reload, "frame": file });
        self.events.publish("frame", &data.to_string());
    }

    /// Says that a reload ended: `written` and `removed` name the frame files it changed.
    pub fn publish_reload(&self, reload: u64, state: &str, written: &[String], removed: &[String]) {
        let data = serde_json::json!({
            "reload": reload,
            "state": state,
            "frames": written,
            "removed": removed,
        });
        self.events.publish("reload", &data.to_string());
    }

    /// The line to print when starting: the URL, and a warning when other machines can
    /// reach it.
    pub fn announce(&self) -> String {
        let mut text = format!("preview: {}", self.url());
        if !self.addr.ip().is_loopback() {
            text.push_str(&format!(
                "\nwarning: the preview listens on {}, which other machines on the network can \
                 reach (read-only); --serve 127.0.0.1:PORT keeps it to this machine",
                self.addr
            ));
        }
        text
    }
}

fn bind_error(addr: SocketAddr, e: &std::io::Error) -> Error {
    if e.kind() == std::io::ErrorKind::AddrInUse {
        Error::User(format!(
            "cannot serve the preview on {addr}: the address is already in use (another \
             footlight?); choose another with --serve ADDR, or 127.0.0.1:0 for a free port"
        ))
    } else {
        Error::User(format!("cannot serve the preview on {addr}: {e}"))
    }
}

/// Whether a request's `Host` header may be answered by a server bound to `bound`. On
/// loopback only a loopback name with the server's port is: a web page elsewhere that
/// points its own domain name at 127.0.0.1 (DNS rebinding) gets nothing. On another
/// address, which the user chose to expose, any host is.
pub fn host_allowed(bound: SocketAddr, host: Option<&str>) -> bool {
    if !bound.ip().is_loopback() {
        return true;
    }
    let Some(host) = host else { return false };
    let (name, port) = match host.rsplit_once(':') {
        Some((name, port)) if !name.ends_with(':') => (name, port.parse::<u16>().ok()),
        _ => (host, Some(80)),
    };
    ["127.0.0.1", "localhost", "[::1]"].contains(&name.to_ascii_lowercase().as_str())
        && port == Some(bound.port())
}

/// The headers every response carries: nothing is cached stale, sniffed or framed
/// elsewhere.
fn common_headers(response: Response) -> Response {
    response
        .with_header("Cache-Control", "no-cache")
        .with_header("X-Content-Type-Options", "nosniff")
        .with_header("Referrer-Policy", "no-referrer")
        .with_header(
            "Content-Security-Policy",
            "default-src 'self'; script-src 'self' 'unsafe-inline'; style-src 'unsafe-inline'; \
             img-src 'self'; frame-ancestors 'none'",
        )
}

fn text_response(status: u16, text: &str) -> Answer {
    let body = format!("{text}\n").into_bytes();
    Answer::Whole(common_headers(Response::new(status, "text/plain; charset=utf-8", body)))
}

fn bytes_response(bytes: Vec<u8>, content_type: &str) -> Answer {
    Answer::Whole(common_headers(Response::new(200, content_type, bytes)))
}

/// The answer to one request. `bound` is the address the server listens on.
fn handle(
    request: &Request,
    dir: &Path,
    (events, focus): (&Arc<Events>, &Focus),
    bound: SocketAddr,
) -> Answer {
    if !host_allowed(bound, request.host.as_deref()) {
        return text_response(
            403,
            "this preview answers only to the address it listens on (127.0.0.1 or localhost)",
        );
    }
    let route = route(dir, &request.url);
    let method = request.method.as_str();
    if let Route::Focus(frame) = route {
        return match (method, frame) {
            ("POST", Some(n)) => {
                focus.store(n, Ordering::SeqCst);
                Answer::Whole(common_headers(Response::new(204, "text/plain", Vec::new())))
            }
            ("POST", None) => text_response(400, "expected /focus?frame=N, N a frame number"),
            _ => text_response(405, "only POST"),
        };
    }
    if !matches!(method, "GET" | "HEAD") {
        return text_response(405, "read-only: only GET and HEAD");
    }
    match route {
        Route::Page => bytes_response(PAGE.as_bytes().to_vec(), "text/html; charset=utf-8"),
        Route::Frame(file) => match std::fs::read(&file) {
            Ok(bytes) => bytes_response(bytes, "image/png"),
            Err(_) => text_response(404, "not found"),
        },
        Route::FrameList => {
            let list = serde_json::json!({ "frames": frame_names(dir) });
            bytes_response(list.to_string().into_bytes(), "application/json")
        }
        Route::Json(name) => match std::fs::read(dir.join(name)) {
            Ok(bytes) => bytes_response(bytes, "application/json"),
            Err(_) => text_response(404, "not found"),
        },
        Route::Events => stream_events(events),
        Route::Focus(_) | Route::NotFound => text_response(404, "not found"),
    }
}

/// An event stream: the head, then each event as it comes, flushed, until the client goes
/// or is dropped.
fn stream_events(events: &Arc<Events>) -> Answer {
    let Some(queue) = events.subscribe() else {
        return text_response(503, "too many preview tabs are open");
    };
    Answer::Stream(Box::new(move |mut out: TcpStream| {
        let head =
            "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n\
                    Connection: close\r\nX-Content-Type-Options: nosniff\r\n\r\nretry: 1000\n\n";
        if out.write_all(head.as_bytes()).and_then(|()| out.flush()).is_err() {
            return;
        }
        loop {
            let text: Arc<str> = match queue.recv_timeout(KEEP_ALIVE) {
                Ok(text) => text,
                Err(RecvTimeoutError::Timeout) => Arc::from(": keep-alive\n\n"),
                // Dropped as stalled, or the server is going.
                Err(RecvTimeoutError::Disconnected) => return,
            };
            if out.write_all(text.as_bytes()).and_then(|()| out.flush()).is_err() {
                return;
            }
        }
    }))
}

/// For `footlight serve DIR`: publishes a reload event whenever the folder's manifest.json
/// or status.json changes (another footlight writing there), checking every `every`.
pub fn follow_folder(preview: &Preview, dir: &Path, every: Duration) -> ! {
    let stamp = |name: &str| -> Option<SystemTime> {
        std::fs::metadata(dir.join(name)).and_then(|m| m.modified()).ok()
    };
    let mut last = (stamp("manifest.json"), stamp("status.json"));
    let mut reload = 0;
    loop {
        std::thread::sleep(every);
        let now = (stamp("manifest.json"), stamp("status.json"));
        if now != last {
            last = now;
            reload += 1;
            // Which frames changed is not known here: the page reads them all again.
            let data = serde_json::json!({ "reload": reload, "state": "changed" });
            preview.events().publish("reload", &data.to_string());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder() -> (tempfile::TempDir, PathBuf) {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out");
        std::fs::create_dir(&dir).unwrap();
        std::fs::write(dir.join("frame_0000.png"), b"png").unwrap();
        std::fs::write(tmp.path().join("secret.png"), b"secret").unwrap();
        let dir = dir.canonicalize().unwrap();
        (tmp, dir)
    }

    #[test]
    fn only_plain_png_names_inside_the_folder_are_frames() {
        let (tmp, dir) = folder();
        assert_eq!(
            route(&dir, "/frames/frame_0000.png?v=3"),
            Route::Frame(dir.join("frame_0000.png"))
        );
        for bad in [
            "/frames/../secret.png",
            "/frames/..%2fsecret.png",
            "/frames/%2e%2e%2fsecret.png",
            "/frames/%2E%2E/secret.png",
            "/frames/%2fetc%2fpasswd",
            "/frames//etc/passwd",
            "/frames/missing.png",
            "/frames/",
            "/frames/manifest.json",
            "/frames/.hidden.png",
            "/frames/frame_0000.png%00.txt",
            "/../secret.png",
            "/%2e%2e/secret.png",
            "/out/frame_0000.png",
        ] {
            assert_eq!(route(&dir, bad), Route::NotFound, "{bad}");
        }
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(tmp.path().join("secret.png"), dir.join("link.png"))
                .unwrap();
            assert_eq!(route(&dir, "/frames/link.png"), Route::NotFound, "a symlink out");
        }
        drop(tmp);
    }

    #[test]
    fn the_fixed_routes() {
        let (_tmp, dir) = folder();
        assert_eq!(route(&dir, "/"), Route::Page);
        assert_eq!(route(&dir, "/?x"), Route::Page);
        assert_eq!(route(&dir, "/events"), Route::Events);
        assert_eq!(route(&dir, "/focus?frame=4"), Route::Focus(Some(4)));
        assert_eq!(route(&dir, "/focus?x=1&frame=9999999"), Route::Focus(Some(9_999_999)));
        for bad in [
            "/focus",
            "/focus?frame=",
            "/focus?frame=x",
            "/focus?frame=-1",
            "/focus?frame=10000000",
        ] {
            assert_eq!(route(&dir, bad), Route::Focus(None), "{bad}");
        }
        assert_eq!(route(&dir, "/status.json"), Route::Json("status.json"));
        assert_eq!(route(&dir, "/manifest.json"), Route::Json("manifest.json"));
        assert_eq!(route(&dir, "/frames.json"), Route::FrameList);
        assert_eq!(route(&dir, "/index.htm"), Route::NotFound);
    }

    #[test]
    fn frame_names_come_from_the_manifest_or_the_folder() {
        let (_tmp, dir) = folder();
        std::fs::write(dir.join("b.png"), b"png").unwrap();
        std::fs::write(dir.join("notes.txt"), b"x").unwrap();
        assert_eq!(frame_names(&dir), ["b.png", "frame_0000.png"]);
        std::fs::write(dir.join("manifest.json"), r#"{"frames":[{"file":"frame_0000.png"}]}"#)
            .unwrap();
        assert_eq!(frame_names(&dir), ["frame_0000.png"]);
    }

    #[test]
    fn a_stalled_client_is_dropped_and_publishing_never_waits() {
        let events = Events::default();
        let stalled = events.subscribe().unwrap();
        let reading = events.subscribe().unwrap();
        for i in 0..CLIENT_QUEUE + 5 {
            events.publish("reload", &format!("{{\"reload\":{i}}}"));
            // The reading client keeps up.
            assert!(reading.try_recv().unwrap().contains(&format!("\"reload\":{i}")));
        }
        assert_eq!(events.subscribers(), 1, "the stalled one was dropped, the reader kept");
        // The stalled client still gets what was queued, then sees it was dropped.
        assert_eq!(stalled.try_iter().count(), CLIENT_QUEUE);
        assert!(stalled.recv().is_err());
    }

    #[test]
    fn on_loopback_only_loopback_hosts_with_the_port_are_answered() {
        let bound: SocketAddr = "127.0.0.1:7878".parse().unwrap();
        for ok in ["127.0.0.1:7878", "localhost:7878", "LOCALHOST:7878", "[::1]:7878"] {
            assert!(host_allowed(bound, Some(ok)), "{ok}");
        }
        for bad in ["evil.example:7878", "127.0.0.1:80", "127.0.0.1", "localhost.evil:7878", ""] {
            assert!(!host_allowed(bound, Some(bad)), "{bad}");
        }
        assert!(!host_allowed(bound, None));
        let exposed: SocketAddr = "0.0.0.0:7878".parse().unwrap();
        assert!(host_allowed(exposed, Some("my-machine.lan:7878")));
    }

    #[test]
    fn subscribers_are_bounded() {
        let events = Events::default();
        let held: Vec<_> = (0..MAX_EVENT_CLIENTS).map(|_| events.subscribe().unwrap()).collect();
        assert!(events.subscribe().is_none());
        drop(held);
        events.publish("reload", "{}");
        assert!(events.subscribe().is_some(), "gone clients free their places");
    }
}
