//! A Monte Carlo sweep of 100 walks with socket errors up to 3 mm / 2 deg: at least 99 % land
//! every step within 0.5 mm and 0.2 deg; shards merge into the unsharded sweep.

mod common;

use stationarm::sim::Perturbation;
use stationarm::sweep::{merge, run_sweep, summarize, write_outputs, Shard, SweepConfig};
use stationarm::walk::WalkConfig;

fn config(runs: usize, shard: Shard) -> SweepConfig {
    SweepConfig {
        walk: WalkConfig::new(common::model_path()),
        runs,
        seed: 2026,
        limits: Perturbation {
            seed: 0,
            socket_position: 0.003,
            socket_angle: 2f64.to_radians(),
            joint_offset: 0.0,
            gain_error: 0.0,
        },
        shard,
        threads: 2,
        tolerance_mm: 0.5,
        tolerance_deg: 0.2,
    }
}

#[test]
fn hundred_perturbed_walks_land_within_tolerance() {
    let records = run_sweep(&config(100, Shard::ALL));
    let summary = summarize(&records, 0.5, 0.2);
    eprintln!("{}", serde_json::to_string_pretty(&summary).unwrap());
    assert_eq!(summary.runs, 100);
    assert!(
        summary.success_rate >= 0.99,
        "success rate {}",
        summary.success_rate
    );
    let dir = tempfile::tempdir().unwrap();
    write_outputs(dir.path(), &records, &summary).unwrap();
    let lines = std::fs::read_to_string(dir.path().join("runs.jsonl"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(lines, 100);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    for key in [
        "runs",
        "success_rate",
        "landing_position_mm",
        "latch_force_n",
    ] {
        assert!(!json[key].is_null(), "summary.json lacks {key}");
    }
}

#[test]
fn shards_merge_into_the_whole_sweep() {
    let whole = run_sweep(&config(6, Shard::ALL));
    let dir = tempfile::tempdir().unwrap();
    let mut dirs = Vec::new();
    for i in 0..3 {
        let part = run_sweep(&config(6, Shard { index: i, count: 3 }));
        assert_eq!(part.len(), 2);
        let d = dir.path().join(format!("shard{i}"));
        write_outputs(&d, &part, &summarize(&part, 0.5, 0.2)).unwrap();
        dirs.push(d);
    }
    let merged = merge(&dirs).unwrap();
    let key = |r: &stationarm::sweep::RunRecord| {
        (
            r.run,
            r.seed,
            r.completed,
            r.max_landing_position_mm.map(|v| (v * 1e9).round()),
        )
    };
    assert_eq!(
        merged.iter().map(key).collect::<Vec<_>>(),
        whole.iter().map(key).collect::<Vec<_>>()
    );
}
