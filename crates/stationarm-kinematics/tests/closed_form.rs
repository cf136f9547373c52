//! Closed-form IK (`stationarm_kinematics::closed_form`): structure detection, the branches at
//! a held roll, the redundant seven-joint solve against the numeric solver, continuity along a
//! Cartesian line, the success rate on 10,000 random poses, and (ignored) the comparison with the
//! numeric solver at length. Timings are the bench's (`cargo run --release --bin bench`).

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

use nalgebra::{DMatrix, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm_kinematics::closed_form::RedundantUr;
use stationarm_kinematics::fixtures::{self, STATIONARM_DH};
use stationarm_kinematics::{Chain, DhRow, DhTable, IkOptions, IkSolver, Joint, POSE_TOLERANCE};

const TAU: f64 = std::f64::consts::TAU;

/// The numeric solver alone (the default one now tries the closed form first).
fn numeric_only() -> IkSolver {
    IkSolver::new(IkOptions {
        closed_form: false,
        ..IkOptions::default()
    })
}

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .limits()
        .iter()
        .map(|&(lo, hi)| rng.gen_range(lo.max(-TAU)..=hi.min(TAU)))
        .collect()
}

/// `q` moved by up to `by` rad per joint, kept within limits.
fn near(chain: &Chain, q: &[f64], by: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    q.iter()
        .zip(chain.limits())
        .map(|(v, (lo, hi))| (v + rng.gen_range(-by..=by)).clamp(lo, hi))
        .collect()
}

/// Larger of the position (m) and orientation (rad) residuals.
fn residual(chain: &Chain, q: &[f64], target: &Isometry3<f64>) -> f64 {
    let t = chain.fk(q).unwrap();
    let dp = (t.translation.vector - target.translation.vector).norm();
    let dr = (target.rotation * t.rotation.inverse()).angle();
    dp.max(dr)
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// `a` and `b` equal modulo full turns, joint by joint, within `tol`.
fn same_angles(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).rem_euclid(TAU);
        d.min(TAU - d) <= tol
    })
}

/// The stationarm's table with `edit` applied to its rows.
fn edited_stationarm(edit: impl FnOnce(&mut Vec<DhRow>)) -> Chain {
    let mut table = DhTable::from_toml_str(STATIONARM_DH).unwrap();
    edit(&mut table.rows);
    table.to_chain().unwrap()
}

/// `chain` with joint `i`'s axis tilted by `angle` about its frame's x axis.
fn tilted(chain: &Chain, i: usize, angle: f64) -> Chain {
    let mut joints: Vec<Joint> = chain.joints().to_vec();
    let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle);
    joints[i].axis = Unit::new_normalize(turn * joints[i].axis.into_inner());
    Chain::new(*chain.base(), joints).unwrap()
}

/// Unit null vector of the 6 × 7 Jacobian at `q` (cofactor expansion): the self-motion
/// direction.
fn self_motion(chain: &Chain, q: &[f64]) -> Vec<f64> {
    let (_, jac) = chain.jacobian(q).unwrap();
    let j = DMatrix::from_column_slice(6, 7, jac.as_slice());
    let n: Vec<f64> = (0..7)
        .map(|i| {
            let minor = j.clone().remove_column(i);
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            sign * minor.determinant()
        })
        .collect();
    let norm = n.iter().map(|v| v * v).sum::<f64>().sqrt();
    n.iter().map(|v| v / norm).collect()
}

/// Whether some joint of `q` is within `tol` of one of its limits.
fn at_a_limit(chain: &Chain, q: &[f64], tol: f64) -> bool {
    q.iter()
        .zip(chain.limits())
        .any(|(v, (lo, hi))| (v - lo).abs() < tol || (hi - v).abs() < tol)
}

#[test]
fn detects_the_stationarm_from_either_foot() {
    for chain in [fixtures::stationarm(), fixtures::stationarm().reversed()] {
        let ur = RedundantUr::detect(&chain).expect("Tianhe layout detected");
        // Either roll can be held: the shoulder roll first (foot A's view), else the other.
        assert_eq!(ur.redundant_joints(), vec![0, 6]);
    }
}

