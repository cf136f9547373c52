//! The same scenario and seed give bit-identical telemetry, run after run and in any build;
//! each row names the step under way and its phase, and gives the joints' rates and torques.
//!
//! The golden hash below is the SHA-256 of `telemetry.csv` of the default walk on a station
//! perturbed with seed 7 (sockets up to 3 mm / 2 deg, encoder bias up to 0.2 deg, gains ±10 %).
//! A deliberate change of the physics, the planner or the telemetry format changes it: run
//! `cargo test --test it same_seed_same_telemetry -- --nocapture`, check the walk still lands
//! (the other tests), and paste the printed hash here, saying why in the commit.

use sha2::{Digest, Sha256};
use stationarm::config::WalkConfig;
use stationarm::exec::run_walk;

use crate::support;

const GOLDEN: &str = "f564db193d8f735e765578eaf7c223438762a7a2757ea987c406d960119d6c24";

fn telemetry_hash() -> String {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.perturb = Some(support::perturbed(7, [3.0, 2.0, 0.2, 0.1]));
    cfg.output.dir = Some(dir.path().join("run"));
    cfg.output.plots = false;
    cfg.output.page = false;
    run_walk(&cfg).unwrap();
    let bytes = std::fs::read(dir.path().join("run/telemetry.csv")).unwrap();
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn same_seed_same_telemetry() {
    let (a, b) = (telemetry_hash(), telemetry_hash());
    eprintln!("telemetry hash: {a}");
    assert_eq!(a, b, "two runs of the same scenario and seed differ");
    assert_eq!(
        a, GOLDEN,
        "telemetry changed; see this file's header to regenerate the golden hash"
    );
}

/// The default walk's report and its `telemetry.csv`.
fn default_walk_telemetry() -> (stationarm::output::WalkReport, String) {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.output.dir = Some(dir.path().join("run"));
    cfg.output.frames = None;
    cfg.output.plots = false;
    cfg.output.page = false;
    let report = run_walk(&cfg).unwrap();
    let text = std::fs::read_to_string(dir.path().join("run/telemetry.csv")).unwrap();
    (report, text)
}

#[test]
fn each_row_names_its_step_and_phase_and_gives_rates_and_torques() {
    let (report, text) = default_walk_telemetry();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (step, phase) = (col("step"), col("phase"));
    for j in &report.arm.joints {
        col(&format!("qd_{j}"));
        col(&format!("tau_{j}"));
    }
    // Each step's phases in the order they ran, repeats merged.
    let mut seen: Vec<(String, String)> = Vec::new();
    let mut moving = false;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let k = (f[step].to_string(), f[phase].to_string());
        if seen.last() != Some(&k) {
            seen.push(k);
        }
        let qd: f64 = f[col("qd_elbow_pitch")].parse().unwrap();
        let tau: f64 = f[col("tau_elbow_pitch")].parse().unwrap();
        moving |= qd.abs() > 0.05 && tau.abs() > 0.0;
    }
    assert!(moving, "the elbow never moved under a torque");
    let phases = |s: &str| -> Vec<&str> {
        seen.iter()
            .filter(|(k, _)| k == s)
            .map(|(_, p)| p.as_str())
            .collect()
    };
    let closing = [
        "look", "approach", "look", "approach", "look", "approach", "settle", "hold",
    ];
    assert_eq!(seen[0], ("0".to_string(), "rest".to_string()));
    assert_eq!(phases("1"), [&["transfer"][..], &closing[..]].concat());
    assert_eq!(
        phases("2"),
        [&["lift-off", "transfer"][..], &closing[..]].concat()
    );
}

#[test]
fn each_row_gives_the_latch_loads_the_contacts_and_the_clearance() {
    let (report, text) = default_walk_telemetry();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let number = |r: &[&str], c: &str| -> Option<f64> {
        let v = r[col(c)];
        (!v.is_empty()).then(|| v.parse().unwrap())
    };
    let mut clearance_min = f64::INFINITY;
    for r in &rows {
        // A load exactly while that foot's weld holds, and a load is a magnitude.
        for f in ["a", "b"] {
            let held = r[col("latched")].contains(f);
            let force = number(r, &format!("latch_{f}_force_n"));
            assert_eq!(force.is_some(), held, "foot {f} at {}", r[0]);
            assert!(force.unwrap_or(0.0) >= 0.0);
            assert_eq!(number(r, &format!("latch_{f}_torque_nm")).is_some(), held);
        }
        assert_eq!(
            number(r, "contacts"),
            Some(0.0),
            "the default walk touches nothing"
        );
        assert_eq!(number(r, "deepest_contact_mm"), Some(0.0));
        if let Some(c) = number(r, "clearance_mm") {
            clearance_min = clearance_min.min(c);
            assert!(number(r, "self_clearance_mm").unwrap() > 0.0);
        }
    }
    // The base foot holds the arm against the servos: some load is felt.
    let felt = rows
        .iter()
        .filter_map(|r| number(r, "latch_a_force_n"))
        .fold(0.0, f64::max);
    assert!(felt > 1e-3, "no latch load at all: {felt} N");
    // The per-sample clearance is the step's: its smallest sample is no lower than the step's
    // minimum (measured more often) and within a few mm of it.
    let step_min = report
        .steps
        .iter()
        .map(|s| s.min_clearance_mm)
        .fold(f64::INFINITY, f64::min);
    assert!(
        clearance_min >= step_min - 1e-3 && clearance_min < step_min + 3.0,
        "samples {clearance_min} mm, steps {step_min} mm"
    );
}
