//! Planning a walk over the station's socket network: steps checked for clearance in MuJoCo
//! along their whole path, and shortest routes over the graph of steps one stance can reach.
//!
//! The pure step planner ([`crate::plan`]) proposes candidates (via points at several heights);
//! each candidate's joint path is sampled and placed kinematically in a probe copy of the
//! MuJoCo data ([`Sim::probe_clearance`]); the first whose smallest distance to the station and
//! between the arm's own links stays above the margins is kept.

use std::rc::Rc;

use nalgebra::Isometry3;

use crate::kinematics::{stationarm_chain, Chain, IkSolver};
use crate::plan::{plan_step, pre_approach_pose, PlanError, StepPlan, StepRequest, StepSettings};
use crate::route::{shortest_route, NoRoute};
use crate::sim::{Clearance, Foot, Sim};

/// Clearance requirements of planned steps.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetySettings {
    /// Smallest allowed distance between the arm and the station along a planned path, m
    /// (the latched foot excluded, feet on sockets not counted).
    pub margin: f64,
    /// Smallest allowed distance between non-neighbouring links of the arm, m.
    pub self_margin: f64,
    /// Via-point heights tried in order, m: the first that clears wins.
    pub via_heights: Vec<f64>,
    /// Sampling interval along a planned path, s.
    pub sample_dt: f64,
    /// How many of the pre-approach pose's IK solutions (closest first) to try.
    pub ik_candidates: usize,
}

impl Default for SafetySettings {
    fn default() -> Self {
        Self {
            margin: 0.005,
            self_margin: 0.003,
            via_heights: vec![0.06, 0.10, 0.14, 0.18, 0.03],
            sample_dt: 0.1,
            ik_candidates: 4,
        }
    }
}

/// Where the arm stands between steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Stance {
    /// The latched foot.
    pub base: Foot,
    /// Its socket.
    pub base_socket: usize,
    /// Socket the other foot rests on (`None`: in the air).
    pub swing_socket: Option<usize>,
    /// Joint angles, model order (foot A to foot B), rad.
    pub q: [f64; 7],
}

/// A step planned and checked for clearance.
#[derive(Debug)]
pub struct CheckedStep {
    /// The step, in chain order for the stance's base foot.
    pub plan: StepPlan,
    /// Smallest distances along the planned path.
    pub clearance: Clearance,
    /// Via-point height used, m.
    pub via_height: f64,
    /// Joint travel along the path, rad (sum over joints of |Δq|).
    pub travel: f64,
    /// The stance after the step (roles swapped).
    pub next: Stance,
    /// The IK solution used at the pre-approach pose (chain order), rad.
    pub pre_approach_q: Vec<f64>,
}

/// The most a step is slowed to keep its latch load within the magnet's capacity.
pub const MAX_SLOWDOWN: f64 = 8.0;

/// Joint vector in chain order for `base` from model order (foot A to B), and back.
pub fn chain_order(base: Foot, q: &[f64]) -> Vec<f64> {
    let mut v = q.to_vec();
    if base == Foot::B {
        v.reverse();
    }
    v
}

fn to_array(v: &[f64]) -> [f64; 7] {
    std::array::from_fn(|i| v[i])
}

/// Plans steps and routes for the stationarm arm.
pub struct Planner {
    /// Step geometry and timing.
    pub step: StepSettings,
    /// Clearance requirements.
    pub safety: SafetySettings,
    /// IK solver.
    pub solver: IkSolver,
    chain_a: Chain,
    chain_b: Chain,
}

impl Planner {
    /// A planner with these settings.
    pub fn new(step: StepSettings, safety: SafetySettings, solver: IkSolver) -> Self {
        let chain_a = stationarm_chain();
        let chain_b = chain_a.reversed();
        Self {
            step,
            safety,
            solver,
            chain_a,
            chain_b,
        }
    }

    /// The chain from `base`'s latch frame to the other foot's.
    pub fn chain(&self, base: Foot) -> &Chain {
        match base {
            Foot::A => &self.chain_a,
            Foot::B => &self.chain_b,
        }
    }

