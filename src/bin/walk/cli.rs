//! The command line (clap): `walk`, `walk sweep`, `walk merge`, `walk completions`. Numbers are parsed here and
//! checked against the documented ranges by the caller, so every error has one form.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use stationarm::config::{Sensing, Transfer};
use stationarm::media::{PngCompression, Quality};
use stationarm::model::Foot;
use stationarm::trajectory::Profile;

/// What `walk --help` says of the exit codes (`exit_code.rs`).
const EXIT_CODES: &str = "Exit codes: 0 done; 1 bad input or usage; 2 planning refused; 3 a step \
did not dock (landed outside the capture tolerance, or touched the station); 4 an invariant \
stop (the simulation stopped a step, a base foot not latched); 5 the outputs could not be \
written (file system, rendering, ffmpeg, standard output).";

/// The scenario `walk` runs with no arguments.
pub const DEFAULT_SCENARIO: &str = "scenarios/default.toml";

/// Walk a station arm inchworm-style over a station module, in headless MuJoCo.
///
/// Runs a scenario (default: scenarios/default.toml, two steps s0 -> s1 -> s2); options given
/// here override the scenario's values. Writes OUT/report.json, OUT/report.html,
/// OUT/telemetry.csv, OUT/frames/frame_NNNNNN.png and OUT/plots/, and prints the landing error
/// and clearance of every step. The output folder is the run's: an earlier run's outputs in it
/// are replaced, anything else is never deleted or overwritten.
#[derive(Debug, Parser)]
#[command(
    version,
    about,
    long_about,
    args_conflicts_with_subcommands = true,
    after_help = EXIT_CODES
)]
pub struct Cli {
    /// Subcommands.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Write only errors: no progress, no summary, no table
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Write what happens as it happens, on standard error: each phase of each step with its
    /// simulated time, then each step's details (via height, transfer segments, camera looks,
    /// corrections, captures, latch loads); a sweep writes a line per finished run
    #[arg(short, long, global = true, conflicts_with = "quiet")]
    pub verbose: bool,
    /// Options of a walk.
    #[command(flatten)]
    pub walk: WalkArgs,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run many walks of a scenario on perturbed stations (no rendering) and summarise them.
    ///
    /// Writes OUT/runs.jsonl (one line per run, appended as each finishes), OUT/sweep.json (its
    /// provenance) and OUT/summary.json. OUT/sweep.json lists every file the sweep reads with its SHA-256: the scenario, the
    /// model, the files the model reads (includes, meshes, textures, height fields, skins,
    /// found as MuJoCo finds them) and the D-H table. A sweep that stopped before it finished
    /// is continued only with --resume (refused if a setting or a file differs, naming it; its
    /// records checked: index in the sweep and the shard, once, seed derived from the sweep's)
    /// and started over only with --force; a refused resume leaves the folder as it was. The
    /// walk is loaded and planned once before the folder is opened, so a model or a route that
    /// cannot work is refused with the folder untouched. Shard settings are all or nothing (see
    /// --shard).
    Sweep(SweepArgs),
    /// Combine the shards of a sweep into one runs.jsonl and summary.json.
    ///
    /// The shards must be of one sweep: the same provenance but for the shard, the same files
    /// by content (named when one differs), each shard once. Every record is checked before
    /// anything is written: its index within the sweep's runs and in its shard, recorded once,
    /// its seed the one derived from the sweep's seed and its index, its success what its
    /// numbers give at the sweep's tolerances; a refusal names the file and the line. --verify
    /// K also replays K records and refuses the merge if one differs.
    Merge(MergeArgs),
    /// Write the image of a tag36h11 AprilTag, for a socket's tag texture (models/README.md,
    /// "Cameras and tags"): 10 x 10 cells, the white border cell included, each cell
    /// CELL_PX pixels. Refuses a file that exists.
    Tag {
        /// The tag's id, 0 to 586.
        id: u32,
        /// Where to write the PNG [default: tag36h11_ID.png].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Pixels per cell, 1 to 100.
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100))]
        cell_px: u32,
    },
    /// Work on models: `walk model compose` makes one that follows the conventions from an arm
    /// and a station.
    #[command(subcommand)]
    Model(ModelCommand),
    /// Print a shell's completion script for walk: `walk completions bash > /etc/bash_completion.d/walk`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// `walk model ...`.
