//! Worker processes never outlive gaitlab, however it ends.
//!
//! Each worker runs in a process group of its own (so that a kill reaches
//! what it started too, a shell script's simulator say), which also keeps
//! the terminal's Ctrl-C from reaching it directly. So gaitlab ends its
//! workers itself:
//!
//! - when it drops a [`Worker`](super::worker::Worker) (the end of a
//!   command, a fault, an error): it kills the worker's group;
//! - on SIGINT, SIGTERM and SIGHUP (Ctrl-C, `kill`, a closed terminal): a
//!   signal handler kills every worker's group, then gaitlab ends by that
//!   signal as it would have without the handler;
//! - on Linux, when gaitlab dies by any other means (SIGKILL, a crash),
//!   the kernel sends SIGKILL to each worker (`PR_SET_PDEATHSIG`). The
//!   kernel sends it when the *thread* that started the worker ends, so
//!   every worker is started by one thread that lives as long as gaitlab.
//!   Processes the worker started itself are not reached this way: a
//!   worker script should `exec` its simulator (docs/external-trials.md).

use std::io;
use std::process::{Child, Command};
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::mpsc::{Sender, channel};
use std::sync::{Mutex, Once, OnceLock};

/// Process groups of running workers (0: a free slot), read by the signal
/// handler, which may not take locks or allocate.
static GROUPS: [AtomicI32; MAX_WORKERS] = [const { AtomicI32::new(0) }; MAX_WORKERS];

/// Worker processes tracked at once: those of `--workers`, and room for restarts.
const MAX_WORKERS: usize = 4 * crate::MAX_WORKERS;

type Request = (Command, Sender<io::Result<Child>>);

/// Starts `command` as a worker: in its own process group, ended with
/// gaitlab (see the module's documentation).
pub(crate) fn spawn(mut command: Command) -> io::Result<Child> {
    #[cfg(unix)]
    std::os::unix::process::CommandExt::process_group(&mut command, 0);
    #[cfg(target_os = "linux")]
    die_with_parent(&mut command);
    #[cfg(unix)]
    install_handlers();
    let child =
        if cfg!(target_os = "linux") { spawner_thread(command)? } else { command.spawn()? };
    register(child.id());
    Ok(child)
}

/// Kills the process group of the worker `pid` (started by [`spawn`]) and
/// forgets it.
pub(crate) fn kill_group(pid: u32) {
    #[cfg(unix)]
    if let Ok(pid) = i32::try_from(pid) {
        // SAFETY: kill(2) has no memory effects; a group that is gone is ESRCH.
        unsafe { libc::kill(-pid, libc::SIGKILL) };
    }
    forget(pid);
}

/// Forgets a worker that ended (its group is not killed again).
pub(crate) fn forget(pid: u32) {
    let Ok(pid) = i32::try_from(pid) else { return };
    for slot in &GROUPS {
        if slot.compare_exchange(pid, 0, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
            return;
        }
    }
}

fn register(pid: u32) {
    let Ok(pid) = i32::try_from(pid) else { return };
    // When every slot is taken the worker is still ended on drop and by
    // the kernel; only the signal handler misses it.
    let _ = GROUPS
        .iter()
        .find(|slot| slot.compare_exchange(0, pid, Ordering::SeqCst, Ordering::SeqCst).is_ok());
}

/// Spawns on the one thread that starts every worker and never ends.
fn spawner_thread(command: Command) -> io::Result<Child> {
    static SPAWNER: OnceLock<Mutex<Sender<Request>>> = OnceLock::new();
    let spawner = SPAWNER.get_or_init(|| {
        let (requests, received) = channel::<Request>();
        std::thread::Builder::new()
            .name("gaitlab-worker-spawner".into())
            .spawn(move || {
                for (mut command, reply) in received {
                    let _ = reply.send(command.spawn());
                }
            })
            .expect("a thread to start the worker processes");
        Mutex::new(requests)
    });
    let (reply, answer) = channel();
    spawner
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .send((command, reply))
        .map_err(|_| io::Error::other("the thread that starts workers has ended"))?;
    answer.recv().map_err(|_| io::Error::other("the thread that starts workers has ended"))?
}

#[cfg(target_os = "linux")]
fn die_with_parent(command: &mut Command) {
    use std::os::unix::process::CommandExt;
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: between fork and exec the closure calls only async-signal-safe
    // functions (prctl, getppid, _exit) and allocates nothing.
    unsafe {
        command.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(io::Error::last_os_error());
            }
            // gaitlab died before the prctl took effect: nobody would end us.
            if libc::getppid() != parent {
                libc::_exit(1);
            }
            Ok(())
        });
    }
}

/// The handler of SIGINT, SIGTERM and SIGHUP, where their action is still
/// the default (the process ends); an action set by someone else stays.
#[cfg(unix)]
fn install_handlers() {
    static INSTALLED: Once = Once::new();
    INSTALLED.call_once(|| {
        for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            // SAFETY: plain sigaction(2) calls on zeroed, then filled, structs.
            unsafe {
                let mut current: libc::sigaction = std::mem::zeroed();
                if libc::sigaction(signal, std::ptr::null(), &mut current) != 0
                    || current.sa_sigaction != libc::SIG_DFL
                {
                    continue;
                }
                let mut action: libc::sigaction = std::mem::zeroed();
                action.sa_sigaction = end_workers as extern "C" fn(libc::c_int) as usize;
                libc::sigemptyset(&mut action.sa_mask);
                libc::sigaction(signal, &action, std::ptr::null_mut());
            }
        }
    });
}

/// Kills every worker's group, then ends gaitlab by `signal`, as the
/// default action would have (only async-signal-safe calls).
#[cfg(unix)]
extern "C" fn end_workers(signal: libc::c_int) {
    for slot in &GROUPS {
        let pid = slot.load(Ordering::SeqCst);
        if pid > 0 {
            // SAFETY: kill(2) is async-signal-safe.
            unsafe { libc::kill(-pid, libc::SIGKILL) };
        }
    }
    // SAFETY: signal(2) and raise(3) are async-signal-safe; the raised
    // signal is blocked until this handler returns, then ends the process.
    unsafe {
        libc::signal(signal, libc::SIG_DFL);
        libc::raise(signal);
    }
}
