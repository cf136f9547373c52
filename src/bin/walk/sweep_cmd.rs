//! `walk sweep` and `walk merge`.

use std::io::IsTerminal;

use anyhow::{bail, Result};
use stationarm::config::bounds::{self, RangeKey};
use stationarm::config::Scenario;
use stationarm::sweep::{
    merge as merge_shards, run_sweep, Bounds, MergeConfig, Shard, SweepConfig, SweepOutcome,
};

use crate::cli::{MergeArgs, SweepArgs};
use crate::walk_cmd::resolve_scenario;
use crate::{say, table};

fn flag(flag: &str, key: RangeKey, v: f64) -> Result<f64> {
    bounds::check(key, v).map_err(|e| anyhow::anyhow!("{flag} {e}"))
}

/// The sweep's bounds: the options, else the scenario's `[perturb]`, else 3 mm / 2 deg.
fn sweep_bounds(args: &SweepArgs, scenario: &Scenario) -> Result<Bounds> {
    let p = scenario.walk.perturb;
    let or = |v: Option<f64>, from: Option<f64>, default: f64| v.or(from).unwrap_or(default);
    Ok(Bounds {
        socket_mm: flag(
            "--socket-mm",
            RangeKey::PerturbSocketPositionMm,
            or(args.socket_mm, p.map(|p| p.socket_position * 1000.0), 3.0),
        )?,
        socket_deg: flag(
            "--socket-deg",
            RangeKey::PerturbSocketAngleDeg,
            or(args.socket_deg, p.map(|p| p.socket_angle.to_degrees()), 2.0),
        )?,
        joint_deg: flag(
            "--joint-deg",
            RangeKey::PerturbJointOffsetDeg,
            or(args.joint_deg, p.map(|p| p.joint_offset.to_degrees()), 0.0),
        )?,
        gain: flag(
            "--gain",
            RangeKey::PerturbGainError,
            or(args.gain, p.map(|p| p.gain_error), 0.0),
        )?,
        camera_mm: flag(
            "--camera-mm",
            RangeKey::PerturbCameraPositionMm,
            or(args.camera_mm, p.map(|p| p.camera_position * 1000.0), 0.0),
        )?,
        camera_deg: flag(
            "--camera-deg",
            RangeKey::PerturbCameraAngleDeg,
            or(args.camera_deg, p.map(|p| p.camera_angle.to_degrees()), 0.0),
        )?,
        pixel_noise: flag(
            "--pixel-noise",
            RangeKey::PerturbPixelNoise,
            or(args.pixel_noise, p.map(|p| p.pixel_noise), 0.0),
        )?,
    })
}

/// The sweep `args` ask for, every option checked.
fn sweep_config(args: &SweepArgs) -> Result<SweepConfig> {
    let path = resolve_scenario(args.scenario.clone());
    // Loaded from its absolute path, so the model and the files it reads are recorded as the
    // same paths whatever the working folder of a later resume, merge or replay.
    let path = std::fs::canonicalize(&path).unwrap_or(path);
    let scenario = Scenario::load(&path)?;
    let shard =
        Shard::from_settings(args.shard.as_deref(), args.shards).map_err(anyhow::Error::msg)?;
    flag("--runs", RangeKey::Runs, args.runs as f64)?;
    flag("--tolerance-mm", RangeKey::ToleranceMm, args.tolerance_mm)?;
    flag(
        "--tolerance-deg",
        RangeKey::ToleranceDeg,
        args.tolerance_deg,
    )?;
    if args.seed > bounds::MAX_SEED {
        bail!("--seed must be below 2^53, got {}", args.seed);
    }
    let threads = match args.threads {
        Some(t) => flag("--threads", RangeKey::Threads, t as f64)? as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    Ok(SweepConfig {
        bounds: sweep_bounds(args, &scenario)?,
        walk: scenario.walk,
        scenario: path,
        scenario_sha256: scenario.sha256,
        runs: args.runs,
        seed: args.seed,
        shard,
        threads,
        tolerance_mm: args.tolerance_mm,
        tolerance_deg: args.tolerance_deg,
        out: args.out.clone(),
        force: args.force,
        resume: args.resume,
        command_line: std::env::args().collect(),
    })
}

/// A sweep's progress bar on a terminal: runs, rate, time left, successes so far.
fn sweep_bar() -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{bar:30}] {pos}/{len} runs, {per_sec}, ETA {eta}, {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar
}

/// `run 7 (seed 42): failed, contact at step 2; worst landing 0.250 mm / 0.010 deg`: a
/// finished run, for `--verbose`.
fn run_line(rec: &stationarm::sweep::RunRecord) -> String {
    let outcome = if rec.success {
        "succeeded".to_string()
    } else {
        let cause = rec.failure.as_deref().unwrap_or("failed");
        match rec.failed_step {
            Some(step) => format!("failed, {cause} at step {step}"),
            None => format!("failed, {cause}"),
        }
    };
    let num = |v: Option<f64>, d: usize| v.map_or_else(|| "–".into(), |v| format!("{v:.d$}"));
    format!(
        "run {} (seed {}): {outcome}; worst landing {} mm / {} deg",
        rec.run,
        rec.seed,
        num(rec.max_landing_position_mm, 3),
        num(rec.max_landing_orientation_deg, 3),
    )
}

/// Off a terminal, a sweep prints a progress line at most this often, s.
const PROGRESS_EVERY_S: f64 = 10.0;

