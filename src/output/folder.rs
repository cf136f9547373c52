//! Folders the run owns. A run records what it writes in `.stationarm/manifest.json` before it
//! writes it; an earlier run is a folder whose manifest lists what is there, and replacing it
//! removes exactly the files its manifest lists, nothing else. A folder holding anything a
//! manifest does not list is refused, naming one such file; with `--force` the run writes next
//! to such files and never deletes or overwrites one (a name clash is an error). An empty path
//! and the file system's root are refused. The folder is locked for the run's life.
//!
//! Architecture invariant: no code path removes a path the project did not create: the only
//! removals are of files and folders an earlier run's manifest lists.

use std::fs;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

use super::confine::{check_sequence, resolve};
use super::created_paths::CreatedPaths;
use super::error::{io_at, OutputError};
use super::file_names::{LOCK, MANIFEST, META_DIR};
use super::lock::{acquire, FolderLock, Holder};
use super::manifest::{Manifest, RunKind, RunState};
use super::sequence::Sequence;
use crate::input_file::{read_text_bounded, Links, MANIFEST_LIMIT};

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

fn check_path(dir: &Path) -> Result<(), OutputError> {
    if dir.as_os_str().is_empty() {
        return Err(OutputError::EmptyPath);
    }
    let only_root = dir
        .components()
        .all(|c| matches!(c, Component::RootDir | Component::Prefix(_)));
    let resolves_to_root = fs::canonicalize(dir).is_ok_and(|p| p.parent().is_none());
    if only_root || resolves_to_root {
        return Err(OutputError::RootPath {
            path: dir.to_path_buf(),
        });
    }
    if dir.exists() && !dir.is_dir() {
        return Err(OutputError::NotAFolder {
            path: dir.to_path_buf(),
        });
    }
    Ok(())
}

/// Refuses a `.stationarm` that is a link or not a folder.
fn check_meta(dir: &Path) -> Result<(), OutputError> {
    let meta = dir.join(META_DIR);
    match fs::symlink_metadata(&meta) {
        Ok(m) if m.file_type().is_symlink() => Err(OutputError::Symlink { path: meta }),
        Ok(m) if !m.is_dir() => Err(OutputError::NotAFolder { path: meta }),
        _ => Ok(()),
    }
}

/// The folder's manifest: `None` when there is none (or it is not one: then nothing in the
/// folder is taken for this tool's); refused when it is a link, not a regular file, larger
/// than [`MANIFEST_LIMIT`], or lists a path outside the folder.
fn read_manifest(dir: &Path) -> Result<Option<Manifest>, OutputError> {
    check_meta(dir)?;
    let path = dir.join(META_DIR).join(MANIFEST);
    let text = match read_text_bounded(&path, MANIFEST_LIMIT, Links::Refuse) {
        Ok(text) => text,
        Err(e) if e.is_missing() => return Ok(None),
        Err(source) => {
            return Err(OutputError::Bookkeeping {
                what: "manifest",
                source,
            })
        }
    };
    Manifest::parse(&text, &path)
}

