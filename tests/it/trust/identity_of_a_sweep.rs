//! A sweep is its content: the scenario, the model and the files the model includes are hashed
//! into its provenance, and `--resume`, `merge` and `--replay` refuse any of them changed,
//! naming the file; every record is checked against the sweep (index, shard, once, derived
//! seed, success as judged) and `merge --verify` replays records; shard settings are all or
//! nothing.

use std::fs;
use std::path::{Path, PathBuf};

use crate::support::folders::{copy_dir, snapshot};
use crate::support::{self, fails, walk};

/// A scenario of its own on a copy of the shipped model whose `<visual>` section is an
/// included file (`parts/visual.xml`), so a test can edit the model and what it includes.
fn own_model(dir: &Path) -> PathBuf {
    let text = support::shipped_xml();
    let (start, end) = (
        text.find("  <visual>").unwrap(),
        text.find("</visual>").unwrap() + "</visual>".len(),
    );
    fs::create_dir_all(dir.join("parts")).unwrap();
    fs::write(
        dir.join("parts/visual.xml"),
        format!("<mujoco>\n{}\n</mujoco>\n", &text[start..end]),
    )
    .unwrap();
    let model = format!(
        "{}  <include file=\"parts/visual.xml\"/>{}",
        &text[..start],
        &text[end..]
    );
    fs::write(dir.join("m.xml"), model).unwrap();
    let scenario = dir.join("s.toml");
    fs::write(&scenario, "model = \"m.xml\"\n").unwrap();
    scenario
}

/// Runs `walk sweep` of `runs` runs of `scenario` into `out` with `extra` flags.
fn sweep(scenario: &Path, out: &Path, runs: u32, extra: &[&str]) {
    walk()
        .args(["sweep", "--scenario", scenario.to_str().unwrap()])
        .args(["--runs", &runs.to_string(), "--seed", "5", "--threads", "2"])
        .args(["-o", out.to_str().unwrap()])
        .args(extra)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("JOB_COMPLETION_INDEX")
        .assert()
        .success();
}

/// A finished 3-run sweep of the shipped scenario (seed 5) in `dir/base`, for a test to copy
/// and edit.
fn finished_sweep(dir: &Path) -> PathBuf {
    let out = dir.join("base");
    sweep(
        &support::root().join("scenarios/default.toml"),
        &out,
        3,
        &[],
    );
    out
}

/// A copy of the folder `sweep` in `dir/name`.
fn copy_of(sweep: &Path, dir: &Path, name: &str) -> PathBuf {
    let to = dir.join(name);
    copy_dir(sweep, &to);
    to
}

/// Edits line `n` (from 0) of `dir/runs.jsonl` as JSON.
fn edit_record(dir: &Path, n: usize, edit: impl FnOnce(&mut serde_json::Value)) {
    let path = dir.join("runs.jsonl");
    let text = fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut rec: serde_json::Value = serde_json::from_str(&lines[n]).unwrap();
    edit(&mut rec);
    lines[n] = serde_json::to_string(&rec).unwrap();
    fs::write(&path, lines.join("\n") + "\n").unwrap();
}

fn merge_of(shard: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "merge",
        shard.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    fails(&args)
}

#[test]
fn a_model_or_an_included_file_edited_between_a_kill_and_resume_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = own_model(dir.path());
    let out = dir.path().join("o");
    sweep(&scenario, &out, 1, &[]);
    let p: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let files: Vec<&str> = p["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["path"].as_str().unwrap())
        .collect();
    assert!(
        files.iter().any(|f| f.ends_with("m.xml")) && files.contains(&"parts/visual.xml"),
        "{files:?}"
    );
    let resume = |out: &Path| {
        fails(&[
            "sweep",
            "--scenario",
            scenario.to_str().unwrap(),
            "--runs",
            "1",
            "--seed",
            "5",
            "--resume",
            "-o",
            out.to_str().unwrap(),
        ])
    };
    // As a kill leaves it: a line cut short, which a refused resume must keep.
    fs::OpenOptions::new()
        .append(true)
        .open(out.join("runs.jsonl"))
        .and_then(|mut f| std::io::Write::write_all(&mut f, b"{\"run\":"))
        .unwrap();
    let folder = snapshot(&out);
    let included = dir.path().join("parts/visual.xml");
    let before = fs::read_to_string(&included).unwrap();
    fs::write(
        &included,
        before.replace("azimuth=\"120\"", "azimuth=\"121\""),
    )
    .unwrap();
    let err = resume(&out);
    assert!(
        err.contains("parts/visual.xml") && err.contains("changed"),
        "{err}"
    );
    assert_eq!(
        snapshot(&out),
        folder,
        "the refused resume changed its folder"
    );
    fs::write(&included, &before).unwrap();
    let model = dir.path().join("m.xml");
    let text = fs::read_to_string(&model).unwrap();
    fs::write(
        &model,
        text.replace("</mujoco>", "<!-- edited -->\n</mujoco>"),
    )
    .unwrap();
    let err = resume(&out);
    assert!(err.contains("m.xml") && err.contains("changed"), "{err}");
    assert_eq!(
        snapshot(&out),
        folder,
        "the refused resume changed its folder"
    );
}

