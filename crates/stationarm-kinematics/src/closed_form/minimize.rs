//! One-dimensional minimisation without derivatives: R. P. Brent's `localmin` (*Algorithms for
//! Minimization without Derivatives*, 1973, ch. 5: golden-section search with parabolic
//! interpolation), adapted to objectives that are `+∞` where infeasible.

/// `1 − 1/φ`, the golden-section fraction.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A local minimum of `f` on `[a, b]`, starting from `x0` (inside, `f(x0) = fx0`), to an
/// absolute tolerance `tol` on the abscissa; at most `max_evals` evaluations. `f` may return
/// `+∞` (infeasible); parabolic steps are then skipped in favour of golden-section ones, so
/// the search also converges onto the edge of a feasible interval. Returns `(x, f(x))`.
pub(crate) fn brent(
    f: &mut impl FnMut(f64) -> f64,
    (mut a, mut b): (f64, f64),
    (x0, fx0): (f64, f64),
    tol: f64,
    max_evals: usize,
) -> (f64, f64) {
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut fx, mut fw, mut fv) = (fx0, fx0, fx0);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..max_evals {
        let xm = 0.5 * (a + b);
        let tol1 = tol + 1e-10 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut parabolic = false;
        if e.abs() > tol1 && fx.is_finite() && fw.is_finite() && fv.is_finite() {
            // Accept the parabola's vertex when it lies inside the bracket and the step shrinks
            // (Brent's safeguards).
            let (p, q) = parabola((x, fx), (w, fw), (v, fv));
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                (e, d) = (d, p / q);
                if x + d - a < tol2 || b - (x + d) < tol2 {
                    d = tol1.copysign(xm - x);
                }
                parabolic = true;
            }
        }
        if !parabolic {
            e = if x >= xm { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            (a, b) = if u >= x { (x, b) } else { (a, x) };
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            (a, b) = if u < x { (u, b) } else { (a, u) };
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

/// The step from `x` to the vertex of the parabola through three points, as `p / q` with
/// `q ≥ 0`.
fn parabola((x, fx): (f64, f64), (w, fw): (f64, f64), (v, fv): (f64, f64)) -> (f64, f64) {
    let r = (x - w) * (fx - fv);
    let q = (x - v) * (fx - fw);
    let p = (x - v) * q - (x - w) * r;
    let q = 2.0 * (q - r);
    if q > 0.0 {
        (-p, q)
    } else {
        (p, -q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_smooth_minimum_and_a_feasibility_edge() {
        let mut f = |x: f64| (x - 0.3).powi(2) + 1.0;
        let f0 = f(1.5);
        let (x, fx) = brent(&mut f, (-1.0, 2.0), (1.5, f0), 1e-10, 100);
        assert!((x - 0.3).abs() < 1e-7 && (fx - 1.0).abs() < 1e-12);
        // Unconstrained minimum at 0.3 but infeasible beyond 0.1: the edge is found.
        let mut g = |x: f64| {
            if x > 0.1 {
                f64::INFINITY
            } else {
                (x - 0.3).powi(2)
            }
        };
        let g0 = g(-0.5);
        let (x, _) = brent(&mut g, (-1.0, 2.0), (-0.5, g0), 1e-10, 200);
        assert!((x - 0.1).abs() < 1e-8, "{x}");
    }
}
