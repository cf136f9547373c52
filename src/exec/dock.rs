//! The final approach and the magnet's capture: the swing foot pauses at the pre-approach
//! pose and measures the socket relative to itself — from the simulation's ground truth, or
//! with `capture.sensing = "camera"` by what its camera sees of the socket's tag; within the
//! correction range it corrects the approach line to it, closes along the socket's axis looking
//! again nearer, rests, and latches when the landing is within the capture tolerance (with the
//! camera, the landing as the camera sees it). A tag the camera lost at the first look leaves
//! the approach uncorrected, at a closing look stops the closing, at the capture check makes
//! the landing a miss. A miss backs off along the axis and tries again, up to
//! `capture.retries` times; then the step aborts with the arm still held by the base foot.

use nalgebra::Isometry3;
use stationarm_kinematics::trajectory::{CartesianLine, JointTrajectory, PointToPoint, Profile};
use stationarm_kinematics::{Chain, IkSolver};

use super::runner::Runner;
use super::WalkError;
use crate::config::WalkConfig;
use crate::model::{ArmTask, ChainJoints, Foot};
use crate::output::SightingReport;
use crate::planner::{joint_limits, straight_line, ClearanceProbe, PlanError};
use crate::sensing::{LostTag, SensingError};

/// How a docking went.
#[derive(Debug, Clone, PartialEq)]
pub struct Docking {
    /// Landing position error of the last approach, mm.
    pub position_mm: f64,
    /// Its orientation error, deg.
    pub orientation_deg: f64,
    /// How far the socket was from where the plan expected it at the first look, mm.
    pub correction_mm: f64,
    /// The same, deg.
    pub correction_deg: f64,
    /// Approaches made.
    pub attempts: usize,
    /// Looks at the socket over all approaches.
    pub looks: usize,
    /// Whether the magnet could latch.
    pub captured: bool,
    /// With camera sensing, each look's estimate against the truth.
    pub sightings: Vec<SightingReport>,
    /// With camera sensing, the last time the camera lost the socket's tag.
    pub lost: Option<LostTag>,
}

/// Position error (mm) and orientation error (deg) between two latch sites.
pub fn landing_error(foot: &Isometry3<f64>, socket: &Isometry3<f64>) -> (f64, f64) {
    let d = (foot.translation.vector - socket.translation.vector).norm() * 1000.0;
    let a = (socket.rotation.inverse() * foot.rotation)
        .angle()
        .to_degrees();
    (d, a)
}

/// The orientation error (deg) of a latch site against a socket's, judged on what `task`
/// controls: the whole turn for `pose`, the angle between the z axes for `position_axis` (free
/// about the axis: a foot landed turned half round about it is on its socket), and for
/// `position`, which controls none of it, the whole turn as landed.
pub fn orientation_error_deg(task: ArmTask, foot: &Isometry3<f64>, socket: &Isometry3<f64>) -> f64 {
    match task {
        ArmTask::PositionAxis => axis_angle(foot, socket).to_degrees(),
        ArmTask::Pose | ArmTask::Position => landing_error(foot, socket).1,
    }
}

/// Angle between two latch sites' z axes, rad.
fn axis_angle(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let (za, zb) = (
        a.rotation * nalgebra::Vector3::z(),
        b.rotation * nalgebra::Vector3::z(),
    );
    za.dot(&zb).clamp(-1.0, 1.0).acos()
}

/// What a docking works with: the walk's settings, the chain from the base foot and the IK
/// solver, the base foot and where it is believed to be (world).
struct DockSetup<'a> {
    cfg: &'a WalkConfig,
    chain: &'a Chain,
    solver: &'a IkSolver,
    base: Foot,
    base_pose: &'a Isometry3<f64>,
}

