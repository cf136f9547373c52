//! Sweeps you can trust and resume: each run is on disk as soon as it finishes; a
//! killed sweep resumes to the summary of an uninterrupted one; the provenance is recorded and
//! merges of different sweeps are refused; missing runs are reported; tolerances are checked
//! and a different one is said; the scenario's `[perturb]` is used; every run can be replayed;
//! a failed run keeps what it did; clearance and contacts count.

use std::fs;
use std::path::{Path, PathBuf};

use crate::support::{self, fails, walk};
use predicates::prelude::*;
use stationarm::config::Scenario;
use stationarm::sweep::{run_sweep, Judgement, RunRecord, SweepConfig};

/// The tests' sweep of `runs` runs into `out`: seed 77, one thread.
fn config(runs: u64, out: &Path) -> SweepConfig {
    SweepConfig {
        seed: 77,
        threads: 1,
        ..support::sweep_config(runs, out)
    }
}

fn lines(path: &Path) -> usize {
    fs::read_to_string(path)
        .map(|t| t.lines().count())
        .unwrap_or(0)
}

#[test]
fn each_finished_run_is_on_disk_before_the_next_one_starts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let runs = out.join("runs.jsonl");
    let seen = std::sync::Mutex::new(Vec::new());
    run_sweep(&config(3, &out), &|done, _, _| {
        seen.lock().unwrap().push((done, lines(&runs)))
    })
    .unwrap();
    assert_eq!(*seen.lock().unwrap(), vec![(1, 1), (2, 2), (3, 3)]);
}

#[test]
fn a_killed_sweep_resumes_to_the_summary_of_an_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    run_sweep(&config(5, &whole), &|_, _, _| {}).unwrap();
    // The same sweep, "killed" after two runs and in the middle of writing the third line.
    let cut = dir.path().join("cut");
    run_sweep(&config(5, &cut), &|_, _, _| {}).unwrap();
    let text = fs::read_to_string(cut.join("runs.jsonl")).unwrap();
    let kept: Vec<&str> = text.lines().take(2).collect();
    fs::write(
        cut.join("runs.jsonl"),
        format!(
            "{}\n{}",
            kept.join("\n"),
            &text.lines().nth(2).unwrap()[..20]
        ),
    )
    .unwrap();
    fs::remove_file(cut.join("summary.json")).unwrap();
    let mut cfg = config(5, &cut);
    cfg.resume = true;
    let outcome = run_sweep(&cfg, &|_, _, _| {}).unwrap();
    assert_eq!((outcome.skipped, outcome.ran), (2, 3));
    assert_eq!(lines(&cut.join("runs.jsonl")), 5);
    assert_eq!(
        fs::read(cut.join("summary.json")).unwrap(),
        fs::read(whole.join("summary.json")).unwrap()
    );
    // A resume with other settings is refused.
    let mut other = config(5, &cut);
    other.resume = true;
    other.seed = 78;
    let err = run_sweep(&other, &|_, _, _| {}).unwrap_err().to_string();
    assert!(
        err.contains("other settings") && err.contains("seed"),
        "{err}"
    );
}