    /// Plans the step from `stance` to socket `target` with the base foot at `base_pose`
    /// (world), and checks its whole path for clearance in MuJoCo. Nothing moves.
    ///
    /// Candidates: the pre-approach pose's IK solutions (closest to the current configuration
    /// first) × the via heights. For each IK branch the first via height that clears is kept;
    /// among branches the least joint travel wins (a far branch can clear the hull yet swing
    /// the arm wide).
    pub fn plan_step(
        &self,
        sim: &mut Sim,
        stance: &Stance,
        base_pose: &Isometry3<f64>,
        target: usize,
    ) -> Result<CheckedStep, PlanError> {
        let chain = self.chain(stance.base);
        let q_start = chain_order(stance.base, &stance.q);
        let pre = pre_approach_pose(
            base_pose,
            &sim.nominal_socket_pose(target),
            self.step.approach,
        );
        let candidates = self
            .solver
            .solve_all(chain, &pre, &q_start, self.safety.ik_candidates * 3)
            .map_err(|source| PlanError::Unreachable {
                waypoint: "pre-approach",
                source,
            })?;
        let mut chosen: Option<CheckedStep> = None;
        let mut closest_miss: Option<PlanError> = None;
        let mut miss_clearance = f64::NEG_INFINITY;
        let mut last_err = None;
        for candidate in candidates.iter().take(self.safety.ik_candidates) {
            // The path passes through this branch's pre-approach configuration, so its joint
            // travel is at least the L1 distance there: a branch that cannot beat the best
            // clear step so far is skipped without planning it.
            let bound: f64 = candidate
                .q
                .iter()
                .zip(&q_start)
                .map(|(a, b)| (a - b).abs())
                .sum();
            if chosen.as_ref().is_some_and(|c| bound >= c.travel) {
                continue;
            }
            for &via_height in &self.safety.via_heights {
                match self.candidate(sim, stance, base_pose, target, &candidate.q, via_height) {
                    Ok(Ok(step)) => {
                        if chosen.as_ref().is_none_or(|c| step.travel < c.travel) {
                            chosen = Some(step);
                        }
                        break;
                    }
                    Ok(Err((clearance, miss))) => {
                        if clearance > miss_clearance {
                            miss_clearance = clearance;
                            closest_miss = Some(miss);
                        }
                    }
                    Err(e) => last_err = Some(e),
                }
            }
        }
        chosen.ok_or_else(|| {
            closest_miss.or(last_err).unwrap_or(PlanError::NoClearPath {
                clearance_mm: f64::NAN,
                margin_mm: 1000.0 * self.safety.margin,
                between: "no via height configured".into(),
            })
        })
    }

    /// Re-plans a step that was planned before (`nominal`) from a state measured since: the
    /// same IK branch and via height first, the full search only if that no longer clears.
    pub fn replan_step(
        &self,
        sim: &mut Sim,
        stance: &Stance,
        base_pose: &Isometry3<f64>,
        target: usize,
        nominal: &CheckedStep,
    ) -> Result<CheckedStep, PlanError> {
        let chain = self.chain(stance.base);
        let pre = pre_approach_pose(
            base_pose,
            &sim.nominal_socket_pose(target),
            self.step.approach,
        );
        if let Ok(sol) = self.solver.track(chain, &pre, &nominal.pre_approach_q) {
            let tried = self.candidate(sim, stance, base_pose, target, &sol.q, nominal.via_height);
            if let Ok(Ok(step)) = tried {
                return Ok(step);
            }
        }
        self.plan_step(sim, stance, base_pose, target)
    }

