//! Small geometric building blocks of the closed form: axis lines, rotations given by their
//! cosine and sine, and the scalar equation `a·cos x + b·sin x = c`.

use nalgebra::{
    Isometry3, IsometryMatrix3, Translation3, Unit, UnitComplex, UnitQuaternion, Vector3,
};

/// A rigid transform as a rotation matrix and a translation: the closed form applies it to
/// points and directions many times per solve, cheaper than by a quaternion.
pub(crate) type Rigid = IsometryMatrix3<f64>;

/// A joint axis as a line in space: unit direction `w` through the point `p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Line {
    /// Unit direction (the joint turns positively about it, right-handed).
    pub w: Vector3<f64>,
    /// A point on the line.
    pub p: Vector3<f64>,
}

impl Line {
    /// The same line with its direction reversed (a joint turning by `q` about `-w` turns by
    /// `-q` about `w`).
    #[inline]
    pub fn negated(&self) -> Line {
        Line {
            w: -self.w,
            p: self.p,
        }
    }

    /// The isometry "turn by `angle` about this line": `x ↦ p + R(x − p)`.
    pub fn rotation(&self, angle: f64) -> Isometry3<f64> {
        let r = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(self.w), angle);
        Isometry3::from_parts(Translation3::from(self.p - r * self.p), r)
    }

    /// Turns the point `x` about this line by the angle whose cosine and sine are `cs`.
    #[inline]
    pub fn turn_point(&self, cs: UnitComplex<f64>, x: &Vector3<f64>) -> Vector3<f64> {
        self.p + rotate(&self.w, cs, &(x - self.p))
    }

    /// Distance between this line and `other`, and the midpoint of the shortest segment
    /// joining them (for parallel lines: the distance and `self.p`).
    pub fn closest_approach(&self, other: &Line) -> (f64, Vector3<f64>) {
        let d = other.p - self.p;
        let n = self.w.cross(&other.w);
        let n2 = n.norm_squared();
        if n2 < 1e-18 {
            let perp = d - self.w * self.w.dot(&d);
            return (perp.norm(), self.p);
        }
        // Closest points self.p + s·w1 and other.p + t·w2 (standard two-line formula).
        let s = d.cross(&other.w).dot(&n) / n2;
        let t = d.cross(&self.w).dot(&n) / n2;
        let a = self.p + self.w * s;
        let b = other.p + other.w * t;
        ((a - b).norm(), (a + b) * 0.5)
    }
}

/// The angle of the (not necessarily normalised) vector `(c, s)`; `None` when it is too short
/// to have a direction.
#[inline]
pub(crate) fn direction(c: f64, s: f64) -> Option<UnitComplex<f64>> {
    let n = (c * c + s * s).sqrt();
    (n > 1e-14).then(|| {
        let inv = 1.0 / n;
        UnitComplex::from_cos_sin_unchecked(c * inv, s * inv)
    })
}

/// The angle of `cs` in [−π, π], by [`atan2`].
#[inline]
pub(crate) fn angle(cs: UnitComplex<f64>) -> f64 {
    atan2(cs.sin_angle(), cs.cos_angle())
}

/// Rodrigues' formula: `v` turned about the unit axis `w` by the angle `cs`,
/// `v·c + (w × v)·s + w (w·v)(1 − c)`.
#[inline]
pub(crate) fn rotate(w: &Vector3<f64>, cs: UnitComplex<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let (c, s) = (cs.cos_angle(), cs.sin_angle());
    v * c + w.cross(v) * s + w * (w.dot(v) * (1.0 - c))
}

/// Relative slack on `|c| ≤ hypot(a, b)`: a tangent case a hair outside still counts.
const TANGENT_SLACK: f64 = 1e-12;

/// Both roots of `a·cos x + b·sin x = c`, `None` where `|c| > ρ` (beyond [`TANGENT_SLACK`]) or
/// `ρ ≈ 0`: with `a = ρ cos α`, `b = ρ sin α`, `x = α ± acos(c/ρ)`, by angle-sum formulas.
#[inline]
pub(crate) fn trig_roots(a: f64, b: f64, c: f64) -> Option<[UnitComplex<f64>; 2]> {
    let rho = (a * a + b * b).sqrt();
    if rho < 1e-14 {
        return None;
    }
    let inv = 1.0 / rho;
    let k = c * inv;
    if k.abs() > 1.0 + TANGENT_SLACK {
        return None;
    }
    let k = k.clamp(-1.0, 1.0);
    let (ca, sa) = (a * inv, b * inv);
    let sb = (1.0 - k * k).max(0.0).sqrt();
    Some([
        UnitComplex::from_cos_sin_unchecked(ca * k - sa * sb, sa * k + ca * sb),
        UnitComplex::from_cos_sin_unchecked(ca * k + sa * sb, sa * k - ca * sb),
    ])
}

