//! A sweep's configuration as the tests start from it: the shipped default scenario, sockets
//! off by up to 3 mm / 2 deg, judged at 0.5 mm / 0.2 deg; a test changes the fields it is about.
//! And one run's perturbation within a sweep's bounds.

use std::path::Path;

use stationarm::config::Scenario;
use stationarm::sim::Perturbation;
use stationarm::sweep::{Bounds, Shard, SweepConfig};

use super::root;

/// A sweep of `runs` runs of `scenarios/default.toml` into `out`: seed 2026, the whole sweep
/// (one shard), two threads, neither forced nor resumed.
pub fn sweep_config(runs: u64, out: &Path) -> SweepConfig {
    let path = root().join("scenarios/default.toml");
    let scenario = Scenario::load(&path).unwrap();
    SweepConfig {
        walk: scenario.walk,
        scenario: path,
        scenario_sha256: scenario.sha256,
        runs,
        seed: 2026,
        bounds: Bounds {
            socket_mm: 3.0,
            socket_deg: 2.0,
            joint_deg: 0.0,
            gain: 0.0,
            ..Default::default()
        },
        shard: Shard::ALL,
        threads: 2,
        tolerance_mm: 0.5,
        tolerance_deg: 0.2,
        out: out.to_path_buf(),
        force: false,
        resume: false,
        command_line: vec![],
    }
}

/// The perturbation of seed `seed` within sockets off by up to `socket_mm` / `socket_deg`, an
/// encoder bias up to `joint_deg` and servo gains off by up to `gain` (a fraction); nothing
/// else perturbed.
pub fn perturbed(seed: u64, [socket_mm, socket_deg, joint_deg, gain]: [f64; 4]) -> Perturbation {
    Perturbation {
        seed,
        socket_position: socket_mm / 1000.0,
        socket_angle: socket_deg.to_radians(),
        joint_offset: joint_deg.to_radians(),
        gain_error: gain,
        ..Default::default()
    }
}