#[derive(Debug, Subcommand)]
pub enum ModelCommand {
    /// Compose a model that walks from an arm (URDF, or MJCF without sockets, welds, servos or
    /// keyframe) and a station (MJCF with sockets and no arm), through MuJoCo's model-editing
    /// API.
    ///
    /// The arm is attached to the station; its links FOOT_A and FOOT_B become the feet
    /// `foot_a` (FOOT_A must be the arm's root link; it gets the free joint, or keeps its own)
    /// and `foot_b`, each with a latch site at its link's origin (plus --latch-offset-a/-b)
    /// whose z is the link's z, or the link's z turned half a turn where that points out of the
    /// arm. One weld per (foot,
    /// socket), foot A's on --start active; the feet excluded from contact with the sockets; one
    /// position servo per hinge over the hinge's range (--kp, --kv); --armature on each hinge
    /// without one; the arm's geoms collide with the station's, not with each other. `home`:
    /// --home, or the first of all-zero and 200 seeded draws that keeps --margin-mm from the
    /// station and between the links. The file written passes the checks `walk` makes of any
    /// model, or nothing is written. Refuses an OUT that exists.
    Compose(ComposeArgs),
}

/// `walk model compose` (the help is the `Compose` variant's documentation).
#[derive(Debug, clap::Args)]
pub struct ComposeArgs {
    /// The arm: a URDF file or an MJCF file.
    #[arg(long, value_name = "ARM")]
    pub arm: PathBuf,
    /// The station: an MJCF file with sockets (`socket_<name>` bodies with a
    /// `socket_<name>_latch` site) and no arm.
    #[arg(long, value_name = "STATION")]
    pub station: PathBuf,
    /// The arm's end links, foot A first (foot A: the arm's root link).
    #[arg(
        long,
        value_name = "FOOT_A,FOOT_B",
        value_delimiter = ',',
        required = true
    )]
    pub feet: Vec<String>,
    /// The model to write.
    #[arg(short, long, value_name = "MODEL.xml")]
    pub out: PathBuf,
    /// The socket foot A is latched to at start [default: the station's first].
    #[arg(long)]
    pub start: Option<String>,
    /// Foot A's latch site in its link's frame, mm.
    #[arg(
        long,
        value_name = "X,Y,Z",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub latch_offset_a: Option<Vec<f64>>,
    /// Foot B's latch site in its link's frame, mm.
    #[arg(
        long,
        value_name = "X,Y,Z",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub latch_offset_b: Option<Vec<f64>>,
    /// The `home` posture, deg, one angle per hinge in model order [default: found].
    #[arg(
        long,
        value_name = "DEG,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub home: Option<Vec<f64>>,
    /// The servos' position gain, N·m/rad.
    #[arg(long, default_value_t = 40.0)]
    pub kp: f64,
    /// The servos' velocity gain, N·m·s/rad.
    #[arg(long, default_value_t = 2.5)]
    pub kv: f64,
    /// The armature given to each hinge that has none, kg·m².
    #[arg(long, default_value_t = 0.002)]
    pub armature: f64,
    /// The clearance `home` keeps from the station and between the links, mm (measured out to
    /// it, or to 100 mm when less).
    #[arg(long, default_value_t = 5.0)]
    pub margin_mm: f64,
}

