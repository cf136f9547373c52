//! Never drop the arm: a socket displaced beyond the correction range is retried and then
//! aborted with the arm still held (and the report says so); a magnet too weak for a step is
//! refused before any motion; one close to the load slows the step and holds; random routes
//! keep a foot latched at every physics step; a MuJoCo warning stops the simulation with one
//! consistent time and MuJoCo's own message.

use stationarm::config::{Goal, WalkConfig};
use stationarm::exec::{run_walk, WalkError};
use stationarm::sim::Perturbation;

use crate::support;

fn latched_column(telemetry: &str) -> Option<usize> {
    telemetry
        .lines()
        .next()
        .map(|h| h.split(',').position(|c| c == "latched").unwrap())
}

#[test]
fn a_socket_beyond_the_correction_range_is_retried_then_aborted_with_the_arm_held() {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    cfg.perturb = Some(Perturbation {
        seed: 3,
        socket_position: 0.04,
        ..Perturbation::default()
    });
    cfg.output.dir = Some(dir.path().join("run"));
    cfg.output.plots = false;
    let err = run_walk(&cfg).unwrap_err();
    let WalkError::NotCaptured { index: 1, .. } = err else {
        panic!("expected NotCaptured, got {err}")
    };
    assert!(
        err.to_string().contains("still held by the base foot"),
        "{err}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("run/report.json")).unwrap())
            .unwrap();
    let step = &report["steps"][0];
    assert_eq!(step["latched"], serde_json::Value::Bool(false));
    assert_eq!(
        step["capture_attempts"].as_u64(),
        Some(1 + cfg.capture.retries as u64)
    );
    // Out of the correction range at every look: nothing was corrected, so none is recorded.
    assert_eq!(
        (
            step["correction_mm"].as_f64(),
            step["correction_deg"].as_f64()
        ),
        (Some(0.0), Some(0.0)),
        "{step}"
    );
    assert_eq!(report["failure"]["step"].as_u64(), Some(1));
    assert_eq!(report["failure"]["kind"], "not_captured");
    assert_eq!(report["failure"]["holding_foot"], "a");
    assert_eq!(report["failure"]["holding_socket"], "s0");
    let telemetry = std::fs::read_to_string(dir.path().join("run/telemetry.csv")).unwrap();
    let col = latched_column(&telemetry).unwrap();
    assert!(telemetry
        .lines()
        .skip(1)
        .all(|l| l.split(',').nth(col) == Some("a")));
}

#[test]
fn a_magnet_too_weak_for_the_step_is_refused_before_motion() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.magnet.force_n = Some(0.001);
    cfg.output.dir = Some(out.clone());
    let err = run_walk(&cfg).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("step 1 (s0 -> s1) cannot be planned"),
        "{text}"
    );
    assert!(format!("{err:?}").contains("MagnetOverload"), "{err:?}");
    assert!(!out.exists(), "nothing ran, nothing was written");
}

#[test]
fn a_magnet_close_to_the_load_slows_the_step_and_holds() {
    let mut cfg = WalkConfig::new(support::model_path());
    let free = run_walk(&cfg).unwrap();
    let peak = free
        .steps
        .iter()
        .map(|s| s.peak_latch_force_n)
        .fold(0.0, f64::max);
    cfg.magnet.force_n = Some(0.7 * peak);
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
        let mut cfg = WalkConfig::new(support::model_path());
        cfg.goal = Goal::Socket(goal.into());
        cfg.perturb = Some(Perturbation {
            seed: 5,
            socket_position: 0.002,
            socket_angle: 1f64.to_radians(),
            ..Perturbation::default()
        });
        cfg.output.dir = Some(dir.path().join("run"));
        cfg.output.plots = false;
        cfg.output.telemetry_hz = 1000.0; // a row per physics step
        match run_walk(&cfg) {
            Ok(report) => {
                walked += report.steps.len();
                for s in &report.steps {
                    assert!(
                        s.latched
                            && s.landing_position_error_mm < 0.5
                            && s.landing_orientation_error_deg < 0.2
                    );
                    // The socket was off its drawn pose at the first look, and corrected to.
                    assert!(
                        s.correction_mm > 0.0 && s.correction_mm < 10.0,
                        "{goal}: corrected {} mm",
                        s.correction_mm
                    );
                }
            }
            Err(e @ WalkError::NoRoute { .. }) => eprintln!("{goal}: {e}"),
            // On a perturbed station a step planned on the nominal one may not clear its
            // margins from where the arm really is: refused before it moves, the arm held.
            Err(e @ WalkError::Plan { .. }) => {
                eprintln!("{goal}: {}", stationarm::exec::error_chain(&e));
                let report: serde_json::Value = serde_json::from_str(
                    &std::fs::read_to_string(dir.path().join("run/report.json")).unwrap(),
                )
                .unwrap();
                assert_eq!(report["failure"]["kind"], "planning");
                walked += report["steps"].as_array().map_or(0, Vec::len);
            }
            Err(e) => panic!("{goal}: {}", stationarm::exec::error_chain(&e)),
        }
        let text =
            std::fs::read_to_string(dir.path().join("run/telemetry.csv")).unwrap_or_default();
        let col = latched_column(&text);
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
fn a_mujoco_warning_stops_the_simulation_with_one_time_and_its_message() {
    use stationarm::model::Foot;
    use stationarm::sim::{Sim, SimError};
    let mut sim = Sim::load(&support::model_path()).unwrap();
    sim.reset_home(Foot::A, 0).unwrap();
    for _ in 0..5 {
        sim.step_physics().unwrap();
    }
    let mut q = sim.command();
    q[3] = f64::NAN;
    sim.set_command(&q);
    let expected = sim.time() + sim.timestep();
    match sim.step_physics() {
        Err(SimError::Warning {
            kind,
            time,
            message,
        }) => {
            assert_eq!(kind, "bad ctrl");
            assert!(
                (time - expected).abs() < 1e-12,
                "error time {time}, step reached {expected}"
            );
            let m = message.expect("MuJoCo's own message reaches the error");
            assert!(m.to_lowercase().contains("ctrl"), "{m}");
        }
        other => panic!("expected a warning, got {other:?}"),
    }
}
