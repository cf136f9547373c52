//! No data loss: a run never deletes or overwrites a path it did not write. Each test is one
//! case of a user's files beside or under the output folder, named after its symptom.

use std::fs;
use std::path::Path;

use crate::support::{self, fails, fails_in, walk};

/// Writes `files` (relative path, content) under `root`.
fn plant(root: &Path, files: &[(&str, &str)]) {
    for (rel, text) in files {
        let p = root.join(rel);
        fs::create_dir_all(p.parent().unwrap()).unwrap();
        fs::write(p, text).unwrap();
    }
}

/// Every planted file is still there with its content.
fn intact(root: &Path, files: &[(&str, &str)]) {
    for (rel, text) in files {
        assert_eq!(
            fs::read_to_string(root.join(rel)).unwrap_or_default(),
            *text,
            "{rel} was touched"
        );
    }
}

const CLONE: &[(&str, &str)] = &[
    (".git/config", "[core]\n"),
    (".git/HEAD", "ref: refs/heads/main\n"),
    ("src/main.rs", "fn main() {}\n"),
    ("README.md", "# mine\n"),
];

#[test]
fn force_into_the_current_git_clone_deletes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    plant(dir.path(), CLONE);
    let err = fails_in(Some(dir.path()), &["--no-render", "-o", "."]);
    assert!(
        err.contains("holds `.git/`") && err.contains("--force"),
        "{err}"
    );
    intact(dir.path(), CLONE);
    walk()
        .current_dir(dir.path())
        .args(["--no-render", "-o", ".", "--force"])
        .assert()
        .success();
    intact(dir.path(), CLONE);
    assert!(dir.path().join("report.json").is_file() && dir.path().join(".git/config").is_file());
    // And the next forced run replaces its own outputs only.
    walk()
        .current_dir(dir.path())
        .args(["--no-render", "-o", ".", "--force"])
        .assert()
        .success();
    intact(dir.path(), CLONE);
}

#[test]
fn force_into_the_home_folder_keeps_ssh_and_documents() {
    let home = tempfile::tempdir().unwrap();
    let files = [
        (".ssh/id_ed25519", "secret"),
        ("Documents/thesis.tex", "chapter 1"),
    ];
    plant(home.path(), &files);
    let h = home.path().to_str().unwrap();
    let err = fails(&["--no-render", "-o", h]);
    assert!(err.contains("holds `.ssh/`"), "{err}");
    walk()
        .env("HOME", h)
        .args(["--no-render", "-o", h, "--force"])
        .assert()
        .success();
    intact(home.path(), &files);
}

#[test]
fn force_into_a_folder_with_a_thesis_keeps_it_and_its_subfolder() {
    let dir = tempfile::tempdir().unwrap();
    let files = [("thesis.txt", "years of work"), ("sub/data.csv", "1,2,3\n")];
    plant(dir.path(), &files);
    walk()
        .args(["--no-render", "-o", dir.path().to_str().unwrap(), "--force"])
        .assert()
        .success();
    intact(dir.path(), &files);
}

#[test]
fn a_users_own_report_telemetry_summary_and_figure_are_not_taken_for_an_earlier_run() {
    let dir = tempfile::tempdir().unwrap();
    let files = [
        ("report.json", "{\"mine\": true}"),
        ("telemetry.csv", "my,data\n"),
        ("summary.json", "{}"),
        ("report.html", "<p>my page</p>"),
        ("plots/my_figure.png", "not a png"),
    ];
    plant(dir.path(), &files);
    let d = dir.path().to_str().unwrap();
    let err = fails(&["--no-render", "-o", d]);
    assert!(err.contains("which no earlier run wrote"), "{err}");
    intact(dir.path(), &files);
    // With --force the names clash: still refused, still untouched.
    let err = fails(&["--no-render", "-o", d, "--force"]);
    assert!(
        err.contains("holds `report.json`, which this run would overwrite"),
        "{err}"
    );
    intact(dir.path(), &files);
}

#[test]
fn a_walk_into_a_sweeps_folder_keeps_the_sweeps_results() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("sweep");
    walk()
        .args([
            "sweep",
            "--runs",
            "2",
            "--threads",
            "1",
            "-o",
            sweep.to_str().unwrap(),
        ])
        .assert()
        .success();
    let before = fs::read(sweep.join("runs.jsonl")).unwrap();
    let err = fails(&["--no-render", "-o", sweep.to_str().unwrap()]);
    assert!(err.contains("holds the outputs of `walk sweep`"), "{err}");
    assert_eq!(fs::read(sweep.join("runs.jsonl")).unwrap(), before);
    assert!(sweep.join("summary.json").is_file());
}

#[test]
fn an_empty_output_folder_in_a_scenario_is_refused_not_the_current_folder() {
    let dir = tempfile::tempdir().unwrap();
    plant(dir.path(), &[("report.json", "{\"mine\": true}")]);
    let scenario = dir.path().join("s.toml");
    fs::write(
        &scenario,
        format!(
            "model = {:?}\n[output]\ndir = \"\"\n",
            support::model_path().display().to_string()
        ),
    )
    .unwrap();
    let err = fails_in(
        Some(dir.path()),
        &["--scenario", scenario.to_str().unwrap(), "--no-render"],
    );
    assert!(
        err.contains("key `output.dir`") && err.contains("is empty"),
        "{err}"
    );
    intact(dir.path(), &[("report.json", "{\"mine\": true}")]);
    let err = fails(&["--no-render", "-o", ""]);
    assert!(err.contains("--out"), "{err}");
}

#[test]
fn the_file_system_root_is_refused_as_an_output_folder() {
    let err = fails(&["--no-render", "-o", "/", "--force"]);
    assert!(err.contains("root of the file system"), "{err}");
    let err = fails(&["--no-render", "-o", "/tmp/..", "--force"]);
    assert!(err.contains("root of the file system"), "{err}");
}

#[test]
fn an_earlier_runs_outputs_are_replaced_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let small = [
        "--route",
        "s0,s1",
        "--fps",
        "1",
        "--width",
        "64",
        "--height",
        "48",
        "--quality",
        "draft",
    ];
    walk().args(small).args(["-o", o]).assert().success();
    let first = fs::read_dir(out.join("frames")).unwrap().count();
    // A shorter run (fewer frames): no stale frame of the longer one is left.
    walk()
        .args([
            "--route",
            "s0,s1",
            "--fps",
            "0.5",
            "--width",
            "64",
            "--height",
            "48",
            "--quality",
            "draft",
            "-o",
            o,
        ])
        .assert()
        .success();
    let second = fs::read_dir(out.join("frames")).unwrap().count();
    assert!(second < first, "{second} frames after {first}");
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join(".stationarm/manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["state"], "complete");
    assert!(manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "report.json"));
}
