//! MuJoCo's error and warning hooks.
//!
//! By default a MuJoCo error ends the process and a warning is printed on
//! stdout (which would corrupt `--json` output). Here an error becomes a Rust
//! panic carrying [`MujocoError`], unwound through MuJoCo's C frames (built
//! with unwind tables, the way MuJoCo's own Python bindings throw through
//! them) and caught by the trial, which discards the broken `mjData`. Warnings
//! are silenced: the trial reads MuJoCo's per-data warning counters instead.

use std::cell::Cell;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Once;

/// Panic payload of a MuJoCo error raised during a trial.
#[derive(Debug, Clone)]
pub struct MujocoError(pub String);

// The legacy user hooks of MuJoCo's C API, declared here with the unwinding
// ABI so that a panic may leave `on_error` (mujoco-rs declares them "C").
unsafe extern "C" {
    static mut mju_user_error: Option<unsafe extern "C-unwind" fn(*const c_char)>;
    static mut mju_user_warning: Option<unsafe extern "C-unwind" fn(*const c_char)>;
}

unsafe extern "C-unwind" fn on_error(message: *const c_char) {
    // SAFETY: MuJoCo passes a NUL-terminated message.
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
    std::panic::panic_any(MujocoError(text));
}

unsafe extern "C-unwind" fn on_warning(_message: *const c_char) {}

/// Installs the hooks once per process; call before any MuJoCo work.
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // SAFETY: runs once, before this crate starts any MuJoCo work.
        unsafe {
            mju_user_error = Some(on_error);
            mju_user_warning = Some(on_warning);
        }
        // A MuJoCo error caught by `catch_mujoco` is data, not a crash:
        // keep the default report for every other panic.
        let default_hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let caught =
                CATCHING.with(Cell::get) && info.payload().downcast_ref::<MujocoError>().is_some();
            if !caught {
                default_hook(info);
            }
        }));
    });
}

thread_local! {
    static CATCHING: Cell<bool> = const { Cell::new(false) };
}

/// Runs `work`, turning a MuJoCo error or a panic inside it into `Err` with
/// its message.
pub fn catch_mujoco<T>(work: impl FnOnce() -> T) -> Result<T, String> {
    install();
    let outer = CATCHING.with(|c| c.replace(true));
    let result = catch_unwind(AssertUnwindSafe(work));
    CATCHING.with(|c| c.set(outer));
    result.map_err(|payload| panic_message(payload.as_ref()))
}

/// The message of a caught panic: MuJoCo's text or the panic's own.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(MujocoError(text)) = payload.downcast_ref::<MujocoError>() {
        format!("MuJoCo error: {text}")
    } else {
        panic_text(payload).map_or("panic".to_string(), |text| format!("panic: {text}"))
    }
}

/// The text a panic was raised with, if it was raised with text.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> Option<&str> {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
}
