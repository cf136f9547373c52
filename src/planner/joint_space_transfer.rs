//! Transfers the guide arc cannot clear: a path in joint space from the lift-off end to a
//! pre-approach configuration, straight where a straight segment is clear, else found by
//! RRT-Connect toward every goal at once, shortcut, and run as a polyline that stops at each
//! corner (so the arm follows exactly the segments that were checked).
//!
//! The goals are the pre-approach pose's IK branches and, for each, points further along its
//! self-motion (the solution closest to a seed with the first or last joint turned), and
//! docked configurations along its self-motion backed out along the socket's axis, each kept
//! only when its approach line can be planned and clears the margins. For other landings, the
//! straight transfers also aim at docked configurations solved from seeded random starts and
//! backed out the same way ([`add_random_goals`]). Every segment is checked soundly
//! (`segment_check.rs`), not sampled.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::IkSolution;

use super::clearance_probe::ClearanceProbe;
use super::planned_step::PlannedStep;
use super::rrt_connect::{distance, rrt_connect, RrtSettings};
use super::segment_check::SegmentCheck;
use super::step_geometry::{assemble_path, plan_approach, pre_approach_pose, straight_line, Lift};
use super::step_query::StepQuery;
use super::PlanError;
use crate::model::ChainJoints;

/// Longest edge of the search tree, rad.
const STEP_RAD: f64 = 0.2;
/// Most nodes of the search trees together: the search's budget, in work.
const MAX_NODES: usize = 1500;
/// Shortcut attempts on a path found.
const SHORTCUT_TRIES: usize = 80;
/// Docked configurations solved from random seeds, per goal search.
const RANDOM_DOCKED: usize = 24;
/// Mixed into the query's seed for those, so they are not the search tree's draws.
const RANDOM_DOCKED_SALT: u64 = 0x646f_636b_6564;
/// How far along each branch's self-motion the extra goals lie: the seed's first or last joint
/// turned by these, rad.
const SELF_MOTION_OFFSETS: [f64; 8] = [-1.5, -1.0, -0.5, -0.25, 0.25, 0.5, 1.0, 1.5];

/// A pre-approach configuration whose approach clears, and that approach.
pub(super) struct Goal {
    q: Vec<f64>,
    approach: stationarm_kinematics::trajectory::CartesianLine,
}

/// The goals of `query` from `branches` (the pre-approach pose's IK solutions, closest first):
/// each branch and the points along its self-motion, those whose approach clears.
pub(super) fn goals(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    branches: &[IkSolution],
) -> Vec<Goal> {
    let pre = pre_approach_pose(&query.base_pose, &query.target, query.step.approach_m);
    let mut candidates: Vec<Vec<f64>> = Vec::new();
    for branch in branches {
        candidates.push(branch.q.clone());
        for seed in self_motion_seeds(&branch.q) {
            if let Ok(sol) = query.solver.solve(query.chain, &pre, &seed) {
                candidates.push(sol.q);
            }
        }
    }
    let seeds = branches.iter().flat_map(|b| self_motion_seeds(&b.q));
    candidates.extend(backed_out(query, seeds));
    let mut out = Vec::new();
    keep_clear(query, probe, candidates, &mut out);
    out
}

/// Goals found from docked configurations solved from random seeds (the query's seed), backed
/// out along the socket's axis: landings anywhere on the docked pose's self-motion, also on
/// the parts of it that no branch's closest configuration lies near. Those not already in
/// `goals` are added.
pub(super) fn add_random_goals(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    goals: &mut Vec<Goal>,
) {
    let candidates = backed_out(query, random_seeds(query));
    keep_clear(query, probe, candidates, goals);
}

/// Adds to `out` each of `candidates` (pre-approach configurations) not already there whose
/// approach can be planned and clears.
fn keep_clear(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    candidates: Vec<Vec<f64>>,
    out: &mut Vec<Goal>,
) {
    for q in candidates {
        if out.iter().any(|g| distance(&g.q, &q) < 1e-3) {
            continue;
        }
        let Ok(approach) = plan_approach(query, &q) else {
            continue;
        };
        if approach_clears(query, probe, &q, &approach) {
            out.push(Goal { q, approach });
        }
    }
}

