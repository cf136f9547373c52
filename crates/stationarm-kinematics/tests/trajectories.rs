//! Trajectories: every type starts and ends at rest at the right configuration, is
//! synchronised across joints, keeps every sample within the velocity and acceleration limits
//! (by `velocity()`, `acceleration()` and finite differences), and reports an `acceleration()`
//! that is the derivative of its `velocity()`; plus the spline's C² knots, the parabolic
//! blends' properties, the Cartesian lines' refusals (out of reach, a joint jump: each saying
//! where) and shortest grids, and the typed errors and runaway guards.

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::fixtures;
use stationarm_kinematics::trajectory::{
    CartesianLine, CubicSpline, JointLimits, JointTrajectory, ParabolicBlend, PointToPoint,
    Profile, TimeLaw, TrajectoryError, MAX_GRID_POINTS,
};
use stationarm_kinematics::IkSolver;

const PROFILES: [Profile; 2] = [Profile::Trapezoid, Profile::Quintic];

// ---------------------------------------------------------------- point to point

#[test]
fn point_to_point_moves_are_synchronised_and_within_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..30 {
        let limits = random_limits(&mut rng);
        let (a, b) = (random_q(&mut rng), random_q(&mut rng));
        for profile in PROFILES {
            let traj = PointToPoint::new(&a, &b, &limits, profile).unwrap();
            assert_good(&traj, &[a.clone(), b.clone()], &limits);
            // Synchronised: every joint is on the straight line between a and b.
            let mid = traj.position(0.37 * traj.duration());
            let s: Vec<f64> = (0..7)
                .filter(|&j| (b[j] - a[j]).abs() > 1e-6)
                .map(|j| (mid[j] - a[j]) / (b[j] - a[j]))
                .collect();
            assert!(
                s.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-9),
                "joints out of step: {s:?}"
            );
        }
    }
}

#[test]
fn the_fastest_trapezoid_reaches_a_limit() {
    // Time-optimal for its shape: some joint's speed or acceleration is at its limit.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let limits = random_limits(&mut rng);
        let (a, b) = (random_q(&mut rng), random_q(&mut rng));
        let traj = PointToPoint::new(&a, &b, &limits, Profile::Trapezoid).unwrap();
        let mut peak: f64 = 0.0;
        for t in sample_times(traj.duration()) {
            let (v, acc) = (traj.velocity(t), traj.acceleration(t));
            for (j, l) in limits.iter().enumerate() {
                peak = peak
                    .max(v[j].abs() / l.velocity)
                    .max(acc[j].abs() / l.acceleration);
            }
        }
        assert!(
            peak > 1.0 - 1e-3,
            "slower than needed: peak {peak} of the limits"
        );
    }
}

#[test]
fn a_stretched_trapezoid_keeps_its_limits_and_ends() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..10 {
        let limits = random_limits(&mut rng);
        let (a, b) = (random_q(&mut rng), random_q(&mut rng));
        for profile in PROFILES {
            let fast = PointToPoint::new(&a, &b, &limits, profile).unwrap();
            for k in [1.5, 3.0, 10.0] {
                let slow = fast.clone().stretched_to(k * fast.duration());
                assert!((slow.duration() - k * fast.duration()).abs() < 1e-9 * slow.duration());
                assert_good(&slow, &[a.clone(), b.clone()], &limits);
            }
            // Not longer, NaN or infinite: unchanged.
            for d in [0.5 * fast.duration(), f64::NAN, f64::INFINITY] {
                assert_eq!(fast.clone().stretched_to(d), fast, "stretched to {d}");
            }
        }
    }
}

#[test]
fn a_trapezoid_stretched_k_times_peaks_k_times_slower_and_k_squared_times_gentler() {
    let fast = TimeLaw::fastest(Profile::Trapezoid, 2.0, 3.0);
    for k in [1.5, 4.0] {
        let slow = fast.stretched_to(k * fast.duration());
        let peak = |law: &TimeLaw| {
            let n = 2000;
            (0..=n).fold((0.0f64, 0.0f64), |(v, a), i| {
                let (_, ds, dds) = law.eval(law.duration() * i as f64 / n as f64);
                (v.max(ds.abs()), a.max(dds.abs()))
            })
        };
        let ((vf, af), (vs, as_)) = (peak(&fast), peak(&slow));
        assert!((vs - vf / k).abs() < 1e-9, "velocity {vs} vs {vf}/{k}");
        assert!(
            (as_ - af / (k * k)).abs() < 1e-9,
            "acceleration {as_} vs {af}/{k}²"
        );
        assert!((slow.eval(slow.duration()).0 - 1.0).abs() < 1e-12);
    }
}

#[test]
fn a_zero_move_stretched_stays_put_for_the_duration() {
    let q = vec![0.1; 7];
    let limits = same_limits(1.0, 1.0, 7);
    let still = PointToPoint::new(&q, &q, &limits, Profile::Trapezoid).unwrap();
    assert_eq!(still.duration(), 0.0);
    let held = still.stretched_to(2.0);
    assert_eq!(held.duration(), 2.0);
    for t in [0.0, 0.7, 2.0] {
        assert_eq!(held.position(t), q);
        assert_eq!(held.velocity(t), vec![0.0; 7]);
    }
}

// ---------------------------------------------------------------- cubic spline