/// Docks the swing foot (the other of `base`, believed at `base_pose`) on socket `to`;
/// `nominal` is the planned approach.
pub fn dock(
    runner: &mut Runner<'_>,
    base: Foot,
    base_pose: &Isometry3<f64>,
    to: usize,
    nominal: &dyn JointTrajectory,
) -> Result<Docking, WalkError> {
    let cfg = runner.cfg().clone();
    let solver = cfg.solver();
    let chain = runner.sim.arm().chain(base).clone();
    let setup = DockSetup {
        cfg: &cfg,
        chain: &chain,
        solver: &solver,
        base,
        base_pose,
    };
    let retries = cfg.capture.retries;
    let mut docking = Docking {
        position_mm: f64::NAN,
        orientation_deg: f64::NAN,
        correction_mm: 0.0,
        correction_deg: 0.0,
        attempts: 0,
        looks: 0,
        captured: false,
        sightings: Vec::new(),
        lost: None,
    };
    while docking.attempts <= retries {
        docking.attempts += 1;
        approach(runner, &setup, to, nominal, &mut docking)?;
        runner.phase = "settle";
        runner.hold(cfg.step.settle_s)?;
        let (pos_mm, ang_deg, captured) = capture_check(runner, &cfg, base, to, &mut docking)?;
        (docking.position_mm, docking.orientation_deg) = (pos_mm, ang_deg);
        if captured {
            docking.captured = true;
            return Ok(docking);
        }
        if docking.attempts > retries {
            break;
        }
        back_off(runner, &setup)?;
    }
    Ok(docking)
}

/// How far out along the socket's axis the foot stops after look `look` (from 0) of `looks`,
/// on an approach `approach_m` long: a tenth of the distance of the look before, and on the
/// socket after the last.
fn stand_off(approach_m: f64, look: usize, looks: usize) -> f64 {
    if look + 1 >= looks {
        0.0
    } else {
        approach_m * 0.1f64.powi(look as i32 + 1)
    }
}

/// The socket `to` as the swing foot (the other of `base`) sees it, after the pause to look:
/// its pose relative to the foot's latch site — the truth, or with the feet's cameras what the
/// camera estimates (recorded in `docking` against the truth, with `purpose`, and against
/// `expected`, where the foot expects the socket from here: the correction). `None`: the
/// camera lost the tag.
fn look(
    runner: &mut Runner<'_>,
    base: Foot,
    to: usize,
    docking: &mut Docking,
    (purpose, expected): (&str, Isometry3<f64>),
) -> Result<Option<Isometry3<f64>>, WalkError> {
    runner.phase = "look";
    runner.hold(runner.cfg().capture.look_s)?;
    docking.looks += 1;
    let swing = base.other();
    let truth = runner.sim.foot_pose(swing).inverse() * runner.sim.socket_pose(to);
    let seen_qpos = runner.seen_qpos();
    let Some(eyes) = runner.eyes.as_mut() else {
        return Ok(Some(truth));
    };
    let mut report = SightingReport {
        attempt: docking.attempts,
        purpose: purpose.into(),
        distance_mm: truth.translation.vector.norm() * 1000.0,
        found: false,
        error_mm: None,
        error_deg: None,
        reprojection_px: None,
        correction_mm: None,
        correction_deg: None,
    };
    let seen = match eyes.look(&seen_qpos, swing, to) {
        Ok(seen) => seen,
        Err(SensingError::TagLost(lost)) => {
            runner.sighting = None;
            docking.sightings.push(report);
            docking.lost = Some(lost);
            return Ok(None);
        }
        Err(e) => return Err(e.into()),
    };
    let (mm, deg) = landing_error(&seen.socket_in_foot, &truth);
    report.found = true;
    (report.error_mm, report.error_deg) = (Some(mm), Some(deg));
    report.reprojection_px = Some(seen.tag.reprojection_px);
    let (c_mm, c_deg) = landing_error(&seen.socket_in_foot, &expected);
    (report.correction_mm, report.correction_deg) = (Some(c_mm), Some(c_deg));
    runner.sighting = Some([mm, deg, seen.tag.reprojection_px]);
    docking.sightings.push(report);
    Ok(Some(seen.socket_in_foot))
}

