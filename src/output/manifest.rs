//! The manifest a run keeps in its output folder, `.stationarm/manifest.json`: what wrote the
//! folder (program, command line, start time, process) and every file it wrote — exact names,
//! plus numbered sequences such as `frames/frame_NNNNNN.png`. It is written before the first
//! output and kept up to date, so a run killed at any moment leaves a folder the next run
//! recognises and replaces exactly.

use serde::{Deserialize, Serialize};

/// The kind of run that owns a folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunKind {
    /// `walk`.
    Walk,
    /// `walk sweep`.
    Sweep,
    /// `walk merge`.
    Merge,
}

impl RunKind {
    /// The command that makes it.
    pub fn command(self) -> &'static str {
        match self {
            RunKind::Walk => "walk",
            RunKind::Sweep => "walk sweep",
            RunKind::Merge => "walk merge",
        }
    }
}

/// Whether the run finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunState {
    /// Writing (or killed while writing).
    Running,
    /// Finished and wrote everything.
    Complete,
    /// Stopped on an error; what it wrote is listed.
    Failed,
}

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

/// What a run wrote into its folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Program and version, e.g. `stationarm 0.2.0`.
    pub program: String,
    /// The kind of run.
    pub kind: RunKind,
    /// Its command line.
    pub command: Vec<String>,
    /// When it started, RFC 3339 UTC.
    pub started: String,
    /// Its process id.
    pub pid: u32,
    /// Whether it finished.
    pub state: RunState,
    /// Files, relative to the folder, `/`-separated.
    pub files: Vec<String>,
    /// Numbered files.
    pub sequences: Vec<Sequence>,
    /// Folders it created (removed when a later run empties them).
    pub dirs: Vec<String>,
}

impl Manifest {
    /// A manifest listing nothing.
    pub(crate) fn empty() -> Manifest {
        Manifest {
            program: String::new(),
            kind: RunKind::Walk,
            command: Vec::new(),
            started: String::new(),
            pid: 0,
            state: RunState::Complete,
            files: Vec::new(),
            sequences: Vec::new(),
            dirs: Vec::new(),
        }
    }

    /// Whether `rel` is one of this run's files.
    pub fn lists(&self, rel: &str) -> bool {
        self.files.iter().any(|f| f == rel) || self.sequences.iter().any(|s| s.matches(rel))
    }

    /// Whether `rel` is one of this run's folders.
    pub fn lists_dir(&self, rel: &str) -> bool {
        self.dirs.iter().any(|d| d == rel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames() -> Sequence {
        Sequence {
            dir: "frames".into(),
            prefix: "frame_".into(),
            digits: 6,
            suffix: ".png".into(),
        }
    }

    #[test]
    fn a_sequence_holds_its_numbered_names_only() {
        let s = frames();
        assert!(s.matches("frames/frame_000042.png"));
        for other in [
            "frames/frame_00042.png",
            "frames/frame_0000042.png",
            "frames/frame_abcdef.png",
            "frames/frame_00004x.png",
            "frames/notes.txt",
            "plots/frame_000042.png",
            "framesx/frame_000042.png",
            "frame_000042.png",
        ] {
            assert!(!s.matches(other), "{other}");
        }
    }

    #[test]
    fn a_manifest_lists_its_files_and_numbered_files_and_nothing_else() {
        let mut m = Manifest::empty();
        m.files = vec!["report.json".into()];
        m.sequences = vec![frames()];
        m.dirs = vec!["frames".into()];
        assert!(m.lists("report.json") && m.lists("frames/frame_000001.png"));
        assert!(!m.lists("thesis.txt") && !m.lists("frames") && !m.lists("report.json.bak"));
        assert!(m.lists_dir("frames") && !m.lists_dir("plots") && !m.lists_dir("report.json"));
    }
}