#[test]
fn rejects_chains_without_the_structure() {
    let seed = fixtures::seed_report();
    assert!(RedundantUr::detect(&seed).is_none());
    // A planar 6R arm: all axes parallel.
    let planar = DhTable::standard(
        (0..6)
            .map(|i| DhRow::mm_deg(format!("j{i}"), 100.0, 0.0, 0.0, 0.0))
            .collect(),
    )
    .to_chain()
    .unwrap();
    assert!(RedundantUr::detect(&planar).is_none());
    // The elbow's axis tilted by 1 mrad: the pitch axes are no longer parallel.
    let stationarm = fixtures::stationarm();
    assert!(RedundantUr::detect(&tilted(&stationarm, 3, 1e-3)).is_none());
    // A 1 mm common normal between wrist yaw and wrist roll: no wrist centre at that end, but
    // the arm is still solvable holding the wrist roll (the shoulder end is intact) ...
    let wrist = edited_stationarm(|rows| rows[5].a = 1e-3);
    assert_eq!(
        RedundantUr::detect(&wrist).unwrap().redundant_joints(),
        vec![6]
    );
    // ... but not with the same offset at the shoulder end as well.
    let both = edited_stationarm(|rows| {
        rows[5].a = 1e-3;
        rows[0].a = 1e-3;
    });
    assert!(RedundantUr::detect(&both).is_none());
    // A generic seven-joint arm.
    let generic = DhTable::standard(
        [
            (0.0, 90.0, 300.0),
            (200.0, 0.0, 0.0),
            (150.0, -90.0, 50.0),
            (0.0, 90.0, 250.0),
            (30.0, -90.0, 0.0),
            (0.0, 90.0, 80.0),
            (0.0, 0.0, 60.0),
        ]
        .iter()
        .enumerate()
        .map(|(i, &(a, alpha, d))| DhRow::mm_deg(format!("j{i}"), a, alpha, d, 0.0))
        .collect(),
    )
    .to_chain()
    .unwrap();
    assert!(RedundantUr::detect(&generic).is_none());
}

/// With the redundant roll held, the six-joint closed form gives every branch: each reaches
/// the pose, one is the configuration the pose came from, and none repeats; from either foot
/// (the UR-type part in its own order, and seen from its tip).
#[test]
fn branches_at_a_held_roll_all_reproduce_the_pose() {
    let mut rng = rng(11);
    for chain in [fixtures::stationarm(), fixtures::stationarm().reversed()] {
        let ur = RedundantUr::detect(&chain).unwrap();
        let mut counts = [0usize; 9];
        for _ in 0..500 {
            let q = random_q(&chain, &mut rng);
            let target = chain.fk(&q).unwrap();
            let all = ur.solve_at(&chain, &target, q[0]);
            counts[all.len()] += 1;
            for s in &all {
                assert!(residual(&chain, s, &target) <= POSE_TOLERANCE, "{s:?}");
            }
            assert!(
                all.iter().any(|s| same_angles(s, &q, 1e-7)),
                "{q:?}: {all:?}"
            );
            for (i, a) in all.iter().enumerate() {
                assert!(all[..i].iter().all(|b| !same_angles(a, b, 1e-9)));
            }
        }
        // Branches come in pairs of roots; all 8 are real for most poses (not for all: the
        // 35 mm shoulder offset makes the flipped shoulder reach less).
        println!("branch counts 0..=8: {counts:?}");
        assert!(counts.iter().skip(1).step_by(2).all(|&c| c == 0));
        assert!(counts[8] > 250, "{counts:?}");
    }
}