/// One approach to socket `to`: the swing foot looks at the socket from where it is; within
/// the correction range the approach is corrected to what it sees (recorded in `docking` on
/// the first attempt) and closed by `capture.looks` looks, each correcting the rest of the line
/// to what the foot sees from nearer; else the first attempt plays the `nominal` approach and a
/// later one a straight line to where the plan expected the socket — also when the camera lost
/// the socket's tag at the first look.
fn approach(
    runner: &mut Runner<'_>,
    setup: &DockSetup<'_>,
    to: usize,
    nominal: &dyn JointTrajectory,
    docking: &mut Docking,
) -> Result<(), WalkError> {
    let DockSetup {
        cfg, chain, base, ..
    } = *setup;
    let (capture, step) = (&cfg.capture, &cfg.step);
    // The socket as the foot sees it, against where it should be from here (a tag the camera
    // lost is out of range: the approach is not corrected).
    let expected = Isometry3::translation(0.0, 0.0, -step.approach_m);
    let seen = look(runner, base, to, docking, ("approach", expected))?;
    let off = seen.map(|seen| {
        let mm = landing_error(&seen, &expected).0;
        (
            seen,
            mm,
            orientation_error_deg(cfg.arm.task, &seen, &expected),
        )
    });
    let q_now = runner.sim.joint_positions().into_chain(base);
    let fk_now = chain
        .fk(&q_now)
        .map_err(|e| plan_failed(runner, "correction", e.to_string()))?;
    let first_stop = Isometry3::translation(0.0, 0.0, stand_off(step.approach_m, 0, capture.looks));
    runner.phase = "approach";
    let corrected = match off {
        Some((seen, mm, deg))
            if mm <= capture.correction_range_m * 1000.0
                && deg <= capture.correction_range_rad.to_degrees() =>
        {
            let line = corrected_approach(runner, setup, &q_now, &(fk_now * seen * first_stop))?;
            if docking.attempts == 1 && line.is_some() {
                (docking.correction_mm, docking.correction_deg) = (mm, deg);
            }
            line
        }
        _ => None,
    };
    match &corrected {
        Some(line) => {
            runner.play(base, line)?;
            close(runner, setup, to, docking)?;
        }
        None if docking.attempts == 1 => runner.play(base, nominal)?,
        None => {
            // Nothing better to aim at than where the plan said.
            let line = straight_line(chain, setup.solver, step, &q_now, &(fk_now * expected));
            if let Ok(straight) = line {
                runner.play(base, &straight)?;
            }
        }
    }
    Ok(())
}

/// The looks after the first: each from where the foot stopped, the rest of the approach
/// corrected to what it sees and followed to the next stand-off (the socket after the last).
/// A line that cannot be followed ends the closing where the foot is: the capture check
/// judges it.
fn close(
    runner: &mut Runner<'_>,
    setup: &DockSetup<'_>,
    to: usize,
    docking: &mut Docking,
) -> Result<(), WalkError> {
    let DockSetup {
        cfg,
        chain,
        solver,
        base,
        ..
    } = *setup;
    let looks = cfg.capture.looks;
    for k in 1..looks {
        // The foot stopped where the look before put the socket this far below it.
        let expected =
            Isometry3::translation(0.0, 0.0, -stand_off(cfg.step.approach_m, k - 1, looks));
        let Some(seen) = look(runner, base, to, docking, ("closing", expected))? else {
            return Ok(());
        };
        let q_now = runner.sim.joint_positions().into_chain(base);
        let Ok(fk_now) = chain.fk(&q_now) else {
            return Ok(());
        };
        let stop = Isometry3::translation(0.0, 0.0, stand_off(cfg.step.approach_m, k, looks));
        runner.phase = "approach";
        match straight_line(chain, solver, &cfg.step, &q_now, &(fk_now * seen * stop)) {
            Ok(line) => runner.play(base, &line)?,
            Err(_) => return Ok(()),
        }
    }
    Ok(())
}

