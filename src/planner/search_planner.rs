//! The shipped planner: candidate steps — the pre-approach pose's IK branches (closest to the
//! current configuration first) × the via heights of the guide arc — each checked for
//! clearance along its whole path in MuJoCo's probe; per branch the first via height that
//! clears is kept, and among branches the least joint travel wins (a far branch can clear the
//! hull yet swing the arm wide). Where the guide arc clears for no branch, a transfer is
//! searched in joint space (`joint_space_transfer.rs`). For a route search that backtracks,
//! [`StepPlanner::plan_alternatives`] gives every landing: each branch's best step, through the
//! joint-space search where its guide arc is blocked, and straight joint-space transfers to the
//! points along each branch's self-motion and to docked configurations solved from random
//! seeds. A re-plan from a measured state tries the hinted branch and transfer first.

use stationarm_kinematics::IkSolution;

use super::clearance_probe::ClearanceProbe;
use super::joint_space_transfer::{
    add_random_goals, goals, plan_joint_space, replan_path, straight_to_each,
};
use super::planned_step::PlannedStep;
use super::rrt_connect::distance;
use super::step_geometry::{
    assemble, limit_violation, plan_approach, plan_lift, pre_approach_pose, Lift, StepPieces,
};
use super::step_planner::StepPlanner;
use super::step_query::StepQuery;
use super::PlanError;

/// Candidate search over IK branches and via heights, checked for clearance.
#[derive(Debug, Clone, Copy, Default)]
pub struct SearchPlanner;

/// What became of one candidate step.
enum Candidate {
    /// It clears the margins all along: the step and its joint travel, rad.
    Clear {
        /// The step.
        step: PlannedStep,
        /// Its joint travel (sum over joints of |Δq|), rad.
        travel: f64,
    },
    /// It was planned but does not clear: by how much it missed (m, negative; `f64::MIN` for a
    /// path that leaves the joint limits) and why.
    Miss {
        /// The slack of the worse margin, m.
        by: f64,
        /// The error it would be refused with.
        error: PlanError,
    },
    /// It cannot be planned.
    Unplannable(PlanError),
}

/// What the search found so far: the clear steps with their joint travel, the closest miss,
/// the last planning error — what the search answers, in that order of preference.
#[derive(Default)]
struct Best {
    clear: Vec<(PlannedStep, f64)>,
    closest_miss: Option<(f64, PlanError)>,
    last_err: Option<PlanError>,
    /// What blocked each candidate tried, in the order tried: for the refusal.
    blocked: Vec<String>,
}

impl Best {
    /// The least joint travel of a clear step so far, rad.
    fn least_travel(&self) -> Option<f64> {
        self.clear.iter().map(|(_, t)| *t).reduce(f64::min)
    }

    /// Whether a branch whose joint travel is at least `bound` (rad) cannot beat the step
    /// chosen so far.
    fn beats(&self, bound: f64) -> bool {
        self.least_travel().is_some_and(|travel| bound >= travel)
    }

    /// Takes `candidate` into account; `true` when it cleared (the branch's later via heights
    /// need not be tried). What blocked a candidate that did not clear is offered to `blocker`.
    fn offer(&mut self, candidate: Candidate, blocker: &mut Blocker) -> bool {
        match candidate {
            Candidate::Clear { step, travel } => {
                self.clear.push((step, travel));
                true
            }
            Candidate::Miss { by, error } => {
                blocker.offer(by, &error);
                if self.closest_miss.as_ref().is_none_or(|(c, _)| by > *c) {
                    self.closest_miss = Some((by, error));
                }
                false
            }
            Candidate::Unplannable(e) => {
                blocker.offer(f64::NEG_INFINITY, &e);
                self.last_err = Some(e);
                false
            }
        }
    }

    /// Records what blocked the candidates of `blocker`, if any did.
    fn note(&mut self, blocker: Blocker) {
        if let Some((_, why)) = blocker.closest {
            self.blocked.push(format!("{}: {why}", blocker.label));
        }
    }

