//! A sweep's provenance, written to `sweep.json` beside its `runs.jsonl` and into its
//! `summary.json`: what it ran (the scenario, the model and every file they read, each with the
//! SHA-256 of its content), with which seed, bounds and tolerances, how many runs, which shard,
//! which program. `merge` refuses shards whose provenance differs (but for the shard), a
//! resumed sweep must match its folder's, and a changed file is named.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::content::first_change;
use super::error::SweepError;
use super::Shard;
use crate::config::bounds::{self, RangeKey};
use crate::config::Sensing;
use crate::input_file::ContentFile;
use crate::input_file::{read_text_bounded, Links, SWEEP_JSON_LIMIT};
use crate::output::file_names::SWEEP_JSON;

/// The largest perturbations of a sweep, in the units of the command line.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Bounds {
    /// Socket displacement, mm.
    pub socket_mm: f64,
    /// Socket tilt, deg.
    pub socket_deg: f64,
    /// Encoder bias, deg.
    pub joint_deg: f64,
    /// Relative gain error.
    pub gain: f64,
    /// Foot camera mounting displacement, mm.
    #[serde(default, skip_serializing_if = "crate::sim::is_zero")]
    pub camera_mm: f64,
    /// Foot camera mounting tilt, deg.
    #[serde(default, skip_serializing_if = "crate::sim::is_zero")]
    pub camera_deg: f64,
    /// Foot cameras' pixel noise, gray levels (standard deviation).
    #[serde(default, skip_serializing_if = "crate::sim::is_zero")]
    pub pixel_noise: f64,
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
    /// What the docking feet sense the sockets by (the scenario's `[capture] sensing`).
    #[serde(default, skip_serializing_if = "is_truth")]
    pub sensing: Sensing,
}

