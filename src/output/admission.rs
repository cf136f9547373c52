//! Whether a run may take a folder, decided before anything in it changes: the path (not
//! empty, not the file system's root, not a file), the bookkeeping folder (not a link, a
//! folder), the earlier run's manifest, the first entry no manifest lists, and the refusal of
//! foreign entries (unless `--force`) and of another kind of run's outputs (unless `--force`).
//! In a sweep's or a merge's folder, a failed run's replay folder (`replay_<run>/`, holding the
//! manifest of the `walk --replay` that wrote it) is not foreign: the page's replay command
//! writes it there, and the sweep neither lists nor touches it.

use std::fs;
use std::path::{Component, Path};

use super::error::{io_at, OutputError};
use super::file_names::{is_replay_dir, MANIFEST, META_DIR};
use super::manifest::{Manifest, RunKind};
use crate::input_file::{read_text_bounded, Links, MANIFEST_LIMIT};

/// Refuses an empty path, the file system's root (or a path that resolves to it) and a path
/// that is not a folder.
pub(super) fn check_path(dir: &Path) -> Result<(), OutputError> {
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
pub(super) fn read_manifest(dir: &Path) -> Result<Option<Manifest>, OutputError> {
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

/// Refuses the existing folder `dir` for a run of `kind` when it holds an entry `earlier` does
/// not list, or another kind of run's outputs; `force` lets both pass.
pub(super) fn refuse(
    dir: &Path,
    earlier: Option<&Manifest>,
    kind: RunKind,
    force: bool,
) -> Result<(), OutputError> {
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
        if rel.is_empty() && is_dir && !listed && is_replay_of_a_run(&full, &name, earlier) {
            continue;
        }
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

/// Whether `full` (named `name`, a folder, not a link) in a sweep's or a merge's folder (whose
/// manifest is `earlier`) is one of its failed runs' replay folders: named `replay_<run>` and
/// holding the manifest of the `walk --replay` that wrote it.
fn is_replay_of_a_run(full: &Path, name: &str, earlier: Option<&Manifest>) -> bool {
    let of_sweep = earlier.is_some_and(|m| matches!(m.kind, RunKind::Sweep | RunKind::Merge));
    of_sweep
        && is_replay_dir(name)
        && matches!(
            read_manifest(full),
            Ok(Some(m)) if m.kind == RunKind::Walk
                && m.command.iter().any(|a| a == "--replay" || a.starts_with("--replay="))
        )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::RunState;

    fn manifest(files: &[&str], dirs: &[&str]) -> Manifest {
        Manifest {
            program: "stationarm test".into(),
            kind: RunKind::Walk,
            command: Vec::new(),
            started: "2026-01-01T00:00:00Z".into(),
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

    #[test]
    fn a_replay_folder_is_not_foreign_in_a_sweep_s_folder_only() {
        let tmp = tempfile::tempdir().unwrap();
        fs::write(tmp.path().join("runs.jsonl"), "").unwrap();
        let mut sweep = manifest(&["runs.jsonl"], &[]);
        sweep.kind = RunKind::Sweep;
        let replay = tmp.path().join("replay_3");
        fs::create_dir_all(replay.join(META_DIR)).unwrap();
        // Without a replay's manifest: foreign.
        assert_eq!(
            first_foreign(tmp.path(), "", Some(&sweep)).unwrap(),
            Some("replay_3/".into())
        );
        let mut walk = manifest(&["report.json"], &[]);
        walk.command = vec!["walk".into(), "--replay".into(), "out/runs.jsonl:3".into()];
        fs::write(
            replay.join(META_DIR).join(MANIFEST),
            serde_json::to_string(&walk).unwrap(),
        )
        .unwrap();
        assert_eq!(first_foreign(tmp.path(), "", Some(&sweep)).unwrap(), None);
        // A walk's folder, or a name that is not a run's, keeps it foreign.
        let mut walk_dir = manifest(&["runs.jsonl"], &[]);
        walk_dir.kind = RunKind::Walk;
        assert_eq!(
            first_foreign(tmp.path(), "", Some(&walk_dir)).unwrap(),
            Some("replay_3/".into())
        );
        fs::rename(&replay, tmp.path().join("replay_x")).unwrap();
        assert_eq!(
            first_foreign(tmp.path(), "", Some(&sweep)).unwrap(),
            Some("replay_x/".into())
        );
        assert!(
            is_replay_dir("replay_12") && !is_replay_dir("replay_") && !is_replay_dir("replay_1a")
        );
    }
}
