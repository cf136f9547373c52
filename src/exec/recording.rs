//! The walk's recording: its output folder opened and declared (only once the route is known to be
//! feasible, so bad input leaves no files behind), the telemetry writer, the frames pipeline and
//! the video; at the end the animation fallback, the plots and `report.json`.

use std::path::PathBuf;

use super::WalkError;
use crate::config::WalkConfig;
use crate::media::{
    find_ffmpeg, find_ffprobe, resolve_camera, write_apng, FfmpegPipe, FramePipeline, Framing,
    PipelineSettings,
};
use crate::model::Foot;
use crate::output::file_names::{
    ANIMATION, FRAMES, FRAME_DIGITS, FRAME_PREFIX, FRAME_SUFFIX, PAGE, PLOTS, REPORT, TELEMETRY,
    VIDEO,
};
use crate::output::{
    plot_files, write_plots, OutputFolder, RunKind, RunState, Sample, Sequence, StepSpan,
    TelemetryWriter, WalkReport,
};
use crate::planner::{PlannedRoute, Stance};
use crate::sim::Sim;

/// How the walk's video is written.
#[derive(Debug, Clone, PartialEq)]
pub enum VideoChoice {
    /// No video.
    None,
    /// `walk.mp4` through this ffmpeg.
    Mp4(PathBuf),
    /// `walk.apng`, from the PNG frames (no ffmpeg found).
    Apng,
}

/// An open output folder and what goes into it.
pub struct Recording {
    /// The folder.
    pub folder: OutputFolder,
    /// The video.
    pub video: VideoChoice,
    /// Notes for the report.
    pub notes: Vec<String>,
    /// The scenario file, for the report page.
    pub scenario: Option<String>,
    /// Per planned step, the swing foot's planned path (world, m), for the page's 3D replay.
    pub planned_tracks: Vec<Vec<[f32; 3]>>,
    /// The page's 3D replay, once the walk has run (with the page).
    pub replay: Option<crate::output::Replay3d>,
}

fn video_choice(cfg: &WalkConfig, notes: &mut Vec<String>) -> VideoChoice {
    match (cfg.output.video, cfg.output.frames.is_some()) {
        (false, _) => VideoChoice::None,
        (true, false) => {
            notes.push("--video needs rendering: no video written".into());
            VideoChoice::None
        }
        (true, true) => match find_ffmpeg() {
            Some(ffmpeg) => VideoChoice::Mp4(ffmpeg),
            None => {
                notes.push(
                    "no ffmpeg found (on PATH or in $FFMPEG): wrote walk.apng, an animated PNG, instead of walk.mp4 \
                     (install ffmpeg, e.g. `cargo xtask provision`, for an MP4)"
                        .into(),
                );
                VideoChoice::Apng
            }
        },
    }
}

/// Opens and declares the output folder for a walk of `steps` steps (`None` without one).
pub fn open(cfg: &WalkConfig, steps: usize) -> Result<Option<Recording>, WalkError> {
    let Some(dir) = &cfg.output.dir else {
        return Ok(None);
    };
    let mut folder = OutputFolder::open(
        dir,
        RunKind::Walk,
        cfg.output.command_line.clone(),
        cfg.output.force,
    )?;
    let mut notes: Vec<String> = folder.notes().to_vec();
    let video = video_choice(cfg, &mut notes);
    let mut files = vec![REPORT.to_string(), TELEMETRY.to_string()];
    let (mut sequences, mut dirs) = (Vec::new(), Vec::new());
    if cfg.output.frames.is_some() {
        dirs.push(FRAMES.to_string());
        sequences.push(frames_sequence());
    }
    if cfg.output.plots {
        dirs.push(PLOTS.to_string());
        files.extend(
            plot_files(steps)
                .into_iter()
                .map(|f| format!("{PLOTS}/{f}")),
        );
    }
    if cfg.output.page {
        files.push(PAGE.to_string());
    }
    match &video {
        VideoChoice::Mp4(_) => files.push(VIDEO.into()),
        VideoChoice::Apng => files.push(ANIMATION.into()),
        VideoChoice::None => {}
    }
    folder.declare(files, sequences, dirs, &[])?;
    Ok(Some(Recording {
        folder,
        video,
        notes,
        scenario: cfg.output.scenario.clone(),
        planned_tracks: Vec::new(),
        replay: None,
    }))
}

