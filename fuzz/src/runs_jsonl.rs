//! A sweep's `runs.jsonl` on arbitrary bytes, read by each of its readers: the records a
//! `--resume` keeps (`sweep::finished_runs`: up to the last newline, each record checked
//! against the sweep — in its runs and its shard, once, its seed derived, its success as
//! judged), the summary (`sweep::summarize`, bounded-memory percentiles) and the sweep's page
//! (`sweep::sweep_page`, the file streamed twice); and the same bytes as a `sweep.json`
//! (`Provenance::read`). Each gives an error or a result that holds together — the kept length
//! ends at a newline, every kept run is in the sweep's shard, a summary counts what was
//! accepted and orders its percentiles — never a panic, a hang or unbounded memory.

use std::path::Path;

use stationarm::output::file_names::SWEEP_JSON;
use stationarm::sweep::{
    finished_runs, summarize, sweep_page, Bounds, Distribution, Judgement, LowDistribution,
    Provenance, Shard, SweepPageInput,
};

/// The sweep the records are checked against: 1000 runs, the odd ones in this shard.
fn provenance() -> Provenance {
    Provenance {
        program: "stationarm fuzz".into(),
        scenario: "scenarios/default.toml".into(),
        scenario_sha256: "0".repeat(64),
        model: "models/stationarm.xml".into(),
        files: Vec::new(),
        seed: 5,
        runs: 1000,
        bounds: Bounds {
            socket_mm: 3.0,
            socket_deg: 2.0,
            joint_deg: 0.0,
            gain: 0.0,
            ..Default::default()
        },
        sensing: stationarm::config::Sensing::Truth,
        tolerance_mm: 0.5,
        tolerance_deg: 0.2,
        clearance_mm: 5.0,
        shard: Shard { index: 1, count: 2 },
    }
}

fn ordered(d: Option<Distribution>) -> bool {
    d.is_none_or(|d| d.median <= d.p95 && d.p95 <= d.max)
}

fn ordered_low(d: Option<LowDistribution>) -> bool {
    d.is_none_or(|d| d.min <= d.p05 && d.p05 <= d.median)
}

fn newlines(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count()
}

/// One input: a result or an error, never a panic (the target's contract above).
pub fn run(data: &[u8]) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let runs = dir.path().join("runs.jsonl");
    std::fs::write(&runs, data).expect("runs.jsonl written");
    let p = provenance();

    let kept = match finished_runs(&runs, &p) {
        Ok((done, complete)) => {
            let len = complete.expect("the file is there") as usize;
            assert!(len <= data.len() && (len == 0 || data[len - 1] == b'\n'));
            assert!(done.iter().all(|&r| r < p.runs && p.shard.contains(r)));
            assert!(done.len() <= newlines(&data[..len]));
            (len == data.len()).then_some(done.len() as u64)
        }
        Err(e) => {
            let _ = e.to_string();
            None
        }
    };
    let judge = Judgement {
        tolerance_mm: p.tolerance_mm,
        tolerance_deg: p.tolerance_deg,
        clearance_mm: p.clearance_mm,
    };
    match summarize(&runs, p, &judge) {
        Ok(s) => {
            if let Some(n) = kept {
                assert_eq!(s.runs, n, "the summary counts the records a resume keeps");
            }
            assert!(s.successes <= s.runs && s.completed <= s.runs);
            assert!((0.0..=1.0).contains(&s.success_rate));
            assert!(ordered(s.landing_position_mm) && ordered(s.landing_orientation_deg));
            assert!(ordered(s.latch_force_n) && ordered(s.latch_torque_nm));
            assert!(ordered_low(s.min_clearance_mm));
            let page = sweep_page(&SweepPageInput {
                summary: &s,
                runs_jsonl: &runs,
                replay_dir: "out/sweep",
                notes: &[],
                merged: false,
            });
            let _ = page.map_err(|e| e.to_string());
        }
        Err(e) => {
            // A file a resume accepted whole is one the summary reads.
            assert!(kept.is_none(), "summary refused what a resume keeps: {e}");
        }
    }

    std::fs::write(dir.path().join(SWEEP_JSON), data).expect("sweep.json written");
    if let Ok(p) = Provenance::read(Path::new(dir.path())) {
        assert_eq!(p.check_ranges(), Ok(()));
    }
}