    /// The clear steps, least travel first (ties: the first found) and one per landing, or
    /// why there is none (`margin_m`: the station clearance, for the error when nothing was
    /// even tried).
    fn into_steps(self, margin_m: f64) -> Result<Vec<PlannedStep>, PlanError> {
        if self.clear.is_empty() {
            let closest = self
                .closest_miss
                .map(|(_, e)| e)
                .or(self.last_err)
                .unwrap_or(PlanError::NoClearPath {
                    clearance_mm: f64::NAN,
                    margin_mm: 1000.0 * margin_m,
                    between: "no via height configured".into(),
                    phase: "transfer",
                });
            return Err(match self.blocked.is_empty() {
                true => closest,
                false => PlanError::Blocked {
                    closest: Box::new(closest),
                    candidates: self.blocked,
                },
            });
        }
        let mut clear = self.clear;
        clear.sort_by(|a, b| a.1.total_cmp(&b.1));
        let mut out: Vec<PlannedStep> = Vec::new();
        for (step, _) in clear {
            if out.iter().all(|o| !same_landing(o, &step)) {
                out.push(step);
            }
        }
        Ok(out)
    }
}

/// What blocked a group of candidates (a branch's guide arc, a joint-space search): the
/// closest miss among them, briefly.
struct Blocker {
    /// Which candidates: `branch 2, guide arc`.
    label: String,
    /// The slack of the closest miss (m; `-inf` for one that could not be planned) and what
    /// blocked it.
    closest: Option<(f64, String)>,
}

impl Blocker {
    fn new(label: String) -> Self {
        Self {
            label,
            closest: None,
        }
    }

    fn offer(&mut self, by: f64, error: &PlanError) {
        if self.closest.as_ref().is_none_or(|(c, _)| by > *c) {
            self.closest = Some((by, error.brief()));
        }
    }
}

/// Joint-space distance between two steps' landings, rad.
fn landing_distance(a: &PlannedStep, b: &PlannedStep) -> f64 {
    distance(&a.q_goal, &b.q_goal)
}

/// Whether two steps land in the same configuration (to 1e-3 rad).
fn same_landing(a: &PlannedStep, b: &PlannedStep) -> bool {
    landing_distance(a, b) < 1e-3
}

/// A re-planned step landing within this of the hinted step's landing (rad) keeps its landing.
const NEAR_LANDING: f64 = 0.05;

/// How much a search looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// The least-travel step over the guide arc only, no joint-space search: the planner
    /// before the clutter search, kept for comparisons ([`GuideArcPlanner`]).
    GuideArcOnly,
    /// The step of least joint travel: branches that cannot beat it are skipped, and the
    /// joint-space search runs only when the guide arc clears for no branch.
    Best,
    /// Every landing: each branch's best step, through the joint-space search for the
    /// branches the guide arc does not clear.
    All,
}

impl StepPlanner for SearchPlanner {
    fn name(&self) -> &str {
        "search"
    }

    fn plan_step(
        &self,
        query: &StepQuery<'_>,
        probe: &mut ClearanceProbe<'_>,
    ) -> Result<PlannedStep, PlanError> {
        let Some(hint) = query.hint else {
            let mut steps = search(query, probe, Mode::Best)?;
            return Ok(steps.swap_remove(0));
        };
        if let Some(step) = hinted(query, probe, hint) {
            return Ok(step);
        }
        // The hinted step no longer clears: the landing nearest the hinted one, so that a
        // route planned to look ahead keeps its landings where it can.
        let mut steps = search(query, probe, Mode::Best)?;
        if landing_distance(&steps[0], hint) > NEAR_LANDING {
            let all = search(query, probe, Mode::All).unwrap_or_default();
            let nearest = all
                .into_iter()
                .min_by(|a, b| landing_distance(a, hint).total_cmp(&landing_distance(b, hint)));
            if let Some(step) = nearest {
                return Ok(step);
            }
        }
        Ok(steps.swap_remove(0))
    }

    fn plan_alternatives(
        &self,
        query: &StepQuery<'_>,
        probe: &mut ClearanceProbe<'_>,
    ) -> Vec<PlannedStep> {
        search(query, probe, Mode::All).unwrap_or_default()
    }
}

/// The guide arc alone, greedy: the shipped planner without its joint-space search and with no
/// other landings to offer, so a route never backtracks over its steps. The planner as it was
/// before clutter planning, for benchmarks and comparisons (`bench --only clutter`).
#[derive(Debug, Clone, Copy, Default)]
pub struct GuideArcPlanner;

