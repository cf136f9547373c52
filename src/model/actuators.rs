//! Actuators matched to the arm's joints through their `joint` attribute (MuJoCo's
//! `actuator_trnid`), never by name. Each arm joint needs exactly one position servo.

use mujoco_rs::prelude::*;

use super::kinematic_path::element_name;
use super::ModelError;

/// The position servo of one arm joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Actuator id.
    pub actuator: usize,
    /// Transmission gear: the servo's set-point is `gear · q` (rad · gear).
    pub gear: f64,
}

/// Whether actuator `a` is a position servo: fixed gain `kp`, affine bias `[0, −kp, −kv]`
/// (what MJCF's `<position>` compiles to).
fn is_position_servo(model: &MjModel, a: usize) -> bool {
    let gain = model.actuator_gainprm()[a];
    let bias = model.actuator_biasprm()[a];
    model.actuator_gaintype()[a] == MjtGain::mjGAIN_FIXED
        && model.actuator_biastype()[a] == MjtBias::mjBIAS_AFFINE
        && gain[0] > 0.0
        && bias[0] == 0.0
        && (bias[1] + gain[0]).abs() <= 1e-12 * gain[0]
}

/// The servo of each joint in `joints` (MuJoCo joint ids), same order.
pub fn servos(model: &MjModel, joints: &[usize]) -> Result<Vec<Servo>, ModelError> {
    let (trntype, trnid) = (model.actuator_trntype(), model.actuator_trnid());
    let nu = model.ffi().nu as usize;
    joints
        .iter()
        .map(|&j| {
            let joint = element_name(model, MjtObjBase::mjOBJ_JOINT, j, "joint");
            let on_joint: Vec<usize> = (0..nu)
                .filter(|&a| trntype[a] == MjtTrn::mjTRN_JOINT && trnid[a][0] as usize == j)
                .collect();
            let actuator = match on_joint.as_slice() {
                [] => return Err(ModelError::MissingActuator { joint }),
                [a] => *a,
                many => {
                    let actuators = many
                        .iter()
                        .map(|&a| element_name(model, MjtObjBase::mjOBJ_ACTUATOR, a, "actuator"))
                        .collect::<Vec<_>>()
                        .join(", ");
                    return Err(ModelError::AmbiguousActuator { joint, actuators });
                }
            };
            let gear = model.actuator_gear()[actuator][0];
            if !is_position_servo(model, actuator) || gear == 0.0 || !gear.is_finite() {
                return Err(ModelError::NotAPositionServo {
                    actuator: element_name(model, MjtObjBase::mjOBJ_ACTUATOR, actuator, "actuator"),
                    joint,
                });
            }
            Ok(Servo { actuator, gear })
        })
        .collect()
}
