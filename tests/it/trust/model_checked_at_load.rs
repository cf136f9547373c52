//! A user's model checked when it loads: a servo that cannot reach its joint's range, a `home`
//! posture outside the ranges or in collision, a flipped latch site, and anything but one latch
//! at start are refused with one line naming the element, instead of surfacing mid-walk as a
//! clearance, limit or landing error; a `position_axis` landing is judged on the axis.

use std::path::PathBuf;

use nalgebra::Isometry3;
use stationarm::config::{Goal, WalkConfig};
use stationarm::exec::{landing_error, run_walk};
use stationarm::model::{ArmTask, Foot, ModelJoints};
use stationarm::sim::{Perturbation, Sim, SimError};

use crate::support;

const SERVO_CLASS: &str = r#"<position kp="40" kv="2.5" inheritrange="1"/>"#;
const ELBOW_SERVO: &str = r#"<position name="elbow_pitch" joint="elbow_pitch" class="arm"/>"#;
const HOME_QPOS: &str = r#"qpos="0 0 0.115 1 0 0 0  0 0 0.5235988 1.7453293 0.8726646 0 0""#;
const FOOT_B_SITE: &str = r#"<site name="foot_b_latch" type="box""#;
const FOOT_A_SITE: &str = r#"<site name="foot_a_latch" type="box""#;

/// The shipped model with `from` replaced by `to` (which must be there).
fn edited(from: &str, to: &str) -> String {
    let xml = support::shipped_xml();
    assert!(xml.contains(from), "the shipped model has no `{from}`");
    xml.replace(from, to)
}

/// Writes `xml` into a temporary folder (kept while the guard lives).
fn write(xml: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("arm.xml");
    std::fs::write(&path, xml).unwrap();
    (dir, path)
}

/// The model error of loading `xml` with the default conventions.
fn load_error(xml: &str) -> String {
    let (_dir, path) = write(xml);
    match Sim::load(&path) {
        Err(SimError::Model(e)) => e.to_string(),
        Err(e) => panic!("not a model error: {e}"),
        Ok(_) => panic!("the model loaded"),
    }
}

fn one_line(e: &str) {
    assert!(!e.contains('\n'), "not one line: {e}");
}

#[test]
fn the_shipped_models_still_load() {
    for (model, spec) in support::models() {
        Sim::load_with(&model, &spec).unwrap_or_else(|e| panic!("{}: {e}", model.display()));
    }
}

#[test]
fn a_geared_servo_that_inherits_its_joints_range_misses_the_socket() {
    let e = load_error(&edited(
        SERVO_CLASS,
        r#"<position kp="40" kv="2.5" inheritrange="1" gear="2"/>"#,
    ));
    one_line(&e);
    assert!(
        e.contains("actuator `shoulder_roll` can hold joint `shoulder_roll` only within [-135.0, 135.0] deg")
            && e.contains("the joint's range is [-270.0, 270.0] deg"),
        "{e}"
    );
}

#[test]
fn a_ctrlrange_narrower_than_the_joint_range_misses_the_socket() {
    let e = load_error(&edited(
        ELBOW_SERVO,
        r#"<position name="elbow_motor" joint="elbow_pitch" class="arm" inheritrange="0" ctrlrange="-2 2"/>"#,
    ));
    assert!(
        e.contains(
            "actuator `elbow_motor` can hold joint `elbow_pitch` only within [-114.6, 114.6] deg"
        ) && e.contains("[-160.0, 160.0] deg"),
        "{e}"
    );
    // The same range through a gear that fits it loads.
    let (_dir, path) = write(&edited(
        ELBOW_SERVO,
        r#"<position name="elbow_motor" joint="elbow_pitch" class="arm" inheritrange="0" ctrlrange="-6 6" gear="2"/>"#,
    ));
    Sim::load(&path).unwrap();
}

#[test]
fn a_continuous_joint_with_a_limited_servo_cannot_reach_every_angle() {
    let joint = r#"<joint name="shoulder_roll" axis="0 0 1" range="-270 270"/>"#;
    let servo = r#"<position name="shoulder_roll" joint="shoulder_roll" class="arm"/>"#;
    let xml = edited(
        joint,
        r#"<joint name="shoulder_roll" axis="0 0 1" limited="false"/>"#,
    );
    let limited = xml.replace(
        servo,
        r#"<position name="shoulder_roll" joint="shoulder_roll" class="arm" inheritrange="0" ctrlrange="-3 3"/>"#,
    );
    let e = load_error(&limited);
    assert!(
        e.contains("only within [-171.9, 171.9] deg")
            && e.contains("any angle (a continuous joint)"),
        "{e}"
    );
    // An unlimited control covers it.
    let free = xml.replace(
        servo,
        r#"<position name="shoulder_roll" joint="shoulder_roll" class="arm" inheritrange="0"/>"#,
    );
    let (_dir, path) = write(&free);
    Sim::load(&path).unwrap();
}

