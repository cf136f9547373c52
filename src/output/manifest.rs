//! The manifest a run keeps in its output folder, `.stationarm/manifest.json`: what wrote the
//! folder (program, command line, start time, process) and every file it wrote — exact names,
//! plus numbered sequences such as `frames/frame_NNNNNN.png`. It is written before the first
//! output and kept up to date, so a run killed at any moment leaves a folder the next run
//! recognises and replaces exactly.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::confine::check_entries;
use super::error::OutputError;
use super::sequence::Sequence;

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

    /// A manifest's text, read as a folder reads its `.stationarm/manifest.json` (`path`, named
    /// in errors): `None` when it is not a manifest (then nothing in the folder is taken for this
    /// tool's), refused when an entry is outside the folder (absolute, with `..`, a `.` or an
    /// empty part, a NUL or a backslash, into `.stationarm`, or a sequence of no digits or more
    /// than 20); else every entry is a relative path of plain names inside the folder.
    pub fn parse(text: &str, path: &Path) -> Result<Option<Manifest>, OutputError> {
        let Ok(manifest) = serde_json::from_str::<Manifest>(text) else {
            return Ok(None);
        };
        let entries = manifest.files.iter().chain(&manifest.dirs);
        check_entries(entries, &manifest.sequences, path)?;
        Ok(Some(manifest))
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
    fn a_manifest_text_is_one_not_one_or_refused_for_an_entry_outside_its_folder() {
        let path = Path::new("/x/.stationarm/manifest.json");
        let text = |files: &str| {
            format!(
                r#"{{"program":"t","kind":"walk","command":[],"started":"","pid":1,
                "state":"complete","files":{files},"sequences":[],"dirs":[]}}"#
            )
        };
        let m = Manifest::parse(&text(r#"["report.json"]"#), path).unwrap();
        assert_eq!(m.map(|m| m.files), Some(vec!["report.json".to_string()]));
        for not_one in ["", "{}", "[1]", "report.json", r#"{"program":"t"}"#] {
            assert!(
                Manifest::parse(not_one, path).unwrap().is_none(),
                "{not_one}"
            );
        }
        let err = Manifest::parse(&text(r#"["../victim.txt"]"#), path).unwrap_err();
        assert!(
            matches!(&err, OutputError::BadManifestEntry { entry, .. } if entry == "../victim.txt"),
            "{err}"
        );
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
