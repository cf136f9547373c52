//! A sweep's provenance, written to `sweep.json` beside its `runs.jsonl` and into its
//! `summary.json`: what it ran (the scenario, the model and every file they read, each with the
//! SHA-256 of its content), with which seed, bounds and tolerances, how many runs, which shard,
//! which program. `merge` refuses shards whose provenance differs (but for the shard), a
//! resumed sweep must match its folder's, and a changed file is named.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::content::{first_change, ContentFile};
use super::error::SweepError;
use super::Shard;
use crate::input_file::{read_text_bounded, Links, SWEEP_JSON_LIMIT};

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
    /// Every file the sweep reads, with its SHA-256: the scenario, the model, the files the
    /// model reads (includes, meshes, textures, height fields, skins), the D-H table.
    #[serde(default)]
    pub files: Vec<ContentFile>,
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
    /// values; a file whose content differs comes first, as `file PATH`.
    pub fn difference(&self, other: &Provenance) -> Option<(String, String, String)> {
        if let Some(change) = first_change(&self.files, &other.files) {
            return Some(change);
        }
        let (a, b) = (
            serde_json::to_value(self).ok()?,
            serde_json::to_value(other).ok()?,
        );
        let (a, b) = (a.as_object()?, b.as_object()?);
        a.iter()
            .filter(|(k, _)| k.as_str() != "shard" && k.as_str() != "files")
            .find(|(k, v)| b.get(*k) != Some(v))
            .map(|(k, v)| {
                (
                    k.clone(),
                    v.to_string(),
                    b.get(k).map_or_else(|| "absent".into(), |x| x.to_string()),
                )
            })
    }

    /// Reads a folder's `sweep.json`: a regular file of at most [`SWEEP_JSON_LIMIT`] bytes,
    /// never through a symbolic link.
    pub fn read(dir: &Path) -> Result<Provenance, SweepError> {
        let path = dir.join(SWEEP_JSON);
        let text = read_text_bounded(&path, SWEEP_JSON_LIMIT, Links::Refuse)?;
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