    /// One candidate: the step through IK solution `q_pre` at the pre-approach pose and a via
    /// arc of `via_height`. `Ok(Ok)` when it clears, `Ok(Err)` with its clearance (m) and the
    /// error naming the closest pair when it does not, `Err` when it cannot be planned.
    #[allow(clippy::type_complexity)]
    fn candidate(
        &self,
        sim: &mut Sim,
        stance: &Stance,
        base_pose: &Isometry3<f64>,
        target: usize,
        q_pre: &[f64],
        via_height: f64,
    ) -> Result<Result<CheckedStep, (f64, PlanError)>, PlanError> {
        let base = stance.base;
        let req = StepRequest {
            chain: self.chain(base),
            base: *base_pose,
            q_start: chain_order(base, &stance.q),
            swing_docked: stance.swing_socket.is_some(),
            target: sim.nominal_socket_pose(target),
            pre_approach: Some(q_pre.to_vec()),
        };
        let settings = StepSettings {
            via_height,
            ..self.step.clone()
        };
        let plan = plan_step(&req, &settings, &self.solver)?;
        let (clearance, travel) = self.check(sim, stance, base_pose, &plan);
        let station_slack = clearance.station - self.safety.margin;
        let self_slack = clearance.self_links - self.safety.self_margin;
        if station_slack >= 0.0 && self_slack >= 0.0 {
            let next = Stance {
                base: base.other(),
                base_socket: target,
                swing_socket: Some(stance.base_socket),
                q: to_array(&chain_order(base, &plan.q_goal)),
            };
            let pre_approach_q = q_pre.to_vec();
            return Ok(Ok(CheckedStep {
                plan,
                clearance,
                via_height,
                travel,
                next,
                pre_approach_q,
            }));
        }
        let (pair, margin) = if station_slack <= self_slack {
            (clearance.station_pair, self.safety.margin)
        } else {
            (clearance.self_pair, self.safety.self_margin)
        };
        let miss = PlanError::NoClearPath {
            clearance_mm: 1000.0 * clearance.min(),
            margin_mm: 1000.0 * margin,
            between: format!("{} and {}", sim.geom_name(pair.0), sim.geom_name(pair.1)),
        };
        Ok(Err((station_slack.min(self_slack), miss)))
    }

    /// The peak load the step puts on the base foot's latch, predicted by simulating it on the
    /// nominal model from rest: `(force N, torque N·m)`.
    pub fn predict_load(
        &self,
        sim: &mut Sim,
        stance: &Stance,
        base_pose: &Isometry3<f64>,
        step: &CheckedStep,
    ) -> Result<(f64, f64), crate::sim::SimError> {
        let dt = sim.timestep();
        let base = stance.base;
        let commands = step.plan.phases.iter().flat_map(move |phase| {
            let traj = &phase.trajectory;
            let n = (traj.duration() / dt).ceil() as usize;
            (1..=n).map(move |k| to_array(&chain_order(base, &traj.position(k as f64 * dt))))
        });
        sim.predict_latch_load(base, base_pose, stance.base_socket, &stance.q, commands)
    }

    /// Plans the step like [`Planner::plan_step`] (or, given `nominal`, like
    /// [`Planner::replan_step`]) and, when `magnet` limits the latch's holding force and
    /// torque, slows it until the predicted peak load fits: velocity limits and line speed
    /// divided by `k`, accelerations by `k²`, up to `k = 8`. Returns the step and `k`.
    pub fn plan_step_within(
        &self,
        sim: &mut Sim,
        stance: &Stance,
        base_pose: &Isometry3<f64>,
        target: usize,
        nominal: Option<&CheckedStep>,
        magnet: Option<(f64, f64)>,
    ) -> Result<(CheckedStep, f64), PlanError> {
        let plan = |planner: &Planner, sim: &mut Sim| match nominal {
            Some(n) => planner.replan_step(sim, stance, base_pose, target, n),
            None => planner.plan_step(sim, stance, base_pose, target),
        };
        let mut step = plan(self, sim)?;
        let Some((force_cap, torque_cap)) = magnet else {
            return Ok((step, 1.0));
        };
        let mut k = 1.0f64;
        loop {
            let (force, torque) = self
                .predict_load(sim, stance, base_pose, &step)
                .map_err(|e| PlanError::Prediction(e.to_string()))?;
            let ratio = (force / force_cap).max(torque / torque_cap);
            if ratio <= 1.0 {
                return Ok((step, k));
            }
            if k >= MAX_SLOWDOWN {
                return Err(PlanError::MagnetOverload {
                    force_n: force,
                    torque_nm: torque,
                    force_capacity_n: force_cap,
                    torque_capacity_nm: torque_cap,
                    slowdown: k,
                });
            }
            // Inertial loads scale with 1/k²; aim a little below the capacity.
            k = (k * (1.1 * ratio.sqrt()).max(1.25)).min(MAX_SLOWDOWN);
            let mut slow = self.step.clone();
            slow.joint_limits.velocity /= k;
            slow.joint_limits.acceleration /= k * k;
            slow.line_speed /= k;
            let slower = Planner::new(slow, self.safety.clone(), self.solver.clone());
            step = plan(&slower, sim)?;
        }
    }

