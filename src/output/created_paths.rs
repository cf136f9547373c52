//! What opening an output folder created — the folder and its parents, `.stationarm/`, the lock
//! file — before the run declared its outputs. A run refused before it declares removes them
//! again (folders only when empty), so a refused command leaves the disk as it found it.

use std::fs;
use std::path::{Path, PathBuf};

/// Paths created by this run, undone when dropped unless kept.
#[derive(Debug, Default)]
pub struct CreatedPaths {
    /// In the order they were created.
    paths: Vec<(PathBuf, Kind)>,
    keep: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Folder,
    File,
}

impl CreatedPaths {
    /// Records the folders `create_dir_all(dir)` is about to create: `dir` and each missing
    /// parent, outermost first.
    pub fn folders_missing_up_to(&mut self, dir: &Path) {
        let missing: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|p| !p.as_os_str().is_empty() && fs::symlink_metadata(p).is_err())
            .map(Path::to_path_buf)
            .collect();
        self.paths
            .extend(missing.into_iter().rev().map(|p| (p, Kind::Folder)));
    }

    /// Records a file this run created.
    pub fn file(&mut self, path: PathBuf) {
        self.paths.push((path, Kind::File));
    }

    /// The run declared its outputs: what it created is its own from now on.
    pub fn keep(&mut self) {
        self.keep = true;
    }
}

impl Drop for CreatedPaths {
    fn drop(&mut self) {
        if self.keep {
            return;
        }
        for (path, kind) in self.paths.iter().rev() {
            // Best effort: a folder something else wrote into stays, and so does anything
            // that is no longer what this run created.
            let _ = match kind {
                Kind::Folder => fs::remove_dir(path),
                Kind::File if fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) => {
                    fs::remove_file(path)
                }
                Kind::File => Ok(()),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_was_created_is_removed_unless_kept_and_a_folder_written_into_stays() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("a/b/c");
        let mut created = CreatedPaths::default();
        created.folders_missing_up_to(&dir);
        fs::create_dir_all(&dir).unwrap();
        created.file(dir.join("lock"));
        fs::write(dir.join("lock"), "").unwrap();
        drop(created);
        assert!(
            !tmp.path().join("a").exists(),
            "every created folder removed"
        );

        let mut created = CreatedPaths::default();
        created.folders_missing_up_to(&dir);
        fs::create_dir_all(&dir).unwrap();
        fs::write(tmp.path().join("a/b/theirs.txt"), "").unwrap();
        drop(created);
        assert!(!dir.exists());
        assert!(
            tmp.path().join("a/b/theirs.txt").exists(),
            "a folder written into stays"
        );

        let mut created = CreatedPaths::default();
        created.folders_missing_up_to(&dir);
        fs::create_dir_all(&dir).unwrap();
        created.keep();
        drop(created);
        assert!(dir.exists(), "kept");
    }

    #[test]
    fn a_created_file_replaced_by_a_link_or_a_folder_stays() {
        let tmp = tempfile::tempdir().unwrap();
        let theirs = tmp.path().join("theirs.txt");
        fs::write(&theirs, "mine").unwrap();
        let (link, folder) = (tmp.path().join("lock"), tmp.path().join("report.json"));
        let mut created = CreatedPaths::default();
        created.file(link.clone());
        created.file(folder.clone());
        std::os::unix::fs::symlink(&theirs, &link).unwrap();
        fs::create_dir(&folder).unwrap();
        drop(created);
        assert!(
            link.is_symlink(),
            "no longer what the run created: the link stays"
        );
        assert!(folder.is_dir());
        assert_eq!(fs::read_to_string(&theirs).unwrap(), "mine");
    }

    #[test]
    fn only_the_missing_folders_are_recorded_and_an_empty_folder_that_was_there_stays() {
        let tmp = tempfile::tempdir().unwrap();
        let theirs = tmp.path().join("theirs");
        fs::create_dir(&theirs).unwrap();
        let mut created = CreatedPaths::default();
        created.folders_missing_up_to(&theirs.join("x/y"));
        let recorded: Vec<&Path> = created.paths.iter().map(|(p, _)| p.as_path()).collect();
        assert_eq!(recorded, [theirs.join("x"), theirs.join("x/y")]);
        fs::create_dir_all(theirs.join("x/y")).unwrap();
        drop(created);
        assert!(!theirs.join("x").exists());
        assert!(theirs.is_dir(), "an empty folder the run found stays");

        let mut relative = CreatedPaths::default();
        relative.folders_missing_up_to(Path::new("no-such-folder-here/a"));
        let recorded: Vec<&Path> = relative.paths.iter().map(|(p, _)| p.as_path()).collect();
        assert_eq!(
            recorded,
            [
                Path::new("no-such-folder-here"),
                Path::new("no-such-folder-here/a")
            ],
            "a relative path's empty last ancestor is not a folder"
        );
        relative.keep();
    }
}
