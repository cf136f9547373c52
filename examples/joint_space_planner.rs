//! A planner of one's own: straight lift-off, one joint-space move to the pre-approach pose,
//! straight approach — no clearance search. The executor still checks its every step (the
//! path's clearance in MuJoCo, joint limits, the docking) and monitors contacts while it runs:
//! a step this planner gets wrong is refused before the arm moves, whatever the planner says
//! (s3 → s2 here: its joint move would fold the arm onto itself).
//!
//! ```sh
//! cargo run --release --example joint_space_planner
//! ```

use stationarm::config::{Goal, Scenario};
use stationarm::exec::run_walk_with;
use stationarm::kinematics::trajectory::{PointToPoint, Profile};
use stationarm::model::ChainJoints;
use stationarm::planner::{
    along_axis, joint_limits, pre_approach_pose, straight_line, ClearanceProbe, Phase, PlanError,
    PlannedStep, StepPlanner, StepQuery,
};

/// Lift-off, a synchronised joint move, approach.
struct JointSpace;

impl StepPlanner for JointSpace {
    fn name(&self) -> &str {
        "joint-space"
    }

    fn plan_step(
        &self,
        q: &StepQuery<'_>,
        _clearance: &mut ClearanceProbe<'_>,
    ) -> Result<PlannedStep, PlanError> {
        let traj = |phase| move |source| PlanError::Trajectory { phase, source };
        let start = q.chain.fk(&q.q).map_err(|e| PlanError::Unusable {
            reason: e.to_string(),
        })?;
        let lift = straight_line(
            q.chain,
            q.solver,
            q.step,
            &q.q,
            &along_axis(&start, q.step.lift_m),
        )
        .map_err(traj("lift-off"))?;
        let pre = pre_approach_pose(&q.base_pose, &q.target, q.step.approach_m);
        let q_pre = q
            .solver
            .solve(q.chain, &pre, lift.end())
            .map_err(|source| PlanError::Unreachable {
                waypoint: "pre-approach",
                source,
            })?
            .q;
        let limits = joint_limits(q.step, q.chain.dof());
        let transfer = PointToPoint::new(lift.end(), &q_pre, &limits, Profile::Trapezoid)
            .map_err(traj("transfer"))?;
        let docked = q.base_pose.inverse() * q.target;
        let approach =
            straight_line(q.chain, q.solver, q.step, &q_pre, &docked).map_err(traj("approach"))?;
        let q_goal = ChainJoints::new(approach.end());
        let phases = vec![
            Phase {
                name: "lift-off",
                trajectory: Box::new(lift),
            },
            Phase {
                name: "transfer",
                trajectory: Box::new(transfer),
            },
            Phase {
                name: "approach",
                trajectory: Box::new(approach),
            },
        ];
        Ok(PlannedStep {
            phases,
            q_goal,
            pre_approach_q: ChainJoints::new(q_pre),
            via_height_m: 0.0,
            transfer_path: Vec::new(),
        })
    }
}

fn main() -> anyhow::Result<()> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cfg = Scenario::load(&root.join("scenarios/default.toml"))?.walk;
    cfg.output.dir = None;
    cfg.output.frames = None;
    // Straight along the module, where a joint-space move stays clear of the hull ...
    cfg.start = "s2".into();
    cfg.goal = Goal::Route(vec!["s1".into()]);
    let report = run_walk_with(&cfg, &JointSpace, &mut |_| {})?;
    for s in &report.steps {
        println!(
            "{} -> {} with the {} planner: landed {:.6} mm off, clearance {:.1} mm",
            s.from, s.to, report.arm.planner, s.landing_position_error_mm, s.min_clearance_mm
        );
    }
    // ... and from the small section down the side, where the straight joint move would fold
    // the arm onto itself: the executor refuses the step before anything moves.
    cfg.start = "s3".into();
    cfg.goal = Goal::Route(vec!["s2".into()]);
    match run_walk_with(&cfg, &JointSpace, &mut |_| {}) {
        Ok(r) => println!("s3 -> s2 walked too ({} steps)", r.steps.len()),
        Err(e) => println!(
            "s3 -> s2 refused by the executor: {}",
            stationarm::exec::error_chain(&e)
        ),
    }
    Ok(())
}