// Monte Carlo sweep (the help is the `Sweep` variant's documentation).
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Scenario every run walks; its `[perturb]` bounds are the sweep's unless the options below
    /// override them.
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Runs in the whole sweep (all shards together), 1 to 1e8.
    #[arg(long, default_value_t = 100)]
    pub runs: u64,
    /// Seed of the sweep (below 2^53): run i is perturbed from a seed derived from it and i.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Run only shard I of N (0-based); default from SLURM_ARRAY_TASK_ID (minus
    /// SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX (with --shards).
    /// All or nothing: a Slurm id without its count (or the reverse), both schedulers'
    /// variables, --shards without an index, or an I that is not the job's own task
    /// (JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID) are errors naming the variables.
    #[arg(long)]
    pub shard: Option<String>,
    /// Number of shards when the index comes from JOB_COMPLETION_INDEX or a Slurm array. In a
    /// Slurm array it must equal SLURM_ARRAY_TASK_COUNT (with --shard too), and with --shard I/N
    /// it must equal N; to rerun some shards of a sweep as an array of their own, give each
    /// task --shard $SLURM_ARRAY_TASK_ID/N without --shards.
    #[arg(long)]
    pub shards: Option<usize>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Largest socket displacement, mm (default: the scenario's, else 3).
    #[arg(long, allow_negative_numbers = true)]
    pub socket_mm: Option<f64>,
    /// Largest socket tilt, deg (default: the scenario's, else 2).
    #[arg(long, allow_negative_numbers = true)]
    pub socket_deg: Option<f64>,
    /// Largest encoder bias per joint, deg (default: the scenario's, else 0).
    #[arg(long, allow_negative_numbers = true)]
    pub joint_deg: Option<f64>,
    /// Largest relative servo gain error (default: the scenario's, else 0).
    #[arg(long, allow_negative_numbers = true)]
    pub gain: Option<f64>,
    /// Largest foot camera mounting displacement, mm, with camera sensing (default: the
    /// scenario's, else 0).
    #[arg(long, allow_negative_numbers = true)]
    pub camera_mm: Option<f64>,
    /// Largest foot camera mounting tilt, deg (default: the scenario's, else 0).
    #[arg(long, allow_negative_numbers = true)]
    pub camera_deg: Option<f64>,
    /// Foot cameras' pixel noise, gray levels of 255, standard deviation (default: the
    /// scenario's, else 0).
    #[arg(long, allow_negative_numbers = true)]
    pub pixel_noise: Option<f64>,
    /// A run succeeds when every landing is within this, mm.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub tolerance_mm: f64,
    /// And within this, deg.
    #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
    pub tolerance_deg: f64,
    /// Output folder.
    #[arg(short, long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Write next to files in the output folder that this tool did not write (never replacing
    /// them), or replace another kind of run's outputs.
    #[arg(long)]
    pub force: bool,
    /// Continue the interrupted sweep in the output folder (same settings), skipping the runs
    /// it finished.
    #[arg(long)]
    pub resume: bool,
    /// Print the summary (summary.json's content) on stdout instead of the table
    #[arg(long)]
    pub json: bool,
}

// Merge sweep shards (the help is the `Merge` variant's documentation).
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard output folders (each with a sweep.json and a runs.jsonl).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder.
    #[arg(short, long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Judge success at this landing tolerance instead of the sweep's, mm (said so in the
    /// output).
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance_mm: Option<f64>,
    /// And this, deg.
    #[arg(long, allow_negative_numbers = true)]
    pub tolerance_deg: Option<f64>,
    /// Merge even when some of the sweep's runs are in no shard (they are listed).
    #[arg(long)]
    pub allow_partial: bool,
    /// Replay K records, chosen at random by a generator seeded with the sweep's seed (the same
    /// merge replays the same records), walking each run again from the sweep's scenario, and
    /// refuse the merge if a replayed record differs from the stored one by a single byte (bit
    /// for bit for numbers; the simulation is deterministic, so a difference is an edited or
    /// corrupted record). Needs the program version that ran the sweep and every file it read,
    /// unchanged. 1 to 100000; K above the records' count replays them all.
    #[arg(long, value_name = "K")]
    pub verify: Option<u64>,
    /// Worker threads of the --verify replays (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write next to files this tool did not write, or replace another kind of run's outputs.
    #[arg(long)]
    pub force: bool,
}

