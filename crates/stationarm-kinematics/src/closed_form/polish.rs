//! Newton polishing of a closed-form solution: a closed-form solution is exact up to rounding,
//! except near singular configurations or on a chain detected within a nonzero tolerance, where
//! a few Newton steps on the six free joints bring it to the target.

use nalgebra::{Isometry3, Matrix6};

use crate::chain::Chain;
use crate::ik::solution::{pose_error, residuals};

/// Below this residual (m and rad) a closed-form solution is taken as it is.
const POLISH_BELOW: f64 = 1e-12;

/// Newton steps tried when polishing.
const POLISH_STEPS: usize = 4;

/// Newton steps `J Δq = e` on the six joints of `q` other than `fixed` (the redundancy
/// parameter of a seven-joint chain; `None` for a six-joint chain) while they reduce the
/// residual toward `target`, from a `q` whose residual is above [`POLISH_BELOW`]; returns the
/// final residual (the larger of metres and radians).
pub(crate) fn polish(
    chain: &Chain,
    target: &Isometry3<f64>,
    fixed: Option<usize>,
    q: &mut [f64],
) -> f64 {
    let residual = |q: &[f64]| {
        let (p, r) = residuals(chain, q, target);
        p.max(r)
    };
    let mut res = residual(q);
    if res <= POLISH_BELOW {
        return res;
    }
    let cols: Vec<usize> = (0..q.len()).filter(|&i| Some(i) != fixed).collect();
    if cols.len() != 6 {
        return res;
    }
    let mut trial = q.to_vec();
    for _ in 0..POLISH_STEPS {
        if res <= POLISH_BELOW {
            break;
        }
        let (tip, jac) = chain.jacobian_unchecked(q);
        let m = Matrix6::from_fn(|r, c| jac[(r, cols[c])]);
        let Some(dq) = m.lu().solve(&pose_error(&tip, target)) else {
            break;
        };
        trial.copy_from_slice(q);
        for (k, &c) in cols.iter().enumerate() {
            trial[c] += dq[k];
        }
        let r = residual(&trial);
        if r >= res {
            break;
        }
        q.copy_from_slice(&trial);
        res = r;
    }
    res
}