#[test]
fn spline_through_via_points_is_within_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    // Speed binds with the second limits, acceleration with the third.
    for (limits, waypoints) in [
        (same_limits(0.5, 0.8, 7), 2..7),
        (same_limits(0.05, 10.0, 7), 2..7),
        (same_limits(10.0, 0.05, 7), 2..7),
    ]
    .into_iter()
    .flat_map(|(l, w)| w.map(move |n| (l.clone(), n)))
    {
        let limits = &limits;
        let points: Vec<Vec<f64>> = (0..waypoints).map(|_| random_q(&mut rng)).collect();
        let spline = CubicSpline::through(&points, limits).unwrap();
        assert_good(&spline, &points, limits);
        // ... and no slower than they need: some joint reaches its speed or its acceleration
        // limit (the scaling is exact, so to within the sampling).
        let n = 4000;
        let peak = (0..=n).fold(0.0f64, |m, i| {
            let t = spline.duration() * i as f64 / n as f64;
            let (v, a) = (spline.velocity(t), spline.acceleration(t));
            let v = v.iter().zip(limits).map(|(x, l)| x.abs() / l.velocity);
            let a = a.iter().zip(limits).map(|(x, l)| x.abs() / l.acceleration);
            v.chain(a).fold(m, f64::max)
        });
        assert!(
            peak > 0.99,
            "{waypoints} waypoints: peak {peak} of the limits"
        );
        // The last knot too, where the final segment may brake hardest.
        let end = spline.acceleration(spline.duration());
        for (x, l) in end.iter().zip(limits) {
            assert!(x.abs() <= l.acceleration * (1.0 + 1e-9), "{x} at the end");
        }
        assert_eq!(spline.knot_times().len(), waypoints);
        for (t, p) in spline.knot_times().iter().zip(&points) {
            for (a, b) in spline.position(*t).iter().zip(p) {
                assert!((a - b).abs() < 1e-9, "spline misses a via point");
            }
        }
    }
}

/// One-sided limits at `t` of a polynomial piece of degree ≤ 3 sampled at `t − kδ` (`side =
/// -1`) or `t + kδ` (`side = 1`), k = 1..4: exact extrapolation, so no δ → 0 is needed.
fn one_sided(f: impl Fn(f64) -> Vec<f64>, t: f64, delta: f64, side: f64) -> Vec<f64> {
    let s: Vec<Vec<f64>> = (1..=4).map(|k| f(t + side * k as f64 * delta)).collect();
    (0..s[0].len())
        .map(|j| 4.0 * s[0][j] - 6.0 * s[1][j] + 4.0 * s[2][j] - s[3][j])
        .collect()
}

#[test]
fn spline_is_c2_at_its_knots() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let limits = random_limits(&mut rng);
    for waypoints in 3..8 {
        let points: Vec<Vec<f64>> = (0..waypoints).map(|_| random_q(&mut rng)).collect();
        let spline = CubicSpline::through(&points, &limits).unwrap();
        let knots = spline.knot_times().to_vec();
        for k in 1..waypoints - 1 {
            let delta = 0.05 * (knots[k] - knots[k - 1]).min(knots[k + 1] - knots[k]);
            let t = knots[k];
            for (what, f) in [
                (
                    "position",
                    &(|t| spline.position(t)) as &dyn Fn(f64) -> Vec<f64>,
                ),
                ("velocity", &|t| spline.velocity(t)),
                ("acceleration", &|t| spline.acceleration(t)),
            ] {
                let left = one_sided(f, t, delta, -1.0);
                let right = one_sided(f, t, delta, 1.0);
                for j in 0..7 {
                    let scale = left[j].abs().max(right[j].abs()).max(1e-3);
                    assert!(
                        (left[j] - right[j]).abs() <= 1e-6 * scale,
                        "{what} of joint {j} jumps at knot {k}: {} then {}",
                        left[j],
                        right[j]
                    );
                }
            }
            // And the value at the knot is the waypoint.
            for (a, b) in spline.position(t).iter().zip(&points[k]) {
                assert!((a - b).abs() < 1e-9, "knot {k} missed: {a} vs {b}");
            }
        }
    }
}

// ---------------------------------------------------------------- parabolic blends

#[test]
fn parabolic_blends_through_via_points_are_within_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for waypoints in 2..7 {
        let limits = random_limits(&mut rng);
        let points: Vec<Vec<f64>> = (0..waypoints).map(|_| random_q(&mut rng)).collect();
        // At the acceleration limit, and at a third of it per joint.
        let at_limit: Vec<f64> = limits.iter().map(|l| l.acceleration).collect();
        let third: Vec<f64> = at_limit.iter().map(|a| a / 3.0).collect();
        for blend in [at_limit, third] {
            let traj = ParabolicBlend::through(&points, &limits, blend.clone()).unwrap();
            assert_good(&traj, &points, &limits);
            assert_eq!(traj.knot_times().len(), waypoints);
            // Blends stay within their own acceleration, and use it.
            for t in sample_times(traj.duration()) {
                for (j, a) in traj.acceleration(t).iter().enumerate() {
                    assert!(a.abs() <= blend[j] * (1.0 + 1e-9), "joint {j}: {a} rad/s^2");
                }
            }
            let used = traj.blend_accelerations();
            for j in 0..7 {
                assert!(
                    (used[j] - blend[j]).abs() <= 1e-9 * blend[j],
                    "joint {j}: {used:?}"
                );
            }
        }
    }
}

#[test]
fn parabolic_blends_pass_near_interior_via_points_within_the_bound() {
    // Documented bound: |q(t_k) − θ_k| ≤ V²/(2a) rad; the blend is centred on the via time.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..10 {
        let limits = random_limits(&mut rng);
        let points: Vec<Vec<f64>> = (0..5).map(|_| random_q(&mut rng)).collect();
        let blend: Vec<f64> = limits.iter().map(|l| 0.5 * l.acceleration).collect();
        let traj = ParabolicBlend::through(&points, &limits, blend.clone()).unwrap();
        let knots = traj.knot_times();
        for k in 1..4 {
            let q = traj.position(knots[k]);
            for j in 0..7 {
                let bound = limits[j].velocity.powi(2) / (2.0 * blend[j]);
                let off = (q[j] - points[k][j]).abs();
                assert!(
                    off <= bound * (1.0 + 1e-9),
                    "via {k} joint {j}: {off} > {bound} rad"
                );
                // Centred: the blend is symmetric about the via time, so the speed there is
                // the mean of the two line speeds, i.e. the via lies on the chord of the blend.
                let v = traj.velocity(knots[k])[j];
                let span = 1e-6 * traj.duration();
                let q_l = traj.position(knots[k] - span)[j];
                let q_r = traj.position(knots[k] + span)[j];
                assert!((v - (q_r - q_l) / (2.0 * span)).abs() < 1e-6 * limits[j].velocity);
            }
        }
    }
}

