//! Walking a cluttered station: with an antenna mast or a dish standing on the hull beside the
//! default route — cases the guide arc alone cannot clear — or obstacles that leave only
//! landings from which the next step cannot lift off, the planner still walks the route
//! (looking ahead to another landing, or through a transfer found in joint space, to a
//! pre-approach configuration far along the self-motion or found from the docked end, also
//! from a docked configuration solved from a random seed), lands within tolerance, touches
//! nothing and keeps every margin; and the same inputs give the same plan whatever else the
//! machine is doing.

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

/// Two handrails and a dish on a mast between s0 and s1 (the clutter benchmark's problem 54):
/// the first choice of s0 -> s1 lands with the shoulder yaw on its −120° limit, from where the
/// lift-off of s1 -> s2 cannot move straight up, and so do the other landings a search toward
/// every blocked branch at once reaches; a search toward one branch alone lands elsewhere.
pub(crate) const LIMIT_TRAP: &str = r#"<body name="clutter0" pos="0.2677067545890727 0.04622461313810651 0.09427770224306695" euler="-26.11883842491563 0 0"><geom name="rail0" type="capsule" fromto="-0.04966238406028607 0 0.025805396089339593 0.04966238406028607 0 0.025805396089339593" size="0.003"/><geom name="post0a" type="capsule" fromto="-0.04966238406028607 0 0 -0.04966238406028607 0 0.025805396089339593" size="0.003"/><geom name="post0b" type="capsule" fromto="0.04966238406028607 0 0 0.04966238406028607 0 0.025805396089339593" size="0.003"/></body><body name="clutter1" pos="0.09505061687701984 0.09244942395156239 0.04978055856480804" euler="-61.69919642248175 0 0"><geom name="rail1" type="capsule" fromto="-0.06572905484876115 0 0.03035624755253685 0.06572905484876115 0 0.03035624755253685" size="0.003"/><geom name="post1a" type="capsule" fromto="-0.06572905484876115 0 0 -0.06572905484876115 0 0.03035624755253685" size="0.003"/><geom name="post1b" type="capsule" fromto="0.06572905484876115 0 0 0.06572905484876115 0 0.03035624755253685" size="0.003"/></body><body name="clutter2" pos="0.27016665111979155 0.03814103131583999 0.0978277145300048" euler="-21.299796251106173 0 0"><geom name="dishmast2" type="cylinder" fromto="0 0 0 0 0 0.09180273991160873" size="0.004"/><geom name="dish2" type="cylinder" pos="0 0 0.09180273991160873" size="0.026011346929427245 0.003"/></body>"#;

/// Two masts, two dishes and a plate between s0 and s1 (the clutter benchmark's problem 99):
/// every landing of s0 -> s1 whose approach is tracked down from the pre-approach pose slides
/// the shoulder yaw onto its limit, from where s1 -> s2 cannot lift off; a landing found from
/// the docked end, backed out along the socket's axis, stays off it.
const DOCKED_END: &str = r#"<body name="clutter0" pos="0.12146625239317617 0.09769241654584375 0.03848625403223016" euler="-68.49787385091918 0 0"><geom name="mast0" type="cylinder" fromto="0 0 0 0 0 0.07043706500641006" size="0.0053606290070859226"/></body><body name="clutter1" pos="-0.03431235634781659 0.0908279159118888 0.05268101831877263" euler="-59.88587644182936 0 0"><geom name="dishmast1" type="cylinder" fromto="0 0 0 0 0 0.04896727498462385" size="0.004"/><geom name="dish1" type="cylinder" pos="0 0 0.04896727498462385" size="0.029057309796056446 0.003"/></body><body name="clutter2" pos="0.07320132762318678 0.06733629828146057 0.08056564363145229" euler="-39.88868221140109 0 0"><geom name="dishmast2" type="cylinder" fromto="0 0 0 0 0 0.09912788756192395" size="0.004"/><geom name="dish2" type="cylinder" pos="0 0 0.09912788756192395" size="0.02433865241934311 0.003"/></body><body name="clutter3" pos="0.26817651610978693 0.08633644027490509 0.059758004322916836" euler="-55.310848228225595 0 0"><geom name="plate3" type="box" pos="0 0 0.017515920437570272" euler="0 0 65.18350454787593" size="0.0175331120236773 0.001 0.017515920437570272"/></body><body name="clutter4" pos="0.19834392637353698 0.09467363147530815 0.0454081876237925" euler="-64.376288486694 0 0"><geom name="mast4" type="cylinder" fromto="0 0 0 0 0 0.057043071621983965" size="0.004989112385875892"/></body>"#;

