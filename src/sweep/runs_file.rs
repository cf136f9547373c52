//! Reading `runs.jsonl`: opened only as a regular file and never through a symbolic link, read
//! a line at a time within [`RECORD_LINE_LIMIT`], so a file ending in NUL bytes or grown
//! without bound is never read whole. A line longer than the limit, one cut short (no newline
//! at its end: what a kill leaves) or one that is not a record is an error naming the file and
//! the line. `--resume` reads the records up to the last newline ([`complete_length`],
//! [`for_each_line_within`]) and, only once it accepted them, drops a cut-short last line
//! ([`truncate_to`]); [`finished_runs`] is what it reads.

use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

use super::error::{io_at, SweepError};
use super::provenance::Provenance;
use super::record::RunRecord;
use super::record_check::RecordCheck;
use super::Shard;
use crate::input_file::{next_line, open_regular, InputFileError, Line, Links, RECORD_LINE_LIMIT};
use crate::output::file_names::RUNS;

/// Calls `f(line, record, bytes)` for every record of `path` (line from 1, blank lines
/// skipped).
pub fn for_each_line(
    path: &Path,
    f: impl FnMut(usize, RunRecord, &[u8]) -> Result<(), SweepError>,
) -> Result<(), SweepError> {
    for_each_line_within(path, u64::MAX, f)
}

/// [`for_each_line`] over the first `len` bytes of `path` only.
pub fn for_each_line_within(
    path: &Path,
    len: u64,
    mut f: impl FnMut(usize, RunRecord, &[u8]) -> Result<(), SweepError>,
) -> Result<(), SweepError> {
    let file = open_regular(path, Links::Refuse)?;
    let mut reader = BufReader::new(file.take(len));
    let bad = |line: usize, message: String| SweepError::BadRecord {
        path: path.to_path_buf(),
        line,
        message,
    };
    for n in 1.. {
        let bytes =
            match next_line(&mut reader, RECORD_LINE_LIMIT).map_err(io_at(path))? {
                Line::End => return Ok(()),
                Line::Whole(b) => b,
                Line::Partial(_) => return Err(bad(
                    n,
                    "the line is cut short (no newline at its end): the sweep was stopped while \
                     writing it; `walk sweep --resume` on its folder drops it"
                        .into(),
                )),
                Line::TooLong => {
                    return Err(bad(
                        n,
                        format!("longer than {RECORD_LINE_LIMIT} bytes, the longest record read"),
                    ))
                }
            };
        if bytes.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let rec: RunRecord = serde_json::from_slice(&bytes).map_err(|e| bad(n, e.to_string()))?;
        f(n, rec, &bytes)?;
    }
    Ok(())
}

/// The runs a sweep's `runs.jsonl` (`path`) finished, as `--resume` reads them: the records up
/// to its last newline (a line cut short by a kill, and NUL bytes after it, are not read), each
/// checked against the sweep `provenance` describes, in its shard (`RecordCheck`); and that
/// length (`None`: no file, an error then). Nothing is written. A record that is not the
/// sweep's is an error naming the file and the line.
pub fn finished_runs(
    path: &Path,
    provenance: &Provenance,
) -> Result<(HashSet<u64>, Option<u64>), SweepError> {
    let complete = complete_length(path)?;
    let mut done = HashSet::new();
    let mut check = RecordCheck::new(provenance);
    for_each_line_within(path, complete.unwrap_or(u64::MAX), |line, rec, _| {
        check.check(provenance.shard, path, line, &rec)?;
        done.insert(rec.run);
        Ok(())
    })?;
    Ok((done, complete))
}

/// The length of `path` up to and with its last newline (`None`: no file): what is left once a
/// line cut short by a kill, and NUL bytes a crash left after it, are dropped. Reads the file
/// backwards a block at a time, never writing; a last line longer than [`RECORD_LINE_LIMIT`]
/// that is not all NUL bytes is an error. Never follows a link.
pub fn complete_length(path: &Path) -> Result<Option<u64>, SweepError> {
    const BLOCK: u64 = 1 << 16;
    let Some(mut f) = open_runs(path, false)? else {
        return Ok(None);
    };
    let len = f.metadata().map_err(io_at(path))?.len();
    let (mut end, mut only_nul) = (len, true);
    loop {
        let start = end.saturating_sub(BLOCK);
        let mut block = vec![0u8; (end - start) as usize];
        f.seek(SeekFrom::Start(start)).map_err(io_at(path))?;
        f.read_exact(&mut block).map_err(io_at(path))?;
        if let Some(i) = block.iter().rposition(|&b| b == b'\n') {
            return Ok(Some(start + i as u64 + 1));
        }
        only_nul &= block.iter().all(|&b| b == 0);
        if !only_nul && len - start > RECORD_LINE_LIMIT {
            return Err(io_at(path)(std::io::Error::other(format!(
                "its last line is longer than {RECORD_LINE_LIMIT} bytes, the longest record read"
            ))));
        }
        if start == 0 {
            return Ok(Some(0));
        }
        end = start;
    }
}

/// Cuts `path` to `len` bytes if it is longer. Never follows a link.
pub fn truncate_to(path: &Path, len: u64) -> Result<(), SweepError> {
    let Some(f) = open_runs(path, true)? else {
        return Ok(());
    };
    if f.metadata().map_err(io_at(path))?.len() > len {
        f.set_len(len).map_err(io_at(path))?;
    }
    Ok(())
}

