//! The report pages in a real browser: a short walk's `report.html` and a 4-run sweep's load in
//! headless Chromium without console errors or missing files; the DOM holds one step row per
//! step with its landing figures, the plots, one socket mark per socket in each station view,
//! a key frame per step; the screenshot is not blank. Its 3D replay draws (WebGL through
//! Chromium's software renderer) and scrubbing moves the arm: the canvas's pixels differ between
//! two times; the vendored three.js is the pinned one. The sweep's page shows the success rate,
//! the histograms and, judged strictly, the failures with their replay commands. Without a
//! Chromium the browser checks are a missing prerequisite (`support::prerequisite_missing`: a
//! failure under CI, a recorded skip elsewhere); the page's own checks still run.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use stationarm::config::{FrameSettings, Goal, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::media::Quality;
use stationarm::output::page::walk_folder_page;
use stationarm::output::WalkReport;
use stationarm::sweep::{run_sweep, summarize, Judgement};
use stationarm::sweep::{sweep_page, SweepPageInput};

use crate::support;

/// Where Chromium is: `$CHROMIUM`, else Debian's (`cargo xtask test` provisions it); `Err(why)`
/// when there is none.
fn chromium() -> Result<PathBuf, String> {
    std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .into_iter()
        .chain(["/usr/bin/chromium", "/usr/bin/chromium-browser"].map(PathBuf::from))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            "no chromium at /usr/bin/chromium (or $CHROMIUM): `cargo xtask test` provisions \
             Debian's"
                .to_string()
        })
}

/// What one headless Chromium run gave.
struct BrowserRun {
    stdout: String,
    stderr: String,
    wall: Duration,
}

/// Runs headless Chromium on `page` with `args` (a fresh profile, nothing from the network),
/// logging the console to stderr; killed after 90 s.
fn browse(exe: &Path, page: &Path, args: &[String]) -> BrowserRun {
    let profile = tempfile::tempdir().unwrap();
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let mut cmd = Command::new(exe);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
    ])
    .args([
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ])
    .args(["--enable-logging=stderr", "--v=0", "--hide-scrollbars"])
    // WebGL without a GPU, for the 3D replay: Chromium's software renderer, opted into.
    .arg("--enable-unsafe-swiftshader")
    .arg(format!("--user-data-dir={}", profile.path().display()))
    .args(args)
    .arg(&url)
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let start = Instant::now();
    let child = cmd.spawn().unwrap();
    let id = child.id();
    let watchdog = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_secs(90));
        let _ = Command::new("kill").arg(id.to_string()).status();
    });
    let out = child.wait_with_output().unwrap();
    let wall = start.elapsed();
    drop(watchdog);
    BrowserRun {
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        wall,
    }
}

/// The console messages (the pages' only script, the 3D replay, logs nothing: any is an error),
/// uncaught exceptions and failed loads Chromium logged; but the messages of Chromium's own
/// software WebGL, which it echoes to the console (`GL Driver Message`: a read of the pixels
/// stalls it).
fn console_errors(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| {
            l.contains(":CONSOLE")
                || l.contains("Uncaught")
                || l.contains("Failed to load resource")
                || l.contains("ERR_FILE_NOT_FOUND")
        })
        .filter(|l| !l.contains("stationarm-probe: ok") && !l.contains("GL Driver Message"))
        .collect()
}

/// A test-only script appended to a copy of a page: once loaded, it lists the images and
/// videos that did not load in `<body data-broken="…">` and logs them as console errors.
const PROBE: &str = "<script>window.addEventListener('load', () => {
  const bad = [...document.images].filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src'))
    .concat([...document.querySelectorAll('video')].filter(v => v.error).map(v => v.getAttribute('src')));
  document.body.setAttribute('data-broken', bad.join(' '));
  document.body.setAttribute('data-images', String(document.images.length));
  if (bad.length) { console.error('broken: ' + bad.join(' ')); } else { console.log('stationarm-probe: ok'); }
  let svgText = Infinity;
  for (const t of document.querySelectorAll('svg text')) {
    const m = t.getScreenCTM();
    if (m && t.getBoundingClientRect().width > 0) {
      svgText = Math.min(svgText, parseFloat(getComputedStyle(t).fontSize) * Math.hypot(m.a, m.b));
    }
  }
  document.body.setAttribute('data-svg-text', String(svgText));
  document.body.setAttribute('data-plot-scales', [...document.querySelectorAll('.plots img')]
    .map((i) => i.getAttribute('src') + '=' + i.getBoundingClientRect().width / i.naturalWidth).join(' '));
  const r = window.stationarmReplay;
  const c = document.querySelector('#replay3d canvas');
  if (!r || !c) { document.body.setAttribute('data-replay', 'none'); return; }
  const grab = (t) => {
    r.setTime(t);
    const g = document.createElement('canvas');
    g.width = c.width; g.height = c.height;
    const x = g.getContext('2d');
    x.drawImage(c, 0, 0);
    return x.getImageData(0, 0, g.width, g.height).data;
  };
  const a = grab(0), b = grab(r.duration / 2);
  let drawn = 0, moved = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (Math.abs(a[i] - 0xf4) + Math.abs(a[i + 1] - 0xf6) + Math.abs(a[i + 2] - 0xf8) > 30) drawn++;
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 30) moved++;
  }
  document.body.setAttribute('data-replay', [a.length / 4, drawn, moved, r.duration].join(' '));
});</script>";

