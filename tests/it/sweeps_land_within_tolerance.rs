//! Monte Carlo sweeps: 100 walks with sockets off by up to 3 mm / 2 deg, at least 99 % land
//! every step within 0.5 mm and 0.2 deg with the clearance kept and no contact; shards merge
//! into the summary of the unsharded sweep, byte for byte.

use std::path::{Path, PathBuf};

use stationarm::sweep::{merge, run_sweep, MergeConfig, Shard, SweepConfig};

use crate::support;

/// The tests' sweep of `runs` runs, shard `shard` of it, into `out`.
fn config(runs: u64, shard: Shard, out: &Path) -> SweepConfig {
    SweepConfig {
        shard,
        ..support::sweep_config(runs, out)
    }
}

#[test]
fn hundred_perturbed_walks_land_within_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let outcome = run_sweep(&config(100, Shard::ALL, &out), &|_, _, _| {}).unwrap();
    let s = &outcome.summary;
    eprintln!("{}", serde_json::to_string_pretty(s).unwrap());
    assert_eq!(s.runs, 100);
    assert!(s.success_rate >= 0.99, "success rate {}", s.success_rate);
    assert_eq!(
        std::fs::read_to_string(out.join("runs.jsonl"))
            .unwrap()
            .lines()
            .count(),
        100
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "runs",
        "success_rate",
        "landing_position_mm",
        "latch_force_n",
        "min_clearance_mm",
        "provenance",
    ] {
        assert!(!json[key].is_null(), "summary.json lacks {key}");
    }
    assert!(s.min_clearance_mm.unwrap().min >= 5.0);
}

#[test]
fn shards_merge_into_the_summary_of_the_whole_sweep_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    run_sweep(&config(6, Shard::ALL, &whole), &|_, _, _| {}).unwrap();
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| {
            let d = dir.path().join(format!("shard{i}"));
            let outcome =
                run_sweep(&config(6, Shard { index: i, count: 3 }, &d), &|_, _, _| {}).unwrap();
            assert_eq!(outcome.ran, 2);
            d
        })
        .collect();
    let merged = dir.path().join("merged");
    merge(&MergeConfig {
        shards,
        out: merged.clone(),
        force: false,
        allow_partial: false,
        tolerance_mm: None,
        tolerance_deg: None,
        verify: 0,
        threads: 1,
        command_line: vec![],
    })
    .unwrap();
    let read = |d: &Path| std::fs::read(d.join("summary.json")).unwrap();
    assert_eq!(
        read(&merged),
        read(&whole),
        "merged summary differs from the one-process sweep's"
    );
}
