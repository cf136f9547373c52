//! Replaying one run of a sweep as a single walk: `DIR/runs.jsonl:INDEX` names the run; the
//! sweep's `sweep.json` gives the scenario and the bounds, the record gives the seed. The
//! records are checked against the sweep (index, seed derived from the sweep's, duplicates) and
//! every file the sweep read against its recorded content ([`check_content`]).

use std::path::{Path, PathBuf};

use super::content::sweep_files;
use super::error::SweepError;
use super::provenance::Provenance;
use super::record::RunRecord;
use super::record_check::RecordCheck;
use super::runs_file::for_each_line;
use crate::config::WalkConfig;

/// A run to replay.
#[derive(Debug, Clone)]
pub struct ReplayTarget {
    /// The sweep's provenance.
    pub provenance: Provenance,
    /// The run's record.
    pub record: RunRecord,
}

/// Finds `PATH:INDEX` (PATH a `runs.jsonl` or its folder).
pub fn find_run(spec: &str) -> Result<ReplayTarget, SweepError> {
    let fail = |reason: String| SweepError::Replay {
        what: spec.to_string(),
        reason,
    };
    let (path, index) = spec
        .rsplit_once(':')
        .ok_or_else(|| fail("give it as DIR/runs.jsonl:INDEX".into()))?;
    let run: u64 = index
        .parse()
        .map_err(|_| fail(format!("`{index}` is not a run index")))?;
    let path = PathBuf::from(path);
    let (dir, file) = if path.is_dir() {
        (path.clone(), path.join(crate::output::file_names::RUNS))
    } else {
        (
            path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            path.clone(),
        )
    };
    let provenance = Provenance::read(&dir)?;
    let mut check = RecordCheck::new(&provenance);
    let mut found = None;
    for_each_line(&file, |line, rec, _| {
        check.check(provenance.shard, &file, line, &rec)?;
        if rec.run == run {
            found = Some(rec);
        }
        Ok(())
    })?;
    let record = found.ok_or_else(|| fail(format!("run {run} is not in {}", file.display())))?;
    Ok(ReplayTarget { provenance, record })
}

/// Checks that every file the sweep read is as it was: the scenario `scenario` (the
/// provenance's), whose walk is `walk`, its model and every file they read. A file that
/// changed, appeared or disappeared is an error naming it.
pub fn check_content(
    provenance: &Provenance,
    scenario: &Path,
    walk: &WalkConfig,
) -> Result<(), SweepError> {
    let now = sweep_files(scenario, walk)?;
    match super::content::first_change(&provenance.files, &now) {
        None => Ok(()),
        Some((file, then, now)) => Err(SweepError::Changed { file, then, now }),
    }
}
