//! Every name a run gives a file or folder in its output folder, in one place: a walk's
//! (`report.json`, `telemetry.csv`, `frames/`, `plots/`, the video, the page), a sweep's
//! (`runs.jsonl`, `summary.json`, `sweep.json`, the page) and the tool's own (`.stationarm/`
//! with its manifest and lock). Readers of a folder (the pages, `merge`, `replay`, `resume`)
//! find the files by these names too, so a name is changed here or nowhere.

/// The folder the tool keeps its own files in, inside an output folder.
pub const META_DIR: &str = ".stationarm";
/// The manifest, inside [`META_DIR`]: what the last run wrote.
pub const MANIFEST: &str = "manifest.json";
/// The lock, inside [`META_DIR`]: one run per folder.
pub const LOCK: &str = "lock";

/// What the folder a failed sweep run's replay command writes, inside the sweep's folder,
/// starts with (`replay_17` for run 17).
pub const REPLAY_DIR_PREFIX: &str = "replay_";

/// The folder run `run`'s replay command writes, inside the sweep's folder.
pub fn replay_dir(run: u64) -> String {
    format!("{REPLAY_DIR_PREFIX}{run}")
}

/// Whether `name` is a run's replay folder's name (`replay_` and a run number).
pub fn is_replay_dir(name: &str) -> bool {
    name.strip_prefix(REPLAY_DIR_PREFIX)
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

/// A walk's report.
pub const REPORT: &str = "report.json";
/// A walk's telemetry.
pub const TELEMETRY: &str = "telemetry.csv";
/// A walk's frames folder.
pub const FRAMES: &str = "frames";
/// What a frame's file name starts with (`frame_000001.png`).
pub const FRAME_PREFIX: &str = "frame_";
/// Digits of a frame's number.
pub const FRAME_DIGITS: usize = 6;
/// A frame's file extension.
pub const FRAME_SUFFIX: &str = ".png";
/// A walk's plots folder.
pub const PLOTS: &str = "plots";
/// A walk's video, written by ffmpeg.
pub const VIDEO: &str = "walk.mp4";
/// A walk's animation, the fallback without ffmpeg.
pub const ANIMATION: &str = "walk.apng";
/// The report page of a walk or a sweep.
pub const PAGE: &str = "report.html";

/// A sweep's runs, one JSON record a line.
pub const RUNS: &str = "runs.jsonl";
/// A sweep's summary.
pub const SUMMARY: &str = "summary.json";
/// A sweep's provenance: its scenario, bounds, shard and inputs' content.
pub const SWEEP_JSON: &str = "sweep.json";

/// The file name of frame `index` inside [`FRAMES`].
pub fn frame_name(index: usize) -> String {
    format!(
        "{FRAME_PREFIX}{index:0width$}{FRAME_SUFFIX}",
        width = FRAME_DIGITS
    )
}

/// The stem of the joint plot of walking step `index` (1-based), inside [`PLOTS`].
pub fn step_plot_stem(index: usize) -> String {
    format!("step_{index:02}_joints")
}

/// The stem of the landing-error plot, inside [`PLOTS`].
pub const LANDING_PLOT_STEM: &str = "landing";

/// The extensions every plot is written in, vector first.
pub const PLOT_EXTENSIONS: [&str; 2] = ["svg", "png"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_name_has_its_prefix_digits_and_suffix() {
        assert_eq!(frame_name(7), "frame_000007.png");
        assert_eq!(frame_name(1_234_567), "frame_1234567.png");
    }

    #[test]
    fn a_step_plot_stem_has_two_digits() {
        assert_eq!(step_plot_stem(3), "step_03_joints");
        assert_eq!(step_plot_stem(12), "step_12_joints");
    }
}
