//! One-dimensional minimisation and root finding without derivatives, after R. P. Brent,
//! *Algorithms for Minimization without Derivatives*, 1973: `localmin` (ch. 5, golden-section
//! search with parabolic interpolation), adapted to objectives that are `+∞` where infeasible,
//! and `zero` (ch. 4, bisection with inverse quadratic interpolation).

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
            // Parabola through (x, fx), (w, fw), (v, fv); accept its vertex when it lies inside
            // the bracket and the step shrinks (Brent's safeguards).
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_prev = e;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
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
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

/// A root of `f` between `a` and `b`, where `f(a) = fa` and `f(b) = fb` have opposite signs
/// (or one is zero), to an absolute tolerance `tol`; at most `max_evals` evaluations. Returns
/// the last iterate (within `tol` of the root once converged).
pub(crate) fn zero(
    f: &mut impl FnMut(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tol: f64,
    max_evals: usize,
) -> f64 {
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..max_evals {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa, b, fb, c, fc) = (b, fb, c, fc, b, fb);
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Secant (a == c) or inverse quadratic interpolation, accepted when it stays well
            // inside the bracket and shrinks fast enough.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * xm * s, 1.0 - s)
            } else {
                let (qq, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0)),
                    (qq - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    b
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

    #[test]
    fn zero_finds_a_root_in_few_evaluations() {
        let mut evals = 0;
        let mut f = |x: f64| {
            evals += 1;
            x.powi(3) - 2.0 * x - 5.0
        };
        let (fa, fb) = (f(2.0), f(3.0));
        let x = zero(&mut f, (2.0, fa), (3.0, fb), 1e-12, 100);
        assert!((x - 2.094_551_481_542_327).abs() < 1e-11, "{x}");
        assert!(evals < 15, "{evals}");
    }
}
