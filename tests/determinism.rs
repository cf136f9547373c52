//! The same scenario and seed give bit-identical telemetry.
//!
//! The golden hash below is the SHA-256 of `telemetry.csv` of the default walk on a station
//! perturbed with seed 7 (sockets up to 3 mm / 2 deg, encoder bias up to 0.2 deg, gains ±10 %).
//! A deliberate change of the physics, the planner or the telemetry format changes it: run
//! `cargo test --test determinism -- --nocapture`, check the walk still lands (the other tests),
//! and paste the printed hash here.

mod common;

use sha2::{Digest, Sha256};
use stationarm::sim::Perturbation;
use stationarm::walk::{run_walk, WalkConfig};

const GOLDEN: &str = "c51c7ec276edbe3babe5341c5c43775c16aabd1af581bfc76fe93e34a3045d19";

fn telemetry_hash() -> String {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.perturb = Some(Perturbation {
        seed: 7,
        socket_position: 0.003,
        socket_angle: 2f64.to_radians(),
        joint_offset: 0.2f64.to_radians(),
        gain_error: 0.1,
    });
    cfg.out_dir = Some(dir.path().to_path_buf());
    cfg.plots = false;
    run_walk(&cfg).unwrap();
    let bytes = std::fs::read(dir.path().join("telemetry.csv")).unwrap();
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

#[test]
fn report_is_written_whole() {
    // Written through report.json.tmp and a rename: no temporary file is left behind.
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.out_dir = Some(dir.path().to_path_buf());
    cfg.plots = false;
    run_walk(&cfg).unwrap();
    assert!(!dir.path().join("report.json.tmp").exists());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap())
            .unwrap();
    assert_eq!(json["steps"].as_array().unwrap().len(), 2);
}
