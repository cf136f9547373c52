//! Bring your own arm: a model that follows the conventions but that the harness was never
//! written for — other proportions, joints named j1…j7, feet named left and right — walks with
//! no code change; every convention it breaks gives a one-line error naming the element; a
//! D-H table that disagrees with the model is refused with the worst disagreement.

use stationarm::config::{Goal, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::model::{ArmSpec, ArmTask, FeetNames, Foot, ModelError};
use stationarm::sim::{Sim, SimError};

use crate::support;

const JOINTS: [&str; 7] = [
    "shoulder_roll",
    "shoulder_yaw",
    "shoulder_pitch",
    "elbow_pitch",
    "wrist_pitch",
    "wrist_yaw",
    "wrist_roll",
];

/// The stationarm renamed (joints j1…j7, servos m1…m7, feet left/right) with 10 % longer booms.
fn other_arm() -> String {
    let mut xml = support::shipped_xml();
    for (i, j) in JOINTS.iter().enumerate() {
        xml = xml.replace(
            &format!("<joint name=\"{j}\""),
            &format!("<joint name=\"j{}\"", i + 1),
        );
        xml = xml.replace(
            &format!("<position name=\"{j}\" joint=\"{j}\""),
            &format!("<position name=\"m{}\" joint=\"j{}\"", i + 1, i + 1),
        );
    }
    xml = xml
        .replace("foot_a", "foot_left")
        .replace("foot_b", "foot_right")
        .replace("weld_a_", "weld_left_")
        .replace("weld_b_", "weld_right_");
    // Longer booms: the elbow and the wrist 10 % farther out.
    xml = xml
        .replace(
            "<body name=\"elbow_link\" pos=\"0 0 0.215\">",
            "<body name=\"elbow_link\" pos=\"0 0 0.2365\">",
        )
        .replace(
            "<body name=\"wrist_pitch_link\" pos=\"0 0 0.215\">",
            "<body name=\"wrist_pitch_link\" pos=\"0 0 0.2365\">",
        )
        .replace(
            "fromto=\"0 0 0.015 0 0 0.2\"/>",
            "fromto=\"0 0 0.015 0 0 0.2215\"/>",
        );
    assert!(
        xml.contains("\"j7\"") && xml.contains("foot_right_latch") && xml.contains("0.2365"),
        "patch failed"
    );
    xml
}

fn spec(a: &str, b: &str) -> ArmSpec {
    ArmSpec {
        feet: FeetNames {
            a: a.into(),
            b: b.into(),
        },
        ..ArmSpec::default()
    }
}

fn write(dir: &tempfile::TempDir, xml: &str) -> std::path::PathBuf {
    let path = dir.path().join("arm.xml");
    std::fs::write(&path, xml).unwrap();
    path
}

#[test]
fn an_arm_the_harness_was_never_written_for_walks_with_no_code_change() {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(write(&dir, &other_arm()));
    cfg.arm = spec("left", "right");
    cfg.goal = Goal::Route(vec!["s1".into(), "s2".into()]);
    let report = run_walk(&cfg).unwrap();
    assert_eq!(
        report.arm.joints,
        (1..=7).map(|i| format!("j{i}")).collect::<Vec<_>>()
    );
    assert_eq!(report.arm.feet, ["left".to_string(), "right".to_string()]);
    assert!(
        (report.arm.reach_m - 0.663).abs() < 0.002,
        "the longer arm's reach: {}",
        report.arm.reach_m
    );
    for s in &report.steps {
        assert!(
            s.latched && s.landing_position_error_mm < 0.5 && s.landing_orientation_error_deg < 0.2,
            "{s:?}"
        );
        assert_eq!(s.unexpected_contacts, 0);
    }
    // Its chain is the model's: FK from the longer booms, not the stationarm's table.
    let sim = Sim::load_with(&cfg.model, &cfg.arm).unwrap();
    let tip = sim.arm().chain(Foot::A).fk(&[0.0; 7]).unwrap();
    assert!(
        (tip.translation.z - 0.663).abs() < 1e-12,
        "{}",
        tip.translation.z
    );
}

fn load_error(xml: &str, spec: &ArmSpec) -> String {
    let dir = tempfile::tempdir().unwrap();
    match Sim::load_with(&write(&dir, xml), spec) {
        Err(SimError::Model(e)) => e.to_string(),
        Err(e) => panic!("not a model error: {e}"),
        Ok(_) => panic!("the model loaded"),
    }
}

#[test]
fn a_slide_joint_on_the_path_is_refused_naming_it() {
    let xml = support::shipped_xml().replace(
        "<joint name=\"elbow_pitch\" axis=\"0 1 0\"",
        "<joint name=\"elbow_pitch\" type=\"slide\" axis=\"0 1 0\"",
    );
    let e = load_error(&xml, &ArmSpec::default());
    assert!(
        e.contains("joint `elbow_pitch`") && e.contains("slide"),
        "{e}"
    );
}

#[test]
fn a_joint_without_an_actuator_is_refused_naming_it() {
    let xml = support::shipped_xml()
        .replace(
            "<position name=\"wrist_yaw\" joint=\"wrist_yaw\" class=\"arm\"/>",
            "",
        )
        .replace(
            "ctrl=\"0 0 0.5235988 1.7453293 0.8726646 0 0\"",
            "ctrl=\"0 0 0.5235988 1.7453293 0.8726646 0\"",
        );
    let e = load_error(&xml, &ArmSpec::default());
    assert_eq!(
        e,
        "joint `wrist_yaw` has no actuator (add a <position joint=\"wrist_yaw\"/>)"
    );
}

#[test]
fn actuators_are_matched_by_their_joint_not_their_name() {
    let xml = support::shipped_xml().replace(
        "<position name=\"elbow_pitch\" joint=\"elbow_pitch\"",
        "<position name=\"the_big_motor\" joint=\"elbow_pitch\"",
    );
    let dir = tempfile::tempdir().unwrap();
    let sim = Sim::load(&write(&dir, &xml)).unwrap();
    assert_eq!(sim.arm().joint_names()[3], "elbow_pitch");
}

#[test]
fn a_branch_off_the_path_is_a_second_path_and_refused() {
    let xml = support::shipped_xml().replace(
        "<geom name=\"elbow_housing\"",
        "<body name=\"camera\" pos=\"0 0.03 0\"><joint name=\"camera_pan\" axis=\"0 0 1\"/><geom type=\"sphere\" size=\"0.005\"/></body>\n              <geom name=\"elbow_housing\"",
    );
    let e = load_error(&xml, &ArmSpec::default());
    assert!(
        e.contains("joint `camera_pan`") && e.contains("not on the path"),
        "{e}"
    );
}

#[test]
fn an_arm_of_five_joints_needs_a_task_that_five_joints_can_do() {
    // Wrist yaw and roll made rigid: five hinges remain.
    let xml = support::shipped_xml()
        .replace(
            "<joint name=\"wrist_yaw\" axis=\"1 0 0\" range=\"-120 120\"/>",
            "",
        )
        .replace(
            "<joint name=\"wrist_roll\" axis=\"0 0 1\" range=\"-270 270\"/>",
            "",
        )
        .replace(
            "<position name=\"wrist_yaw\" joint=\"wrist_yaw\" class=\"arm\"/>",
            "",
        )
        .replace(
            "<position name=\"wrist_roll\" joint=\"wrist_roll\" class=\"arm\"/>",
            "",
        )
        .replace(
            "qpos=\"0 0 0.115 1 0 0 0  0 0 0.5235988 1.7453293 0.8726646 0 0\"",
            "qpos=\"0 0 0.115 1 0 0 0  0 0 0.5235988 1.7453293 0.8726646\"",
        )
        .replace(
            "ctrl=\"0 0 0.5235988 1.7453293 0.8726646 0 0\"",
            "ctrl=\"0 0 0.5235988 1.7453293 0.8726646\"",
        );
    let e = load_error(&xml, &ArmSpec::default());
    assert!(
        e.contains("the arm has 5 joints; full-pose walking needs at least 6"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let spec = ArmSpec {
        task: ArmTask::PositionAxis,
        ..ArmSpec::default()
    };
    let sim = Sim::load_with(&write(&dir, &xml), &spec).unwrap();
    assert_eq!(sim.arm().dof(), 5);
}

#[test]
fn renamed_feet_without_the_arm_section_say_where_the_names_come_from() {
    let e = load_error(&other_arm(), &ArmSpec::default());
    assert!(
        e.contains("no body named `foot_a`") && e.contains("[arm] foot_a"),
        "{e}"
    );
}

#[test]
fn a_dh_table_that_disagrees_with_the_model_is_refused_with_the_worst_disagreement() {
    let dir = tempfile::tempdir().unwrap();
    let good = support::root().join("models/stationarm.dh.toml");
    let ok = ArmSpec {
        dh: Some(good.clone()),
        ..ArmSpec::default()
    };
    Sim::load_with(&support::model_path(), &ok).unwrap();
    let bad = dir.path().join("bad.dh.toml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&good)
            .unwrap()
            .replacen("a = 215", "a = 216", 1),
    )
    .unwrap();
    let spec = ArmSpec {
        dh: Some(bad.clone()),
        ..ArmSpec::default()
    };
    match Sim::load_with(&support::model_path(), &spec) {
        Err(SimError::Model(e @ ModelError::DhMismatch { .. })) => {
            let text = e.to_string();
            assert!(
                text.contains("forward kinematics differ by") && text.contains("bad.dh.toml"),
                "{text}"
            );
        }
        other => panic!("expected a D-H mismatch, got {:?}", other.err()),
    }
}

#[test]
fn an_arm_asked_for_position_and_tool_axis_only_walks_and_latches() {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.arm.task = ArmTask::PositionAxis;
    cfg.goal = Goal::Route(vec!["s1".into()]);
    let report = run_walk(&cfg).unwrap();
    let step = &report.steps[0];
    assert!(step.latched, "{step:?}");
    assert!(step.landing_position_error_mm < 0.5, "{step:?}");
}

#[test]
fn the_report_names_the_inverse_kinematics_each_foot_used() {
    // The shipped arm is the layout the closed form knows, from either foot; with the closed
    // form switched off, both feet solve numerically, and the report says so.
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    let closed = run_walk(&cfg).unwrap();
    assert_eq!(
        closed.arm.ik,
        ["closed form".to_string(), "closed form".to_string()]
    );
    cfg.ik.closed_form = false;
    let numeric = run_walk(&cfg).unwrap();
    assert_eq!(
        numeric.arm.ik,
        ["numeric".to_string(), "numeric".to_string()]
    );
    assert!(
        numeric.steps.iter().all(|s| s.latched),
        "{:?}",
        numeric.steps
    );
}
