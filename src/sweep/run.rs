//! Running a sweep: many walks of one scenario on perturbed stations, on a pool of threads
//! (rayon), one simulation per run. Each finished run's line is appended and flushed to
//! `runs.jsonl` at once, so a killed sweep keeps what it finished and `--resume` continues it;
//! nothing grows with the number of runs but the file. A sweep that stopped before it finished
//! is continued only with `--resume` (its records checked against the sweep) and started over
//! only with `--force`. Before the folder is opened the walk is loaded and planned once on the
//! station as drawn, so a model or a route that cannot work is refused with the folder as it
//! was; a resume is checked whole (provenance, files, records) before its folder is declared
//! and before a cut-short last line is dropped.

use std::collections::HashSet;
use std::fs::OpenOptions;
use std::io::{BufWriter, Read, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;

use super::content::first_change;
use super::error::{io_at, SweepError};
use super::provenance::{Bounds, Provenance};
use super::record::{Judgement, RunRecord};
use super::runs_file::{finished_runs, truncate_to};
use super::seed::run_seed;
use super::summary::{summarize, Summary};
use super::Shard;
use crate::config::WalkConfig;
use crate::exec::{plan_walk, run_walk_with};
use crate::output::file_names::{PAGE, RUNS, SUMMARY, SWEEP_JSON};
use crate::output::{OutputFolder, RunKind, RunState};
use crate::planner::SearchPlanner;
use crate::sim::Perturbation;

/// A sweep.
#[derive(Debug, Clone)]
pub struct SweepConfig {
    /// The walk every run makes (its outputs and rendering are ignored).
    pub walk: WalkConfig,
    /// The scenario file it came from, as given.
    pub scenario: PathBuf,
    /// SHA-256 of the scenario file.
    pub scenario_sha256: String,
    /// Runs in the whole sweep (all shards together).
    pub runs: u64,
    /// Seed of the sweep; run `i` draws its perturbation from [`run_seed`]`(seed, i)`.
    pub seed: u64,
    /// Largest perturbations.
    pub bounds: Bounds,
    /// This shard.
    pub shard: Shard,
    /// Worker threads.
    pub threads: usize,
    /// A run succeeds when every step latched within these, mm.
    pub tolerance_mm: f64,
    /// And deg.
    pub tolerance_deg: f64,
    /// Output folder.
    pub out: PathBuf,
    /// Write next to files this tool did not write.
    pub force: bool,
    /// Continue the sweep in `out`, skipping the runs it finished.
    pub resume: bool,
    /// The command line, for the folder's manifest.
    pub command_line: Vec<String>,
}

/// What a sweep did.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    /// Its summary (also in `summary.json`).
    pub summary: Summary,
    /// Runs run now.
    pub ran: u64,
    /// Runs a resumed sweep found finished.
    pub skipped: u64,
    /// Some of the failed runs (index, seed), for replaying.
    pub failed: Vec<(u64, u64)>,
}

impl SweepConfig {
    /// The sweep's provenance, with every file it reads hashed (an error names a file that
    /// cannot be read).
    pub fn provenance(&self) -> Result<Provenance, SweepError> {
        Ok(Provenance {
            program: format!("stationarm {}", env!("CARGO_PKG_VERSION")),
            scenario: self.scenario.display().to_string(),
            scenario_sha256: self.scenario_sha256.clone(),
            model: self.walk.model.display().to_string(),
            files: super::content::sweep_files(&self.scenario, &self.walk)?,
            seed: self.seed,
            runs: self.runs,
            bounds: self.bounds,
            tolerance_mm: self.tolerance_mm,
            tolerance_deg: self.tolerance_deg,
            clearance_mm: self.walk.safety.clearance_m * 1000.0,
            shard: self.shard,
            sensing: self.walk.capture.sensing,
        })
    }

    /// How runs are judged.
    pub fn judgement(&self) -> Judgement {
        Judgement {
            tolerance_mm: self.tolerance_mm,
            tolerance_deg: self.tolerance_deg,
            clearance_mm: self.walk.safety.clearance_m * 1000.0,
        }
    }

    /// The perturbation of run `run`.
    pub fn perturbation(&self, run: u64) -> Perturbation {
        perturbation(&self.bounds, run_seed(self.seed, run))
    }
}

/// The perturbation with `seed` within `bounds`.
pub fn perturbation(bounds: &Bounds, seed: u64) -> Perturbation {
    Perturbation {
        seed,
        socket_position: bounds.socket_mm / 1000.0,
        socket_angle: bounds.socket_deg.to_radians(),
        joint_offset: bounds.joint_deg.to_radians(),
        gain_error: bounds.gain,
        camera_position: bounds.camera_mm / 1000.0,
        camera_angle: bounds.camera_deg.to_radians(),
        pixel_noise: bounds.pixel_noise,
    }
}

