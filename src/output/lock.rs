//! One run per folder: an exclusive lock on `.stationarm/lock`, held for the run's whole life
//! (std's `File::try_lock`, flock(2) on Linux: the kernel drops it when the process dies, so a
//! lock left by a killed run is free for the next one). The lock file names its holder (pid,
//! start time), so a second run can say who holds the folder.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{io_at, OutputError};

/// Who holds (or last held) a folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    /// Process id.
    pub pid: u32,
    /// Start time, RFC 3339 UTC.
    pub started: String,
}

/// The held lock; released when dropped.
#[derive(Debug)]
pub struct FolderLock {
    file: File,
    path: std::path::PathBuf,
}

/// Opens (or creates) the lock file: never through a link, never blocking on a FIFO, and only
/// when it is a regular file.
fn open_lock_file(path: &Path) -> Result<File, OutputError> {
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        // std opens every file close-on-exec already; O_NONBLOCK keeps a device node from
        // blocking the open (a FIFO opened read-write does not block on Linux either way).
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| match e.raw_os_error() {
            Some(libc::ELOOP) => OutputError::Symlink { path: path.into() },
            _ => io_at(path)(e),
        })?;
    if !file.metadata().map_err(io_at(path))?.is_file() {
        return Err(OutputError::NotAFile { path: path.into() });
    }
    Ok(file)
}

/// The holder the lock file names, read within [`HOLDER_LIMIT`] bytes.
fn read_holder(file: &File) -> std::io::Result<Option<Holder>> {
    let mut bytes = Vec::new();
    file.take(HOLDER_LIMIT).read_to_end(&mut bytes)?;
    Ok(serde_json::from_slice(&bytes).ok())
}

/// The most of the lock file read: a holder's record is a few dozen bytes.
const HOLDER_LIMIT: u64 = 4096;

/// Takes the lock of `meta` (the `.stationarm` folder), failing at once when another run holds
/// it. Returns the lock, the previous holder recorded in the file, if any (a finished or killed
/// run), and whether the lock file was created now. The file names its new holder only once
/// the run claims the folder ([`FolderLock::claim`]): a run refused before that leaves the
/// previous holder's record as it was.
pub fn acquire(
    folder: &Path,
    meta: &Path,
) -> Result<(FolderLock, Option<Holder>, bool), OutputError> {
    let path = meta.join(super::file_names::LOCK);
    let existed = std::fs::symlink_metadata(&path).is_ok();
    let file = open_lock_file(&path)?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let holder = read_holder(&file).ok().flatten();
            return Err(OutputError::InUse {
                path: folder.to_path_buf(),
                pid: holder.as_ref().map_or(0, |h| h.pid),
                started: holder.map_or_else(|| "at an unknown time".into(), |h| h.started),
            });
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(io_at(&path)(e)),
    }
    let previous = read_holder(&file).map_err(io_at(&path))?;
    Ok((FolderLock { file, path }, previous, !existed))
}

impl FolderLock {
    /// Records `me` as the folder's holder, for a second run to name.
    pub fn claim(&mut self, me: &Holder) -> Result<(), OutputError> {
        let path = &self.path;
        let me_json = serde_json::to_string(me).map_err(|e| io_at(path)(e.into()))?;
        self.file.set_len(0).map_err(io_at(path))?;
        self.file.seek(SeekFrom::Start(0)).map_err(io_at(path))?;
        self.file
            .write_all(me_json.as_bytes())
            .map_err(io_at(path))?;
        self.file.flush().map_err(io_at(path))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn holder(pid: u32) -> Holder {
        Holder {
            pid,
            started: "2026-01-01T00:00:00Z".into(),
        }
    }

    #[test]
    fn a_held_folder_names_its_claimed_holder_and_a_released_one_is_free_with_its_record() {
        let tmp = tempfile::tempdir().unwrap();
        let meta = tmp.path();
        let (mut lock, previous, created) = acquire(meta, meta).unwrap();
        assert!(created && previous.is_none());
        lock.claim(&holder(4242)).unwrap();
        match acquire(meta, meta) {
            Err(OutputError::InUse { pid, started, .. }) => {
                assert_eq!((pid, started.as_str()), (4242, "2026-01-01T00:00:00Z"))
            }
            other => panic!("not refused as in use: {other:?}"),
        }
        drop(lock);
        let (_lock, previous, created) = acquire(meta, meta).unwrap();
        assert!(!created);
        assert_eq!(previous, Some(holder(4242)));
        let text = std::fs::read_to_string(meta.join("lock")).unwrap();
        assert!(
            text.contains("4242"),
            "acquiring alone rewrites nothing: {text}"
        );
    }

    #[test]
    fn a_claim_replaces_a_longer_record_whole() {
        let tmp = tempfile::tempdir().unwrap();
        let meta = tmp.path();
        std::fs::write(meta.join("lock"), "x".repeat(500)).unwrap();
        let (mut lock, previous, _) = acquire(meta, meta).unwrap();
        assert_eq!(previous, None, "an unreadable record is no holder");
        lock.claim(&holder(7)).unwrap();
        let text = std::fs::read_to_string(meta.join("lock")).unwrap();
        assert_eq!(serde_json::from_str::<Holder>(&text).unwrap(), holder(7));
    }

    #[test]
    fn a_link_a_fifo_or_an_endless_file_where_the_lock_belongs_is_refused_or_read_within_bounds() {
        let tmp = tempfile::tempdir().unwrap();
        let meta = tmp.path();
        std::os::unix::fs::symlink("/dev/zero", meta.join("lock")).unwrap();
        assert!(matches!(
            acquire(meta, meta),
            Err(OutputError::Symlink { .. })
        ));
        std::fs::remove_file(meta.join("lock")).unwrap();
        let c = std::ffi::CString::new(meta.join("lock").to_str().unwrap()).unwrap();
        // SAFETY: a valid, NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        assert!(matches!(
            acquire(meta, meta),
            Err(OutputError::NotAFile { .. })
        ));
        std::fs::remove_file(meta.join("lock")).unwrap();
        let f = std::fs::File::create(meta.join("lock")).unwrap();
        f.set_len(1 << 30).unwrap();
        let (_lock, previous, _) = acquire(meta, meta).unwrap();
        assert_eq!(previous, None, "read within {HOLDER_LIMIT} bytes");
    }
}
