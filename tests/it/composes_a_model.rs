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

/// `from` with `edit` applied, written to `to` (which it returns); the edit must change it.
fn edited(from: &Path, to: PathBuf, edit: impl FnOnce(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(from).unwrap();
    let new = edit(&text);
    assert_ne!(new, text, "the edit of {} changed nothing", from.display());
    std::fs::write(&to, new).unwrap();
    to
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
    // A continuous joint, without limits.
    let continuous = edited(&relay_arm(), dir.path().join("continuous.urdf"), |t| {
        t.replacen(
            "name=\"j_yaw_1\" type=\"revolute\"",
            "name=\"j_yaw_1\" type=\"continuous\"",
            1,
        )
        .replacen(
            "<limit lower=\"-2.1\" upper=\"2.1\" effort=\"20\" velocity=\"1.5\"/>",
            "",
            1,
        )
    });
    let shipped = support::model_path();
    // Larger than a model is read (sparse: no disk used).
    let huge = dir.path().join("huge.xml");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    let cases: [(Vec<&str>, &str); 7] = [
        (
            vec![
                "--arm",
                arm,
                "--station",
                station,
                "--feet",
                "base_plate,base_plate",
                "-o",
                o,
            ],
            "--feet gives `base_plate` twice",
        ),
        (
            vec![
                "--arm",
                huge.to_str().unwrap(),
                "--station",
                station,
                "--feet",
                "base_plate,tool_plate",
                "-o",
                o,
            ],
            "is larger than 67108864 bytes",
        ),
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
    // The model alone: the temporary file it was checked in is gone.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["relay.xml"], "{names:?}");
}

#[test]
fn an_mjcf_arm_s_own_servos_and_keyframes_are_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let arm = edited(
        &parts("stationarm_arm.xml"),
        dir.path().join("arm_with_servos.xml"),
        |t| {
            t.replace(
                "</mujoco>",
                "<actuator><motor name=\"own\" joint=\"shoulder_roll\"/></actuator>\n\
                 <keyframe><key name=\"own_key\" qpos=\"0 0 0 0 0 0 0\"/></keyframe>\n</mujoco>",
            )
        },
    );
    let composed = compose(&request(arm, ["foot_a", "foot_b"], dir.path())).unwrap();
    assert!(!composed.xml.contains("<motor") && !composed.xml.contains("own_key"));
    assert_eq!(composed.xml.matches("<key ").count(), 1, "home only");
}

#[test]
fn the_same_link_for_both_feet_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let req = request(relay_arm(), ["tool_plate", "tool_plate"], dir.path());
    let err = compose(&req).unwrap_err().to_string();
    assert!(err.contains("`tool_plate` is given for both feet"), "{err}");
}

/// The first 7 numbers of `composed`'s `home` keyframe (the arm's free joint comes first: the
/// station has no joint), loaded from `dir/NAME`.
fn home_root(composed: &stationarm::compose::Composed, dir: &Path, name: &str) -> Vec<f64> {
    let path = dir.join(name);
    std::fs::write(&path, &composed.xml).unwrap();
    let model = stationarm::model::load_mjcf(&path).unwrap_or_else(|e| panic!("{e}"));
    model.key_qpos()[..7].to_vec()
}

#[test]
fn an_mjcf_arm_s_own_free_joint_on_foot_a_is_placed_on_the_start_socket() {
    let dir = tempfile::tempdir().unwrap();
    let plain = compose(&request(
        parts("stationarm_arm.xml"),
        ["foot_a", "foot_b"],
        dir.path(),
    ))
    .unwrap();
    let arm = edited(
        &parts("stationarm_arm.xml"),
        dir.path().join("arm_with_free_joint.xml"),
        |t| {
            t.replacen(
                "<body name=\"foot_a\" childclass=\"arm\">",
                "<body name=\"foot_a\" childclass=\"arm\"><freejoint name=\"float\"/>",
                1,
            )
        },
    );
    let own = compose(&request(arm, ["foot_a", "foot_b"], dir.path())).unwrap();
    assert!(own.xml.contains("name=\"float\"") && !own.xml.contains("name=\"root\""));
    let (want, got) = (
        home_root(&plain, dir.path(), "plain.xml"),
        home_root(&own, dir.path(), "own.xml"),
    );
    for (w, g) in want.iter().zip(&got) {
        assert!((w - g).abs() < 1e-9, "home's root {got:?}, not {want:?}");
    }
}