#[test]
fn agrees_with_the_numeric_solver_from_nearby_starts() {
    let chain = fixtures::stationarm();
    let ur = RedundantUr::detect(&chain).unwrap();
    let numeric = numeric_only();
    let mut rng = rng(12);
    let (mut same, mut worst_same) = (0usize, 0.0f64);
    for _ in 0..150 {
        let q_true = random_q(&chain, &mut rng);
        let target = chain.fk(&q_true).unwrap();
        let q_start = near(&chain, &q_true, 0.03, &mut rng);
        let cf = ur.solve(&chain, &target, &q_start).expect("reachable");
        assert!(residual(&chain, &cf, &target) <= POSE_TOLERANCE);
        assert!(chain.within_limits(&cf, 0.0));
        let (d_cf, d_true) = (dist(&cf, &q_start), dist(&q_true, &q_start));
        assert!(d_cf <= d_true + 1e-9, "farther than the true configuration");
        // Stationary on the self-motion manifold: q − q_start is normal to it, to 1e-7 rad
        // (unless a joint limit holds it).
        let n = self_motion(&chain, &cf);
        let off: Vec<f64> = cf.iter().zip(&q_start).map(|(a, b)| a - b).collect();
        let along = n.iter().zip(&off).map(|(a, b)| a * b).sum::<f64>();
        if !at_a_limit(&chain, &cf, 1e-6) {
            assert!(along.abs() <= 1e-7, "not stationary: {along:e}");
        }
        let num = numeric.solve(&chain, &target, &q_start).expect("numeric");
        let d_num = dist(&num.q, &q_start);
        assert!(
            d_cf <= d_num + 1e-6,
            "closed form {d_cf} vs numeric {d_num}"
        );
        if (d_cf - d_num).abs() <= 1e-6 {
            // The same local minimum: the same configuration.
            same += 1;
            worst_same = worst_same.max(dist(&cf, &num.q));
        }
    }
    println!("same configuration as the numeric solver: {same}/150, worst {worst_same:e} rad");
    assert!(worst_same <= 1e-6, "{worst_same:e}");
    assert!(same >= 140, "{same}");
}

/// From a random start the closed form's grid finds the closest point the numeric solver's
/// starts find, or a closer one, but for a few poses where that point lies on a stretch of the
/// redundant roll narrower than the grid.
#[test]
fn rarely_farther_than_the_numeric_solver_from_random_starts() {
    let mut rng = rng(13);
    let numeric = numeric_only();
    let (mut farther, mut closer, mut n) = (0usize, 0usize, 0usize);
    for chain in [fixtures::stationarm(), fixtures::stationarm().reversed()] {
        let ur = RedundantUr::detect(&chain).unwrap();
        for _ in 0..120 {
            let target = chain.fk(&random_q(&chain, &mut rng)).unwrap();
            let q_start = random_q(&chain, &mut rng);
            let cf = ur.solve(&chain, &target, &q_start).expect("reachable");
            assert!(residual(&chain, &cf, &target) <= POSE_TOLERANCE);
            assert!(chain.within_limits(&cf, 0.0));
            let num = numeric.solve(&chain, &target, &q_start).expect("numeric");
            let (d_cf, d_num) = (dist(&cf, &q_start), dist(&num.q, &q_start));
            farther += usize::from(d_cf > d_num + 1e-6);
            closer += usize::from(d_cf < d_num - 1e-6);
            n += 1;
        }
    }
    println!("closed form closer than numeric on {closer}/{n} random starts, farther on {farther}");
    assert!(farther * 100 <= n, "farther on {farther}/{n}");
    assert!(closer * 4 >= n, "closer on only {closer}/{n}");
}

#[test]
fn branches_are_distinct_verified_and_sorted() {
    let chain = fixtures::stationarm();
    let ur = RedundantUr::detect(&chain).unwrap();
    let mut rng = rng(14);
    for _ in 0..20 {
        let target = chain.fk(&random_q(&chain, &mut rng)).unwrap();
        let q_start = random_q(&chain, &mut rng);
        let all = ur.branches(&chain, &target, &q_start);
        assert!(!all.is_empty());
        let d: Vec<f64> = all.iter().map(|q| dist(q, &q_start)).collect();
        assert!(d.windows(2).all(|w| w[0] <= w[1]));
        for (i, q) in all.iter().enumerate() {
            assert!(residual(&chain, q, &target) <= POSE_TOLERANCE && chain.within_limits(q, 0.0));
            assert!(all[..i].iter().all(|o| dist(o, q) > 1e-3));
        }
        let best = ur.solve(&chain, &target, &q_start).unwrap();
        assert!(d[0] <= dist(&best, &q_start) + 1e-9);
    }
}