/// The landing error of the swing foot (the other of `base`) on socket `to` (mm, deg; the
/// orientation judged on what the arm's task controls) and whether the landing is within the
/// capture tolerance: as it is, or with the feet's cameras as the camera sees it (a look, which
/// fails the check when the tag is lost).
fn capture_check(
    runner: &mut Runner<'_>,
    cfg: &WalkConfig,
    base: Foot,
    to: usize,
    docking: &mut Docking,
) -> Result<(f64, f64, bool), WalkError> {
    let swing = base.other();
    let (foot, socket) = (runner.sim.foot_pose(swing), runner.sim.socket_pose(to));
    let (pos_mm, ang_deg) = (
        landing_error(&foot, &socket).0,
        orientation_error_deg(cfg.arm.task, &foot, &socket),
    );
    let judged = if runner.eyes.is_some() {
        let on = ("capture", Isometry3::identity());
        let Some(seen) = look(runner, base, to, docking, on)? else {
            return Ok((pos_mm, ang_deg, false));
        };
        let on = Isometry3::identity();
        (
            landing_error(&seen, &on).0,
            orientation_error_deg(cfg.arm.task, &seen, &on),
        )
    } else {
        (pos_mm, ang_deg)
    };
    Ok((pos_mm, ang_deg, within_capture(cfg, judged)))
}

/// Whether a landing error (mm, deg) is within the capture tolerance for the arm's task.
fn within_capture(cfg: &WalkConfig, (mm, deg): (f64, f64)) -> bool {
    let capture = &cfg.capture;
    let orientation_ok = match cfg.arm.task {
        ArmTask::Pose | ArmTask::PositionAxis => deg <= capture.orientation_rad.to_degrees(),
        ArmTask::Position => true,
    };
    mm <= capture.position_m * 1000.0 && orientation_ok
}

/// The approach corrected to `goal` (where the foot stops after this look: the socket as seen,
/// or the first stand-off off it along its axis; relative to the base foot's latch site), from
/// `q_now`: straight from here when the line can be followed; otherwise after a joint-space
/// move — clear of the station by the safety margins along its whole path — to an IK branch of
/// the pose `approach_m` out from `goal` from which it can (closest branch first). `None`: no
/// way found.
fn corrected_approach(
    runner: &mut Runner<'_>,
    setup: &DockSetup<'_>,
    q_now: &ChainJoints,
    goal: &Isometry3<f64>,
) -> Result<Option<CartesianLine>, WalkError> {
    let DockSetup {
        cfg,
        chain,
        solver,
        base,
        base_pose,
    } = *setup;
    let step = &cfg.step;
    if let Ok(line) = straight_line(chain, solver, step, q_now, goal) {
        return Ok(Some(line));
    }
    let pre = goal * Isometry3::translation(0.0, 0.0, step.approach_m);
    let Ok(branches) = solver.solve_all(chain, &pre, q_now, 8) else {
        return Ok(None);
    };
    let limits = joint_limits(step, chain.dof());
    for branch in branches.iter().take(4) {
        let Ok(line) = straight_line(chain, solver, step, &branch.q, goal) else {
            continue;
        };
        let Ok(mv) = PointToPoint::new(q_now, &branch.q, &limits, Profile::Trapezoid) else {
            continue;
        };
        if move_is_clear(runner, base, base_pose, &mv) {
            runner.play(base, &mv)?;
            return Ok(Some(line));
        }
    }
    Ok(None)
}

/// Whether a joint move (chain order) keeps the safety margins at every sample.
fn move_is_clear(
    runner: &mut Runner<'_>,
    base: Foot,
    base_pose: &Isometry3<f64>,
    mv: &dyn JointTrajectory,
) -> bool {
    let safety = runner.cfg().safety.clone();
    let mut probe = ClearanceProbe::new(&mut runner.sim, base, *base_pose);
    let n = (mv.duration() / safety.sample_dt_s).ceil().clamp(1.0, 1e6) as usize;
    (0..=n).all(|k| {
        let c = probe.at(&ChainJoints::new(
            mv.position(mv.duration() * k as f64 / n as f64),
        ));
        c.station >= safety.clearance_m && c.self_links >= safety.self_clearance_m
    })
}

