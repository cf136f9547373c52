//! Output folders as an earlier run (or a colleague's tarball) left them, written by hand; a
//! snapshot of a tree to prove a command changed nothing; a folder copied; a FIFO made.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use sha2::{Digest, Sha256};

/// A walk's manifest listing `files`, the frames sequence in `frames_dir` and `dirs`.
pub fn manifest(files: &[&str], frames_dir: &str, dirs: &[&str]) -> String {
    serde_json::json!({
        "program": "stationarm 0.1.0", "kind": "walk", "command": ["walk"],
        "started": "2026-01-01T00:00:00Z", "pid": 1, "state": "complete",
        "files": files, "dirs": dirs,
        "sequences": [{"dir": frames_dir, "prefix": "frame_", "digits": 6, "suffix": ".png"}],
    })
    .to_string()
}

/// Writes `text` as `dir`'s manifest.
pub fn write_manifest(dir: &Path, text: &str) {
    fs::create_dir_all(dir.join(".stationarm")).unwrap();
    fs::write(dir.join(".stationarm/manifest.json"), text).unwrap();
}

/// An earlier walk's folder: a report, telemetry, a plot and three frames, all listed.
pub fn earlier_walk(dir: &Path) {
    let files = ["report.json", "telemetry.csv", "plots/landing.png"];
    for f in files {
        plant(dir, f, "earlier");
    }
    for k in 0..3 {
        plant(dir, &format!("frames/frame_{k:06}.png"), "frame");
    }
    write_manifest(dir, &manifest(&files, "frames", &["frames", "plots"]));
}

/// Writes `text` at `dir/rel`, making its folders.
pub fn plant(dir: &Path, rel: &str, text: &str) {
    let p = dir.join(rel);
    fs::create_dir_all(p.parent().unwrap()).unwrap();
    fs::write(p, text).unwrap();
}

/// Every entry under `dir`, links not followed: its kind and, for a file, its SHA-256.
pub fn snapshot(dir: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().display().to_string();
            let m = fs::symlink_metadata(&p).unwrap();
            let what = if m.file_type().is_symlink() {
                format!("link to {}", fs::read_link(&p).unwrap().display())
            } else if m.is_dir() {
                todo.push(p);
                "folder".into()
            } else if m.is_file() {
                format!("{:x}", Sha256::digest(fs::read(&p).unwrap()))
            } else {
                "special".into()
            };
            out.insert(rel, what);
        }
    }
    out
}

/// Copies the folder `from` to `to`, recursively (files and folders only).
pub fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for entry in fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Makes a FIFO at `path`.
pub fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: a valid, NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
}
