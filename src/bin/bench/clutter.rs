//! Clutter: routes planned with obstacles standing on a hull, by the shipped planner and by the
//! guide arc alone, on the same problems in the same run: on the shipped module, the default
//! route (s0 -> s1 -> s2, 200 problems, seed 2026), and on the space station model, around
//! Tianhe's large column (t2 -> t3 -> t1, 100 problems, seed 2027), among the model's own
//! clutter.
//!
//! The generator: each problem has one to five obstacles, each of one of four
//! kinds — an antenna mast (a cylinder 4–6 mm in radius, 5–16 cm tall), a dish on a mast (a
//! disc 15–30 mm in radius on a mast 4–10 cm tall), a radiator plate (2–5 cm wide, 3–8 cm tall,
//! 2 mm thick, turned about the hull normal at random) or a handrail (a bar 8–16 cm long on two
//! posts, 2–4 cm off the hull) — standing on the large hull's surface at a random place between
//! the route's sockets (along the module from −8 to 32 cm, or along Tianhe from −72 to −36 cm;
//! around it from the +y side to the top), at least 5 cm from any socket of the route. A problem whose home posture touches an obstacle
//! is drawn again (the walk refuses it before planning). "Planned" counts the problems whose
//! whole route plans and passes the executor's checks; "refused" sorts the others by what the
//! refusal names (for the step that failed farthest along the route).
//!
//! `--export DIR` (a new or empty folder) also writes every module problem drawn, for the
//! test-side feasibility oracle
//! (`oracle/README.md`): `DIR/problem_NNN.xml` (NNN from 000, in the order drawn) and
//! `DIR/problems.json` with, per problem, the route, the start, the margins and line lengths
//! planning used, and each planner's outcome (walked, or the refusal's text and kind).

