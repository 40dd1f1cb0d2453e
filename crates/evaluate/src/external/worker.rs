//! One worker process: started with the backend's command, greeted with
//! the handshake, then asked one trial at a time over stdin/stdout; its
//! stderr goes to its log file, where gaitlab also notes what it did to it.
//!
//! Reading stdout blocks, so a thread per process reads it line by line into
//! a channel; waiting for an answer is then `recv_timeout`, which is how a
//! hung worker is noticed. A killed process closes its stdout, which ends
//! that thread.

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use features::{Context, TrialOutcome};

use super::protocol::{self, Contract, Fault};
use super::spec::ExternalBackend;

/// Answers are a few hundred bytes; a longer line is a runaway print.
const MAX_LINE: usize = 1 << 20;
/// How long a worker whose stdout closed may take to exit (its exit status
/// is part of the stored reason, so wait for it generously).
const EXIT_GRACE: Duration = Duration::from_secs(5);
/// Lines of a worker's log quoted in a start-up error.
const LOG_TAIL_LINES: usize = 15;

/// What the reader thread saw.
enum Line {
    Text(String),
    Closed,
    TooLong,
    NotUtf8,
    Failed(String),
}

/// Why a trial got no trustworthy answer. The texts are stored as reasons,
/// so they hold nothing that depends on scheduling (no ids, no worker
/// numbers, no process ids).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrialFault {
    #[error("no answer within {0} s (backend.timeout)")]
    Timeout(f64),
    #[error("it exited before answering ({0})")]
    Exited(String),
    #[error(transparent)]
    Protocol(#[from] Fault),
    #[error("it printed a line longer than {} bytes", MAX_LINE)]
    TooLong,
    #[error("it printed bytes that are not UTF-8")]
    NotUtf8,
    #[error("reading its output failed: {0}")]
    Read(String),
}

/// A worker could not be started: the run cannot go on without it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("external worker `{command}` (log: {}): {message}", log.display())]
pub struct StartError {
    pub command: String,
    pub log: PathBuf,
    pub message: String,
    /// Whether the config and the worker disagree (bad input, exit 2),
    /// rather than the worker failing.
    pub usage: bool,
}

pub struct Worker {
    child: Child,
    /// None once closed, which asks the worker to exit.
    stdin: Option<ChildStdin>,
    lines: Receiver<Line>,
    /// gaitlab's notes go to the same file as the worker's stderr.
    log: File,
    next_id: u64,
}

impl Worker {
    /// Starts a worker and completes the handshake.
    pub fn start(
        backend: &ExternalBackend,
        duration: f64,
        log_path: &Path,
    ) -> Result<Worker, StartError> {
        let fail = |message: String, usage: bool| StartError {
            command: backend.command_line(),
            log: log_path.to_owned(),
            message,
            usage,
        };
        let mut log = open_log(log_path)
            .map_err(|e| fail(format!("cannot open its log file: {e}"), false))?;
        let stderr =
            log.try_clone().map_err(|e| fail(format!("cannot share its log file: {e}"), false))?;
        let _ = writeln!(
            log,
            "[gaitlab] starting `{}` in {}",
            backend.command_line(),
            backend.cwd.display()
        );
        let mut command = Command::new(&backend.command[0]);
        command
            .args(&backend.command[1..])
            .current_dir(&backend.cwd)
            .envs(&backend.env)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(stderr);
        // In its own process group, ended with gaitlab (see `process`).
        let mut child = super::process::spawn(command)
            .map_err(|e| fail(format!("cannot start it: {e}"), true))?;
        let stdin = child.stdin.take().expect("stdin is piped");
        let stdout = child.stdout.take().expect("stdout is piped");
        let lines = read_lines(stdout);
        let mut worker = Worker { child, stdin: Some(stdin), lines, log, next_id: 0 };

        let started = Instant::now();
        let reply = worker
            .send(&protocol::hello(backend, duration))
            .and_then(|()| worker.receive(backend.startup_timeout));
        let reply = match reply {
            Ok(line) => line,
            Err(fault) => {
                let fault = match fault {
                    TrialFault::Timeout(s) => {
                        format!("no handshake answer within {s} s (backend.startup_timeout)")
                    }
                    other => other.to_string(),
                };
                worker.kill("it failed the handshake");
                return Err(fail(format!("{fault}{}", log_tail(log_path)), false));
            }
        };
        if let Err(error) = protocol::check_hello_reply(&reply, backend) {
            worker.kill("it failed the handshake");
            let usage = !matches!(error, protocol::HandshakeError::Garbage(_));
            return Err(fail(error.to_string(), usage));
        }
        worker.note(&format!("handshake done in {:.3} s", started.elapsed().as_secs_f64()));
        Ok(worker)
    }