#[test]
fn via_deviation_is_craigs() {
    // Equal steps of 0.2 rad, 1 s each, a = 1 rad/s²: the inner lines run at 0.2 rad/s and
    // meet without a corner, so via 2 is passed exactly; the first line (Craig eq. 7.29) runs
    // at Δ/(h − x) with x = Δ/(a(h + √(h² − 2Δ/a))), so via 1 (and, mirrored, via 3) is off
    // by (Δv)²/(8a).
    let points: Vec<Vec<f64>> = (0..5).map(|k| vec![0.2 * k as f64]).collect();
    let traj = ParabolicBlend::with_durations(&points, &[1.0; 4], 1.0).unwrap();
    assert_eq!(traj.knot_times(), &[0.0, 1.0, 2.0, 3.0, 4.0]);
    assert!((traj.position(2.0)[0] - 0.4).abs() < 1e-12);
    let x = 0.2 / (1.0 + (1.0_f64 - 0.4).sqrt());
    let dv = 0.2 / (1.0 - x) - 0.2;
    let off = dv * dv / 8.0;
    assert!(
        (traj.position(1.0)[0] - (0.2 - off)).abs() < 1e-12,
        "{:?}",
        traj.position(1.0)
    );
    assert!(
        (traj.position(3.0)[0] - (0.6 + off)).abs() < 1e-12,
        "{:?}",
        traj.position(3.0)
    );
    assert_rest_to_rest(&traj, &points[0], &points[4]);
}

#[test]
fn a_single_blend_segment_is_the_trapezoid_move() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for _ in 0..50 {
        let l = JointLimits {
            velocity: rng.gen_range(0.1..2.0),
            acceleration: rng.gen_range(0.1..4.0),
        };
        let (a, b) = (rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0));
        let points = [vec![a], vec![b]];
        let blend = ParabolicBlend::through(&points, &[l], l.acceleration).unwrap();
        let lspb = PointToPoint::new(&[a], &[b], &[l], Profile::Trapezoid).unwrap();
        assert!((blend.duration() - lspb.duration()).abs() <= 1e-9 * lspb.duration());
        for t in sample_times(lspb.duration()) {
            let t = t.min(blend.duration());
            let pairs = [
                (blend.position(t)[0], lspb.position(t)[0], 1.0),
                (blend.velocity(t)[0], lspb.velocity(t)[0], l.velocity),
                (
                    blend.acceleration(t)[0],
                    lspb.acceleration(t)[0],
                    l.acceleration,
                ),
            ];
            for (x, y, scale) in pairs {
                assert!((x - y).abs() <= 1e-7 * scale, "at {t} s: {x} vs {y}");
            }
        }
    }
    // Several joints, one set of limits: the same duration as the synchronised trapezoid.
    for _ in 0..20 {
        let limits = same_limits(0.7, 1.3, 7);
        let (a, b) = (random_q(&mut rng), random_q(&mut rng));
        let blend = ParabolicBlend::through(&[a.clone(), b.clone()], &limits, 1.3).unwrap();
        let lspb = PointToPoint::new(&a, &b, &limits, Profile::Trapezoid).unwrap();
        assert!((blend.duration() - lspb.duration()).abs() <= 1e-9 * lspb.duration());
    }
}

#[test]
fn a_weak_blend_is_refused_with_fixed_times_and_stretched_otherwise() {
    let points = vec![
        vec![0.0, 0.0],
        vec![1.0, -0.5],
        vec![0.2, 0.4],
        vec![1.0, 1.0],
    ];
    let durations = [2.0, 2.0, 2.0];
    // The report's way: via times given. Strong blends fit; weak ones do not.
    let ok = ParabolicBlend::with_durations(&points, &durations, 5.0).unwrap();
    assert!((ok.duration() - 6.0).abs() < 1e-12);
    assert_rest_to_rest(&ok, &points[0], &points[3]);
    let weak = ParabolicBlend::with_durations(&points, &durations, 0.2);
    assert!(
        matches!(weak, Err(TrajectoryError::BlendTooWeak { .. })),
        "{weak:?}"
    );
    // A single segment too short for its blend: h² < 4|Δ|/a.
    let short = ParabolicBlend::with_durations(&points[..2], &[1.0], vec![3.9, 100.0]);
    assert_eq!(
        short.unwrap_err(),
        TrajectoryError::BlendTooWeak {
            joint: 0,
            segment: 0
        }
    );
    // Timed to the limits: a weak blend only stretches the segments.
    let limits = same_limits(1.0, 5.0, 2);
    let fast = ParabolicBlend::through(&points, &limits, 5.0).unwrap();
    let slow = ParabolicBlend::through(&points, &limits, 0.2).unwrap();
    assert!(slow.duration() > 3.0 * fast.duration());
    assert_good(&slow, &points, &limits);
    for a in slow.blend_accelerations() {
        assert!((a - 0.2).abs() < 1e-12, "{a} rad/s^2");
    }
}

/// The segment that `with_durations` names as too short for joint 0's blends.
fn weak_segment(points: &[Vec<f64>], durations: &[f64], a: f64) -> usize {
    match ParabolicBlend::with_durations(points, durations, a) {
        Err(TrajectoryError::BlendTooWeak { joint: 0, segment }) => segment,
        other => panic!("{other:?}"),
    }
}

