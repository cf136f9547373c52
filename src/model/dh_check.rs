//! A documented D-H table checked against the arm read from the model: the same joints (count,
//! names where the table gives them, limits where it gives them) and the same forward
//! kinematics to 1e-9 over random configurations. A table that disagrees is refused with the
//! worst disagreement.

use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::{Chain, DhTable};

use crate::input_file::{read_text_bounded, Links, DH_TABLE_LIMIT};

use super::ModelError;

/// Largest disagreement accepted, m and rad.
const TOLERANCE: f64 = 1e-9;

/// Reads the table at `path`.
pub fn read_table(path: &Path) -> Result<DhTable, ModelError> {
    let text =
        read_text_bounded(path, DH_TABLE_LIMIT, Links::Follow).map_err(|e| ModelError::DhFile {
            path: path.to_path_buf(),
            source: stationarm_kinematics::DhError::Parse(e.reason()),
        })?;
    DhTable::from_toml_str(&text).map_err(|source| ModelError::DhFile {
        path: path.to_path_buf(),
        source,
    })
}

/// Checks `table` (read from `path`) against the model's chain from foot A.
pub fn check(table: &DhTable, path: &Path, model_chain: &Chain) -> Result<(), ModelError> {
    let mismatch = |what: String| ModelError::DhMismatch {
        path: path.to_path_buf(),
        what,
    };
    let chain = table.to_chain()?;
    if chain.dof() != model_chain.dof() {
        return Err(mismatch(format!(
            "it has {} joints, the model's arm {}",
            chain.dof(),
            model_chain.dof()
        )));
    }
    for (i, (t, m)) in chain.joints().iter().zip(model_chain.joints()).enumerate() {
        let generic = t.name == format!("joint{}", i + 1);
        if !generic && t.name != m.name {
            return Err(mismatch(format!(
                "joint {} is `{}` in the table, `{}` in the model",
                i + 1,
                t.name,
                m.name
            )));
        }
        let limited = !t.is_continuous();
        let off = (t.limits.0 - m.limits.0)
            .abs()
            .max((t.limits.1 - m.limits.1).abs());
        if limited && (off.is_nan() || off > TOLERANCE) {
            return Err(mismatch(format!(
                "joint `{}`: limits ({:.6}, {:.6}) rad in the table, ({:.6}, {:.6}) in the model",
                m.name, t.limits.0, t.limits.1, m.limits.0, m.limits.1
            )));
        }
    }
    worst_pose_disagreement(&chain, model_chain).map_or(Ok(()), |(dp, dr, q)| {
        Err(mismatch(format!(
            "forward kinematics differ by {dp:.3e} m and {dr:.3e} rad at q = {q:.4?} rad"
        )))
    })
}

/// The worst disagreement over 200 random configurations and q = 0, if above tolerance.
fn worst_pose_disagreement(a: &Chain, b: &Chain) -> Option<(f64, f64, Vec<f64>)> {
    let mut rng = ChaCha8Rng::seed_from_u64(0xd4);
    let mut samples = vec![vec![0.0; b.dof()]];
    for _ in 0..200 {
        samples.push(
            b.joints()
                .iter()
                .map(|j| {
                    let (lo, hi) = (
                        j.limits.0.max(-std::f64::consts::PI),
                        j.limits.1.min(std::f64::consts::PI),
                    );
                    if lo < hi {
                        rng.gen_range(lo..hi)
                    } else {
                        lo
                    }
                })
                .collect(),
        );
    }
    let mut worst: Option<(f64, f64, Vec<f64>)> = None;
    for q in samples {
        let (dp, dr) = a.disagreement(b, std::slice::from_ref(&q)).ok()?;
        if worst.as_ref().is_none_or(|w| dp.max(dr) > w.0.max(w.1)) {
            worst = Some((dp, dr, q));
        }
    }
    worst.filter(|w| w.0 > TOLERANCE || w.1 > TOLERANCE || w.0.is_nan() || w.1.is_nan())
}
