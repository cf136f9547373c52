//! `walk model compose`: an arm (URDF or plain MJCF) and a station become a model that follows
//! the conventions, and it walks. The shipped arm's own parts composed give the shipped model's
//! walk; a URDF arm written for this test (other proportions, other names, fixed end links)
//! walks too; what cannot be composed is refused naming the file, the link or the joint.

use std::path::{Path, PathBuf};

use stationarm::compose::{compose, ComposeRequest};
use stationarm::config::{Goal, WalkConfig};
use stationarm::exec::run_walk;

use crate::support;

fn parts(file: &str) -> PathBuf {
    support::root().join("models/parts").join(file)
}

fn request(arm: PathBuf, feet: [&str; 2], out_dir: &Path) -> ComposeRequest {
    ComposeRequest {
        arm,
        station: parts("module_station.xml"),
        feet: feet.map(String::from),
        start: Some("s0".into()),
        latch_offset_m: [[0.0; 3]; 2],
        home: None,
        servo: (40.0, 2.5),
        armature: 0.002,
        margin_m: 0.005,
        out_dir: out_dir.to_path_buf(),
    }
}

/// Composes `req` into `dir/composed.xml` and walks `route` on it; the report.
fn compose_and_walk(req: &ComposeRequest, route: &[&str]) -> stationarm::output::WalkReport {
    let composed = compose(req).unwrap_or_else(|e| panic!("{e}"));
    let path = req.out_dir.join("composed.xml");
    std::fs::write(&path, &composed.xml).unwrap();
    let mut cfg = WalkConfig::new(path);
    cfg.goal = Goal::Route(route.iter().map(|s| s.to_string()).collect());
    run_walk(&cfg).unwrap_or_else(|e| panic!("the composed model does not walk: {e}"))
}

#[test]
fn the_shipped_arm_s_parts_compose_into_a_model_that_walks_like_the_shipped_one() {
    let dir = tempfile::tempdir().unwrap();
    let req = request(
        parts("stationarm_arm.xml"),
        ["foot_a", "foot_b"],
        dir.path(),
    );
    let report = compose_and_walk(&req, &["s1", "s2"]);
    assert_eq!(report.steps.len(), 2);
    for s in &report.steps {
        assert!(s.latched, "step {} did not latch", s.index);
        assert!(
            s.landing_position_error_mm < 0.5,
            "{}",
            s.landing_position_error_mm
        );
        assert_eq!(s.unexpected_contacts, 0);
    }
}

fn relay_arm() -> PathBuf {
    support::root().join("tests/it/fixtures/relay_arm.urdf")
}

#[test]
fn a_urdf_arm_written_for_the_test_composes_and_walks() {
    let dir = tempfile::tempdir().unwrap();
    let req = request(relay_arm(), ["base_plate", "tool_plate"], dir.path());
    // Two steps: each foot is the base once.
    let report = compose_and_walk(&req, &["s1", "s2"]);
    assert_eq!(report.steps.len(), 2);
    for s in &report.steps {
        assert!(s.latched, "{s:?}");
        assert!(
            s.landing_position_error_mm < 0.5,
            "{}",
            s.landing_position_error_mm
        );
        assert_eq!(s.unexpected_contacts, 0);
    }
    assert_eq!(report.arm.joints.len(), 7);
    assert_eq!(report.arm.joints[0], "j_roll_1");
    assert_eq!(report.arm.feet, ["a", "b"]);
}

#[test]
fn the_same_files_compose_into_the_same_model() {
    let dir = tempfile::tempdir().unwrap();
    let req = request(relay_arm(), ["base_plate", "tool_plate"], dir.path());
    let (a, b) = (compose(&req).unwrap(), compose(&req).unwrap());
    assert_eq!(a.xml, b.xml);
    let welds = a.xml.matches("<weld ").count();
    assert_eq!(welds, 2 * a.sockets.len(), "one weld per foot and socket");
    assert_eq!(
        a.xml.matches("<position name=").count() + a.xml.matches("<general name=").count(),
        7,
        "one servo per hinge"
    );
    assert!(a.xml.contains("name=\"home\""));
}

