//! Replaying one run of a sweep as a single walk: `DIR/runs.jsonl:INDEX` names the run; the
//! sweep's `sweep.json` gives the scenario (checked against its content hash) and the bounds,
//! the record gives the seed.

use std::path::{Path, PathBuf};

use super::error::SweepError;
use super::provenance::Provenance;
use super::record::RunRecord;
use super::summary::for_each_record;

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
        (path.clone(), path.join(super::run::RUNS))
    } else {
        (
            path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            path.clone(),
        )
    };
    let provenance = Provenance::read(&dir)?;
    let mut found = None;
    for_each_record(&file, |r| {
        if r.run == run && found.is_none() {
            found = Some(r);
        }
    })?;
    let record = found.ok_or_else(|| fail(format!("run {run} is not in {}", file.display())))?;
    Ok(ReplayTarget { provenance, record })
}
