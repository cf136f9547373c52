//! The `home` keyframe: foot A's latch site on the start socket's, the arm's hinges at the
//! posture given or, without one, the first candidate (all hinges at 0, then seeded draws
//! widening over the ranges) that keeps the margin from the station and between the links,
//! measured out to the margin (and at least [`REACH`]). Every candidate is compiled and checked
//! as a loaded model is (`Sim`), so the one kept passes the load checks (a draw whose home for
//! foot B cannot be mirrored is passed over); the draws are seeded, so the same files give the
//! same posture.

use mujoco_rs::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::arm_part::ArmInfo;
use super::kinematics::wxyz;
use super::station_part::SocketPart;
use super::{ComposeError, ComposeRequest};
use crate::model::{ArmSpec, FeetNames, Foot, ModelError, HOME_KEY};
use crate::sim::{Sim, SimError};

/// Candidates drawn at most after the all-zero posture.
const DRAWS: usize = 200;
/// The draws' seed.
const SEED: u64 = 2026;
/// How far clearance is measured at least (m); farther when the margin asked is larger, so
/// that a margin can always be met and a clearance reported is never a cap taken for a
/// measurement.
const REACH: f64 = 0.1;

/// The posture kept.
pub struct Chosen {
    /// The hinges, rad, model order.
    pub q: Vec<f64>,
    /// Which candidate (0: all at zero); `None`: given.
    pub candidate: Option<usize>,
    /// Its clearance, m (when `at_least`, the distance measured out to).
    pub clearance_m: f64,
    /// Whether nothing came within `clearance_m`: the clearance is at least that.
    pub at_least: bool,
}

/// Adds `home` to `spec` and returns the posture.
pub fn choose(
    spec: &mut MjSpec,
    sockets: &[SocketPart],
    arm: &ArmInfo,
    start: &SocketPart,
    req: &ComposeRequest,
) -> Result<Chosen, ComposeError> {
    let candidates = candidates(arm, req.home.as_deref())?;
    let socket = sockets
        .iter()
        .position(|s| s.name == start.name)
        .unwrap_or(0);
    let root = start.latch * arm.latch_in_foot[Foot::A.index()].inverse();
    spec.add_key().with_name(HOME_KEY);
    let layout = QposLayout::of(spec, arm)?;
    let reach = REACH.max(req.margin_m);
    let mut best = f64::NEG_INFINITY;
    let mut unmirrored = None;
    let tried = candidates.len();
    for (k, q) in candidates.into_iter().enumerate() {
        let model = compile_with(spec, &layout.qpos(&root, &q), &q)?;
        let clearance = match Sim::from_compiled(model, &ArmSpec::default()) {
            Ok(mut sim) => {
                sim.reset_home(Foot::A, socket)
                    .map_err(ComposeError::Check)?;
                sim.clearance_now(Foot::A, reach).min()
            }
            // Refused by the load check: never kept, whatever the margin.
            Err(SimError::Model(ModelError::HomeInCollision { distance_mm, .. })) => {
                best = best.max(distance_mm / 1000.0);
                continue;
            }
            // A drawn posture the other foot's home cannot be mirrored from: the next draw.
            Err(e @ SimError::Model(ModelError::Mirror { .. })) if req.home.is_none() => {
                unmirrored = Some(e);
                continue;
            }
            Err(e) => return Err(ComposeError::Check(e)),
        };
        best = best.max(clearance);
        if clearance >= req.margin_m {
            return Ok(Chosen {
                q,
                candidate: req.home.is_none().then_some(k),
                clearance_m: clearance,
                at_least: clearance >= reach,
            });
        }
    }
    if let (Some(e), true) = (unmirrored, best == f64::NEG_INFINITY) {
        return Err(ComposeError::Check(e));
    }
    Err(ComposeError::NoClearHome {
        socket: start.name.clone(),
        margin_mm: req.margin_m * 1000.0,
        tried,
        best_mm: best * 1000.0,
    })
}

