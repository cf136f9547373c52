//! The `home` posture checked collision-free where the arm starts: docked with its foot on a
//! socket as drawn, it must keep clear of the station and of its own links. Measured as a walk
//! measures a docked stance (`GeomPairs`): the base foot's geoms are skipped, as are the
//! feet against the sockets (they are meant to touch), so the shipped models load.

use super::Sim;
use crate::model::{element_name, Foot, ModelError};
use mujoco_rs::prelude::MjtObjBase;

/// Distances measured up to this, m: enough to tell clear from touching, cheap to bound.
const REACH: f64 = 1e-3;

impl Sim {
    /// Refuses the home posture for `foot` on `socket` (its drawn pose) when any watched pair
    /// of geoms touches or overlaps, naming the closest pair.
    pub(crate) fn check_home_clear(&mut self, foot: Foot, socket: usize) -> Result<(), ModelError> {
        let pose = self.nominal_socket_pose(socket);
        let home = self.station.arm.home(foot).clone();
        let c = self.probe_clearance(foot, &pose, &home, REACH);
        let (d, (a, b)) = if c.station <= c.self_links {
            (c.station, c.station_pair)
        } else {
            (c.self_links, c.self_pair)
        };
        if d > 0.0 {
            return Ok(());
        }
        let name = |g: usize| element_name(self.model(), MjtObjBase::mjOBJ_GEOM, g, "geom");
        Err(ModelError::HomeInCollision {
            foot,
            socket: self.station.sockets[socket].name.clone(),
            a: name(a),
            b: name(b),
            distance_mm: d * 1000.0,
        })
    }
}
