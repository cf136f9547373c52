//! Folders the run owns. A run records what it writes in `.stationarm/manifest.json` before it
//! writes it; an earlier run is a folder whose manifest lists what is there, and replacing it
//! removes exactly the files its manifest lists, nothing else. A folder holding anything a
//! manifest does not list is refused, naming one such file; with `--force` the run writes next
//! to such files and never deletes or overwrites one (a name clash is an error). An empty path
//! and the file system's root are refused. The folder is locked for the run's life. What may be
//! taken is [`super::admission`]'s to say, how an earlier run is replaced
//! [`super::replacement`]'s.
//!
//! Architecture invariant: no code path removes a path the project did not create: the only
//! removals are of files and folders an earlier run's manifest lists.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::admission::{check_path, read_manifest, refuse};
use super::confine::resolve;
use super::created_paths::CreatedPaths;
use super::error::{io_at, OutputError};
use super::file_names::{LOCK, MANIFEST, META_DIR};
use super::lock::{acquire, FolderLock, Holder};
use super::manifest::{Manifest, RunKind, RunState};
use super::replacement::{check_declared, remove_earlier};
use super::sequence::Sequence;

/// An output folder this run holds.
#[derive(Debug)]
pub struct OutputFolder {
    root: PathBuf,
    /// Dropped before the lock: undone while the folder is still held.
    created: CreatedPaths,
    lock: FolderLock,
    earlier: Option<Manifest>,
    manifest: Manifest,
    notes: Vec<String>,
}

fn now_rfc3339() -> String {
    humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string()
}

/// The manifest of a run of `kind` by `me` that has started and declared nothing yet.
fn running(kind: RunKind, command: Vec<String>, me: Holder) -> Manifest {
    Manifest {
        program: format!("stationarm {}", env!("CARGO_PKG_VERSION")),
        kind,
        command,
        started: me.started,
        pid: me.pid,
        state: RunState::Running,
        files: Vec::new(),
        sequences: Vec::new(),
        dirs: Vec::new(),
    }
}

/// The note that the `earlier` run, whose lock `previous` held last, was stopped before it
/// finished.
fn stopped_run_note(earlier: Option<&Manifest>, previous: Option<&Holder>) -> Option<String> {
    match (earlier, previous) {
        (Some(m), Some(p)) if m.state == RunState::Running => Some(format!(
            "replacing the outputs of a run that was stopped before it finished (pid {}, started {})",
            p.pid, p.started
        )),
        _ => None,
    }
}

impl OutputFolder {
    /// Opens `dir` for a run of `kind`: checks the path, refuses a folder holding what no
    /// earlier run wrote (unless `force`) or another kind of run's outputs (unless `force`),
    /// creates it, and takes its lock (failing at once when another run holds it).
    pub fn open(
        dir: &Path,
        kind: RunKind,
        command: Vec<String>,
        force: bool,
    ) -> Result<OutputFolder, OutputError> {
        check_path(dir)?;
        refuse(dir, read_manifest(dir)?.as_ref(), kind, force)?;
        let meta = dir.join(META_DIR);
        let mut created = CreatedPaths::default();
        created.folders_missing_up_to(&meta);
        fs::create_dir_all(&meta).map_err(io_at(&meta))?;
        let (lock, previous, lock_created) = acquire(dir, &meta)?;
        if lock_created {
            created.file(meta.join(LOCK));
        }
        // Under the lock: the folder as the last holder left it.
        let under_lock =
            read_manifest(dir).and_then(|m| refuse(dir, m.as_ref(), kind, force).map(|()| m));
        let earlier = match under_lock {
            Ok(m) => m,
            Err(e) => {
                // Undone while the lock is still held.
                drop(created);
                return Err(e);
            }
        };
        let me = Holder {
            pid: std::process::id(),
            started: now_rfc3339(),
        };
        let notes = stopped_run_note(earlier.as_ref(), previous.as_ref())
            .into_iter()
            .collect();
        Ok(OutputFolder {
            root: dir.to_path_buf(),
            created,
            lock,
            earlier,
            manifest: running(kind, command, me),
            notes,
        })
    }

    /// The folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Things the user should know (e.g. a killed run's outputs replaced).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The earlier run's manifest, if the folder held one.
    pub fn earlier(&self) -> Option<&Manifest> {
        self.earlier.as_ref()
    }

