//! What ties the arm to the station once attached: one weld per (foot, socket) whose relative
//! pose puts the foot's latch site on the socket's (only foot A on the start socket active),
//! the feet excluded from contact with the sockets they latch to, and one position servo per
//! hinge over the hinge's range.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_editing::PositionConfig;

use super::arm_part::ArmInfo;
use super::kinematics::wxyz;
use super::station_part::SocketPart;
use super::ComposeError;
use crate::model::{FeetNames, Foot};

/// The latches' solver settings: stiff (about twice the 1 ms time step) and hard, as in the
/// shipped models.
const LATCH_SOLREF: [f64; 2] = [0.002, 1.0];
/// See [`LATCH_SOLREF`].
const LATCH_SOLIMP: [f64; 5] = [0.99, 0.999, 0.001, 0.5, 2.0];

/// Adds the welds, the contact exclusions and the servos (`servo`: position and velocity gain).
pub fn add(
    spec: &mut MjSpec,
    sockets: &[SocketPart],
    arm: &ArmInfo,
    start: &SocketPart,
    servo: (f64, f64),
) -> Result<(), ComposeError> {
    let names = FeetNames::default();
    for foot in Foot::BOTH {
        let latch = arm.latch_in_foot[foot.index()];
        for s in sockets {
            let relpose = s.site_in_body * latch.inverse();
            let weld = spec.add_equality().with_name(&names.weld(foot, &s.name));
            weld.set_type(MjtEq::mjEQ_WELD);
            weld.set_objtype(MjtObjBase::mjOBJ_BODY);
            weld.set_name1(&s.body);
            weld.set_name2(&names.body(foot));
            weld.set_active(foot == Foot::A && s.name == start.name);
            *weld.solref_mut() = LATCH_SOLREF;
            *weld.solimp_mut() = LATCH_SOLIMP;
            let data = weld.data_mut();
            data[..3].fill(0.0);
            data[3..6].copy_from_slice(relpose.translation.vector.as_slice());
            data[6..10].copy_from_slice(&wxyz(&relpose.rotation));
            data[10] = 1.0;
            let exclude = spec.add_exclude();
            exclude.set_bodyname1(&names.body(foot));
            exclude.set_bodyname2(&s.body);
        }
    }
    let (kp, kv) = servo;
    for h in &arm.hinges {
        let a = spec.add_actuator().with_name(&h.name);
        a.set_trntype(MjtTrn::mjTRN_JOINT);
        a.set_target(&h.name);
        // The control range is the joint's own, as compiled (`inheritrange`), whatever unit the
        // arm's file wrote it in.
        let config = PositionConfig::default()
            .with_kp(kp)
            .with_kv(kv)
            .with_inheritrange(1.0);
        a.set_to_position(config).map_err(|e| ComposeError::Spec {
            what: format!(
                "give joint `{}` a position servo (kp {kp}, kv {kv})",
                h.name
            ),
            message: e.to_string(),
        })?;
    }
    Ok(())
}
