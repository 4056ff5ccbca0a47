//! The preview's HTTP/1.1 server: one request per connection, each connection on a thread
//! of its own (at most [`MAX_CONNECTIONS`] at once; more get 503), every response closing
//! its connection. The request head is parsed by httparse (hyper's parser).
//!
//! Why not keep-alive: the browser opens a handful of connections to the page's server and
//! keeps them open. A server that parks one thread per kept-open connection in a pool of a
//! few can queue a new connection behind them, and the page's next read then waits
//! forever; tiny_http 0.12, which footlight used before, did (a `/frames.json` read seen
//! unread in the socket's queue while its four pool threads held idle connections). With
//! one request a connection, no connection outlives its answer but an event stream.

use std::io::{BufWriter, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Connections served at once (event streams included); more get 503.
pub const MAX_CONNECTIONS: usize = 64;
/// The largest request head read (request line and headers).
const MAX_HEAD: usize = 16 * 1024;
/// How long a connection may take to send its request, and a response to be taken.
const TIMEOUT: Duration = Duration::from_secs(10);
/// How long a closing connection waits for the client to close its side.
const LINGER: Duration = Duration::from_secs(1);

/// A request: what the handler needs of it.
#[derive(Clone, Debug)]
pub struct Request {
    /// `GET`, `HEAD`, `POST`...
    pub method: String,
    /// The path with its query string, as sent.
    pub url: String,
    /// The `Host` header, when sent.
    pub host: Option<String>,
}

/// A whole response: status, headers and body.
pub struct Response {
    pub status: u16,
    pub headers: Vec<(&'static str, String)>,
    pub body: Vec<u8>,
}

impl Response {
    pub fn new(status: u16, content_type: &str, body: Vec<u8>) -> Self {
        Self { status, headers: vec![("Content-Type", content_type.to_string())], body }
    }

    pub fn with_header(mut self, name: &'static str, value: impl Into<String>) -> Self {
        self.headers.push((name, value.into()));
        self
    }
}

/// What the handler does with a request: answers it whole, or keeps the connection to
/// stream on it (the head already written, the connection then the handler's).
pub enum Answer {
    Whole(Response),
    Stream(Box<dyn FnOnce(TcpStream) + Send>),
}

/// Serves `listener` on the calling thread until the process ends: each connection's
/// request goes to `handle` on a thread of its own.
pub fn serve(listener: TcpListener, handle: Arc<dyn Fn(&Request) -> Answer + Send + Sync>) {
    let open = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        if open.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
            open.fetch_sub(1, Ordering::SeqCst);
            // Answered here without waiting for the client: the accept loop must not block.
            let text = b"busy: too many connections at once\n".to_vec();
            let busy = Response::new(503, "text/plain; charset=utf-8", text);
            let _ = write_response(&stream, &busy, false);
            let _ = stream.shutdown(std::net::Shutdown::Write);
            continue;
        }
        let (open, handle) = (open.clone(), handle.clone());
        let spawned = std::thread::Builder::new()
            .name("footlight-preview-connection".into())
            .spawn(move || {
                connection(stream, &*handle);
                open.fetch_sub(1, Ordering::SeqCst);
            });
        if spawned.is_err() {
            eprintln!("warning: the preview could not start a thread for a connection");
        }
    }
}

/// One connection: its request, the handler's answer, then closed (unless it streams).
fn connection(stream: TcpStream, handle: &(dyn Fn(&Request) -> Answer + Send + Sync)) {
    let _ = stream.set_read_timeout(Some(TIMEOUT));
    let _ = stream.set_write_timeout(Some(TIMEOUT));
    let request = match read_request(&stream) {
        Ok(Some(request)) => request,
        Ok(None) => return,
        Err(status) => {
            let text = format!("{}\n", reason(status));
            let bad = Response::new(status, "text/plain; charset=utf-8", text.into_bytes());
            if write_response(&stream, &bad, false).is_ok() {
                linger(&stream);
            }
            return;
        }
    };
    match handle(&request) {
        Answer::Whole(response) => {
            if write_response(&stream, &response, request.method == "HEAD").is_ok() {
                linger(&stream);
            }
        }
        Answer::Stream(stream_on) => {
            // An event stream is idle for long stretches: no write timeout for it.
            let _ = stream.set_write_timeout(None);
            stream_on(stream);
        }
    }
}