/// What loading a page gave: the DOM as Chromium built it, what did not load, the console.
struct Loaded {
    dom: String,
    /// The 3D replay's canvas: pixels, pixels drawn at t = 0 (not the background), pixels that
    /// changed between t = 0 and half the walk, the replay's duration (s); `None`: no replay.
    replay: Option<[f64; 4]>,
    /// The smallest text of the inline SVG figures as displayed, px (infinite: none).
    svg_text_px: f64,
    /// Each plot image's path and its displayed width over its own.
    plot_scales: Vec<(String, f64)>,
    broken: Vec<String>,
    images: usize,
    errors: Vec<String>,
    wall: Duration,
}

/// Loads `page` in Chromium (`--dump-dom`), through a probing copy beside it.
fn load(exe: &Path, page: &Path) -> Loaded {
    load_at(exe, page, None)
}

/// [`load`] in a window `width` px wide (Chromium's default without).
fn load_at(exe: &Path, page: &Path, width: Option<u32>) -> Loaded {
    let html = std::fs::read_to_string(page).unwrap();
    let probe = page.with_extension("probe.html");
    std::fs::write(
        &probe,
        html.replacen("</body>", &format!("{PROBE}</body>"), 1),
    )
    .unwrap();
    let mut args = vec!["--dump-dom".to_string()];
    args.extend(width.map(|w| format!("--window-size={w},1000")));
    let run = browse(exe, &probe, &args);
    std::fs::remove_file(&probe).unwrap();
    assert!(
        run.stdout.contains("</html>"),
        "no DOM dumped; stderr: {}",
        run.stderr
    );
    let attr = |name: &str| {
        let from = &run.stdout[run
            .stdout
            .find(&format!(" {name}=\""))
            .unwrap_or_else(|| panic!("no {name}: the probe did not run"))
            + name.len()
            + 3..];
        from[..from.find('"').unwrap()].to_string()
    };
    Loaded {
        broken: attr("data-broken")
            .split_whitespace()
            .map(str::to_string)
            .collect(),
        images: attr("data-images").parse().unwrap(),
        svg_text_px: attr("data-svg-text").parse().unwrap(),
        plot_scales: attr("data-plot-scales")
            .split_whitespace()
            .map(|p| {
                let (src, scale) = p.rsplit_once('=').unwrap();
                (src.to_string(), scale.parse().unwrap())
            })
            .collect(),
        replay: Some(attr("data-replay")).filter(|r| r != "none").map(|r| {
            let v: Vec<f64> = r.split(' ').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        }),
        errors: console_errors(&run.stderr)
            .into_iter()
            .map(str::to_string)
            .collect(),
        dom: run.stdout,
        wall: run.wall,
    }
}

/// The slice of `html` from the first `start` to the next `end` after it.
fn between<'a>(html: &'a str, start: &str, end: &str) -> &'a str {
    let from = html
        .find(start)
        .unwrap_or_else(|| panic!("no `{start}` in the page"));
    let rest = &html[from..];
    &rest[..rest.find(end).unwrap_or(rest.len())]
}

/// The text of every `<td>` of a table row, tags removed.
fn cells(row: &str) -> Vec<String> {
    row.split("<td")
        .skip(1)
        .map(|c| strip_tags(&c[c.find('>').unwrap() + 1..c.find("</td>").unwrap()]))
        .collect()
}

fn strip_tags(html: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for c in html.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out.replace("&amp;", "&")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
}

