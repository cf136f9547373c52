//! The render workers' watchdog: a worker that stops making progress — no ready answer to its
//! setup, no frame answered while frames are outstanding, no exit after its input ended — for
//! longer than the progress timeout (`output.child_timeout_s`) is killed (SIGKILL stops even a
//! stopped process) and reaped, and the pipeline fails with an error naming it, its process
//! and what it was doing. The clock restarts at every sign of progress; an idle worker (no
//! frame outstanding) is never timed out, and time its answers wait for the collector (the
//! frames' writer, or a busy ffmpeg, watched on its own) does not count against it. Its
//! start-up (exec, model load, GL context) has an allowance of its own,
//! [`WORKER_STARTUP_ALLOWANCE`] or the timeout if larger, so a short timeout bounds frames,
//! not a slow start on a loaded machine.

use std::collections::VecDeque;
use std::process::Child;
use std::sync::mpsc::{channel, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::child_watch::{kill, PipeTail};
use super::frame_job::{store, ErrorSlot};
use super::RenderError;

/// The least time a worker is given from its start to its ready answer (exec, model load, GL
/// context set-up); the progress timeout applies instead where it is larger.
pub const WORKER_STARTUP_ALLOWANCE: Duration = Duration::from_secs(10);

/// How long a worker may take to get ready with the progress timeout `timeout`.
pub(crate) fn startup_allowance(timeout: Duration) -> Duration {
    timeout.max(WORKER_STARTUP_ALLOWANCE)
}

/// Where a worker is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Started, not ready yet (loading the model, opening its GL context).
    Starting,
    /// Ready: rendering the frames it is sent.
    Working,
    /// Its input ended: answering what is left, then exiting.
    Exiting,
    /// Exited, or killed: nothing left to watch.
    Done,
}

#[derive(Debug)]
struct State {
    phase: Phase,
    /// The last sign of progress.
    since: Instant,
    /// Frames sent and not answered yet, oldest first (a worker answers in order).
    pending: VecDeque<usize>,
    /// An answer is being handed to the collector (waiting for it is not the worker's stall).
    delivering: bool,
}

/// What one worker is doing, as the pipeline and its reader thread tell it.
#[derive(Debug)]
pub(crate) struct Watch {
    state: Mutex<State>,
}

impl Watch {
    /// A worker just started.
    pub(crate) fn new() -> Self {
        Self {
            state: Mutex::new(State {
                phase: Phase::Starting,
                since: Instant::now(),
                pending: VecDeque::new(),
                delivering: false,
            }),
        }
    }

    fn with<T>(&self, f: impl FnOnce(&mut State) -> T) -> Option<T> {
        self.state.lock().ok().map(|mut s| f(&mut s))
    }

    /// It answered its setup: ready.
    pub(crate) fn ready(&self) {
        self.with(|s| {
            s.phase = Phase::Working;
            s.since = Instant::now();
        });
    }

    /// Frame `index` was sent to it (the clock starts if it was idle).
    pub(crate) fn sent(&self, index: usize) {
        self.with(|s| {
            if s.pending.is_empty() {
                s.since = Instant::now();
            }
            s.pending.push_back(index);
        });
    }

    /// It answered its oldest frame, now being handed to the collector.
    pub(crate) fn answered(&self) {
        self.with(|s| {
            s.pending.pop_front();
            s.delivering = true;
            s.since = Instant::now();
        });
    }

    /// The collector took the answer.
    pub(crate) fn delivered(&self) {
        self.with(|s| {
            s.delivering = false;
            s.since = Instant::now();
        });
    }

    /// Frames sent and not answered.
    pub(crate) fn outstanding(&self) -> usize {
        self.with(|s| s.pending.len()).unwrap_or(0)
    }

    /// Its input was closed: it answers what is left, then exits.
    pub(crate) fn closing(&self) {
        self.with(|s| {
            if s.phase != Phase::Done {
                s.phase = Phase::Exiting;
                s.since = Instant::now();
            }
        });
    }

