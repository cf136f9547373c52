//! Writing to the terminal without panicking: a closed pipe ends the program quietly (exit 1,
//! as command-line tools do), a full disk or another write error is reported once.

use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether `--quiet` was given: only errors are written.
static QUIET: AtomicBool = AtomicBool::new(false);

/// Writes only errors from now on (`--quiet`).
pub fn set_quiet() {
    QUIET.store(true, Ordering::Relaxed);
}

/// Whether only errors are written.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// Whether `--verbose` was given: what happens is written as it happens.
static VERBOSE: AtomicBool = AtomicBool::new(false);

/// Writes the details too from now on (`--verbose`).
pub fn set_verbose() {
    VERBOSE.store(true, Ordering::Relaxed);
}

/// Whether the details are written.
pub fn verbose() -> bool {
    VERBOSE.load(Ordering::Relaxed)
}

/// [`print()`], unless `--quiet` was given.
pub fn say(text: &str) -> std::io::Result<()> {
    if quiet() {
        return Ok(());
    }
    print(text)
}

/// A line of progress or of a summary on standard error, unless `--quiet` was given.
pub fn note_line(text: &str) {
    if !quiet() {
        error_line(text);
    }
}

/// Writes `text` to standard output (a newline added when missing).
pub fn print(text: &str) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    if !text.ends_with('\n') {
        out.write_all(b"\n")?;
    }
    out.flush()
}

/// `println!` that returns the write error instead of panicking, and is silent with
/// `--quiet`.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::console::say(&format!($($arg)*))
    };
}

/// Writes one line to standard error; errors are ignored (there is nowhere left to report).
pub fn error_line(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{text}");
    let _ = err.flush();
}

/// Whether the error chain holds a closed pipe.
fn broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Reports `e` and gives its exit code ([`crate::exit_code`]); a closed standard output ends
/// quietly with exit code 1.
pub fn fail(e: &anyhow::Error) -> ExitCode {
    if broken_pipe(e) {
        return ExitCode::FAILURE;
    }
    if e.downcast_ref::<std::io::Error>().is_some() {
        error_line(&format!("Error: cannot write to standard output: {e}"));
    } else {
        let text = stationarm::exec::join_causes(e.chain().map(|c| c.to_string()));
        error_line(&format!("Error: {text}"));
    }
    ExitCode::from(crate::exit_code::of(e))
}
