//! Frames: the one-context render rate (rendering alone, llvmpipe on every core) against the
//! default walk written end to end — frames rendered, encoded and on disk — with one GL
//! context in the walk's process and with N renderers (worker processes running this binary
//! on llvmpipe, `LP_NUM_THREADS` = cores / N each; threads on a GPU), per quality preset. Each
//! figure comes from a child process, since llvmpipe reads `LP_NUM_THREADS` once per process.
//! The goal's preset runs in three interleaved rounds (render, walk 1, walk N; one round with
//! `--quick`), each round's ratio taken within it; the median ratio is the goal's figure.

use std::process::Command;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use stationarm::config::{FrameSettings, WalkConfig};
use stationarm::exec::run_walk;
use stationarm::media::{CameraChoice, FrameState, Quality, Renderer};
use stationarm::model::Foot;
use stationarm::sim::Sim;

use crate::{goal, median, model};

/// Frames per second of rendering alone: `n` frames of the arm moving, one context.
fn render_only(quality: Quality, n: usize) -> Result<f64> {
    let mut sim = Sim::load(&model())?;
    sim.reset_home(Foot::A, 0)?;
    let (s, shadow) = quality.settings();
    sim.set_visual_quality(s, shadow);
    let mut r = Renderer::new(
        sim.model(),
        640,
        480,
        &CameraChoice::Fixed {
            id: 0,
            name: "overview".into(),
        },
    )?;
    let base = sim.qpos().to_vec();
    let states: Vec<FrameState> = (0..n)
        .map(|k| {
            let mut q = base.clone();
            q[7] += 0.02 * k as f64;
            q[10] -= 0.01 * k as f64;
            FrameState { index: k, qpos: q }
        })
        .collect();
    r.render(&states[0])?;
    let t = Instant::now();
    for s in &states {
        r.render(s)?;
    }
    Ok(n as f64 / t.elapsed().as_secs_f64())
}

/// `(frames, rendered, wall s, how rendered)` of the default walk written with `contexts`
/// renderers.
fn walk(quality: Quality, contexts: usize) -> Result<(usize, usize, f64, String)> {
    let dir = tempfile::tempdir()?;
    let mut cfg = WalkConfig::new(model());
    cfg.output.dir = Some(dir.path().join("w"));
    cfg.output.plots = false;
    cfg.output.page = false;
    cfg.output.frames = Some(FrameSettings {
        quality: Some(quality),
        contexts,
        camera: "overview".into(),
        ..FrameSettings::default()
    });
    let t = Instant::now();
    let r = run_walk(&cfg)?;
    let by = r.frames_rendered_by.unwrap_or_default();
    Ok((r.frames, r.frames_rendered, t.elapsed().as_secs_f64(), by))
}

/// The child's side: `bench frames-child render|walk PRESET [CONTEXTS]`; prints numbers on
/// its first line (and, for a walk, how it rendered on the second).
pub fn child(args: &[String]) -> Result<()> {
    let quality = match args.get(1).map(String::as_str) {
        Some("draft") => Quality::Draft,
        Some("high") => Quality::High,
        _ => Quality::Default,
    };
    match args.first().map(String::as_str) {
        Some("render") => println!("{}", render_only(quality, 120)?),
        Some("walk") => {
            let contexts: usize = args.get(2).and_then(|c| c.parse().ok()).unwrap_or(1);
            let (frames, rendered, wall, by) = walk(quality, contexts)?;
            println!("{frames} {rendered} {wall}\n{by}");
        }
        _ => bail!("frames-child render|walk PRESET [CONTEXTS]"),
    }
    Ok(())
}