impl StepPlanner for GuideArcPlanner {
    fn name(&self) -> &str {
        "guide-arc"
    }

    fn plan_step(
        &self,
        query: &StepQuery<'_>,
        probe: &mut ClearanceProbe<'_>,
    ) -> Result<PlannedStep, PlanError> {
        if let Some(step) = query.hint.and_then(|hint| hinted(query, probe, hint)) {
            return Ok(step);
        }
        let mut steps = search(query, probe, Mode::GuideArcOnly)?;
        Ok(steps.swap_remove(0))
    }
}

/// The hinted step again from the arm's state: the hinted branch tracked to the measured state,
/// with the hinted guide arc or joint-space path, when that still clears.
fn hinted(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    hint: &PlannedStep,
) -> Option<PlannedStep> {
    let pre = pre_approach_pose(&query.base_pose, &query.target, query.step.approach_m);
    let sol = query
        .solver
        .track(query.chain, &pre, &hint.pre_approach_q)
        .ok()?;
    let lift = plan_lift(query).ok()?;
    if !hint.transfer_path.is_empty() {
        return replan_path(query, probe, &lift, hint, &sol.q);
    }
    let approach = plan_approach(query, &sol.q).ok()?;
    let pieces = StepPieces {
        lift: &lift,
        q_pre: &sol.q,
        approach: &approach,
        via_height_m: hint.via_height_m,
    };
    match candidate(query, probe, &pieces) {
        Candidate::Clear { step, .. } => Some(step),
        _ => None,
    }
}

/// The search: the clear steps it finds, least travel first, or why there is none.
fn search(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    mode: Mode,
) -> Result<Vec<PlannedStep>, PlanError> {
    let pre = pre_approach_pose(&query.base_pose, &query.target, query.step.approach_m);
    let branches = query
        .solver
        .solve_all(query.chain, &pre, &query.q, query.safety.ik_candidates * 3)
        .map_err(|source| PlanError::Unreachable {
            waypoint: "pre-approach",
            source,
        })?;
    // The lift-off is the same for every candidate, the approach for every via height of a
    // branch: each is planned once.
    let lift = plan_lift(query)?;
    let mut best = Best::default();
    let mut unclear = Vec::new();
    for (i, branch) in branches.iter().take(query.safety.ik_candidates).enumerate() {
        // The path passes through this branch's pre-approach configuration, so its joint travel
        // is at least the L1 distance there: a branch that cannot beat the best clear step so
        // far is skipped without planning it.
        let bound: f64 = branch
            .q
            .iter()
            .zip(&query.q)
            .map(|(a, b)| (a - b).abs())
            .sum();
        if mode != Mode::All && best.beats(bound) {
            continue;
        }
        if !guide_arc(query, probe, (&lift, &branch.q, i), &mut best) {
            unclear.push((i, branch.clone()));
        }
    }
    let wanted = match mode {
        Mode::GuideArcOnly => false,
        Mode::Best => best.clear.is_empty(),
        Mode::All => !unclear.is_empty(),
    };
    if mode == Mode::All {
        let all = &branches[..branches.len().min(query.safety.ik_candidates)];
        straight_landings(query, probe, (&lift, all), &mut best);
    }
    if wanted {
        joint_space(query, probe, (&lift, mode), unclear, &mut best);
    }
    best.into_steps(query.safety.clearance_m)
}

/// Other landings, offered to `best`: straight in joint space from `lift`'s end to each of
/// `branches`, the points along its self-motion and docked configurations solved from random
/// seeds.
fn straight_landings(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    (lift, branches): (&Lift, &[IkSolution]),
    best: &mut Best,
) {
    let mut goals = goals(query, probe, branches);
    add_random_goals(query, probe, &mut goals);
    let mut blocker = Blocker::new("straight joint-space transfers".into());
    for step in straight_to_each(query, probe, lift, &goals) {
        best.offer(checked(query, probe, step), &mut blocker);
    }
    best.note(blocker);
}