/// The relay arm stretched `k` times along its links (every origin and cylinder length; the
/// radii kept), so that its links keep more than 100 mm from each other.
fn stretched_relay_arm(dir: &Path, k: f64) -> PathBuf {
    let text = std::fs::read_to_string(relay_arm()).unwrap();
    let scale = |text: &str, attr: &str| {
        let mut out = String::new();
        let mut rest = text;
        let key = format!("{attr}=\"");
        while let Some(at) = rest.find(&key) {
            let (head, tail) = rest.split_at(at + key.len());
            let end = tail.find('"').unwrap();
            let scaled: Vec<String> = tail[..end]
                .split_whitespace()
                .map(|v| format!("{}", v.parse::<f64>().unwrap() * k))
                .collect();
            out.push_str(head);
            out.push_str(&scaled.join(" "));
            rest = &tail[end..];
        }
        out.push_str(rest);
        out
    };
    let path = dir.join("stretched.urdf");
    std::fs::write(&path, scale(&scale(&text, "xyz"), "length")).unwrap();
    path
}

#[test]
fn a_margin_past_100_mm_is_measured_out_to_it_and_a_clearance_past_reach_says_at_least() {
    let dir = tempfile::tempdir().unwrap();
    // Its links and the station keep more than 150 mm from each other at all-zero.
    let arm = stretched_relay_arm(dir.path(), 6.0);
    let mut req = request(arm.clone(), ["base_plate", "tool_plate"], dir.path());
    req.margin_m = 0.15;
    let c = compose(&req).unwrap_or_else(|e| panic!("{e}"));
    assert!(c.home_clearance_m >= 0.15, "{}", c.home_clearance_m);
    assert!(c.home_clearance_at_least);
    // A smaller margin is measured out to 100 mm: nothing closer says "at least 100".
    req.margin_m = 0.05;
    let c = compose(&req).unwrap_or_else(|e| panic!("{e}"));
    assert!(c.home_clearance_at_least && (c.home_clearance_m - 0.1).abs() < 1e-12);
    // The command says so, and never gives the distance measured out to as the clearance.
    let out = dir.path().join("stretched.xml");
    let run = support::walk()
        .args(["model", "compose", "--arm"])
        .arg(&arm)
        .arg("--station")
        .arg(parts("module_station.xml"))
        .args([
            "--feet",
            "base_plate,tool_plate",
            "--margin-mm",
            "150",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{run:?}");
    assert!(
        text.contains("at least 150.0 mm clear of the station"),
        "{text}"
    );
}

#[test]
fn a_texture_with_a_file_per_face_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let station = edited(
        &parts("module_station.xml"),
        dir.path().join("station.xml"),
        |t| {
            t.replacen(
                "<asset>",
                "<asset><texture name=\"sky_faces\" type=\"skybox\" fileright=\"r.png\" \
                 fileleft=\"l.png\" fileup=\"u.png\" filedown=\"d.png\" filefront=\"f.png\" \
                 fileback=\"b.png\"/>",
                1,
            )
        },
    );
    let mut req = request(relay_arm(), ["base_plate", "tool_plate"], dir.path());
    req.station = station;
    let err = compose(&req).unwrap_err().to_string();
    assert!(
        err.contains("texture `sky_faces` gives a file per face") && err.contains("station.xml"),
        "{err}"
    );
}
