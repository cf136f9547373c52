//! The shipped planner: candidate steps — the pre-approach pose's IK branches (closest to the
//! current configuration first) × the via heights — each checked for clearance along its whole
//! path in MuJoCo's probe; per branch the first via height that clears is kept, and among
//! branches the least joint travel wins (a far branch can clear the hull yet swing the arm
//! wide). A re-plan from a measured state tries the hinted branch and via height first.

use super::clearance_probe::ClearanceProbe;
use super::planned_step::PlannedStep;
use super::step_geometry::{
    assemble, limit_violation, plan_approach, plan_lift, pre_approach_pose, StepPieces,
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

/// The search's best so far: the clear step of least travel, the closest miss, the last
/// planning error — what the search answers, in that order of preference.
#[derive(Default)]
struct Best {
    chosen: Option<(PlannedStep, f64)>,
    closest_miss: Option<(f64, PlanError)>,
    last_err: Option<PlanError>,
}

impl Best {
    /// Whether a branch whose joint travel is at least `bound` (rad) cannot beat the step
    /// chosen so far.
    fn beats(&self, bound: f64) -> bool {
        self.chosen
            .as_ref()
            .is_some_and(|(_, travel)| bound >= *travel)
    }

    /// Takes `candidate` into account; `true` when it cleared (the branch's later via heights
    /// need not be tried).
    fn offer(&mut self, candidate: Candidate) -> bool {
        match candidate {
            Candidate::Clear { step, travel } => {
                if self.chosen.as_ref().is_none_or(|(_, t)| travel < *t) {
                    self.chosen = Some((step, travel));
                }
                true
            }
            Candidate::Miss { by, error } => {
                if self.closest_miss.as_ref().is_none_or(|(c, _)| by > *c) {
                    self.closest_miss = Some((by, error));
                }
                false
            }
            Candidate::Unplannable(e) => {
                self.last_err = Some(e);
                false
            }
        }
    }

    /// The chosen step, or why there is none (`margin_m`: the station clearance, for the
    /// error when nothing was even tried).
    fn into_step(self, margin_m: f64) -> Result<PlannedStep, PlanError> {
        match self.chosen {
            Some((step, _)) => Ok(step),
            None => Err(self
                .closest_miss
                .map(|(_, e)| e)
                .or(self.last_err)
                .unwrap_or(PlanError::NoClearPath {
                    clearance_mm: f64::NAN,
                    margin_mm: 1000.0 * margin_m,
                    between: "no via height configured".into(),
                })),
        }
    }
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
        if let Some(hint) = query.hint {
            let pre = pre_approach_pose(&query.base_pose, &query.target, query.step.approach_m);
            if let Ok(sol) = query.solver.track(query.chain, &pre, &hint.pre_approach_q) {
                let geometry = plan_lift(query).and_then(|lift| {
                    let approach = plan_approach(query, &sol.q)?;
                    Ok((lift, approach))
                });
                if let Ok((lift, approach)) = geometry {
                    let pieces = StepPieces {
                        lift: &lift,
                        q_pre: &sol.q,
                        approach: &approach,
                        via_height_m: hint.via_height_m,
                    };
                    if let Candidate::Clear { step, .. } = candidate(query, probe, &pieces) {
                        return Ok(step);
                    }
                }
            }
        }
        search(query, probe)
    }
}

/// The full search.
fn search(query: &StepQuery<'_>, probe: &mut ClearanceProbe<'_>) -> Result<PlannedStep, PlanError> {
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
    for branch in branches.iter().take(query.safety.ik_candidates) {
        // The path passes through this branch's pre-approach configuration, so its joint travel
        // is at least the L1 distance there: a branch that cannot beat the best clear step so
        // far is skipped without planning it.
        let bound: f64 = branch
            .q
            .iter()
            .zip(&query.q)
            .map(|(a, b)| (a - b).abs())
            .sum();
        if best.beats(bound) {
            continue;
        }
        let approach = match plan_approach(query, &branch.q) {
            Ok(a) => a,
            Err(e) => {
                best.offer(Candidate::Unplannable(e));
                continue;
            }
        };
        for &via_height_m in &query.safety.via_heights_m {
            let pieces = StepPieces {
                lift: &lift,
                q_pre: &branch.q,
                approach: &approach,
                via_height_m,
            };
            if best.offer(candidate(query, probe, &pieces)) {
                break;
            }
        }
    }
    best.into_step(query.safety.clearance_m)
}

/// One candidate: through the branch's `pieces`.
fn candidate(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    pieces: &StepPieces<'_>,
) -> Candidate {
    let plan = match assemble(query, pieces) {
        Ok(plan) => plan,
        Err(e) => return Candidate::Unplannable(e),
    };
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
    let clearance = match probe.clears(&plan, &query.q, query.safety.sample_dt_s, margins) {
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
    };
    Candidate::Miss {
        by: station_slack.min(self_slack),
        error,
    }
}