/// Options of a walk.
#[derive(Debug, clap::Args)]
pub struct WalkArgs {
    /// Scenario file (TOML).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Replay one run of a sweep as a walk: DIR/runs.jsonl:INDEX (the sweep's scenario, with
    /// that run's perturbation), into out/replay_INDEX unless -o says otherwise. The run is what
    /// the sweep ran: the options that would change it (--scenario, --model, --route, --start,
    /// --goal, --start-foot, --profile, --transfer, --sensing, --planning-budget) cannot be
    /// given with it.
    #[arg(
        long,
        conflicts_with_all = [
            "scenario", "model", "route", "start", "goal", "start_foot", "profile",
            "transfer", "sensing", "planning_budget",
        ]
    )]
    pub replay: Option<String>,
    /// MJCF model of the station and the arm (overrides the scenario's `model`).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Sockets to visit, comma-separated, the start socket first (overrides start and goal).
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["goal", "start"])]
    pub route: Option<Vec<String>>,
    /// Socket where the start foot is latched.
    #[arg(long)]
    pub start: Option<String>,
    /// Plan the shortest route to this socket.
    #[arg(long)]
    pub goal: Option<String>,
    /// Foot latched on the start socket.
    #[arg(long, value_enum)]
    pub start_foot: Option<Foot>,
    /// Output folder.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Write next to files in the output folder that this tool did not write (never replacing
    /// them), or replace another kind of run's outputs.
    #[arg(long)]
    pub force: bool,
    /// Frames per second of simulated time, in (0, 1000].
    #[arg(long, allow_negative_numbers = true)]
    pub fps: Option<f64>,
    /// Frame width, pixels.
    #[arg(long, allow_negative_numbers = true)]
    pub width: Option<i64>,
    /// Frame height, pixels.
    #[arg(long, allow_negative_numbers = true)]
    pub height: Option<i64>,
    /// Camera: a camera of the model (overview, side, top in the shipped one), `follow`,
    /// `route`, or `auto` (overview when it sees the whole route, else route).
    #[arg(long)]
    pub camera: Option<String>,
    /// Simulate and report without rendering frames.
    #[arg(long)]
    pub no_render: bool,
    /// Time law of the straight lift-off and approach lines.
    #[arg(long, value_enum)]
    pub profile: Option<Profile>,
    /// How the transfer passes its via points.
    #[arg(long, value_enum)]
    pub transfer: Option<Transfer>,
    /// What the docking feet measure the sockets by: `truth` (the simulation's) or `camera`
    /// (each foot's camera rendered and the socket's AprilTag found in it; the model needs
    /// `foot_<f>_camera` cameras and `socket_<name>_tag` tags) (default: the scenario's
    /// `[capture] sensing`, else truth).
    #[arg(long, value_enum)]
    pub sensing: Option<Sensing>,
    /// Rendering quality preset (default: the scenario's, else `default`).
    #[arg(long, value_enum)]
    pub quality: Option<Quality>,
    /// PNG compression of the frames.
    #[arg(long, value_enum)]
    pub png_compression: Option<PngCompression>,
    /// Renderers (GL contexts) drawing frames in parallel, 1 to 16 (default: 2 on 2 cores or
    /// more). With 1 the frames are drawn in the walk's process; several run as worker
    /// processes of this program on a software rasteriser (llvmpipe, whose contexts in one
    /// process take turns; LP_NUM_THREADS=cores/N each unless set) and as threads on a GPU.
    #[arg(long, allow_negative_numbers = true)]
    pub render_contexts: Option<i64>,
    /// Also write the walk as walk.mp4 (ffmpeg on PATH or in $FFMPEG; without one, an animated
    /// PNG walk.apng and a note).
    #[arg(long)]
    pub video: bool,
    /// Do not write the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Do not write report.html.
    #[arg(long)]
    pub no_page: bool,
    /// Show the walk live in MuJoCo's viewer on the desktop (a build with `--features viewer`):
    /// orbit and zoom with the mouse, Enter in the terminal pauses and resumes; closing the
    /// window lets the walk finish without it. The walk and its outputs are the same as without.
    #[arg(long)]
    pub view: bool,
    /// Simulated seconds shown per wall-clock second with --view (0.05 to 100) [default: 1,
    /// real time].
    #[arg(long, value_name = "SPEED", requires = "view")]
    pub view_speed: Option<f64>,
    /// Most frames the run may write (default 100000).
    #[arg(long, allow_negative_numbers = true)]
    pub max_frames: Option<i64>,
    /// Most output the run may write, MiB (default 1024).
    #[arg(long, allow_negative_numbers = true)]
    pub max_output_mib: Option<f64>,
    /// Wall-clock safety stop of planning, s (default 600); planning cut by it says so (its
    /// budget in work is the scenario's `planning.max_plans`).
    #[arg(long, allow_negative_numbers = true)]
    pub planning_budget: Option<f64>,
    /// List the model's cameras and the virtual ones, and exit.
    #[arg(long)]
    pub list_cameras: bool,
    /// Print the report (report.json's content) on stdout instead of the table; also when the
    /// walk stopped after a step started, with its failure
    #[arg(long)]
    pub json: bool,
}

/// clap's error `text` as one line: its message, with its tips ("a similar argument exists:
/// '--no-render'"), and where to look.
pub fn usage_error(text: &str) -> String {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("bad arguments");
    let message = first.strip_prefix("error: ").unwrap_or(first);
    let tips: Vec<&str> = lines.filter_map(|l| l.strip_prefix("tip: ")).collect();
    if tips.is_empty() {
        format!("Error: {message} (see walk --help)")
    } else {
        format!("Error: {message}; {} (see walk --help)", tips.join("; "))
    }
}
