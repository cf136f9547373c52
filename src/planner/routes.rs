//! Planning a whole walk before the arm moves, on nominal socket poses: an explicit list of
//! sockets (one checked step each), or the shortest route to a goal socket over the graph of
//! stances (an edge is a step that plans and passes the checks from the stance its best path
//! reached). Planning has a wall-clock budget and reports progress.

use std::rc::Rc;
use std::time::Instant;

use super::checked::{plan_checked, CheckedStep, PlanRequest};
use super::route_search::{shortest_route, NoRoute};
use super::stance::Stance;
use super::step_context::StepContext;
use super::step_planner::StepPlanner;
use super::PlanError;
use crate::sim::Sim;

/// Where planning is, for progress displays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanningProgress {
    /// Wall-clock time spent, s.
    pub elapsed_s: f64,
    /// Steps planned and checked so far.
    pub evaluated: usize,
    /// Stances the route search has settled.
    pub settled: usize,
}

/// The clock and the progress callback of one planning run.
pub struct Budget<'a> {
    start: Instant,
    budget_s: f64,
    evaluated: usize,
    progress: &'a mut dyn FnMut(&PlanningProgress),
}

impl<'a> Budget<'a> {
    /// A budget of `budget_s` seconds from now, reporting to `progress` after each step.
    pub fn new(budget_s: f64, progress: &'a mut dyn FnMut(&PlanningProgress)) -> Self {
        Self {
            start: Instant::now(),
            budget_s,
            evaluated: 0,
            progress,
        }
    }

    /// Fails once the budget is spent.
    fn check(&self) -> Result<(), PlanError> {
        if self.start.elapsed().as_secs_f64() > self.budget_s {
            return Err(PlanError::OutOfTime {
                budget_s: self.budget_s,
                evaluated: self.evaluated,
            });
        }
        Ok(())
    }

    fn tick(&mut self, settled: usize) {
        self.evaluated += 1;
        (self.progress)(&PlanningProgress {
            elapsed_s: self.start.elapsed().as_secs_f64(),
            evaluated: self.evaluated,
            settled,
        });
    }

    /// Steps evaluated so far.
    pub fn evaluated(&self) -> usize {
        self.evaluated
    }
}

/// A planned route: each step's target socket and its checked step.
pub type PlannedRoute = Vec<Rc<CheckedStep>>;

/// Why an explicit route failed: the step (from 1) and the error.
#[derive(Debug)]
pub struct StepFailure {
    /// Step number, from 1.
    pub index: usize,
    /// Base socket.
    pub from: usize,
    /// Target socket.
    pub to: usize,
    /// Why.
    pub source: PlanError,
}

/// The checked step from `stance` to socket `target`, planned on the station as drawn: the
/// base foot on its socket's nominal pose.
fn plan_nominal(
    planner: &dyn StepPlanner,
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    stance: &Stance,
    target: usize,
) -> Result<CheckedStep, PlanError> {
    let request = PlanRequest {
        stance,
        base_pose: sim.nominal_socket_pose(stance.base_socket),
        target,
        hint: None,
    };
    plan_checked(planner, sim, ctx, &request)
}

/// Plans `targets` one after the other from `start`.
pub fn plan_explicit(
    planner: &dyn StepPlanner,
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    start: &Stance,
    targets: &[usize],
    budget: &mut Budget<'_>,
) -> Result<PlannedRoute, StepFailure> {
    let mut stance = start.clone();
    let mut out = Vec::new();
    for (k, &t) in targets.iter().enumerate() {
        let fail = |source| StepFailure {
            index: k + 1,
            from: stance.base_socket,
            to: t,
            source,
        };
        budget.check().map_err(fail)?;
        let step = plan_nominal(planner, sim, ctx, &stance, t).map_err(fail)?;
        budget.tick(k + 1);
        stance = step.next.clone();
        out.push(Rc::new(step));
    }
    Ok(out)
}