#[test]
fn merge_and_replay_refuse_a_sweep_whose_model_changed_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = own_model(dir.path());
    let a = dir.path().join("a");
    sweep(&scenario, &a, 2, &["--shard", "0/2"]);
    let model = dir.path().join("m.xml");
    let text = fs::read_to_string(&model).unwrap();
    fs::write(
        &model,
        text.replace("</mujoco>", "<!-- edited -->\n</mujoco>"),
    )
    .unwrap();
    let b = dir.path().join("b");
    sweep(&scenario, &b, 2, &["--shard", "1/2"]);
    let err = fails(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        dir.path().join("m").to_str().unwrap(),
    ]);
    assert!(
        err.contains("shard of another sweep") && err.contains("m.xml"),
        "{err}"
    );
    let err = fails(&["--replay", &format!("{}/runs.jsonl:0", a.display())]);
    assert!(err.contains("m.xml") && err.contains("changed"), "{err}");
}

#[test]
fn merge_refuses_an_edited_seed_and_a_success_turned_into_a_failure_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let base = finished_sweep(dir.path());
    let seed = copy_of(&base, dir.path(), "seed");
    edit_record(&seed, 1, |r| r["seed"] = serde_json::json!(12345));
    let err = merge_of(&seed, &dir.path().join("m1"), &[]);
    assert!(
        err.contains("runs.jsonl, line 2") && err.contains("seed 12345"),
        "{err}"
    );
    let err = fails(&["--replay", &format!("{}/runs.jsonl:0", seed.display())]);
    assert!(err.contains("line 2") && err.contains("seed"), "{err}");
    let judged = copy_of(&base, dir.path(), "judged");
    let text = fs::read_to_string(judged.join("runs.jsonl")).unwrap();
    let n = text
        .lines()
        .position(|l| l.contains("\"success\":true"))
        .expect("a successful run");
    edit_record(&judged, n, |r| r["success"] = serde_json::json!(false));
    let err = merge_of(&judged, &dir.path().join("m2"), &[]);
    assert!(
        err.contains(&format!("line {}", n + 1)) && err.contains("success false"),
        "{err}"
    );
}

#[test]
fn merge_verify_catches_an_edited_number_that_the_record_checks_cannot() {
    let dir = tempfile::tempdir().unwrap();
    let base = finished_sweep(dir.path());
    let edited = copy_of(&base, dir.path(), "edited");
    edit_record(&edited, 2, |r| {
        let v = r["peak_latch_force_n"].as_f64().unwrap();
        r["peak_latch_force_n"] = serde_json::json!(v * (1.0 + 1e-12));
    });
    walk()
        .args(["merge", edited.to_str().unwrap(), "-o"])
        .arg(dir.path().join("plain"))
        .assert()
        .success();
    let err = merge_of(&edited, &dir.path().join("m"), &["--verify", "3"]);
    assert!(
        err.contains("line 3")
            && err.contains("does not replay")
            && err.contains("peak_latch_force_n"),
        "{err}"
    );
    assert!(!dir.path().join("m").exists(), "a refused merge wrote");
    walk()
        .args(["merge", base.to_str().unwrap(), "--verify", "3", "-o"])
        .arg(dir.path().join("ok"))
        .assert()
        .success()
        .stdout(predicates::str::contains("verified: 3 records"));
}