/// The numbers a child printed on its first line and the text of its second; llvmpipe in it
/// (and in its workers, which the pipeline gives cores / N threads) left to its defaults.
fn run_child(args: &[&str]) -> Result<(Vec<f64>, String)> {
    let mut cmd = Command::new(std::env::current_exe()?);
    cmd.arg("frames-child")
        .args(args)
        .env_remove("LP_NUM_THREADS");
    let out = cmd.output().context("bench child")?;
    if !out.status.success() {
        bail!(
            "bench child {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    let numbers: Vec<f64> = lines
        .next()
        .unwrap_or("")
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    if numbers.is_empty() || (args[0] == "walk" && numbers.len() < 3) {
        bail!("bench child {args:?} printed no figures: {text}");
    }
    Ok((numbers, lines.next().unwrap_or("").to_string()))
}

/// One preset's figures: medians over its rounds.
struct PresetFigures {
    /// Frames per second of rendering alone, one context.
    render: Vec<f64>,
    /// Of the walk with one context.
    one: Vec<f64>,
    /// Of the walk with N renderers.
    many: Vec<f64>,
    /// Frames rendered and written by the last walk with N renderers.
    counts: (f64, f64),
    /// Each round's N-renderer walk rate over its render rate.
    ratios: Vec<f64>,
    /// How the first round's walks rendered (one context, N renderers).
    how: Vec<String>,
}

/// Measures preset `name` in `rounds` interleaved rounds (llvmpipe's rate swings between runs
/// on a shared machine): each round's ratio is taken within the round.
fn measure_preset(name: &str, n: usize, rounds: usize) -> Result<PresetFigures> {
    let mut f = PresetFigures {
        render: vec![],
        one: vec![],
        many: vec![],
        counts: (0.0, 0.0),
        ratios: vec![],
        how: vec![],
    };
    for _ in 0..rounds {
        let r = run_child(&["render", name])?.0[0];
        let (o, one_by) = run_child(&["walk", name, "1"])?;
        let (m, many_by) = run_child(&["walk", name, &n.to_string()])?;
        let fps = |v: &[f64]| v[0] / v[2];
        f.render.push(r);
        f.one.push(fps(&o));
        f.many.push(fps(&m));
        f.counts = (m[1], m[0]);
        f.ratios.push(fps(&m) / r);
        if f.how.is_empty() {
            f.how = vec![one_by, many_by];
        }
    }
    Ok(f)
}

/// Prints the frame figures.
pub fn report(quick: bool) -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let n = stationarm::media::default_contexts().max(2);
    println!("\n5. frames at 640x480: the default walk end to end (540 frames) against the one-context render rate");
    println!(
        "   preset    render-only 1 ctx   walk 1 ctx        walk {n} renderers   rendered/written   ({n} renderers: worker processes, LP_NUM_THREADS={} each, on llvmpipe; threads on a GPU)",
        (cores / n).max(1)
    );
    let presets: &[(&str, Quality)] = if quick {
        &[("default", Quality::Default)]
    } else {
        &[
            ("draft", Quality::Draft),
            ("default", Quality::Default),
            ("high", Quality::High),
        ]
    };
    let mut default_ratios = Vec::new();
    let mut how = Vec::new();
    for (name, _) in presets {
        let rounds = if *name == "default" && !quick { 3 } else { 1 };
        let f = measure_preset(name, n, rounds)?;
        if *name == "default" {
            default_ratios = f.ratios;
        }
        if how.is_empty() {
            how = f.how;
        }
        println!(
            "   {name:<9} {:>10.1} frames/s  {:>8.1} frames/s  {:>8.1} frames/s  {:>7}/{}{}",
            median(f.render),
            median(f.one),
            median(f.many),
            f.counts.0,
            f.counts.1,
            if rounds > 1 {
                format!("   (medians of {rounds} rounds)")
            } else {
                String::new()
            }
        );
    }
    for h in how {
        println!("   rendered by: {h}");
    }
    if !default_ratios.is_empty() {
        print_goal(n, default_ratios);
    }
    Ok(())
}

/// The goal's line: the default preset's walk with `n` renderers over its render rate, the
/// median of the rounds' `ratios` (each round's listed when there were several).
fn print_goal(n: usize, ratios: Vec<f64>) {
    if ratios.len() > 1 {
        println!(
            "   default preset, walk with {n} renderers / render rate, per round: {}",
            ratios
                .iter()
                .map(|r| format!("{r:.2}x"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    goal(
        &format!("walk with {n} renderers / one-context render rate (default preset)"),
        median(ratios),
        1.3,
        true,
        "x",
    );
}
