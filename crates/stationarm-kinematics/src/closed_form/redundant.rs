//! The seven-joint arm: a UR-type chain behind (or before) one extra revolute joint, the
//! redundancy parameter `r` ([the IK guide](crate::ik_guide), §4).

use nalgebra::Isometry3;

use super::family::Family;
use super::geom::{wrap_pi, Line};
use super::ur::Oriented;
use crate::chain::Chain;
use crate::ik::solution::{clamp_to_limits, residuals, POSE_TOLERANCE};

/// Seven joint values, radians, in the chain's order.
pub type Q7 = [f64; 7];

/// A seven-joint chain recognised as a UR-type chain plus a redundant roll (see
/// [`RedundantUr::detect`]), with closed-form inverse kinematics that resolves the redundancy
/// toward the current configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct RedundantUr {
    /// The ways to fix one joint and solve the others (one or two: first and last joint).
    pub(crate) params: Vec<Param>,
    pub(crate) home_inv: Isometry3<f64>,
    pub(crate) limits: [(f64, f64); 7],
}

/// One parametrisation of the self-motion: the joint held (`fixed`, its axis `line` at
/// `q = 0`) and the closed form of the other six.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Param {
    pub(crate) solver: Oriented,
    pub(crate) fixed: usize,
    line: Line,
    /// Chain indices of a joint of the parallel triple and of the closed form's last joint
    /// (its wrist roll): they are parallel at the closed form's wrist singularity.
    u_joint: usize,
    roll_joint: usize,
}

impl RedundantUr {
    pub(crate) fn new(chain: &Chain, params: Vec<Param>) -> Self {
        let mut limits = [(0.0, 0.0); 7];
        limits.copy_from_slice(&chain.limits());
        Self {
            params,
            home_inv: chain.fk_unchecked(&[0.0; 7]).inverse(),
            limits,
        }
    }

    /// The joints that can serve as the redundancy parameter (0 and/or 6; both on the
    /// stationarm); a solve holds first the one farther from its wrist singularity.
    pub fn redundant_joints(&self) -> Vec<usize> {
        self.params.iter().map(|p| p.fixed).collect()
    }

    /// `q_current` brought within limits, when it fits the chain and it and `target` are finite.
    pub(super) fn reference(
        &self,
        chain: &Chain,
        target: &Isometry3<f64>,
        q_current: &[f64],
    ) -> Option<Q7> {
        let finite = target.to_homogeneous().iter().all(|v| v.is_finite())
            && q_current.iter().all(|v| v.is_finite());
        if q_current.len() != 7 || chain.dof() != 7 || !finite {
            return None;
        }
        clamp_to_limits(chain, q_current.to_vec()).try_into().ok()
    }

    /// How far each parametrisation is from its wrist singularity at `q` (its wrist roll
    /// parallel to its parallel triple): `1 − |w_roll · w_u|`.
    pub(super) fn clearances(&self, chain: &Chain, q: &Q7) -> Vec<f64> {
        let frames = chain.joint_poses_unchecked(q);
        let axis = |i: usize| frames[i].rotation * chain.joints()[i].axis.into_inner();
        let clearance = |p: &Param| 1.0 - axis(p.roll_joint).dot(&axis(p.u_joint)).abs();
        self.params.iter().map(clearance).collect()
    }

    /// The parametrisations (indices into `params`) in the order a search from `q` tries them:
    /// the one farthest from its wrist singularity first.
    pub(super) fn search_order(&self, chain: &Chain, q: &Q7) -> Vec<usize> {
        let c = self.clearances(chain, q);
        let mut order: Vec<usize> = (0..self.params.len()).collect();
        order.sort_by(|&a, &b| c[b].total_cmp(&c[a]));
        order
    }

    /// Every branch (up to 8) with the redundant joint held at `roll`, the others wrapped into
    /// (−π, π], not checked against limits, verified to [`POSE_TOLERANCE`] by forward
    /// kinematics. `chain` must be the chain this was detected from.
    pub fn solve_at(&self, chain: &Chain, target: &Isometry3<f64>, roll: f64) -> Vec<Q7> {
        let p = &self.params[0];
        let h = p.family(&(target * self.home_inv)).at(roll);
        p.solver
            .solve_canonical(&h, None)
            .into_iter()
            .flatten()
            .map(|q6| p.insert(roll, &q6.map(wrap_pi)))
            .filter(|q| {
                let (p, r) = residuals(chain, q, target);
                p.max(r) <= POSE_TOLERANCE
            })
            .collect()
    }
}

impl Param {
    pub(crate) fn new(chain_lines: &[Line], solver: Oriented, fixed: usize) -> Param {
        // Canonical joint k of the closed form is the k-th remaining joint, or the (5−k)-th
        // when the closed form runs the chain reversed.
        let rest: Vec<usize> = (0..7).filter(|&i| i != fixed).collect();
        let chain_index = |k: usize| if solver.flipped { rest[5 - k] } else { rest[k] };
        Param {
            u_joint: chain_index(1),
            roll_joint: chain_index(5),
            line: chain_lines[fixed],
            solver,
            fixed,
        }
    }

    /// `e^{ξ₁q₁}⋯` of the six-joint part for the target written as `tg = T·T(0)⁻¹`, with the
    /// redundant joint at `r`: `e^{−ξ_r r}·tg` (first joint) or `tg·e^{−ξ_r r}` (last).
    pub(crate) fn h(&self, tg: &Isometry3<f64>, r: f64) -> Isometry3<f64> {
        let undo = self.line.rotation(-r);
        if self.fixed == 0 {
            undo * tg
        } else {
            tg * undo
        }
    }

    /// The targets of the closed form as the redundant joint turns, for `tg = T·T(0)⁻¹`.
    pub(crate) fn family(&self, tg: &Isometry3<f64>) -> Family {
        Family::new(|r| self.solver.canonical(&self.h(tg, r)))
    }

    /// The full vector: `r` for the held joint, `q6` for the others in chain order.
    pub(crate) fn insert(&self, r: f64, q6: &[f64; 6]) -> Q7 {
        let mut q = [r; 7];
        let rest = (0..7).filter(|&i| i != self.fixed);
        for (i, v) in rest.zip(q6) {
            q[i] = *v;
        }
        q
    }
}
