//! What a walk's page reads from the walk's folder: the feet's tracks from `telemetry.csv`
//! (streamed, decimated to a bounded number of points), the key frames' names, and the page
//! of a folder in one call.

use std::io;
use std::path::Path;

use super::walk_page::{walk_page, WalkPageInput};
use crate::output::file_names::{frame_name, FRAMES, TELEMETRY};
use crate::output::{Replay3d, WalkReport};

/// Most points of the feet's tracks a page draws.
pub const TRACK_POINTS: usize = 1500;

/// The feet's positions in `telemetry.csv` (columns `foot_a_x` … `foot_b_z`, world, m),
/// decimated evenly to at most `max_points` rows (the first and the last row always kept), in
/// one pass and bounded memory.
pub fn feet_track(telemetry: &Path, max_points: usize) -> io::Result<Vec<[f64; 6]>> {
    let mut reader = csv::Reader::from_path(telemetry).map_err(io::Error::other)?;
    let header = reader.headers().map_err(io::Error::other)?.clone();
    let names = [
        "foot_a_x", "foot_a_y", "foot_a_z", "foot_b_x", "foot_b_y", "foot_b_z",
    ];
    let mut columns = [0usize; 6];
    for (c, name) in columns.iter_mut().zip(names) {
        *c = header.iter().position(|h| h == name).ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: no column {name}", telemetry.display()),
            )
        })?;
    }
    let max_points = max_points.max(2);
    let (mut kept, mut stride, mut seen) = (Vec::with_capacity(max_points), 1usize, 0usize);
    let mut last = None;
    for record in reader.records() {
        let record = record.map_err(io::Error::other)?;
        let mut row = [f64::NAN; 6];
        for (v, c) in row.iter_mut().zip(columns) {
            *v = record
                .get(c)
                .and_then(|t| t.parse().ok())
                .unwrap_or(f64::NAN);
        }
        last = Some(row);
        if seen % stride == 0 {
            kept.push(row);
            if kept.len() >= max_points {
                // Keep every other row and take rows half as often from now on.
                kept = kept.into_iter().step_by(2).collect();
                stride *= 2;
            }
        }
        seen += 1;
    }
    if last.is_some() && kept.last() != last.as_ref() {
        kept.extend(last);
    }
    Ok(kept)
}

/// The frame showing the end of each step of `report`: frame `k` was taken at `k / fps` s and
/// steps follow one another from t = 0, so a step ending at `t` ends on frame
/// `ceil(t·fps) − 1` (the last frame at most). Paths are relative to the walk's folder
/// (`frames/frame_NNNNNN.png`); none without frames.
pub fn key_frames(report: &WalkReport) -> Vec<(usize, String)> {
    if report.frames == 0 || report.fps.is_nan() || report.fps <= 0.0 {
        return Vec::new();
    }
    let mut end = 0.0;
    let mut out = Vec::with_capacity(report.steps.len());
    for step in &report.steps {
        end += step.duration_s;
        let frame = ((end * report.fps - 1e-6).ceil() as usize)
            .saturating_sub(1)
            .min(report.frames - 1);
        out.push((step.index, format!("{FRAMES}/{}", frame_name(frame))));
    }
    out
}

/// The page of the walk in folder `dir` whose report is `report` (the telemetry read from
/// `dir`, the frames, video and plots shown only where their files exist), from scenario
/// `scenario`, with its 3D replay when there is one. A missing or unreadable `telemetry.csv`
/// only leaves the tracks out.
pub fn walk_folder_page(
    dir: &Path,
    report: &WalkReport,
    scenario: Option<&str>,
    replay: Option<&Replay3d>,
) -> String {
    let exists = |rel: &str| dir.join(rel).is_file();
    let track = feet_track(&dir.join(TELEMETRY), TRACK_POINTS).unwrap_or_default();
    let frames: Vec<(usize, String)> = key_frames(report)
        .into_iter()
        .filter(|(_, p)| exists(p))
        .collect();
    let mut shown = report.clone();
    shown.plots.retain(|p| exists(p));
    shown.video = shown.video.filter(|v| exists(v));
    shown.animation = shown.animation.filter(|a| exists(a));
    walk_page(&WalkPageInput {
        report: &shown,
        scenario,
        feet_track: &track,
        key_frames: &frames,
        replay,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_are_decimated_to_a_bound_keeping_the_first_and_last_rows() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("telemetry.csv");
        let mut text =
            String::from("time_s,latched,foot_a_x,foot_a_y,foot_a_z,foot_b_x,foot_b_y,foot_b_z\n");
        for i in 0..10_001 {
            text.push_str(&format!("{i},a,{i},0,0,0,0,{i}\n"));
        }
        std::fs::write(&path, text).unwrap();
        let track = feet_track(&path, 100).unwrap();
        assert!(
            track.len() <= 101 && track.len() >= 50,
            "{} points",
            track.len()
        );
        assert_eq!(track[0][0], 0.0);
        assert_eq!(track.last().unwrap()[5], 10_000.0);
        assert!(track.windows(2).all(|w| w[1][0] > w[0][0]), "out of order");
    }

    #[test]
    fn a_missing_column_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("telemetry.csv");
        std::fs::write(&path, "time_s,foot_a_x\n0,0\n").unwrap();
        assert!(feet_track(&path, 10).is_err());
    }
}
