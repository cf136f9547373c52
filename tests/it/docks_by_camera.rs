//! Docking by what the foot's camera sees: the default walk docks by camera and each landing
//! follows the camera's last estimate (not the truth); a model without foot cameras, or a
//! route socket without a tag, is refused before anything moves; a hidden tag fails the step
//! as a lost tag after the capture's retries; the conventions of cameras and tags are checked
//! at load; the shipped tag textures and `walk tag` are the tag family's own images.

use stationarm::config::{Sensing, WalkConfig};
use stationarm::model::{ArmSpec, ModelError};
use stationarm::sensing::{tag_image, Intrinsics, TagDetector};
use stationarm::sim::{Sim, SimError};

use crate::support::{self, fails_with_in, model_path};

fn camera_walk() -> WalkConfig {
    let mut cfg = WalkConfig::new(model_path());
    cfg.capture.sensing = Sensing::Camera;
    cfg
}

#[test]
fn the_default_walk_docks_by_camera_and_each_landing_follows_the_cameras_last_estimate() {
    let report = stationarm::exec::run_walk(&camera_walk()).unwrap();
    assert_eq!(report.sensing, "camera");
    assert!(report.notes.is_empty(), "{:?}", report.notes);
    assert_eq!(report.steps.len(), 2);
    for step in &report.steps {
        assert!(step.latched, "step {}", step.index);
        assert_eq!(step.capture_attempts, 1, "step {}", step.index);
        // The default three looks and the capture check's, all of them finding the tag.
        let purposes: Vec<&str> = step.sightings.iter().map(|s| s.purpose.as_str()).collect();
        assert_eq!(purposes, ["approach", "closing", "closing", "capture"]);
        assert!(step.sightings.iter().all(|s| s.found));
        assert_eq!(step.looks, 4);
        // The landing is where the last closing look put the socket: its error is that
        // estimate's error, which is not zero (the camera is not the truth).
        let last = &step.sightings[2];
        let estimate_mm = last.error_mm.unwrap();
        assert!(estimate_mm > 1e-3, "step {}: {estimate_mm}", step.index);
        let landing = step.landing_position_error_mm;
        assert!(
            (landing - estimate_mm).abs() < 0.005,
            "step {}: landed {landing} mm off, the last estimate was {estimate_mm} mm off",
            step.index
        );
        assert!(landing < 0.5, "step {}: {landing}", step.index);
        // Each look nearer than the one before.
        let d: Vec<f64> = step.sightings.iter().map(|s| s.distance_mm).collect();
        assert!(d[0] > 30.0 && d[1] < 6.0 && d[2] < 1.0, "{d:?}");
        assert!(step
            .sightings
            .iter()
            .all(|s| s.reprojection_px.unwrap() < 0.5));
    }
}

#[test]
fn camera_sensing_on_a_model_without_foot_cameras_is_refused_before_anything_moves() {
    let dir = tempfile::tempdir().unwrap();
    let xml = support::shipped_xml()
        .replace(
            "<camera name=\"foot_a_camera\" pos=\"0.039 0 0.025\" fovy=\"60\"/>",
            "",
        )
        .replace(
            "<camera name=\"foot_b_camera\" pos=\"0.039 0 0.025\" fovy=\"60\"/>",
            "",
        );
    assert!(!xml.contains("_camera\""));
    std::fs::write(dir.path().join("m.xml"), xml).unwrap();
    let out = dir.path().join("out");
    let err = fails_with_in(
        1,
        Some(dir.path()),
        &[
            "--model",
            "m.xml",
            "--sensing",
            "camera",
            "--no-render",
            "--out",
            "out",
        ],
    );
    assert!(err.contains("the model's feet have no cameras"), "{err}");
    assert!(!out.exists(), "the refused walk opened its folder");
    // With ground truth the same model walks, and says how it sensed.
    let mut cfg = WalkConfig::new(dir.path().join("m.xml"));
    cfg.capture.sensing = Sensing::Truth;
    let report = stationarm::exec::run_walk(&cfg).unwrap();
    assert_eq!(report.sensing, "truth");
    assert!(
        report
            .notes
            .iter()
            .any(|n| n.contains("the model has no foot cameras")),
        "{:?}",
        report.notes
    );
}

#[test]
fn a_route_socket_without_a_tag_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let tag =
        "<geom name=\"socket_s2_tag\" class=\"tag\" pos=\"0.039 0 -0.001\" material=\"tag_2\"/>";
    let xml = support::shipped_xml();
    assert!(xml.contains(tag));
    std::fs::write(dir.path().join("m.xml"), xml.replace(tag, "")).unwrap();
    let err = fails_with_in(
        1,
        Some(dir.path()),
        &[
            "--model",
            "m.xml",
            "--sensing",
            "camera",
            "--no-render",
            "--out",
            "out",
        ],
    );
    assert!(err.contains("socket `s2` has no tag"), "{err}");
}

