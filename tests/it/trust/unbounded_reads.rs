//! Inputs are read within a documented size and only when they are regular files: a scenario
//! that is `/dev/zero`, a directory or a FIFO, a manifest linked to `/dev/zero` or grown past
//! its limit, and a FIFO where the folder's lock belongs are refused by name, at once.

use std::fs;
use std::os::unix::fs::symlink;
use std::time::{Duration, Instant};

use crate::support::fails;
use crate::support::folders::{earlier_walk, mkfifo, snapshot};

/// `walk ARGS` fails naming `needle` within a few seconds (no read until memory runs out, no
/// block on a FIFO).
fn refused_at_once(args: &[&str], needle: &str) {
    let t = Instant::now();
    let e = fails(args);
    assert!(e.contains(needle), "{args:?}: {e}");
    assert!(
        t.elapsed() < Duration::from_secs(20),
        "{args:?} took {:?}",
        t.elapsed()
    );
}

#[test]
fn a_scenario_that_is_dev_zero_a_folder_or_a_fifo_is_refused_by_kind() {
    let tmp = tempfile::tempdir().unwrap();
    refused_at_once(&["--scenario", "/dev/zero"], "is not a regular file");
    let dir = tmp.path().display().to_string();
    refused_at_once(&["--scenario", &dir], "is a directory");
    let fifo = tmp.path().join("scenario.toml");
    mkfifo(&fifo);
    refused_at_once(
        &["--scenario", fifo.to_str().unwrap()],
        "is not a regular file",
    );
}

#[test]
fn a_scenario_larger_than_its_limit_is_refused_before_it_is_read() {
    let tmp = tempfile::tempdir().unwrap();
    let big = tmp.path().join("big.toml");
    let f = fs::File::create(&big).unwrap();
    f.set_len(stationarm::input_file::SCENARIO_LIMIT + 1)
        .unwrap();
    refused_at_once(&["--scenario", big.to_str().unwrap()], "is larger than");
}

#[test]
fn a_manifest_linked_to_dev_zero_or_too_large_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    earlier_walk(&out);
    let manifest = out.join(".stationarm/manifest.json");
    fs::remove_file(&manifest).unwrap();
    symlink("/dev/zero", &manifest).unwrap();
    let o = out.to_str().unwrap();
    refused_at_once(&["--no-render", "-o", o], "is a symbolic link");
    fs::remove_file(&manifest).unwrap();
    let f = fs::File::create(&manifest).unwrap();
    f.set_len(stationarm::input_file::MANIFEST_LIMIT + 1)
        .unwrap();
    let before = snapshot(&out);
    refused_at_once(&["--no-render", "-o", o], "is larger than");
    assert_eq!(snapshot(&out), before);
}

#[test]
fn a_fifo_where_the_lock_belongs_is_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    earlier_walk(&out);
    mkfifo(&out.join(".stationarm/lock"));
    refused_at_once(
        &["--no-render", "-o", out.to_str().unwrap()],
        "lock is not a regular file",
    );
}
