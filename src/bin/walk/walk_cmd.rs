//! `walk`: one walk, from a scenario (or a sweep's run to replay) and the options.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressStyle};
use stationarm::config::bounds::{self, RangeKey};
use stationarm::config::{FrameSettings, Goal, Scenario, WalkConfig};
use stationarm::exec::{run_walk_with, ProgressEvent};
use stationarm::media::{camera_names, AUTO_CAMERA, FOLLOW_CAMERA, ROUTE_CAMERA};
use stationarm::output::file_names::{PLOTS, REPORT, TELEMETRY};
use stationarm::planner::SearchPlanner;
use stationarm::sim::Sim;
use stationarm::sweep::{check_content, find_run, perturbation};

use crate::cli::{WalkArgs, DEFAULT_SCENARIO};
use crate::{say, table};

/// The default scenario: in the working folder, else the one shipped with the source.
pub fn resolve_scenario(path: PathBuf) -> PathBuf {
    if path == Path::new(DEFAULT_SCENARIO) && !path.exists() {
        let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO);
        if shipped.exists() {
            return shipped;
        }
    }
    path
}

/// A flag's value checked against its scenario key's range, the error naming the flag.
fn flag(flag: &str, key: RangeKey, v: f64) -> Result<f64> {
    bounds::check(key, v).map_err(|e| anyhow::anyhow!("{flag} {e}"))
}

fn load(args: &WalkArgs) -> Result<Scenario> {
    let Some(spec) = &args.replay else {
        return Ok(Scenario::load(&resolve_scenario(args.scenario.clone()))?);
    };
    let target = find_run(spec)?;
    let p = &target.provenance;
    let mut scenario = Scenario::load(Path::new(&p.scenario))?;
    if scenario.sha256 != p.scenario_sha256 {
        bail!("cannot replay {spec}: the scenario {} changed since the sweep ran (SHA-256 {} now, {} then)", p.scenario, scenario.sha256, p.scenario_sha256);
    }
    check_content(p, Path::new(&p.scenario), &scenario.walk)
        .map_err(|e| anyhow::anyhow!("cannot replay {spec}: {e}"))?;
    scenario.walk.perturb = Some(perturbation(&p.bounds, target.record.seed));
    scenario.walk.output.dir = Some(PathBuf::from("out").join(
        stationarm::output::file_names::replay_dir(target.record.run),
    ));
    Ok(scenario)
}

/// The scenario's config with the options applied.
fn config(args: &WalkArgs, scenario: Scenario) -> Result<WalkConfig> {
    let mut cfg = scenario.walk;
    cfg.output.scenario = Some(scenario.path.display().to_string());
    let mut frames = scenario.frames;
    apply_walk_options(args, &mut cfg)?;
    if let Some(o) = &args.out {
        cfg.output.dir = Some(o.clone());
    }
    cfg.output.force = args.force;
    apply_frame_options(args, &mut frames)?;
    if let Some(v) = args.max_frames {
        cfg.output.max_frames = flag("--max-frames", RangeKey::OutputMaxFrames, v as f64)? as u64;
    }
    if let Some(v) = args.max_output_mib {
        cfg.output.max_output_bytes =
            (flag("--max-output-mib", RangeKey::OutputMaxOutputMib, v)? * 1048576.0) as u64;
    }
    cfg.output.video |= args.video;
    cfg.output.plots &= !args.no_plots;
    cfg.output.page &= !args.no_page;
    if args.view {
        let speed = args.view_speed.unwrap_or(1.0);
        if !(0.05..=100.0).contains(&speed) {
            anyhow::bail!("--view-speed {speed} is out of range [0.05, 100]");
        }
        cfg.output.view = Some(speed);
    }
    cfg.output.frames = (scenario.render && !args.no_render).then_some(frames);
    cfg.output.command_line = std::env::args().collect();
    Ok(cfg)
}

/// The options of the walk itself: model, route or goal, start, profile, transfer, planning
/// budget.
fn apply_walk_options(args: &WalkArgs, cfg: &mut WalkConfig) -> Result<()> {
    if let Some(m) = &args.model {
        cfg.model = m.clone();
    }
    if let Some(route) = &args.route {
        let Some((start, rest)) = route.split_first() else {
            bail!("--route names no socket")
        };
        if rest.is_empty() {
            bail!("--route needs the start socket and at least one socket to step to");
        }
        cfg.start = start.clone();
        cfg.goal = Goal::Route(rest.to_vec());
    }
    if let Some(s) = &args.start {
        cfg.start = s.clone();
    }
    if let Some(g) = &args.goal {
        cfg.goal = Goal::Socket(g.clone());
    }
    cfg.start_foot = args.start_foot.unwrap_or(cfg.start_foot);
    cfg.step.profile = args.profile.unwrap_or(cfg.step.profile);
    cfg.step.transfer = args.transfer.unwrap_or(cfg.step.transfer);
    cfg.capture.sensing = args.sensing.unwrap_or(cfg.capture.sensing);
    if let Some(v) = args.planning_budget {
        cfg.planning_budget_s = flag("--planning-budget", RangeKey::PlanningBudgetS, v)?;
    }
    Ok(())
}

