//! Just enough WebDriver (W3C, as chromedriver speaks it) over a plain TCP
//! socket to open a page in headless Chromium, run scripts in it, read its
//! console and take screenshots; no client crate needed. The report's and
//! the CLI's browser tests use it.

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// The flags the project's browser tests run Chromium with: no sandbox
/// (containers), no GPU, nothing that reaches the network.
pub const CHROMIUM_FLAGS: [&str; 8] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-dev-shm-usage",
];

fn find(candidates: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    candidates.iter().find_map(|name| {
        let name = Path::new(name);
        if name.is_absolute() {
            return name.is_file().then(|| name.to_path_buf());
        }
        std::env::split_paths(&path).map(|dir| dir.join(name)).find(|p| p.is_file())
    })
}

/// Chromium's binary and chromedriver, if both are installed. The real
/// binary is preferred over Debian's `/usr/bin/chromium` launcher script,
/// which rewrites the argument list. `GAITLAB_TEST_CHROMIUM` may name the
/// browser binary, or be `none` to skip the browser tests.
pub fn installed() -> Option<(PathBuf, PathBuf)> {
    let chosen = std::env::var("GAITLAB_TEST_CHROMIUM").ok();
    if chosen.as_deref() == Some("none") {
        return None;
    }
    let browser = match chosen {
        Some(path) => Some(PathBuf::from(path)).filter(|p| p.is_file())?,
        None => {
            find(&["/usr/lib/chromium/chromium", "chromium", "chromium-browser", "google-chrome"])?
        }
    };
    let driver = find(&["chromedriver", "/usr/lib/chromium/chromedriver"])?;
    Some((browser, driver))
}

pub struct Browser {
    driver: Child,
    port: u16,
    session: String,
}

impl Browser {
    /// Starts chromedriver and a headless Chromium with a fresh profile in
    /// `profile` and a `width` × `height` window.
    pub fn start(
        browser: &Path,
        driver: &Path,
        profile: &Path,
        (width, height): (u32, u32),
    ) -> Browser {
        let port = TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
        let driver = Command::new(driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let mut browser_session = Browser { driver, port, session: String::new() };
        let deadline = Instant::now() + Duration::from_secs(20);
        while browser_session.request("GET", "/status", None).is_err() {
            assert!(Instant::now() < deadline, "chromedriver did not answer within 20 s");
            std::thread::sleep(Duration::from_millis(100));
        }
        let mut args: Vec<String> = CHROMIUM_FLAGS.iter().map(|s| s.to_string()).collect();
        args.push(format!("--user-data-dir={}", profile.display()));
        args.push(format!("--window-size={width},{height}"));
        let capabilities = json!({ "capabilities": { "alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": { "binary": browser.display().to_string(), "args": args },
            "goog:loggingPrefs": { "browser": "ALL" },
        }}});
        let answer = browser_session.call("POST", "/session", Some(capabilities));
        browser_session.session = answer["sessionId"].as_str().expect("a session id").to_string();
        browser_session
    }

    pub fn open(&self, url: &str) {
        self.call("POST", &self.path("url"), Some(json!({ "url": url })));
    }

    /// Runs `script` (a function body; `return` gives the value) in the page.
    pub fn script(&self, script: &str) -> Value {
        self.call("POST", &self.path("execute/sync"), Some(json!({ "script": script, "args": [] })))
    }

    /// Waits until `condition` (a JS expression) is true, up to 20 s.
    pub fn wait_for(&self, condition: &str) {
        let deadline = Instant::now() + Duration::from_secs(20);
        while self.script(&format!("return Boolean({condition});")) != json!(true) {
            assert!(Instant::now() < deadline, "the page never satisfied `{condition}`");
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// A PNG of the visible part of the page.
    pub fn screenshot(&self) -> Vec<u8> {
        let encoded = self.call("GET", &self.path("screenshot"), None);
        decode_base64(encoded.as_str().expect("base64 text"))
    }

    /// The console's entries since the last call: (level, message).
    pub fn console(&self) -> Vec<(String, String)> {
        let entries = self.call("POST", &self.path("se/log"), Some(json!({ "type": "browser" })));
        entries
            .as_array()
            .into_iter()
            .flatten()
            .map(|e| {
                (
                    e["level"].as_str().unwrap_or("").to_string(),
                    e["message"].as_str().unwrap_or("").to_string(),
                )
            })
            .collect()
    }

    fn path(&self, command: &str) -> String {
        format!("/session/{}/{command}", self.session)
    }

    /// A command's `value`; panics with WebDriver's message on an error.
    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let answer =
            self.request(method, path, body).unwrap_or_else(|e| panic!("{method} {path}: {e}"));
        let value = answer.get("value").cloned().unwrap_or(Value::Null);
        if let Some(error) = value.get("error") {
            panic!("{method} {path}: {error}: {}", value["message"]);
        }
        value
    }

    fn request(&self, method: &str, path: &str, body: Option<Value>) -> Result<Value, String> {
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).map_err(|e| e.to_string())?;
        stream.set_read_timeout(Some(Duration::from_secs(60))).map_err(|e| e.to_string())?;
        let body = body.map(|b| b.to_string()).unwrap_or_default();
        let request = format!(
            "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: application/json; charset=utf-8\r\n\
             Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
            self.port,
            body.len()
        );
        stream.write_all(request.as_bytes()).map_err(|e| e.to_string())?;
        // chromedriver keeps the connection open whatever we ask, so read
        // the header, then exactly Content-Length bytes.
        let mut answer = Vec::new();
        let mut buffer = [0u8; 65536];
        let content = loop {
            let n = stream.read(&mut buffer).map_err(|e| e.to_string())?;
            if n == 0 {
                return Err("connection closed before the answer was complete".into());
            }
            answer.extend_from_slice(&buffer[..n]);
            let Some(split) = answer.windows(4).position(|w| w == b"\r\n\r\n") else { continue };
            let head = String::from_utf8_lossy(&answer[..split]).to_ascii_lowercase();
            let length = head
                .lines()
                .find_map(|line| line.strip_prefix("content-length:"))
                .and_then(|v| v.trim().parse::<usize>().ok())
                .ok_or("no Content-Length in the answer")?;
            if answer.len() >= split + 4 + length {
                break answer[split + 4..split + 4 + length].to_vec();
            }
        };
        serde_json::from_slice(&content)
            .map_err(|e| format!("{e}: {}", String::from_utf8_lossy(&content)))
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = self.request("DELETE", &format!("/session/{}", self.session), None);
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

pub fn decode_base64(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let digits: Vec<u8> =
        text.bytes().filter(|c| !c.is_ascii_whitespace() && *c != b'=').map(value).collect();
    digits
        .chunks(4)
        .flat_map(|chunk| {
            let n =
                chunk.iter().enumerate().fold(0u32, |n, (i, &d)| n | (d as u32) << (18 - 6 * i));
            (0..chunk.len().saturating_sub(1)).map(move |i| (n >> (16 - 8 * i)) as u8)
        })
        .collect()
}