#[test]
fn blends_with_given_times_name_the_segment_that_does_not_fit() {
    // Blends at two vias 0.5 s apart that overlap (the end blends fit): the middle segment.
    let zigzag = [vec![0.0], vec![1.0], vec![0.0], vec![1.0]];
    assert_eq!(weak_segment(&zigzag, &[2.0, 0.5, 2.0], 2.0), 1);
    ParabolicBlend::with_durations(&zigzag, &[2.0, 0.5, 2.0], 6.0).unwrap();
    // Out and back: the end blends fit, the via's blend (wider) overlaps the first one.
    let back = [vec![0.0], vec![1.0], vec![0.0]];
    assert_eq!(weak_segment(&back, &[1.0, 1.0], 2.6), 0);
    ParabolicBlend::with_durations(&back, &[1.0, 1.0], 3.0).unwrap();
    // Through a via without a change of speed (no blend there): the first end blend cannot
    // reach its line in its segment, and that segment is named.
    let straight = [vec![0.0], vec![1.0], vec![2.0]];
    assert_eq!(weak_segment(&straight, &[1.0, 1.0], 1.0), 0);
    // The same at the last end: a first segment of 2 rad timed (by bisection on Craig's
    // `2a·x·(h − x) = |Δ|`) so that its line runs at 2 rad/s, the speed of the last line when
    // its blend (a = 1.9 < 2|Δ|/h²) takes half of its 1 s segment: again no blend at the via.
    let a = 1.9;
    let corner = |h: f64| 2.0 / (a * (h + (h * h - 2.0 * 2.0 / a).sqrt()));
    let (mut lo, mut hi) = (1.5, 1.6);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid - corner(mid) < 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let to_last = [vec![0.0], vec![2.0], vec![3.0]];
    assert_eq!(weak_segment(&to_last, &[lo, 1.0], a), 1);
    // Exactly at the fit, within the relative slack (1e-9 of the segment): a 1000 s segment
    // whose blends overlap by 5e-10 of it is accepted; by 5e-9 of it, refused.
    for (overlap, fits) in [(5e-10, true), (5e-9, false)] {
        let a = 4.0 * 1.0 / (1000.0f64.powi(2) * (1.0 + overlap));
        let got = ParabolicBlend::with_durations(&[vec![0.0], vec![1.0]], &[1000.0], a);
        assert_eq!(got.is_ok(), fits, "overlap {overlap}: {got:?}");
    }
}

#[test]
fn reversals_grow_their_segment_but_never_past_the_bound_where_blends_fit() {
    // Out and back at each via: the reversing blends overlap on the middle segment at its
    // speed-limited time |Δ|/V, so it grows, but never past 2V/a, where blends of at most V/a
    // each side always fit (V ≠ 1, so that the bound's V counts).
    for (v, a) in [(2.0, 0.2), (0.5, 0.25)] {
        let d = 0.5 * v * v / a;
        let zigzag = vec![vec![0.0], vec![d], vec![0.0], vec![d]];
        let limits = same_limits(v, 5.0, 1);
        let b = ParabolicBlend::through(&zigzag, &limits, a).unwrap();
        assert_good(&b, &zigzag, &limits);
        let middle = b.knot_times()[2] - b.knot_times()[1];
        let bound = 2.0 * v / a;
        assert!(
            middle > d / v && middle <= bound * (1.0 + 1e-9),
            "{middle} s: not grown from {} s, or past {bound} s",
            d / v
        );
    }
}

#[test]
fn blends_timed_to_the_limits_always_fit_however_weak_or_crowded() {
    // Many vias, weak blends, and crowded ones (vias close together): `through` grows the
    // segments until every blend fits, over as many rounds as that takes.
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for case in 0..200 {
        let n = rng.gen_range(3..9);
        let points: Vec<Vec<f64>> = (0..n)
            .map(|_| (0..2).map(|_| rng.gen_range(-1.0..1.0)).collect())
            .collect();
        let limits = same_limits(rng.gen_range(0.2..3.0), 5.0, 2);
        let a = rng.gen_range(0.01..5.0);
        let b = ParabolicBlend::through(&points, &limits, a)
            .unwrap_or_else(|e| panic!("case {case}: {e:?} ({points:?}, a = {a})"));
        assert_good(&b, &points, &limits);
    }
}

#[test]
fn blends_through_a_via_on_the_way_are_the_trapezoid_move() {
    // A via halfway along a straight move: each half starts at its end segment's lower bound
    // (accelerate at a to the line through the next waypoint: a triangle below V, else up to V
    // and on), the line speeds match at the via, so no segment grows and the whole is the
    // trapezoid (or triangle) move from end to end at V and a.
    for (d, v, a) in [
        (10.0, 1.0, 1.0),
        (3.0, 1.5, 0.6),
        (0.2, 1.0, 1.0),
        (0.05, 2.0, 3.0),
    ] {
        let points = [vec![0.0], vec![d / 2.0], vec![d]];
        let limits = [JointLimits {
            velocity: v,
            acceleration: a,
        }];
        let b = ParabolicBlend::through(&points, &limits, a).unwrap();
        let p2p = PointToPoint::new(&points[0], &points[2], &limits, Profile::Trapezoid).unwrap();
        let want = if d * a > v * v {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        };
        assert!(
            (b.duration() - want).abs() <= 1e-9 * want,
            "{d} rad: {} s, want {want} s",
            b.duration()
        );
        for t in sample_times(want) {
            let (x, y) = (b.position(t)[0], p2p.position(t)[0]);
            assert!(
                (x - y).abs() <= 1e-9 * d,
                "{d} rad at {t} s: {x} against {y}"
            );
        }
    }
}

