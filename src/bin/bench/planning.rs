//! Planning: the route search to the underside socket and the default walk's planning,
//! against the cost of stepping the default walk.

use anyhow::Result;
use stationarm::config::{Goal, WalkConfig};
use stationarm::exec::plan_walk;
use stationarm::planner::SearchPlanner;

use crate::{goal, median, model};

/// Prints the planning figures; `bare` is the bare loop's seconds for the default walk.
pub fn report(bare: f64) -> Result<()> {
    let default = WalkConfig::new(model());
    let mut under = default.clone();
    under.goal = Goal::Socket("s4".into());
    let d: Vec<f64> = (0..5)
        .map(|_| plan_walk(&default, &SearchPlanner).map(|p| p.planning_time_s))
        .collect::<Result<_, _>>()?;
    let u: Vec<f64> = (0..3)
        .map(|_| plan_walk(&under, &SearchPlanner).map(|p| p.planning_time_s))
        .collect::<Result<_, _>>()?;
    let route = plan_walk(&under, &SearchPlanner)?.route;
    let (d, u) = (median(d), median(u));
    println!("\n3. planning (median)");
    println!("   default walk               {:>8.4} s", d);
    println!(
        "   underside route search     {:>8.3} s  ({})",
        u,
        route.join(" -> ")
    );
    goal("default walk planning", d * 1000.0, 10.0, false, " ms");
    goal(
        "underside search / stepping the default walk",
        u / bare,
        4.0,
        false,
        "x",
    );
    Ok(())
}