/// Why a goal route failed.
#[derive(Debug)]
pub enum RouteFailure {
    /// No route within the depth bound: the sockets reachable from the start.
    NoRoute(Vec<usize>),
    /// The budget ran out, with the sockets settled so far.
    OutOfTime(PlanError, Vec<usize>),
}

type Key = (usize, crate::model::Foot, Option<usize>);
type Payload = (Stance, Option<Rc<CheckedStep>>);

/// Where a route search goes, and over what.
#[derive(Debug, Clone, Copy)]
pub struct RouteGoal<'a> {
    /// The socket the base must end on.
    pub socket: usize,
    /// The sockets steps may use.
    pub allowed: &'a [usize],
    /// Most steps.
    pub max_steps: usize,
}

/// The edges of a goal route's search, found on demand: each a step planned and checked from
/// the stance its best path reached, within the budget.
struct Edges<'a, 'b, 'c> {
    planner: &'a dyn StepPlanner,
    sim: &'a mut Sim,
    ctx: &'a StepContext<'c>,
    budget: &'a mut Budget<'b>,
    /// The sockets steps may use.
    allowed: &'a [usize],
    /// Every socket's position as drawn, world, m.
    positions: Vec<nalgebra::Vector3<f64>>,
    /// The arm's span from a foot, m.
    reach: f64,
    /// The budget's error, once it ran out.
    out_of_time: Option<PlanError>,
    /// Stances expanded so far.
    settled: usize,
}

impl Edges<'_, '_, '_> {
    /// The steps from stance `k` (its `stance`), each with its travel and the stance it ends in.
    fn from(&mut self, k: &Key, stance: &Stance) -> Vec<(Key, f64, Payload)> {
        self.settled += 1;
        let mut out = Vec::new();
        for &t in self.allowed {
            // Not where the base stands, not back where the swing foot came from, and not
            // beyond the arm's span.
            if t == k.0
                || Some(t) == k.2
                || (self.positions[t] - self.positions[k.0]).norm() > self.reach
                || self.out_of_time.is_some()
            {
                continue;
            }
            if let Err(e) = self.budget.check() {
                self.out_of_time = Some(e);
                continue;
            }
            let step = plan_nominal(self.planner, self.sim, self.ctx, stance, t);
            self.budget.tick(self.settled);
            if let Ok(step) = step {
                let next = step.next.clone();
                out.push((next.key(), step.travel, (next, Some(Rc::new(step)))));
            }
        }
        out
    }
}

/// The shortest route (fewest steps, then least joint travel) from `start` to a stance whose
/// base is on socket `goal.socket`, over steps between the allowed sockets. Each edge is
/// planned on nominal socket poses from the stance its best path reached, once.
pub fn plan_to_goal(
    planner: &dyn StepPlanner,
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    start: &Stance,
    goal: RouteGoal<'_>,
    budget: &mut Budget<'_>,
) -> Result<PlannedRoute, RouteFailure> {
    let RouteGoal {
        socket: goal,
        allowed,
        max_steps,
    } = goal;
    let positions: Vec<_> = (0..sim.sockets().len())
        .map(|s| sim.nominal_socket_pose(s).translation.vector)
        .collect();
    let reach = sim.arm().chain(start.base).reach_bound();
    let mut edges = Edges {
        planner,
        sim,
        ctx,
        budget,
        allowed,
        positions,
        reach,
        out_of_time: None,
        settled: 0,
    };
    let route = shortest_route(
        start.key(),
        (start.clone(), None),
        |k| k.0 == goal,
        |k: &Key, (stance, _): &Payload| edges.from(k, stance),
        max_steps,
    );
    let reachable = |e: &NoRoute<Key>| dedup(e.reachable.iter().map(|k| k.0));
    match (route, edges.out_of_time) {
        (Ok(route), _) => Ok(route
            .states
            .into_iter()
            .filter_map(|(_, (_, step))| step)
            .collect()),
        (Err(e), Some(t)) => Err(RouteFailure::OutOfTime(t, reachable(&e))),
        (Err(e), None) => Err(RouteFailure::NoRoute(reachable(&e))),
    }
}

fn dedup(it: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut out = Vec::new();
    for v in it {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}