/// `x` wrapped into (−π, π].
#[inline]
pub(crate) fn wrap_pi(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if x > -PI && x <= PI {
        return x;
    }
    // The closed form's sums are most often a turn off: no division for those.
    let y = if x > PI && x <= PI + TAU {
        x - TAU
    } else if x <= -PI && x > -PI - TAU {
        x + TAU
    } else {
        x - TAU * ((x + PI) / TAU).floor()
    };
    if y <= -PI {
        y + TAU
    } else {
        y
    }
}

/// `atan(n/d)` for `0 ≤ n ≤ d`, `d > 0`: Cephes' `atan` (S. L. Moshier, *Methods and Programs
/// for Mathematical Functions*, 1989): above `n/d = 0.66`, `π/4 + atan((n − d)/(n + d))`; then
/// `atan z = z + z³ P(z²)/Q(z²)` (peak relative error 2.6e-18 on the reduced range).
#[inline]
#[allow(clippy::excessive_precision)] // Cephes' published coefficients, kept as printed
fn atan_ratio(n: f64, d: f64) -> f64 {
    const P: [f64; 5] = [
        -8.750_608_600_031_904_122_785e-1,
        -1.615_753_718_733_365_076_637e1,
        -7.500_855_792_314_704_667_340e1,
        -1.228_866_684_490_136_173_410e2,
        -6.485_021_904_942_025_371_773e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306_297_962e1,
        1.650_270_098_316_988_542_046e2,
        4.328_810_604_912_902_668_951e2,
        4.853_903_996_359_136_964_868e2,
        1.945_506_571_482_613_964_425e2,
    ];
    const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17;
    let (base, x, extra) = if n > 0.66 * d {
        (
            std::f64::consts::FRAC_PI_4,
            (n - d) / (n + d),
            0.5 * MOREBITS,
        )
    } else {
        (0.0, n / d, 0.0)
    };
    let z = x * x;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    base + (x * (z * p / q) + x + extra)
}

/// `atan2(y, x)` in [−π, π] from [`atan_ratio`], several times faster than the platform's and
/// within a few 1e-16 rad of it.
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 || !(ax.is_finite() && ay.is_finite()) {
        return y.atan2(x);
    }
    let a = if ay <= ax {
        atan_ratio(ay, ax)
    } else {
        FRAC_PI_2 - atan_ratio(ax, ay)
    };
    let a = if x < 0.0 { PI - a } else { a };
    if y < 0.0 || (y == 0.0 && y.is_sign_negative()) {
        -a
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trig_roots_solve_the_equation() {
        for &(a, b, c) in &[(1.0, 2.0, 0.5), (-0.3, 0.1, -0.2), (0.0, 1.0, 1.0)] {
            let roots = trig_roots(a, b, c).unwrap();
            for r in roots {
                let x = angle(r);
                assert!((a * x.cos() + b * x.sin() - c).abs() < 1e-12);
                assert!((r.norm() - 1.0).abs() < 1e-12);
            }
        }
        assert!(trig_roots(1.0, 1.0, 2.0).is_none());
    }

    #[test]
    fn fast_atan2_matches_the_platform() {
        let mut worst = 0.0f64;
        for i in 0..20_000 {
            let t = i as f64 * 3.1e-4 - 3.2;
            for scale in [1e-12, 1e-3, 1.0, 7.5e4] {
                let (y, x) = (scale * t.sin() * 1.3, scale * (t * 0.7).cos());
                worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 1e-15, "{worst:e}");
        assert_eq!(atan2(0.0, -1.0), std::f64::consts::PI);
        assert_eq!(atan2(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert!((wrap_pi(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-15);
    }

    #[test]
    fn line_rotation_matches_turn_point() {
        let l = Line {
            w: Vector3::new(1.0, 2.0, -1.0).normalize(),
            p: Vector3::new(0.3, -0.2, 0.5),
        };
        let x = Vector3::new(-0.4, 0.9, 0.1);
        let a = 0.7f64;
        let iso = l.rotation(a);
        let cs = UnitComplex::new(a);
        assert!((iso * nalgebra::Point3::from(x)).coords.relative_eq(
            &l.turn_point(cs, &x),
            1e-12,
            1e-12
        ));
    }
}