/// Pre-approach configurations found from the docked end: the docked pose solved from each of
/// `seeds` (e.g. a branch with its first or last joint turned), each backed out straight along the socket's axis to the pre-approach pose. An
/// approach tracked down from a pre-approach configuration can slide along the self-motion
/// onto a joint limit; one tracked again from these starts where a docked configuration's
/// line ended, so it tends to land near that configuration rather than on the limit (the
/// approach is tracked and checked anew, like every goal's).
fn backed_out(query: &StepQuery<'_>, seeds: impl Iterator<Item = Vec<f64>>) -> Vec<Vec<f64>> {
    let docked = query.base_pose.inverse() * query.target;
    let pre = pre_approach_pose(&query.base_pose, &query.target, query.step.approach_m);
    let mut out = Vec::new();
    for seed in seeds {
        let Ok(dock) = query.solver.solve(query.chain, &docked, &seed) else {
            continue;
        };
        let back = straight_line(query.chain, query.solver, query.step, &dock.q, &pre);
        if let Ok(line) = back {
            out.push(line.end().to_vec());
        }
    }
    out
}

/// Seeds drawn uniformly within the joint limits (a turn either way of the start where a
/// joint has none), from the query's seed: docked configurations anywhere on the pose's
/// self-motion, also on the parts of it that no branch's closest point lies near.
fn random_seeds(query: &StepQuery<'_>) -> impl Iterator<Item = Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed(query, &query.q) ^ RANDOM_DOCKED_SALT);
    let bounds: Vec<(f64, f64)> = search_bounds(query, &query.q);
    (0..RANDOM_DOCKED).map(move |_| {
        bounds
            .iter()
            .map(|&(lo, hi)| rng.gen_range(lo..=hi))
            .collect()
    })
}

/// Seeds further along the self-motion of the branch at `q`: `q` with its first, then its
/// last joint turned by each of [`SELF_MOTION_OFFSETS`].
fn self_motion_seeds(q: &[f64]) -> impl Iterator<Item = Vec<f64>> + '_ {
    [0, q.len() - 1].into_iter().flat_map(move |joint| {
        SELF_MOTION_OFFSETS.into_iter().map(move |offset| {
            let mut seed = q.to_vec();
            seed[joint] += offset;
            seed
        })
    })
}

/// Whether the approach from `q` keeps the margins at every sample the executor looks at.
fn approach_clears(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    q: &[f64],
    approach: &stationarm_kinematics::trajectory::CartesianLine,
) -> bool {
    let only = PlannedStep {
        phases: vec![super::planned_step::Phase {
            name: "approach",
            trajectory: Box::new(approach.clone()),
        }],
        q_goal: ChainJoints::new(approach.end()),
        pre_approach_q: ChainJoints::new(q),
        via_height_m: 0.0,
        transfer_path: Vec::new(),
    };
    let margins = (query.safety.clearance_m, query.safety.self_clearance_m);
    probe
        .clears(
            &only,
            &ChainJoints::new(q),
            query.safety.sample_dt_s,
            margins,
        )
        .is_ok()
}

