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
    _file: File,
}

/// Opens (or creates) the lock file: never through a link, never blocking on a FIFO, and only
/// when it is a regular file.
fn open_lock_file(path: &Path) -> Result<File, OutputError> {
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC)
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

/// Takes the lock of `meta` (the `.stationarm` folder) for `me`. Returns the lock and the
/// previous holder recorded in the file, if any (a finished or killed run).
pub fn acquire(
    folder: &Path,
    meta: &Path,
    me: &Holder,
) -> Result<(FolderLock, Option<Holder>), OutputError> {
    let path = meta.join("lock");
    let mut file = open_lock_file(&path)?;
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
    let me_json = serde_json::to_string(me).map_err(|e| io_at(&path)(e.into()))?;
    file.set_len(0).map_err(io_at(&path))?;
    file.seek(SeekFrom::Start(0)).map_err(io_at(&path))?;
    file.write_all(me_json.as_bytes()).map_err(io_at(&path))?;
    file.flush().map_err(io_at(&path))?;
    Ok((FolderLock { _file: file }, previous))
}