/// Opens `runs.jsonl` (`None`: not there) when it is a regular file, never through a link.
fn open_runs(path: &Path, write: bool) -> Result<Option<File>, SweepError> {
    let f = match OpenOptions::new()
        .read(true)
        .write(write)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC)
        .open(path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) if e.raw_os_error() == Some(libc::ELOOP) => {
            return Err(InputFileError::Link { path: path.into() }.into())
        }
        Err(e) => return Err(io_at(path)(e)),
    };
    if !f.metadata().map_err(io_at(path))?.is_file() {
        return Err(InputFileError::NotRegular { path: path.into() }.into());
    }
    Ok(Some(f))
}

/// Calls `f(path, line, record, bytes)` for every record of every shard, each checked against
/// the sweep; returns the check, with the runs seen.
pub(super) fn scan_shards(
    dirs: &[PathBuf],
    shards: &[Shard],
    provenance: &Provenance,
    mut f: impl FnMut(&Path, usize, &RunRecord, &[u8]) -> Result<(), SweepError>,
) -> Result<RecordCheck, SweepError> {
    let mut check = RecordCheck::new(provenance);
    for (dir, &shard) in dirs.iter().zip(shards) {
        let path = dir.join(RUNS);
        for_each_line(&path, |line, rec, bytes| {
            check.check(shard, &path, line, &rec)?;
            f(&path, line, &rec, bytes)
        })?;
    }
    Ok(check)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What a resume does once it accepted the records.
    fn drop_partial_line(path: &Path) -> Result<(), SweepError> {
        match complete_length(path)? {
            Some(len) => truncate_to(path, len),
            None => Ok(()),
        }
    }

    #[test]
    fn the_complete_records_are_read_without_the_cut_short_line_and_nothing_is_written() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("runs.jsonl");
        let bytes = b"not a record\n{\"cut".to_vec();
        std::fs::write(&p, &bytes).unwrap();
        assert_eq!(complete_length(&p).unwrap(), Some(13));
        assert_eq!(std::fs::read(&p).unwrap(), bytes);
        let err = for_each_line_within(&p, 13, |_, _, _| Ok(())).unwrap_err();
        assert!(err.to_string().contains("line 1"), "{err}");
        std::fs::write(&p, b"\n\n{\"cut").unwrap();
        for_each_line_within(&p, 2, |_, _, _| panic!("a record")).unwrap();
        assert_eq!(complete_length(&tmp.path().join("none")).unwrap(), None);
    }

    fn record(run: u64) -> String {
        let rec = crate::test_support::failed_run(run);
        serde_json::to_string(&rec).unwrap() + "\n"
    }

    #[test]
    fn the_finished_runs_are_the_checked_records_before_the_cut_short_line() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("runs.jsonl");
        let provenance = crate::sweep::provenance::tests::sample();
        let complete = record(0) + "\n" + &record(2);
        let bytes = complete.clone() + "{\"run\":1,";
        std::fs::write(&p, &bytes).unwrap();
        let (done, len) = finished_runs(&p, &provenance).unwrap();
        assert_eq!(done, HashSet::from([0, 2]));
        assert_eq!(len, Some(complete.len() as u64));
        assert_eq!(
            std::fs::read(&p).unwrap(),
            bytes.as_bytes(),
            "nothing written"
        );
        std::fs::write(&p, record(0) + &record(3)).unwrap();
        let err = finished_runs(&p, &provenance).unwrap_err();
        assert!(
            matches!(
                err,
                SweepError::OutOfSweep {
                    line: 2,
                    run: 3,
                    ..
                }
            ),
            "{err}"
        );
        let err = finished_runs(&tmp.path().join("none"), &provenance).unwrap_err();
        assert!(err.to_string().contains("does not exist"), "{err}");
    }

    #[test]
    fn a_cut_short_line_and_nul_bytes_after_it_are_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("runs.jsonl");
        let mut bytes = b"{\"a\":1}\n{\"b\":".to_vec();
        bytes.extend(std::iter::repeat_n(0u8, 300_000));
        std::fs::write(&p, &bytes).unwrap();
        drop_partial_line(&p).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"{\"a\":1}\n");
        std::fs::write(&p, vec![0u8; 3 << 20]).unwrap();
        drop_partial_line(&p).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"");
    }

    #[test]
    fn a_link_is_refused_and_its_target_left_alone() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("target");
        std::fs::write(&target, b"x\ny").unwrap();
        let link = tmp.path().join("runs.jsonl");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let err = drop_partial_line(&link).unwrap_err().to_string();
        assert!(err.contains("symbolic link"), "{err}");
        assert_eq!(std::fs::read(&target).unwrap(), b"x\ny");
        let err = for_each_line(&link, |_, _, _| Ok(())).unwrap_err();
        assert!(err.to_string().contains("symbolic link"), "{err}");
    }

    #[test]
    fn a_last_line_longer_than_the_limit_is_an_error() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("runs.jsonl");
        std::fs::write(&p, vec![b'x'; RECORD_LINE_LIMIT as usize + (1 << 17)]).unwrap();
        let err = drop_partial_line(&p).unwrap_err().to_string();
        assert!(err.contains("longer than"), "{err}");
        assert_eq!(
            std::fs::metadata(&p).unwrap().len(),
            RECORD_LINE_LIMIT + (1 << 17)
        );
    }
}
