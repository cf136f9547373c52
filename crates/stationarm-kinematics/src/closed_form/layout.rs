//! Structure detection: is a chain UR-type, judged from its own axis lines at `q = 0` ([the IK
//! guide](crate::ik_guide), §3)? A seven-joint chain qualifies when, its first joint fixed
//! (else its last), the other six do.

use super::geom::Line;
use super::redundant::{Param, RedundantUr};
use super::ur::{Oriented, UrCore};
use crate::chain::Chain;

/// Default tolerance of detection: the parallel, perpendicular and intersecting conditions hold
/// to within 1e-6 (rad and m). A chain read from a model file with single-precision numbers
/// passes; the small mismatch it leaves is removed by the descent steps that polish each solution.
const DETECT_TOLERANCE: f64 = 1e-6;

/// Shortest planar link (m) the closed form accepts.
const MIN_LINK: f64 = 1e-6;

/// Each joint's axis line at `q = 0`, in the chain's base frame.
pub(crate) fn axis_lines(chain: &Chain) -> Vec<Line> {
    let frames = chain
        .joint_poses(&vec![0.0; chain.dof()])
        .expect("a zero vector of the chain's length");
    chain
        .joints()
        .iter()
        .zip(&frames)
        .map(|(j, f)| Line {
            w: f.rotation * j.axis.into_inner(),
            p: f.translation.vector,
        })
        .collect()
}

/// Distance between two (nearly) parallel lines, measured normal to the first.
fn parallel_gap(a: &Line, b: &Line) -> f64 {
    let d = b.p - a.p;
    (d - a.w * a.w.dot(&d)).norm()
}

/// Whether six lines, in canonical order, have the UR pattern (module documentation).
pub(crate) fn is_ur_pattern(l: &[Line; 6], tol: f64) -> bool {
    let parallel = |a: &Line, b: &Line| a.w.cross(&b.w).norm() <= tol;
    let perpendicular = |a: &Line, b: &Line| a.w.dot(&b.w).abs() <= tol;
    parallel(&l[1], &l[2])
        && parallel(&l[1], &l[3])
        && perpendicular(&l[0], &l[1])
        && perpendicular(&l[3], &l[4])
        && perpendicular(&l[4], &l[5])
        && l[4].closest_approach(&l[5]).0 <= tol
        && parallel_gap(&l[1], &l[2]) > MIN_LINK
        && parallel_gap(&l[2], &l[3]) > MIN_LINK
}

/// The closed form for six lines in chain order: canonical as they are, or reversed and
/// negated (the chain seen from its tip). `None` when neither is UR-type.
pub(crate) fn orient(l: &[Line; 6], tol: f64) -> Option<Oriented> {
    if is_ur_pattern(l, tol) {
        return Some(Oriented {
            core: UrCore::new(*l),
            flipped: false,
        });
    }
    let rev = [5, 4, 3, 2, 1, 0].map(|i| l[i].negated());
    is_ur_pattern(&rev, tol).then(|| Oriented {
        core: UrCore::new(rev),
        flipped: true,
    })
}

impl RedundantUr {
    /// Detects a seven-joint chain whose first joint or last joint (or both), held fixed,
    /// leaves a UR-type six-joint chain, to within 1e-6 (rad and m). The stationarm qualifies
    /// from either foot, both ways: with its shoulder roll (the primary parametrisation, the
    /// first joint) or its wrist roll as the redundancy parameter.
    pub fn detect(chain: &Chain) -> Option<RedundantUr> {
        let tol = DETECT_TOLERANCE;
        if chain.dof() != 7 {
            return None;
        }
        let lines = axis_lines(chain);
        let params: Vec<Param> = [0usize, 6]
            .into_iter()
            .filter_map(|fixed| {
                let rest: Vec<Line> = (0..7).filter(|&i| i != fixed).map(|i| lines[i]).collect();
                let rest: [Line; 6] = rest.try_into().ok()?;
                Some(Param::new(&lines, orient(&rest, tol)?, fixed))
            })
            .collect();
        (!params.is_empty()).then(|| RedundantUr::new(chain, params))
    }
}
