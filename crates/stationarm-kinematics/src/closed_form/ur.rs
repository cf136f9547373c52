//! The closed form of a UR-type six-joint chain: every branch, up to 8, in the chain's own joint
//! values, after Hawkins' UR solution on the chain's own axis lines ([the IK
//! guide](crate::ik_guide), §3, numbers the steps below).

use nalgebra::{Isometry3, Point3, UnitComplex, Vector2, Vector3};

use super::geom::{angle, atan2, direction, rotate, trig_roots, wrap_pi, Line, Rigid};

/// Six joint values, radians, in the order of the chain they belong to.
pub(crate) type Q6 = [f64; 6];

/// The solutions of one solve, indexed by branch label (`None`: no real root on that branch).
pub(crate) type Branches = [Option<Q6>; 8];

/// Precomputed closed form of a UR-type chain in canonical order (parallel triple at 1–3).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UrCore {
    l: [Line; 6],
    /// Direction of the parallel triple (`l[1].w`); `s2`, `s3`: signs of `l[2].w`, `l[3].w`.
    u: Vector3<f64>,
    s2: f64,
    s3: f64,
    /// Wrist centre: where lines 4 and 5 meet.
    cw: Vector3<f64>,
    /// Step 1: `R₀u = w0u·w₀ + cos q₀ · u_perp + sin q₀ · w0xu`, right side `k0`.
    u_perp: Vector3<f64>,
    w0xu: Vector3<f64>,
    w0u: f64,
    k0: f64,
    /// Step 2: `u·R₄w₅ = a4 cos q₄ + b4 sin q₄ + c4`.
    a4: f64,
    b4: f64,
    c4: f64,
    /// Planar basis `(e1, e2 = u × e1)` of the plane normal to `u`.
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    /// Planar triple: `x` = axis 1 → axis 2, `y0` = axis 2 → `p₃` at `q = 0`, in the plane.
    x: Vector2<f64>,
    y0: Vector2<f64>,
    /// Law of cosines of step 4: `x·Rot(θ2)y0 = lc[0] cos θ2 + lc[1] sin θ2`, and
    /// `lc[2] = (|x|² + |y0|²)/2`.
    lc: [f64; 3],
}

