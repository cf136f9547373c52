//! A video is reported only when it is there: an ffmpeg that exits 0 without writing, or
//! writes something no ffprobe reads as a video, fails the walk with an error naming ffmpeg
//! and what it said, the frames kept and `report.json` listing no `walk.mp4`; with no ffprobe
//! to be found the video is listed with a note that it was not checked. A failed video drops
//! none of the folder's notes.

use std::path::Path;

use crate::support::children::{
    bounded, scenario, script, start_walk, walk_with_ffmpeg, RAW_FFMPEG,
};
use crate::support::{self, error_line_with_code};

fn report(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

fn frames(out: &Path) -> usize {
    std::fs::read_dir(out.join("frames")).map_or(0, |d| d.count())
}

/// The notes of `report`.
fn notes(report: &serde_json::Value) -> Vec<&str> {
    report["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n.as_str())
        .collect()
}

/// Leaves in `out` the folder of a walk of `scenario` stopped before it finished: a walk run
/// to its end (no frames), its manifest then set back to `running`.
fn plant_a_stopped_walk(scenario: &Path, out: &Path) {
    let args = [
        "--scenario",
        scenario.to_str().unwrap(),
        "--no-render",
        "-o",
        out.to_str().unwrap(),
    ];
    let (output, _) = bounded(start_walk(&args, &[]));
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let manifest = out.join(".stationarm/manifest.json");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let running = text.replace(r#""state": "complete""#, r#""state": "running""#);
    assert_ne!(running, text, "no complete state in {text}");
    std::fs::write(&manifest, running).unwrap();
}

#[test]
fn an_ffmpeg_that_exits_0_without_writing_is_reported_as_having_written_walk_mp4() {
    let dir = tempfile::tempdir().unwrap();
    let ffmpeg = script(
        dir.path(),
        "ffmpeg",
        "cat > /dev/null\necho 'pretending to encode' >&2\nexit 0",
    );
    let out = dir.path().join("out");
    let scenario = scenario(dir.path(), 20.0);
    // The folder gives a note (a stopped run replaced) that the failed video must not drop.
    plant_a_stopped_walk(&scenario, &out);
    let (output, _) = walk_with_ffmpeg(&scenario, &out, &ffmpeg, &[]);
    let line = error_line_with_code(&output, 5);
    assert!(
        line.contains(&format!("ffmpeg ({})", ffmpeg.display()))
            && line.contains("but wrote no walk.mp4")
            && line.ends_with("its standard error ends: pretending to encode"),
        "{line}"
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(!stdout.contains("walk.mp4"), "{stdout}");
    let r = report(&out);
    assert_eq!(r["video"], serde_json::Value::Null);
    assert!(r["failure"]["message"]
        .as_str()
        .unwrap()
        .contains("wrote no walk.mp4"));
    assert!(!out.join("walk.mp4").exists());
    assert!(frames(&out) > 0, "the frames are kept");
    assert_eq!(
        r["frames"].as_u64(),
        Some(frames(&out) as u64),
        "report.json counts the frames on disk"
    );
    assert!(
        stdout.contains(&format!("{} frames in", frames(&out))),
        "{stdout}"
    );
    let notes = notes(&r);
    assert!(
        notes
            .iter()
            .any(|n| n
                .starts_with("replacing the outputs of a run that was stopped before it finished")),
        "the folder's note is dropped when the video fails: {notes:?}"
    );
}

#[test]
fn a_file_ffprobe_cannot_read_is_reported_as_the_video() {
    let Some(ffprobe) = support::on_path("ffprobe") else {
        return support::prerequisite_missing(
            "no ffprobe on PATH to read the stand-in's file (`cargo xtask provision` installs Debian's ffmpeg)",
        );
    };
    let dir = tempfile::tempdir().unwrap();
    let ffmpeg = script(dir.path(), "ffmpeg", RAW_FFMPEG);
    let out = dir.path().join("out");
    let (output, _) = walk_with_ffmpeg(
        &scenario(dir.path(), 20.0),
        &out,
        &ffmpeg,
        &[("FFPROBE", &ffprobe)],
    );
    let line = error_line_with_code(&output, 5);
    assert!(
        line.contains(&format!("ffmpeg ({})", ffmpeg.display()))
            && line.contains(&format!(
                "walk.mp4 is not a video ffprobe ({}) can read",
                ffprobe.display()
            )),
        "{line}"
    );
    assert_eq!(report(&out)["video"], serde_json::Value::Null);
    assert!(frames(&out) > 0, "the frames are kept");
}

#[test]
fn without_ffprobe_an_unchecked_video_is_reported_as_if_checked() {
    let dir = tempfile::tempdir().unwrap();
    let ffmpeg = script(dir.path(), "ffmpeg", RAW_FFMPEG);
    let none = dir.path().join("no-ffprobe");
    let out = dir.path().join("out");
    let (output, _) = walk_with_ffmpeg(
        &scenario(dir.path(), 20.0),
        &out,
        &ffmpeg,
        &[("FFPROBE", &none)],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let r = report(&out);
    assert_eq!(r["video"], "walk.mp4");
    let notes = notes(&r);
    assert!(
        notes
            .iter()
            .any(|n| n.contains("no ffprobe found") && n.contains("walk.mp4 was not checked")),
        "{notes:?}"
    );
}
