//! Each arm joint's position servo can hold its joint anywhere in the joint's range.
//!
//! A `<position>` servo on a joint has length `gear · q` and force
//! `kp · ctrl + b0 − kp · gear · q − kv · gear · q̇` (MuJoCo's affine bias, `b0` = 0 for
//! `<position>`); at rest it holds `q = (ctrl + b0 / kp) / gear`. With `ctrllimited` (and
//! clamping not disabled in `<option>`) MuJoCo clamps `ctrl` to `ctrlrange`, so the angles the
//! servo can hold are that range mapped through the formula. `inheritrange` copies the joint's
//! range into `ctrlrange` without the gear: with `gear="2"` such a servo holds only half the
//! range, and the arm misses every socket that needs the rest.
//!
//! "Covers" means: the held interval contains the joint's range, to [`TOLERANCE`]. A continuous
//! joint (an unlimited hinge) has no range to cover but any angle may be commanded, so only a
//! servo whose control is unlimited covers it.

use mujoco_rs::prelude::*;

use super::kinematic_path::element_name;
use super::{ArmJoint, ModelError};

/// How far short of a joint's limit a servo may stop, rad (MuJoCo's `inheritrange` arithmetic
/// leaves a few ulps).
pub const TOLERANCE: f64 = 1e-6;

/// The joint angles servo `a` can hold, rad (lower, upper); unbounded when its control is.
pub fn held_range(model: &MjModel, a: usize, gear: f64) -> (f64, f64) {
    let clamps = model.opt().disableflags & MjtDisableBit::mjDSBL_CLAMPCTRL as i32 == 0;
    if !(clamps && model.actuator_ctrllimited()[a]) {
        return (f64::NEG_INFINITY, f64::INFINITY);
    }
    let kp = model.actuator_gainprm()[a][0];
    let b0 = model.actuator_biasprm()[a][0];
    let [lo, hi] = model.actuator_ctrlrange()[a].map(|c| (c + b0 / kp) / gear);
    (lo.min(hi), lo.max(hi))
}

/// The joint's range, rad; unbounded for a continuous joint.
fn joint_range(model: &MjModel, j: usize) -> (f64, f64) {
    if model.jnt_limited()[j] {
        let [lo, hi] = model.jnt_range()[j];
        (lo, hi)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    }
}

/// Checks every joint's servo; the first that falls short is the error.
pub fn check(model: &MjModel, joints: &[ArmJoint]) -> Result<(), ModelError> {
    for joint in joints {
        let a = joint.servo.actuator;
        let held = held_range(model, a, joint.servo.gear);
        let range = joint_range(model, joint.id);
        let covers = held.0 <= range.0 + TOLERANCE && held.1 >= range.1 - TOLERANCE;
        if !covers {
            return Err(ModelError::ServoReach {
                actuator: element_name(model, MjtObjBase::mjOBJ_ACTUATOR, a, "actuator"),
                joint: joint.name.clone(),
                held: degrees(held),
                range: degrees(range),
            });
        }
    }
    Ok(())
}

fn degrees((lo, hi): (f64, f64)) -> (f64, f64) {
    (lo.to_degrees(), hi.to_degrees())
}

#[cfg(test)]
mod tests {
    use crate::model::{load_mjcf_str, ArmSpec, StationModel};
    use crate::test_support::shipped_xml;

    fn held(xml: &str) -> Vec<(f64, f64)> {
        let model = load_mjcf_str(xml).unwrap();
        let station = StationModel::new(&model, &ArmSpec::default()).unwrap();
        let joints = station.arm.joints();
        let held = joints.iter().map(|j| {
            let (lo, hi) = super::held_range(&model, j.servo.actuator, j.servo.gear);
            (lo.to_degrees(), hi.to_degrees())
        });
        held.collect()
    }

    #[test]
    fn a_servo_holds_its_control_range_divided_by_its_gear() {
        let shipped = held(&shipped_xml());
        assert!((shipped[3].0 + 160.0).abs() < 1e-9 && (shipped[3].1 - 160.0).abs() < 1e-9);
        // A negative gear turns the range round; a wider control range than needed is fine.
        let xml = shipped_xml().replace(
            r#"<position name="elbow_pitch" joint="elbow_pitch" class="arm"/>"#,
            r#"<position name="elbow_pitch" joint="elbow_pitch" class="arm" inheritrange="0"
                ctrlrange="-6 7" gear="-2"/>"#,
        );
        let (lo, hi) = held(&xml)[3];
        let (lo_want, hi_want) = ((-3.5f64).to_degrees(), 3.0f64.to_degrees());
        assert!(
            (lo - lo_want).abs() < 1e-9 && (hi - hi_want).abs() < 1e-9,
            "{lo} {hi}"
        );
    }

    #[test]
    fn a_servo_whose_control_is_not_clamped_holds_any_angle() {
        let xml = shipped_xml().replace(
            r#"integrator="implicitfast"/>"#,
            r#"integrator="implicitfast"><flag clampctrl="disable"/></option>"#,
        );
        assert!(held(&xml)
            .iter()
            .all(|r| r.0.is_infinite() && r.1.is_infinite()));
    }
}