/// The seed of a query's search: the solver's seed mixed with the start configuration, so the
/// same query searches the same way and another explores differently.
fn seed(query: &StepQuery<'_>, start: &[f64]) -> u64 {
    // FNV-1a over the bits.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ query.solver.options.seed;
    for v in start {
        for byte in v.to_bits().to_le_bytes() {
            h ^= u64::from(byte);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// Each joint's range for the search: its limits, or a turn either way of `start` where it has
/// none.
fn search_bounds(query: &StepQuery<'_>, start: &[f64]) -> Vec<(f64, f64)> {
    let turn = std::f64::consts::PI;
    query
        .chain
        .joints()
        .iter()
        .zip(start)
        .map(|(j, &s)| {
            let (lo, hi) = j.limits;
            let lo = if lo.is_finite() { lo } else { s - turn };
            let hi = if hi.is_finite() { hi } else { s + turn };
            // A start beyond a one-sided limit by more than a turn still gives a range.
            (lo.min(hi), lo.max(hi))
        })
        .collect()
}

/// A clear joint-space path from `start` (the lift-off end) to one of `goals`: straight to the
/// first goal that a clear segment reaches, else RRT-Connect's; its goal's index with it.
fn path(
    query: &StepQuery<'_>,
    check: &mut SegmentCheck<'_, '_>,
    start: &[f64],
    goals: &[Goal],
) -> Option<(Vec<Vec<f64>>, usize)> {
    if !check.point(start) {
        return None;
    }
    for (k, g) in goals.iter().enumerate() {
        if check.segment(start, &g.q) {
            return Some((vec![start.to_vec(), g.q.clone()], k));
        }
    }
    let bounds = search_bounds(query, start);
    let settings = RrtSettings {
        step_rad: STEP_RAD,
        max_nodes: MAX_NODES,
        shortcut_tries: SHORTCUT_TRIES,
        seed: seed(query, start),
    };
    let targets: Vec<Vec<f64>> = goals.iter().map(|g| g.q.clone()).collect();
    let mut free = |a: &[f64], b: &[f64]| check.segment(a, b);
    let found = rrt_connect(start, &targets, &bounds, &mut free, &settings)?;
    let end = found.last()?;
    let k = targets.iter().position(|t| t == end)?;
    Some((found, k))
}

/// The steps of `query` straight in joint space from `lift`'s end to each of `goals` whose
/// segment is clear: one landing each, for a route search that looks for other landings.
pub(super) fn straight_to_each(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    lift: &Lift,
    goals: &[Goal],
) -> Vec<PlannedStep> {
    let extent = probe.sim().arm_extent();
    let margins = (query.safety.clearance_m, query.safety.self_clearance_m);
    let mut check = SegmentCheck::new(probe, extent, margins);
    let start = lift.end();
    if !check.point(start) {
        return Vec::new();
    }
    goals
        .iter()
        .filter(|g| check.segment(start, &g.q))
        .filter_map(|g| {
            assemble_path(query, lift, &[start.to_vec(), g.q.clone()], &g.approach).ok()
        })
        .collect()
}

/// The step of `query` through `lift` and a joint-space transfer to one of `goals`, or why
/// there is none.
pub(super) fn plan_joint_space(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    lift: &Lift,
    goals: &[Goal],
) -> Result<PlannedStep, PlanError> {
    let extent = probe.sim().arm_extent();
    let margins = (query.safety.clearance_m, query.safety.self_clearance_m);
    let mut check = SegmentCheck::new(probe, extent, margins);
    let Some((waypoints, k)) = path(query, &mut check, lift.end(), goals) else {
        return Err(PlanError::NoJointSpacePath {
            goals: goals.len(),
            segments: check.segments,
        });
    };
    assemble_path(query, lift, &waypoints, &goals[k].approach)
}

/// A joint-space step planned before (`hint`), again from where the arm is now: its path with
/// the first waypoint moved to this lift-off's end and the last to `q_pre` (the hinted branch
/// tracked to the measured state), when every segment is still clear.
pub(super) fn replan_path(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    lift: &Lift,
    hint: &PlannedStep,
    q_pre: &[f64],
) -> Option<PlannedStep> {
    let n = hint.transfer_path.len();
    if n < 2 {
        return None;
    }
    let mut waypoints: Vec<Vec<f64>> = hint.transfer_path.iter().map(|q| q.to_vec()).collect();
    waypoints[0] = lift.end().to_vec();
    waypoints[n - 1] = q_pre.to_vec();
    let approach = plan_approach(query, q_pre).ok()?;
    let extent = probe.sim().arm_extent();
    let margins = (query.safety.clearance_m, query.safety.self_clearance_m);
    let mut check = SegmentCheck::new(probe, extent, margins);
    let clear = waypoints.windows(2).all(|w| check.segment(&w[0], &w[1]));
    if !clear || !approach_clears(query, probe, q_pre, &approach) {
        return None;
    }
    assemble_path(query, lift, &waypoints, &approach).ok()
}
