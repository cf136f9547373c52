//! Stepping: the `--no-render` default walk against bare loops of as many `mj_step` calls on
//! the same model: one replaying the walk's own recorded inputs (its controls and latches,
//! ending in the walk's state bit for bit: the same physics, what the goal is judged against),
//! one with the arm at rest, one latched; in-process and as a whole process with start-up, and
//! the walk's time split into its own `mj_step` calls (MuJoCo's work) and the rest (the
//! harness's).

use std::time::Instant;

use anyhow::Result;
use mujoco_rs::prelude::*;
use stationarm::config::WalkConfig;
use stationarm::exec::run_walk;
use stationarm::sim::{record_physics, PhysicsLog};

use crate::{goal, median, model};

/// Seconds of a bare loop of `steps` `mj_step` calls from the `home` keyframe.
pub fn bare_loop(steps: usize) -> Result<f64> {
    bare_loop_with(steps, None)
}

/// Seconds of a bare loop of `steps` `mj_step` calls from the `home` keyframe, with the
/// equality constraint `weld` (if any) switched on: the physics of an arm standing latched.
fn bare_loop_with(steps: usize, weld: Option<&str>) -> Result<f64> {
    let m = MjModel::from_xml(model()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut d = MjData::new(&m);
    let key = m.name_to_id(MjtObjBase::mjOBJ_KEY, "home").unwrap_or(0);
    d.reset_keyframe(key)
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    if let Some(name) = weld {
        let id = m.name_to_id(MjtObjBase::mjOBJ_EQUALITY, name);
        let id = id.ok_or_else(|| anyhow::anyhow!("no equality `{name}` in the model"))?;
        d.eq_active_mut()[id] = true;
    }
    let t = Instant::now();
    for _ in 0..steps {
        d.step();
    }
    Ok(t.elapsed().as_secs_f64())
}

/// The medians of the stepping figures, s.
#[derive(Debug, Clone, Copy)]
struct Timings {
    /// `run_walk` in-process.
    walk: f64,
    /// Its planning.
    planning: f64,
    /// Its own `mj_step` calls.
    physics: f64,
    /// A bare loop of as many steps, the arm at rest.
    bare: f64,
    /// The same with foot A welded.
    latched: f64,
    /// A bare loop replaying the walk's recorded inputs.
    replayed: f64,
}

/// Measures each figure `reps` times, for a walk of `steps` physics steps whose inputs `log`
/// recorded.
fn measure(cfg: &WalkConfig, log: &PhysicsLog, steps: usize, reps: usize) -> Result<Timings> {
    let mut walk = Vec::new();
    let mut planning = Vec::new();
    let mut physics = Vec::new();
    let mut bare = Vec::new();
    let mut latched = Vec::new();
    let mut replayed = Vec::new();
    for _ in 0..reps {
        let t = Instant::now();
        let r = run_walk(cfg)?;
        walk.push(t.elapsed().as_secs_f64());
        planning.push(r.planning_time_s);
        physics.push(r.physics_time_s);
        bare.push(bare_loop(steps)?);
        latched.push(bare_loop_with(steps, Some("weld_a_s0"))?);
        replayed.push(log.replay()?.seconds);
    }
    Ok(Timings {
        walk: median(walk),
        planning: median(planning),
        physics: median(physics),
        bare: median(bare),
        latched: median(latched),
        replayed: median(replayed),
    })
}

/// Prints the in-process figures of a walk of `steps` physics steps that simulated
/// `sim_time_s`.
fn print_timings(t: &Timings, steps: usize, reps: usize, sim_time_s: f64) {
    let Timings {
        walk,
        planning,
        physics,
        bare,
        latched,
        replayed,
    } = *t;
    println!(
        "\n1. stepping: the default walk, --no-render, {steps} physics steps (median of {reps})"
    );
    println!(
        "   bare mj_step loop          {:>8.3} s  ({:.0} steps/s)",
        bare,
        steps as f64 / bare
    );
    println!(
        "   bare loop, foot A welded   {:>8.3} s  (the physics of a latched arm: {:.2}x the bare loop)",
        latched,
        latched / bare
    );
    println!(
        "   bare loop replaying the walk {:>6.3} s  (the walk's own inputs, each step's controls and latches; ends in the walk's state bit for bit: {:.2}x the bare loop)",
        replayed,
        replayed / bare
    );
    println!(
        "   run_walk in-process        {:>8.3} s  (planning {:.3} s, {:.0}x real time)",
        walk,
        planning,
        sim_time_s / walk
    );
    println!(
        "     of which inside mj_step  {:>8.3} s  (MuJoCo's work on the moving, docking arm: {:.2}x the bare loop)",
        physics,
        physics / bare
    );
    println!(
        "     the harness's own        {:>8.3} s  (planning included: the walk costs {:.2}x its own mj_step calls)",
        walk - physics,
        walk / physics
    );
}

/// Seconds of each of `reps` runs of the `walk` binary beside this one (`--no-render`, start-up
/// and outputs included), printing their median; none when there is no such binary.
fn process_times(reps: usize) -> Result<Vec<f64>> {
    let bin = std::env::current_exe()?.with_file_name("walk");
    let mut process = Vec::new();
    if bin.exists() {
        for _ in 0..reps {
            let dir = tempfile::tempdir()?;
            let t = Instant::now();
            let out = std::process::Command::new(&bin)
                .args(["--no-render", "--no-plots", "--no-page", "-o"])
                .arg(dir.path().join("o"))
                .output()?;
            anyhow::ensure!(
                out.status.success(),
                "walk failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            process.push(t.elapsed().as_secs_f64());
        }
        println!(
            "   walk --no-render process   {:>8.3} s  (start-up, planning, outputs included)",
            median(process.clone())
        );
    }
    Ok(process)
}

/// Prints the stepping figures; returns the bare loop's seconds for the walk's step count.
pub fn report(quick: bool) -> Result<f64> {
    let cfg = WalkConfig::new(model());
    let (first, log) = record_physics(|| run_walk(&cfg));
    let first = first?;
    let steps = log.steps();
    anyhow::ensure!(
        log.replay()?.same_end,
        "the replay of the walk's steps did not end where the walk did"
    );
    let reps = if quick { 3 } else { 7 };
    let t = measure(&cfg, &log, steps, reps)?;
    print_timings(&t, steps, reps, first.sim_time_s);
    let process = process_times(reps)?;
    goal(
        "in-process walk / bare loop replaying its own steps",
        t.walk / t.replayed,
        1.2,
        false,
        "x",
    );
    goal(
        "in-process walk / bare loop of an arm at rest",
        t.walk / t.bare,
        1.2,
        false,
        "x",
    );
    if !process.is_empty() {
        let process = median(process);
        println!(
            "   (whole process / replayed loop: {:.2}x; / bare loop at rest: {:.2}x)",
            process / t.replayed,
            process / t.bare
        );
    }
    Ok(t.bare)
}