/// The joint-space transfers toward the `unclear` branches (those whose guide arc is blocked),
/// offered to `best`: one search toward all of them for the first choice; for the other
/// landings, one per branch, so that each blocked branch offers its own (the first goal a
/// search toward all of them reaches is often the same, whatever the next step needs).
fn joint_space(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    (lift, mode): (&Lift, Mode),
    unclear: Vec<(usize, IkSolution)>,
    best: &mut Best,
) {
    let groups: Vec<Vec<(usize, IkSolution)>> = match mode {
        Mode::All => unclear.into_iter().map(|b| vec![b]).collect(),
        _ => vec![unclear],
    };
    for group in groups {
        let names: Vec<String> = group.iter().map(|(i, _)| (i + 1).to_string()).collect();
        let plural = if names.len() == 1 { "" } else { "es" };
        let mut blocker = Blocker::new(format!(
            "joint space toward branch{plural} {}",
            names.join(", ")
        ));
        let group: Vec<IkSolution> = group.into_iter().map(|(_, b)| b).collect();
        let goals = goals(query, probe, &group);
        match plan_joint_space(query, probe, lift, &goals) {
            Ok(step) => {
                best.offer(checked(query, probe, step), &mut blocker);
            }
            Err(e) => {
                blocker.offer(f64::NEG_INFINITY, &e);
                if best.closest_miss.is_none() {
                    best.last_err = Some(e);
                }
            }
        }
        best.note(blocker);
    }
}

/// The guide-arc candidates of one branch (`lift`, the branch's pre-approach configuration and
/// its index), in the order of the via heights, offered to `best` until one clears; whether one
/// did.
fn guide_arc(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    (lift, q_pre, branch): (&Lift, &[f64], usize),
    best: &mut Best,
) -> bool {
    let mut blocker = Blocker::new(format!("branch {}, guide arc", branch + 1));
    let cleared = match plan_approach(query, q_pre) {
        Ok(approach) => query.safety.via_heights_m.iter().any(|&via_height_m| {
            let pieces = StepPieces {
                lift,
                q_pre,
                approach: &approach,
                via_height_m,
            };
            best.offer(candidate(query, probe, &pieces), &mut blocker)
        }),
        Err(e) => best.offer(Candidate::Unplannable(e), &mut blocker),
    };
    if !cleared {
        best.note(blocker);
    }
    cleared
}

/// One candidate: through the branch's `pieces`.
fn candidate(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    pieces: &StepPieces<'_>,
) -> Candidate {
    match assemble(query, pieces) {
        Ok(plan) => checked(query, probe, plan),
        Err(e) => Candidate::Unplannable(e),
    }
}

/// What the executor's checks make of `plan`: within the joint limits, and clear of the
/// margins at every sample.
fn checked(query: &StepQuery<'_>, probe: &mut ClearanceProbe<'_>, plan: PlannedStep) -> Candidate {
    if let Some((phase, joint, t)) = limit_violation(&plan, query.chain, query.safety.sample_dt_s) {
        // Below every clearance miss: a path that leaves the limits cannot be run at all.
        let error = PlanError::Unusable {
            reason: format!("joint `{joint}` leaves its limits {t:.2} s into the {phase} phase"),
        };
        return Candidate::Miss {
            by: f64::MIN,
            error,
        };
    }
    let margins = (query.safety.clearance_m, query.safety.self_clearance_m);
    let (clearance, phase) = match probe.clears(&plan, &query.q, query.safety.sample_dt_s, margins)
    {
        Ok((_, travel)) => return Candidate::Clear { step: plan, travel },
        // The first sample found below a margin: the path comes at least this close.
        Err(blocked) => blocked,
    };
    let station_slack = clearance.station - query.safety.clearance_m;
    let self_slack = clearance.self_links - query.safety.self_clearance_m;
    let (pair, margin) = if station_slack <= self_slack {
        (clearance.station_pair, query.safety.clearance_m)
    } else {
        (clearance.self_pair, query.safety.self_clearance_m)
    };
    let error = PlanError::NoClearPath {
        clearance_mm: 1000.0 * clearance.min(),
        margin_mm: 1000.0 * margin,
        between: format!(
            "{} and {}",
            probe.geom_name(pair.0),
            probe.geom_name(pair.1)
        ),
        phase,
    };
    Candidate::Miss {
        by: station_slack.min(self_slack),
        error,
    }
}