/// The planner's step s0 -> s3 on the shipped station (foot B's pre-approach pose 0.3 m beside
/// foot A, level with it, from the home posture) clears only through some of the branches, so
/// all must be there: two mirror images with the rolls at ±π, equally close (the branch turns by
/// half a turn within 0.05 rad of either roll), and one that fits the limits only on a 0.02 rad
/// stretch of the roll (the shoulder pitch at its limit).
#[test]
fn the_branches_of_a_symmetric_pose_include_both_mirror_images() {
    let chain = fixtures::stationarm();
    let ur = RedundantUr::detect(&chain).unwrap();
    let [a, b, c] = [30.0, 100.0, 50.0].map(f64::to_radians); // the model's `home`
    let home = [0.0, 0.0, a, b, c, 0.0, 0.0];
    let all = ur.branches(&chain, &Isometry3::translation(-0.3, 0.0, 0.005), &home);
    let d0 = dist(&all[0], &home);
    for roll in [-TAU / 2.0, TAU / 2.0] {
        assert!(
            all.iter()
                .any(|q| (q[0] - roll).abs() < 1e-2 && (dist(q, &home) - d0).abs() < 1e-6),
            "no branch with the shoulder roll at {roll} as close as the first: {all:?}"
        );
    }
    let pitch_limit = chain.limits()[2].0;
    let at_limit = all.iter().any(|q| (q[2] - pitch_limit).abs() < 1e-2);
    assert!(
        at_limit,
        "no branch with the shoulder pitch at its limit: {all:?}"
    );
}

#[test]
fn follows_a_straight_line_without_joint_jumps() {
    let chain = fixtures::stationarm();
    let ur = RedundantUr::detect(&chain).unwrap();
    let mut rng = rng(15);
    let mut lines = 0;
    while lines < 12 {
        // A start well inside the limits and the workspace, a random direction.
        let q0: Vec<f64> = chain
            .limits()
            .iter()
            .map(|&(lo, hi)| rng.gen_range(0.6 * lo..=0.6 * hi))
            .collect();
        let start = chain.fk(&q0).unwrap();
        let dir = Vector3::new(rng.gen(), rng.gen(), rng.gen()).map(|v: f64| v - 0.5);
        let step = dir.normalize() * 0.5e-3;
        let ends = [start, Translation3::from(step * 80.0) * start];
        if ends.iter().any(|t| ur.solve(&chain, t, &q0).is_none()) {
            continue; // leaves the workspace: another line
        }
        let mut q = q0.clone();
        for k in 1..=80 {
            let target = Translation3::from(step * k as f64) * start;
            let next = ur.solve(&chain, &target, &q).expect("on the line");
            assert!(residual(&chain, &next, &target) <= POSE_TOLERANCE);
            let jump = next
                .iter()
                .zip(&q)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(jump <= 0.05, "line {lines}, step {k}: jump {jump} rad");
            q = next;
        }
        lines += 1;
    }
}

#[test]
fn solves_ten_thousand_random_poses_from_random_starts() {
    for (seed, chain) in [
        (16, fixtures::stationarm()),
        (17, fixtures::stationarm().reversed()),
    ] {
        let ur = RedundantUr::detect(&chain).unwrap();
        let mut rng = rng(seed);
        let n = 10_000;
        let (mut solved, mut worst) = (0usize, 0.0f64);
        for _ in 0..n {
            let target = chain.fk(&random_q(&chain, &mut rng)).unwrap();
            let q_start = random_q(&chain, &mut rng);
            if let Some(q) = ur.solve(&chain, &target, &q_start) {
                let r = residual(&chain, &q, &target);
                worst = worst.max(r);
                solved += usize::from(r <= POSE_TOLERANCE && chain.within_limits(&q, 0.0));
            }
        }
        let rate = solved as f64 / n as f64;
        println!(
            "solved {solved}/{n} ({:.2} %), worst residual {worst:.2e}",
            rate * 100.0
        );
        assert!(rate >= 0.9999, "{solved}/{n}");
        assert!(worst <= POSE_TOLERANCE);
    }
}