/// One run, as a record.
pub fn run_one(cfg: &SweepConfig, run: u64) -> RunRecord {
    let mut walk = cfg.walk.clone();
    walk.output = crate::config::OutputSettings::default();
    walk.perturb = Some(cfg.perturbation(run));
    let result = run_walk_with(&walk, &SearchPlanner, &mut |_| {});
    RunRecord::from_walk(run, run_seed(cfg.seed, run), &result, &cfg.judgement())
}

/// Runs this shard's runs (those not finished yet when resuming), appending each record as it
/// finishes; then writes the summary. `on_run(done, total, record)` is called after each run
/// (`done` counts this sweep's runs so far, `record` is the run just written).
pub fn run_sweep(
    cfg: &SweepConfig,
    on_run: &(dyn Fn(u64, u64, &RunRecord) + Sync),
) -> Result<SweepOutcome, SweepError> {
    let provenance = cfg.provenance()?;
    plan_nominal(cfg)?;
    let mut folder = OutputFolder::open(
        &cfg.out,
        RunKind::Sweep,
        cfg.command_line.clone(),
        cfg.force,
    )?;
    let (done, complete) = if cfg.resume {
        resume_state(&folder, &provenance)?
    } else {
        refuse_stopped(&folder, cfg.force)?;
        (HashSet::new(), None)
    };
    let files = vec![
        RUNS.to_string(),
        SUMMARY.to_string(),
        SWEEP_JSON.to_string(),
        PAGE.to_string(),
    ];
    let keep: &[&str] = if cfg.resume { &[RUNS, SWEEP_JSON] } else { &[] };
    folder.declare(files, Vec::new(), Vec::new(), keep)?;
    if let Some(len) = complete {
        truncate_to(&folder.path(RUNS)?, len)?;
    }
    let sweep_json =
        serde_json::to_string_pretty(&provenance).map_err(|e| io_at(SWEEP_JSON)(e.into()))? + "\n";
    folder.write_atomic(SWEEP_JSON, sweep_json.as_bytes())?;
    let runs_path = folder.path(RUNS)?;
    let outcome = run_pool(cfg, &runs_path, &done, on_run);
    let (ran, failed) = outcome.map_err(|e| failed(&mut folder, e))?;
    let summary = summarize(&runs_path, provenance, &cfg.judgement())?;
    let text = serde_json::to_string_pretty(&summary).map_err(|e| io_at(SUMMARY)(e.into()))? + "\n";
    folder.write_atomic(SUMMARY, text.as_bytes())?;
    write_page(&mut folder, &summary, &runs_path, &cfg.out, &[], false)?;
    folder.finish(RunState::Complete)?;
    Ok(SweepOutcome {
        summary,
        ran,
        skipped: done.len() as u64,
        failed,
    })
}

/// The sweep's walk loaded (the model's load-time checks, sockets) and planned once on the
/// station as drawn: what every run would fail on is refused before the folder is opened.
fn plan_nominal(cfg: &SweepConfig) -> Result<(), SweepError> {
    let mut walk = cfg.walk.clone();
    walk.output = crate::config::OutputSettings::default();
    walk.perturb = None;
    plan_walk(&walk, &SearchPlanner)?;
    Ok(())
}

/// `e`, once the folder's manifest says the run failed; a manifest that cannot be written then
/// (a full disk) does not replace `e`, the error that stopped the run.
pub(super) fn failed(folder: &mut OutputFolder, e: SweepError) -> SweepError {
    let _ = folder.finish(RunState::Failed);
    e
}

fn run_pool(
    cfg: &SweepConfig,
    runs_path: &Path,
    done: &HashSet<u64>,
    on_run: &(dyn Fn(u64, u64, &RunRecord) + Sync),
) -> Result<(u64, Vec<(u64, u64)>), SweepError> {
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(runs_path)
        .map_err(|e| link_or_io(runs_path, e))?;
    let out = Mutex::new(BufWriter::new(file));
    let error: Mutex<Option<SweepError>> = Mutex::new(None);
    let failed = Mutex::new(Vec::new());
    let counter = AtomicU64::new(0);
    let todo = cfg.shard.size(cfg.runs) - done.len() as u64;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.threads.max(1))
        .build()
        .map_err(|e| io_at(runs_path)(std::io::Error::other(e.to_string())))?;
    pool.install(|| {
        (0..cfg.runs)
            .into_par_iter()
            .filter(|r| cfg.shard.contains(*r) && !done.contains(r))
            .for_each(|run| {
                if error.lock().map_or(true, |e| e.is_some()) {
                    return;
                }
                let rec = run_one(cfg, run);
                if !rec.success {
                    if let Ok(mut f) = failed.lock() {
                        if f.len() < 5 {
                            f.push((rec.run, rec.seed));
                        }
                    }
                }
                let written = append(&out, &rec).map_err(io_at(runs_path));
                if let Err(e) = written {
                    if let Ok(mut slot) = error.lock() {
                        slot.get_or_insert(e);
                    }
                }
                on_run(counter.fetch_add(1, Ordering::Relaxed) + 1, todo, &rec);
            });
    });
    if let Some(e) = error.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut failed = failed.into_inner().unwrap_or_default();
    failed.sort_unstable();
    Ok((counter.load(Ordering::Relaxed), failed))
}