#[test]
fn a_home_posture_outside_a_joint_range_is_not_a_planner_failure_mid_route() {
    let e = load_error(&edited(
        HOME_QPOS,
        r#"qpos="0 0 0.115 1 0 0 0  0 0 0.5235988 2.9 0.8726646 0 0""#,
    ));
    one_line(&e);
    assert!(
        e.contains("the home keyframe puts joint `elbow_pitch` at 166.158 deg, outside its range [-160.0, 160.0] deg"),
        "{e}"
    );
}

#[test]
fn a_home_posture_inside_the_hull_is_not_a_planner_failure_mid_route() {
    // The shoulder pitched down by 100 deg: the upper boom goes into the hull.
    let e = load_error(&edited(
        HOME_QPOS,
        r#"qpos="0 0 0.115 1 0 0 0  0 0 1.7453293 1.7453293 0.8726646 0 0""#,
    ));
    one_line(&e);
    assert!(
        e.contains("the home posture with foot a on socket `s0` is not collision-free: geoms `")
            && e.contains("`hull_large`")
            && e.contains("mm into each other"),
        "{e}"
    );
}

#[test]
fn a_home_posture_folded_onto_itself_is_not_a_planner_failure_mid_route() {
    // Elbow and wrist folded all the way: the wrist comes back onto the shoulder.
    let e = load_error(&edited(
        HOME_QPOS,
        r#"qpos="0 0 0.115 1 0 0 0  0 0 0 2.79 2.6 0 0""#,
    ));
    assert!(
        e.contains("is not collision-free: geoms `upper_boom` and `foot_b_plate` are"),
        "{e}"
    );
}

