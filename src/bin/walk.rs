//! `walk`: runs the stationarm walk headless and writes PNG frames, telemetry and a report.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::{Parser, ValueEnum};
use stationarm::render::RenderSettings;
use stationarm::sim::Foot;
use stationarm::trajectory::Profile;
use stationarm::walk::{run_walk, WalkConfig};

const DEFAULT_MODEL: &str = "models/stationarm.xml";

/// Walk the 7-DOF station arm inchworm-style over the module, in headless MuJoCo.
///
/// Writes OUT/frames/frame_NNNNNN.png, OUT/telemetry.csv and OUT/report.json, and prints the
/// landing error of every step.
#[derive(Debug, Parser)]
#[command(version, about, long_about)]
struct Cli {
    /// MJCF model of the station and the arm.
    #[arg(long, default_value = DEFAULT_MODEL)]
    model: PathBuf,
    /// Sockets to visit, comma-separated; the first is where the start foot is latched.
    #[arg(long, value_delimiter = ',', default_value = "s0,s1,s2")]
    route: Vec<String>,
    /// Foot latched on the first socket at the start.
    #[arg(long, value_enum, default_value_t = FootArg::A)]
    start_foot: FootArg,
    /// Output folder.
    #[arg(short, long, default_value = "out/walk")]
    out: PathBuf,
    /// Frames per second of simulated time.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// Frame width, pixels.
    #[arg(long, default_value_t = 640)]
    width: u32,
    /// Frame height, pixels.
    #[arg(long, default_value_t = 480)]
    height: u32,
    /// Camera (a named camera of the model: overview, side, top in the shipped model).
    #[arg(long, default_value = "overview")]
    camera: String,
    /// Simulate and report without rendering frames.
    #[arg(long)]
    no_render: bool,
    /// Time law of the straight lift-off and approach lines.
    #[arg(long, value_enum, default_value_t = ProfileArg::Trapezoid)]
    profile: ProfileArg,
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
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("Error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The model path: as given, or the shipped model when the default is used outside the repo.
fn resolve_model(path: PathBuf) -> PathBuf {
    if path == std::path::Path::new(DEFAULT_MODEL) && !path.exists() {
        let shipped = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_MODEL);
        if shipped.exists() {
            return shipped;
        }
    }
    path
}

fn run(cli: Cli) -> Result<()> {
    if !(cli.fps.is_finite() && cli.fps > 0.0) {
        bail!(
            "frame rate must be a positive number of frames per second, got {}",
            cli.fps
        );
    }
    let mut cfg = WalkConfig::new(resolve_model(cli.model));
    cfg.route = cli.route;
    cfg.start_foot = match cli.start_foot {
        FootArg::A => Foot::A,
        FootArg::B => Foot::B,
    };
    cfg.step.profile = match cli.profile {
        ProfileArg::Trapezoid => Profile::Trapezoid,
        ProfileArg::Quintic => Profile::Quintic,
    };
    cfg.out_dir = Some(cli.out.clone());
    if !cli.no_render {
        let settings = RenderSettings {
            width: cli.width,
            height: cli.height,
            camera: cli.camera,
            compression: png::Compression::Fast,
        };
        cfg.render = Some((settings, cli.fps));
    }
    let report = run_walk(&cfg)?;

    println!("step  from -> to   base swing  time_s  landing_mm  landing_deg   drift_mm  latched");
    for s in &report.steps {
        println!(
            "{:>4}  {:>4} -> {:<4} {:>4} {:>5}  {:>6.2}  {:>10.6}  {:>11.6}  {:>9.6}  {}",
            s.index,
            s.from,
            s.to,
            s.base_foot.to_string(),
            s.swing_foot.to_string(),
            s.duration_s,
            s.landing_position_error_mm,
            s.landing_orientation_error_deg,
            s.base_drift_mm,
            if s.latched { "yes" } else { "no" },
        );
    }
    let out = cli.out.display();
    if report.frames > 0 {
        println!(
            "{} frames in {out}/frames/ ({} fps)",
            report.frames, report.fps
        );
    }
    println!(
        "report: {out}/report.json, telemetry: {out}/telemetry.csv ({:.1} s simulated in {:.1} s)",
        report.sim_time_s, report.wall_time_s
    );
    Ok(())
}
