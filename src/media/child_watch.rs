//! Watching the media's child processes (render workers, ffmpeg, ffprobe): each one's standard
//! error drained by a thread of its own into a bounded tail (so a child that writes much there
//! can never block on a full pipe, and what it said last can be shown when it fails), and a
//! child waited for within a deadline, killed and reaped when it does not exit in time.

use std::io::Read;
use std::process::{Child, ExitStatus};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Bytes of a child's standard error kept: the last 4 KiB.
pub(crate) const TAIL_BYTES: usize = 4096;

/// Characters of the tail an error message shows (on one line).
const SHOWN_CHARS: usize = 300;

/// A child's output pipe (its standard error, or ffprobe's small standard output), read to its
/// end by a thread of its own; the last [`TAIL_BYTES`] kept. Clones share the tail.
#[derive(Clone)]
pub(crate) struct PipeTail {
    shared: Arc<Shared>,
}

struct Shared {
    bytes: Mutex<Vec<u8>>,
    ended: AtomicBool,
}

impl PipeTail {
    /// Starts draining `pipe` (nothing when the child has none).
    pub(crate) fn drain(pipe: Option<impl Read + Send + 'static>) -> Self {
        let shared = Arc::new(Shared {
            bytes: Mutex::new(Vec::new()),
            ended: AtomicBool::new(pipe.is_none()),
        });
        if let Some(mut input) = pipe {
            let shared = Arc::clone(&shared);
            std::thread::spawn(move || {
                let mut buf = [0u8; 8192];
                loop {
                    match input.read(&mut buf) {
                        Ok(0) => break,
                        Ok(n) => keep_last(&shared.bytes, &buf[..n]),
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                        Err(_) => break,
                    }
                }
                shared.ended.store(true, Ordering::SeqCst);
            });
        }
        Self { shared }
    }

    /// Waits until the pipe ended (the child exited, or closed it), at most `within`: a
    /// grandchild that kept it open does not hold the caller.
    pub(crate) fn settle(&self, within: Duration) {
        let deadline = Instant::now() + within;
        while !self.shared.ended.load(Ordering::SeqCst) && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// The bytes kept, as text.
    pub(crate) fn text(&self) -> String {
        let bytes = self
            .shared
            .bytes
            .lock()
            .map(|t| t.clone())
            .unwrap_or_default();
        String::from_utf8_lossy(&bytes).into_owned()
    }

    /// What the child wrote last, on one line: `; its standard error ends: ...`, or nothing
    /// when it wrote nothing.
    pub(crate) fn shown(&self) -> String {
        let text = self.text();
        let lines: Vec<&str> = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        if lines.is_empty() {
            return String::new();
        }
        let joined = lines.join(" | ");
        let chars = joined.chars().count();
        let shown: String = if chars > SHOWN_CHARS {
            let skip = chars - SHOWN_CHARS;
            format!("...{}", joined.chars().skip(skip).collect::<String>())
        } else {
            joined
        };
        format!("; its standard error ends: {shown}")
    }
}

/// Appends `bytes` to `tail`, keeping its last [`TAIL_BYTES`].
fn keep_last(tail: &Mutex<Vec<u8>>, bytes: &[u8]) {
    let Ok(mut t) = tail.lock() else { return };
    t.extend_from_slice(bytes);
    if t.len() > TAIL_BYTES {
        let cut = t.len() - TAIL_BYTES;
        t.drain(..cut);
    }
}

/// Waits for `child` to exit until `deadline`, polling (the lock is never held while waiting,
/// so another thread may kill it meanwhile). `None` when it is still running at the deadline.
pub(crate) fn wait_until(
    child: &Mutex<Child>,
    deadline: Instant,
) -> std::io::Result<Option<ExitStatus>> {
    loop {
        let status = match child.lock() {
            Ok(mut c) => c.try_wait()?,
            Err(_) => return Err(std::io::Error::other("its state is unknown")),
        };
        if status.is_some() || Instant::now() >= deadline {
            return Ok(status);
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Kills `child` (also when it is stopped: SIGKILL needs no cooperation) and reaps it.
pub(crate) fn kill(child: &Mutex<Child>) {
    if let Ok(mut c) = child.lock() {
        let _ = c.kill();
        let _ = c.wait();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tail_keeps_the_last_bytes_on_one_line() {
        let text = format!("{}\nfirst\n\nlast words\n", "x".repeat(10 * TAIL_BYTES));
        let tail = PipeTail::drain(Some(std::io::Cursor::new(text.into_bytes())));
        tail.settle(Duration::from_secs(5));
        assert_eq!(tail.shared.bytes.lock().unwrap().len(), TAIL_BYTES);
        let shown = tail.shown();
        assert!(shown.ends_with("| first | last words"), "{shown}");
        assert!(
            shown.starts_with("; its standard error ends: ..."),
            "{shown}"
        );
        assert!(!shown.contains('\n'));
        assert!(shown.len() < SHOWN_CHARS + 60, "{}", shown.len());
    }

    #[test]
    fn nothing_written_shows_nothing() {
        let tail = PipeTail::drain(Some(std::io::Cursor::new(b"\n \n".to_vec())));
        tail.settle(Duration::from_secs(5));
        assert_eq!(tail.shown(), "");
        assert_eq!(PipeTail::drain(None::<std::io::Empty>).shown(), "");
    }
}