use anyhow::{Context, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::path::Path;

use stationarm::exec::{plan_walk, WalkError};
use stationarm::planner::{GuideArcPlanner, PlanError, SearchPlanner, StepPlanner};

/// A station the problems are drawn on: its model, the route walked, and where obstacles stand.
struct Station {
    /// What the figures are labelled with.
    name: &'static str,
    /// The model, relative to the repository's root.
    model: &'static str,
    /// The route's sockets, the start first.
    route: [&'static str; 3],
    /// Their positions, world, m.
    sockets: [[f64; 3]; 3],
    /// Radius of the hull (a cylinder along x) the obstacles stand on, m.
    hull_r: f64,
    /// Where along x they stand, m.
    x: std::ops::Range<f64>,
    /// Seed of the generator.
    seed: u64,
}

/// The shipped module: the default walk's route.
const MODULE: Station = Station {
    name: "module (models/stationarm.xml)",
    model: "models/stationarm.xml",
    route: ["s0", "s1", "s2"],
    sockets: [[0.0, 0.0, 0.115], [0.25, 0.115, 0.0], [-0.05, 0.115, 0.0]],
    hull_r: 0.105,
    x: -0.08..0.32,
    seed: 2026,
};

/// The space station model: around Tianhe's large column, top to side and back over the top.
const CSS: Station = Station {
    name: "space station (models/css.xml)",
    model: "models/css.xml",
    route: ["t2", "t3", "t1"],
    sockets: [
        [-0.42, 0.0, 0.115],
        [-0.54, 0.115, 0.0],
        [-0.66, 0.0, 0.115],
    ],
    hull_r: 0.105,
    x: -0.72..-0.36,
    seed: 2027,
};

/// One obstacle's MJCF body on `station`, `i` its index.
fn obstacle(rng: &mut ChaCha8Rng, i: usize, station: &Station) -> String {
    let hull_r = station.hull_r;
    let (x, th) = loop {
        let x = rng.gen_range(station.x.clone());
        let th: f64 = rng.gen_range(0.0..std::f64::consts::FRAC_PI_2);
        let p = [x, hull_r * th.cos(), hull_r * th.sin()];
        let far = station.sockets.iter().all(|s| {
            let d2: f64 = s.iter().zip(&p).map(|(a, b)| (a - b).powi(2)).sum();
            d2 > 0.05f64.powi(2)
        });
        if far {
            break (x, th);
        }
    };
    let (y, z) = (hull_r * th.cos(), hull_r * th.sin());
    // The body's z axis along the hull's outward normal.
    let tilt = -(90.0 - th.to_degrees());
    let geoms = match rng.gen_range(0..4) {
        0 => {
            let (h, r) = (rng.gen_range(0.05..0.16), rng.gen_range(0.004..0.006));
            format!(r#"<geom name="mast{i}" type="cylinder" fromto="0 0 0 0 0 {h}" size="{r}"/>"#)
        }
        1 => {
            let (h, r) = (rng.gen_range(0.04..0.10), rng.gen_range(0.015..0.03));
            format!(
                r#"<geom name="dishmast{i}" type="cylinder" fromto="0 0 0 0 0 {h}" size="0.004"/><geom name="dish{i}" type="cylinder" pos="0 0 {h}" size="{r} 0.003"/>"#
            )
        }
        2 => {
            let (w, h) = (rng.gen_range(0.01..0.025), rng.gen_range(0.03..0.08));
            let turn = rng.gen_range(0.0..180.0);
            let half = h / 2.0;
            format!(
                r#"<geom name="plate{i}" type="box" pos="0 0 {half}" euler="0 0 {turn}" size="{w} 0.001 {half}"/>"#
            )
        }
        _ => {
            let (s, l) = (rng.gen_range(0.02..0.04), rng.gen_range(0.04..0.08));
            format!(
                r#"<geom name="rail{i}" type="capsule" fromto="{} 0 {s} {l} 0 {s}" size="0.003"/><geom name="post{i}a" type="capsule" fromto="{} 0 0 {} 0 {s}" size="0.003"/><geom name="post{i}b" type="capsule" fromto="{l} 0 0 {l} 0 {s}" size="0.003"/>"#,
                -l, -l, -l
            )
        }
    };
    format!(r#"<body name="clutter{i}" pos="{x} {y} {z}" euler="{tilt} 0 0">{geoms}</body>"#)
}

/// `station`'s model (its text `xml`) with one to five obstacles.
fn problem(rng: &mut ChaCha8Rng, xml: &str, station: &Station) -> String {
    let n = rng.gen_range(1..=5);
    let bodies: String = (0..n).map(|i| obstacle(rng, i, station)).collect();
    let anchor = r#"<body name="view_target""#;
    xml.replacen(anchor, &format!("{bodies}\n    {anchor}"), 1)
}

/// What one planner made of the problems: planned or not, and seconds per step planned.
#[derive(Default)]
struct Tally {
    planned: usize,
    per_step_s: Vec<f64>,
    /// Refusals by kind ([`refusal`]).
    refused: BTreeMap<String, usize>,
}

impl Tally {
    /// Counts one problem's outcome.
    fn count(&mut self, outcome: Result<stationarm::exec::WalkPlan, WalkError>) {
        match outcome {
            Ok(plan) => {
                self.planned += 1;
                let steps = plan.step_durations_s.len().max(1) as f64;
                self.per_step_s.push(plan.planning_time_s / steps);
            }
            Err(e) => *self.refused.entry(refusal(&e)).or_default() += 1,
        }
    }
}

/// What kind of refusal `e` is, for the tally: the planning error's kind, with the phase or
/// waypoint it names.
fn refusal(e: &WalkError) -> String {
    let WalkError::Plan { source, .. } = e else {
        return "no route".into();
    };
    match source.closest() {
        PlanError::NoClearPath { phase, .. } => format!("too close in the {phase}"),
        PlanError::LineBlocked { phase, .. } => format!("{phase} line blocked up front"),
        PlanError::Trajectory { phase, .. } => format!("{phase} trajectory"),
        PlanError::Unreachable { waypoint, .. } => format!("{waypoint} pose unreachable"),
        PlanError::NoJointSpacePath { .. } => "no joint-space path".into(),
        PlanError::OutOfWork { .. } => "budget spent".into(),
        other => other.to_string(),
    }
}

/// The tally's refusals, most frequent first: `12 too close in the approach, 3 ...`.
fn refusals(refused: &BTreeMap<String, usize>) -> String {
    let mut kinds: Vec<(&String, &usize)> = refused.iter().collect();
    kinds.sort_by(|a, b| b.1.cmp(a.1));
    let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    kinds.join(", ")
}

fn percentile(mut v: Vec<f64>, p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// One planner's outcome on one problem, for `problems.json`.
fn outcome_json(outcome: &Result<stationarm::exec::WalkPlan, WalkError>) -> serde_json::Value {
    match outcome {
        Ok(plan) => serde_json::json!({ "walked": true, "route": plan.route }),
        Err(e) => serde_json::json!({
            "walked": false,
            "refusal": stationarm::exec::error_chain(e),
            "kind": refusal(e),
        }),
    }
}

/// The problem's record in `problems.json`: what the oracle needs to pose it as planning did.
fn problem_json(
    index: usize,
    file: &str,
    cfg: &stationarm::config::WalkConfig,
    outcomes: &[(&str, serde_json::Value)],
) -> serde_json::Value {
    let stationarm::config::Goal::Route(route) = &cfg.goal else {
        unreachable!("the clutter problems walk an explicit route")
    };
    let feet = &cfg.arm.feet;
    let foot_name = |f: stationarm::model::Foot| match f {
        stationarm::model::Foot::A => feet.a.clone(),
        stationarm::model::Foot::B => feet.b.clone(),
    };
    let mut planners = serde_json::Map::new();
    for (name, o) in outcomes {
        planners.insert((*name).to_string(), o.clone());
    }
    serde_json::json!({
        "index": index,
        "model": file,
        "route": std::iter::once(cfg.start.clone()).chain(route.iter().cloned()).collect::<Vec<_>>(),
        "start": { "socket": cfg.start, "foot": foot_name(cfg.start_foot) },
        "feet": { "a": feet.a, "b": feet.b },
        "home_keyframe": "home",
        "clearance_m": cfg.safety.clearance_m,
        "self_clearance_m": cfg.safety.self_clearance_m,
        "lift_m": cfg.step.lift_m,
        "approach_m": cfg.step.approach_m,
        "planners": planners,
    })
}

/// Prints the clutter figures: 200 problems on the module (40 with `quick`), 100 on the space
/// station (20); with `export`, writes each module problem and the planners' outcomes into that
/// folder (see the module's documentation).
pub fn report(quick: bool, export: Option<&Path>) -> Result<()> {
    // The export writes its files into a folder of its own: never over files it did not write.
    if let Some(dir) = export {
        let taken = std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some());
        anyhow::ensure!(
            !taken,
            "the export folder {} is not empty; give a new or an empty one",
            dir.display()
        );
    }
    let problems = if quick { 40 } else { 200 };
    println!("\n6. clutter (1-5 obstacles per problem)");
    run(&MODULE, problems, export)?;
    run(&CSS, problems / 2, None)
}

/// Draws `problems` problems on `station`, plans each with both planners and prints the
/// figures; with `export`, writes them there.
fn run(station: &Station, problems: usize, export: Option<&Path>) -> Result<()> {
    let shipped = shipped_model(station)?;
    let dir = tempfile::tempdir()?;
    let mut rng = ChaCha8Rng::seed_from_u64(station.seed);
    let planners: [(&str, &dyn StepPlanner); 2] = [
        ("shipped", &SearchPlanner),
        ("guide arc only", &GuideArcPlanner),
    ];
    let mut tallies = [Tally::default(), Tally::default()];
    if let Some(dir) = export {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the export folder {}", dir.display()))?;
    }
    let mut exported = Vec::new();
    let (mut drawn, mut attempts) = (0, 0);
    while drawn < problems {
        attempts += 1;
        anyhow::ensure!(
            attempts <= 10 * problems,
            "the generator drew {attempts} problems and only {drawn} had a free home posture"
        );
        let path = dir.path().join("problem.xml");
        std::fs::write(&path, problem(&mut rng, &shipped, station))?;
        let cfg = walk_config(station, &path);
        let outcomes: Vec<_> = planners.iter().map(|(_, p)| plan_walk(&cfg, *p)).collect();
        // The home posture touches an obstacle (refused at load, before planning): drawn again.
        if outcomes
            .iter()
            .any(|o| matches!(o, Err(WalkError::Model(_) | WalkError::Sim(_))))
        {
            continue;
        }
        if let Some(dir) = export {
            let file = format!("problem_{drawn:03}.xml");
            std::fs::copy(&path, dir.join(&file))
                .with_context(|| format!("cannot write {}", dir.join(&file).display()))?;
            let names = ["shipped", "guide_arc"];
            let each: Vec<_> = names
                .iter()
                .zip(&outcomes)
                .map(|(n, o)| (*n, outcome_json(o)))
                .collect();
            exported.push(problem_json(drawn, &file, &cfg, &each));
        }
        drawn += 1;
        for (outcome, tally) in outcomes.into_iter().zip(&mut tallies) {
            tally.count(outcome);
        }
    }
    print_tallies(station, problems, &planners, tallies);
    if let Some(dir) = export {
        write_problems(dir, station, exported)?;
    }
    Ok(())
}

/// The walk of `station`'s route on the problem's model at `path`.
fn walk_config(station: &Station, path: &Path) -> stationarm::config::WalkConfig {
    let mut cfg = stationarm::config::WalkConfig::new(path.to_path_buf());
    cfg.start = station.route[0].into();
    cfg.goal =
        stationarm::config::Goal::Route(station.route[1..].iter().map(|s| s.to_string()).collect());
    cfg
}

/// The station's model with its texture folder made absolute: the problems are written
/// elsewhere, and find the model's textures where they are.
fn shipped_model(station: &Station) -> Result<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let models = root
        .join(station.model)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    Ok(std::fs::read_to_string(root.join(station.model))?.replacen(
        "<compiler ",
        &format!("<compiler texturedir=\"{}/\" ", models.display()),
        1,
    ))
}

/// Each planner's share planned, planning time per step, and refusals.
fn print_tallies(
    station: &Station,
    problems: usize,
    planners: &[(&str, &dyn StepPlanner); 2],
    tallies: [Tally; 2],
) {
    let [a, b, c] = station.route;
    println!(
        "   on the {} ({problems} problems, {a} -> {b} -> {c}, seed {}):",
        station.name, station.seed
    );
    for ((name, _), t) in planners.iter().zip(tallies) {
        println!(
            "   {name:<15} planned {:>3} / {problems} ({:>5.1} %)   per step: median {:>6.3} s, p95 {:>6.3} s",
            t.planned,
            100.0 * t.planned as f64 / problems as f64,
            percentile(t.per_step_s.clone(), 0.5),
            percentile(t.per_step_s, 0.95),
        );
        if !t.refused.is_empty() {
            println!("   {:<15} refused: {}", "", refusals(&t.refused));
        }
    }
}

/// `problems.json` and the problems' models, for the oracle.
fn write_problems(dir: &Path, station: &Station, exported: Vec<serde_json::Value>) -> Result<()> {
    let problems_len = exported.len();
    let doc = serde_json::json!({
        "generator": format!("bench --only clutter (seed {})", station.seed),
        "problems": exported,
    });
    let file = dir.join("problems.json");
    std::fs::write(&file, serde_json::to_string_pretty(&doc)? + "\n")
        .with_context(|| format!("cannot write {}", file.display()))?;
    println!("   exported {} problems to {}", problems_len, dir.display());
    Ok(())
}