/// Appends one line and flushes it.
fn append(out: &Mutex<BufWriter<std::fs::File>>, rec: &RunRecord) -> std::io::Result<()> {
    let line = serde_json::to_string(rec).map_err(std::io::Error::other)? + "\n";
    let mut w = out
        .lock()
        .map_err(|_| std::io::Error::other("runs.jsonl writer poisoned"))?;
    w.write_all(line.as_bytes())?;
    w.flush()
}

/// The runs a resumed sweep finished, and the length of `runs.jsonl` up to its last newline
/// (what is kept): its folder must hold a sweep with the same provenance and files, and every
/// complete record must be the sweep's. Nothing is written: a last line cut short by a kill is
/// dropped by the caller, once the resume is accepted.
fn resume_state(
    folder: &OutputFolder,
    provenance: &Provenance,
) -> Result<(HashSet<u64>, Option<u64>), SweepError> {
    let root = folder.root();
    let is_sweep = folder.earlier().is_some_and(|m| m.kind == RunKind::Sweep);
    if !is_sweep || !root.join(SWEEP_JSON).is_file() {
        return Err(SweepError::NothingToResume {
            path: root.to_path_buf(),
        });
    }
    let theirs = Provenance::read(root)?;
    let shard_differs = theirs.shard != provenance.shard;
    if let Some((file, now, then)) = first_change(&provenance.files, &theirs.files) {
        return Err(SweepError::ResumeChanged {
            path: root.to_path_buf(),
            file,
            then,
            now,
        });
    }
    if let Some((field, ours, theirs)) = provenance.difference(&theirs) {
        return Err(SweepError::ResumeMismatch {
            path: root.to_path_buf(),
            field,
            ours,
            theirs,
        });
    }
    if shard_differs {
        return Err(SweepError::ResumeMismatch {
            path: root.to_path_buf(),
            field: "shard".into(),
            ours: provenance.shard_text(),
            theirs: theirs.shard_text(),
        });
    }
    finished_runs(&root.join(RUNS), provenance)
}

/// A sweep that stopped before it finished (killed, or failed) is not started over without
/// `--force`: its finished runs would be lost.
fn refuse_stopped(folder: &OutputFolder, force: bool) -> Result<(), SweepError> {
    let stopped = folder.earlier().is_some_and(|m| {
        m.kind == RunKind::Sweep && matches!(m.state, RunState::Running | RunState::Failed)
    });
    if !stopped || force {
        return Ok(());
    }
    Err(SweepError::Stopped {
        path: folder.root().to_path_buf(),
        runs: count_lines(&folder.root().join(RUNS)),
    })
}

/// Newlines in `path` (0 if it cannot be read), counted a block at a time.
fn count_lines(path: &Path) -> u64 {
    let Ok(mut file) = crate::input_file::open_regular(path, crate::input_file::Links::Refuse)
    else {
        return 0;
    };
    let (mut block, mut lines) = (vec![0u8; 1 << 16], 0u64);
    while let Ok(n @ 1..) = file.read(&mut block) {
        lines += block[..n].iter().filter(|&&b| b == b'\n').count() as u64;
    }
    lines
}

/// An error opening `path`: a symbolic link (refused) named as one.
pub(super) fn link_or_io(path: &Path, e: std::io::Error) -> SweepError {
    if e.raw_os_error() == Some(libc::ELOOP) {
        return crate::input_file::InputFileError::Link { path: path.into() }.into();
    }
    io_at(path)(e)
}

/// Writes the sweep's `report.html` from its summary and runs.
pub(super) fn write_page(
    folder: &mut OutputFolder,
    summary: &Summary,
    runs: &Path,
    out: &Path,
    notes: &[String],
    merged: bool,
) -> Result<(), SweepError> {
    let html = super::sweep_page(&super::SweepPageInput {
        summary,
        runs_jsonl: runs,
        replay_dir: &out.display().to_string(),
        notes,
        merged,
    })?;
    folder.write_atomic(PAGE, html.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_manifest_that_cannot_be_written_does_not_hide_the_error_that_stopped_the_sweep() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("o");
        let mut folder = OutputFolder::open(&out, RunKind::Sweep, Vec::new(), false).unwrap();
        folder
            .declare(vec![RUNS.into()], Vec::new(), Vec::new(), &[])
            .unwrap();
        // As a full disk would: the manifest's folder cannot take a file.
        std::fs::remove_dir_all(out.join(".stationarm")).unwrap();
        std::fs::write(out.join(".stationarm"), b"").unwrap();
        let cause = io_at(out.join(RUNS))(std::io::Error::other("No space left on device"));
        let e = failed(&mut folder, cause).to_string();
        assert!(
            e.contains("runs.jsonl") && e.contains("No space left on device"),
            "{e}"
        );
    }
}