#[test]
fn refuses_bad_inputs_and_unreachable_targets() {
    let chain = fixtures::stationarm();
    let ur = RedundantUr::detect(&chain).unwrap();
    let target = chain.fk(&[0.1; 7]).unwrap();
    assert!(ur.solve(&chain, &target, &[0.0; 6]).is_none());
    assert!(ur.solve(&chain, &target, &[f64::NAN; 7]).is_none());
    let far = Isometry3::translation(0.0, 0.0, 0.9);
    assert!(ur.solve(&chain, &far, &[0.0; 7]).is_none());
    assert!(ur.branches(&chain, &far, &[0.0; 7]).is_empty());
    assert!(ur.solve_at(&chain, &far, 0.0).is_empty());
}

/// The comparison with the numeric solver on many more poses, both feet, release build:
/// `cargo test --release -p stationarm-kinematics --test closed_form compare_at_length --
/// --ignored --nocapture`. Prints how often each answer is the closer one.
#[test]
#[ignore]
fn compare_at_length() {
    let numeric = numeric_only();
    for (seed, chain) in [
        (19, fixtures::stationarm()),
        (20, fixtures::stationarm().reversed()),
    ] {
        let ur = RedundantUr::detect(&chain).unwrap();
        let mut rng = rng(seed);
        for (label, from_near) in [("random", false), ("nearby", true)] {
            let (mut closer, mut farther, mut n) = (0, 0, 0);
            for _ in 0..2000 {
                let q_true = random_q(&chain, &mut rng);
                let target = chain.fk(&q_true).unwrap();
                let q_start = if from_near {
                    near(&chain, &q_true, 0.03, &mut rng)
                } else {
                    random_q(&chain, &mut rng)
                };
                let cf = ur.solve(&chain, &target, &q_start).expect("reachable");
                let num = numeric.solve(&chain, &target, &q_start).expect("numeric");
                let (d_cf, d_num) = (dist(&cf, &q_start), dist(&num.q, &q_start));
                closer += usize::from(d_cf < d_num - 1e-6);
                farther += usize::from(d_cf > d_num + 1e-6);
                if d_cf > d_num + 1e-6 {
                    println!("  {label}: closed form {d_cf:.6} vs numeric {d_num:.6}");
                }
                n += 1;
            }
            println!(
                "{label} starts: closed form closer on {closer}/{n}, farther on {farther}/{n}"
            );
        }
    }
}

/// The search for one answer prunes against the best distance found on any branch; the search
/// for every branch's closest point prunes each branch against its own best only. On random
/// poses from random starts, the first answer of the second is never closer than the first:
/// the pruning against other branches never drops the closest point.
#[test]
fn pruning_across_branches_keeps_the_closest_point() {
    let mut rng = rng(22);
    for chain in [fixtures::stationarm(), fixtures::stationarm().reversed()] {
        let ur = RedundantUr::detect(&chain).unwrap();
        for _ in 0..60 {
            let target = chain.fk(&random_q(&chain, &mut rng)).unwrap();
            let q_start = random_q(&chain, &mut rng);
            let best = ur.solve(&chain, &target, &q_start).expect("reachable");
            let all = ur.branches(&chain, &target, &q_start);
            let (d_best, d_all) = (dist(&best, &q_start), dist(&all[0], &q_start));
            assert!(
                d_best <= d_all + 1e-6,
                "pruned {d_best} vs per-branch {d_all}"
            );
        }
    }
}
