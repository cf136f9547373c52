//! Load a scenario, plan the walk, run it, read the report back: the library in a few lines.
//!
//! ```sh
//! cargo run --release --example load_plan_run
//! ```

use stationarm::config::Scenario;
use stationarm::exec::{plan_walk, run_walk};
use stationarm::output::WalkReport;
use stationarm::planner::SearchPlanner;

fn main() -> anyhow::Result<()> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    // 1. Load: the scenario names the model; every key it leaves out keeps its default.
    let mut cfg = Scenario::load(&root.join("scenarios/default.toml"))?.walk;
    cfg.output.dir = Some(std::env::temp_dir().join("stationarm-example"));
    cfg.output.frames = None; // no rendering: quick
    cfg.output.force = true; // the folder may hold an earlier run of this example
                             // 2. Plan: every step, on the station as drawn, before anything moves.
    let plan = plan_walk(&cfg, &SearchPlanner)?;
    println!(
        "planned {} in {:.3} s: steps of {:?} s",
        plan.route.join(" -> "),
        plan.planning_time_s,
        plan.step_durations_s
    );
    // 3. Run: the walk in MuJoCo, every safety check on; the outputs go to the folder.
    let report = run_walk(&cfg)?;
    // 4. Read: report.json is the same report, as a file.
    let dir = cfg.output.dir.as_ref().expect("set above");
    let back: WalkReport =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json"))?)?;
    assert_eq!(back.steps.len(), report.steps.len());
    for s in &back.steps {
        println!(
            "step {}: {} -> {} landed {:.6} mm / {:.6} deg off, clearance {:.1} mm, latched: {}",
            s.index,
            s.from,
            s.to,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.min_clearance_mm,
            s.latched
        );
    }
    println!("outputs in {}", dir.display());
    Ok(())
}
