//! Replacing an earlier run's outputs: before anything is written or removed every path of
//! both runs is checked (inside the folder, no link on the way, a declared file that exists is
//! the earlier run's); then exactly the earlier run's files are removed (those a resumed run
//! keeps excepted), and its folders once empty.
//!
//! Architecture invariant: the only removals are of files and folders an earlier run's
//! manifest lists.

use std::fs;
use std::path::Path;

use super::confine::{check_sequence, resolve};
use super::error::{io_at, OutputError};
use super::manifest::Manifest;
use super::sequence::Sequence;

/// Before anything is written or removed: every path of the `earlier` run and of this one
/// (`files`, `sequences`, `dirs`) is inside the folder with no link on the way, and a declared file that exists is the
/// earlier run's (a link or a folder in its place is refused too).
pub(super) fn check_declared(
    root: &Path,
    earlier: Option<&Manifest>,
    files: &[String],
    sequences: &[Sequence],
    dirs: &[String],
) -> Result<(), OutputError> {
    let none = Manifest::empty();
    let earlier = earlier.unwrap_or(&none);
    for d in dirs.iter().chain(&earlier.dirs) {
        resolve(root, d)?;
    }
    for s in &earlier.sequences {
        check_sequence(root, s)?;
    }
    for s in sequences {
        // Numbered files no earlier run's sequence lists are someone else's.
        let first = check_sequence(root, s)?;
        if let Some(file) = first.filter(|_| !earlier.sequences.contains(s)) {
            return Err(OutputError::Clash {
                path: root.to_path_buf(),
                file,
            });
        }
    }
    for f in &earlier.files {
        resolve(root, f)?;
    }
    for f in files {
        let path = resolve(root, f)?;
        let Ok(meta) = fs::symlink_metadata(&path) else {
            continue;
        };
        if !earlier.lists(f) {
            return Err(OutputError::Clash {
                path: root.to_path_buf(),
                file: f.clone(),
            });
        }
        if !meta.is_file() {
            return Err(OutputError::NotAFile { path });
        }
    }
    Ok(())
}

/// Removes exactly the earlier run's files (but those in `keep`), and its folders once empty.
pub(super) fn remove_earlier(root: &Path, m: &Manifest, keep: &[&str]) -> Result<(), OutputError> {
    for f in m.files.iter().filter(|f| !keep.contains(&f.as_str())) {
        remove_file_if_there(&resolve(root, f)?)?;
    }
    for s in &m.sequences {
        check_sequence(root, s)?;
        let dir = resolve(root, &s.dir)?;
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
        let p = resolve(root, &d)?;
        if fs::read_dir(&p).is_ok_and(|mut e| e.next().is_none()) {
            fs::remove_dir(&p).map_err(io_at(&p))?;
        }
    }
    Ok(())
}

fn remove_file_if_there(path: &Path) -> Result<(), OutputError> {
    match fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_at(path)(e)),
    }
}
