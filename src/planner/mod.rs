//! Planning: one step's geometry (pure), the [`StepPlanner`] trait and the shipped search
//! planner, the executor's checks every planned step must pass, the magnet slow-down, and
//! routes over the socket network (explicit lists, or the shortest route to a goal).
//!
//! Owns: the decision of what the arm will do. Must not touch: the simulation's `MjData`
//! (clearance and loads are measured on the probe through `Sim`), files.

mod budget;
mod checked;
mod clearance_probe;
mod error;
mod joint_space_transfer;
mod magnet;
mod planned_step;
pub mod route_search;
mod routes;
mod rrt_connect;
mod search_planner;
mod segment_check;
mod stance;
mod step_context;
mod step_geometry;
mod step_planner;
mod step_query;
mod up_front;

pub use budget::{Budget, PlanningProgress};
pub use checked::{plan_checked, CheckedStep, PlanRequest};
pub use clearance_probe::{ClearanceProbe, CLEARANCE_REACH};
pub use error::PlanError;
pub use magnet::MAX_SLOWDOWN;
pub use planned_step::{Phase, PlannedStep};
pub use routes::{plan_explicit, plan_to_goal, PlannedRoute, RouteFailure, RouteGoal, StepFailure};
pub use search_planner::{GuideArcPlanner, SearchPlanner};
pub use stance::Stance;
pub use step_context::StepContext;
pub use step_geometry::{
    along_axis, joint_limits, plan_geometry, pre_approach_pose, straight_line,
};
pub use step_planner::StepPlanner;
pub use step_query::StepQuery;