    fn write_manifest(&self) -> Result<(), OutputError> {
        let text =
            serde_json::to_string_pretty(&self.manifest).map_err(|e| OutputError::Encode {
                file: MANIFEST.into(),
                message: e.to_string(),
            })?;
        write_atomically(
            &self.root,
            &self.root.join(META_DIR).join(MANIFEST),
            text.as_bytes(),
        )
    }

    /// Declares what this run writes — `files`, numbered `sequences`, the folders `dirs` — and
    /// replaces the earlier run: its listed files are removed (except those in `keep`, which
    /// a resumed run continues), then its emptied folders. A declared file that exists and is
    /// not the earlier run's is a clash. Nothing is written before this.
    pub fn declare(
        &mut self,
        files: Vec<String>,
        sequences: Vec<Sequence>,
        dirs: Vec<String>,
        keep: &[&str],
    ) -> Result<(), OutputError> {
        check_declared(&self.root, self.earlier.as_ref(), &files, &sequences, &dirs)?;
        self.lock.claim(&Holder {
            pid: self.manifest.pid,
            started: self.manifest.started.clone(),
        })?;
        self.created.keep();
        // Write-ahead: the union of old and new, so a kill from here on leaves a folder whose
        // manifest lists everything in it.
        let earlier = self.earlier.clone();
        let mut all_files = files.clone();
        let mut all_sequences = sequences.clone();
        let mut all_dirs = dirs.clone();
        if let Some(m) = &earlier {
            all_files.extend(m.files.iter().filter(|f| !files.contains(f)).cloned());
            all_sequences.extend(
                m.sequences
                    .iter()
                    .filter(|s| !sequences.contains(s))
                    .cloned(),
            );
            all_dirs.extend(m.dirs.iter().filter(|d| !dirs.contains(d)).cloned());
        }
        self.manifest.files = all_files;
        self.manifest.sequences = all_sequences;
        self.manifest.dirs = all_dirs;
        self.write_manifest()?;
        if let Some(m) = &earlier {
            remove_earlier(&self.root, m, keep)?;
        }
        self.manifest.files = files;
        self.manifest.sequences = sequences;
        self.manifest.dirs = dirs;
        self.write_manifest()?;
        for d in &self.manifest.dirs {
            let p = resolve(&self.root, d)?;
            fs::create_dir_all(&p).map_err(io_at(&p))?;
        }
        Ok(())
    }

    /// The path of a declared file.
    pub fn path(&self, rel: &str) -> Result<PathBuf, OutputError> {
        if self.manifest.lists(rel) || self.manifest.lists_dir(rel) {
            resolve(&self.root, rel)
        } else {
            Err(OutputError::Undeclared { file: rel.into() })
        }
    }

    /// Writes a declared file whole, through a temporary file and a rename: it is complete or
    /// absent, never truncated.
    pub fn write_atomic(&self, rel: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.path(rel)?;
        write_atomically(&self.root, &path, bytes)
    }

    /// Records the end of the run: the manifest lists the declared files that exist, and says
    /// whether the run completed. The lock is released when `self` drops.
    pub fn finish(&mut self, state: RunState) -> Result<(), OutputError> {
        let root = self.root.clone();
        self.manifest
            .files
            .retain(|f| fs::symlink_metadata(root.join(f)).is_ok());
        self.manifest.state = state;
        self.write_manifest()
    }
}

/// Writes `bytes` to `path` (inside `root`) through a temporary file in `root/.stationarm`
/// and a rename (tempfile's persist).
pub fn write_atomically(root: &Path, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let meta = root.join(META_DIR);
    let mut tmp = tempfile::NamedTempFile::new_in(&meta).map_err(io_at(&meta))?;
    tmp.as_file_mut().write_all(bytes).map_err(io_at(path))?;
    tmp.as_file().sync_data().map_err(io_at(path))?;
    // tempfile creates 0600; outputs are as readable as any other file the run writes.
    use std::os::unix::fs::PermissionsExt;
    tmp.as_file()
        .set_permissions(fs::Permissions::from_mode(0o644))
        .map_err(io_at(path))?;
    tmp.persist(path).map_err(|e| io_at(path)(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests;
