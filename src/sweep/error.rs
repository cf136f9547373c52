//! Errors of sweeps and merges.

use std::path::PathBuf;

use crate::output::OutputError;

/// Why a sweep or a merge cannot go on.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The output folder cannot be used or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line of `runs.jsonl` (or a `sweep.json`) is not what a sweep writes.
    #[error("{path}, line {line}: {message}")]
    BadRecord {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// Why.
        message: String,
    },
    /// Shards of different sweeps.
    #[error(
        "{path} is a shard of another sweep: its {field} is {theirs}, the first shard's {ours}"
    )]
    Provenance {
        /// The shard folder.
        path: PathBuf,
        /// What differs.
        field: String,
        /// The first shard's value.
        ours: String,
        /// This shard's value.
        theirs: String,
    },
    /// A resumed sweep's settings differ from the interrupted one's.
    #[error("{path} holds a sweep with other settings ({field}: {theirs}, now {ours}); resume it with the same settings, or start a new one without --resume")]
    ResumeMismatch {
        /// The folder.
        path: PathBuf,
        /// What differs.
        field: String,
        /// The setting now.
        ours: String,
        /// The folder's.
        theirs: String,
    },
    /// `--resume` on a folder without a sweep.
    #[error(
        "{path} holds no sweep to resume (no .stationarm manifest of `walk sweep` and sweep.json)"
    )]
    NothingToResume {
        /// The folder.
        path: PathBuf,
    },
    /// The merged shards do not cover the sweep.
    #[error("{missing} of the sweep's {runs} runs are in none of the shards (e.g. run {first}); pass --allow-partial to merge what there is")]
    MissingRuns {
        /// Runs missing.
        missing: u64,
        /// Runs in the sweep.
        runs: u64,
        /// The first missing run.
        first: u64,
    },
    /// Two shards disagree about a run.
    #[error("{path}: run {run} differs from another shard's")]
    Conflict {
        /// The shard.
        path: PathBuf,
        /// The run.
        run: u64,
    },
    /// A run index beyond the sweep.
    #[error("{path}: run {run} is beyond the sweep's {runs} runs")]
    OutOfSweep {
        /// The shard.
        path: PathBuf,
        /// The run.
        run: u64,
        /// Runs in the sweep.
        runs: u64,
    },
    /// A replay reference that cannot be followed.
    #[error("cannot replay {what}: {reason}")]
    Replay {
        /// The reference given.
        what: String,
        /// Why.
        reason: String,
    },
}

pub(crate) fn io_at(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> SweepError {
    let path = path.into();
    move |source| SweepError::Io { path, source }
}