/// The options of the frames: rate, size, renderers, camera, quality, compression.
fn apply_frame_options(args: &WalkArgs, frames: &mut FrameSettings) -> Result<()> {
    if let Some(v) = args.fps {
        frames.fps = flag("--fps", RangeKey::OutputFps, v)?;
    }
    if let Some(v) = args.width {
        frames.width = flag("--width", RangeKey::OutputWidth, v as f64)? as u32;
    }
    if let Some(v) = args.height {
        frames.height = flag("--height", RangeKey::OutputHeight, v as f64)? as u32;
    }
    if let Some(v) = args.render_contexts {
        frames.contexts = flag(
            "--render-contexts",
            RangeKey::OutputRenderContexts,
            v as f64,
        )? as usize;
    }
    if let Some(c) = &args.camera {
        frames.camera = c.clone();
    }
    if args.quality.is_some() {
        frames.quality = args.quality;
    }
    frames.compression = args.png_compression.unwrap_or(frames.compression);
    Ok(())
}

fn list_cameras(cfg: &WalkConfig) -> Result<()> {
    let sim = Sim::load_with(&cfg.model, &cfg.arm)?;
    let mut text = camera_names(sim.model()).join("\n");
    text.push_str(&format!(
        "\n{FOLLOW_CAMERA}  (virtual: follows the midpoint of the feet)\n{ROUTE_CAMERA}  (virtual: frames every socket of the route)\n{AUTO_CAMERA}  (the default: overview when it sees the whole route, else route)"
    ));
    Ok(crate::console::print(&text)?)
}

/// Runs `walk`.
pub fn walk(args: WalkArgs) -> Result<()> {
    let scenario = load(&args)?;
    let cfg = config(&args, scenario)?;
    if args.list_cameras {
        return list_cameras(&cfg);
    }
    let started = Instant::now();
    let result = with_progress(|progress| run_walk_with(&cfg, &SearchPlanner, progress));
    let report = match &result {
        Ok(r) => Some(r),
        Err(f) => f.report.as_deref(),
    };
    if let Some(r) = report {
        crate::console::note_line(&format!(
            "walked {} steps ({:.1} s simulated) in {:.1} s, {} frames",
            r.steps.len(),
            r.sim_time_s,
            started.elapsed().as_secs_f64(),
            r.frames
        ));
        if crate::console::verbose() {
            step_details(r);
        }
        if args.json {
            crate::console::print(&serde_json::to_string_pretty(r)?)?;
        } else {
            print_report(r, cfg.output.dir.as_deref())?;
        }
    }
    result.map(|_| ()).map_err(anyhow::Error::new)
}

/// The outcome and, of the files the report names, those that are there.
fn print_report(r: &stationarm::output::WalkReport, dir: Option<&Path>) -> Result<()> {
    table::steps(r)?;
    let [a, b] = &r.arm.ik;
    if !a.is_empty() {
        say!("inverse kinematics: {a} from foot A, {b} from foot B")?;
    }
    if r.sensing == "camera" {
        say!("docking sensed by the feet's cameras (report.json: each look's estimate against the truth)")?;
    }
    match dir {
        Some(dir) => print_files(r, dir),
        None => Ok(()),
    }
}

/// Of the files the report names, those that are in `dir`; and the report's notes.
fn print_files(r: &stationarm::output::WalkReport, dir: &Path) -> Result<()> {
    let out = dir.display();
    let there = |rel: &str| dir.join(rel).is_file();
    if r.frames > 0 && r.camera.is_none() {
        say!(
            "{} frames in {out}/frames/ (written before the walk stopped)",
            r.frames
        )?;
    }
    if r.frames > 0 && r.camera.is_some() {
        say!(
            "{} frames in {out}/frames/ ({} fps, camera {}; {} rendered, {} unchanged; {})",
            r.frames,
            r.fps,
            r.camera.as_deref().unwrap_or("?"),
            r.frames_rendered,
            r.frames - r.frames_rendered,
            r.frames_rendered_by
                .as_deref()
                .unwrap_or("renderer unknown")
        )?;
    }
    if let Some(v) = r.video.as_deref().filter(|v| there(v)) {
        say!("video: {out}/{v}")?;
    }
    if let Some(a) = r.animation.as_deref().filter(|a| there(a)) {
        say!("animation: {out}/{a}")?;
    }
    let plots = r.plots.iter().filter(|p| there(p)).count();
    if plots > 0 {
        say!("plots: {out}/{PLOTS}/ ({plots} files)")?;
    }
    if let Some(p) = r.page.as_deref().filter(|p| there(p)) {
        say!("page: {out}/{p}")?;
    }
    for note in &r.notes {
        say!("note: {note}")?;
    }
    let files: Vec<String> = [("report", REPORT), ("telemetry", TELEMETRY)]
        .iter()
        .filter(|(_, f)| there(f))
        .map(|(what, f)| format!("{what}: {out}/{f}"))
        .collect();
    if !files.is_empty() {
        say!(
            "{} ({:.1} s simulated in {:.1} s)",
            files.join(", "),
            r.sim_time_s,
            r.wall_time_s
        )?;
    }
    Ok(())
}

