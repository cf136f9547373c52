//! Planning a whole walk before the arm moves, on nominal socket poses: an explicit list of
//! sockets (one checked step each), or the shortest route to a goal socket over the graph of
//! stances (an edge is a step that plans and passes the checks from the stance its best path
//! reached). Both look ahead: a step whose landing leaves the next step unplannable is tried
//! again with the planner's other landings ([`StepPlanner::plan_alternatives`]), depth first,
//! before the route is refused. Planning is bounded by work — the steps planned — so the same
//! inputs give the same route on any machine; a wall-clock limit remains only as a safety stop,
//! and says so when it cuts planning short. Progress is reported as planning goes.

use std::rc::Rc;

use super::budget::Budget;
use super::checked::{plan_checked, plan_checked_alternatives, CheckedStep, PlanRequest};
use super::route_search::{shortest_route, NoRoute};
use super::rrt_connect::distance;
use super::stance::Stance;
use super::step_context::StepContext;
use super::step_planner::StepPlanner;
use super::up_front;
use super::PlanError;
use crate::sim::Sim;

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

/// The checked steps from `stance` to socket `target` besides the planner's first choice
/// `first` (its landing excluded), best first.
fn alternatives(
    planner: &dyn StepPlanner,
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    (stance, target): (&Stance, usize),
    first: Option<&Stance>,
) -> Vec<CheckedStep> {
    let request = PlanRequest {
        stance,
        base_pose: sim.nominal_socket_pose(stance.base_socket),
        target,
        hint: None,
    };
    let mut all = plan_checked_alternatives(planner, sim, ctx, &request);
    if let Some(first) = first {
        all.retain(|s| !same_landing(&s.next, first));
    }
    all
}

/// Whether two stances hold the same joint angles (to 1e-3 rad).
fn same_landing(a: &Stance, b: &Stance) -> bool {
    distance(a.q.as_slice(), b.q.as_slice()) < 1e-3
}

/// The depth-first search of an explicit route: each step's first choice, then its other
/// landings where the rest of the route cannot be planned from the first.
struct Explicit<'a, 'b, 'c> {
    planner: &'a dyn StepPlanner,
    sim: &'a mut Sim,
    ctx: &'a StepContext<'c>,
    targets: &'a [usize],
    budget: &'a mut Budget<'b>,
    /// The failure of the step that failed farthest along the route (the first such).
    deepest: Option<StepFailure>,
    /// The budget's error, once it ran out: reported with the deepest failure, or alone.
    cut: Option<StepFailure>,
    /// The stances from which the rest of the route was found unplannable, with the step
    /// they start: a landing reached again (another way) is not searched again.
    dead: Vec<(usize, Stance)>,
}

impl Explicit<'_, '_, '_> {
    /// Step `k`'s failure from `stance`.
    fn failure(&self, k: usize, stance: &Stance, source: PlanError) -> StepFailure {
        StepFailure {
            index: k + 1,
            from: stance.base_socket,
            to: self.targets[k],
            source,
        }
    }

    fn fail(&mut self, k: usize, stance: &Stance, source: PlanError) {
        if self.deepest.as_ref().is_none_or(|d| d.index < k + 1) {
            self.deepest = Some(self.failure(k, stance, source));
        }
    }

    /// Records the budget's error at step `k` (the first one only).
    fn cut_at(&mut self, k: usize, stance: &Stance, source: PlanError) {
        if self.cut.is_none() {
            self.cut = Some(self.failure(k, stance, source));
        }
    }

    /// The route's steps from step `k` on, from `stance`; `None` when none is found (the reason
    /// is in `deepest`).
    fn from(&mut self, k: usize, stance: &Stance) -> Option<Vec<Rc<CheckedStep>>> {
        if k == self.targets.len() {
            return Some(Vec::new());
        }
        let dead = |(j, s): &(usize, Stance)| {
            *j == k && s.key() == stance.key() && same_landing(s, stance)
        };
        if self.dead.iter().any(dead) {
            return None;
        }
        let route = self.search_from(k, stance);
        if route.is_none() && self.cut.is_none() {
            self.dead.push((k, stance.clone()));
        }
        route
    }

    /// [`Self::from`], searched: step `k`'s first choice, then its other landings.
    fn search_from(&mut self, k: usize, stance: &Stance) -> Option<Vec<Rc<CheckedStep>>> {
        let t = self.targets[k];
        // A step's first choice is not charged to the budget (a route's length is bounded on
        // its own): the budget bounds the backtracking. The safety clock applies to all.
        if let Err(e) = self.budget.check_clock() {
            self.cut_at(k, stance, e);
            return None;
        }
        let first = plan_nominal(self.planner, self.sim, self.ctx, stance, t);
        self.budget.free_tick(k + 1);
        let first = match first {
            Ok(step) => {
                let landing = step.next.clone();
                if let Some(route) = self.then(k, step) {
                    return Some(route);
                }
                Some(landing)
            }
            Err(e) => {
                self.fail(k, stance, e);
                None
            }
        };
        if let Err(e) = self.budget.check() {
            self.cut_at(k, stance, e);
            return None;
        }
        let others = alternatives(
            self.planner,
            self.sim,
            self.ctx,
            (stance, t),
            first.as_ref(),
        );
        self.budget.tick(k + 1);
        for step in others {
            if let Some(route) = self.then(k, step) {
                return Some(route);
            }
        }
        None
    }

    /// `step` (step `k`) followed by the rest of the route from where it lands, when that can
    /// be planned.
    fn then(&mut self, k: usize, step: CheckedStep) -> Option<Vec<Rc<CheckedStep>>> {
        let next = step.next.clone();
        let step = Rc::new(step);
        let mut rest = self.from(k + 1, &next)?;
        rest.insert(0, step);
        Some(rest)
    }
}

