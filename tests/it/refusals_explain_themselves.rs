//! A refused walk says why: a step that no motion of the joints can make plannable (its target
//! out of reach, or the foot itself too close to an obstacle on its straight approach line) is
//! refused before any step is planned, naming what blocks it; a refused step names what blocked
//! each of its candidates; and a route search cut by its budget names the step that failed
//! farthest along the route as well as the cut.

use std::path::{Path, PathBuf};

use stationarm::config::Scenario;
use stationarm::exec::plan_walk;
use stationarm::planner::SearchPlanner;

use crate::cluttered_station::LIMIT_TRAP;
use crate::support;

/// A mast 29 mm from w2's axis: the foot plate (22 mm in radius) passes 3 mm from it on the
/// approach, whatever the joints.
const BLOCKER: &str =
    r#"<geom name="blocker" class="mast" fromto="0.029 0.46 0.105 0.029 0.46 0.2" size="0.004"/>"#;

/// A copy of `models/css.xml` in `dir` with `geom` added to the station, and a scenario on it
/// (`body` after the model line); the scenario's path.
fn css_with(dir: &Path, geom: &str, body: &str) -> PathBuf {
    let xml = support::model_xml("css.xml");
    let anchor = "      <!-- Clutter on Mengtian";
    assert!(xml.contains(anchor));
    let xml = xml.replacen(anchor, &format!("      {geom}\n{anchor}"), 1);
    std::fs::write(dir.join("css.xml"), xml).unwrap();
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, format!("model = \"css.xml\"\n{body}")).unwrap();
    scenario
}

/// The error line of `walk` on `scenario`, which must exit with the planning code, 2.
fn refused(scenario: &Path, extra: &[&str]) -> String {
    let out = scenario.with_file_name("out");
    let mut args = vec![
        "--scenario",
        scenario.to_str().unwrap(),
        "--no-render",
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    support::fails_with(2, &args)
}

#[test]
fn a_target_out_of_reach_is_refused_before_any_step_is_planned() {
    let dir = tempfile::tempdir().unwrap();
    // Steps 1 and 2 plan; t8, on the far side of Tianhe's small column, is out of reach from
    // w1. Searched for, the other landings of steps 1 and 2 would spend the budget of one step
    // plan and the refusal would say so: refused up front, it names the step alone.
    let body = "[start]\nsocket = \"t6\"\n[goal]\nroute = [\"n1\", \"w1\", \"t8\"]\n\
                [planning]\nmax_plans = 1\n";
    let err = refused(&css_with(dir.path(), "", body), &[]);
    assert!(
        err.starts_with("Error: step 3 (w1 -> t8) cannot be planned: docked pose is unreachable"),
        "{err}"
    );
    assert!(!err.contains("cut"), "{err}");
}

#[test]
fn an_approach_blocked_whatever_the_joints_names_the_foot_and_the_obstacle() {
    let dir = tempfile::tempdir().unwrap();
    let body = "[start]\nsocket = \"t6\"\n[goal]\nroute = [\"n1\", \"w1\", \"w2\"]\n";
    let scenario = css_with(dir.path(), BLOCKER, body);
    let blocked = "the approach line is blocked whatever the joints: the foot comes within 3.0 mm";
    let err = refused(&scenario, &[]);
    assert!(
        err.starts_with(&format!(
            "Error: step 3 (w1 -> w2) cannot be planned: {blocked} (foot_b_plate and blocker)"
        )),
        "{err}"
    );
    // A goal no foot can dock on is refused before the route search.
    let err = refused(&scenario, &["--goal", "w2"]);
    assert!(
        err.starts_with(&format!(
            "Error: no route from t6 to w2: no step can dock on w2: {blocked}"
        )),
        "{err}"
    );
}

#[test]
fn a_refused_step_names_what_blocked_each_of_its_candidates() {
    let dir = tempfile::tempdir().unwrap();
    // A wall standing across the module's +y side at x = 0.10, in the way of both steps.
    let wall = r#"<body name="wall"><geom name="wall" type="box" pos="0.10 0.35 0" size="0.003 0.2 0.2"/></body>"#;
    let xml = support::shipped_xml();
    let anchor = r#"<body name="view_target""#;
    std::fs::write(
        dir.path().join("m.xml"),
        xml.replacen(anchor, &format!("{wall}\n{anchor}"), 1),
    )
    .unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(&scenario, "model = \"m.xml\"\n").unwrap();
    let err = refused(&scenario, &[]);
    let (closest, each) = err
        .split_once("; what blocked each candidate: ")
        .unwrap_or_else(|| panic!("no candidate named: {err}"));
    // Which step it stops first depends on how far the planner gets round it.
    assert!(
        closest.starts_with("Error: step ")
            && closest.contains(" cannot be planned: no collision-free path"),
        "{closest}"
    );
    let candidates: Vec<&str> = each.split("; ").collect();
    let guide_arcs = candidates
        .iter()
        .filter(|c| c.starts_with("branch ") && c.contains(", guide arc: "))
        .count();
    assert!(guide_arcs >= 2, "{candidates:?}");
    assert!(
        candidates
            .iter()
            .any(|c| c.starts_with("joint space toward branch")),
        "{candidates:?}"
    );
    // Each names what blocked it: a phase, a distance and the two geoms.
    for c in candidates.iter().filter(|c| c.contains("guide arc")) {
        assert!(c.contains(" mm (") && c.contains(" and wall)"), "{c}");
    }
}

#[test]
fn a_search_cut_by_its_budget_names_the_step_that_failed_and_the_cut() {
    // Step 1's first landing leaves step 2's lift-off on a joint limit: only another landing of
    // step 1 gets on, and a budget of one step plan is spent on step 2's other landings.
    let dir = tempfile::tempdir().unwrap();
    let model = crate::cluttered_station::cluttered(dir.path(), LIMIT_TRAP);
    let scenario = dir.path().join("s.toml");
    let body = format!("model = {model:?}\n[planning]\nmax_plans = 1\n");
    std::fs::write(&scenario, body).unwrap();
    let err = refused(&scenario, &[]);
    assert!(
        err.starts_with("Error: step 2 (s1 -> s2) cannot be planned: "),
        "{err}"
    );
    assert!(
        err.ends_with(
            "the search for other landings of the earlier steps was then cut: planning spent \
             its budget of 1 step plans (planning.max_plans)"
        ),
        "{err}"
    );
    // With the default budget, another landing of step 1 gets on.
    let mut cfg = Scenario::load(&scenario).unwrap().walk;
    cfg.planning_max_plans = stationarm::config::WalkConfig::new(model).planning_max_plans;
    let plan = plan_walk(&cfg, &SearchPlanner).unwrap();
    assert_eq!(plan.route, ["s0", "s1", "s2"]);
}
