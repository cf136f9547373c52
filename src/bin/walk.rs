//! `walk`: runs a stationarm scenario headless and writes PNG frames, telemetry and a report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::{Parser, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use stationarm::render::Quality;
use stationarm::scenario::Scenario;
use stationarm::sim::Foot;
use stationarm::trajectory::Profile;
use stationarm::walk::{run_walk, run_walk_with, Goal, Progress};
use std::io::IsTerminal;

const DEFAULT_SCENARIO: &str = "scenarios/default.toml";

/// Walk the 7-DOF station arm inchworm-style over the module, in headless MuJoCo.
///
/// Runs a scenario (default: scenarios/default.toml, two steps s0 -> s1 -> s2); options given
/// here override the scenario's values. Writes OUT/frames/frame_NNNNNN.png, OUT/telemetry.csv
/// and OUT/report.json, and prints the landing error and clearance of every step.
#[derive(Debug, Parser)]
#[command(version, about, long_about, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    walk: WalkArgs,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// Run many walks of a scenario on perturbed stations (no rendering) and summarise them.
    Sweep(SweepArgs),
    /// Combine the runs of sweep shards into one runs.jsonl and summary.json.
    Merge(MergeArgs),
}

/// Monte Carlo sweep: writes OUT/runs.jsonl (one line per run) and OUT/summary.json.
#[derive(Debug, clap::Args)]
struct SweepArgs {
    /// Scenario every run walks.
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    scenario: PathBuf,
    /// Runs in the whole sweep (all shards together).
    #[arg(long, default_value_t = 100)]
    runs: usize,
    /// Seed of the sweep: run i is perturbed from a seed derived from this and i.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Run only shard I of N (0-based); default from SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT
    /// or JOB_COMPLETION_INDEX (with --shards).
    #[arg(long)]
    shard: Option<String>,
    /// Number of shards when the index comes from JOB_COMPLETION_INDEX.
    #[arg(long)]
    shards: Option<usize>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Largest socket displacement, mm.
    #[arg(long, default_value_t = 3.0)]
    socket_mm: f64,
    /// Largest socket tilt, deg.
    #[arg(long, default_value_t = 2.0)]
    socket_deg: f64,
    /// Largest encoder bias per joint, deg.
    #[arg(long, default_value_t = 0.0)]
    joint_deg: f64,
    /// Largest relative actuator gain error.
    #[arg(long, default_value_t = 0.0)]
    gain: f64,
    /// A run succeeds when every landing is within this, mm.
    #[arg(long, default_value_t = 0.5)]
    tolerance_mm: f64,
    /// And within this, deg.
    #[arg(long, default_value_t = 0.2)]
    tolerance_deg: f64,
    /// Output folder.
    #[arg(short, long, default_value = "out/sweep")]
    out: PathBuf,
    /// Replace the output folder even if it holds files an earlier run did not write.
    #[arg(long)]
    force: bool,
}

/// Merge sweep shards.
#[derive(Debug, clap::Args)]
struct MergeArgs {
    /// Shard output folders (each with a runs.jsonl).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output folder.
    #[arg(short, long, default_value = "out/sweep")]
    out: PathBuf,
    /// Tolerances recorded in the summary, mm.
    #[arg(long, default_value_t = 0.5)]
    tolerance_mm: f64,
    /// And deg.
    #[arg(long, default_value_t = 0.2)]
    tolerance_deg: f64,
    /// Replace the output folder even if it holds files an earlier run did not write.
    #[arg(long)]
    force: bool,
}