#[test]
fn a_hidden_tag_fails_the_step_as_lost_after_every_retry_with_the_arm_held() {
    // s1's tag sunk into the hull: no camera sees it.
    let dir = tempfile::tempdir().unwrap();
    let tag = "name=\"socket_s1_tag\" class=\"tag\" pos=\"0.039 0 -0.001\"";
    let xml = support::shipped_xml();
    assert!(xml.contains(tag));
    let xml = xml.replace(
        tag,
        "name=\"socket_s1_tag\" class=\"tag\" pos=\"0.039 0 -0.03\"",
    );
    std::fs::write(dir.path().join("m.xml"), xml).unwrap();
    let err = fails_with_in(
        3,
        Some(dir.path()),
        &[
            "--model",
            "m.xml",
            "--sensing",
            "camera",
            "--no-render",
            "--out",
            "out",
        ],
    );
    assert!(
        err.contains("step 1: foot b could not dock on socket s1: its camera lost the socket's tag on the last approach")
            && err.contains("tag 1 of socket `s1` is not in view of `foot_b_camera`"),
        "{err}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out/report.json")).unwrap())
            .unwrap();
    assert_eq!(report["failure"]["kind"], "tag_lost");
    assert_eq!(report["failure"]["holding_foot"], "a");
    let step = &report["steps"][0];
    assert_eq!(step["capture_attempts"], 3, "the two retries were made");
    assert!(step["sightings"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s["found"] == false && s["error_mm"].is_null()));
}

/// The shipped model with `edit` applied, loaded: the model error.
fn refused(edit: impl Fn(String) -> String) -> String {
    match Sim::from_xml_str(&edit(support::shipped_xml()), &ArmSpec::default()) {
        Err(SimError::Model(e @ ModelError::BadSensor { .. })) => e.to_string(),
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("loaded"),
    }
}

#[test]
fn cameras_and_tags_that_break_their_conventions_are_refused_at_load_naming_them() {
    let one_camera = refused(|x| {
        x.replace(
            "<camera name=\"foot_b_camera\" pos=\"0.039 0 0.025\" fovy=\"60\"/>",
            "",
        )
    });
    assert!(
        one_camera.contains("`foot_b_camera` one foot has a camera"),
        "{one_camera}"
    );
    let sideways = refused(|x| {
        x.replacen(
            "<camera name=\"foot_a_camera\" pos=\"0.039 0 0.025\" fovy=\"60\"/>",
            "<camera name=\"foot_a_camera\" pos=\"0.039 0 0.025\" euler=\"90 0 0\" fovy=\"60\"/>",
            1,
        )
    });
    assert!(
        sideways.contains("`foot_a_camera` looks 90.0 deg off the foot's axis"),
        "{sideways}"
    );
    let twice = refused(|x| x.replace("material=\"tag_3\"", "material=\"tag_2\""));
    assert!(
        twice.contains("`socket_s3_tag` has tag id 2 as socket `s2` does"),
        "{twice}"
    );
    let oblong = refused(|x| {
        x.replace(
            "<geom name=\"socket_s0_tag\" class=\"tag\"",
            "<geom name=\"socket_s0_tag\" class=\"tag\" size=\"0.009 0.006 0.0005\"",
        )
    });
    assert!(
        oblong.contains("`socket_s0_tag` must be a box, square"),
        "{oblong}"
    );
    let untextured = refused(|x| x.replace("material=\"tag_4\"", "material=\"socket\""));
    assert!(
        untextured
            .contains("`socket_s4_tag` has no material with a 2D texture named `tag36h11_<id>`"),
        "{untextured}"
    );
}

/// The id the detector reads in a gray tag image, drawn on a white page around it.
fn read_tag(side: u32, gray: &[u8]) -> Vec<u32> {
    let pad = side / 2;
    let page = side + 2 * pad;
    let mut rgb = vec![255u8; (page * page * 3) as usize];
    for y in 0..side {
        for x in 0..side {
            let v = gray[(y * side + x) as usize];
            let at = (((y + pad) * page + x + pad) * 3) as usize;
            rgb[at..at + 3].copy_from_slice(&[v, v, v]);
        }
    }
    let k = Intrinsics::from_fovy(60.0, page, page);
    TagDetector::new()
        .unwrap()
        .find(&rgb, page, page, &k, |_| Some(0.01))
        .unwrap()
        .iter()
        .map(|s| s.id)
        .collect()
}

#[test]
fn the_shipped_tag_textures_are_the_familys_images_and_read_back_as_their_ids() {
    let dir = support::root().join("models/tags");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 21, "{files:?}");
    for file in files {
        let name = file.file_stem().unwrap().to_str().unwrap();
        let id: u32 = stationarm::model::tag_id_of_texture(name).expect(name);
        let (w, h, rgb) = stationarm::media::read_png(&file).unwrap();
        let (side, gray) = tag_image(id, 20).unwrap();
        assert_eq!((w, h), (side, side), "{name}");
        let drawn: Vec<u8> = rgb.chunks_exact(3).map(|p| p[0]).collect();
        assert_eq!(drawn, gray, "{name} is not tag {id}'s image");
        assert_eq!(read_tag(side, &gray), [id], "{name}");
    }
}