#[test]
fn a_home_posture_in_collision_on_the_start_socket_is_refused_before_the_walk() {
    // A mast on the station where the arm would stand at home on s3, clear of it on s0.
    let xml = edited(
        r#"<body name="view_target""#,
        r#"<body name="mast"><geom name="mast" class="station" type="sphere" pos="-0.30 0 0.19" size="0.012"/></body>
    <body name="view_target""#,
    );
    let (dir, path) = write(&xml);
    let mut sim = Sim::load(&path).unwrap();
    let s3 = sim.socket_index("s3").unwrap();
    let e = sim.reset_home(Foot::A, s3).unwrap_err().to_string();
    assert!(
        e.contains("on socket `s3` is not collision-free") && e.contains("`mast`"),
        "{e}"
    );
    let out = dir.path().join("out");
    let line = support::fails(&[
        "--model",
        path.to_str().unwrap(),
        "--start",
        "s3",
        "--goal",
        "s0",
        "--no-render",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(line.contains("`mast`"), "{line}");
    assert!(!out.exists(), "the refused walk created its folder");
}

#[test]
fn a_flipped_latch_site_on_the_swing_foot_is_not_a_180_degree_landing() {
    let e = load_error(&edited(
        FOOT_B_SITE,
        r#"<site name="foot_b_latch" euler="180 0 0" type="box""#,
    ));
    one_line(&e);
    assert!(
        e.contains("latch site `foot_b_latch` is flipped or tilted")
            && e.contains("joint `wrist_roll` is 25.0 mm away at 180.0 deg"),
        "{e}"
    );
}

#[test]
fn a_flipped_latch_site_on_the_base_foot_is_not_a_home_inside_the_hull() {
    let e = load_error(&edited(
        FOOT_A_SITE,
        r#"<site name="foot_a_latch" euler="180 0 0" type="box""#,
    ));
    assert!(
        e.contains("latch site `foot_a_latch` is flipped or tilted")
            && e.contains("joint `shoulder_roll`"),
        "{e}"
    );
    // Tilted a quarter turn: its axis lies along the latch face, not into the arm.
    let e = load_error(&edited(
        FOOT_A_SITE,
        r#"<site name="foot_a_latch" euler="90 0 0" type="box""#,
    ));
    assert!(e.contains("at 90.0 deg"), "{e}");
}

#[test]
fn a_model_with_no_latch_active_at_start_is_refused() {
    let e = load_error(&support::shipped_xml().replace(r#"active="true""#, r#"active="false""#));
    one_line(&e);
    assert!(
        e.starts_with("no latch weld is active at start: exactly one must be"),
        "{e}"
    );
}

#[test]
fn a_model_with_two_latches_active_at_start_is_refused_naming_them() {
    let weld = r#"<weld name="weld_b_s2" body1="socket_s2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false""#;
    let e = load_error(&edited(weld, &weld.replace("false", "true")));
    assert!(
        e.starts_with("latch welds weld_a_s0, weld_b_s2 are all active at start"),
        "{e}"
    );
}

fn position_axis_config(perturb: Option<Perturbation>) -> WalkConfig {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.arm.task = ArmTask::PositionAxis;
    cfg.goal = Goal::Route(vec!["s6".into()]);
    cfg.perturb = perturb;
    cfg
}

fn position_axis_walk(perturb: Option<Perturbation>) -> stationarm::output::WalkReport {
    // Nothing written: the library's walk has no output folder unless given one.
    let cfg = position_axis_config(perturb);
    assert_eq!(cfg.output.dir, None);
    run_walk(&cfg).unwrap()
}

/// Foot B's latch site and socket `to`'s at the last row of the telemetry `csv` of a walk
/// that kept foot A on `from` as `cfg` says: the arm placed at that row's joint angles, its
/// root where `home` puts it on `from`. Checks the placed foot is where the telemetry says.
fn foot_b_and_socket_at_end(
    cfg: &WalkConfig,
    csv: &str,
    from: &str,
    to: &str,
) -> (Isometry3<f64>, Isometry3<f64>) {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<&str> = lines.last().unwrap().split(',').collect();
    let column = |name: &str| -> f64 {
        let i = header.iter().position(|h| *h == name).unwrap();
        last[i].parse().unwrap()
    };
    let q: ModelJoints = header
        .iter()
        .filter(|h| h.starts_with("q_") && !h.starts_with("q_cmd_"))
        .map(|h| column(h))
        .collect();
    let mut sim = Sim::load_with(&cfg.model, &cfg.arm).unwrap();
    let (from, to) = (
        sim.socket_index(from).unwrap(),
        sim.socket_index(to).unwrap(),
    );
    sim.reset_home(Foot::A, from).unwrap();
    let root = sim.root_pose();
    sim.set_configuration(&root, &q);
    let foot = sim.foot_pose(Foot::B);
    let logged = nalgebra::Vector3::new(column("foot_b_x"), column("foot_b_y"), column("foot_b_z"));
    let off_mm = (foot.translation.vector - logged).norm() * 1000.0;
    assert!(off_mm < 1.0, "foot B placed {off_mm} mm from its telemetry");
    (foot, sim.socket_pose(to))
}

#[test]
fn a_position_axis_landing_turned_half_round_about_the_axis_is_not_a_180_degree_error() {
    // s0 -> s6: the IK lands foot B turned half round about the socket's axis, which the task
    // leaves free.
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = position_axis_config(None);
    cfg.output.dir = Some(dir.path().join("out"));
    (cfg.output.plots, cfg.output.page) = (false, false);
    let step = &run_walk(&cfg).unwrap().steps[0];
    assert!(step.latched, "{step:?}");
    assert!(step.landing_orientation_error_deg < 0.1, "{step:?}");
    // The same landing's whole turn against the socket is half round: the case judged.
    let csv = std::fs::read_to_string(dir.path().join("out/telemetry.csv")).unwrap();
    let (foot, socket) = foot_b_and_socket_at_end(&cfg, &csv, "s0", "s6");
    let (_, turn_deg) = landing_error(&foot, &socket);
    assert!((turn_deg - 180.0).abs() < 1.0, "turned {turn_deg} deg");
}

#[test]
fn a_position_axis_foot_turned_about_its_axis_still_corrects_to_a_moved_socket() {
    let step = &position_axis_walk(Some(Perturbation {
        seed: 1,
        socket_position: 0.003,
        socket_angle: 1.5f64.to_radians(),
        joint_offset: 0.3f64.to_radians(),
        gain_error: 0.1,
        ..Default::default()
    }))
    .steps[0];
    assert!(step.latched && step.capture_attempts == 1, "{step:?}");
    assert!(
        step.correction_mm > 1.0,
        "the socket as seen was corrected: {step:?}"
    );
    assert!(step.landing_orientation_error_deg < 0.1, "{step:?}");
}
