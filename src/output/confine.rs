//! The output folder's confinement: every path the tool removes, replaces or writes is a
//! relative path of plain names resolved inside the folder, and no existing part of it below
//! the folder is a symbolic link. A manifest entry that is absolute, holds `..` or `.`, or
//! points into the tool's bookkeeping is refused before anything is acted on; a link where the
//! tool expects its own file or folder is refused, naming it. The folder itself may be a link
//! the user made: only what is inside it is checked.
//!
//! The checks are made under the folder's lock, just before the tool acts; a link planted
//! between the check and the write by another process racing the run is outside what a lock
//! can guard.

use std::fs;
use std::path::{Path, PathBuf};

use super::error::{io_at, OutputError};
use super::file_names::META_DIR;
use super::sequence::Sequence;

/// The most digits a numbered sequence may have.
const MAX_DIGITS: usize = 20;

/// Why `rel` is not a path inside the folder, if it is not.
pub fn entry_problem(rel: &str) -> Option<&'static str> {
    if rel.is_empty() {
        return Some("is empty");
    }
    if rel.starts_with('/') {
        return Some("is an absolute path");
    }
    if rel.contains('\0') || rel.contains('\\') {
        return Some("holds a NUL or a backslash");
    }
    let mut parts = rel.split('/');
    if parts.clone().any(|p| p == "..") {
        return Some("climbs out with `..`");
    }
    if parts.clone().any(|p| p.is_empty() || p == ".") {
        return Some("has an empty or `.` part");
    }
    if parts.next() == Some(META_DIR) {
        return Some("points into the tool's bookkeeping (.stationarm)");
    }
    None
}

fn name_problem(name: &str) -> Option<&'static str> {
    (name.contains('/') || name.contains('\0') || name.contains('\\'))
        .then_some("holds a `/`, a NUL or a backslash")
}

fn sequence_problem(s: &Sequence) -> Option<(String, &'static str)> {
    if let Some(p) = entry_problem(&s.dir) {
        return Some((s.dir.clone(), p));
    }
    let whole = format!("{}/{}N{}", s.dir, s.prefix, s.suffix);
    if let Some(p) = name_problem(&s.prefix).or_else(|| name_problem(&s.suffix)) {
        return Some((whole, p));
    }
    if s.digits == 0 || s.digits > MAX_DIGITS {
        return Some((whole, "has no digits or more than 20"));
    }
    None
}

/// Refuses a manifest's entries (files and folders, then sequences; the manifest read from
/// `path`) when one is outside its folder, naming the first.
pub fn check_entries<'a>(
    entries: impl IntoIterator<Item = &'a String>,
    sequences: &[Sequence],
    path: &Path,
) -> Result<(), OutputError> {
    let bad = entries
        .into_iter()
        .find_map(|e| entry_problem(e).map(|p| (e.clone(), p)))
        .or_else(|| sequences.iter().find_map(sequence_problem));
    match bad {
        None => Ok(()),
        Some((entry, problem)) => Err(OutputError::BadManifestEntry {
            manifest: path.to_path_buf(),
            entry,
            problem,
        }),
    }
}

/// `root/rel` once `rel` is a path inside the folder and no existing part of it below `root`
/// is a symbolic link (what does not exist yet is fine: the run creates it).
pub fn resolve(root: &Path, rel: &str) -> Result<PathBuf, OutputError> {
    if let Some(problem) = entry_problem(rel) {
        return Err(OutputError::Outside {
            entry: rel.into(),
            problem,
        });
    }
    let mut path = root.to_path_buf();
    for part in rel.split('/') {
        path.push(part);
        match fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => return Err(OutputError::Symlink { path }),
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => break,
            Err(e) => return Err(io_at(&path)(e)),
        }
    }
    Ok(root.join(rel))
}