#[test]
fn blend_acceleration_errors_are_typed() {
    let points = vec![vec![0.0, 0.0], vec![1.0, 1.0]];
    let limits = same_limits(1.0, 2.0, 2);
    assert_eq!(
        ParabolicBlend::through(&points, &limits, 2.5).unwrap_err(),
        TrajectoryError::BlendAboveLimit {
            joint: 0,
            blend: 2.5,
            limit: 2.0
        }
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = ParabolicBlend::through(&points, &limits, vec![1.0, bad]).unwrap_err();
        assert!(
            matches!(err, TrajectoryError::BadBlendAcceleration { joint: 1, .. }),
            "{bad}: {err:?}"
        );
    }
    assert_eq!(
        ParabolicBlend::through(&points, &limits, vec![1.0]).unwrap_err(),
        TrajectoryError::DimensionMismatch {
            expected: 2,
            got: 1
        }
    );
    // Durations: one per segment.
    assert_eq!(
        ParabolicBlend::with_durations(&points, &[1.0, 1.0], 1.0).unwrap_err(),
        TrajectoryError::DimensionMismatch {
            expected: 1,
            got: 2
        }
    );
    for bad in [0.0, -1.0, f64::NAN] {
        let err = ParabolicBlend::with_durations(&points, &[bad], 1.0).unwrap_err();
        assert!(matches!(
            err,
            TrajectoryError::BadDuration { segment: 0, .. }
        ));
    }
    assert_eq!(
        ParabolicBlend::through(&points[..1], &limits, 1.0).unwrap_err(),
        TrajectoryError::TooFewWaypoints(1)
    );
}

// ---------------------------------------------------------------- Cartesian line

/// A bent configuration of the stationarm, rad.
const BENT: [f64; 7] = [0.3, 0.2, 0.5, 1.6, 0.7, -0.1, 0.4];
/// A nearly straight configuration, rad: lines here curve strongly in joint space
/// (`max|q''| ≈ 3·max|q'|` for a lift-off).
const NEAR_STRAIGHT: [f64; 7] = [0.1, 0.3, 0.2, 0.3, 0.2, 0.2, 0.1];

/// The stationarm's foot moved by `offset` (m, in its own frame) from `q0`.
fn line_from(
    q0: [f64; 7],
    offset: (f64, f64, f64),
    limits: &[JointLimits],
    profile: Profile,
    speed: f64,
    grid: f64,
) -> CartesianLine {
    let chain = fixtures::stationarm();
    let start = chain.fk(&q0).unwrap();
    let goal = start * nalgebra::Translation3::new(offset.0, offset.1, offset.2);
    let solver = IkSolver::default();
    CartesianLine::new(&chain, &solver, &q0, &goal, limits, profile, speed, grid).unwrap()
}

/// The foot moved by `offset` from [`BENT`].
fn line(
    offset: (f64, f64, f64),
    limits: &[JointLimits],
    profile: Profile,
    speed: f64,
    grid: f64,
) -> (CartesianLine, [f64; 7]) {
    (line_from(BENT, offset, limits, profile, speed, grid), BENT)
}

/// 4 cm along the foot's own axis: a lift-off.
const LIFT_OFF: (f64, f64, f64) = (0.0, 0.0, 0.04);

/// `velocity()`, `acceleration()` and the finite difference of `velocity()` over `window`
/// seconds (the line is piecewise linear on its grid, so its velocity steps at every grid
/// point: the window spans many cells) within the limits, with `fd_slack` relative slack.
fn assert_line_within_limits(
    line: &CartesianLine,
    limits: &[JointLimits],
    window: f64,
    fd_slack: f64,
) {
    let t_end = line.duration();
    for t in sample_times(t_end) {
        let (v, a) = (line.velocity(t), line.acceleration(t));
        for (j, l) in limits.iter().enumerate() {
            assert!(v[j].abs() <= l.velocity * (1.0 + 1e-9), "joint {j}: {v:?}");
            assert!(
                a[j].abs() <= l.acceleration * (1.0 + 1e-9),
                "joint {j}: {a:?}"
            );
        }
        if t + window <= t_end {
            let (v0, v1) = (line.velocity(t), line.velocity(t + window));
            for (j, l) in limits.iter().enumerate() {
                let fd = (v1[j] - v0[j]) / window;
                assert!(
                    fd.abs() <= l.acceleration * (1.0 + fd_slack),
                    "joint {j} at {t} s: {fd} rad/s^2"
                );
            }
        }
    }
}

#[test]
fn cartesian_line_is_straight_and_within_limits() {
    let chain = fixtures::stationarm();
    let limits = same_limits(0.5, 0.8, 7);
    for profile in PROFILES {
        let (line, q0) = line(LIFT_OFF, &limits, profile, 0.03, 0.0005);
        let goal_q = line.end().to_vec();
        assert_rest_to_rest(&line, &q0, &goal_q);
        assert_synchronised(&line, &diff(&q0, &goal_q), &diff(&q0, &goal_q));
        let start = chain.fk(&q0).unwrap();
        let goal = chain.fk(&goal_q).unwrap();
        let dir = (goal.translation.vector - start.translation.vector).normalize();
        for t in sample_times(line.duration()) {
            let tip = chain.fk(&line.position(t)).unwrap();
            let off = tip.translation.vector - start.translation.vector;
            let lateral = (off - dir * off.dot(&dir)).norm();
            assert!(lateral < 1e-6, "foot leaves the line by {lateral} m");
            let turn = (tip.rotation * start.rotation.inverse()).angle();
            assert!(turn < 1e-6, "foot turns by {turn} rad on a straight line");
        }
        assert!((goal.translation.vector - start.translation.vector).norm() > 0.04 - 1e-6);
        assert_line_within_limits(&line, &limits, 0.02, 1e-3);
        assert!(
            line.duration() >= 0.04 / 0.03,
            "faster than the Cartesian speed limit"
        );
    }
}

