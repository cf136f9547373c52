//! MuJoCo's messages routed through the harness: warnings are kept (per thread) for the error
//! that stops the simulation, errors print one `Error: MuJoCo: ...` line (MuJoCo then ends the
//! process with exit code 1), and nothing is written to `MUJOCO_LOG.TXT` or printed by MuJoCo
//! itself.

use std::cell::RefCell;
use std::io::Write;
use std::sync::Once;

use mujoco_rs::prelude::*;

thread_local! {
    /// The last warning MuJoCo raised on this thread.
    static LAST_WARNING: RefCell<Option<String>> = const { RefCell::new(None) };
}

static INSTALL: Once = Once::new();

fn handler(message: &MjLogMessage) {
    let text = message.subject().trim().to_string();
    match message.level() {
        MjtLogLevel::mjLOG_WARNING => LAST_WARNING.with(|w| *w.borrow_mut() = Some(text)),
        MjtLogLevel::mjLOG_ERROR => {
            let _ = writeln!(std::io::stderr(), "Error: MuJoCo: {text}");
        }
        _ => {}
    }
}

/// Installs the handler, once per process, before the first model is loaded.
pub fn install_log_handler() {
    INSTALL.call_once(|| {
        // SAFETY: `Once` runs this before any thread of this process has touched MuJoCo: every
        // MuJoCo use in the crate starts with a model load, which calls this first and waits
        // for it. The handler only touches a thread-local and stderr.
        unsafe { set_log_handler(handler) };
    });
}

/// Takes the last warning MuJoCo raised on this thread, if any.
pub fn take_warning() -> Option<String> {
    LAST_WARNING.with(|w| w.borrow_mut().take())
}