    /// Runs one trial: the full parameter vector named by `names`.
    pub fn trial(
        &mut self,
        names: &[&str],
        params: &[f64],
        context: &Context,
        contract: &Contract,
        timeout: f64,
    ) -> Result<TrialOutcome, TrialFault> {
        self.next_id += 1;
        let id = self.next_id;
        self.send(&protocol::request(id, names, params, context, contract.duration))?;
        let line = self.receive(timeout)?;
        protocol::answer(&line, id, contract).map_err(|fault| {
            if let Fault::WrongId { expected, found } = fault {
                self.note(&format!("request {expected} was answered with id {found}"));
            }
            TrialFault::Protocol(fault)
        })
    }

    fn send(&mut self, line: &str) -> Result<(), TrialFault> {
        let stdin = self.stdin.as_mut().expect("input is open until the end");
        let sent = stdin
            .write_all(line.as_bytes())
            .and_then(|()| stdin.write_all(b"\n"))
            .and_then(|()| stdin.flush());
        // A failed write means the worker is gone: say how it ended.
        sent.map_err(|_| TrialFault::Exited(self.exit_status()))
    }

    fn receive(&mut self, timeout: f64) -> Result<String, TrialFault> {
        match self.lines.recv_timeout(Duration::from_secs_f64(timeout)) {
            Ok(Line::Text(line)) => Ok(line),
            Ok(Line::Closed) | Err(RecvTimeoutError::Disconnected) => {
                Err(TrialFault::Exited(self.exit_status()))
            }
            Ok(Line::TooLong) => Err(TrialFault::TooLong),
            Ok(Line::NotUtf8) => Err(TrialFault::NotUtf8),
            Ok(Line::Failed(error)) => Err(TrialFault::Read(error)),
            Err(RecvTimeoutError::Timeout) => Err(TrialFault::Timeout(timeout)),
        }
    }

    /// How the process ended, once its output closed (waiting a little:
    /// the output closes just before the exit).
    fn exit_status(&mut self) -> String {
        match wait_until(&mut self.child, Instant::now() + EXIT_GRACE) {
            Some(status) => status.to_string(),
            None => "it closed its output but kept running".to_owned(),
        }
    }

    /// Writes a line of gaitlab's own to the worker's log.
    pub fn note(&mut self, text: &str) {
        let _ = writeln!(self.log, "[gaitlab] {text}");
    }

    /// Kills the worker (and its process group) now.
    pub fn kill(mut self, why: &str) {
        self.note(&format!("killing the worker: {why}"));
        // Drop does the killing.
    }

    /// Asks the worker to exit (closes its stdin); see [`Worker::finish`].
    pub fn close_input(&mut self) {
        self.stdin = None;
    }

    /// Waits until `deadline` for the worker to exit after
    /// [`Worker::close_input`], then kills it.
    pub fn finish(mut self, deadline: Instant) {
        self.close_input();
        if let Some(status) = wait_until(&mut self.child, deadline) {
            self.note(&format!("the worker exited ({status})"));
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(Some(_))) {
            super::process::forget(self.child.id());
            return;
        }
        super::process::kill_group(self.child.id());
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn open_log(path: &Path) -> std::io::Result<File> {
    if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)?;
    }
    // Appended: restarts and later commands on the same store keep the history.
    File::options().create(true).append(true).open(path)
}

/// The last lines of a log, to show with a start-up error.
fn log_tail(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with("[gaitlab]")).collect();
    let tail = &lines[lines.len().saturating_sub(LOG_TAIL_LINES)..];
    if tail.is_empty() {
        String::new()
    } else {
        format!("; the end of its log:\n    {}", tail.join("\n    "))
    }
}

fn wait_until(child: &mut Child, deadline: Instant) -> Option<std::process::ExitStatus> {
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return Some(status),
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(5)),
            _ => return None,
        }
    }
}

/// Reads `stdout` line by line on its own thread.
fn read_lines(stdout: impl Read + Send + 'static) -> Receiver<Line> {
    let (sender, receiver) = channel();
    std::thread::Builder::new()
        .name("gaitlab-worker-stdout".into())
        .spawn(move || {
            let mut reader = BufReader::new(stdout);
            loop {
                let mut buffer = Vec::new();
                let line =
                    match (&mut reader).take(MAX_LINE as u64 + 1).read_until(b'\n', &mut buffer) {
                        Ok(0) => Line::Closed,
                        Ok(_) if buffer.len() > MAX_LINE => Line::TooLong,
                        Ok(_) => {
                            while buffer.last().is_some_and(|b| matches!(b, b'\n' | b'\r')) {
                                buffer.pop();
                            }
                            String::from_utf8(buffer).map_or(Line::NotUtf8, Line::Text)
                        }
                        Err(error) => Line::Failed(error.to_string()),
                    };
                let last = !matches!(line, Line::Text(_));
                if sender.send(line).is_err() || last {
                    return;
                }
            }
        })
        .expect("a thread to read a worker's output");
    receiver
}
