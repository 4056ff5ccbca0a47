//! Headless Chromium driven through the DevTools protocol, for the tests of the pages
//! footlight serves and writes (the preview, the check report).

use std::net::TcpStream;
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

/// How long a page may take to show what a test waits for.
const DEADLINE: Duration = Duration::from_secs(60);

pub struct KillOnDrop(pub Child);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Headless Chromium with one page, driven through the DevTools protocol.
pub struct Browser {
    _child: KillOnDrop,
    socket: tungstenite::WebSocket<tungstenite::stream::MaybeTlsStream<TcpStream>>,
    next_id: u64,
    _profile: tempfile::TempDir,
}

impl Browser {
    pub fn start(path: &str) -> Browser {
        let profile = tempfile::tempdir().unwrap();
        let child = super::headless_chromium(path, profile.path())
            .args(["--remote-debugging-port=0", "about:blank"])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromium starts");
        let child = KillOnDrop(child);
        // Chromium writes the port it chose into the profile.
        let port_file = profile.path().join("DevToolsActivePort");
        let start = Instant::now();
        let port = loop {
            if let Some(port) = std::fs::read_to_string(&port_file)
                .ok()
                .and_then(|t| t.lines().next().map(String::from))
                .filter(|p| !p.is_empty())
            {
                break port;
            }
            assert!(start.elapsed() < DEADLINE, "chromium wrote no DevToolsActivePort");
            std::thread::sleep(Duration::from_millis(50));
        };
        let (_, _, list) = super::http(&format!("127.0.0.1:{port}"), "GET", "/json/list", DEADLINE);
        let targets: serde_json::Value = serde_json::from_slice(&list).unwrap();
        let page = targets
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["type"] == "page")
            .expect("a page target");
        let url = page["webSocketDebuggerUrl"].as_str().unwrap();
        let (socket, _) = tungstenite::connect(url).expect("DevTools connects");
        if let tungstenite::stream::MaybeTlsStream::Plain(s) = socket.get_ref() {
            s.set_read_timeout(Some(DEADLINE)).unwrap();
        }
        Browser { _child: child, socket, next_id: 0, _profile: profile }
    }

    /// Sends a DevTools command and returns its result.
    pub fn call(&mut self, method: &str, params: serde_json::Value) -> serde_json::Value {
        self.next_id += 1;
        let id = self.next_id;
        let message = serde_json::json!({ "id": id, "method": method, "params": params });
        self.socket.send(tungstenite::Message::Text(message.to_string().into())).unwrap();
        loop {
            let reply = self.socket.read().expect("a DevTools reply");
            let Ok(text) = reply.into_text() else { continue };
            let value: serde_json::Value = serde_json::from_str(text.as_str()).unwrap();
            if value["id"] == id {
                assert!(value.get("error").is_none(), "{method}: {value}");
                return value["result"].clone();
            }
        }
    }

    /// Evaluates a JavaScript expression in the page and returns its (JSON) value.
    pub fn eval(&mut self, expression: &str) -> serde_json::Value {
        let result = self.call(
            "Runtime.evaluate",
            serde_json::json!({ "expression": expression, "returnByValue": true, "awaitPromise": true }),
        );
        result["result"]["value"].clone()
    }

    /// Waits until `expression` is true in the page; returns the value of `state` then
    /// (and shows it when the wait fails).
    pub fn wait_until(&mut self, what: &str, expression: &str, state: &str) -> serde_json::Value {
        let start = Instant::now();
        loop {
            if self.eval(expression) == serde_json::Value::Bool(true) {
                return self.eval(state);
            }
            if start.elapsed() > DEADLINE {
                panic!("the page never showed {what}: {}", self.eval(state));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}