fn is_truth(s: &Sensing) -> bool {
    *s == Sensing::Truth
}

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
    /// never through a symbolic link, every number within the range a sweep can be given
    /// ([`Provenance::check_ranges`]).
    pub fn read(dir: &Path) -> Result<Provenance, SweepError> {
        let path = dir.join(SWEEP_JSON);
        let text = read_text_bounded(&path, SWEEP_JSON_LIMIT, Links::Refuse)?;
        let p: Provenance = serde_json::from_str(&text).map_err(|e| SweepError::BadRecord {
            path: path.clone(),
            line: e.line(),
            message: e.to_string(),
        })?;
        p.check_ranges()
            .map_err(|(field, message)| SweepError::OutOfRange {
                path,
                field,
                message,
            })?;
        Ok(p)
    }

    /// The first field outside the range `walk sweep` accepts, with why: `runs` as `--runs`,
    /// the shard (`1 ≤ count ≤` [`Shard::MAX_COUNT`], `index < count`), the seed below 2^53,
    /// the tolerances, the bounds and the clearance within their ranges ([`bounds`]).
    pub fn check_ranges(&self) -> Result<(), (String, String)> {
        for (field, key, value) in self.numbers() {
            bounds::check(key, value).map_err(|e| (field.to_string(), e.to_string()))?;
        }
        if self.seed > bounds::MAX_SEED {
            return Err((
                "seed".into(),
                format!("must be below 2^53, got {}", self.seed),
            ));
        }
        if !self.shard.is_valid() {
            return Err((
                "shard".into(),
                format!(
                    "must have 1 to {} shards and an index below their count, got {}",
                    Shard::MAX_COUNT,
                    self.shard_text()
                ),
            ));
        }
        Ok(())
    }

    /// Each bounded number with its field's name and its range.
    fn numbers(&self) -> [(&'static str, RangeKey, f64); 11] {
        let b = &self.bounds;
        [
            ("runs", RangeKey::Runs, self.runs as f64),
            ("tolerance_mm", RangeKey::ToleranceMm, self.tolerance_mm),
            ("tolerance_deg", RangeKey::ToleranceDeg, self.tolerance_deg),
            (
                "clearance_mm",
                RangeKey::SafetyClearanceMm,
                self.clearance_mm,
            ),
            (
                "bounds.socket_mm",
                RangeKey::PerturbSocketPositionMm,
                b.socket_mm,
            ),
            (
                "bounds.socket_deg",
                RangeKey::PerturbSocketAngleDeg,
                b.socket_deg,
            ),
            (
                "bounds.joint_deg",
                RangeKey::PerturbJointOffsetDeg,
                b.joint_deg,
            ),
            ("bounds.gain", RangeKey::PerturbGainError, b.gain),
            (
                "bounds.camera_mm",
                RangeKey::PerturbCameraPositionMm,
                b.camera_mm,
            ),
            (
                "bounds.camera_deg",
                RangeKey::PerturbCameraAngleDeg,
                b.camera_deg,
            ),
            (
                "bounds.pixel_noise",
                RangeKey::PerturbPixelNoise,
                b.pixel_noise,
            ),
        ]
    }

    /// The shard count and index as `I/N`.
    pub fn shard_text(&self) -> String {
        format!("{}/{}", self.shard.index, self.shard.count)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A provenance within every range.
    pub(crate) fn sample() -> Provenance {
        Provenance {
            program: "stationarm 0".into(),
            scenario: "s.toml".into(),
            scenario_sha256: "0".into(),
            model: "m.xml".into(),
            files: Vec::new(),
            seed: 5,
            runs: 3,
            bounds: Bounds {
                socket_mm: 3.0,
                socket_deg: 2.0,
                joint_deg: 0.0,
                gain: 0.0,
                ..Default::default()
            },
            sensing: Sensing::Truth,
            tolerance_mm: 0.5,
            tolerance_deg: 0.2,
            clearance_mm: 5.0,
            shard: Shard::ALL,
        }
    }

    /// A change to a provenance.
    type Edit = fn(&mut Provenance);

    #[test]
    fn the_first_difference_is_named_with_both_values_and_the_shard_is_not_one() {
        let a = sample();
        assert_eq!(a.difference(&a.clone()), None);
        let mut other_shard = a.clone();
        other_shard.shard = Shard { index: 1, count: 2 };
        assert_eq!(a.difference(&other_shard), None, "shards of one sweep");
        let mut seed = a.clone();
        seed.seed = 6;
        assert_eq!(
            a.difference(&seed),
            Some(("seed".into(), "5".into(), "6".into()))
        );
        let file = |sha: &str| crate::input_file::ContentFile {
            path: "m.xml".into(),
            sha256: sha.into(),
        };
        let (mut x, mut y) = (a.clone(), seed);
        x.files = vec![file("aa")];
        y.files = vec![file("bb")];
        assert_eq!(
            x.difference(&y),
            Some((
                "file m.xml".into(),
                "SHA-256 aa".into(),
                "SHA-256 bb".into()
            )),
            "a file's content comes before any other field"
        );
    }

    #[test]
    fn every_number_out_of_its_range_is_named() {
        assert_eq!(sample().check_ranges(), Ok(()));
        let cases: [(&str, Edit); 14] = [
            ("runs", |p| p.runs = u64::MAX),
            ("runs", |p| p.runs = 0),
            ("shard", |p| p.shard = Shard { index: 0, count: 0 }),
            ("shard", |p| p.shard = Shard { index: 2, count: 2 }),
            ("shard", |p| {
                p.shard = Shard {
                    index: 0,
                    count: Shard::MAX_COUNT + 1,
                }
            }),
            ("seed", |p| p.seed = 1 << 53),
            ("tolerance_mm", |p| p.tolerance_mm = 0.0),
            ("tolerance_deg", |p| p.tolerance_deg = 1e300),
            ("clearance_mm", |p| p.clearance_mm = -1.0),
            ("bounds.socket_mm", |p| p.bounds.socket_mm = 1e9),
            ("bounds.gain", |p| p.bounds.gain = 1.0),
            ("bounds.camera_mm", |p| p.bounds.camera_mm = -7.0),
            ("bounds.camera_deg", |p| p.bounds.camera_deg = 90.0),
            ("bounds.pixel_noise", |p| p.bounds.pixel_noise = 1e9),
        ];
        for (field, edit) in cases {
            let mut p = sample();
            edit(&mut p);
            let (named, why) = p.check_ranges().unwrap_err();
            assert_eq!(named, field, "{why}");
        }
        let mut largest_seed = sample();
        largest_seed.seed = bounds::MAX_SEED;
        assert_eq!(largest_seed.check_ranges(), Ok(()), "2^53 - 1 is a seed");
        let mut past_the_last = sample();
        past_the_last.shard = Shard { index: 2, count: 2 };
        let (_, why) = past_the_last.check_ranges().unwrap_err();
        assert!(why.ends_with("got 2/2"), "the shard as I/N: {why}");
    }

    #[test]
    fn a_shard_reads_index_slash_count() {
        let mut p = sample();
        p.shard = Shard { index: 1, count: 4 };
        assert_eq!(p.shard_text(), "1/4");
    }

    #[test]
    fn a_crafted_sweep_json_is_refused_naming_the_file_and_the_field() {
        let tmp = tempfile::tempdir().unwrap();
        for (field, value) in [
            ("runs", serde_json::json!(u64::MAX)),
            ("shard", serde_json::json!({"index": 0, "count": 0})),
        ] {
            let mut json = serde_json::to_value(sample()).unwrap();
            json[field] = value;
            std::fs::write(tmp.path().join(SWEEP_JSON), json.to_string()).unwrap();
            let err = Provenance::read(tmp.path()).unwrap_err().to_string();
            assert!(
                err.contains("sweep.json") && err.contains(&format!("its {field} must")),
                "{err}"
            );
        }
    }
}