#[test]
fn curved_cartesian_lines_keep_the_curvature_term_within_the_limit() {
    // Near the straight arm a lift-off curves in joint space (q'' ≈ 3 q').
    let limits = same_limits(0.5, 0.8, 7);
    for offset in [LIFT_OFF, (0.1, 0.0, 0.0), (0.0, 0.1, 0.0)] {
        for profile in PROFILES {
            let line = line_from(NEAR_STRAIGHT, offset, &limits, profile, 0.03, 0.0005);
            assert_rest_to_rest(&line, &NEAR_STRAIGHT, line.end());
            assert_line_within_limits(&line, &limits, 0.02, 0.02);
        }
    }
    // This 18 cm line passes near a singularity: the ṡ²·q'' term of q̈ binds, and a time law
    // that bounded only s̈·q' would reach ~9 times the acceleration limit. The line is slow
    // there (one 0.1 mm cell takes longer than 50 ms), so velocity() steps once per window.
    let chain = fixtures::stationarm();
    let q0 = [0.476, 0.020, 1.032, 1.098, -1.498, 0.287, 0.474];
    let start = chain.fk(&q0).unwrap();
    let target = start.translation.vector + nalgebra::Vector3::new(-0.016, 0.1269, -0.1226);
    let goal = nalgebra::Isometry3::from_parts(target.into(), start.rotation);
    let limits = same_limits(2.0, 0.8, 7);
    let solver = IkSolver::default();
    for profile in PROFILES {
        let line =
            CartesianLine::new(&chain, &solver, &q0, &goal, &limits, profile, 0.1, 0.0001).unwrap();
        assert_rest_to_rest(&line, &q0, line.end());
        assert_line_within_limits(&line, &limits, 0.05, 0.02);
    }
}

#[test]
fn cartesian_line_acceleration_is_the_derivative_of_its_velocity() {
    // On a 20 µm grid the steps of velocity() are small: over 50 ms windows its change must
    // equal the integral of acceleration() (midpoint rule, 1000 points) to 0.5 % of the limit.
    // The ṡ²·q'' part alone is ~2.5 % of the limit in the cruise of this line, s̈·q' ~50 %.
    let limits = same_limits(0.5, 0.8, 7);
    for profile in PROFILES {
        let (line, _) = line(LIFT_OFF, &limits, profile, 0.03, 0.00002);
        let (t_end, window) = (line.duration(), 0.05);
        let mut t = 0.0;
        while t + window <= t_end {
            let (v0, v1) = (line.velocity(t), line.velocity(t + window));
            let mut integral = [0.0; 7];
            for k in 0..1000 {
                let a = line.acceleration(t + window * (k as f64 + 0.5) / 1000.0);
                for j in 0..7 {
                    integral[j] += a[j] * window / 1000.0;
                }
            }
            for (j, l) in limits.iter().enumerate() {
                let change = v1[j] - v0[j];
                assert!(
                    (change - integral[j]).abs() <= 0.005 * l.acceleration * window,
                    "joint {j} at {t:.3} s: velocity() changes by {change} rad/s, \
                     acceleration() integrates to {}",
                    integral[j]
                );
            }
            t += 0.01;
        }
    }
}

// ---------------------------------------------------------------- errors and runaways

#[test]
fn limits_of_zero_nan_or_infinity_are_typed_errors() {
    let (a, b) = (vec![0.0; 3], vec![1.0; 3]);
    let good = JointLimits {
        velocity: 1.0,
        acceleration: 1.0,
    };
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        for limit in [
            JointLimits {
                velocity: bad,
                ..good
            },
            JointLimits {
                acceleration: bad,
                ..good
            },
        ] {
            let limits = [good, limit, good];
            let want = TrajectoryError::BadLimit { joint: 1 };
            for profile in PROFILES {
                assert_eq!(
                    PointToPoint::new(&a, &b, &limits, profile).unwrap_err(),
                    want
                );
            }
            let points = [a.clone(), b.clone()];
            assert_eq!(CubicSpline::through(&points, &limits).unwrap_err(), want);
            assert_eq!(
                ParabolicBlend::through(&points, &limits, 0.5).unwrap_err(),
                want
            );
        }
    }
    let err = PointToPoint::new(&a, &[1.0, f64::NAN, 0.0], &[good; 3], Profile::Trapezoid);
    assert_eq!(
        err.unwrap_err(),
        TrajectoryError::NonFiniteWaypoint {
            waypoint: 1,
            joint: 1
        }
    );
}

#[test]
fn durations_are_finite_and_positive_for_tiny_moves() {
    let limits = same_limits(0.5, 0.8, 2);
    for tiny in [1e-9, 1e-15, 1e-100, 1e-300, 5e-324] {
        let (a, b) = (vec![0.0, -0.2], vec![tiny, -0.2]);
        let points = [a.clone(), b.clone()];
        let mut trajs: Vec<Box<dyn JointTrajectory>> = PROFILES
            .iter()
            .map(|&p| Box::new(PointToPoint::new(&a, &b, &limits, p).unwrap()) as _)
            .collect();
        trajs.push(Box::new(CubicSpline::through(&points, &limits).unwrap()));
        trajs.push(Box::new(
            ParabolicBlend::through(&points, &limits, 0.8).unwrap(),
        ));
        for traj in &trajs {
            let d = traj.duration();
            assert!(
                d.is_finite() && d > 0.0,
                "{tiny} rad: duration {d} s, {traj:?}"
            );
            assert_rest_to_rest(traj.as_ref(), &a, &b);
            for t in sample_times(d) {
                assert!(traj.position(t).iter().all(|q| q.is_finite()));
                assert!(traj.velocity(t).iter().all(|v| v.is_finite()));
                assert!(traj.acceleration(t).iter().all(|v| v.is_finite()));
            }
        }
    }
}

