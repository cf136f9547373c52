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
    /// A `sweep.json` with a number outside the range a sweep can be given.
    #[error(
        "{path}: its {field} {message}, which no sweep can have; the file was edited or corrupted"
    )]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// The field.
        field: String,
        /// The range and the value.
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
    /// A resumed sweep whose files changed since it ran.
    #[error("{path} holds a sweep whose {file} changed since it ran ({then} then, {now} now); restore it to resume, or start a new sweep without --resume")]
    ResumeChanged {
        /// The folder.
        path: PathBuf,
        /// `file PATH`.
        file: String,
        /// Its hash then (or `absent`).
        then: String,
        /// Its hash now (or `absent`).
        now: String,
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
    /// A record whose index is recorded before in the same file.
    #[error("{path}, line {line}: run {run} is recorded a second time in this file")]
    Duplicate {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// The run.
        run: u64,
    },
    /// A run index beyond the sweep.
    #[error("{path}, line {line}: run {run} is beyond the sweep's {runs} runs")]
    OutOfSweep {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// The run.
        run: u64,
        /// Runs in the sweep.
        runs: u64,
    },
    /// A record of a run that is not in the file's shard.
    #[error("{path}, line {line}: run {run} is not in shard {shard} (runs i with i % {count} == {index})")]
    NotInShard {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// The run.
        run: u64,
        /// The shard as `I/N`.
        shard: String,
        /// N.
        count: usize,
        /// I.
        index: usize,
    },
    /// A record whose seed is not the one its sweep derives for it.
    #[error("{path}, line {line}: run {run} has seed {seed}, but the sweep's seed {sweep_seed} gives run {run} the seed {expected}: the record was edited")]
    WrongSeed {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// The run.
        run: u64,
        /// The record's seed.
        seed: u64,
        /// The sweep's seed.
        sweep_seed: u64,
        /// The seed derived from (sweep seed, run).
        expected: u64,
    },
    /// A record whose `success` is not what its own numbers give at the sweep's tolerances.
    #[error("{path}, line {line}: run {run} says success {stated}, but its numbers at the sweep's tolerances give {judged}: the record was edited")]
    WrongJudgement {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// The run.
        run: u64,
        /// The record's `success`.
        stated: bool,
        /// Its numbers judged.
        judged: bool,
    },
    /// A replayed record that differs from the stored one.
    #[error("{path}, line {line}: run {run} does not replay to its record: its {field} is {stored}, the replay gives {replayed}; the record was edited or corrupted, or the sweep ran elsewhere")]
    Verify {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: usize,
        /// The run.
        run: u64,
        /// The first field that differs.
        field: String,
        /// Its stored value.
        stored: String,
        /// Its replayed value.
        replayed: String,
    },
    /// A sweep stopped before it finished, run again without `--resume`.
    #[error("{path} holds a sweep that stopped before it finished ({runs} runs on disk); pass --resume to continue it, or --force to start over")]
    Stopped {
        /// The folder.
        path: PathBuf,
        /// Records in its `runs.jsonl`.
        runs: u64,
    },
    /// A file of the sweep whose content is not what the sweep read.
    #[error("the sweep's {file} changed since it ran ({then} then, {now} now)")]
    Changed {
        /// `file PATH`.
        file: String,
        /// Its hash then (or `absent`).
        then: String,
        /// Its hash now (or `absent`).
        now: String,
    },
    /// The sweep's walk cannot start on the station as drawn (its model's load-time checks,
    /// its sockets, its route), so no run of it could.
    #[error(transparent)]
    Walk(#[from] crate::exec::WalkError),
    /// A file the sweep reads, refused or unreadable.
    #[error(transparent)]
    Input(#[from] crate::input_file::InputFileError),
    /// A file a model references that cannot be read.
    #[error("{source} (referenced by {by})")]
    Referenced {
        /// The file that references it.
        by: PathBuf,
        /// Why it cannot be read.
        source: crate::input_file::InputFileError,
    },
    /// A model whose files cannot be found (an include that cannot be read, XML that cannot
    /// be parsed).
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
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
