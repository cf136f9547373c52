//! A results folder from someone else never reaches outside itself: a manifest entry that
//! climbs out, is absolute, or names another folder is refused naming the entry and the
//! manifest; a link where the tool keeps its own file or folder is refused, with and without
//! `--force`; the output folder itself may be a link the user made.

use std::fs;
use std::os::unix::fs::symlink;
use std::path::Path;

use crate::support::folders::{earlier_walk, manifest, plant, snapshot, write_manifest};
use crate::support::{fails, walk};

/// `walk --no-render -o out` (and with `--force`) fails naming `needle`; `victim` is unchanged.
fn refused_and_untouched(out: &Path, victim: &Path, needle: &str) {
    for force in [false, true] {
        let before = snapshot(victim);
        let mut args = vec!["--no-render", "-o", out.to_str().unwrap()];
        if force {
            args.push("--force");
        }
        let e = fails(&args);
        assert!(e.contains(needle), "force {force}: {e}");
        assert_eq!(snapshot(victim), before, "force {force}: {e}");
    }
}

/// A user's folder `victim` beside the output folder `out`, with a file and an empty folder.
fn beside(tmp: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let victim = tmp.join("victim");
    plant(&victim, "victim.txt", "mine");
    fs::create_dir_all(victim.join("some_empty_dir")).unwrap();
    (tmp.join("out"), victim)
}

#[test]
fn a_manifest_entry_climbing_out_with_dotdot_is_refused_and_deletes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    plant(&out, "report.json", "earlier");
    write_manifest(
        &out,
        &manifest(&["report.json", "../victim/victim.txt"], "frames", &[]),
    );
    refused_and_untouched(&out, &victim, "`../victim/victim.txt`, which climbs out");
    let e = fails(&["--no-render", "-o", out.to_str().unwrap()]);
    assert!(e.contains(".stationarm/manifest.json"), "{e}");
    assert!(
        out.join("report.json").exists(),
        "nothing of the folder removed either"
    );
}

#[test]
fn an_absolute_path_in_the_manifest_is_refused_and_deletes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    let abs = victim.join("victim.txt").display().to_string();
    write_manifest(&out, &manifest(&[&abs], "frames", &[]));
    refused_and_untouched(&out, &victim, "is an absolute path");
}

#[test]
fn a_sequence_in_another_folder_is_refused_and_its_files_stay() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    plant(&victim, "frame_000000.png", "my photo");
    write_manifest(&out, &manifest(&[], "../victim", &[]));
    refused_and_untouched(&out, &victim, "`../victim`");
    let abs = victim.display().to_string();
    write_manifest(&out, &manifest(&[], &abs, &[]));
    refused_and_untouched(&out, &victim, "is an absolute path");
}

#[test]
fn an_empty_folder_outside_listed_as_the_runs_is_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    write_manifest(
        &out,
        &manifest(&[], "frames", &["../victim/some_empty_dir"]),
    );
    refused_and_untouched(&out, &victim, "`../victim/some_empty_dir`");
    assert!(victim.join("some_empty_dir").is_dir());
}

#[test]
fn a_frames_folder_linked_to_a_users_folder_is_refused_even_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    earlier_walk(&out);
    fs::remove_dir_all(out.join("frames")).unwrap();
    plant(&victim, "frame_000000.png", "my frame");
    plant(&victim, "frame_000777.png", "a number no run wrote");
    symlink(&victim, out.join("frames")).unwrap();
    refused_and_untouched(&out, &victim, "frames is a symbolic link");
}

#[test]
fn a_plots_folder_linked_to_a_users_folder_is_refused_even_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    earlier_walk(&out);
    fs::remove_dir_all(out.join("plots")).unwrap();
    plant(&victim, "landing.png", "my figure");
    symlink(&victim, out.join("plots")).unwrap();
    refused_and_untouched(&out, &victim, "plots is a symbolic link");
}

#[test]
fn a_report_that_is_a_link_to_a_users_file_is_refused_even_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    earlier_walk(&out);
    fs::remove_file(out.join("report.json")).unwrap();
    symlink(victim.join("victim.txt"), out.join("report.json")).unwrap();
    refused_and_untouched(&out, &victim, "report.json is a symbolic link");
}

#[test]
fn a_bookkeeping_folder_linked_elsewhere_gets_no_lock_or_manifest_written_there() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    fs::create_dir_all(&out).unwrap();
    symlink(&victim, out.join(".stationarm")).unwrap();
    refused_and_untouched(&out, &victim, ".stationarm is a symbolic link");
    assert!(!victim.join("lock").exists() && !victim.join("manifest.json").exists());
}

#[test]
fn a_manifest_or_lock_that_is_a_link_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, victim) = beside(tmp.path());
    earlier_walk(&out);
    let text = fs::read_to_string(out.join(".stationarm/manifest.json")).unwrap();
    plant(&victim, "manifest.json", &text);
    fs::remove_file(out.join(".stationarm/manifest.json")).unwrap();
    symlink(
        victim.join("manifest.json"),
        out.join(".stationarm/manifest.json"),
    )
    .unwrap();
    refused_and_untouched(&out, &victim, "is a symbolic link");
    fs::remove_file(out.join(".stationarm/manifest.json")).unwrap();
    fs::write(out.join(".stationarm/manifest.json"), text).unwrap();
    symlink(victim.join("victim.txt"), out.join(".stationarm/lock")).unwrap();
    refused_and_untouched(&out, &victim, "lock is a symbolic link");
}

#[test]
fn an_output_folder_that_is_itself_a_users_link_is_written_through() {
    let tmp = tempfile::tempdir().unwrap();
    let real = tmp.path().join("real");
    fs::create_dir_all(&real).unwrap();
    let link = tmp.path().join("results");
    symlink(&real, &link).unwrap();
    walk()
        .args(["--no-render", "--no-plots", "--no-page", "-o"])
        .arg(&link)
        .assert()
        .success();
    assert!(real.join("report.json").is_file());
    assert!(real.join(".stationarm/manifest.json").is_file());
}
