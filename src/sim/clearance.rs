//! Distances between the arm and the station, and between the arm's own links, from MuJoCo's
//! `mj_geomDistance`.

use mujoco_rs::prelude::*;

use crate::model::{Arm, Foot};

/// Smallest distances found, metres (negative: penetration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Arm to station (latched foot excluded, feet to sockets not counted).
    pub station: f64,
    /// Between links of the arm that are not neighbours in the chain (three or more apart).
    pub self_links: f64,
    /// Geoms (arm, station) of the smallest station distance.
    pub station_pair: (usize, usize),
    /// Geoms of the smallest self distance.
    pub self_pair: (usize, usize),
}

impl Clearance {
    /// The smaller of the two distances, metres.
    pub fn min(&self) -> f64 {
        self.station.min(self.self_links)
    }

    /// The smaller distance of each kind, with its pair, of `self` and `other` (e.g. the
    /// minima along a path: the station's and the links' may come from different samples).
    pub fn min_each(&self, other: &Clearance) -> Clearance {
        let (station, station_pair) = if other.station < self.station {
            (other.station, other.station_pair)
        } else {
            (self.station, self.station_pair)
        };
        let (self_links, self_pair) = if other.self_links < self.self_links {
            (other.self_links, other.self_pair)
        } else {
            (self.self_links, self.self_pair)
        };
        Clearance {
            station,
            self_links,
            station_pair,
            self_pair,
        }
    }
}

/// The pairs of geoms watched, fixed at load.
pub(crate) struct GeomPairs {
    /// (arm geom, its body, station geom).
    station: Vec<(usize, usize, usize)>,
    /// Pairs of arm geoms three or more links apart.
    self_links: Vec<(usize, usize)>,
}

impl GeomPairs {
    /// The pairs of `model` for `arm`: every arm geom against every other geom (a foot's
    /// geoms against the sockets' excepted: they are meant to touch), and arm geoms whose
    /// bodies are three or more links apart in the tree.
    pub(super) fn new(model: &MjModel, arm: &Arm, sockets: &[usize]) -> Self {
        let ngeom = model.ffi().ngeom as usize;
        let geom_body = model.geom_bodyid();
        let parents = model.body_parentid();
        let arm_body = arm.arm_bodies();
        let feet = [arm.foot(Foot::A).body, arm.foot(Foot::B).body];
        let lineage = |mut b: usize| {
            let mut out = vec![b];
            while b != 0 {
                b = parents[b] as usize;
                out.push(b);
            }
            out
        };
        // Links between two bodies: edges on the tree path joining them.
        let links_apart = |a: usize, b: usize| {
            let (la, lb) = (lineage(a), lineage(b));
            la.iter()
                .enumerate()
                .find_map(|(i, x)| lb.iter().position(|y| y == x).map(|k| i + k))
                .unwrap_or(usize::MAX)
        };
        let body_of = |g: usize| geom_body[g] as usize;
        let arm_geoms: Vec<usize> = (0..ngeom).filter(|&g| arm_body[body_of(g)]).collect();
        let other: Vec<usize> = (0..ngeom).filter(|&g| !arm_body[body_of(g)]).collect();
        let mut station = Vec::new();
        for &a in &arm_geoms {
            let body = body_of(a);
            for &o in &other {
                if feet.contains(&body) && sockets.contains(&body_of(o)) {
                    continue; // a foot on a socket is meant to touch
                }
                station.push((a, body, o));
            }
        }
        let mut self_links = Vec::new();
        for (i, &a) in arm_geoms.iter().enumerate() {
            for &b in &arm_geoms[i + 1..] {
                if links_apart(body_of(a), body_of(b)) >= 3 {
                    self_links.push((a, b));
                }
            }
        }
        Self {
            station,
            self_links,
        }
    }

    /// Measures on `data` (poses must be current), skipping geoms of body `excluded`.
    pub(super) fn measure(
        &self,
        data: &mut MjData<Box<MjModel>>,
        excluded: usize,
        reach: f64,
    ) -> Clearance {
        let mut out = Clearance {
            station: reach,
            self_links: reach,
            station_pair: (0, 0),
            self_pair: (0, 0),
        };
        // Bounding spheres first: a pair whose spheres are farther apart than the smallest
        // distance found so far cannot be closer, and needs no exact distance (nor does the
        // exact one need to look farther).
        let far = |data: &MjData<Box<MjModel>>, a: usize, b: usize, best: f64| {
            let (pa, pb) = (data.geom_xpos()[a], data.geom_xpos()[b]);
            let rb = data.model().geom_rbound();
            let d2 = (0..3).map(|i| (pa[i] - pb[i]).powi(2)).sum::<f64>();
            d2.sqrt() - rb[a] - rb[b] > best
        };
        for &(a, body, o) in &self.station {
            if body == excluded || far(data, a, o, out.station) {
                continue;
            }
            let d = data.geom_distance(a, o, out.station, None);
            if d < out.station {
                out.station = d;
                out.station_pair = (a, o);
            }
        }
        for &(a, b) in &self.self_links {
            if far(data, a, b, out.self_links) {
                continue;
            }
            let d = data.geom_distance(a, b, out.self_links, None);
            if d < out.self_links {
                out.self_links = d;
                out.self_pair = (a, b);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::Clearance;

    fn c(station: f64, self_links: f64, pairs: usize) -> Clearance {
        Clearance {
            station,
            self_links,
            station_pair: (pairs, pairs),
            self_pair: (pairs + 1, pairs + 1),
        }
    }

    #[test]
    fn the_clearance_is_the_smaller_of_the_two_distances() {
        assert_eq!(c(0.004, 0.010, 0).min(), 0.004);
        assert_eq!(c(0.010, 0.004, 0).min(), 0.004);
        assert_eq!(c(-0.002, 0.010, 0).min(), -0.002);
    }

    #[test]
    fn minima_of_each_kind_come_from_the_sample_that_has_them() {
        // The station comes closest in the first sample, the links in the second: a path's
        // clearance is both, not the sample with the smaller of the two.
        let m = c(0.004, 0.010, 10).min_each(&c(0.008, 0.002, 20));
        assert_eq!(m, c(0.004, 0.002, 0).with_pairs((10, 10), (21, 21)));
        assert_eq!(
            c(0.004, 0.010, 10)
                .min_each(&c(0.004, 0.010, 20))
                .station_pair,
            (10, 10)
        );
    }

    #[test]
    fn on_a_tie_the_first_sample_keeps_its_pairs() {
        let m = c(0.004, 0.010, 10).min_each(&c(0.004, 0.010, 20));
        assert_eq!((m.station_pair, m.self_pair), ((10, 10), (11, 11)));
    }

    impl Clearance {
        fn with_pairs(mut self, station: (usize, usize), links: (usize, usize)) -> Self {
            self.station_pair = station;
            self.self_pair = links;
            self
        }
    }
}