    /// Smallest clearance and joint travel along a plan, sampled every `sample_dt`.
    fn check(
        &self,
        sim: &mut Sim,
        stance: &Stance,
        base_pose: &Isometry3<f64>,
        plan: &StepPlan,
    ) -> (Clearance, f64) {
        let reach = 0.05;
        let mut worst: Option<Clearance> = None;
        let mut travel = 0.0;
        let mut prev = chain_order(stance.base, &stance.q);
        for phase in &plan.phases {
            let traj = &phase.trajectory;
            let n = (traj.duration() / self.safety.sample_dt).ceil().max(1.0) as usize;
            for k in 1..=n {
                let q = traj.position(traj.duration() * k as f64 / n as f64);
                travel += q.iter().zip(&prev).map(|(a, b)| (a - b).abs()).sum::<f64>();
                let q_model = to_array(&chain_order(stance.base, &q));
                let c = sim.probe_clearance(stance.base, base_pose, &q_model, reach);
                if worst.is_none_or(|w| c.min() < w.min()) {
                    worst = Some(c);
                }
                prev = q;
            }
        }
        let none = Clearance {
            station: reach,
            self_links: reach,
            station_pair: (0, 0),
            self_pair: (0, 0),
        };
        (worst.unwrap_or(none), travel)
    }

    /// The shortest route (fewest steps, then least joint travel) from `start` to a stance whose
    /// base is on socket `goal`, over steps between the `allowed` sockets. Each edge is a
    /// checked step planned on nominal socket poses from the stance its best path reached.
    pub fn plan_route(
        &self,
        sim: &mut Sim,
        start: &Stance,
        goal: usize,
        allowed: &[usize],
        max_steps: usize,
    ) -> Result<Vec<(usize, Rc<CheckedStep>)>, NoRoute<usize>> {
        type Key = (usize, Foot, Option<usize>);
        type Payload = (Stance, Option<Rc<CheckedStep>>);
        let key = |s: &Stance| -> Key { (s.base_socket, s.base, s.swing_socket) };
        let positions: Vec<_> = (0..sim.sockets().len())
            .map(|s| sim.nominal_socket_pose(s).translation.vector)
            .collect();
        let reach = self.chain_a.reach_bound();
        let successors = |k: &Key, (stance, _): &Payload| -> Vec<(Key, f64, Payload)> {
            let mut out = Vec::new();
            for &t in allowed {
                // Not where the base stands, not back where the swing foot came from, and not
                // beyond the arm's span.
                if t == k.0 || Some(t) == k.2 || (positions[t] - positions[k.0]).norm() > reach {
                    continue;
                }
                let base_pose = sim.nominal_socket_pose(k.0);
                if let Ok(step) = self.plan_step(sim, stance, &base_pose, t) {
                    let next = step.next.clone();
                    out.push((key(&next), step.travel, (next, Some(Rc::new(step)))));
                }
            }
            out
        };
        let route = shortest_route(
            key(start),
            (start.clone(), None),
            |k| k.0 == goal,
            successors,
            max_steps,
        )
        .map_err(|e| NoRoute {
            reachable: dedup(e.reachable.iter().map(|k| k.0)),
        })?;
        Ok(route
            .states
            .into_iter()
            .filter_map(|(k, (_, step))| step.map(|s| (k.0, s)))
            .collect())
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
