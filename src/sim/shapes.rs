//! What the 3D replay draws, read from the simulation: the model's visible shapes with the
//! still bodies where they stand now (after any perturbation), and the moving bodies' poses.

use super::Sim;
use crate::model::{geometry, Geometry};

impl Sim {
    /// The model's visible shapes; still bodies in their current world poses.
    pub fn geometry(&self) -> Geometry {
        let (xpos, xquat) = (self.data.xpos(), self.data.xquat());
        geometry(self.data.model(), |b| (xpos[b], xquat[b]))
    }

    /// Appends each of `bodies`' world pose now: x y z, then the quaternion w x y z (as `f32`:
    /// a replay needs no more).
    pub fn push_body_poses(&self, bodies: &[usize], out: &mut Vec<f32>) {
        let (xpos, xquat) = (self.data.xpos(), self.data.xquat());
        for &b in bodies {
            out.extend(xpos[b].iter().chain(&xquat[b]).map(|&v| v as f32));
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::Foot;
    use crate::test_support::shipped;

    #[test]
    fn the_arm_moves_and_the_station_stands_still() {
        let mut sim = shipped();
        sim.reset_home(Foot::A, 0).unwrap();
        let g = sim.geometry();
        let arm = sim.arm();
        assert!(!g.bodies.is_empty());
        assert!(
            g.body_ids.iter().all(|&b| arm.is_arm_body(b)),
            "{:?}",
            g.bodies
        );
        assert!(g.shapes.iter().any(|s| s.body.is_none()), "the station");
        let mut poses = Vec::new();
        sim.push_body_poses(&g.body_ids, &mut poses);
        assert_eq!(poses.len(), 7 * g.bodies.len());
        let foot = sim.foot_pose(Foot::A).translation.vector;
        let root = &poses[..3];
        let gap = ((root[0] as f64 - foot.x).powi(2)
            + (root[1] as f64 - foot.y).powi(2)
            + (root[2] as f64 - foot.z).powi(2))
        .sqrt();
        assert!(gap < 0.1, "the root body is {gap} m from foot A");
    }
}