/// Refuses a link, or anything but a plain file, among `s`'s numbered files in `root`: the
/// run removes and writes those names. Returns the first (by name) of those there are.
pub fn check_sequence(root: &Path, s: &Sequence) -> Result<Option<String>, OutputError> {
    let dir = resolve(root, &s.dir)?;
    let Ok(entries) = fs::read_dir(&dir) else {
        return Ok(None);
    };
    let mut first: Option<String> = None;
    for e in entries {
        let e = e.map_err(io_at(&dir))?;
        let rel = format!("{}/{}", s.dir, e.file_name().to_string_lossy());
        if !s.matches(&rel) {
            continue;
        }
        let kind = e.file_type().map_err(io_at(e.path()))?;
        if kind.is_symlink() {
            return Err(OutputError::Symlink { path: e.path() });
        }
        if !kind.is_file() {
            return Err(OutputError::NotAFile { path: e.path() });
        }
        if first.as_ref().is_none_or(|f| rel < *f) {
            first = Some(rel);
        }
    }
    Ok(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_relative_paths_of_plain_names_outside_the_bookkeeping_are_entries() {
        for ok in ["report.json", "plots/joints.png", "a/b/c", "..x", "x.."] {
            assert_eq!(entry_problem(ok), None, "{ok}");
        }
        for (bad, why) in [
            ("", "is empty"),
            ("/etc/passwd", "is an absolute path"),
            ("../victim.txt", "climbs out with `..`"),
            ("frames/../../x", "climbs out with `..`"),
            ("..", "climbs out with `..`"),
            ("a//b", "has an empty or `.` part"),
            ("./a", "has an empty or `.` part"),
            ("a/", "has an empty or `.` part"),
            (
                ".stationarm/lock",
                "points into the tool's bookkeeping (.stationarm)",
            ),
            (
                ".stationarm",
                "points into the tool's bookkeeping (.stationarm)",
            ),
            ("a\\..\\b", "holds a NUL or a backslash"),
        ] {
            assert_eq!(entry_problem(bad), Some(why), "{bad}");
        }
    }

    use crate::output::Manifest;

    fn check_manifest(m: &Manifest, path: &Path) -> Result<(), OutputError> {
        check_entries(m.files.iter().chain(&m.dirs), &m.sequences, path)
    }

    fn manifest() -> Manifest {
        serde_json::from_str(
            r#"{"program":"t","kind":"walk","command":[],"started":"","pid":1,"state":"complete",
                "files":["report.json"],"sequences":[{"dir":"frames","prefix":"frame_","digits":6,"suffix":".png"}],
                "dirs":["frames"]}"#,
        )
        .unwrap()
    }

    #[test]
    fn a_manifest_with_any_entry_outside_its_folder_is_refused_naming_it() {
        let path = Path::new("/x/.stationarm/manifest.json");
        assert!(check_manifest(&manifest(), path).is_ok());
        let refused = |edit: &dyn Fn(&mut Manifest), entry: &str| {
            let mut m = manifest();
            edit(&mut m);
            let err = check_manifest(&m, path).unwrap_err();
            assert!(
                matches!(&err, OutputError::BadManifestEntry { entry: e, .. } if e == entry),
                "{err}"
            );
            assert!(err.to_string().contains("manifest.json"), "{err}");
        };
        refused(&|m| m.files.push("../victim.txt".into()), "../victim.txt");
        refused(&|m| m.dirs.push("/home".into()), "/home");
        refused(&|m| m.sequences[0].dir = "..".into(), "..");
        refused(
            &|m| m.sequences[0].prefix = "../f".into(),
            "frames/../fN.png",
        );
        refused(&|m| m.sequences[0].suffix = "/x".into(), "frames/frame_N/x");
        refused(&|m| m.sequences[0].prefix = "a\0".into(), "frames/a\0N.png");
        refused(
            &|m| m.sequences[0].suffix = "\\b".into(),
            "frames/frame_N\\b",
        );
        refused(&|m| m.sequences[0].digits = 0, "frames/frame_N.png");
        refused(&|m| m.sequences[0].digits = 21, "frames/frame_N.png");
        let mut widest = manifest();
        widest.sequences[0].digits = MAX_DIGITS;
        assert!(
            check_manifest(&widest, path).is_ok(),
            "20 digits are allowed"
        );
    }

    #[test]
    fn a_path_through_a_file_is_an_error_not_a_path_still_to_create() {
        let tmp = tempfile::tempdir().unwrap();
        fs::write(tmp.path().join("report.json"), "{}").unwrap();
        assert_eq!(
            resolve(tmp.path(), "plots/a.png").unwrap(),
            tmp.path().join("plots/a.png"),
            "what does not exist yet is fine"
        );
        let err = resolve(tmp.path(), "report.json/a.png").unwrap_err();
        assert!(
            err.to_string().contains("report.json/a.png"),
            "the error names the path: {err}"
        );
    }

    #[test]
    fn a_link_anywhere_below_the_folder_is_refused_and_the_folder_itself_may_be_one() {
        let tmp = tempfile::tempdir().unwrap();
        let real = tmp.path().join("real");
        fs::create_dir_all(real.join("plots")).unwrap();
        let user = tmp.path().join("user");
        fs::create_dir_all(&user).unwrap();
        let root = tmp.path().join("link_to_real");
        std::os::unix::fs::symlink(&real, &root).unwrap();
        assert_eq!(
            resolve(&root, "plots/a.png").unwrap(),
            root.join("plots/a.png")
        );
        assert_eq!(resolve(&root, "new/x").unwrap(), root.join("new/x"));
        std::os::unix::fs::symlink(&user, real.join("frames")).unwrap();
        let err = resolve(&root, "frames/frame_000000.png").unwrap_err();
        assert!(
            matches!(&err, OutputError::Symlink { path } if path == &root.join("frames")),
            "{err}"
        );
        std::os::unix::fs::symlink(user.join("landing.png"), real.join("plots/landing.png"))
            .unwrap();
        assert!(matches!(
            resolve(&root, "plots/landing.png"),
            Err(OutputError::Symlink { .. })
        ));
        assert!(matches!(
            resolve(&root, "../user"),
            Err(OutputError::Outside { .. })
        ));
    }

    #[test]
    fn a_link_or_a_folder_among_a_sequences_numbers_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path();
        fs::create_dir_all(root.join("frames")).unwrap();
        fs::write(root.join("frames/frame_000000.png"), "").unwrap();
        fs::write(root.join("frames/notes.txt"), "").unwrap();
        let s = manifest().sequences[0].clone();
        assert!(check_sequence(root, &s).is_ok());
        std::os::unix::fs::symlink("/etc/hostname", root.join("frames/notes2.txt")).unwrap();
        assert!(
            check_sequence(root, &s).is_ok(),
            "a link the run never touches"
        );
        std::os::unix::fs::symlink("/etc/hostname", root.join("frames/frame_000001.png")).unwrap();
        assert!(matches!(
            check_sequence(root, &s),
            Err(OutputError::Symlink { .. })
        ));
        fs::remove_file(root.join("frames/frame_000001.png")).unwrap();
        fs::create_dir(root.join("frames/frame_000002.png")).unwrap();
        assert!(matches!(
            check_sequence(root, &s),
            Err(OutputError::NotAFile { .. })
        ));
    }

    #[test]
    fn the_first_numbered_file_by_name_is_the_one_named() {
        let s = manifest().sequences[0].clone();
        // Several sets, so that the folder's listing order (a hash order on ext4) cannot
        // happen to put the first name first in all of them.
        for start in [0, 1, 2, 3, 10, 20] {
            let tmp = tempfile::tempdir().unwrap();
            let root = tmp.path();
            fs::create_dir_all(root.join("frames")).unwrap();
            assert_eq!(check_sequence(root, &s).unwrap(), None, "none there");
            for n in [3, 7, 0, 5, 1, 6, 2, 4] {
                let name = format!("frames/frame_{:06}.png", start + n);
                fs::write(root.join(name), "").unwrap();
            }
            fs::write(root.join("frames/a_user_file.png"), "").unwrap();
            assert_eq!(
                check_sequence(root, &s).unwrap(),
                Some(format!("frames/frame_{start:06}.png"))
            );
        }
    }
}
