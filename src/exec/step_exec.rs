//! One step executed: the latch invariant checked, the step re-planned from the measured state
//! (through the executor's checks), the swing foot released, the trajectory played through the
//! servos, the final approach and capture, the latch, the hold — and the step as measured.

use nalgebra::Isometry3;

use super::dock::{dock, landing_error, Docking};
use super::monitor::StepWatch;
use super::runner::Runner;
use super::WalkError;
use crate::output::{StepReport, StepSpan};
use crate::planner::{plan_checked, CheckedStep, PlanRequest, Stance, StepContext, StepPlanner};

/// What one executed step gave.
#[derive(Debug)]
pub struct StepOutcome {
    /// The step as measured.
    pub report: StepReport,
    /// Its time span, for the plots.
    pub span: StepSpan,
    /// Why it did not latch, if it did not.
    pub failure: Option<WalkError>,
    /// The stance after it (planned joint angles; the next step measures them).
    pub next: Stance,
}

/// Whether the measured stance and base pose are close enough to the nominal ones for the
/// nominal plan to stand: joints within 1e-4 rad, base foot within 0.1 mm and 0.01 deg.
fn close_to(
    measured: &Stance,
    nominal: &Stance,
    base: &Isometry3<f64>,
    socket: &Isometry3<f64>,
) -> bool {
    let dq = measured
        .q
        .iter()
        .zip(&nominal.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let (mm, deg) = landing_error(base, socket);
    dq < 1e-4 && mm < 0.1 && deg < 0.01
}

/// One step to run: its number, where the arm stands now (joint angles measured), the step
/// planned for it on the nominal station with the stance it was planned from, and where the
/// base foot is believed to be.
#[derive(Debug, Clone, Copy)]
pub struct StepJob<'a> {
    /// Step number, from 1.
    pub index: usize,
    /// The stance now.
    pub stance: &'a Stance,
    /// The step as planned on the nominal station.
    pub nominal: &'a CheckedStep,
    /// The stance it was planned from.
    pub nominal_stance: &'a Stance,
    /// The base foot's latch site as believed, world.
    pub base_pose: &'a Isometry3<f64>,
}

/// The step to run: re-planned from the measured state, or the nominal one when re-planning
/// finds nothing and the state is within micrometres of the nominal one.
fn replan(
    runner: &mut Runner<'_>,
    planner: &dyn StepPlanner,
    ctx: &StepContext<'_>,
    job: &StepJob<'_>,
) -> Result<Option<CheckedStep>, WalkError> {
    let StepJob {
        index,
        stance,
        nominal,
        nominal_stance,
        base_pose,
    } = *job;
    let nominal_base = runner.sim.nominal_socket_pose(stance.base_socket);
    let request = PlanRequest {
        stance,
        base_pose: *base_pose,
        target: nominal.target,
        hint: Some(&nominal.planned),
    };
    match plan_checked(planner, &mut runner.sim, ctx, &request) {
        Ok(step) => Ok(Some(step)),
        Err(_) if close_to(stance, nominal_stance, base_pose, &nominal_base) => Ok(None),
        Err(source) => Err(WalkError::Plan {
            index,
            from: runner.sim.sockets()[stance.base_socket].name.clone(),
            to: runner.sim.sockets()[nominal.target].name.clone(),
            source: Box::new(source),
        }),
    }
}

/// Runs `job`'s step from where the arm stands.
pub fn execute_step(
    runner: &mut Runner<'_>,
    planner: &dyn StepPlanner,
    ctx: &StepContext<'_>,
    job: &StepJob<'_>,
) -> Result<StepOutcome, WalkError> {
    let StepJob {
        index,
        stance,
        nominal,
        base_pose,
        ..
    } = *job;
    let (base, from) = (stance.base, stance.base_socket);
    // The swing foot is free to go only while the base foot holds.
    if runner.sim.latched(base) != Some(from) {
        return Err(WalkError::BaseNotLatched {
            index,
            foot: base,
            socket: runner.sim.sockets()[from].name.clone(),
        });
    }
    let replanned = replan(runner, planner, ctx, job)?;
    let step = replanned.as_ref().unwrap_or(nominal);
    let t0 = runner.sim.time();
    let (docking, jump_mm) = move_and_dock(runner, index, stance, base_pose, step)?;
    let ran = StepRun {
        step,
        replanned: replanned.is_some(),
        docking,
        watch: std::mem::take(&mut runner.watch),
        t0,
        jump_mm,
    };
    Ok(outcome(runner, job, &ran))
}

/// What running one step did.
struct StepRun<'a> {
    /// The step that ran (re-planned, or the nominal one).
    step: &'a CheckedStep,
    /// Whether it was re-planned from the measured state.
    replanned: bool,
    /// How its docking went.
    docking: Docking,
    /// Its monitors.
    watch: StepWatch,
    /// When it started, simulated s.
    t0: f64,
    /// How far latching moved the foot, mm.
    jump_mm: f64,
}