#[test]
fn waypoints_that_do_not_move_give_a_trajectory_at_rest() {
    let q = vec![0.4; 3];
    let limits = same_limits(0.5, 0.8, 3);
    let points = vec![q.clone(); 4];
    let trajs: [Box<dyn JointTrajectory>; 2] = [
        Box::new(CubicSpline::through(&points, &limits).unwrap()),
        Box::new(ParabolicBlend::through(&points, &limits, 0.8).unwrap()),
    ];
    for traj in &trajs {
        assert!(traj.duration().is_finite() && traj.duration() > 0.0);
        for t in sample_times(traj.duration()) {
            assert_eq!(traj.position(t), q, "{traj:?}");
            assert_eq!(traj.velocity(t), vec![0.0; 3]);
        }
    }
}

#[test]
fn absurdly_slow_limits_give_long_finite_durations_or_typed_errors() {
    let (a, b) = (vec![0.0, 0.0], vec![1.0, -2.0]);
    let points = [a.clone(), vec![0.5, 0.5], b.clone()];
    let slow = same_limits(1e-12, 1e-12, 2);
    let p2p = PointToPoint::new(&a, &b, &slow, Profile::Trapezoid).unwrap();
    assert!(p2p.duration().is_finite() && p2p.duration() >= 2e12);
    let spline = CubicSpline::through(&points, &slow).unwrap();
    assert!(spline.duration().is_finite() && spline.duration() >= 2e12);
    let blend = ParabolicBlend::through(&points, &slow, 1e-12).unwrap();
    assert!(blend.duration().is_finite() && blend.duration() >= 2e12);
    assert_rest_to_rest(&blend, &a, &b);
    // So slow that the duration overflows: typed errors, not infinities.
    let none = same_limits(5e-324, 1.0, 2);
    let want = TrajectoryError::DurationNotFinite;
    assert_eq!(
        PointToPoint::new(&a, &b, &none, Profile::Trapezoid).unwrap_err(),
        want
    );
    assert_eq!(CubicSpline::through(&points, &none).unwrap_err(), want);
    assert_eq!(
        ParabolicBlend::through(&points, &none, 1.0).unwrap_err(),
        want
    );
}

#[test]
fn cartesian_lines_refuse_runaway_grids_and_bad_parameters() {
    let chain = fixtures::stationarm();
    let solver = IkSolver::default();
    let limits = same_limits(0.5, 0.8, 7);
    let q0 = [0.3, 0.2, 0.5, 1.6, 0.7, -0.1, 0.4];
    let goal = chain.fk(&q0).unwrap() * nalgebra::Translation3::new(0.0, 0.0, 0.04);
    let line = |speed: f64, grid: f64| {
        CartesianLine::new(
            &chain,
            &solver,
            &q0,
            &goal,
            &limits,
            Profile::Trapezoid,
            speed,
            grid,
        )
    };
    // A grid of 4·10^10 points is refused before anything is allocated or solved.
    for grid in [1e-12, 1e-300, 0.04 / MAX_GRID_POINTS as f64] {
        let err = line(0.03, grid).unwrap_err();
        assert!(
            matches!(err, TrajectoryError::GridTooFine { .. }),
            "{err:?}"
        );
    }
    for (speed, grid) in [(0.0, 1e-3), (f64::NAN, 1e-3), (0.03, 0.0), (0.03, -1e-3)] {
        let err = line(speed, grid).unwrap_err();
        assert!(
            matches!(err, TrajectoryError::BadLineParameter { .. }),
            "{err:?}"
        );
    }
    // A speed of 1e-12 m/s: a long but finite duration (not bounded here), built at once.
    let slow = line(1e-12, 1e-3).unwrap();
    assert!(slow.duration().is_finite() && slow.duration() >= 0.04 / 1e-12);
}

/// The stationarm's foot moved by `offset` (m, in its own frame) from [`BENT`] on a grid of
/// `grid` m, with lax limits: the line or why not.
fn try_line(offset: (f64, f64, f64), grid: f64) -> Result<CartesianLine, TrajectoryError> {
    let chain = fixtures::stationarm();
    let start = chain.fk(&BENT).unwrap();
    let goal = start * nalgebra::Translation3::new(offset.0, offset.1, offset.2);
    let limits = same_limits(0.5, 0.8, 7);
    let solver = IkSolver::default();
    CartesianLine::new(
        &chain,
        &solver,
        &BENT,
        &goal,
        &limits,
        Profile::Trapezoid,
        0.03,
        grid,
    )
}

#[test]
fn a_line_out_of_reach_fails_where_the_reach_ends_and_not_before() {
    // Two metres out along the foot's axis from a 0.62 m arm: the IK stops part of the way.
    let err = try_line((0.0, 0.0, 2.0), 0.001).unwrap_err();
    let TrajectoryError::LineNotTrackable { fraction, .. } = err else {
        panic!("{err:?}")
    };
    assert!(fraction > 0.0 && fraction < 50.0, "{fraction} %");
    // The line up to two cells before that point is followed.
    let reached = 2.0 * fraction / 100.0 - 0.002;
    try_line((0.0, 0.0, reached), 0.001).unwrap();
}

#[test]
fn a_grid_too_coarse_to_follow_is_refused_as_a_jump_saying_where() {
    // 30 cm sideways in two cells: the first grid point is already far from the start.
    let err = try_line((0.3, 0.0, 0.0), 0.15).unwrap_err();
    let TrajectoryError::LineDiscontinuous { fraction, jump } = err else {
        panic!("{err:?}")
    };
    assert_eq!(fraction, 50.0);
    assert!(jump > 0.25, "{jump} rad");
    // On a fine grid the same line is followed.
    try_line((0.3, 0.0, 0.0), 0.001).unwrap();
}

