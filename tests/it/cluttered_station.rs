//! Walking a cluttered station: with an antenna mast or a dish standing on the hull beside the
//! default route — cases the guide arc alone cannot clear — the planner still walks the route
//! (looking ahead to another landing, or through a transfer found in joint space), lands
//! within tolerance, touches nothing and keeps every margin; and the same inputs give the same
//! plan whatever else the machine is doing.

use stationarm::config::WalkConfig;
use stationarm::exec::run_walk;
use stationarm::output::WalkReport;

use crate::support;

/// A dish on a mast on the large hull between s0 and s1: the default step s1 -> s2 over the
/// guide arc brings the lower boom within 2.5 mm of it.
const DISH: &str = r#"<body name="clutter0" pos="0.1360 0.0881 0.0572" euler="-57.01 0 0"><geom name="dishmast0" type="cylinder" fromto="0 0 0 0 0 0.0877" size="0.004"/><geom name="dish0" type="cylinder" pos="0 0 0.0877" size="0.0255 0.003"/></body>"#;

/// An antenna mast 10 cm tall near s1: the guide arc of s1 -> s2 brings the lower boom within
/// 4.9 mm of it, below the 5 mm margin.
const MAST: &str = r#"<body name="clutter0" pos="0.2271 0.0958 0.0429" euler="-65.88 0 0"><geom name="mast0" type="cylinder" fromto="0 0 0 0 0 0.1038" size="0.0041"/></body>"#;

/// The shipped model with `obstacle` (a body in the world) added, written into `dir`.
fn cluttered(dir: &std::path::Path, obstacle: &str) -> std::path::PathBuf {
    let xml = support::shipped_xml();
    let anchor = r#"<body name="view_target""#;
    assert!(xml.contains(anchor));
    let path = dir.join("cluttered.xml");
    std::fs::write(
        &path,
        xml.replacen(anchor, &format!("{obstacle}\n{anchor}"), 1),
    )
    .unwrap();
    path
}

/// The default walk on the shipped model with `obstacle`, without outputs.
fn walk_with(obstacle: &str) -> WalkReport {
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = WalkConfig::new(cluttered(dir.path(), obstacle));
    cfg.output.dir = None;
    cfg.output.frames = None;
    run_walk(&cfg).unwrap()
}

fn lands_cleanly(report: &WalkReport) {
    assert_eq!(report.route, ["s0", "s1", "s2"]);
    for s in &report.steps {
        assert!(s.latched, "step {} not latched", s.index);
        assert!(s.landing_position_error_mm < 0.5 && s.landing_orientation_error_deg < 0.2);
        assert_eq!(s.unexpected_contacts, 0, "step {} touched", s.index);
        assert!(
            s.min_clearance_mm > 4.0,
            "step {}: clearance {} mm",
            s.index,
            s.min_clearance_mm
        );
        assert!(s.min_self_clearance_mm > 0.0, "step {}", s.index);
    }
}

#[test]
fn a_dish_beside_the_route_is_passed_without_touching_it() {
    let report = walk_with(DISH);
    lands_cleanly(&report);
}

#[test]
fn a_mast_the_guide_arc_grazes_is_passed_by_a_transfer_found_in_joint_space() {
    let report = walk_with(MAST);
    lands_cleanly(&report);
    assert!(
        report.steps.iter().any(|s| s.transfer_segments > 0),
        "no step needed a joint-space transfer: {:?}",
        report
            .steps
            .iter()
            .map(|s| s.via_height_m)
            .collect::<Vec<_>>()
    );
}

#[test]
fn the_same_cluttered_walk_plans_the_same_with_the_machine_busy() {
    let quiet = walk_with(MAST);
    // Two threads kept busy while the same walk plans again.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let burners: Vec<_> = (0..2)
        .map(|_| {
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut x = 1u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                }
                x
            })
        })
        .collect();
    let busy = walk_with(MAST);
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    for b in burners {
        b.join().unwrap();
    }
    let plan = |r: &WalkReport| {
        r.steps
            .iter()
            .map(|s| {
                (
                    s.via_height_m,
                    s.transfer_segments,
                    s.duration_s,
                    s.landing_position_error_mm,
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(plan(&quiet), plan(&busy));
}
