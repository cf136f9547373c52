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

/// A candidate that did not clear: by how much it missed (m, negative) and why.
type Miss = (f64, PlanError);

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
                    if let Ok(Ok((step, _))) = candidate(query, probe, &pieces) {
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
    let mut chosen: Option<(PlannedStep, f64)> = None;
    let mut closest_miss: Option<Miss> = None;
    let mut last_err = None;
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
        if chosen.as_ref().is_some_and(|(_, travel)| bound >= *travel) {
            continue;
        }
        let approach = match plan_approach(query, &branch.q) {
            Ok(a) => a,
            Err(e) => {
                last_err = Some(e);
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
            match candidate(query, probe, &pieces) {
                Ok(Ok((step, travel))) => {
                    if chosen.as_ref().is_none_or(|(_, t)| travel < *t) {
                        chosen = Some((step, travel));
                    }
                    break;
                }
                Ok(Err(miss)) => {
                    if closest_miss.as_ref().is_none_or(|(c, _)| miss.0 > *c) {
                        closest_miss = Some(miss);
                    }
                }
                Err(e) => last_err = Some(e),
            }
        }
    }
    match chosen {
        Some((step, _)) => Ok(step),
        None => Err(closest_miss
            .map(|(_, e)| e)
            .or(last_err)
            .unwrap_or(PlanError::NoClearPath {
                clearance_mm: f64::NAN,
                margin_mm: 1000.0 * query.safety.clearance_m,
                between: "no via height configured".into(),
            })),
    }
}

/// One candidate: through the branch's `pieces`.
/// `Ok(Ok((step, travel)))` when it clears, `Ok(Err(miss))` when it does not, `Err` when it
/// cannot be planned.
fn candidate(
    query: &StepQuery<'_>,
    probe: &mut ClearanceProbe<'_>,
    pieces: &StepPieces<'_>,
) -> Result<Result<(PlannedStep, f64), Miss>, PlanError> {
    let plan = assemble(query, pieces)?;
    if let Some((phase, joint, t)) = limit_violation(&plan, query.chain, query.safety.sample_dt_s) {
        // Below every clearance miss: a path that leaves the limits cannot be run at all.
        let miss = PlanError::Unusable {
            reason: format!("joint `{joint}` leaves its limits {t:.2} s into the {phase} phase"),
        };
        return Ok(Err((f64::MIN, miss)));
    }
    let margins = (query.safety.clearance_m, query.safety.self_clearance_m);
    let clearance = match probe.clears(&plan, &query.q, query.safety.sample_dt_s, margins) {
        Ok((_, travel)) => return Ok(Ok((plan, travel))),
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
    let miss = PlanError::NoClearPath {
        clearance_mm: 1000.0 * clearance.min(),
        margin_mm: 1000.0 * margin,
        between: format!(
            "{} and {}",
            probe.geom_name(pair.0),
            probe.geom_name(pair.1)
        ),
    };
    Ok(Err((station_slack.min(self_slack), miss)))
}