/// `sweep: 120/1000 runs (12 %), 118 succeeded, in 48 s, about 352 s left`: the progress of a
/// sweep off a terminal, its time left extrapolated from the runs done so far.
fn progress_line(done: u64, total: u64, succeeded: u64, elapsed_s: f64) -> String {
    let percent = 100.0 * done as f64 / total.max(1) as f64;
    let left = if done > 0 {
        format!(
            ", about {:.0} s left",
            elapsed_s * (total - done) as f64 / done as f64
        )
    } else {
        String::new()
    };
    format!(
        "sweep: {done}/{total} runs ({percent:.0} %), {succeeded} succeeded, in {elapsed_s:.0} s{left}"
    )
}

/// Runs `walk sweep`.
pub fn sweep(args: SweepArgs) -> Result<()> {
    let cfg = sweep_config(&args)?;
    let (shard, threads) = (cfg.shard, cfg.threads);
    let started = std::time::Instant::now();
    let terminal = std::io::stderr().is_terminal() && !crate::console::quiet();
    let bar = terminal.then(sweep_bar);
    let next_line = std::sync::Mutex::new(PROGRESS_EVERY_S);
    let succeeded = std::sync::atomic::AtomicU64::new(0);
    let outcome = run_sweep(&cfg, &|done, total, rec| {
        use std::sync::atomic::Ordering;
        let ok =
            succeeded.fetch_add(u64::from(rec.success), Ordering::Relaxed) + u64::from(rec.success);
        if crate::console::verbose() {
            match &bar {
                Some(bar) => bar.println(run_line(rec)),
                None => crate::console::note_line(&run_line(rec)),
            }
        }
        if let Some(bar) = &bar {
            bar.set_length(total);
            bar.set_position(done);
            bar.set_message(format!("{ok} succeeded"));
            return;
        }
        // Off a terminal (a Slurm or Kubernetes log): a line now and then.
        let elapsed = started.elapsed().as_secs_f64();
        let mut next = next_line
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if elapsed >= *next && done < total {
            *next = elapsed + PROGRESS_EVERY_S;
            crate::console::note_line(&progress_line(done, total, ok, elapsed));
        }
    })?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    print_outcome(&args, &outcome, (shard, threads), started)
}

/// What a sweep printed at its end: the summary as JSON (`--json`), or the shard's time, the
/// summary table and how to replay each failed run.
fn print_outcome(
    args: &SweepArgs,
    outcome: &SweepOutcome,
    (shard, threads): (Shard, usize),
    started: std::time::Instant,
) -> Result<()> {
    if args.json {
        crate::console::print(&serde_json::to_string_pretty(&outcome.summary)?)?;
        return Ok(());
    }
    say!(
        "shard {}/{}: {} runs in {:.1} s on {threads} threads{}",
        shard.index,
        shard.count,
        outcome.ran,
        started.elapsed().as_secs_f64(),
        if outcome.skipped > 0 {
            format!(" ({} finished before, skipped)", outcome.skipped)
        } else {
            String::new()
        }
    )?;
    table::summary(&outcome.summary)?;
    let out = args.out.display();
    for (run, seed) in &outcome.failed {
        let into = stationarm::output::file_names::replay_dir(*run);
        say!("  replay failed run {run} (seed {seed}): walk --replay {out}/runs.jsonl:{run} -o {out}/{into}")?;
    }
    say!("runs: {out}/runs.jsonl, summary: {out}/summary.json, page: {out}/report.html")?;
    Ok(())
}

/// Runs `walk merge`.
pub fn merge(args: MergeArgs) -> Result<()> {
    let tolerance_mm = args
        .tolerance_mm
        .map(|v| flag("--tolerance-mm", RangeKey::ToleranceMm, v))
        .transpose()?;
    let tolerance_deg = args
        .tolerance_deg
        .map(|v| flag("--tolerance-deg", RangeKey::ToleranceDeg, v))
        .transpose()?;
    let verify = match args.verify {
        Some(k) => flag("--verify", RangeKey::Verify, k as f64)? as u64,
        None => 0,
    };
    let threads = match args.threads {
        Some(t) => flag("--threads", RangeKey::Threads, t as f64)? as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let outcome = merge_shards(&MergeConfig {
        shards: args.shards,
        out: args.out.clone(),
        force: args.force,
        allow_partial: args.allow_partial,
        tolerance_mm,
        tolerance_deg,
        verify,
        threads,
        command_line: std::env::args().collect(),
    })?;
    for note in &outcome.notes {
        say!("note: {note}")?;
    }
    table::summary(&outcome.summary)?;
    say!(
        "runs: {0}/runs.jsonl, summary: {0}/summary.json, page: {0}/report.html",
        args.out.display()
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::progress_line;

    #[test]
    fn a_progress_line_gives_the_runs_done_the_time_and_the_time_left() {
        assert_eq!(
            progress_line(120, 1000, 118, 48.0),
            "sweep: 120/1000 runs (12 %), 118 succeeded, in 48 s, about 352 s left"
        );
        assert_eq!(
            progress_line(0, 10, 0, 10.0),
            "sweep: 0/10 runs (0 %), 0 succeeded, in 10 s"
        );
    }

    #[test]
    fn a_run_line_gives_the_outcome_and_the_worst_landing() {
        let rec: stationarm::sweep::RunRecord = serde_json::from_str(
            r#"{"run":7,"seed":42,"completed":true,"success":false,"steps":2,"failed_step":2,
                "failure":"contact","error":"touched","max_landing_position_mm":0.25,
                "max_landing_orientation_deg":0.01,"peak_latch_force_n":0.1,
                "peak_latch_torque_nm":0.01,"min_clearance_mm":-0.1,"min_self_clearance_mm":9.0,
                "unexpected_contacts":1}"#,
        )
        .unwrap();
        let line = super::run_line(&rec);
        for part in ["run 7", "seed 42", "contact", "step 2", "0.250 mm"] {
            assert!(line.contains(part), "{part} missing: {line}");
        }
    }
}
