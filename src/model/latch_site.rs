//! The feet's latch sites checked against the conventions: a foot's latch site coincides with
//! a socket's when docked, and a socket's z axis is the hull's outward normal, so a foot's z
//! axis points into the arm. A flipped site would dock the arm into the hull (foot A) or land
//! the foot upside down (foot B).
//!
//! The criterion, from the chain alone (the `home` posture, foot A as base): walking from the
//! foot along the arm, the first joint anchor (then the other foot's latch point) more than
//! [`NEAR`] from the site must lie within [`MAX_ANGLE_DEG`] of the site's z axis. Only the
//! first such point is judged: it is fixed to the foot whatever the posture, and the arm near
//! a docked foot cannot lie on the hull's side of the latch plane.

use std::iter::once;

use nalgebra::Vector3;
use stationarm_kinematics::Chain;

use super::{FeetNames, Foot, ModelError};

/// Points this close to the site (m) say nothing about its axis.
pub const NEAR: f64 = 1e-3;
/// The largest angle from a site's z axis to the first part of the arm, deg.
pub const MAX_ANGLE_DEG: f64 = 80.0;

/// Checks both feet's sites on foot A's `chain` at `home` (model order).
pub fn check(chain: &Chain, home: &[f64], feet: &FeetNames) -> Result<(), ModelError> {
    let frames = chain.joint_poses(home)?;
    let (anchors, tip) = frames.split_at(chain.dof());
    let tip = tip[0];
    let joint = |i: usize| format!("joint `{}`", chain.joints()[i].name);
    // From foot A: the anchors in chain order, then foot B's latch point; in A's frame.
    let from_a = anchors
        .iter()
        .enumerate()
        .map(|(i, f)| (joint(i), f.translation.vector));
    let from_a = from_a.chain(once((
        format!("`{}`", feet.site(Foot::B)),
        tip.translation.vector,
    )));
    // From foot B: the anchors in reverse order, then foot A's latch point; in B's frame.
    let to_b = tip.inverse();
    let from_b = anchors.iter().enumerate().rev();
    let from_b = from_b.map(|(i, f)| (joint(i), (to_b * f).translation.vector));
    let from_b = from_b.chain(once((
        format!("`{}`", feet.site(Foot::A)),
        to_b.translation.vector,
    )));
    first_off_site(from_a, &feet.site(Foot::A))?;
    first_off_site(from_b, &feet.site(Foot::B))
}

/// Judges the first of `points` (labelled, in the site's frame) farther than [`NEAR`] from it.
fn first_off_site(
    mut points: impl Iterator<Item = (String, Vector3<f64>)>,
    site: &str,
) -> Result<(), ModelError> {
    let Some((what, p)) = points.find(|(_, p)| p.norm() > NEAR) else {
        return Ok(());
    };
    let d = p.norm();
    let angle_deg = (p.z / d).clamp(-1.0, 1.0).acos().to_degrees();
    if angle_deg > MAX_ANGLE_DEG {
        return Err(ModelError::LatchSiteFlipped {
            site: site.to_string(),
            what,
            distance_mm: d * 1000.0,
            angle_deg,
        });
    }
    Ok(())
}