fn shard(dir: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    walk()
        .args([
            "sweep",
            "--runs",
            "4",
            "--threads",
            "1",
            "-o",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .assert()
        .success();
    out
}

#[test]
fn merge_refuses_shards_of_different_sweeps_and_reports_missing_runs() {
    let dir = tempfile::tempdir().unwrap();
    let a = shard(dir.path(), "a", &["--shard", "0/2", "--seed", "1"]);
    let b = shard(dir.path(), "b", &["--shard", "1/2", "--seed", "2"]);
    let merged = dir.path().join("m");
    let err = fails(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        merged.to_str().unwrap(),
    ]);
    assert!(
        err.contains("shard of another sweep") && err.contains("seed"),
        "{err}"
    );
    let err = fails(&["merge", a.to_str().unwrap(), "-o", merged.to_str().unwrap()]);
    assert!(
        err.contains("2 of the sweep's 4 runs are in none of the shards"),
        "{err}"
    );
    walk()
        .args([
            "merge",
            a.to_str().unwrap(),
            "--allow-partial",
            "-o",
            merged.to_str().unwrap(),
        ])
        .assert()
        .success()
        .stdout(predicates::str::contains(
            "partial merge: 2 of 4 runs are missing",
        ));
    let c = shard(
        dir.path(),
        "c",
        &["--shard", "1/2", "--seed", "1", "--socket-mm", "1"],
    );
    let err = fails(&[
        "merge",
        a.to_str().unwrap(),
        c.to_str().unwrap(),
        "-o",
        dir.path().join("m2").to_str().unwrap(),
    ]);
    assert!(err.contains("bounds"), "{err}");
}

#[test]
fn merge_never_judges_at_another_tolerance_without_saying_so_and_checks_it() {
    let dir = tempfile::tempdir().unwrap();
    let a = shard(dir.path(), "a", &[]);
    let m = dir.path().join("m");
    walk()
        .args([
            "merge",
            a.to_str().unwrap(),
            "--tolerance-mm",
            "0.00001",
            "-o",
            m.to_str().unwrap(),
        ])
        .assert()
        .success()
        .stdout(
            predicates::str::contains("success judged at 0.00001 mm")
                .and(predicates::str::contains("success rate 0.000")),
        );
    for bad in ["nan", "-1", "0"] {
        let err = fails(&[
            "merge",
            a.to_str().unwrap(),
            "--tolerance-mm",
            bad,
            "-o",
            dir.path().join("m3").to_str().unwrap(),
        ]);
        assert!(err.contains("--tolerance-mm must be in (0, 1000]"), "{err}");
    }
}

#[test]
fn a_sweep_uses_its_scenarios_perturbation_bounds_unless_told_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("s.toml");
    fs::write(
        &s,
        format!(
            "model = {:?}\n[perturb]\nsocket_position_mm = 0.5\nsocket_angle_deg = 0.25\n",
            support::model_path().display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("o");
    walk()
        .args([
            "sweep",
            "--scenario",
            s.to_str().unwrap(),
            "--runs",
            "1",
            "-o",
            out.to_str().unwrap(),
        ])
        .assert()
        .success();
    let p: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(p["bounds"]["socket_mm"].as_f64(), Some(0.5));
    assert!((p["bounds"]["socket_deg"].as_f64().unwrap() - 0.25).abs() < 1e-12);
    let out2 = dir.path().join("o2");
    walk()
        .args([
            "sweep",
            "--scenario",
            s.to_str().unwrap(),
            "--runs",
            "1",
            "--socket-mm",
            "2",
            "-o",
            out2.to_str().unwrap(),
        ])
        .assert()
        .success();
    let p: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out2.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(p["bounds"]["socket_mm"].as_f64(), Some(2.0));
}

#[test]
fn every_run_of_a_sweep_replays_as_one_walk_with_its_seed() {
    let dir = tempfile::tempdir().unwrap();
    let out = shard(dir.path(), "a", &["--seed", "123456789"]);
    let text = fs::read_to_string(out.join("runs.jsonl")).unwrap();
    let rec: RunRecord = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    assert!(
        rec.seed < 1 << 53,
        "the seed fits a TOML integer and a JSON number"
    );
    let replay = dir.path().join("replay");
    walk()
        .args([
            "--replay",
            &format!("{}:{}", out.join("runs.jsonl").display(), rec.run),
            "--no-render",
            "-o",
            replay.to_str().unwrap(),
        ])
        .assert()
        .success();
    let report: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(replay.join("report.json")).unwrap()).unwrap();
    let worst = report["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["landing_position_error_mm"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(
        Some(worst),
        rec.max_landing_position_mm,
        "the replay lands as the run did"
    );
    // Without `-o`, into `out/replay_INDEX`.
    walk()
        .current_dir(dir.path())
        .args([
            "--replay",
            &format!("{}:{}", out.join("runs.jsonl").display(), rec.run),
            "--no-render",
        ])
        .assert()
        .success();
    let default = dir.path().join(format!("out/replay_{}", rec.run));
    assert!(
        default.join("report.json").is_file(),
        "{}",
        default.display()
    );
    // And as a scenario, written out by hand.
    let s = dir.path().join("replay.toml");
    fs::write(&s, format!("model = {:?}\n[perturb]\nseed = {}\nsocket_position_mm = 3.0\nsocket_angle_deg = 2.0\n", support::model_path().display().to_string(), rec.seed)).unwrap();
    Scenario::load(&s).unwrap();
}

#[test]
fn a_replay_into_the_sweep_s_folder_as_its_page_says_is_kept_by_a_resume_and_a_rerun() {
    let dir = tempfile::tempdir().unwrap();
    let out = shard(dir.path(), "a", &[]);
    // The replay command the page and the summary give: into `replay_<run>` inside the sweep.
    let replay = out.join("replay_2");
    walk()
        .args([
            "--replay",
            &format!("{}:2", out.join("runs.jsonl").display()),
            "--no-render",
            "-o",
            replay.to_str().unwrap(),
        ])
        .assert()
        .success();
    let report = fs::read(replay.join("report.json")).unwrap();
    let sweep = |extra: &[&str]| {
        walk()
            .args(["sweep", "--runs", "4", "--threads", "1", "-o"])
            .arg(&out)
            .args(extra)
            .assert()
            .success();
    };
    sweep(&["--resume"]);
    sweep(&[]);
    assert_eq!(fs::read(replay.join("report.json")).unwrap(), report);
    // A folder of the user's by that name is still theirs: the sweep refuses it.
    let mine = out.join("replay_3");
    fs::create_dir_all(&mine).unwrap();
    walk()
        .args(["sweep", "--runs", "4", "--threads", "1", "--resume", "-o"])
        .arg(&out)
        .assert()
        .failure()
        .stderr(predicate::str::contains("replay_3/"));
    assert!(mine.is_dir());
}

#[test]
fn a_run_under_the_clearance_margin_or_with_a_contact_is_not_a_success() {
    let judge = Judgement {
        tolerance_mm: 0.5,
        tolerance_deg: 0.2,
        clearance_mm: 5.0,
    };
    let good = RunRecord {
        run: 0,
        seed: 1,
        completed: true,
        success: true,
        steps: 2,
        failed_step: None,
        failure: None,
        error: None,
        max_landing_position_mm: Some(0.0003),
        max_landing_orientation_deg: Some(0.0002),
        peak_latch_force_n: Some(0.1),
        peak_latch_torque_nm: Some(0.06),
        min_clearance_mm: Some(10.0),
        min_self_clearance_mm: Some(12.0),
        unexpected_contacts: 0,
        max_last_look_error_mm: None,
        max_last_look_error_deg: None,
    };
    assert!(good.judge(&judge));
    assert!(!RunRecord {
        min_clearance_mm: Some(4.57),
        ..good.clone()
    }
    .judge(&judge));
    assert!(!RunRecord {
        unexpected_contacts: 1,
        ..good.clone()
    }
    .judge(&judge));
    assert!(!RunRecord {
        max_landing_position_mm: Some(0.6),
        ..good.clone()
    }
    .judge(&judge));
    assert!(!RunRecord {
        completed: false,
        ..good
    }
    .judge(&judge));
}

#[test]
fn a_failed_run_keeps_the_metrics_of_the_steps_that_finished_and_names_the_failing_step() {
    use stationarm::sim::Perturbation;
    // A draw where s1 is near its drawing and s2 far off it: step 1 lands, step 2 misses.
    let seed = (0..2000u64)
        .find(|&seed| {
            let d = Perturbation {
                seed,
                socket_position: 0.08,
                ..Perturbation::default()
            }
            .socket_offsets(7);
            (d[1] - d[0]).norm() < 0.008 && (d[2] - d[1]).norm() > 0.05
        })
        .expect("such a draw exists");
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = config(1, &dir.path().join("o"));
    cfg.bounds.socket_mm = 80.0;
    cfg.bounds.socket_deg = 0.0;
    let walk_cfg = {
        let mut w = cfg.walk.clone();
        w.output = stationarm::config::OutputSettings::default();
        w.perturb = Some(stationarm::sweep::perturbation(&cfg.bounds, seed));
        w
    };
    let result = stationarm::exec::run_walk_with(
        &walk_cfg,
        &stationarm::planner::SearchPlanner,
        &mut |_| {},
    );
    let rec = RunRecord::from_walk(0, seed, &result, &cfg.judgement());
    assert_eq!(rec.failed_step, Some(2), "{rec:?}");
    assert_eq!(rec.steps, 2);
    assert!(
        rec.max_landing_position_mm.is_some_and(|v| v < 0.5),
        "step 1's landing kept: {rec:?}"
    );
    assert_eq!(rec.failure.as_deref(), Some("not_captured"));
    assert!(!rec.success);
}

#[test]
fn unknown_sockets_in_the_socket_list_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("s.toml");
    fs::write(
        &s,
        format!(
            "model = {:?}\nsockets = [\"s0\", \"s1\", \"zz\"]\n",
            support::model_path().display().to_string()
        ),
    )
    .unwrap();
    let err = fails(&[
        "--scenario",
        s.to_str().unwrap(),
        "--no-render",
        "-o",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert!(err.contains("unknown socket `zz`"), "{err}");
}