/// The postures to try: the one given (checked against the arm), else zero and the draws.
fn candidates(arm: &ArmInfo, given: Option<&[f64]>) -> Result<Vec<Vec<f64>>, ComposeError> {
    if let Some(q) = given {
        if q.len() != arm.hinges.len() {
            return Err(ComposeError::HomeLength {
                given: q.len(),
                hinges: arm.hinges.len(),
                names: arm
                    .hinges
                    .iter()
                    .map(|h| h.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        return Ok(vec![q.to_vec()]);
    }
    let zero: Vec<f64> = arm
        .hinges
        .iter()
        .map(|h| 0f64.clamp(h.range[0], h.range[1]))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut out = vec![zero.clone()];
    for k in 0..DRAWS {
        let spread = 0.05 + 0.6 * k as f64 / DRAWS as f64;
        out.push(
            arm.hinges
                .iter()
                .zip(&zero)
                .map(|(h, z)| {
                    let half = (h.range[1] - h.range[0]) / 2.0 * spread;
                    (z + rng.gen_range(-half..=half)).clamp(h.range[0], h.range[1])
                })
                .collect(),
        );
    }
    Ok(out)
}

/// Where a posture goes in the composed model's `qpos`: the same for every candidate, so it is
/// read from one compile.
struct QposLayout {
    /// The reference configuration.
    qpos0: Vec<f64>,
    /// Foot A's free joint.
    free: Option<usize>,
    /// Each of the arm's hinges, in the arm's order.
    hinges: Vec<Option<usize>>,
}

impl QposLayout {
    /// The layout of `spec` compiled.
    fn of(spec: &mut MjSpec, arm: &ArmInfo) -> Result<QposLayout, ComposeError> {
        let model = spec.compile().map_err(spec_error)?;
        let adr = |name: &str| {
            model
                .name_to_id(MjtObjBase::mjOBJ_JOINT, name)
                .map(|j| model.jnt_qposadr()[j] as usize)
        };
        Ok(QposLayout {
            qpos0: model.qpos0().to_vec(),
            free: free_joint_of_foot_a(&model),
            hinges: arm.hinges.iter().map(|h| adr(&h.name)).collect(),
        })
    }

    /// The full `qpos` of the arm's root at `root` and its hinges at `q`.
    fn qpos(&self, root: &nalgebra::Isometry3<f64>, q: &[f64]) -> Vec<f64> {
        let mut qpos = self.qpos0.clone();
        if let Some(a) = self.free {
            qpos[a..a + 3].copy_from_slice(root.translation.vector.as_slice());
            qpos[a + 3..a + 7].copy_from_slice(&wxyz(&root.rotation));
        }
        for (adr, v) in self.hinges.iter().zip(q) {
            if let Some(a) = adr {
                qpos[*a] = *v;
            }
        }
        qpos
    }
}

fn spec_error(e: MjEditError) -> ComposeError {
    ComposeError::Spec {
        what: "compile the composed model".into(),
        message: e.to_string(),
    }
}

/// `spec` compiled with `home` at `qpos` and the servos' set-points at `q`.
fn compile_with(spec: &mut MjSpec, qpos: &[f64], q: &[f64]) -> Result<MjModel, ComposeError> {
    let key = spec.key_mut(HOME_KEY).ok_or_else(|| ComposeError::Spec {
        what: "find the home keyframe".into(),
        message: "it was not added".into(),
    })?;
    key.set_qpos(qpos);
    key.set_ctrl(q);
    spec.compile().map_err(spec_error)
}

/// The `qpos` address of foot A's free joint, whatever its name (composing names the one it
/// adds `root`; an MJCF arm may bring its own).
fn free_joint_of_foot_a(model: &MjModel) -> Option<usize> {
    let foot = model.name_to_id(MjtObjBase::mjOBJ_BODY, &FeetNames::default().body(Foot::A))?;
    (0..model.jnt_type().len())
        .find(|&j| {
            model.jnt_type()[j] == MjtJoint::mjJNT_FREE && model.jnt_bodyid()[j] as usize == foot
        })
        .map(|j| model.jnt_qposadr()[j] as usize)
}