/// The first step of `targets` (from `start`) that no motion of the joints can make plannable
/// ([`up_front::refusal`]).
fn refused_up_front(
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    start: &Stance,
    targets: &[usize],
) -> Option<StepFailure> {
    let mut stance = start.clone();
    for (k, &to) in targets.iter().enumerate() {
        if let Some(source) = up_front::refusal(sim, ctx, &stance, to) {
            let from = stance.base_socket;
            return Some(StepFailure {
                index: k + 1,
                from,
                to,
                source,
            });
        }
        // Where each step lands is the planner's to choose: the start's joints stand in.
        let q = stance.q.clone();
        stance = stance.landed(to, q);
    }
    None
}

/// Plans `targets` one after the other from `start`, backtracking over the planner's other
/// landings of a step when a later step cannot be planned from its first. A step whose target
/// is out of reach whatever the joints is refused before any is planned. A stance from which
/// the rest of the route was found unplannable is not searched again when another way reaches
/// it. When the budget stops the search, the refusal names the step that failed farthest along
/// the route, and that the budget cut the search for other landings before it.
pub fn plan_explicit(
    planner: &dyn StepPlanner,
    sim: &mut Sim,
    ctx: &StepContext<'_>,
    start: &Stance,
    targets: &[usize],
    budget: &mut Budget<'_>,
) -> Result<PlannedRoute, StepFailure> {
    if let Some(failure) = refused_up_front(sim, ctx, start, targets) {
        return Err(failure);
    }
    let mut search = Explicit {
        planner,
        sim,
        ctx,
        targets,
        budget,
        deepest: None,
        cut: None,
        dead: Vec::new(),
    };
    if let Some(route) = search.from(0, start) {
        return Ok(route);
    }
    Err(match (search.deepest, search.cut) {
        // The step that failed farthest along, and the budget that stopped the search for
        // other landings of the steps before it.
        (Some(deepest), Some(cut)) if deepest.index >= cut.index => StepFailure {
            source: PlanError::SearchCut {
                failure: Box::new(deepest.source),
                cut: Box::new(cut.source),
            },
            ..deepest
        },
        (_, Some(cut)) => cut,
        (Some(deepest), None) => deepest,
        (None, None) => StepFailure {
            index: 1,
            from: start.base_socket,
            to: targets[0],
            source: PlanError::OutOfWork { max_plans: 0 },
        },
    })
}

/// Why a goal route failed.
#[derive(Debug)]
pub enum RouteFailure {
    /// No route within the depth bound: the sockets reachable from the start.
    NoRoute(Vec<usize>),
    /// The budget ran out, with the sockets settled so far.
    OutOfTime(PlanError, Vec<usize>),
    /// No step can dock on the goal, whatever the joints: why.
    Undockable(PlanError),
}

/// A stance's key: where the feet are (base socket, base foot, the other foot's socket) and,
/// when the search tells landings apart, the joint angles in milliradians (empty otherwise).
type Key = (usize, crate::model::Foot, Option<usize>, Vec<i64>);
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
    /// Whether each step's other landings are edges too.
    look_ahead: bool,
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
            if up_front::refusal(self.sim, self.ctx, stance, t).is_some() {
                continue;
            }
            if let Err(e) = self.budget.check() {
                self.out_of_time = Some(e);
                continue;
            }
            let step = plan_nominal(self.planner, self.sim, self.ctx, stance, t);
            self.budget.tick(self.settled);
            let first = step.as_ref().ok().map(|s| s.next.clone());
            if let Ok(step) = step {
                out.push(edge(step, self.look_ahead));
            }
            if !self.look_ahead {
                continue;
            }
            if let Err(e) = self.budget.check() {
                self.out_of_time = Some(e);
                continue;
            }
            let others = alternatives(
                self.planner,
                self.sim,
                self.ctx,
                (stance, t),
                first.as_ref(),
            );
            self.budget.tick(self.settled);
            out.extend(others.into_iter().map(|s| edge(s, true)));
        }
        out
    }
}

/// The edge of `step`; `landings`: whether its key tells landings apart.
fn edge(step: CheckedStep, landings: bool) -> (Key, f64, Payload) {
    let next = step.next.clone();
    let (a, b, c) = next.key();
    let q = if landings {
        next.q.iter().map(|v| (v * 1000.0).round() as i64).collect()
    } else {
        Vec::new()
    };
    ((a, b, c, q), step.travel, (next, Some(Rc::new(step))))
}

/// The shortest route (fewest steps, then least joint travel) from `start` to a stance whose
/// base is on socket `goal.socket`, over steps between the allowed sockets. Each edge is
/// planned on nominal socket poses from the stance its best path reached, once: first with
/// each step's first choice only, then, when that reaches no route, with every landing of each
/// step as an edge of its own (a landing that leaves the next step unplannable is then not the
/// only way on). A goal no step can dock on, and the steps no joint motion makes plannable, are
/// refused without planning.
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
    if let Some(why) = up_front::undockable(sim, ctx, goal) {
        return Err(RouteFailure::Undockable(why));
    }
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
        look_ahead: false,
    };
    let (a, b, c) = start.key();
    let start_key: Key = (a, b, c, Vec::new());
    let search = |edges: &mut Edges<'_, '_, '_>| {
        shortest_route(
            start_key.clone(),
            (start.clone(), None),
            |k| k.0 == goal,
            |k: &Key, (stance, _): &Payload| edges.from(k, stance),
            max_steps,
        )
    };
    // The first choices only, then, when they reach no route, every landing of each step.
    let mut route = search(&mut edges);
    if route.is_err() && edges.out_of_time.is_none() {
        edges.look_ahead = true;
        route = search(&mut edges);
    }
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