#[test]
fn walk_tag_writes_a_tag_the_detector_reads_back_and_never_replaces_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.png");
    support::walk()
        .args(["tag", "123", "--cell-px", "8", "--out"])
        .arg(&out)
        .assert()
        .success();
    let (w, _, rgb) = stationarm::media::read_png(&out).unwrap();
    assert_eq!(w, 80);
    let gray: Vec<u8> = rgb.chunks_exact(3).map(|p| p[0]).collect();
    assert_eq!(read_tag(w, &gray), [123]);
    let before = std::fs::read(&out).unwrap();
    let err = fails_with_in(1, Some(dir.path()), &["tag", "7", "--out", "t.png"]);
    assert!(err.contains("an existing file is never replaced"), "{err}");
    assert_eq!(std::fs::read(&out).unwrap(), before);
    let err = fails_with_in(1, Some(dir.path()), &["tag", "587"]);
    assert!(err.contains("the family's ids are 0 to 586"), "{err}");
}

#[test]
fn the_telemetry_of_a_camera_walk_carries_the_latest_looks_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    support::walk()
        .args([
            "--sensing",
            "camera",
            "--no-render",
            "--no-plots",
            "--no-page",
            "-q",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    let csv = std::fs::read_to_string(out.join("telemetry.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[header.len() - 3..],
        ["seen_error_mm", "seen_error_deg", "reprojection_px"]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows[0].last(), Some(&""), "no look yet at t = 0");
    let report: stationarm::output::WalkReport =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let last = report.steps.last().unwrap().sightings.last().unwrap();
    let end = rows.last().unwrap();
    let seen_mm: f64 = end[end.len() - 3].parse().unwrap();
    assert!(
        (seen_mm - last.error_mm.unwrap()).abs() < 1e-6,
        "{seen_mm} vs {last:?}"
    );
    // Sensing the truth, the telemetry has no such columns.
    let truth = dir.path().join("truth");
    support::walk()
        .args(["--no-render", "--no-plots", "--no-page", "-q", "-o"])
        .arg(&truth)
        .assert()
        .success();
    let header = std::fs::read_to_string(truth.join("telemetry.csv")).unwrap();
    assert!(!header.lines().next().unwrap().contains("seen_error"));
}

#[test]
fn a_camera_mounted_off_its_drawing_lands_the_foot_off_by_the_cameras_error() {
    // Only the cameras are off their mounts (up to 1.5 mm, no tilt): the truth would land on
    // the socket; the camera, taken as drawn, puts the socket where its displacement says, and
    // the foot lands off by about that.
    let model = model_path();
    let (p, moved) = (0..)
        .map(|seed| stationarm::sim::Perturbation {
            seed,
            camera_position: 0.0015,
            ..Default::default()
        })
        .find_map(|p| {
            let mut sim = Sim::load(&model).unwrap();
            let drawn: Vec<_> = sim.station().cameras.iter().flatten().cloned().collect();
            sim.perturb(&p);
            let moved: Vec<f64> = drawn
                .iter()
                .map(|c| {
                    let now = nalgebra::Vector3::from(sim.model().cam_pos()[c.id]);
                    (now - c.in_foot.translation.vector).norm() * 1000.0
                })
                .collect();
            moved.iter().all(|&m| m > 0.8).then_some((p, moved))
        })
        .unwrap();
    let mut cfg = camera_walk();
    cfg.perturb = Some(p);
    let report = stationarm::exec::run_walk(&cfg).unwrap();
    for step in &report.steps {
        let swing = if step.swing_foot == stationarm::model::Foot::A {
            0
        } else {
            1
        };
        let landed = step.landing_position_error_mm;
        assert!(
            (landed - moved[swing]).abs() < 0.35,
            "step {}: landed {landed} mm off, its camera is {} mm off",
            step.index,
            moved[swing]
        );
    }
}

#[test]
fn a_tag_that_repeats_its_texture_or_faces_away_is_refused_at_load() {
    let repeated = refused(|x| {
        x.replace(
            "<material name=\"tag_5\" texture=\"tag36h11_5\"",
            "<material name=\"tag_5\" texture=\"tag36h11_5\" texrepeat=\"2 2\"",
        )
    });
    assert!(
        repeated.contains("`socket_s5_tag` has a material that repeats its texture"),
        "{repeated}"
    );
    let away = refused(|x| {
        x.replace(
            "<geom name=\"socket_s6_tag\" class=\"tag\"",
            "<geom name=\"socket_s6_tag\" class=\"tag\" euler=\"180 0 0\"",
        )
    });
    assert!(
        away.contains("`socket_s6_tag` faces 180.0 deg away from the socket's axis"),
        "{away}"
    );
}
