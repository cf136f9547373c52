//! The servos and sensors as on orbit, each off by default: servo set-points updated at a
//! control rate and held between updates, a torque limit no servo exceeds, encoders whose
//! readings are whole counts with seeded noise, and a camera whose image is older than the look.

use std::path::{Path, PathBuf};

use crate::support::{self, fails_with_in};

/// Walks the default route with `settings` appended to a scenario on the shipped model,
/// writing telemetry into `dir/out`; the telemetry's header and rows.
fn walk_with(dir: &Path, settings: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let scenario = support::scenario_with(dir, settings);
    let out = dir.join("out");
    support::walk()
        .arg("--scenario")
        .arg(&scenario)
        .args(["--no-render", "--no-plots", "--no-page", "-q", "-o"])
        .arg(&out)
        .assert()
        .success();
    telemetry(&out)
}

fn telemetry(out: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let csv = std::fs::read_to_string(out.join("telemetry.csv")).unwrap();
    let mut lines = csv
        .lines()
        .map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
    let header = lines.next().unwrap();
    (header, lines.collect())
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

#[test]
fn set_points_change_only_at_the_control_rate() {
    let dir = tempfile::tempdir().unwrap();
    let (header, rows) = walk_with(
        dir.path(),
        "[servo]\ncontrol_hz = 100.0\n[output]\ntelemetry_hz = 1000.0\n",
    );
    let (cmd, phase) = (
        column(&header, "q_cmd_shoulder_pitch"),
        column(&header, "phase"),
    );
    let transfer: Vec<f64> = rows
        .iter()
        .filter(|r| r[phase] == "transfer")
        .map(|r| r[cmd].parse().unwrap())
        .collect();
    assert!(transfer.len() > 1000, "{}", transfer.len());
    let changes = transfer.windows(2).filter(|w| w[0] != w[1]).count();
    // Ten physics steps (rows) per update: at most one change in ten rows, and it moves.
    assert!(changes > 50, "{changes}");
    assert!(
        // (+2: the transfer's first and last rows need not fall on an update.)
        changes <= transfer.len() / 10 + 2,
        "{changes} of {}",
        transfer.len()
    );
}

#[test]
fn no_servo_exceeds_its_torque_limit() {
    // The default walk asks about 0.03 N·m of its servos at most: a limit below that binds.
    let dir = tempfile::tempdir().unwrap();
    let scenario = support::scenario_with(dir.path(), "[servo]\ntorque_limit_nm = 0.02\n");
    let out = dir.path().join("out");
    // Whether the weakened arm still docks or not, its telemetry is written.
    support::walk()
        .arg("--scenario")
        .arg(&scenario)
        .args(["--no-render", "--no-plots", "--no-page", "-q", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let (header, rows) = telemetry(&out);
    let taus: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].starts_with("tau_"))
        .collect();
    assert_eq!(taus.len(), 7);
    let peak = rows
        .iter()
        .flat_map(|r| {
            taus.iter()
                .map(move |&i| r[i].parse::<f64>().unwrap().abs())
        })
        .fold(0.0, f64::max);
    assert!(peak <= 0.02 + 1e-6, "peak torque {peak}");
    assert!(peak > 0.019, "the limit was reached: {peak}");
}

#[test]
fn encoder_readings_are_whole_counts_and_noisy_readings_still_dock_the_same_each_time() {
    let dir = tempfile::tempdir().unwrap();
    let res = 0.05f64.to_radians();
    let (header, rows) = walk_with(dir.path(), "[servo]\nencoder_resolution_deg = 0.05\n");
    let q = column(&header, "q_elbow_pitch");
    for r in rows.iter().take(2000) {
        let v: f64 = r[q].parse().unwrap();
        assert!(
            ((v / res) - (v / res).round()).abs() < 0.01,
            "{v} is not a count"
        );
    }
    let noisy = "[servo]\nencoder_noise_deg = 0.01\n[perturb]\nseed = 3\n";
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let (_, ra) = walk_with(a.path(), noisy);
    let (_, rb) = walk_with(b.path(), noisy);
    assert_eq!(ra, rb, "the same seed, the same noise");
    let quiet = tempfile::tempdir().unwrap();
    let (_, rq) = walk_with(quiet.path(), "[perturb]\nseed = 3\n");
    assert_ne!(ra, rq, "the noise changed the walk");
}

#[test]
fn a_control_rate_above_the_physics_rate_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scenario: PathBuf = support::scenario_with(dir.path(), "[servo]\ncontrol_hz = 2000.0\n");
    let err = fails_with_in(
        1,
        None,
        &[
            "--scenario",
            scenario.to_str().unwrap(),
            "--no-render",
            "-o",
            "x",
        ],
    );
    assert!(
        err.contains("servo.control_hz = 2000 is above the physics rate (1000 Hz"),
        "{err}"
    );
}

