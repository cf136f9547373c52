//! Never drop the arm: a socket displaced beyond the correction range is retried and then
//! aborted with the arm still held; a magnet too weak for a step is refused before any motion;
//! random routes keep a foot latched at every step and land within tolerance.

mod common;

use stationarm::sim::Perturbation;
use stationarm::walk::{run_walk, Goal, WalkConfig, WalkError};

#[test]
fn a_socket_beyond_the_correction_range_is_retried_then_aborted_with_the_arm_held() {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    // Every socket 40 mm off its drawn pose: far outside the 25 mm the camera corrects.
    cfg.perturb = Some(Perturbation {
        seed: 3,
        socket_position: 0.04,
        ..Perturbation::default()
    });
    cfg.correction_range_mm = 25.0;
    cfg.out_dir = Some(dir.path().to_path_buf());
    cfg.plots = false;
    let err = run_walk(&cfg).unwrap_err();
    let WalkError::NotCaptured { index: 1, .. } = err else {
        panic!("expected NotCaptured, got {err}")
    };
    assert!(
        err.to_string().contains("still held by the base foot"),
        "{err}"
    );
    // The report is written and tells the story: three tries, not latched.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap())
            .unwrap();
    let step = &report["steps"][0];
    assert_eq!(step["latched"], serde_json::Value::Bool(false));
    assert_eq!(
        step["capture_attempts"].as_u64(),
        Some(1 + cfg.capture_retries as u64)
    );
    // Foot A stayed latched to the very end.
    let telemetry = std::fs::read_to_string(dir.path().join("telemetry.csv")).unwrap();
    let col = telemetry
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "latched")
        .unwrap();
    assert!(telemetry
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(col) == Some("a")));
}

#[test]
fn a_magnet_too_weak_for_the_step_is_refused_before_motion() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut cfg = WalkConfig::new(common::model_path());
    cfg.magnet_force_n = Some(0.001);
    cfg.out_dir = Some(out.clone());
    let err = run_walk(&cfg).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("step 1 (s0 -> s1) cannot be planned"),
        "{text}"
    );
    assert!(format!("{:?}", err).contains("MagnetOverload"), "{err:?}");
    assert!(!out.exists(), "nothing ran, nothing was written");
}

#[test]
fn a_magnet_close_to_the_load_slows_the_step_and_holds() {
    let mut cfg = WalkConfig::new(common::model_path());
    let free = run_walk(&cfg).unwrap();
    let peak = free
        .steps
        .iter()
        .map(|s| s.peak_latch_force_n)
        .fold(0.0, f64::max);
    cfg.magnet_force_n = Some(0.7 * peak);
    let slowed = run_walk(&cfg).unwrap();
    for s in &slowed.steps {
        assert!(s.latched);
        assert!(
            s.peak_latch_force_n <= 0.7 * peak,
            "step {}: {} N over {} N",
            s.index,
            s.peak_latch_force_n,
            0.7 * peak
        );
    }
    assert!(slowed.steps.iter().any(|s| s.slowdown > 1.0));
    assert!(slowed.sim_time_s > free.sim_time_s);
}

#[test]
fn random_routes_keep_a_foot_latched_at_every_step() {
    use rand::{seq::SliceRandom, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let sockets = ["s1", "s2", "s3", "s4", "s5", "s6"];
    let mut walked = 0;
    for _ in 0..4 {
        let goal = *sockets.choose(&mut rng).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let mut cfg = WalkConfig::new(common::model_path());
        cfg.goal = Goal::Socket(goal.into());
        cfg.perturb = Some(Perturbation {
            seed: 5,
            socket_position: 0.002,
            socket_angle: 1f64.to_radians(),
            ..Perturbation::default()
        });
        cfg.out_dir = Some(dir.path().to_path_buf());
        cfg.plots = false;
        cfg.telemetry_hz = 1000.0; // a row per physics step
        match run_walk(&cfg) {
            Ok(report) => {
                walked += report.steps.len();
                for s in &report.steps {
                    assert!(
                        s.latched
                            && s.landing_position_error_mm < 0.5
                            && s.landing_orientation_error_deg < 0.2
                    );
                }
            }
            // An unreachable goal is a planning error before motion, not a drop.
            Err(e @ WalkError::NoRoute { .. }) => eprintln!("{goal}: {e}"),
            Err(e) => panic!("{goal}: {e}"),
        }
        let text = std::fs::read_to_string(dir.path().join("telemetry.csv")).unwrap_or_default();
        let col = text
            .lines()
            .next()
            .map(|h| h.split(',').position(|c| c == "latched").unwrap());
        for line in text.lines().skip(1) {
            assert_ne!(
                line.split(',').nth(col.unwrap()),
                Some("none"),
                "no foot latched: {line}"
            );
        }
    }
    assert!(walked >= 4, "only {walked} steps walked");
}

#[test]
fn a_mujoco_warning_stops_the_simulation() {
    use stationarm::sim::{Foot, Sim, SimError};
    let mut sim = Sim::load(&common::model_path()).unwrap();
    sim.reset_home(Foot::A, 0).unwrap();
    sim.step().unwrap();
    let mut q = sim.command();
    q[3] = f64::NAN;
    sim.set_command(&q);
    match sim.step() {
        Err(SimError::Diverged { what, .. }) => {
            assert_eq!(what, "MuJoCo warning: bad ctrl")
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
}