/// Five obstacles crowding the approach to s1 (the clutter benchmark's problem 129): only a
/// pre-approach configuration a radian or more along the branch's self-motion has an approach
/// that keeps the margins.
const FAR_SELF_MOTION: &str = r#"<body name="clutter0" pos="0.2919654683881741 0.058341980791542986 0.0872995605791875" euler="-33.754663841653716 0 0"><geom name="mast0" type="cylinder" fromto="0 0 0 0 0 0.08425212144818009" size="0.004268855031447701"/></body><body name="clutter1" pos="0.1506793262305373 0.01446004908412489 0.1039995527898303" euler="-7.915630362757497 0 0"><geom name="plate1" type="box" pos="0 0 0.019751397796851165" euler="0 0 22.30581900556349" size="0.022997701055079083 0.001 0.019751397796851165"/></body><body name="clutter2" pos="-0.03812125999958617 0.0627598092093409 0.08417960767315995" euler="-36.706240358062615 0 0"><geom name="rail2" type="capsule" fromto="-0.07354899204581684 0 0.0393295318648471 0.07354899204581684 0 0.0393295318648471" size="0.003"/><geom name="post2a" type="capsule" fromto="-0.07354899204581684 0 0 -0.07354899204581684 0 0.0393295318648471" size="0.003"/><geom name="post2b" type="capsule" fromto="0.07354899204581684 0 0 0.07354899204581684 0 0.0393295318648471" size="0.003"/></body><body name="clutter3" pos="0.17464939779475025 0.0037591879040640925 0.10493268559558522" euler="-2.051729907234602 0 0"><geom name="dishmast3" type="cylinder" fromto="0 0 0 0 0 0.07342944095409881" size="0.004"/><geom name="dish3" type="cylinder" pos="0 0 0.07342944095409881" size="0.02625524264438363 0.003"/></body><body name="clutter4" pos="0.0756573975513297 0.061899413849292574 0.08481428278959863" euler="-36.12282758769536 0 0"><geom name="mast4" type="cylinder" fromto="0 0 0 0 0 0.13753007707485893" size="0.005643870642385561"/></body>"#;

/// Two masts, two plates and a handrail around s1 (the clutter benchmark's problem 42): every
/// landing of s0 -> s1 near a branch's closest configuration leaves s1 -> s2's lift-off on a
/// joint limit or at a singular configuration; a landing found from a docked configuration
/// solved from a random seed, far along its self-motion, lifts off.
const RANDOM_DOCKED: &str = r#"<body name="clutter0" pos="0.24379347315986866 0.07549306634184291 0.07297805789623416" euler="-45.97046203253191 0 0"><geom name="mast0" type="cylinder" fromto="0 0 0 0 0 0.09491665104359957" size="0.00559349874854383"/></body><body name="clutter1" pos="0.10118872515401316 0.01634866813430293 0.10371943429384113" euler="-8.957489082807768 0 0"><geom name="plate1" type="box" pos="0 0 0.017366732097368002" euler="0 0 9.684944125656587" size="0.016490905032813932 0.001 0.017366732097368002"/></body><body name="clutter2" pos="0.24933589561048286 0.036118568893694504 0.09859233733445741" euler="-20.119932331806467 0 0"><geom name="rail2" type="capsule" fromto="-0.057242854339468685 0 0.03176420705201742 0.057242854339468685 0 0.03176420705201742" size="0.003"/><geom name="post2a" type="capsule" fromto="-0.057242854339468685 0 0 -0.057242854339468685 0 0.03176420705201742" size="0.003"/><geom name="post2b" type="capsule" fromto="0.057242854339468685 0 0 0.057242854339468685 0 0.03176420705201742" size="0.003"/></body><body name="clutter3" pos="0.07663622883558928 0.04067643244499939 0.09680097026139459" euler="-22.792480310423713 0 0"><geom name="plate3" type="box" pos="0 0 0.030858385652089475" euler="0 0 9.86598511020417" size="0.013538520587084714 0.001 0.030858385652089475"/></body><body name="clutter4" pos="0.20915787200911662 0.09779014075981292 0.038237264156526375" euler="-68.6438312345451 0 0"><geom name="mast4" type="cylinder" fromto="0 0 0 0 0 0.09901108081838664" size="0.0048786415826295995"/></body>"#;

/// The shipped model with `obstacle` (a body in the world) added, written into `dir`.
pub(crate) fn cluttered(dir: &std::path::Path, obstacle: &str) -> std::path::PathBuf {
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

/// Step 1's transfer went through joint space (not the guide arc).
fn step_1_moved_in_joint_space(report: &WalkReport) {
    assert!(
        report.steps[0].transfer_segments > 0,
        "{:?}",
        report.steps[0]
    );
}

#[test]
fn a_dish_beside_the_route_is_passed_without_touching_it() {
    let report = walk_with(DISH);
    lands_cleanly(&report);
}

#[test]
fn a_landing_that_would_leave_the_next_lift_off_on_a_joint_limit_is_traded_for_another() {
    let report = walk_with(LIMIT_TRAP);
    lands_cleanly(&report);
    step_1_moved_in_joint_space(&report);
}

#[test]
fn a_landing_found_from_the_docked_end_keeps_the_next_lift_off_off_a_joint_limit() {
    lands_cleanly(&walk_with(DOCKED_END));
}

#[test]
fn a_landing_docked_from_a_random_seed_lifts_off_where_the_branches_landings_cannot() {
    let report = walk_with(RANDOM_DOCKED);
    lands_cleanly(&report);
    step_1_moved_in_joint_space(&report);
}

#[test]
fn a_pre_approach_far_along_the_self_motion_clears_a_crowded_approach() {
    let report = walk_with(FAR_SELF_MOTION);
    lands_cleanly(&report);
    step_1_moved_in_joint_space(&report);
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
    let busy = support::with_cores_busy(|| walk_with(MAST));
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