/// A lift-off of 1 cm near the straight arm (curved in joint space) on `cells` grid cells.
fn short_lift(cells: usize, limits: &[JointLimits]) -> CartesianLine {
    let grid = 0.01001 / cells as f64;
    line_from(
        NEAR_STRAIGHT,
        (0.0, 0.0, 0.01),
        limits,
        Profile::Trapezoid,
        0.03,
        grid,
    )
}

#[test]
fn lines_of_one_and_two_cells_report_the_acceleration_of_their_grid() {
    // Grid points q₀, q₁ (at half time: the law is symmetric), q₂ (two cells) or the midpoint
    // (one cell). The first cell's slope is 2·(q₁ − q₀); the curvature 4·(q₂ − 2q₁ + q₀) on both
    // cells (zero for one cell), so q̈ = s̈·q' + ṡ²·q''.
    let limits = same_limits(0.5, 0.8, 7);
    for cells in [1usize, 2] {
        let line = short_lift(cells, &limits);
        let t_end = line.duration();
        let (q0, q1, q2) = (
            line.position(0.0),
            line.position(t_end / 2.0),
            line.end().to_vec(),
        );
        let slope: Vec<f64> = (0..7).map(|j| 2.0 * (q1[j] - q0[j])).collect();
        let curv: Vec<f64> = (0..7)
            .map(|j| 4.0 * (q2[j] - 2.0 * q1[j] + q0[j]))
            .collect();
        let curved = curv.iter().any(|c| c.abs() > 1e-3);
        assert_eq!(curved, cells == 2, "{cells} cells: {curv:?}");
        // In the first cell (before half time): ṡ from the velocity, s̈·q' as its derivative.
        let j = (0..7)
            .max_by(|&a, &b| slope[a].abs().total_cmp(&slope[b].abs()))
            .unwrap();
        for k in 0..20 {
            let t = t_end * (0.05 + 0.4 * k as f64 / 20.0);
            let (v, a, h) = (line.velocity(t), line.acceleration(t), 1e-6);
            let dv = diff(&line.velocity(t - h), &line.velocity(t + h));
            let ds = v[j] / slope[j];
            for i in 0..7 {
                let want = dv[i] / (2.0 * h) + ds * ds * curv[i];
                assert!(
                    (a[i] - want).abs() <= 1e-6 * (1.0 + want.abs()),
                    "{cells} cells, joint {i} at {t} s: {} against {want}",
                    a[i]
                );
            }
        }
    }
}

#[test]
fn cartesian_line_velocity_is_the_derivative_of_its_position() {
    // Positions are linear in s within a grid cell, so the central difference over a window
    // far shorter than a cell is the cell's slope times ṡ; a window across a grid point mixes
    // two neighbouring slopes, which differ by far less than the tolerance here.
    let limits = same_limits(0.5, 0.8, 7);
    for profile in PROFILES {
        let (line, _) = line(LIFT_OFF, &limits, profile, 0.03, 0.0005);
        let h = 1e-7 * line.duration();
        for t in sample_times(line.duration()) {
            if t < h || t > line.duration() - h {
                continue;
            }
            let fd = diff(&line.position(t - h), &line.position(t + h));
            let v = line.velocity(t);
            for (j, l) in limits.iter().enumerate() {
                let d = fd[j] / (2.0 * h);
                assert!(
                    (d - v[j]).abs() <= 1e-3 * l.velocity,
                    "{profile:?}, joint {j} at {t} s: velocity() {} but d/dt position() {d}",
                    v[j]
                );
            }
        }
    }
}

#[test]
fn a_lines_curvature_is_interpolated_across_each_cell() {
    // Three cells: half time (s = 1/2, the law is symmetric) is the middle of the middle cell,
    // where q'' is the mean of the second differences at its two grid points. The grid points
    // are found where velocity() turns to the next cell's slope.
    let limits = same_limits(0.5, 0.8, 7);
    let line = short_lift(3, &limits);
    let t_end = line.duration();
    let unit = |v: Vec<f64>| {
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        v.into_iter().map(|x| x / n).collect::<Vec<f64>>()
    };
    let first = unit(line.velocity(1e-3 * t_end));
    let in_first_cell = |t: f64| {
        let d = diff(&first, &unit(line.velocity(t)));
        d.iter().all(|x| x.abs() < 1e-9)
    };
    let (mut lo, mut hi) = (1e-3 * t_end, 0.5 * t_end);
    assert!(in_first_cell(lo) && !in_first_cell(hi));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if in_first_cell(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let q = [
        line.position(0.0),
        line.position(lo),
        line.position(t_end - lo),
        line.end().to_vec(),
    ];
    let second = |k: usize, j: usize| 9.0 * (q[k + 1][j] - 2.0 * q[k][j] + q[k - 1][j]);
    let t = 0.5 * t_end;
    let (v, a) = (line.velocity(t), line.acceleration(t));
    let j = (0..7)
        .max_by(|&x, &y| v[x].abs().total_cmp(&v[y].abs()))
        .unwrap();
    let ds = v[j] / (3.0 * (q[2][j] - q[1][j]));
    let h = 1e-6;
    let dv = diff(&line.velocity(t - h), &line.velocity(t + h));
    let mut differs = false;
    for i in 0..7 {
        let (c1, c2) = (second(1, i), second(2, i));
        differs |= (c1 - c2).abs() > 1e-3 * (c1.abs() + c2.abs());
        let want = dv[i] / (2.0 * h) + ds * ds * 0.5 * (c1 + c2);
        assert!(
            (a[i] - want).abs() <= 1e-6 * (1.0 + want.abs()),
            "joint {i}: {} against {want} (grid curvatures {c1}, {c2})",
            a[i]
        );
    }
    assert!(differs, "the two grid points' curvatures should differ");
}
