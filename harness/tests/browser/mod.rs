//! Headless Chromium for the replay tests, driven through the DevTools protocol over a
//! WebSocket — a minimal RFC 6455 client written here (text frames, client masking,
//! fragmentation, ping), so the tests need no WebSocket or HTTP crate.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

/// The Chromium to use: `$SLUNG_CHROMIUM`, else the first of the usual names on PATH.
pub fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("SLUNG_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for name in [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ] {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// Chromium, or `None` with the reason printed when there is none, unless `CI=true`,
/// where a missing Chromium fails the test.
pub fn chromium_or_skip(test: &str) -> Option<PathBuf> {
    match find_chromium() {
        Some(p) => Some(p),
        None if std::env::var("CI").as_deref() == Ok("true") => panic!(
            "{test}: CI=true and no Chromium found (install Debian's `chromium`, as scripts/test does, or set SLUNG_CHROMIUM)"
        ),
        None => {
            // Straight to the process's stderr: the test harness captures only the
            // print macros, and a skip must show.
            let _ = writeln!(
                std::io::stderr(),
                "SKIP {test}: no Chromium on PATH (chromium, chromium-browser, google-chrome) and SLUNG_CHROMIUM unset; scripts/test installs it"
            );
            None
        }
    }
}

/// A WebSocket connection (client side).
struct Ws {
    stream: TcpStream,
}

impl Ws {
    fn connect(url: &str) -> std::io::Result<Self> {
        let rest = url
            .strip_prefix("ws://")
            .ok_or_else(|| std::io::Error::other(format!("not a ws:// URL: {url}")))?;
        let (host, path) = rest.split_at(rest.find('/').unwrap_or(rest.len()));
        let mut stream = TcpStream::connect(host)?;
        stream.set_nodelay(true)?;
        write!(
            stream,
            "GET {path} HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
             Sec-WebSocket-Key: c2x1bmctcmVwbGF5LXRlc3Q=\r\nSec-WebSocket-Version: 13\r\n\r\n"
        )?;
        // The handshake answer, byte by byte up to the blank line (nothing after it is
        // read: the frames follow).
        let mut head = Vec::new();
        let mut b = [0u8; 1];
        while !head.ends_with(b"\r\n\r\n") {
            stream.read_exact(&mut b)?;
            head.push(b[0]);
        }
        let head = String::from_utf8_lossy(&head);
        if !head.starts_with("HTTP/1.1 101") {
            return Err(std::io::Error::other(format!(
                "no WebSocket upgrade: {head}"
            )));
        }
        Ok(Self { stream })
    }

    fn send_frame(&mut self, opcode: u8, payload: &[u8]) -> std::io::Result<()> {
        let mut f = vec![0x80 | opcode];
        let n = payload.len();
        if n < 126 {
            f.push(0x80 | n as u8);
        } else if n < 65536 {
            f.push(0x80 | 126);
            f.extend((n as u16).to_be_bytes());
        } else {
            f.push(0x80 | 127);
            f.extend((n as u64).to_be_bytes());
        }
        let mask = [0x5a, 0x17, 0xc3, 0x2e];
        f.extend(mask);
        f.extend(payload.iter().enumerate().map(|(i, b)| b ^ mask[i % 4]));
        self.stream.write_all(&f)
    }

    fn send(&mut self, text: &str) -> std::io::Result<()> {
        self.send_frame(1, text.as_bytes())
    }

    /// The next text message (fragments joined; pings answered).
    fn recv(&mut self) -> std::io::Result<String> {
        let mut message = Vec::new();
        loop {
            let mut h = [0u8; 2];
            self.stream.read_exact(&mut h)?;
            let (fin, opcode) = (h[0] & 0x80 != 0, h[0] & 0x0f);
            let mut n = (h[1] & 0x7f) as u64;
            if n == 126 {
                let mut e = [0u8; 2];
                self.stream.read_exact(&mut e)?;
                n = u16::from_be_bytes(e) as u64;
            } else if n == 127 {
                let mut e = [0u8; 8];
                self.stream.read_exact(&mut e)?;
                n = u64::from_be_bytes(e);
            }
            let mask = if h[1] & 0x80 != 0 {
                let mut m = [0u8; 4];
                self.stream.read_exact(&mut m)?;
                Some(m)
            } else {
                None
            };
            let mut payload = vec![0u8; n as usize];
            self.stream.read_exact(&mut payload)?;
            if let Some(m) = mask {
                for (i, b) in payload.iter_mut().enumerate() {
                    *b ^= m[i % 4];
                }
            }
            match opcode {
                0..=2 => {
                    message.extend(payload);
                    if fin {
                        return String::from_utf8(message).map_err(std::io::Error::other);
                    }
                }
                8 => return Err(std::io::Error::other("the browser closed the connection")),
                9 => self.send_frame(10, &payload)?,
                _ => {}
            }
        }
    }
}

/// A headless Chromium with one page, and the DevTools session of that page.
pub struct Browser {
    child: Child,
    ws: Ws,
    next_id: u64,
    /// Every event received so far (method, params).
    pub events: Vec<(String, Value)>,
    _profile: tempfile::TempDir,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The body of an HTTP GET on the DevTools port (read up to its Content-Length: the
/// server keeps the connection open).
fn http_get(port: u16, path: &str) -> std::io::Result<String> {
    let s = TcpStream::connect(("127.0.0.1", port))?;
    s.set_read_timeout(Some(Duration::from_secs(10)))?;
    let mut w = s.try_clone()?;
    write!(
        w,
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n"
    )?;
    let mut r = BufReader::new(s);
    let mut length = 0usize;
    loop {
        let mut line = String::new();
        if r.read_line(&mut line)? == 0 {
            break;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some((k, v)) = line.split_once(':') {
            if k.eq_ignore_ascii_case("content-length") {
                length = v.trim().parse().unwrap_or(0);
            }
        }
    }
    let mut body = vec![0u8; length];
    r.read_exact(&mut body)?;
    Ok(String::from_utf8_lossy(&body).into_owned())
}

impl Browser {
    /// Starts `exe` headless (`--headless=new --no-sandbox --enable-unsafe-swiftshader
    /// --use-angle=swiftshader`, a `width`×`height` window) on about:blank and attaches
    /// to its page, with Runtime, Log and Page events on.
    pub fn launch(exe: &Path, width: u32, height: u32) -> Self {
        let profile = tempfile::tempdir().unwrap();
        let mut child = Command::new(exe)
            .args([
                "--headless=new",
                "--no-sandbox",
                "--enable-unsafe-swiftshader",
                "--use-angle=swiftshader",
                "--remote-debugging-port=0",
                "--no-first-run",
                "--no-default-browser-check",
                "--disable-extensions",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--hide-scrollbars",
                "--mute-audio",
                "--force-device-scale-factor=1",
                &format!("--window-size={width},{height}"),
                &format!("--user-data-dir={}", profile.path().display()),
                "about:blank",
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", exe.display()));
        let port_file = profile.path().join("DevToolsActivePort");
        let start = Instant::now();
        let port: u16 = loop {
            if let Ok(t) = std::fs::read_to_string(&port_file) {
                if let Some(p) = t.lines().next().and_then(|l| l.trim().parse().ok()) {
                    break p;
                }
            }
            if let Ok(Some(status)) = child.try_wait() {
                panic!("{} exited at start: {status}", exe.display());
            }
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "Chromium wrote no DevToolsActivePort in 30 s"
            );
            std::thread::sleep(Duration::from_millis(50));
        };
        let ws_url = loop {
            let list = http_get(port, "/json/list").unwrap_or_default();
            let page = serde_json::from_str::<Value>(&list).ok().and_then(|v| {
                v.as_array()?
                    .iter()
                    .find(|t| t["type"] == "page")
                    .and_then(|t| t["webSocketDebuggerUrl"].as_str().map(String::from))
            });
            if let Some(u) = page {
                break u;
            }
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "no page target in 30 s: {list}"
            );
            std::thread::sleep(Duration::from_millis(50));
        };
        let ws = Ws::connect(&ws_url).expect("DevTools WebSocket");
        ws.stream
            .set_read_timeout(Some(Duration::from_secs(60)))
            .unwrap();
        let mut b = Self {
            child,
            ws,
            next_id: 0,
            events: Vec::new(),
            _profile: profile,
        };
        for m in ["Runtime.enable", "Log.enable", "Page.enable"] {
            b.call(m, json!({}));
        }
        // The window's size is not the page's (headless keeps room for its chrome): fix
        // the viewport itself.
        b.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": width, "height": height, "deviceScaleFactor": 1, "mobile": false}),
        );
        b
    }

    /// Calls `method` and returns its result (panics on a protocol error).
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        self.ws
            .send(&json!({"id": id, "method": method, "params": params}).to_string())
            .expect("send to DevTools");
        loop {
            let msg: Value = serde_json::from_str(&self.ws.recv().expect("DevTools answer"))
                .expect("DevTools sends JSON");
            if msg["id"] == id {
                if let Some(e) = msg.get("error") {
                    panic!("{method}: {e}");
                }
                return msg["result"].clone();
            }
            if let Some(m) = msg["method"].as_str() {
                self.events.push((m.to_string(), msg["params"].clone()));
            }
        }
    }

    /// Waits for the event `method` (one received earlier counts once).
    pub fn wait_event(&mut self, method: &str) -> Value {
        if let Some(i) = self.events.iter().position(|(m, _)| m == method) {
            return self.events.remove(i).1;
        }
        loop {
            let msg: Value = serde_json::from_str(&self.ws.recv().expect("DevTools event"))
                .expect("DevTools sends JSON");
            if let Some(m) = msg["method"].as_str() {
                if m == method {
                    return msg["params"].clone();
                }
                self.events.push((m.to_string(), msg["params"].clone()));
            }
        }
    }

    /// Opens `file` and waits for its load event.
    pub fn open(&mut self, file: &Path, query: &str) {
        self.events.retain(|(m, _)| m != "Page.loadEventFired");
        let url = format!("file://{}{query}", file.canonicalize().unwrap().display());
        self.call("Page.navigate", json!({"url": url}));
        self.wait_event("Page.loadEventFired");
    }

    /// Evaluates `expression` in the page (promises awaited) and returns its value.
    pub fn eval(&mut self, expression: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "returnByValue": true, "awaitPromise": true}),
        );
        if let Some(e) = r.get("exceptionDetails") {
            panic!("{expression}: {e}");
        }
        r["result"]["value"].clone()
    }

    /// Console errors, uncaught exceptions and error log entries received so far.
    pub fn page_errors(&self) -> Vec<String> {
        self.events
            .iter()
            .filter_map(|(m, p)| match m.as_str() {
                "Runtime.exceptionThrown" => Some(p["exceptionDetails"].to_string()),
                "Runtime.consoleAPICalled" if p["type"] == "error" || p["type"] == "assert" => {
                    Some(p["args"].to_string())
                }
                "Log.entryAdded" if p["entry"]["level"] == "error" => Some(p["entry"].to_string()),
                _ => None,
            })
            .collect()
    }

    /// A PNG screenshot of the page: (width, height, RGBA pixels).
    pub fn screenshot(&mut self) -> (u32, u32, Vec<u8>, Vec<u8>) {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let png_bytes = base64_decode(r["data"].as_str().expect("screenshot data"));
        let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes.clone()));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("PNG size")];
        let info = reader.next_frame(&mut buf).expect("PNG frame");
        buf.truncate(info.buffer_size());
        let rgba = match info.color_type {
            png::ColorType::Rgba => buf,
            png::ColorType::Rgb => buf
                .chunks(3)
                .flat_map(|c| [c[0], c[1], c[2], 255])
                .collect(),
            other => panic!("unexpected PNG colour type {other:?}"),
        };
        (info.width, info.height, rgba, png_bytes)
    }
}

/// Standard base64 (with padding), as DevTools sends binary data.
pub fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => (c - b'A') as u32,
            b'a'..=b'z' => (c - b'a' + 26) as u32,
            b'0'..=b'9' => (c - b'0' + 52) as u32,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => panic!("not base64: {c}"),
        }
    };
    let bytes: Vec<u8> = s
        .bytes()
        .filter(|c| !c.is_ascii_whitespace() && *c != b'=')
        .collect();
    let mut out = Vec::with_capacity(bytes.len() * 3 / 4);
    for chunk in bytes.chunks(4) {
        let mut n = 0u32;
        for (i, c) in chunk.iter().enumerate() {
            n |= val(*c) << (18 - 6 * i);
        }
        for k in 0..chunk.len().saturating_sub(1) {
            out.push((n >> (16 - 8 * k)) as u8);
        }
    }
    out
}
