//! A sequence of numbered files in one folder (`frames/frame_000001.png`, …): how a manifest
//! lists a walk's frames without naming each.

use serde::{Deserialize, Serialize};

/// Numbered files in one folder: `<dir>/<prefix><digits><suffix>`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sequence {
    /// Folder, relative to the output folder.
    pub dir: String,
    /// Name before the number.
    pub prefix: String,
    /// Digits of the number (zero-padded).
    pub digits: usize,
    /// Name after the number.
    pub suffix: String,
}

impl Sequence {
    /// Whether `rel` (a path relative to the output folder, `/`-separated) is in the sequence.
    pub fn matches(&self, rel: &str) -> bool {
        let Some(name) = rel
            .strip_prefix(&self.dir)
            .and_then(|r| r.strip_prefix('/'))
        else {
            return false;
        };
        name.strip_prefix(&self.prefix)
            .and_then(|r| r.strip_suffix(&self.suffix))
            .is_some_and(|d| d.len() == self.digits && d.bytes().all(|b| b.is_ascii_digit()))
    }
}
