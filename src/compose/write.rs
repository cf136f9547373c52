//! The composed model written as a new file: first to a temporary file created beside it (so a
//! write cut short leaves no model behind), loaded back from there as `walk` loads any model
//! (`Sim::load`: the checks every model passes, on the bytes written, its files found from the
//! folder it goes to), then given its name without replacing anything there (a hard link, or a
//! rename that refuses to replace). Only the temporary file this created is ever removed.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use super::ComposeError;
use crate::sim::Sim;

/// Temporary names tried before giving up (another process may hold the first ones).
const TEMP_TRIES: u32 = 100;

/// Writes `xml` to `out`, which must not exist, once it loads as a model.
pub fn write_new(xml: &str, out: &Path) -> Result<(), ComposeError> {
    let write_error = |source| ComposeError::Write {
        path: out.to_path_buf(),
        source,
    };
    let (temp, mut file) = TempFile::create(out).map_err(write_error)?;
    file.write_all(xml.as_bytes())
        .and_then(|()| file.sync_all())
        .map_err(write_error)?;
    drop(file);
    Sim::load(&temp.path).map_err(|source| ComposeError::Written {
        path: out.to_path_buf(),
        source,
    })?;
    temp.link_to(out)
}

/// A file this created, removed when dropped unless it was renamed into place.
struct TempFile {
    /// Its path.
    path: PathBuf,
    /// Whether it is still there to remove.
    armed: bool,
}

impl TempFile {
    /// A new, empty file beside `out` (`.<name>.<pid>-<k>.tmp.xml` in its folder), created so
    /// that it cannot be one that was there before.
    fn create(out: &Path) -> std::io::Result<(TempFile, File)> {
        let dir = super::folder_of(out);
        let name = out
            .file_name()
            .map_or_else(|| "model".into(), |n| n.to_string_lossy().into_owned());
        let mut last = None;
        for k in 0..TEMP_TRIES {
            let path = dir.join(format!(".{name}.{}-{k}.tmp.xml", std::process::id()));
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(file) => return Ok((TempFile { path, armed: true }, file)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => return Err(e),
            }
        }
        Err(last.unwrap_or_else(|| std::io::Error::other("no temporary name is free")))
    }

    /// Gives the file the name `out` when nothing is there: a hard link (the temporary name
    /// then removed), or, where the file system has none, a rename that never replaces.
    fn link_to(mut self, out: &Path) -> Result<(), ComposeError> {
        let exists = || ComposeError::Exists {
            path: out.to_path_buf(),
        };
        match std::fs::hard_link(&self.path, out) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(exists()),
            Err(link_error) => match rename_no_replace(&self.path, out) {
                Ok(()) => {
                    self.armed = false;
                    Ok(())
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(exists()),
                Err(_) => Err(ComposeError::Write {
                    path: out.to_path_buf(),
                    source: link_error,
                }),
            },
        }
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if self.armed {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Renames `from` to `to`, failing with `AlreadyExists` rather than replacing what is there.
fn rename_no_replace(from: &Path, to: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes())
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))
    };
    let (from, to) = (c(from)?, c(to)?);
    // SAFETY: both are valid NUL-terminated paths, alive for the call.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            from.as_ptr(),
            libc::AT_FDCWD,
            to.as_ptr(),
            libc::RENAME_NOREPLACE,
        )
    };
    if rc == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names in `dir`.
    fn names(dir: &Path) -> Vec<String> {
        let mut out: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        out.sort();
        out
    }

    #[test]
    fn a_model_that_fails_to_load_back_is_not_written_and_no_temporary_file_stays() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("m.xml");
        let err = write_new("<mujoco><worldbody/></mujoco>", &out).unwrap_err();
        assert!(matches!(err, ComposeError::Written { .. }), "{err}");
        assert!(err.to_string().contains("m.xml"), "{err}");
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
    }

    #[test]
    fn a_model_that_loads_is_written_and_what_is_there_is_never_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let xml = crate::test_support::shipped_xml();
        let out = dir.path().join("m.xml");
        write_new(&xml, &out).unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), xml);
        assert_eq!(names(dir.path()), ["m.xml"]);

        let mine = dir.path().join("mine.xml");
        std::fs::write(&mine, "mine").unwrap();
        let err = write_new(&xml, &mine).unwrap_err();
        assert!(matches!(err, ComposeError::Exists { .. }), "{err}");
        assert_eq!(std::fs::read_to_string(&mine).unwrap(), "mine");
        assert_eq!(names(dir.path()), ["m.xml", "mine.xml"]);
    }

    #[test]
    fn a_rename_never_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::fs::write(&a, "a").unwrap();
        std::fs::write(&b, "b").unwrap();
        let err = rename_no_replace(&a, &b).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::AlreadyExists, "{err}");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "b");
        rename_no_replace(&a, &dir.path().join("c")).unwrap();
        assert!(!a.exists());
    }
}