/// Runs `walk model compose ARGS`; exit code and stderr.
fn compose_cli(args: &[&str]) -> (i32, String) {
    let run = support::walk()
        .args(["model", "compose"])
        .args(args)
        .output()
        .unwrap();
    (
        run.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&run.stderr).into_owned(),
    )
}

#[test]
fn what_cannot_be_composed_is_refused_on_one_line_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.xml");
    let (arm, station) = (relay_arm(), parts("module_station.xml"));
    let (arm, station, o) = (
        arm.to_str().unwrap(),
        station.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    let continuous = dir.path().join("continuous.urdf");
    std::fs::write(
        &continuous,
        // A continuous joint, without limits.
        std::fs::read_to_string(relay_arm())
            .unwrap()
            .replacen(
                "name=\"j_yaw_1\" type=\"revolute\"",
                "name=\"j_yaw_1\" type=\"continuous\"",
                1,
            )
            .replacen(
                "<limit lower=\"-2.1\" upper=\"2.1\" effort=\"20\" velocity=\"1.5\"/>",
                "",
                1,
            ),
    )
    .unwrap();
    let shipped = support::model_path();
    let cases: [(Vec<&str>, &str); 5] = [
        (
            vec![
                "--arm",
                arm,
                "--station",
                station,
                "--feet",
                "base_plate,nope",
                "-o",
                o,
            ],
            "the arm has no link `nope`",
        ),
        (
            vec![
                "--arm",
                arm,
                "--station",
                station,
                "--feet",
                "forearm,tool_plate",
                "-o",
                o,
            ],
            "`forearm` is not the arm's root link",
        ),
        (
            vec![
                "--arm",
                arm,
                "--station",
                shipped.to_str().unwrap(),
                "--feet",
                "base_plate,tool_plate",
                "-o",
                o,
            ],
            "already holds an arm",
        ),
        (
            vec![
                "--arm",
                continuous.to_str().unwrap(),
                "--station",
                station,
                "--feet",
                "base_plate,tool_plate",
                "-o",
                o,
            ],
            "joint `j_yaw_1` has no range",
        ),
        (
            vec![
                "--arm",
                arm,
                "--station",
                station,
                "--feet",
                "base_plate,tool_plate",
                "--start",
                "s9",
                "-o",
                o,
            ],
            "no socket `s9`",
        ),
    ];
    for (args, want) in cases {
        let (code, err) = compose_cli(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(
            err.starts_with("Error: ") && err.contains(want),
            "{args:?}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(!out.exists(), "{args:?} wrote {o}");
    }
    // A file that exists is never replaced.
    std::fs::write(&out, "mine").unwrap();
    let (code, err) = compose_cli(&[
        "--arm",
        arm,
        "--station",
        station,
        "--feet",
        "base_plate,tool_plate",
        "-o",
        o,
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("exists"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
}

#[test]
fn the_command_writes_the_model_and_says_how_to_walk_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("relay.xml");
    let run = support::walk()
        .args(["model", "compose", "--arm"])
        .arg(relay_arm())
        .arg("--station")
        .arg(parts("module_station.xml"))
        .args(["--feet", "base_plate,tool_plate", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{run:?}");
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(
        text.contains("7 hinges") && text.contains("walk it: walk --model"),
        "{text}"
    );
    let sim = stationarm::sim::Sim::load(&out).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sim.arm().dof(), 7);
}

#[test]
fn an_mjcf_arm_s_own_servos_and_keyframes_are_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let arm = dir.path().join("arm_with_servos.xml");
    let text = std::fs::read_to_string(parts("stationarm_arm.xml"))
        .unwrap()
        .replace(
            "</mujoco>",
            "<actuator><motor name=\"own\" joint=\"shoulder_roll\"/></actuator>\n\
             <keyframe><key name=\"own_key\" qpos=\"0 0 0 0 0 0 0\"/></keyframe>\n</mujoco>",
        );
    std::fs::write(&arm, text).unwrap();
    let composed = compose(&request(arm, ["foot_a", "foot_b"], dir.path())).unwrap();
    assert!(!composed.xml.contains("<motor") && !composed.xml.contains("own_key"));
    assert_eq!(composed.xml.matches("<key ").count(), 1, "home only");
}