fn perp2(v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl UrCore {
    /// Precomputes the solve for lines that passed `layout::is_ur_pattern`.
    pub(crate) fn new(l: [Line; 6]) -> UrCore {
        let u = l[1].w;
        let (w0, w4, w5) = (l[0].w, l[4].w, l[5].w);
        let (_, cw) = l[4].closest_approach(&l[5]);
        let w0u = w0.dot(&u);
        let d12 = l[2].p - l[1].p;
        let e1 = (d12 - u * u.dot(&d12)).normalize();
        let e2 = u.cross(&e1);
        let plane = |v: Vector3<f64>| Vector2::new(e1.dot(&v), e2.dot(&v));
        let (x, y0) = (plane(d12), plane(l[3].p - l[2].p));
        let lc = [
            x.dot(&y0),
            x.dot(&perp2(&y0)),
            0.5 * (x.norm_squared() + y0.norm_squared()),
        ];
        UrCore {
            l,
            u,
            s2: l[2].w.dot(&u).signum(),
            s3: l[3].w.dot(&u).signum(),
            cw,
            u_perp: u - w0 * w0u,
            w0xu: w0.cross(&u),
            w0u,
            k0: u.dot(&(cw - l[0].p)),
            a4: u.dot(&(w5 - w4 * w4.dot(&w5))),
            b4: u.dot(&w4.cross(&w5)),
            c4: u.dot(&w4) * w4.dot(&w5),
            e1,
            e2,
            x,
            y0,
            lc,
        }
    }

    /// All branches for `h = T·T(0)⁻¹` (only branch `only` when given), canonical order.
    pub(crate) fn solve(&self, h: &Rigid, only: Option<usize>) -> Branches {
        let mut out = [None; 8];
        let want = |label: usize, shift: u32| only.is_none_or(|o| o >> shift == label);
        // Step 1: shoulder q0 from the wrist centre's u-offset.
        let d = (h * Point3::from(self.cw)).coords - self.l[0].p;
        let rhs = self.k0 - self.w0u * self.l[0].w.dot(&d);
        let Some(roots0) = trig_roots(self.u_perp.dot(&d), self.w0xu.dot(&d), rhs) else {
            return out;
        };
        let rw5 = h.rotation * self.l[5].w;
        for (i0, cs0) in roots0.into_iter().enumerate() {
            if want(i0, 2) {
                self.solve_wrist((h, only), i0, (cs0, angle(cs0)), &rw5, &mut out);
            }
        }
        out
    }

    /// Steps 2 and 3 for one shoulder root (`(h, only)` as [`UrCore::solve`] takes them).
    fn solve_wrist(
        &self,
        (h, only): (&Rigid, Option<usize>),
        i0: usize,
        (cs0, q0): (UnitComplex<f64>, f64),
        rw5: &Vector3<f64>,
        out: &mut Branches,
    ) {
        let r0u = rotate(&self.l[0].w, cs0, &self.u);
        let Some(roots4) = trig_roots(self.a4, self.b4, r0u.dot(rw5) - self.c4) else {
            return;
        };
        let b = h.rotation.inverse_transform_vector(&r0u);
        let w5 = self.l[5].w;
        let b_perp = b - w5 * w5.dot(&b);
        for (i4, cs4) in roots4.into_iter().enumerate() {
            let label = 4 * i0 + 2 * i4;
            if only.is_some_and(|o| o >> 1 != label >> 1) {
                continue;
            }
            // Subproblem 1: R5 takes b = RᵀR₀u to a = R₄ᵀu. At the wrist singularity
            // (b ∥ w5) q5 is free: take 0, the planar step absorbs the rest.
            let a = rotate(&self.l[4].w, cs4.conjugate(), &self.u);
            let a_perp = a - w5 * w5.dot(&a);
            let cs5 = direction(b_perp.dot(&a_perp), w5.dot(&b_perp.cross(&a_perp)))
                .unwrap_or_else(UnitComplex::identity);
            let q045 = [q0, angle(cs4), angle(cs5)];
            self.solve_planar((h, only), [cs0, cs4, cs5], q045, label, out);
        }
    }

    /// Step 4: the planar triple for given `q0, q4, q5` (`(h, only)` as in [`UrCore::solve`]).
    fn solve_planar(
        &self,
        (h, only): (&Rigid, Option<usize>),
        [cs0, cs4, cs5]: [UnitComplex<f64>; 3],
        [q0, q4, q5]: [f64; 3],
        label: usize,
        out: &mut Branches,
    ) {
        let l = &self.l;
        // H' = e^{−ξ0q0} H e^{−ξ5q5} e^{−ξ4q4}, applied to p3 and to e1.
        let (back0, back4, back5) = (cs0.conjugate(), cs4.conjugate(), cs5.conjugate());
        let p = l[5].turn_point(back5, &l[4].turn_point(back4, &l[3].p));
        let t = l[0].turn_point(back0, &(h * Point3::from(p)).coords);
        let v = rotate(&l[5].w, back5, &rotate(&l[4].w, back4, &self.e1));
        let m = rotate(&l[0].w, back0, &(h.rotation * v));
        let phi = atan2(self.e2.dot(&m), self.e1.dot(&m));
        let dt = t - l[1].p;
        let dv = Vector2::new(self.e1.dot(&dt), self.e2.dot(&dt));
        // Law of cosines: |x + Rot(θ2) y0| = |dv|, i.e. x·Rot(θ2)y0 = (|dv|² − |x|² − |y0|²)/2.
        let rhs = 0.5 * dv.norm_squared() - self.lc[2];
        let Some(roots2) = trig_roots(self.lc[0], self.lc[1], rhs) else {
            return;
        };
        for (i2, cs2) in roots2.into_iter().enumerate() {
            if only.is_some_and(|o| o != label + i2) {
                continue;
            }
            let y = self.y0 * cs2.cos_angle() + perp2(&self.y0) * cs2.sin_angle();
            let reach = self.x + y;
            // Subproblem 1 in the plane: turn `reach` about axis 1 onto `dv`.
            let Some(cs1) = direction(reach.dot(&dv), cross2(&reach, &dv)) else {
                continue;
            };
            let (th1, th2) = (angle(cs1), angle(cs2));
            let q3 = self.s3 * wrap_pi(phi - th1 - th2);
            out[label + i2] = Some([q0, th1, self.s2 * th2, q3, q4, q5]);
        }
    }
}

/// A UR-type chain's closed form in the chain's own joint order: canonical, or reversed when
/// the parallel triple sits at the tip end (the core then solves the inverse pose).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Oriented {
    pub(crate) core: UrCore,
    pub(crate) flipped: bool,
}

impl Oriented {
    /// What the core solves for `h`: `h` itself, or `h⁻¹` when flipped
    /// (`H⁻¹ = e^{−ξ₅q₅}⋯e^{−ξ₀q₀}`: the same lines, reversed and negated, same angles).
    pub(crate) fn canonical(&self, h: &Isometry3<f64>) -> Isometry3<f64> {
        if self.flipped {
            h.inverse()
        } else {
            *h
        }
    }

    /// All branches, joint values in chain order, for the pose `hc` that
    /// [`Oriented::canonical`] gives for `h = e^{ξ₀q₀}⋯e^{ξ₅q₅}` (lines in chain order).
    pub(crate) fn solve_canonical(&self, hc: &Rigid, only: Option<usize>) -> Branches {
        let mut out = self.core.solve(hc, only);
        if self.flipped {
            for q in out.iter_mut().flatten() {
                q.reverse();
            }
        }
        out
    }
}