/// Missed: back off along the foot's own axis to the approach distance.
fn back_off(runner: &mut Runner<'_>, setup: &DockSetup<'_>) -> Result<(), WalkError> {
    let DockSetup {
        cfg,
        chain,
        solver,
        base,
        ..
    } = *setup;
    let step = &cfg.step;
    let q_now = runner.sim.joint_positions().into_chain(base);
    let here = chain
        .fk(&q_now)
        .map_err(|e| plan_failed(runner, "back-off", e.to_string()))?;
    let back = here * Isometry3::translation(0.0, 0.0, step.approach_m);
    runner.phase = "back-off";
    let line =
        straight_line(chain, solver, step, &q_now, &back).map_err(|source| WalkError::Plan {
            index: runner.status.step,
            from: "the missed socket".into(),
            to: "the back-off pose".into(),
            source: Box::new(PlanError::Trajectory {
                phase: "back-off",
                source,
            }),
        })?;
    runner.play(base, &line)
}

fn plan_failed(runner: &Runner<'_>, what: &str, reason: String) -> WalkError {
    WalkError::Plan {
        index: runner.status.step,
        from: what.into(),
        to: "the socket".into(),
        source: Box::new(PlanError::Unusable { reason }),
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use rand::{Rng, SeedableRng};
    use stationarm_kinematics::trajectory::{JointTrajectory, PointToPoint, Profile};

    use super::{axis_angle, corrected_approach, landing_error, move_is_clear, DockSetup};
    use crate::exec::progress::Progress;
    use crate::exec::runner::Runner;
    use crate::model::{ChainJoints, Foot};
    use crate::planner::{joint_limits, straight_line, ClearanceProbe};
    use crate::sim::{Clearance, Sim};
    use crate::test_support::{shipped, shipped_config};

    /// The smallest clearances at the ends of `mv` and along it (foot A latched at `base`),
    /// sampled 50 times finer than the safety's sampling `dt`: the ground truth a check must
    /// agree with.
    fn along(sim: &mut Sim, base: Isometry3<f64>, mv: &PointToPoint, dt: f64) -> [Clearance; 2] {
        let mut probe = ClearanceProbe::new(sim, Foot::A, base);
        let at =
            |probe: &mut ClearanceProbe<'_>, t: f64| probe.at(&ChainJoints::new(mv.position(t)));
        let ends = at(&mut probe, 0.0).min_each(&at(&mut probe, mv.duration()));
        let n = ((mv.duration() / dt).ceil() as usize).max(1) * 50;
        let all = (0..=n).fold(ends, |c, k| {
            c.min_each(&at(&mut probe, mv.duration() * k as f64 / n as f64))
        });
        [ends, all]
    }

    /// The shipped model with foot A latched on s0 at home, and s0's pose.
    fn at_home() -> (Sim, Isometry3<f64>) {
        let mut sim = shipped();
        let s0 = sim.socket_index("s0").unwrap();
        sim.reset_home(Foot::A, s0).unwrap();
        let pose = sim.socket_pose(s0);
        (sim, pose)
    }

    /// `f` on a runner of the shipped model with foot A latched on s0 at home (s0's pose given
    /// to `f`) and the safety margins (station, own links; m).
    fn on_runner<R>(
        margins: (f64, f64),
        f: impl FnOnce(&mut Runner<'_>, &Isometry3<f64>) -> R,
    ) -> R {
        let mut cfg = shipped_config();
        (cfg.safety.clearance_m, cfg.safety.self_clearance_m) = margins;
        on_runner_with(&cfg, f)
    }

    /// `f` on a runner of `cfg` on the shipped model with foot A latched on s0 at home (s0's
    /// pose given to `f`).
    fn on_runner_with<R>(
        cfg: &crate::config::WalkConfig,
        f: impl FnOnce(&mut Runner<'_>, &Isometry3<f64>) -> R,
    ) -> R {
        let (sim, pose) = at_home();
        let mut quiet = |_: &crate::exec::ProgressEvent| {};
        let status = Progress {
            sim_time: 0.0,
            total_time: 0.0,
            frames: 0,
            step: 1,
            steps: 1,
        };
        let mut runner = Runner::new(sim, cfg, None, None, &mut quiet, status);
        f(&mut runner, &pose)
    }

    /// `move_is_clear` of `mv` for foot A latched on s0, with margins (station, own links; m).
    fn judged(mv: &PointToPoint, margins: (f64, f64)) -> bool {
        on_runner(margins, |runner, pose| {
            move_is_clear(runner, Foot::A, pose, mv)
        })
    }

    #[test]
    fn a_joint_move_is_clear_exactly_when_every_sample_of_it_keeps_both_margins() {
        let cfg = shipped_config();
        let dt = cfg.safety.sample_dt_s;
        let (mut sim, pose) = at_home();
        let home = sim.joint_positions().into_chain(Foot::A);
        let limits = joint_limits(&cfg.step, home.len());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let (mut free, mut blocked_inside) = (None, None);
        for _ in 0..400 {
            let goal: Vec<f64> = home.iter().map(|q| q + rng.gen_range(-1.5..1.5)).collect();
            let mv = PointToPoint::new(&home, &goal, &limits, Profile::Trapezoid).unwrap();
            let [ends, all] = along(&mut sim, pose, &mv, dt);
            let clear = |c: &Clearance| c.station > 0.01 && c.self_links > 0.01;
            if clear(&all) && free.is_none() {
                free = Some((mv, all));
            } else if clear(&ends) && all.station < 0.0 && blocked_inside.is_none() {
                blocked_inside = Some(mv);
            }
            if free.is_some() && blocked_inside.is_some() {
                break;
            }
        }
        let (free, c) = free.expect("a move clear all along");
        let blocked = blocked_inside.expect("a move through the station between clear ends");
        assert!(judged(&free, (0.005, 0.003)), "clear all along: {c:?}");
        assert!(
            !judged(&blocked, (0.005, 0.003)),
            "its ends are clear, its middle is not"
        );
        // Each margin judged on its own kind of distance, just above or below what the move has.
        let (s, l) = (c.station, c.self_links);
        assert!(!judged(&free, (s + 1e-3, 0.0)), "station margin above {s}");
        assert!(judged(&free, (s - 1e-3, 0.0)));
        assert!(!judged(&free, (0.0, l + 1e-3)), "links margin above {l}");
        assert!(judged(&free, (0.0, l - 1e-3)));
    }

    /// Joint vectors in chain order: a corrected line's start and end.
    type Ends = (Vec<f64>, Vec<f64>);

    /// `corrected_approach` from home (foot A latched on s0) to `goal`, with margins
    /// (station, own links; m): what it returned (the line's start and end, chain order) and
    /// where the arm's joints are afterwards.
    fn corrected(goal: &Isometry3<f64>, margins: (f64, f64)) -> (Option<Ends>, ChainJoints) {
        on_runner(margins, |runner, pose| {
            let chain = runner.sim.arm().chain(Foot::A).clone();
            let home = runner.sim.joint_positions().into_chain(Foot::A);
            let cfg = runner.cfg().clone();
            let solver = cfg.solver();
            let setup = DockSetup {
                cfg: &cfg,
                chain: &chain,
                solver: &solver,
                base: Foot::A,
                base_pose: pose,
            };
            let line = corrected_approach(runner, &setup, &home, goal)
                .unwrap()
                .map(|l| (l.position(0.0), l.end().to_vec()));
            (line, runner.sim.joint_positions().into_chain(Foot::A))
        })
    }

    #[test]
    fn a_correction_the_arm_cannot_follow_straight_is_reached_from_another_ik_branch() {
        let cfg = shipped_config();
        let (step, solver) = (&cfg.step, cfg.solver());
        let (sim, _) = at_home();
        let chain = sim.arm().chain(Foot::A).clone();
        let home = sim.joint_positions().into_chain(Foot::A);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        // A goal (as a corrected socket, its pre-approach pose `approach_m` out along its
        // axis) that no straight line from home reaches, but one from another branch does.
        let found = (0..3000).find_map(|_| {
            let q: Vec<f64> = home.iter().map(|v| v + rng.gen_range(-1.5..1.5)).collect();
            let pre = chain.fk(&q).ok()?;
            let goal = pre * Translation3::new(0.0, 0.0, -step.approach_m);
            if straight_line(&chain, &solver, step, &home, &goal).is_ok() {
                return None;
            }
            let (line, after) = corrected(&goal, (0.005, 0.003));
            line.map(|l| (goal, l, after))
        });
        let (goal, (start, end), after) = found.expect("a correction reached by the fallback");
        // The arm was moved to the branch the line starts from, far from home ...
        let gap = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        assert!(
            gap(&start, &home) > 0.1,
            "the line starts at another branch"
        );
        assert!(
            gap(&after, &start) < 0.02,
            "the arm is at the line's start: {after:?} {start:?}"
        );
        // ... the corrected pre-approach pose, `approach_m` out along the goal's axis, and the
        // line ends at the goal.
        let pre = goal * Translation3::new(0.0, 0.0, step.approach_m);
        for (q, pose) in [(&start, pre), (&end, goal)] {
            let (mm, deg) = landing_error(&chain.fk(q).unwrap(), &pose);
            assert!(mm < 1e-3 && deg < 1e-4, "{mm} mm {deg} deg");
        }
        // With margins no move keeps, the same correction finds no way and the arm stays.
        let (none, stayed) = corrected(&goal, (10.0, 10.0));
        assert!(none.is_none());
        assert!(
            gap(&stayed, &home) < 1e-9,
            "the arm did not move: {stayed:?}"
        );
    }

    #[test]
    fn the_axis_angle_ignores_a_turn_about_the_axis_and_measures_a_tilt() {
        let socket = Isometry3::from_parts(
            Translation3::new(0.1, 0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0),
        );
        let turned = socket * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.2);
        assert!(axis_angle(&turned, &socket) < 1e-7);
        for tilt in [0.01, 0.5, 3.0] {
            let tilted = turned * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt);
            assert!((axis_angle(&tilted, &socket) - tilt).abs() < 1e-9, "{tilt}");
        }
        // Upside down: the full half turn, not NaN from a dot product a hair past -1.
        let flipped =
            socket * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
        assert!((axis_angle(&flipped, &socket) - std::f64::consts::PI).abs() < 1e-7);
        // The full landing error sees the turn the axis angle leaves free.
        let (mm, deg) = landing_error(&turned, &socket);
        assert!(
            mm < 1e-9 && (deg - 1.2f64.to_degrees()).abs() < 1e-9,
            "{mm} {deg}"
        );
    }

    #[test]
    fn a_look_sees_the_last_camera_frame_its_latency_ago() {
        // Frames at 10 Hz, 30 ms late: at t = 0.423 s a look sees the state of t = 0.37 s.
        let mut cfg = shipped_config();
        cfg.capture.sensing = crate::config::Sensing::Camera;
        (cfg.capture.camera_hz, cfg.capture.camera_latency_s) = (Some(10.0), 0.03);
        let state_at = |t: f64, cfg: &crate::config::WalkConfig| {
            on_runner_with(cfg, |runner, _| {
                runner.eyes = Some(
                    crate::sensing::FootView::new(runner.sim.model(), runner.sim.station(), 32, 24)
                        .unwrap(),
                );
                let home = runner.sim.joint_positions().into_chain(Foot::A);
                let mut goal = home.to_vec();
                goal[0] += 0.5;
                let limits = joint_limits(&cfg.step, home.len());
                let mv = PointToPoint::new(&home, &goal, &limits, Profile::Trapezoid).unwrap();
                let n = (t / runner.sim.timestep()).round() as usize;
                for k in 1..=n {
                    let q = ChainJoints::new(mv.position(k as f64 * runner.sim.timestep()));
                    runner
                        .advance(&q.into_model(Foot::A), crate::exec::runner::Command::Hold)
                        .unwrap();
                }
                (runner.sim.qpos().to_vec(), runner.seen_qpos())
            })
        };
        let (now, seen) = state_at(0.423, &cfg);
        let (then, _) = state_at(0.37, &cfg);
        assert_ne!(now, then, "the arm moved");
        assert_eq!(seen, then);
    }
}