    /// It exited, or was killed.
    pub(crate) fn done(&self) {
        self.with(|s| s.phase = Phase::Done);
    }

    /// How it stalled, when it has gone without progress for longer than it may at `now`
    /// (`timeout` once ready, [`startup_allowance`] while starting); `None` while it is within
    /// that, idle, or done.
    pub(crate) fn overdue(&self, now: Instant, timeout: Duration) -> Option<String> {
        self.with(|s| {
            if s.phase == Phase::Done || s.delivering {
                return None;
            }
            let allowed = match s.phase {
                Phase::Starting => startup_allowance(timeout),
                _ => timeout,
            };
            if now.saturating_duration_since(s.since) <= allowed {
                return None;
            }
            let doing = match (s.phase, s.pending.front()) {
                (Phase::Starting, _) => {
                    return Some(format!(
                        "no answer to its setup within {} s of its start (the start-up \
                         allowance: output.child_timeout_s, at least {} s)",
                        allowed.as_secs_f64(),
                        WORKER_STARTUP_ALLOWANCE.as_secs()
                    ))
                }
                (_, Some(frame)) => format!(
                    "rendering frame {frame} ({} frame(s) outstanding)",
                    s.pending.len()
                ),
                (Phase::Exiting, None) => "exiting after its last frame".to_string(),
                _ => return None,
            };
            Some(format!(
                "no progress for {} s (output.child_timeout_s) while {doing}",
                timeout.as_secs_f64()
            ))
        })
        .flatten()
    }
}

/// A worker as the watchdog sees it.
pub(crate) struct Watched {
    /// The worker, e.g. `render worker 2 (process 4242)`.
    pub(crate) who: String,
    /// Its process.
    pub(crate) child: Arc<Mutex<Child>>,
    /// What it is doing.
    pub(crate) watch: Arc<Watch>,
    /// Its standard error.
    pub(crate) stderr: PipeTail,
}