/// Every `src="…"` of `html`.
fn sources(html: &str) -> Vec<String> {
    html.split("src=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].to_string())
        .collect()
}

/// No script but the 3D replay's four, inline; nothing from the network, every referenced file
/// there.
fn check_self_contained(html: &str, dir: &Path) {
    let scripts: Vec<&str> = html.split("<script").skip(1).collect();
    assert_eq!(
        scripts.len(),
        4,
        "the replay's data, three.js, its controls, the replay"
    );
    assert!(
        scripts
            .iter()
            .all(|s| !s[..s.find('>').unwrap()].contains("src")),
        "a script from a file"
    );
    // The scripts' text aside (three.js names the XHTML namespace and links its changelog).
    let outside: String = html
        .split("<script")
        .map(|part| part.split_once("</script>").map_or(part, |(_, rest)| rest))
        .collect();
    let external = outside.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    assert!(
        !external.contains("http://") && !external.contains("https://"),
        "a network reference"
    );
    for src in sources(html) {
        assert!(
            dir.join(&src).is_file(),
            "the page refers to {src}, which does not exist"
        );
    }
}

fn short_walk(dir: &Path) -> WalkReport {
    let mut cfg = WalkConfig::new(support::model_path());
    cfg.goal = Goal::Route(vec!["s1".into()]);
    cfg.output.dir = Some(dir.to_path_buf());
    cfg.output.frames = Some(FrameSettings {
        fps: 2.0,
        width: 96,
        height: 72,
        quality: Some(Quality::Draft),
        ..FrameSettings::default()
    });
    let report = run_walk(&cfg).unwrap();
    if !dir.join("report.html").is_file() {
        // Until the walk writes its page itself.
        let t = Instant::now();
        let page = walk_folder_page(dir, &report, None, None);
        eprintln!("page built in {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
        std::fs::write(dir.join("report.html"), page).unwrap();
    }
    report
}

/// Checks the walk page's DOM as Chromium built it.
fn check_walk_dom(dom: &str, report: &WalkReport) {
    let body = between(dom, "<table class=\"steps\">", "</table>");
    let body = between(body, "<tbody>", "</tbody>");
    let rows: Vec<&str> = body.split("<tr>").skip(1).collect();
    assert_eq!(rows.len(), report.steps.len(), "one table row per step");
    for (row, step) in rows.iter().zip(&report.steps) {
        let c = cells(row);
        assert_eq!(c[0], step.index.to_string());
        assert!(
            c[1].starts_with(&format!("{} → {}", step.from, step.to)),
            "{}",
            c[1]
        );
        for (text, want) in [
            (&c[2], step.landing_position_error_mm),
            (&c[3], step.landing_orientation_error_deg),
        ] {
            let got: f64 = text
                .parse()
                .unwrap_or_else(|_| panic!("landing figure `{text}` is not a number"));
            assert!(
                (got - want).abs() <= 0.006 * want.abs() + 1e-12,
                "landing figure {got} for {want}"
            );
        }
    }
    for plot in report.plots.iter().filter(|p| p.ends_with(".svg")) {
        assert!(
            dom.contains(&format!("<img src=\"{plot}\"")),
            "no <img> of {plot}"
        );
    }
    assert!(report.plots.iter().any(|p| p.ends_with("landing.svg")));
    for view in ["station-top", "station-side"] {
        let svg = between(dom, &format!("id=\"{view}\""), "</svg>");
        assert_eq!(
            svg.matches("data-socket=").count(),
            report.sockets.len(),
            "{view}: one mark per socket"
        );
        assert!(
            svg.contains("class=\"track track-b\""),
            "{view}: no track of the swing foot"
        );
        let outline = between(svg, "<g class=\"outline\"", "</g>");
        assert!(
            outline.matches("<polygon").count() >= 5,
            "{view}: the station's outline has {} shapes",
            outline.matches("<polygon").count()
        );
    }
    let frames = between(dom, "<div class=\"frames\">", "</div>");
    assert_eq!(
        frames.matches("<img src=\"frames/frame_").count(),
        report.steps.len(),
        "a key frame per step"
    );
    let last = format!("frames/frame_{:06}.png", report.frames - 1);
    assert!(
        frames.contains(&last),
        "the last step's key frame is not the last frame {last}"
    );
}

/// The 3D replay drew the scene (a good part of the canvas is not background) and scrubbing to
/// half the walk moved the arm (pixels changed); it spans the walk.
fn check_replay(replay: Option<[f64; 4]>, report: &WalkReport) {
    let [pixels, drawn, moved, duration] = replay.expect("the page has no 3D replay");
    eprintln!("3D replay: {pixels} pixels, {drawn} drawn, {moved} moved by scrubbing");
    assert!(pixels >= 320.0 * 180.0, "a {pixels}-pixel canvas");
    assert!(
        drawn > 0.05 * pixels,
        "only {drawn} of {pixels} pixels drawn"
    );
    assert!(moved > 0.002 * pixels, "scrubbing moved {moved} pixels");
    assert!(
        (duration - report.sim_time_s).abs() < 0.1,
        "the replay covers {duration} s of a {} s walk",
        report.sim_time_s
    );
}

/// The smallest displayed text of a figure, px.
const MIN_TEXT_PX: f64 = 11.0;

/// The smallest `font-size` an SVG file's text has.
fn smallest_font(svg: &str) -> f64 {
    svg.split("font-size=\"")
        .skip(1)
        .map(|s| {
            s[..s.find('"').unwrap()]
                .trim_end_matches("px")
                .parse::<f64>()
                .unwrap()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Every figure's text as `loaded` displayed it is at least [`MIN_TEXT_PX`]: the inline SVGs'
/// as measured, each plot's smallest font (read from its file in `dir`) times its scale.
fn check_text_sizes(loaded: &Loaded, dir: &Path, width: u32) {
    assert!(
        loaded.svg_text_px >= MIN_TEXT_PX - 1e-6,
        "at {width} px an inline figure's text is {:.1} px",
        loaded.svg_text_px
    );
    for (src, scale) in &loaded.plot_scales {
        let font = smallest_font(&std::fs::read_to_string(dir.join(src)).unwrap());
        assert!(
            font * scale >= MIN_TEXT_PX - 1e-6,
            "at {width} px {src}'s text is {font:.1} px × {scale:.2} = {:.1} px",
            font * scale
        );
    }
}

/// The vendored three.js is the pinned release: its files hash as `vendor/three-0.147.0/README.md`
/// says.
#[test]
fn the_vendored_three_js_is_the_pinned_one() {
    let dir = support::root().join("vendor/three-0.147.0");
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for file in ["three.min.js", "OrbitControls.js", "LICENSE"] {
        let out = Command::new("sha256sum")
            .arg(dir.join(file))
            .output()
            .unwrap();
        let hash = String::from_utf8_lossy(&out.stdout);
        let hash = hash.split_whitespace().next().unwrap();
        assert!(
            readme.contains(&format!("`{file}`")) && readme.contains(&format!("`{hash}`")),
            "{file} hashes to {hash}, which vendor/three-0.147.0/README.md does not pin"
        );
    }
}

/// Checks a screenshot: many colours, and no uniform band in the page's lower part (steps
/// table, key frames, plots).
fn check_screenshot(png_path: &Path) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(png_path).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    assert_eq!((w, h), (1280, 2000));
    let pixel = |x: usize, y: usize| {
        let i = (y * w + x) * channels;
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    let mut colours = std::collections::HashSet::new();
    for y in (0..h).step_by(2) {
        for x in (0..w).step_by(2) {
            colours.insert(pixel(x, y));
        }
    }
    assert!(
        colours.len() > 200,
        "only {} distinct colours: blank page?",
        colours.len()
    );
    for band in (800..h).step_by(300) {
        let mut seen = std::collections::HashSet::new();
        for y in band..(band + 300).min(h) {
            for x in (160..w - 160).step_by(3) {
                seen.insert(pixel(x, y));
            }
        }
        assert!(
            seen.len() > 20,
            "rows {band}..{}: {} colours, a uniform region",
            band + 300,
            seen.len()
        );
    }
}

#[test]
fn a_walks_page_loads_in_chromium_with_its_table_plots_station_and_frames() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("walk");
    let report = short_walk(&dir);
    let page = dir.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    check_self_contained(&html, &dir);
    let exe = match chromium() {
        Ok(exe) => exe,
        Err(why) => return support::prerequisite_missing(&why),
    };
    let loaded = load(&exe, &page);
    eprintln!(
        "chromium --dump-dom: {:.2} s, page {} bytes, {} images",
        loaded.wall.as_secs_f64(),
        html.len(),
        loaded.images
    );
    assert_eq!(
        loaded.broken,
        Vec::<String>::new(),
        "images that did not load"
    );
    assert_eq!(loaded.errors, Vec::<String>::new(), "console errors");
    assert!(
        loaded.images > report.steps.len(),
        "{} images",
        loaded.images
    );
    check_walk_dom(&loaded.dom, &report);
    check_replay(loaded.replay, &report);
    for width in [1280, 400] {
        let at = load_at(&exe, &page, Some(width));
        eprintln!(
            "at {width} px: inline figures' text {:.1} px, plots shown at {:?}",
            at.svg_text_px, at.plot_scales
        );
        assert!(at.plot_scales.len() > report.steps.len(), "the plots");
        assert!(at.svg_text_px.is_finite(), "the station views' text");
        check_text_sizes(&at, &dir, width);
    }
    let shot = tmp.path().join("shot.png");
    let run = browse(
        &exe,
        &page,
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1280,2000".into(),
        ],
    );
    assert!(shot.is_file(), "no screenshot; stderr: {}", run.stderr);
    assert_eq!(
        console_errors(&run.stderr),
        Vec::<&str>::new(),
        "console errors"
    );
    check_screenshot(&shot);
}

#[test]
fn the_browser_check_sees_a_missing_image() {
    let exe = match chromium() {
        Ok(exe) => exe,
        Err(why) => return support::prerequisite_missing(&why),
    };
    let tmp = tempfile::tempdir().unwrap();
    let page = tmp.path().join("broken.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html><html><body><img src=\"plots/missing.svg\"></body></html>",
    )
    .unwrap();
    let loaded = load(&exe, &page);
    assert_eq!(
        loaded.broken,
        ["plots/missing.svg"],
        "a missing image went unnoticed"
    );
    assert!(
        !loaded.errors.is_empty(),
        "its console error went unnoticed"
    );
}

#[test]
fn a_sweeps_page_shows_the_success_rate_histograms_and_failures_with_replays() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep dir");
    let outcome = run_sweep(&support::sweep_config(4, &out), &|_, _, _| {}).unwrap();
    let runs = out.join("runs.jsonl");
    let input = |summary| SweepPageInput {
        summary,
        runs_jsonl: &runs,
        replay_dir: "sweep dir",
        notes: &[],
        merged: false,
    };
    let page = sweep_page(&input(&outcome.summary)).unwrap();
    let rate = format!("{:.1} %", outcome.summary.success_rate * 100.0);
    assert!(page.contains(&rate), "no success rate {rate}");
    assert_eq!(
        page.matches("<svg class=\"hist\"").count(),
        5,
        "five histograms"
    );
    // Judged at a tolerance no run meets, every run fails: the causes and the replays show.
    let strict = Judgement {
        tolerance_mm: 1e-9,
        tolerance_deg: 0.2,
        clearance_mm: outcome.summary.clearance_mm,
    };
    let summary = summarize(&runs, outcome.summary.provenance.clone(), &strict).unwrap();
    let page = sweep_page(&input(&summary)).unwrap();
    let file = out.join("report.html");
    std::fs::write(&file, &page).unwrap();
    let dom = match chromium() {
        Ok(exe) => {
            let loaded = load(&exe, &file);
            assert_eq!(loaded.errors, Vec::<String>::new(), "console errors");
            for width in [1280, 400] {
                let at = load_at(&exe, &file, Some(width));
                assert!(at.svg_text_px.is_finite(), "the histograms' text");
                check_text_sizes(&at, &out, width);
            }
            loaded.dom
        }
        Err(why) => {
            support::prerequisite_missing(&format!("the sweep page's browser check: {why}"));
            page
        }
    };
    assert!(dom.contains("0.0 %"), "no success rate of 0 %");
    let causes = between(&dom, "<table class=\"causes\">", "</table>");
    assert!(
        causes.contains("out_of_tolerance") && cells(between(causes, "<tbody>", "</tr>"))[1] == "4",
        "{causes}"
    );
    let failed = between(&dom, "<table class=\"failed\">", "</table>");
    for run in 0..4 {
        assert!(
            failed.contains(&format!(
                "walk --replay 'sweep dir/runs.jsonl:{run}' -o 'sweep dir/replay_{run}'"
            )),
            "no replay of run {run}: {failed}"
        );
        assert!(
            failed.contains(&format!("href=\"replay_{run}/report.html\"")),
            "no link to run {run}'s replay page: {failed}"
        );
    }
    assert!(dom.matches("<svg class=\"hist\"").count() == 5 && dom.contains("class=\"failed\""));
}