/// The outcome of `job`'s step as `ran`: its report, its span, and its failure when the foot
/// was not captured.
fn outcome(runner: &Runner<'_>, job: &StepJob<'_>, ran: &StepRun<'_>) -> StepOutcome {
    let (index, from, to) = (job.index, job.stance.base_socket, ran.step.target);
    let swing = job.stance.base.other();
    let name = |s: usize| runner.sim.sockets()[s].name.clone();
    let docking = &ran.docking;
    let span = StepSpan {
        index,
        label: format!("{} -> {} (foot {swing})", name(from), name(to)),
        t0: ran.t0,
        t1: runner.sim.time(),
        landing_mm: docking.position_mm,
        landing_deg: docking.orientation_deg,
        tolerance_mm: runner.cfg().capture.position_m * 1000.0,
        tolerance_deg: runner.cfg().capture.orientation_rad.to_degrees(),
    };
    let failure = (!docking.captured).then(|| match &docking.lost {
        // Lost on the last approach: the tag, not the landing, is why.
        Some(lost) if docking.sightings.last().is_some_and(|s| !s.found) => WalkError::TagLost {
            index,
            foot: swing,
            socket: name(to),
            source: Box::new(lost.clone()),
        },
        _ => WalkError::NotCaptured {
            index,
            foot: swing,
            socket: name(to),
            position_mm: docking.position_mm,
            orientation_deg: docking.orientation_deg,
        },
    });
    StepOutcome {
        report: step_report(runner, job, ran),
        span,
        failure,
        next: ran.step.next.clone(),
    }
}

/// Releases the swing foot, plays the step's phases up to the approach, docks, and latches
/// a captured foot and holds; returns the docking and how far latching moved the foot, mm.
fn move_and_dock(
    runner: &mut Runner<'_>,
    index: usize,
    stance: &Stance,
    base_pose: &Isometry3<f64>,
    step: &CheckedStep,
) -> Result<(Docking, f64), WalkError> {
    let (base, swing, to) = (stance.base, stance.base.other(), step.target);
    runner.start_step(StepWatch::on(base, stance.base_socket));
    runner
        .sim
        .release(swing)
        .map_err(|source| WalkError::Stopped { index, source })?;
    let Some((approach, before)) = step.planned.phases.split_last() else {
        return Err(WalkError::Plan {
            index,
            from: runner.sim.sockets()[stance.base_socket].name.clone(),
            to: runner.sim.sockets()[to].name.clone(),
            source: Box::new(crate::planner::PlanError::Unusable {
                reason: "no phases".into(),
            }),
        });
    };
    for phase in before {
        runner.phase = phase.name;
        runner.play(base, phase.trajectory.as_ref())?;
    }
    let docking = dock(runner, base, base_pose, to, approach.trajectory.as_ref())?;
    let mut jump_mm = 0.0;
    if docking.captured {
        let before = runner.sim.foot_pose(swing).translation.vector;
        runner.sim.latch(swing, to);
        runner.phase = "hold";
        runner.hold(runner.cfg().step.hold_s)?;
        jump_mm = (runner.sim.foot_pose(swing).translation.vector - before).norm() * 1000.0;
    }
    Ok((docking, jump_mm))
}

/// The report of `job`'s step as `ran`.
fn step_report(runner: &Runner<'_>, job: &StepJob<'_>, ran: &StepRun<'_>) -> StepReport {
    let StepJob { index, stance, .. } = *job;
    let StepRun {
        step,
        replanned,
        ref docking,
        ref watch,
        t0,
        jump_mm,
    } = *ran;
    let name = |s: usize| runner.sim.sockets()[s].name.clone();
    StepReport {
        index,
        from: name(stance.base_socket),
        to: name(step.target),
        swing_from: stance.swing_socket.map(name),
        base_foot: stance.base,
        swing_foot: stance.base.other(),
        duration_s: runner.sim.time() - t0,
        landing_position_error_mm: docking.position_mm,
        landing_orientation_error_deg: docking.orientation_deg,
        base_drift_mm: watch.drift_mm,
        latch_jump_mm: jump_mm,
        min_clearance_mm: 1000.0 * watch.station_m,
        min_self_clearance_mm: 1000.0 * watch.self_m,
        unexpected_contacts: watch.contacts.len(),
        via_height_m: step.planned.via_height_m,
        transfer_segments: step.planned.transfer_path.len().saturating_sub(1),
        replanned,
        correction_mm: docking.correction_mm,
        correction_deg: docking.correction_deg,
        capture_attempts: docking.attempts,
        looks: docking.looks,
        sightings: docking.sightings.clone(),
        peak_latch_force_n: watch.force_n,
        peak_latch_torque_nm: watch.torque_nm,
        slowdown: step.slowdown,
        latched: docking.captured,
    }
}