/// The first entry under `dir` (relative, `/`-separated) that `earlier` does not list; folders
/// the manifest lists are searched, others are foreign as a whole. Stops at the first found.
fn first_foreign(
    dir: &Path,
    rel: &str,
    earlier: Option<&Manifest>,
) -> Result<Option<String>, OutputError> {
    let entries = fs::read_dir(dir).map_err(io_at(dir))?;
    let mut names: Vec<_> = entries
        .map(|e| e.map(|e| e.file_name()))
        .collect::<Result<_, _>>()
        .map_err(io_at(dir))?;
    names.sort();
    for name in names {
        let name = name.to_string_lossy().into_owned();
        let path = if rel.is_empty() {
            name.clone()
        } else {
            format!("{rel}/{name}")
        };
        if rel.is_empty() && name == META_DIR {
            continue;
        }
        let full = dir.join(&name);
        let meta = full.symlink_metadata().map_err(io_at(&full))?;
        let listed = earlier.is_some_and(|m| m.lists(&path) || m.lists_dir(&path));
        if meta.file_type().is_symlink() && listed {
            return Err(OutputError::Symlink { path: full });
        }
        let is_dir = meta.is_dir();
        let ours = match (is_dir, earlier) {
            (true, Some(m)) if m.lists_dir(&path) => match first_foreign(&full, &path, earlier)? {
                Some(inner) => return Ok(Some(inner)),
                None => true,
            },
            (false, Some(m)) => m.lists(&path),
            _ => false,
        };
        if !ours {
            return Ok(Some(if is_dir { format!("{path}/") } else { path }));
        }
    }
    Ok(None)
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
        let refuse = |earlier: Option<&Manifest>| -> Result<(), OutputError> {
            if !dir.exists() {
                return Ok(());
            }
            if let Some(example) = first_foreign(dir, "", earlier)? {
                if !force {
                    return Err(OutputError::Foreign {
                        path: dir.to_path_buf(),
                        example,
                    });
                }
            }
            match earlier {
                Some(m) if m.kind != kind && !force => Err(OutputError::OtherRun {
                    path: dir.to_path_buf(),
                    kind: m.kind.command().into(),
                    example: m.files.first().cloned().unwrap_or_else(|| META_DIR.into()),
                }),
                _ => Ok(()),
            }
        };
        refuse(read_manifest(dir)?.as_ref())?;
        let meta = dir.join(META_DIR);
        let mut created = CreatedPaths::default();
        created.folders_missing_up_to(&meta);
        fs::create_dir_all(&meta).map_err(io_at(&meta))?;
        let (lock, previous, lock_created) = acquire(dir, &meta)?;
        if lock_created {
            created.file(meta.join(LOCK));
        }
        // Under the lock: the folder as the last holder left it.
        let earlier = match read_manifest(dir).and_then(|m| refuse(m.as_ref()).map(|()| m)) {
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
        let mut notes = Vec::new();
        if let (Some(m), Some(p)) = (&earlier, previous) {
            if m.state == RunState::Running {
                notes.push(format!(
                    "replacing the outputs of a run that was stopped before it finished (pid {}, started {})",
                    p.pid, p.started
                ));
            }
        }
        let manifest = Manifest {
            program: format!("stationarm {}", env!("CARGO_PKG_VERSION")),
            kind,
            command,
            started: me.started,
            pid: me.pid,
            state: RunState::Running,
            files: Vec::new(),
            sequences: Vec::new(),
            dirs: Vec::new(),
        };
        Ok(OutputFolder {
            root: dir.to_path_buf(),
            created,
            lock,
            earlier,
            manifest,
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
        self.check_declared(&files, &sequences, &dirs)?;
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
            self.remove_earlier(m, keep)?;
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

    /// Before anything is written or removed: every path of the earlier run and of this one
    /// is inside the folder with no link on the way, and a declared file that exists is the
    /// earlier run's (a link or a folder in its place is refused too).
    fn check_declared(
        &self,
        files: &[String],
        sequences: &[Sequence],
        dirs: &[String],
    ) -> Result<(), OutputError> {
        let none = Manifest::empty();
        let earlier = self.earlier.as_ref().unwrap_or(&none);
        for d in dirs.iter().chain(&earlier.dirs) {
            resolve(&self.root, d)?;
        }
        for s in &earlier.sequences {
            check_sequence(&self.root, s)?;
        }
        for s in sequences {
            // Numbered files no earlier run's sequence lists are someone else's.
            let first = check_sequence(&self.root, s)?;
            if let Some(file) = first.filter(|_| !earlier.sequences.contains(s)) {
                return Err(OutputError::Clash {
                    path: self.root.clone(),
                    file,
                });
            }
        }
        for f in &earlier.files {
            resolve(&self.root, f)?;
        }
        for f in files {
            let path = resolve(&self.root, f)?;
            let Ok(meta) = fs::symlink_metadata(&path) else {
                continue;
            };
            if !earlier.lists(f) {
                return Err(OutputError::Clash {
                    path: self.root.clone(),
                    file: f.clone(),
                });
            }
            if !meta.is_file() {
                return Err(OutputError::NotAFile { path });
            }
        }
        Ok(())
    }

    /// Removes exactly the earlier run's files (and its folders, once empty).
    fn remove_earlier(&self, m: &Manifest, keep: &[&str]) -> Result<(), OutputError> {
        for f in m.files.iter().filter(|f| !keep.contains(&f.as_str())) {
            remove_file_if_there(&resolve(&self.root, f)?)?;
        }
        for s in &m.sequences {
            check_sequence(&self.root, s)?;
            let dir = resolve(&self.root, &s.dir)?;
            let Ok(entries) = fs::read_dir(&dir) else {
                continue;
            };
            for e in entries.flatten() {
                let rel = format!("{}/{}", s.dir, e.file_name().to_string_lossy());
                if s.matches(&rel) && e.file_type().is_ok_and(|t| t.is_file()) {
                    remove_file_if_there(&e.path())?;
                }
            }
        }
        let mut dirs = m.dirs.clone();
        dirs.sort_by_key(|d| std::cmp::Reverse(d.matches('/').count()));
        for d in dirs {
            let p = resolve(&self.root, &d)?;
            if fs::read_dir(&p).is_ok_and(|mut e| e.next().is_none()) {
                fs::remove_dir(&p).map_err(io_at(&p))?;
            }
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

fn remove_file_if_there(path: &Path) -> Result<(), OutputError> {
    match fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_at(path)(e)),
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
mod tests {
    use super::*;

    fn manifest(files: &[&str], dirs: &[&str]) -> Manifest {
        Manifest {
            program: "stationarm test".into(),
            kind: RunKind::Walk,
            command: Vec::new(),
            started: now_rfc3339(),
            pid: 1,
            state: RunState::Complete,
            files: files.iter().map(|f| f.to_string()).collect(),
            sequences: Vec::new(),
            dirs: dirs.iter().map(|d| d.to_string()).collect(),
        }
    }

    #[test]
    fn an_empty_path_the_root_and_a_file_are_not_output_folders() {
        let tmp = tempfile::tempdir().unwrap();
        let file = tmp.path().join("thesis.txt");
        fs::write(&file, "mine").unwrap();
        assert!(matches!(
            check_path(Path::new("")),
            Err(OutputError::EmptyPath)
        ));
        assert!(matches!(
            check_path(Path::new("/")),
            Err(OutputError::RootPath { .. })
        ));
        let up_to_root = tmp
            .path()
            .join("../".repeat(tmp.path().components().count()));
        assert!(
            matches!(check_path(&up_to_root), Err(OutputError::RootPath { .. })),
            "a path that climbs to the root is the root: {}",
            up_to_root.display()
        );
        assert!(matches!(
            check_path(&file),
            Err(OutputError::NotAFolder { .. })
        ));
        assert!(check_path(&tmp.path().join("new")).is_ok());
        assert!(check_path(tmp.path()).is_ok());
    }

    #[test]
    fn the_start_time_is_rfc3339_and_now() {
        let started = humantime::parse_rfc3339(&now_rfc3339()).unwrap();
        let age = std::time::SystemTime::now()
            .duration_since(started)
            .unwrap();
        assert!(age.as_secs() < 60, "{age:?}");
    }

    #[test]
    fn a_listed_folder_is_searched_and_an_unlisted_one_is_foreign_even_empty() {
        let tmp = tempfile::tempdir().unwrap();
        fs::create_dir_all(tmp.path().join("plots")).unwrap();
        fs::write(tmp.path().join("plots/a.png"), "").unwrap();
        fs::write(tmp.path().join("report.json"), "{}").unwrap();
        let earlier = manifest(&["report.json", "plots/a.png"], &["plots"]);
        assert_eq!(first_foreign(tmp.path(), "", Some(&earlier)).unwrap(), None);
        // The same folder without `plots` in the manifest's folders: foreign as a whole.
        let no_dirs = manifest(&["report.json", "plots/a.png"], &[]);
        assert_eq!(
            first_foreign(tmp.path(), "", Some(&no_dirs)).unwrap(),
            Some("plots/".into())
        );
        // A user's empty folder beside the run's outputs is theirs.
        fs::create_dir_all(tmp.path().join("mine")).unwrap();
        assert_eq!(
            first_foreign(tmp.path(), "", Some(&earlier)).unwrap(),
            Some("mine/".into())
        );
    }

    fn frames() -> Sequence {
        Sequence {
            dir: "frames".into(),
            prefix: "frame_".into(),
            digits: 6,
            suffix: ".png".into(),
        }
    }

    fn strings(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    /// A finished earlier run in `dir`: `files` and two frames written, `dirs` made.
    fn earlier_run(dir: &Path, files: &[&str], dirs: &[&str]) {
        let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), false).unwrap();
        out.declare(strings(files), vec![frames()], strings(dirs), &[])
            .unwrap();
        for f in files {
            fs::write(dir.join(f), "earlier").unwrap();
        }
        for k in 0..2 {
            fs::write(dir.join(format!("frames/frame_{k:06}.png")), "png").unwrap();
        }
        out.finish(RunState::Complete).unwrap();
    }

    fn on_disk_manifest(dir: &Path) -> Manifest {
        read_manifest(dir).unwrap().expect("a manifest")
    }

    #[test]
    fn replacing_an_earlier_run_removes_what_it_listed_except_what_is_kept() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        earlier_run(dir, &["report.json", "old.txt", "runs.jsonl"], &["frames"]);
        let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), false).unwrap();
        let earlier = out.earlier().expect("the earlier run's manifest");
        assert_eq!(
            earlier.files,
            strings(&["report.json", "old.txt", "runs.jsonl"])
        );
        out.declare(
            strings(&["report.json"]),
            vec![frames()],
            strings(&["frames"]),
            &["runs.jsonl"],
        )
        .unwrap();
        assert!(!dir.join("old.txt").exists(), "an earlier file was left");
        assert!(
            !dir.join("report.json").exists(),
            "an earlier file was left"
        );
        assert!(
            !dir.join("frames/frame_000000.png").exists(),
            "an earlier frame was left"
        );
        assert!(dir.join("runs.jsonl").exists(), "a kept file was removed");
    }

    #[test]
    fn a_listed_file_already_gone_is_no_obstacle_to_replacing_the_run() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        earlier_run(dir, &["report.json", "walk.mp4"], &["frames"]);
        fs::remove_file(dir.join("walk.mp4")).unwrap();
        let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), false).unwrap();
        out.declare(
            strings(&["report.json"]),
            vec![frames()],
            strings(&["frames"]),
            &[],
        )
        .unwrap();
        assert!(
            !dir.join("report.json").exists(),
            "the earlier report removed"
        );
    }

    #[test]
    fn another_kind_of_runs_folder_is_refused_naming_the_command_that_made_it() {
        for (kind, command) in [
            (RunKind::Walk, "`walk`"),
            (RunKind::Sweep, "`walk sweep`"),
            (RunKind::Merge, "`walk merge`"),
        ] {
            let tmp = tempfile::tempdir().unwrap();
            let mut out = OutputFolder::open(tmp.path(), kind, Vec::new(), false).unwrap();
            out.declare(strings(&["report.json"]), vec![], vec![], &[])
                .unwrap();
            fs::write(tmp.path().join("report.json"), "{}").unwrap();
            out.finish(RunState::Complete).unwrap();
            drop(out);
            let other = if kind == RunKind::Walk {
                RunKind::Sweep
            } else {
                RunKind::Walk
            };
            let err = OutputFolder::open(tmp.path(), other, Vec::new(), false).unwrap_err();
            assert!(
                err.to_string()
                    .contains(&format!("holds the outputs of {command}")),
                "{err}"
            );
        }
    }

    #[test]
    fn a_bookkeeping_folder_that_is_a_file_is_refused_naming_it() {
        let tmp = tempfile::tempdir().unwrap();
        fs::write(tmp.path().join(META_DIR), "mine").unwrap();
        for force in [false, true] {
            let err = OutputFolder::open(tmp.path(), RunKind::Walk, Vec::new(), force).unwrap_err();
            assert!(
                matches!(&err, OutputError::NotAFolder { path } if path.ends_with(META_DIR)),
                "{err}"
            );
        }
        assert_eq!(
            fs::read_to_string(tmp.path().join(META_DIR)).unwrap(),
            "mine"
        );
    }

    #[test]
    fn with_force_a_users_file_among_the_frames_stays() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        earlier_run(dir, &["report.json"], &["frames"]);
        fs::write(dir.join("frames/notes.txt"), "mine").unwrap();
        let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), true).unwrap();
        out.declare(
            strings(&["report.json"]),
            vec![frames()],
            strings(&["frames"]),
            &[],
        )
        .unwrap();
        assert_eq!(
            fs::read_to_string(dir.join("frames/notes.txt")).unwrap(),
            "mine"
        );
        assert!(!dir.join("frames/frame_000001.png").exists());
    }

    #[test]
    fn a_replacement_that_fails_leaves_a_manifest_listing_old_and_new_once() {
        // The earlier run's `old.txt` is now a folder (forced past the refusal): removing it
        // fails, and the write-ahead manifest on disk lists both runs' outputs, each once.
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        earlier_run(dir, &["report.json", "old.txt"], &["frames", "plots"]);
        fs::remove_file(dir.join("old.txt")).unwrap();
        fs::create_dir_all(dir.join("old.txt/inside")).unwrap();
        let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), true).unwrap();
        let err = out
            .declare(
                strings(&["report.json", "new.txt"]),
                vec![],
                strings(&["frames"]),
                &[],
            )
            .unwrap_err();
        assert!(err.to_string().contains("old.txt"), "{err}");
        let m = on_disk_manifest(dir);
        let mut files = m.files.clone();
        files.sort();
        assert_eq!(files, strings(&["new.txt", "old.txt", "report.json"]));
        assert_eq!(m.sequences, vec![frames()]);
        let mut dirs = m.dirs.clone();
        dirs.sort();
        assert_eq!(dirs, strings(&["frames", "plots"]));
    }

    mod hostile_manifests {
        //! Random manifests — entries with `..`, absolute paths, links planted in the folder,
        //! duplicates — thrown at the replacement logic, with and without `--force`: nothing
        //! outside the output folder changes, whatever is refused.

        use super::super::*;
        use proptest::prelude::*;
        use std::collections::BTreeMap;

        /// Every entry under `dir` (links not followed): its kind and content.
        fn snapshot(dir: &Path) -> BTreeMap<String, String> {
            let mut out = BTreeMap::new();
            let mut todo = vec![dir.to_path_buf()];
            while let Some(d) = todo.pop() {
                for e in fs::read_dir(&d).unwrap() {
                    let p = e.unwrap().path();
                    let rel = p.strip_prefix(dir).unwrap().display().to_string();
                    let m = fs::symlink_metadata(&p).unwrap();
                    let what = if m.file_type().is_symlink() {
                        format!("link {}", fs::read_link(&p).unwrap().display())
                    } else if m.is_dir() {
                        todo.push(p);
                        "dir".into()
                    } else {
                        format!("file {}", fs::read_to_string(&p).unwrap())
                    };
                    out.insert(rel, what);
                }
            }
            out
        }

        /// A user's folder beside the output folder.
        fn victim(root: &Path) -> PathBuf {
            let v = root.join("victim");
            fs::create_dir_all(v.join("frames")).unwrap();
            fs::create_dir_all(v.join("some_empty_dir")).unwrap();
            fs::write(v.join("victim.txt"), "mine").unwrap();
            fs::write(v.join("landing.png"), "my figure").unwrap();
            fs::write(v.join("frames/frame_000000.png"), "my frame").unwrap();
            fs::write(v.join("frames/frame_999999.png"), "my other frame").unwrap();
            v
        }

        /// An entry; `{ABS}` stands for the user's folder's absolute path.
        fn entry() -> impl Strategy<Value = &'static str> {
            prop::sample::select(vec![
                "report.json",
                "plots/landing.png",
                "plots",
                "frames",
                "link/landing.png",
                "link",
                "../victim/victim.txt",
                "../victim/some_empty_dir",
                "../victim",
                "frames/../../victim/landing.png",
                "./report.json",
                ".stationarm/lock",
                "",
                "{ABS}/victim.txt",
                "{ABS}/frames",
                "{ABS}",
            ])
        }

        fn place(entries: &[&str], victim: &Path) -> Vec<String> {
            let abs = victim.display().to_string();
            entries.iter().map(|e| e.replace("{ABS}", &abs)).collect()
        }

        /// The folder's links: none, `link`, `frames` or `plots` to the user's folder, or
        /// `plots/landing.png` to the user's figure.
        fn plant_links(out: &Path, victim: &Path, which: u8) {
            let link =
                |rel: &str, to: &Path| std::os::unix::fs::symlink(to, out.join(rel)).unwrap();
            match which {
                1 => link("link", victim),
                2 => link("frames", &victim.join("frames")),
                3 => link("plots", victim),
                4 => {
                    fs::create_dir_all(out.join("plots")).unwrap();
                    link("plots/landing.png", &victim.join("landing.png"));
                }
                _ => {}
            }
        }

        fn manifest_text(files: &[String], dirs: &[String], seq_dir: &str) -> String {
            serde_json::json!({
                "program": "stationarm 0.1.0", "kind": "walk", "command": [],
                "started": "2026-01-01T00:00:00Z", "pid": 1, "state": "complete",
                "files": files, "dirs": dirs,
                "sequences": [{"dir": seq_dir, "prefix": "frame_", "digits": 6, "suffix": ".png"}],
            })
            .to_string()
        }

        fn replace(out: &Path, force: bool) {
            let Ok(mut folder) = OutputFolder::open(out, RunKind::Walk, Vec::new(), force) else {
                return;
            };
            let frames = Sequence {
                dir: "frames".into(),
                prefix: "frame_".into(),
                digits: 6,
                suffix: ".png".into(),
            };
            let files = vec!["report.json".to_string(), "plots/landing.png".into()];
            let dirs = vec!["frames".to_string(), "plots".into()];
            if folder.declare(files, vec![frames], dirs, &[]).is_ok() {
                let _ = folder.write_atomic("plots/landing.png", b"new");
                if let Ok(dir) = folder.path("frames") {
                    let _ = fs::write(dir.join("frame_000000.png"), "new frame");
                }
                let _ = folder.finish(RunState::Complete);
            }
        }

        proptest! {
            #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]
            #[test]
            fn nothing_outside_the_folder_changes(
                extra_files in prop::collection::vec(entry(), 0..4),
                extra_dirs in prop::collection::vec(entry(), 0..3),
                seq in prop_oneof![3 => Just("frames"), 1 => entry()],
                force in any::<bool>(),
                links in 0u8..5,
            ) {
                let tmp = tempfile::tempdir().unwrap();
                let v = victim(tmp.path());
                let out = tmp.path().join("out");
                fs::create_dir_all(out.join(META_DIR)).unwrap();
                fs::write(out.join("report.json"), "earlier").unwrap();
                plant_links(&out, &v, links);
                let files = [&["report.json", "plots/landing.png"][..], &extra_files].concat();
                let dirs = [&["frames", "plots"][..], &extra_dirs].concat();
                let (files, dirs) = (place(&files, &v), place(&dirs, &v));
                let seq = place(&[seq], &v).remove(0);
                fs::write(
                    out.join(META_DIR).join(MANIFEST),
                    manifest_text(&files, &dirs, &seq),
                )
                .unwrap();
                let before = snapshot(&v);
                replace(&out, force);
                replace(&out, force);
                prop_assert_eq!(snapshot(&v), before, "files {:?} dirs {:?} seq {:?}", files, dirs, seq);
            }
        }
    }
}