/// Reads and parses the request head; `None` when the client closed without sending one,
/// an HTTP status for a head that is too large or malformed.
fn read_request(mut stream: &TcpStream) -> Result<Option<Request>, u16> {
    let mut head = Vec::with_capacity(1024);
    let mut chunk = [0u8; 2048];
    loop {
        let mut headers = [httparse::EMPTY_HEADER; 64];
        let mut parsed = httparse::Request::new(&mut headers);
        match parsed.parse(&head) {
            Ok(httparse::Status::Complete(_)) => {
                let host = parsed
                    .headers
                    .iter()
                    .find(|h| h.name.eq_ignore_ascii_case("host"))
                    .map(|h| String::from_utf8_lossy(h.value).into_owned());
                return Ok(Some(Request {
                    method: parsed.method.unwrap_or_default().to_string(),
                    url: parsed.path.unwrap_or_default().to_string(),
                    host,
                }));
            }
            Ok(httparse::Status::Partial) if head.len() < MAX_HEAD => {}
            Ok(httparse::Status::Partial) => return Err(431),
            Err(_) => return Err(400),
        }
        match stream.read(&mut chunk) {
            Ok(0) if head.is_empty() => return Ok(None),
            Ok(0) => return Err(400),
            Ok(n) => head.extend_from_slice(&chunk[..n]),
            Err(_) => return Ok(None),
        }
    }
}

/// Writes `response` whole, with its length, saying the connection closes after it.
fn write_response(stream: &TcpStream, response: &Response, head_only: bool) -> std::io::Result<()> {
    let mut out = BufWriter::new(stream);
    write!(out, "HTTP/1.1 {} {}\r\n", response.status, reason(response.status))?;
    for (name, value) in &response.headers {
        write!(out, "{name}: {value}\r\n")?;
    }
    write!(out, "Content-Length: {}\r\nConnection: close\r\n\r\n", response.body.len())?;
    if !head_only {
        out.write_all(&response.body)?;
    }
    out.flush()
}

/// Closes our side, then reads what the client still sends (a body not read, the rest of
/// an oversized head) until it closes too, for at most [`LINGER`]: a socket closed with
/// unread input is reset, and a reset can lose the response before the client reads it.
fn linger(mut stream: &TcpStream) {
    let _ = stream.shutdown(std::net::Shutdown::Write);
    let _ = stream.set_read_timeout(Some(LINGER));
    let mut sink = [0u8; 4096];
    let mut drained = 0;
    while drained < 1 << 20 {
        match stream.read(&mut sink) {
            Ok(0) | Err(_) => break,
            Ok(n) => drained += n,
        }
    }
}

/// The reason phrase of the statuses the preview sends.
fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        204 => "No Content",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        _ => "Unknown",
    }
}

/// The address a listener is bound to (the port chosen for port 0).
pub fn bound(listener: &TcpListener, asked: SocketAddr) -> SocketAddr {
    listener.local_addr().unwrap_or(asked)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A server on a free loopback port answering every request with its method and URL.
    fn echo_server() -> SocketAddr {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        std::thread::spawn(move || {
            serve(
                listener,
                Arc::new(|r: &Request| {
                    let text = format!("{} {} {:?}", r.method, r.url, r.host);
                    Answer::Whole(Response::new(200, "text/plain", text.into_bytes()))
                }),
            )
        });
        addr
    }

    fn exchange(addr: SocketAddr, raw: &[u8]) -> String {
        let mut stream = TcpStream::connect(addr).unwrap();
        stream.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        stream.write_all(raw).unwrap();
        let mut reply = String::new();
        stream.read_to_string(&mut reply).unwrap();
        reply
    }

    #[test]
    fn each_connection_gets_its_answer_and_is_closed_after_it() {
        let addr = echo_server();
        let reply = exchange(addr, b"GET /frames.json?x=1 HTTP/1.1\r\nHost: h:1\r\n\r\n");
        assert!(reply.starts_with("HTTP/1.1 200 OK\r\n"), "{reply}");
        assert!(reply.contains("Connection: close\r\n"), "{reply}");
        assert!(reply.ends_with("GET /frames.json?x=1 Some(\"h:1\")"), "{reply}");
        let head = exchange(addr, b"HEAD / HTTP/1.1\r\n\r\n");
        assert!(head.ends_with("\r\n\r\n") && head.contains("Content-Length: 11"), "{head}");
    }

    #[test]
    fn connections_held_open_never_keep_a_new_one_waiting() {
        let addr = echo_server();
        // Eight clients that connect and send nothing yet, as a browser's spare sockets.
        let idle: Vec<TcpStream> = (0..8).map(|_| TcpStream::connect(addr).unwrap()).collect();
        let reply = exchange(addr, b"GET /status.json HTTP/1.1\r\n\r\n");
        assert!(reply.ends_with("GET /status.json None"), "{reply}");
        drop(idle);
    }

    #[test]
    fn a_malformed_or_oversized_head_is_answered_with_its_status() {
        let addr = echo_server();
        assert!(exchange(addr, b"NOT HTTP\r\n\r\n").starts_with("HTTP/1.1 400 "));
        let mut huge = b"GET / HTTP/1.1\r\nX: ".to_vec();
        huge.extend(std::iter::repeat_n(b'a', MAX_HEAD + 10));
        huge.extend_from_slice(b"\r\n\r\n");
        let reply = exchange(addr, &huge);
        assert!(reply.starts_with("HTTP/1.1 431 "), "{reply}");
    }
}
