//! Merging sweep shards: shards must come from one sweep (the same provenance but for the
//! shard, the same files by content, each shard once); every record is checked against the
//! sweep (index in the sweep and in its shard, once, seed derived from the sweep's, `success`
//! what its numbers give), `--verify K` replays K of them and refuses the merge if one differs,
//! all before the output folder is touched; the runs are then concatenated into one
//! `runs.jsonl` (streamed), the sweep's runs not in any shard are reported (an error unless
//! partial merges are allowed), and the summary is judged at the sweep's own tolerances unless
//! others are asked for — then it says so.

use std::fs::OpenOptions;
use std::io::{BufWriter, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

use super::error::{io_at, SweepError};
use super::provenance::Provenance;
use super::record::Judgement;
use super::record_check::RecordCheck;
use super::run::{failed, link_or_io, write_page};
use super::runs_file::scan_shards;
use super::summary::{summarize, Summary};
use super::Shard;
use crate::output::file_names::{PAGE, RUNS, SUMMARY, SWEEP_JSON};
use crate::output::{OutputFolder, RunKind, RunState};

/// A merge.
#[derive(Debug, Clone)]
pub struct MergeConfig {
    /// Shard folders, each holding `sweep.json` and `runs.jsonl`.
    pub shards: Vec<PathBuf>,
    /// Output folder.
    pub out: PathBuf,
    /// Write next to files this tool did not write.
    pub force: bool,
    /// Merge even when runs are missing.
    pub allow_partial: bool,
    /// Judge success at this landing tolerance instead of the sweep's, mm.
    pub tolerance_mm: Option<f64>,
    /// And this, deg.
    pub tolerance_deg: Option<f64>,
    /// Replay this many records, chosen at random from the sweep's seed, and refuse the merge
    /// if one differs from its replay (0: none).
    pub verify: u64,
    /// Worker threads of the replays.
    pub threads: usize,
    /// The command line, for the folder's manifest.
    pub command_line: Vec<String>,
}

/// What a merge did.
#[derive(Debug, Clone)]
pub struct MergeOutcome {
    /// The merged summary.
    pub summary: Summary,
    /// Runs of the sweep in no shard.
    pub missing: u64,
    /// Things the user should know.
    pub notes: Vec<String>,
}

fn same_folder(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// The shards' common provenance (with the shard of the whole sweep), and each shard's.
fn common_provenance(shards: &[PathBuf]) -> Result<(Provenance, Vec<Shard>), SweepError> {
    let mut first: Option<Provenance> = None;
    let mut seen: Vec<(Shard, &PathBuf)> = Vec::new();
    for dir in shards {
        let p = Provenance::read(dir)?;
        if let Some(f) = &first {
            if let Some((field, ours, theirs)) = f.difference(&p) {
                return Err(SweepError::Provenance {
                    path: dir.clone(),
                    field,
                    ours,
                    theirs,
                });
            }
            if p.shard.count != f.shard.count {
                return Err(SweepError::Provenance {
                    path: dir.clone(),
                    field: "shard count".into(),
                    ours: f.shard.count.to_string(),
                    theirs: p.shard.count.to_string(),
                });
            }
        }
        if let Some((_, other)) = seen.iter().find(|(s, _)| *s == p.shard) {
            return Err(SweepError::Provenance {
                path: dir.clone(),
                field: "shard".into(),
                ours: format!("{} (in {})", p.shard_text(), other.display()),
                theirs: format!("{} again", p.shard_text()),
            });
        }
        seen.push((p.shard, dir));
        first.get_or_insert(p);
    }
    let mut p = first.ok_or_else(|| SweepError::NothingToResume {
        path: PathBuf::from("(no shards)"),
    })?;
    p.shard = Shard::ALL;
    Ok((p, seen.into_iter().map(|(s, _)| s).collect()))
}

/// Merges the shards into `cfg.out`.
pub fn merge(cfg: &MergeConfig) -> Result<MergeOutcome, SweepError> {
    if let Some(dir) = cfg.shards.iter().find(|d| same_folder(d, &cfg.out)) {
        return Err(SweepError::Output(crate::output::OutputError::Clash {
            path: cfg.out.clone(),
            file: format!("{} (a shard being merged)", dir.display()),
        }));
    }
    let (provenance, shards) = common_provenance(&cfg.shards)?;
    let check = scan_shards(&cfg.shards, &shards, &provenance, |_, _, _, _| Ok(()))?;
    let missing = provenance.runs - check.count();
    let mut notes = Vec::new();
    if missing > 0 {
        notes.push(partial(cfg, &provenance, &check, missing)?);
    }
    if cfg.verify > 0 {
        let shards: Vec<(PathBuf, Shard)> =
            cfg.shards.iter().cloned().zip(shards.clone()).collect();
        let n = super::verify::verify(&provenance, &shards, &check, cfg.verify, cfg.threads)?;
        notes.push(format!(
            "verified: {n} records chosen from the sweep's seed replay to their records bit for bit"
        ));
    }
    let summary = write_merged(cfg, &shards, provenance, &mut notes)?;
    Ok(MergeOutcome {
        summary,
        missing,
        notes,
    })
}

/// The note of a merge with `missing` runs, or the error when partial merges are not allowed.
fn partial(
    cfg: &MergeConfig,
    provenance: &Provenance,
    check: &RecordCheck,
    missing: u64,
) -> Result<String, SweepError> {
    let first = (0..provenance.runs).find(|&r| !check.seen(r)).unwrap_or(0);
    if !cfg.allow_partial {
        return Err(SweepError::MissingRuns {
            missing,
            runs: provenance.runs,
            first,
        });
    }
    Ok(format!(
        "partial merge: {missing} of {} runs are missing (e.g. run {first})",
        provenance.runs
    ))
}

/// The merge's folder written: `runs.jsonl` concatenated, `sweep.json`, the summary judged as
/// `cfg` asks (noted in `notes` when not at the sweep's own tolerances), the page.
fn write_merged(
    cfg: &MergeConfig,
    shards: &[Shard],
    provenance: Provenance,
    notes: &mut Vec<String>,
) -> Result<Summary, SweepError> {
    let mut folder = OutputFolder::open(
        &cfg.out,
        RunKind::Merge,
        cfg.command_line.clone(),
        cfg.force,
    )?;
    folder.declare(
        vec![RUNS.into(), SUMMARY.into(), SWEEP_JSON.into(), PAGE.into()],
        Vec::new(),
        Vec::new(),
        &[],
    )?;
    let runs_path = folder.path(RUNS)?;
    concatenate(&cfg.shards, shards, &provenance, &runs_path)
        .map_err(|e| failed(&mut folder, e))?;
    let judge = judgement(cfg, &provenance, notes);
    let sweep_json =
        serde_json::to_string_pretty(&provenance).map_err(|e| io_at(SWEEP_JSON)(e.into()))? + "\n";
    folder.write_atomic(SWEEP_JSON, sweep_json.as_bytes())?;
    let summary = summarize(&runs_path, provenance, &judge)?;
    let text = serde_json::to_string_pretty(&summary).map_err(|e| io_at(SUMMARY)(e.into()))? + "\n";
    folder.write_atomic(SUMMARY, text.as_bytes())?;
    write_page(&mut folder, &summary, &runs_path, &cfg.out, notes, true)?;
    folder.finish(RunState::Complete)?;
    Ok(summary)
}

/// The tolerances the merged summary is judged at: `cfg`'s, else the sweep's; a note in
/// `notes` when they differ from the sweep's.
fn judgement(cfg: &MergeConfig, provenance: &Provenance, notes: &mut Vec<String>) -> Judgement {
    let judge = Judgement {
        tolerance_mm: cfg.tolerance_mm.unwrap_or(provenance.tolerance_mm),
        tolerance_deg: cfg.tolerance_deg.unwrap_or(provenance.tolerance_deg),
        clearance_mm: provenance.clearance_mm,
    };
    if judge.tolerance_mm != provenance.tolerance_mm
        || judge.tolerance_deg != provenance.tolerance_deg
    {
        notes.push(format!(
            "success judged at {} mm / {} deg; the sweep itself used {} mm / {} deg",
            judge.tolerance_mm,
            judge.tolerance_deg,
            provenance.tolerance_mm,
            provenance.tolerance_deg
        ));
    }
    judge
}

/// Streams every shard's records into `out` (checked again as they are copied).
fn concatenate(
    dirs: &[PathBuf],
    shards: &[Shard],
    provenance: &Provenance,
    out: &Path,
) -> Result<(), SweepError> {
    let file = OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(out)
        .map_err(|e| link_or_io(out, e))?;
    let mut w = BufWriter::new(file);
    scan_shards(dirs, shards, provenance, |_, _, _, bytes| {
        w.write_all(bytes)
            .and_then(|()| w.write_all(b"\n"))
            .map_err(io_at(out))
    })?;
    w.flush().map_err(io_at(out))
}