#[derive(Debug, clap::Args)]
struct WalkArgs {
    /// Scenario file (TOML).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    scenario: PathBuf,
    /// MJCF model of the station and the arm (overrides the scenario's `model`).
    #[arg(long)]
    model: Option<PathBuf>,
    /// Sockets to visit, comma-separated, the start socket first (overrides start and goal).
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["goal", "start"])]
    route: Option<Vec<String>>,
    /// Socket where the start foot is latched.
    #[arg(long)]
    start: Option<String>,
    /// Plan the shortest route to this socket.
    #[arg(long)]
    goal: Option<String>,
    /// Foot latched on the start socket.
    #[arg(long, value_enum)]
    start_foot: Option<FootArg>,
    /// Output folder.
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Replace the output folder even if it holds files an earlier run did not write.
    #[arg(long)]
    force: bool,
    /// Frames per second of simulated time.
    #[arg(long)]
    fps: Option<f64>,
    /// Frame width, pixels.
    #[arg(long)]
    width: Option<u32>,
    /// Frame height, pixels.
    #[arg(long)]
    height: Option<u32>,
    /// Camera (a named camera of the model: overview, side, top in the shipped model).
    #[arg(long)]
    camera: Option<String>,
    /// Simulate and report without rendering frames.
    #[arg(long)]
    no_render: bool,
    /// Time law of the straight lift-off and approach lines.
    #[arg(long, value_enum)]
    profile: Option<ProfileArg>,
    /// Rendering quality preset (default: the scenario's, else `default`).
    #[arg(long, value_enum)]
    quality: Option<QualityArg>,
    /// PNG compression of the frames.
    #[arg(long, value_enum)]
    png_compression: Option<CompressionArg>,
    /// Also write the walk as walk.mp4 (needs an ffmpeg on PATH or in $FFMPEG; without one,
    /// an animated PNG walk.apng and a note).
    #[arg(long)]
    video: bool,
    /// Do not write the joint-angle and landing plots.
    #[arg(long)]
    no_plots: bool,
    /// List the model's cameras and exit.
    #[arg(long)]
    list_cameras: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum QualityArg {
    /// No multisampling, no shadows: quick looks.
    Draft,
    /// 8x multisampling, 2048 px shadows: at least 15 frames/s at 640x480 here.
    Default,
    /// 8x multisampling, 4096 px shadows: figures.
    High,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum CompressionArg {
    /// Fastest encoding, larger files.
    Fast,
    /// zlib's default level.
    Balanced,
    /// Smallest files, slowest.
    Best,
    /// Stored, no compression: fastest, largest.
    None,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum FootArg {
    A,
    B,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ProfileArg {
    /// Trapezoidal velocity (linear segments with parabolic blends).
    Trapezoid,
    /// Quintic polynomial (minimum jerk).
    Quintic,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.render().to_string();
            eprintln!("{}", text.lines().next().unwrap_or("error: bad arguments"));
            return ExitCode::FAILURE;
        }
    };
    let result = match cli.command {
        Some(Command::Sweep(args)) => sweep(args),
        Some(Command::Merge(args)) => merge(args),
        None => run(cli.walk),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("Error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The default scenario: in the working folder, else the one shipped with the source.
fn resolve_scenario(path: PathBuf) -> PathBuf {
    if path == Path::new(DEFAULT_SCENARIO) && !path.exists() {
        let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_SCENARIO);
        if shipped.exists() {
            return shipped;
        }
    }
    path
}

fn print_summary(s: &stationarm::sweep::Summary) {
    println!(
        "{} runs: success rate {:.3} ({} succeeded, {} completed; success = every step latched \
         within {} mm and {} deg)",
        s.runs, s.success_rate, s.successes, s.completed, s.tolerance_mm, s.tolerance_deg
    );
    let show = |name: &str, d: &Option<stationarm::sweep::Distribution>| {
        if let Some(d) = d {
            println!(
                "  {name:<28} median {:.4}  p95 {:.4}  max {:.4}",
                d.median, d.p95, d.max
            );
        }
    };
    show("worst landing error (mm)", &s.landing_position_mm);
    show("worst landing error (deg)", &s.landing_orientation_deg);
    show("peak latch force (N)", &s.latch_force_n);
    show("peak latch torque (N m)", &s.latch_torque_nm);
}

fn sweep(args: SweepArgs) -> Result<()> {
    use stationarm::sweep::{run_sweep, summarize, write_outputs, Shard, SweepConfig};
    let scenario = Scenario::load(&resolve_scenario(args.scenario))?;
    let shard = match &args.shard {
        Some(text) => Shard::parse(text).map_err(anyhow::Error::msg)?,
        None => Shard::from_env(args.shards)
            .map_err(anyhow::Error::msg)?
            .unwrap_or(Shard::ALL),
    };
    for (name, v) in [
        ("--socket-mm", args.socket_mm),
        ("--socket-deg", args.socket_deg),
        ("--joint-deg", args.joint_deg),
        ("--gain", args.gain),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{name} must be a number >= 0, got {v}");
        }
    }
    if args.runs == 0 {
        bail!("--runs must be at least 1");
    }
    stationarm::walk::prepare_output_dir(&args.out, args.force)?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let cfg = SweepConfig {
        walk: scenario.walk,
        runs: args.runs,
        seed: args.seed,
        limits: stationarm::sim::Perturbation {
            seed: 0,
            socket_position: args.socket_mm / 1000.0,
            socket_angle: args.socket_deg.to_radians(),
            joint_offset: args.joint_deg.to_radians(),
            gain_error: args.gain,
        },
        shard,
        threads,
        tolerance_mm: args.tolerance_mm,
        tolerance_deg: args.tolerance_deg,
    };
    let t = std::time::Instant::now();
    let records = run_sweep(&cfg);
    let summary = summarize(&records, args.tolerance_mm, args.tolerance_deg);
    write_outputs(&args.out, &records, &summary)?;
    println!(
        "shard {}/{}: {} runs in {:.1} s on {threads} threads",
        shard.index,
        shard.count,
        records.len(),
        t.elapsed().as_secs_f64()
    );
    print_summary(&summary);
    println!(
        "runs: {0}/runs.jsonl, summary: {0}/summary.json",
        args.out.display()
    );
    Ok(())
}

fn merge(args: MergeArgs) -> Result<()> {
    use stationarm::sweep::{merge, summarize, write_outputs};
    let records = merge(&args.shards)?;
    stationarm::walk::prepare_output_dir(&args.out, args.force)?;
    let summary = summarize(&records, args.tolerance_mm, args.tolerance_deg);
    write_outputs(&args.out, &records, &summary)?;
    print_summary(&summary);
    println!(
        "runs: {0}/runs.jsonl, summary: {0}/summary.json",
        args.out.display()
    );
    Ok(())
}

fn run(cli: WalkArgs) -> Result<()> {
    let scenario = Scenario::load(&resolve_scenario(cli.scenario))?;
    if cli.list_cameras {
        let model = cli.model.unwrap_or(scenario.walk.model.clone());
        let sim = stationarm::sim::Sim::load(&model)?;
        for camera in sim.cameras() {
            println!("{camera}");
        }
        println!(
            "{}  (virtual: follows the midpoint of the feet)",
            stationarm::render::FOLLOW_CAMERA
        );
        return Ok(());
    }
    let mut cfg = scenario.walk.clone();
    if let Some(model) = cli.model {
        cfg.model = model;
    }
    if let Some(route) = cli.route {
        let Some((start, rest)) = route.split_first() else {
            bail!("--route names no socket")
        };
        cfg.start = start.clone();
        cfg.goal = Goal::Route(rest.to_vec());
    }
    if let Some(start) = cli.start {
        cfg.start = start;
    }
    if let Some(goal) = cli.goal {
        cfg.goal = Goal::Socket(goal);
    }
    if let Some(foot) = cli.start_foot {
        cfg.start_foot = match foot {
            FootArg::A => Foot::A,
            FootArg::B => Foot::B,
        };
    }
    if let Some(profile) = cli.profile {
        cfg.step.profile = match profile {
            ProfileArg::Trapezoid => Profile::Trapezoid,
            ProfileArg::Quintic => Profile::Quintic,
        };
    }
    let out = cli.out.unwrap_or(scenario.out_dir);
    cfg.out_dir = Some(out.clone());
    cfg.force = cli.force;
    let fps = cli.fps.unwrap_or(scenario.fps);
    if !(fps.is_finite() && fps > 0.0) {
        bail!("frame rate must be a positive number of frames per second, got {fps}");
    }
    let mut settings = scenario.render_settings;
    settings.width = cli.width.unwrap_or(settings.width);
    settings.height = cli.height.unwrap_or(settings.height);
    settings.camera = cli.camera.unwrap_or(settings.camera);
    if let Some(q) = cli.quality {
        settings.quality = Some(match q {
            QualityArg::Draft => Quality::Draft,
            QualityArg::Default => Quality::Default,
            QualityArg::High => Quality::High,
        });
    }
    if let Some(c) = cli.png_compression {
        settings.compression = match c {
            CompressionArg::Fast => png::Compression::Fast,
            CompressionArg::Balanced => png::Compression::Balanced,
            CompressionArg::Best => png::Compression::High,
            CompressionArg::None => png::Compression::NoCompression,
        };
    }
    cfg.video = cli.video || scenario.video;
    cfg.plots = !cli.no_plots && scenario.plots;
    cfg.render = (scenario.render && !cli.no_render).then_some((settings, fps));

    let report = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(1000);
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{bar:30}] step {msg} {elapsed_precise} ETA {eta}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        let result = run_walk_with(&cfg, &mut |p: &Progress| {
            let done = if p.total_time > 0.0 {
                p.sim_time / p.total_time
            } else {
                0.0
            };
            bar.set_position((done.clamp(0.0, 1.0) * 1000.0) as u64);
            bar.set_message(format!(
                "{}/{}, {:.1}/{:.1} s simulated, {} frames",
                p.step, p.steps, p.sim_time, p.total_time, p.frames
            ));
        });
        bar.finish_and_clear();
        result?
    } else {
        run_walk(&cfg)?
    };
    eprintln!(
        "walked {} steps ({:.1} s simulated) in {:.1} s, {} frames",
        report.steps.len(),
        report.sim_time_s,
        report.wall_time_s,
        report.frames
    );

    println!(
        "route {} ({} steps, planned in {:.2} s)",
        report.route.join(" -> "),
        report.steps.len(),
        report.planning_time_s
    );
    println!(
        "step  from -> to   base swing  time_s  landing_mm  landing_deg   drift_mm  clearance_mm  contacts  latched"
    );
    for s in &report.steps {
        println!(
            "{:>4}  {:>4} -> {:<4} {:>4} {:>5}  {:>6.2}  {:>10.6}  {:>11.6}  {:>9.6}  {:>12.1}  {:>8}  {}",
            s.index,
            s.from,
            s.to,
            s.base_foot.to_string(),
            s.swing_foot.to_string(),
            s.duration_s,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.base_drift_mm,
            s.min_clearance_mm,
            s.unexpected_contacts,
            if s.latched { "yes" } else { "no" },
        );
    }
    let out = out.display();
    if report.frames > 0 {
        println!(
            "{} frames in {out}/frames/ ({} fps)",
            report.frames, report.fps
        );
    }
    if let Some(v) = &report.video {
        println!("video: {out}/{v}");
    }
    if let Some(a) = &report.animation {
        println!("animation: {out}/{a}");
    }
    if !report.plots.is_empty() {
        println!("plots: {out}/plots/ ({} files)", report.plots.len());
    }
    for note in &report.notes {
        println!("note: {note}");
    }
    println!(
        "report: {out}/report.json, telemetry: {out}/telemetry.csv ({:.1} s simulated in {:.1} s)",
        report.sim_time_s, report.wall_time_s
    );
    Ok(())
}