#[test]
fn a_camera_that_sees_the_past_steers_the_foot_by_where_it_was() {
    // Looks take one image at the end of a 0.2 s pause: a latency within it docks, one of a
    // second sees the foot still moving toward the socket, and the landing goes astray.
    let dir = tempfile::tempdir().unwrap();
    let within = "[capture]\nsensing = \"camera\"\ncamera_latency_s = 0.1\n";
    walk_with(dir.path(), within);
    let late = tempfile::tempdir().unwrap();
    let scenario = support::scenario_with(
        late.path(),
        "[capture]\nsensing = \"camera\"\ncamera_latency_s = 1.0\n",
    );
    let err = fails_with_in(
        3,
        None,
        &[
            "--scenario",
            scenario.to_str().unwrap(),
            "--no-render",
            "-o",
            late.path().join("o").to_str().unwrap(),
        ],
    );
    assert!(err.contains("step 1"), "{err}");
}

#[test]
fn a_delayed_set_point_reaches_the_servo_that_much_later() {
    // The same walk with and without a 50 ms delay: the set-point a servo holds at t is the
    // one the undelayed walk held at t − 50 ms (read at 1 kHz, over the first transfer, which
    // both plan from the same start).
    let plain = tempfile::tempdir().unwrap();
    let late = tempfile::tempdir().unwrap();
    let every_step = "[output]\ntelemetry_hz = 1000.0\n";
    let (header, a) = walk_with(plain.path(), every_step);
    let (_, b) = walk_with(
        late.path(),
        &format!("[servo]\ndelay_s = 0.05\n{every_step}"),
    );
    let (cmd, phase) = (
        column(&header, "q_cmd_shoulder_pitch"),
        column(&header, "phase"),
    );
    // The first transfer: both walks plan it from the same start.
    let first: Vec<usize> = (1..a.len())
        .take_while(|&i| a[i][phase] != "look")
        .filter(|&i| a[i][phase] == "transfer")
        .collect();
    assert!(first.len() > 1000, "{}", first.len());
    let moving = first
        .iter()
        .filter(|&&i| a[i][cmd] != a[i - 1][cmd])
        .count();
    assert!(moving > 500, "the set-point moves: {moving}");
    for &i in &first[..first.len() - 50] {
        assert_eq!(b[i + 50][cmd], a[i][cmd], "row {i}");
    }
}

#[test]
fn a_camera_frame_rate_slower_than_the_looks_still_docks_on_older_frames() {
    let dir = tempfile::tempdir().unwrap();
    walk_with(
        dir.path(),
        "[capture]\nsensing = \"camera\"\ncamera_hz = 2.0\n",
    );
    let report: stationarm::output::WalkReport =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out/report.json")).unwrap())
            .unwrap();
    assert!(report.steps.iter().all(|s| s.latched));
    let now = tempfile::tempdir().unwrap();
    walk_with(now.path(), "[capture]\nsensing = \"camera\"\n");
    let current: stationarm::output::WalkReport =
        serde_json::from_str(&std::fs::read_to_string(now.path().join("out/report.json")).unwrap())
            .unwrap();
    assert_ne!(
        report.steps[0].sightings, current.steps[0].sightings,
        "2 frames a second: some look saw an older frame"
    );
}
