//! Sweeps: runs per second on 2 threads against 1, and the cost of a run docked by camera
//! against one docked on the truth.

use std::time::Instant;

use anyhow::Result;
use stationarm::config::Scenario;
use stationarm::sweep::{run_sweep, Bounds, Shard, SweepConfig};

use crate::{goal, median};

fn rate(runs: u64, threads: usize) -> Result<f64> {
    rate_of("default.toml", runs, threads)
}

/// Runs per second of a sweep of `scenarios/<scenario>`.
fn rate_of(scenario: &str, runs: u64, threads: usize) -> Result<f64> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(scenario);
    let scenario = Scenario::load(&path)?;
    let dir = tempfile::tempdir()?;
    let cfg = SweepConfig {
        walk: scenario.walk,
        scenario: path,
        scenario_sha256: scenario.sha256,
        runs,
        seed: 1,
        bounds: Bounds {
            socket_mm: 3.0,
            socket_deg: 2.0,
            joint_deg: 0.0,
            gain: 0.0,
            ..Default::default()
        },
        shard: Shard::ALL,
        threads,
        tolerance_mm: 0.5,
        tolerance_deg: 0.2,
        out: dir.path().join("s"),
        force: false,
        resume: false,
        command_line: vec![],
    };
    let t = Instant::now();
    run_sweep(&cfg, &|_, _, _| {})?;
    Ok(runs as f64 / t.elapsed().as_secs_f64())
}

/// Prints the sweep figures.
pub fn report(quick: bool) -> Result<()> {
    let (runs, reps) = if quick { (8, 1) } else { (24, 3) };
    // Alternated, so a burst of load elsewhere on the machine falls on both.
    let (mut ones, mut twos) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        ones.push(rate(runs, 1)?);
        twos.push(rate(runs, 2)?);
    }
    let (one, two) = (median(ones), median(twos));
    println!(
        "\n4. sweeps: {runs} runs of the default walk, sockets ±3 mm / 2 deg (median of {reps})"
    );
    println!("   1 thread  {one:>6.2} runs/s");
    println!("   2 threads {two:>6.2} runs/s");
    goal("sweep 2 threads / 1 thread", two / one, 1.8, true, "x");
    let mut cameras = Vec::new();
    for _ in 0..reps {
        cameras.push(rate_of("camera.toml", runs, 1)?);
    }
    let camera = median(cameras);
    println!("   1 thread, docked by camera {camera:>6.2} runs/s  (scenarios/camera.toml)");
    goal(
        "sweep run by camera / by truth",
        one / camera,
        3.0,
        false,
        "x",
    );
    Ok(())
}