#[test]
fn resume_and_merge_refuse_a_duplicated_record_and_a_run_beyond_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let base = finished_sweep(dir.path());
    let dup = copy_of(&base, dir.path(), "dup");
    let runs = dup.join("runs.jsonl");
    let text = fs::read_to_string(&runs).unwrap();
    let first = text.lines().next().unwrap().to_string();
    fs::write(&runs, format!("{text}{first}\n")).unwrap();
    let err = merge_of(&dup, &dir.path().join("m"), &[]);
    assert!(
        err.contains("line 4") && err.contains("recorded a second time in this file"),
        "{err}"
    );
    assert!(!err.contains("another shard"), "{err}");
    let scenario = support::root().join("scenarios/default.toml");
    let resume = |out: &Path| {
        fails(&[
            "sweep",
            "--scenario",
            scenario.to_str().unwrap(),
            "--runs",
            "3",
            "--seed",
            "5",
            "--resume",
            "-o",
            out.to_str().unwrap(),
        ])
    };
    // A resume of `out` is refused saying each of `needles`, and its folder is as it was.
    let refused_unchanged = |out: &Path, needles: &[&str]| {
        let folder = snapshot(out);
        let err = resume(out);
        assert!(needles.iter().all(|n| err.contains(n)), "{err}");
        assert_eq!(
            snapshot(out),
            folder,
            "the refused resume changed its folder"
        );
    };
    refused_unchanged(&dup, &["line 4", "second time"]);
    let beyond = copy_of(&base, dir.path(), "beyond");
    edit_record(&beyond, 0, |r| r["run"] = serde_json::json!(99));
    // A line cut short by a kill: a resume refused for an earlier line must not drop it.
    let runs = beyond.join("runs.jsonl");
    let text = fs::read_to_string(&runs).unwrap();
    fs::write(&runs, text + "{\"run\":2,\"se").unwrap();
    refused_unchanged(&beyond, &["line 1", "run 99 is beyond the sweep's 3 runs"]);
}

#[test]
fn replay_with_options_that_change_the_run_is_refused_not_replayed_on_them() {
    let dir = tempfile::tempdir().unwrap();
    let base = finished_sweep(dir.path());
    let other = dir.path().join("other.xml");
    fs::copy(support::model_path(), &other).unwrap();
    let run = format!("{}/runs.jsonl:0", base.display());
    for (flag, value) in [
        ("--model", other.to_str().unwrap()),
        ("--route", "s0,s1"),
        ("--start", "s1"),
        ("--goal", "s2"),
        ("--start-foot", "b"),
        ("--profile", "quintic"),
        ("--transfer", "blend"),
        ("--sensing", "camera"),
        ("--planning-budget", "5"),
    ] {
        let err = fails(&["--replay", &run, flag, value, "--no-render"]);
        assert!(
            err.contains("--replay") && err.contains(flag) && err.contains("cannot be used"),
            "{flag}: {err}"
        );
    }
}

#[test]
fn shard_settings_that_are_not_all_there_are_refused_before_the_folder_is_made() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let run = |env: &[(&str, &str)], args: &[&str]| {
        let mut cmd = walk();
        cmd.args(["sweep", "--runs", "2", "-o", out.to_str().unwrap()])
            .args(args)
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env_remove("SLURM_ARRAY_TASK_MIN")
            .env_remove("JOB_COMPLETION_INDEX");
        for (k, v) in env {
            cmd.env(k, v);
        }
        let o = cmd.output().unwrap();
        assert_eq!(o.status.code(), Some(1));
        String::from_utf8(o.stderr).unwrap()
    };
    let err = run(&[], &["--shards", "4"]);
    assert!(
        err.contains("--shards 4") && err.contains("JOB_COMPLETION_INDEX"),
        "{err}"
    );
    let err = run(&[("SLURM_ARRAY_TASK_ID", "1")], &[]);
    assert!(err.contains("SLURM_ARRAY_TASK_COUNT"), "{err}");
    let err = run(&[("JOB_COMPLETION_INDEX", "1")], &["--shard", "0/2"]);
    assert!(err.contains("JOB_COMPLETION_INDEX 1"), "{err}");
    assert!(!out.exists(), "a refused sweep made its folder");
}