/// `t =   5.120 s  step 1  approach`: a phase beginning, for `--verbose`.
fn phase_line(step: usize, phase: &str, t: f64) -> String {
    let step = if step == 0 {
        "start ".to_string()
    } else {
        format!("step {step}")
    };
    format!("t = {t:8.3} s  {step}  {phase}")
}

/// Each step's details, for `--verbose`: how it was planned, looked, corrected and captured.
fn step_details(r: &stationarm::output::WalkReport) {
    for s in &r.steps {
        let mut line = format!(
            "step {} {} -> {}: via {:.0} mm, {} transfer segment(s){}, {} capture attempt(s), peak latch {:.3} N / {:.4} N·m, slowdown {:.2}",
            s.index,
            s.from,
            s.to,
            s.via_height_m * 1000.0,
            s.transfer_segments,
            if s.replanned { ", replanned" } else { "" },
            s.capture_attempts,
            s.peak_latch_force_n,
            s.peak_latch_torque_nm,
            s.slowdown,
        );
        if s.looks > 0 {
            line.push_str(&format!(
                "; {} look(s), correction {:.3} mm / {:.3} deg",
                s.looks, s.correction_mm, s.correction_deg
            ));
        }
        crate::console::note_line(&line);
        for look in &s.sightings {
            let num =
                |v: Option<f64>, d: usize| v.map_or_else(|| "–".into(), |v| format!("{v:.d$}"));
            crate::console::note_line(&format!(
                "  {} look of approach {}, {:.1} mm off: {}, error {} mm / {} deg, reprojection {} px",
                look.purpose,
                look.attempt,
                look.distance_mm,
                if look.found { "tag seen" } else { "tag lost" },
                num(look.error_mm, 3),
                num(look.error_deg, 3),
                num(look.reprojection_px, 2),
            ));
        }
    }
}

/// Runs `f` with a progress display on stderr: a bar on a terminal; otherwise nothing while
/// walking, and a line every 2 s while planning takes longer than 2 s.
fn with_progress<T>(f: impl FnOnce(&mut dyn FnMut(&ProgressEvent)) -> T) -> T {
    let terminal = std::io::stderr().is_terminal() && !crate::console::quiet();
    let bar = terminal.then(|| {
        let bar = ProgressBar::new(1000);
        bar.set_style(
            ProgressStyle::with_template("{spinner} [{bar:30}] {msg} {elapsed_precise} ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar
    });
    let mut next_line = 2.0;
    let result = f(&mut |event| match (event, &bar) {
        (ProgressEvent::Planning(p), Some(bar)) if p.elapsed_s > 2.0 => {
            bar.set_message(format!("planning: {} steps evaluated", p.evaluated));
        }
        (ProgressEvent::Planning(p), None) if p.elapsed_s > next_line => {
            next_line = p.elapsed_s + 2.0;
            crate::console::note_line(&format!(
                "planning: {} steps evaluated in {:.0} s",
                p.evaluated, p.elapsed_s
            ));
        }
        (ProgressEvent::Phase { step, phase, t }, _) if crate::console::verbose() => {
            let line = phase_line(*step, phase, *t);
            match &bar {
                Some(bar) => bar.println(line),
                None => crate::console::note_line(&line),
            }
        }
        (ProgressEvent::Walking(p), Some(bar)) => {
            let done = if p.total_time > 0.0 {
                p.sim_time / p.total_time
            } else {
                0.0
            };
            bar.set_position((done.clamp(0.0, 1.0) * 1000.0) as u64);
            bar.set_message(format!(
                "step {}/{}, {:.1}/{:.1} s simulated, {} frames",
                p.step, p.steps, p.sim_time, p.total_time, p.frames
            ));
        }
        _ => {}
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    result
}
