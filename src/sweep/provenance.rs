//! A sweep's provenance, written to `sweep.json` beside its `runs.jsonl` and into its
//! `summary.json`: what it ran (the scenario's content hash), with which seed, bounds and
//! tolerances, how many runs, which shard, which program. `merge` refuses shards whose
//! provenance differs (but for the shard), and a resumed sweep must match its folder's.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{io_at, SweepError};
use super::Shard;

/// The largest perturbations of a sweep, in the units of the command line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Socket displacement, mm.
    pub socket_mm: f64,
    /// Socket tilt, deg.
    pub socket_deg: f64,
    /// Encoder bias, deg.
    pub joint_deg: f64,
    /// Relative gain error.
    pub gain: f64,
}

/// What a sweep is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Program and version.
    pub program: String,
    /// The scenario file as given.
    pub scenario: String,
    /// SHA-256 of the scenario file's bytes.
    pub scenario_sha256: String,
    /// The model file the scenario names.
    pub model: String,
    /// The sweep's seed.
    pub seed: u64,
    /// Runs in the whole sweep (all shards).
    pub runs: u64,
    /// Largest perturbations.
    pub bounds: Bounds,
    /// A run succeeds when every landing is within this, mm.
    pub tolerance_mm: f64,
    /// And this, deg.
    pub tolerance_deg: f64,
    /// And its clearance to the station never fell below this during the walk, mm.
    pub clearance_mm: f64,
    /// This shard.
    pub shard: Shard,
}

/// The sidecar's name.
pub const SWEEP_JSON: &str = "sweep.json";

impl Provenance {
    /// The first field in which `self` and `other` differ (the shard ignored), with both
    /// values.
    pub fn difference(&self, other: &Provenance) -> Option<(String, String, String)> {
        let (a, b) = (
            serde_json::to_value(self).ok()?,
            serde_json::to_value(other).ok()?,
        );
        let (a, b) = (a.as_object()?, b.as_object()?);
        a.iter()
            .filter(|(k, _)| k.as_str() != "shard")
            .find(|(k, v)| b.get(*k) != Some(v))
            .map(|(k, v)| {
                (
                    k.clone(),
                    v.to_string(),
                    b.get(k).map_or_else(|| "absent".into(), |x| x.to_string()),
                )
            })
    }

    /// Reads a folder's `sweep.json`.
    pub fn read(dir: &Path) -> Result<Provenance, SweepError> {
        let path = dir.join(SWEEP_JSON);
        let text = std::fs::read_to_string(&path).map_err(io_at(&path))?;
        serde_json::from_str(&text).map_err(|e| SweepError::BadRecord {
            path,
            line: e.line(),
            message: e.to_string(),
        })
    }

    /// The shard count and index as `I/N`.
    pub fn shard_text(&self) -> String {
        format!("{}/{}", self.shard.index, self.shard.count)
    }
}