/// The numbered frames in the folder's `frames/` (counted when the pipeline stopped before it
/// could say how many it wrote).
pub fn frames_on_disk(recording: &Recording) -> usize {
    let sequence = frames_sequence();
    let Ok(dir) = recording.folder.path(FRAMES) else {
        return 0;
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .flatten()
        .filter(|e| {
            let rel = format!("{FRAMES}/{}", e.file_name().to_string_lossy());
            sequence.matches(&rel) && e.file_type().is_ok_and(|t| t.is_file())
        })
        .count()
}

fn frames_sequence() -> Sequence {
    Sequence {
        dir: FRAMES.into(),
        prefix: FRAME_PREFIX.into(),
        digits: FRAME_DIGITS,
        suffix: FRAME_SUFFIX.into(),
    }
}

/// The telemetry writer (with the camera's columns when the walk docks by camera).
pub fn telemetry(
    recording: &Recording,
    sim: &Sim,
    cfg: &WalkConfig,
) -> Result<TelemetryWriter, WalkError> {
    Ok(TelemetryWriter::create(
        &recording.folder.path(TELEMETRY)?,
        &sim.arm().joint_names(),
        cfg.capture.sensing == crate::config::Sensing::Camera,
    )?)
}

/// What the cameras must keep in view: every joint of the arm along every planned step
/// (sampled), and every socket of the route.
fn framing(sim: &Sim, start: &Stance, route: &PlannedRoute, aspect: f64) -> Framing {
    let span = sim.arm().chain(Foot::A).reach_bound();
    let mut points = vec![
        sim.nominal_socket_pose(start.base_socket)
            .translation
            .vector,
    ];
    let mut base = (start.base, start.base_socket);
    for step in route.iter() {
        let chain = sim.arm().chain(base.0);
        let base_pose = sim.nominal_socket_pose(base.1);
        points.push(sim.nominal_socket_pose(step.target).translation.vector);
        for phase in &step.planned.phases {
            let t = &phase.trajectory;
            for k in 0..=8 {
                let q = t.position(t.duration() * f64::from(k) / 8.0);
                if let Ok(joints) = chain.joint_points(&base_pose, &q) {
                    points.extend(joints.iter().map(|p| p.coords));
                }
            }
        }
        base = (step.next.base, step.next.base_socket);
    }
    Framing {
        points,
        feet_sites: [sim.arm().foot(Foot::A).site, sim.arm().foot(Foot::B).site],
        span,
        aspect,
    }
}

/// Points along each planned step's phases per step.
const TRACK_SAMPLES_PER_PHASE: u32 = 24;

/// Each planned step's swing-foot path, world, from the nominal socket poses: where the planner
/// meant the foot to go.
pub fn planned_tracks(sim: &Sim, start: &Stance, route: &PlannedRoute) -> Vec<Vec<[f32; 3]>> {
    let mut base = (start.base, start.base_socket);
    let mut out = Vec::with_capacity(route.len());
    for step in route.iter() {
        let chain = sim.arm().chain(base.0);
        let base_pose = sim.nominal_socket_pose(base.1);
        let mut track = Vec::new();
        for phase in &step.planned.phases {
            let t = &phase.trajectory;
            for k in 0..=TRACK_SAMPLES_PER_PHASE {
                let q =
                    t.position(t.duration() * f64::from(k) / f64::from(TRACK_SAMPLES_PER_PHASE));
                if let Ok(tip) = chain.fk(&q) {
                    let p = (base_pose * tip).translation.vector;
                    track.push([p.x as f32, p.y as f32, p.z as f32]);
                }
            }
        }
        out.push(track);
        base = (step.next.base, step.next.base_socket);
    }
    out
}

/// The frames pipeline (with the video behind it), when the walk renders.
pub fn pipeline(
    recording: &Recording,
    sim: &mut Sim,
    cfg: &WalkConfig,
    start: &Stance,
    route: &PlannedRoute,
) -> Result<Option<(FramePipeline, String)>, WalkError> {
    let Some(f) = &cfg.output.frames else {
        return Ok(None);
    };
    if let Some(q) = f.quality {
        let (samples, shadow) = q.settings();
        sim.set_visual_quality(samples, shadow);
    }
    let camera = resolve_camera(
        &f.camera,
        sim.model(),
        &framing(sim, start, route, f64::from(f.width) / f64::from(f.height)),
    )?;
    let name = camera.name().to_string();
    let video = match &recording.video {
        VideoChoice::Mp4(ffmpeg) => Some(FfmpegPipe::start(
            ffmpeg,
            &recording.folder.path(VIDEO)?,
            f.width,
            f.height,
            f.fps,
            std::time::Duration::from_secs_f64(f.child_timeout_s),
        )?),
        _ => None,
    };
    let settings = PipelineSettings {
        dir: recording.folder.path(FRAMES)?,
        width: f.width,
        height: f.height,
        camera,
        compression: f.compression,
        contexts: f.contexts,
        reuse_unchanged: true,
        child_timeout: std::time::Duration::from_secs_f64(f.child_timeout_s),
    };
    Ok(Some((
        FramePipeline::new(sim.model(), settings, video)?,
        name,
    )))
}

/// Writes the animation fallback and the plots; fills their names into `report`.
pub fn write_media(
    recording: &Recording,
    cfg: &WalkConfig,
    report: &mut WalkReport,
    names: &[String],
    samples: &[Sample],
    spans: &[StepSpan],
) -> Result<(), WalkError> {
    match &recording.video {
        // The pipeline finished, so ffmpeg exited 0 and its file passed the checks of
        // `FfmpegPipe::finish`; it is listed only if it is there.
        VideoChoice::Mp4(ffmpeg)
            if report.frames > 0 && recording.folder.path(VIDEO)?.is_file() =>
        {
            report.video = Some(VIDEO.into());
            if find_ffprobe(ffmpeg).is_none() {
                report.notes.push(
                    "no ffprobe found (in $FFPROBE, beside ffmpeg or on PATH): walk.mp4 was not \
                     checked to be a readable video"
                        .into(),
                );
            }
        }
        VideoChoice::Apng if report.frames > 0 => {
            let fps = cfg.output.frames.as_ref().map_or(1.0, |f| f.fps);
            write_apng(
                &recording.folder.path(FRAMES)?,
                report.frames,
                fps,
                10.0,
                &recording.folder.path(ANIMATION)?,
            )?;
            report.animation = Some(ANIMATION.into());
        }
        _ => {}
    }
    if cfg.output.plots && !spans.is_empty() {
        let dir = recording.folder.path(PLOTS)?;
        for path in write_plots(&dir, names, samples, spans)? {
            let rel = path.strip_prefix(recording.folder.root()).unwrap_or(&path);
            report.plots.push(rel.display().to_string());
        }
    }
    Ok(())
}

/// Writes `report.json` whole and closes the folder's manifest.
pub fn write_report(recording: &mut Recording, report: &WalkReport) -> Result<(), WalkError> {
    // Last but the report: telemetry, frames, plots and video are finished by now.
    if let Some(page) = &report.page {
        let html = crate::output::walk_folder_page(
            recording.folder.root(),
            report,
            recording.scenario.as_deref(),
            recording.replay.as_ref(),
        );
        recording.folder.write_atomic(page, html.as_bytes())?;
    }
    let text =
        serde_json::to_string_pretty(report).map_err(|e| crate::output::OutputError::Encode {
            file: REPORT.into(),
            message: e.to_string(),
        })?;
    recording
        .folder
        .write_atomic(REPORT, (text + "\n").as_bytes())?;
    let state = if report.failure.is_some() {
        RunState::Failed
    } else {
        RunState::Complete
    };
    recording.folder.finish(state)?;
    Ok(())
}