/// The thread that kills workers past the timeout; stopped when dropped.
pub(crate) struct Watchdog {
    stop: Option<Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl Watchdog {
    /// Watches `workers` with `timeout`, storing the error of a killed one in `error`.
    pub(crate) fn start(workers: Vec<Watched>, timeout: Duration, error: ErrorSlot) -> Self {
        let (stop, stopped) = channel::<()>();
        let tick = (timeout / 20).clamp(Duration::from_millis(5), Duration::from_millis(100));
        let thread = std::thread::spawn(move || loop {
            match stopped.recv_timeout(tick) {
                Err(RecvTimeoutError::Timeout) => check(&workers, timeout, &error),
                _ => return,
            }
        });
        Self {
            stop: Some(stop),
            thread: Some(thread),
        }
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.stop = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Kills every worker past the timeout, first storing its error (so it is the one reported,
/// not the closed pipe its death leaves).
fn check(workers: &[Watched], timeout: Duration, error: &ErrorSlot) {
    for w in workers {
        let Some(stall) = w.watch.overdue(Instant::now(), timeout) else {
            continue;
        };
        store(
            error,
            RenderError::Worker {
                who: w.who.clone(),
                message: format!("stopped answering: {stall}; killed it{}", w.stderr.shown()),
            },
        );
        kill(&w.child);
        w.watch.done();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Duration = Duration::from_secs(10);

    fn later() -> Instant {
        Instant::now() + T + Duration::from_secs(1)
    }

    #[test]
    fn a_worker_that_never_gets_ready_is_overdue() {
        let w = Watch::new();
        assert_eq!(w.overdue(Instant::now(), T), None);
        assert_eq!(
            w.overdue(later(), T).as_deref(),
            Some(
                "no answer to its setup within 10 s of its start (the start-up allowance: \
                 output.child_timeout_s, at least 10 s)"
            )
        );
    }

    #[test]
    fn a_short_timeout_does_not_cut_a_workers_start_up() {
        let short = Duration::from_millis(100);
        let w = Watch::new();
        let start = Instant::now();
        let at = |s: u64| start + Duration::from_secs(s);
        assert_eq!(w.overdue(at(2), short), None, "starting within 10 s");
        assert_eq!(w.overdue(at(9), short), None, "starting within 10 s");
        let stall = w.overdue(at(11), short).unwrap();
        assert!(stall.contains("within 10 s of its start"), "{stall}");
        let long = Duration::from_secs(20);
        assert_eq!(w.overdue(at(15), long), None, "a larger timeout applies");
        let stall = w.overdue(at(21), long).unwrap();
        assert!(stall.contains("within 20 s of its start"), "{stall}");
        w.ready();
        w.sent(0);
        let ready = Instant::now();
        assert_eq!(
            w.overdue(ready + Duration::from_secs(1), short).as_deref(),
            Some(
                "no progress for 0.1 s (output.child_timeout_s) while rendering frame 0 \
                 (1 frame(s) outstanding)"
            ),
            "once ready, the timeout"
        );
    }

    #[test]
    fn an_idle_worker_is_never_overdue_and_a_busy_one_names_its_oldest_frame() {
        let w = Watch::new();
        w.ready();
        assert_eq!(w.overdue(later(), T), None, "idle");
        w.sent(7);
        w.sent(8);
        assert_eq!(w.outstanding(), 2);
        assert_eq!(w.overdue(Instant::now(), T), None, "within the timeout");
        assert_eq!(
            w.overdue(later(), T).as_deref(),
            Some("no progress for 10 s (output.child_timeout_s) while rendering frame 7 (2 frame(s) outstanding)")
        );
        w.answered();
        assert_eq!(w.overdue(later(), T), None, "handing frame 7 over");
        w.delivered();
        assert_eq!(
            w.overdue(later(), T).as_deref(),
            Some("no progress for 10 s (output.child_timeout_s) while rendering frame 8 (1 frame(s) outstanding)")
        );
        w.answered();
        w.delivered();
        assert_eq!(w.outstanding(), 0);
        assert_eq!(w.overdue(later(), T), None, "idle again");
    }

    #[test]
    fn a_dropped_watchdog_stops_and_lets_go_of_its_workers() {
        let child = Arc::new(Mutex::new(
            std::process::Command::new("true").spawn().unwrap(),
        ));
        let watch = Arc::new(Watch::new());
        let worker = Watched {
            who: "render worker 1".into(),
            child: Arc::clone(&child),
            watch: Arc::clone(&watch),
            stderr: PipeTail::drain(None::<std::process::ChildStderr>),
        };
        let error: ErrorSlot = Arc::new(Mutex::new(None));
        let dog = Watchdog::start(vec![worker], T, error);
        assert_eq!(
            Arc::strong_count(&watch),
            2,
            "the watchdog's thread holds the worker"
        );
        drop(dog);
        // Dropping joins the thread, which drops its workers: nothing watches them any more.
        assert_eq!(Arc::strong_count(&watch), 1);
        assert_eq!(Arc::strong_count(&child), 1);
        child.lock().unwrap().wait().unwrap();
    }

    #[test]
    fn a_worker_that_does_not_exit_is_overdue_until_done() {
        let w = Watch::new();
        w.ready();
        w.closing();
        assert_eq!(w.overdue(Instant::now(), T), None);
        assert_eq!(
            w.overdue(later(), T).as_deref(),
            Some(
                "no progress for 10 s (output.child_timeout_s) while exiting after its last frame"
            )
        );
        w.done();
        assert_eq!(w.overdue(later(), T), None);
        w.closing();
        assert_eq!(w.overdue(later(), T), None, "done stays done");
    }

    #[test]
    fn the_clock_restarts_with_progress() {
        let w = Watch::new();
        w.ready();
        w.sent(1);
        let first = w.with(|s| s.since).unwrap();
        std::thread::sleep(Duration::from_millis(5));
        w.sent(2);
        assert_eq!(
            w.with(|s| s.since).unwrap(),
            first,
            "busy: the clock runs on"
        );
        w.answered();
        assert!(w.with(|s| s.since).unwrap() > first);
    }
}
