//! Merging sweep shards: shards must come from one sweep (the same provenance but for the
//! shard, each shard once); their runs are concatenated into one `runs.jsonl` (streamed), the
//! sweep's runs not in any shard are reported (an error unless partial merges are allowed),
//! and the summary is judged at the sweep's own tolerances unless others are asked for — then
//! it says so.

use std::io::{BufRead, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::{io_at, SweepError};
use super::provenance::{Provenance, SWEEP_JSON};
use super::record::{Judgement, RunRecord};
use super::run::{write_page, PAGE, RUNS, SUMMARY};
use super::summary::{summarize, Summary};
use super::Shard;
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

/// The shards' common provenance (with the shard of the whole sweep).
fn common_provenance(shards: &[PathBuf]) -> Result<Provenance, SweepError> {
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
    Ok(p)
}

/// Merges the shards into `cfg.out`.
pub fn merge(cfg: &MergeConfig) -> Result<MergeOutcome, SweepError> {
    if let Some(dir) = cfg.shards.iter().find(|d| same_folder(d, &cfg.out)) {
        return Err(SweepError::Output(crate::output::OutputError::Clash {
            path: cfg.out.clone(),
            file: format!("{} (a shard being merged)", dir.display()),
        }));
    }
    let provenance = common_provenance(&cfg.shards)?;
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
    let seen = concatenate(&cfg.shards, &runs_path, provenance.runs);
    let seen = match seen {
        Ok(s) => s,
        Err(e) => {
            folder.finish(RunState::Failed)?;
            return Err(e);
        }
    };
    let missing = provenance.runs - seen.iter().map(|w| u64::from(w.count_ones())).sum::<u64>();
    let mut notes = Vec::new();
    if missing > 0 {
        let first = (0..provenance.runs)
            .find(|r| seen[(r / 64) as usize] >> (r % 64) & 1 == 0)
            .unwrap_or(0);
        if !cfg.allow_partial {
            folder.finish(RunState::Failed)?;
            return Err(SweepError::MissingRuns {
                missing,
                runs: provenance.runs,
                first,
            });
        }
        notes.push(format!(
            "partial merge: {missing} of {} runs are missing (e.g. run {first})",
            provenance.runs
        ));
    }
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
    let sweep_json =
        serde_json::to_string_pretty(&provenance).map_err(|e| io_at(SWEEP_JSON)(e.into()))? + "\n";
    folder.write_atomic(SWEEP_JSON, sweep_json.as_bytes())?;
    let summary = summarize(&runs_path, provenance, &judge)?;
    let text = serde_json::to_string_pretty(&summary).map_err(|e| io_at(SUMMARY)(e.into()))? + "\n";
    folder.write_atomic(SUMMARY, text.as_bytes())?;
    write_page(&mut folder, &summary, &runs_path, &cfg.out, &notes, true)?;
    folder.finish(RunState::Complete)?;
    Ok(MergeOutcome {
        summary,
        missing,
        notes,
    })
}

/// Streams every shard's records into `out`, checking each run index once and in the sweep;
/// returns the bitset of the runs seen.
fn concatenate(shards: &[PathBuf], out: &Path, runs: u64) -> Result<Vec<u64>, SweepError> {
    let mut seen = vec![0u64; runs.div_ceil(64) as usize];
    let file = std::fs::File::create(out).map_err(io_at(out))?;
    let mut w = BufWriter::new(file);
    for dir in shards {
        let path = dir.join(RUNS);
        let reader = std::io::BufReader::new(std::fs::File::open(&path).map_err(io_at(&path))?);
        for (i, line) in reader.lines().enumerate() {
            let line = line.map_err(io_at(&path))?;
            if line.trim().is_empty() {
                continue;
            }
            let rec: RunRecord =
                serde_json::from_str(&line).map_err(|e| SweepError::BadRecord {
                    path: path.clone(),
                    line: i + 1,
                    message: e.to_string(),
                })?;
            if rec.run >= runs {
                return Err(SweepError::OutOfSweep {
                    path,
                    run: rec.run,
                    runs,
                });
            }
            let (word, bit) = ((rec.run / 64) as usize, rec.run % 64);
            if seen[word] >> bit & 1 == 1 {
                return Err(SweepError::Conflict { path, run: rec.run });
            }
            seen[word] |= 1 << bit;
            writeln!(w, "{line}").map_err(io_at(out))?;
        }
    }
    w.flush().map_err(io_at(out))?;
    Ok(seen)
}
