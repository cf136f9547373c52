//! `walk --view` (a build with the `viewer` feature): MuJoCo's viewer opens on a desktop — here
//! Xvfb, Debian's virtual X server, whose screen is read from the file it keeps it in
//! (`-fbdir`, XWD format) — and shows the walk: the window is drawn (many colours), and the arm
//! moves in it (two screenshots a moment apart differ). The walk itself ends as it does without
//! a window. Without Xvfb this is a missing prerequisite (`cargo xtask test` provisions it).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::support;

/// An X server on display `:n`, killed when dropped.
struct Xvfb {
    child: Child,
    display: String,
    screen: PathBuf,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts Xvfb on a free display with its screen kept in `dir`.
fn xvfb(dir: &Path) -> Result<Xvfb, String> {
    let exe = ["/usr/bin/Xvfb", "/usr/local/bin/Xvfb"]
        .into_iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())
        .ok_or("no Xvfb at /usr/bin/Xvfb: `cargo xtask test` provisions Debian's `xvfb`")?;
    for n in (0..20).map(|k| 70 + (std::process::id() as usize + k) % 200) {
        if Path::new(&format!("/tmp/.X{n}-lock")).exists() {
            continue;
        }
        let child = Command::new(&exe)
            .arg(format!(":{n}"))
            .args(["-screen", "0", "1280x800x24", "-nolisten", "tcp", "-fbdir"])
            .arg(dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start Xvfb: {e}"))?;
        let server = Xvfb {
            child,
            display: format!(":{n}"),
            screen: dir.join("Xvfb_screen0"),
        };
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(10) {
            if socket.exists() && server.screen.is_file() {
                return Ok(server);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
    Err("Xvfb did not start on any display tried".into())
}

/// A screen read from Xvfb's XWD file: width, height, RGB.
struct Screen {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

/// Reads an XWD file of a 24-bit screen (32 bits a pixel, blue first).
fn read_xwd(path: &Path) -> Screen {
    let d = std::fs::read(path).unwrap();
    let word = |k: usize| u32::from_be_bytes(d[4 * k..4 * k + 4].try_into().unwrap()) as usize;
    let (header, width, height, bpp, bpl, ncolors) =
        (word(0), word(4), word(5), word(11), word(12), word(19));
    assert_eq!(bpp, 32, "bits per pixel");
    let data = &d[header + 12 * ncolors..];
    let mut rgb = Vec::with_capacity(3 * width * height);
    for y in 0..height {
        for x in 0..width {
            let p = &data[y * bpl + 4 * x..y * bpl + 4 * x + 4];
            rgb.extend([p[2], p[1], p[0]]);
        }
    }
    Screen { width, height, rgb }
}

fn distinct_colours(s: &Screen) -> usize {
    s.rgb
        .chunks(3)
        .step_by(7)
        .map(|c| (c[0], c[1], c[2]))
        .collect::<std::collections::HashSet<_>>()
        .len()
}

fn changed_pixels(a: &Screen, b: &Screen) -> usize {
    a.rgb
        .chunks(3)
        .zip(b.rgb.chunks(3))
        .filter(|(p, q)| {
            p.iter()
                .zip(q.iter())
                .map(|(x, y)| x.abs_diff(*y) as u32)
                .sum::<u32>()
                > 30
        })
        .count()
}

/// Writes `s` as a PNG (for a look at what the viewer showed).
fn write_png(s: &Screen, path: &Path) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut enc = png::Encoder::new(file, s.width as u32, s.height as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.write_header()
        .unwrap()
        .write_image_data(&s.rgb)
        .unwrap();
}

#[test]
fn the_viewer_shows_the_walk_on_a_desktop_and_the_arm_moves_in_it() {
    let tmp = tempfile::tempdir().unwrap();
    let server = match xvfb(tmp.path()) {
        Ok(s) => s,
        Err(why) => return support::prerequisite_missing(&why),
    };
    let out = tmp.path().join("walk");
    let mut walk = Command::new(assert_cmd::cargo::cargo_bin("walk"))
        .args([
            "--view",
            "--view-speed",
            "2",
            "--no-render",
            "--no-plots",
            "--no-page",
            "-o",
        ])
        .arg(&out)
        .env("DISPLAY", &server.display)
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let at = |s: f64| {
        let wait = Duration::from_secs_f64(s).saturating_sub(started.elapsed());
        std::thread::sleep(wait);
        read_xwd(&server.screen)
    };
    // At twice real time the 19.6 s walk is shown for at least 9.8 s: both shots fall within it.
    let (first, second) = (at(4.0), at(6.0));
    assert!(
        walk.try_wait().unwrap().is_none(),
        "the walk ended before the second shot: it was not paced to the clock"
    );
    // Paced to the clock, and drawn by llvmpipe: slower than a plain walk on a busy machine.
    let (run, _) = support::children::bounded_for(walk, Duration::from_secs(300));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let shot = tmp.path().join("viewer.png");
    write_png(&second, &shot);
    if let Some(keep) = std::env::var_os("STATIONARM_VIEWER_SHOT") {
        std::fs::copy(&shot, keep).unwrap();
    }
    let (colours, moved) = (distinct_colours(&second), changed_pixels(&first, &second));
    eprintln!(
        "viewer: {} x {} screen, {colours} colours, {moved} pixels changed in 2 s",
        second.width, second.height
    );
    assert!(colours > 200, "a blank window? {colours} colours");
    assert!(
        moved > 500,
        "the arm did not move in the viewer: {moved} pixels changed"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        report["steps"].as_array().unwrap().len(),
        2,
        "the whole walk"
    );
    // The walk is the one without a window: the same landings to the last digit.
    let plain = tmp.path().join("plain");
    let plain_dir = plain.to_str().unwrap();
    let walked = support::children::start_walk(
        &["--no-render", "--no-plots", "--no-page", "-o", plain_dir],
        &[],
    );
    assert!(support::children::bounded(walked).0.status.success());
    let without: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(plain.join("report.json")).unwrap()).unwrap();
    let landings = |r: &serde_json::Value| -> Vec<(f64, f64)> {
        r["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                (
                    s["landing_position_error_mm"].as_f64().unwrap(),
                    s["landing_orientation_error_deg"].as_f64().unwrap(),
                )
            })
            .collect()
    };
    assert_eq!(
        landings(&report),
        landings(&without),
        "the window changed the walk"
    );
}
