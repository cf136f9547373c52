//! `bench`: the figures a user of this machine cares about, measured now (run it with
//! `cargo xtask bench`). Timings are wall-clock and noisy on shared machines: compare the
//! ratios within one run.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::frames::WriteMode;
use stationarm::kinematics::{stationarm_chain, IkSolver};
use stationarm::render::{write_png, Quality, RenderSettings, Renderer};
use stationarm::sim::{Foot, Sim};
use stationarm::walk::{run_walk, Goal, WalkConfig};

fn model() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/stationarm.xml"
    ))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn settings(quality: Quality, compression: png::Compression) -> RenderSettings {
    RenderSettings {
        width: 640,
        height: 480,
        camera: "overview".into(),
        compression,
        quality: Some(quality),
    }
}

fn main() -> Result<()> {
    println!(
        "stationarm benchmark (wall-clock; {} cores)",
        std::thread::available_parallelism()?.get()
    );

    // 1. Physics without rendering: the default walk, planning included.
    let mut rtf = Vec::new();
    for _ in 0..3 {
        let report = run_walk(&WalkConfig::new(model()))?;
        rtf.push(report.sim_time_s / report.wall_time_s);
    }
    println!(
        "\n1. default walk, --no-render: {:.0}x real time (median of 3, planning included)",
        median(rtf)
    );

    // 2. Rendering per quality preset, and PNG size, at 640x480.
    println!("\n2. rendering at 640x480 (60 frames each, arm moving through the first step)");
    println!("   preset    render ms/frame  frames/s  PNG KB/frame (fast)");
    // `before`: the first release's fixed setting (4x multisampling, no shadows).
    for quality in [
        None,
        Some(Quality::Draft),
        Some(Quality::Default),
        Some(Quality::High),
    ] {
        let mut sim = Sim::load(&model())?;
        sim.reset_home(Foot::A, 0)?;
        let mut s = settings(quality.unwrap_or_default(), png::Compression::Fast);
        if quality.is_none() {
            sim.set_visual_quality(4, 0);
            s.quality = None;
        }
        let mut renderer = Renderer::new(&mut sim, &s)?;
        let mut times = Vec::new();
        let mut bytes = 0usize;
        let dir = tempfile::tempdir()?;
        for k in 0..60 {
            let mut q = sim.joint_positions();
            q[0] += 0.02 * k as f64;
            q[3] -= 0.01 * k as f64;
            sim.set_command(&q);
            for _ in 0..20 {
                sim.step()?;
            }
            let t = Instant::now();
            let rgb = renderer.render_rgb(&mut sim)?.to_vec();
            times.push(t.elapsed().as_secs_f64() * 1000.0);
            let path = dir.path().join("f.png");
            write_png(&path, &rgb, 640, 480, png::Compression::Fast)?;
            bytes += std::fs::metadata(&path)?.len() as usize;
        }
        let ms = median(times);
        let name = quality.map_or("before", Quality::name);
        println!(
            "   {:<9} {:>15.1}  {:>8.1}  {:>19.0}",
            name,
            ms,
            1000.0 / ms,
            bytes as f64 / 60.0 / 1024.0
        );
    }

    // 3. PNG compression: time and size per frame, one rendered frame encoded 20 times.
    println!("\n3. PNG compression of a 640x480 frame (default preset)");
    println!("   level      ms/frame  KB/frame");
    let mut sim = Sim::load(&model())?;
    sim.reset_home(Foot::A, 0)?;
    let mut renderer = Renderer::new(
        &mut sim,
        &settings(Quality::Default, png::Compression::Fast),
    )?;
    let rgb = renderer.render_rgb(&mut sim)?.to_vec();
    drop(renderer);
    let dir = tempfile::tempdir()?;
    for (name, level) in [
        ("none", png::Compression::NoCompression),
        ("fast", png::Compression::Fast),
        ("balanced", png::Compression::Balanced),
        ("best", png::Compression::High),
    ] {
        let path = dir.path().join(format!("{name}.png"));
        let mut times = Vec::new();
        for _ in 0..20 {
            let t = Instant::now();
            write_png(&path, &rgb, 640, 480, level)?;
            times.push(t.elapsed().as_secs_f64() * 1000.0);
        }
        println!(
            "   {:<9} {:>9.1}  {:>8.0}",
            name,
            median(times),
            std::fs::metadata(&path)?.len() as f64 / 1024.0
        );
    }

    // 4. Pipelined writer against one-frame-at-a-time, same walk (s0 -> s1), same run, at the
    //    default (fast) PNG level and at zlib's default level, where encoding costs more.
    println!("\n4. frames pipeline: walk s0 -> s1 at 640x480, 30 fps, default preset");
    for (level_name, level) in [
        ("fast", png::Compression::Fast),
        ("balanced", png::Compression::Balanced),
    ] {
        let mut walls = Vec::new();
        for (name, mode) in [
            ("sequential", WriteMode::Sequential),
            ("pipelined", WriteMode::default()),
        ] {
            let out = tempfile::tempdir()?;
            let mut cfg = WalkConfig::new(model());
            cfg.goal = Goal::Route(vec!["s1".into()]);
            cfg.out_dir = Some(out.path().join("run"));
            cfg.render = Some((settings(Quality::Default, level), 30.0));
            cfg.write_mode = mode;
            cfg.plots = false;
            let t = Instant::now();
            let report = run_walk(&cfg)?;
            let wall = t.elapsed().as_secs_f64();
            println!(
                "   {level_name:<9} PNG, {name:<10} {} frames in {wall:.2} s: {:.1} frames/s",
                report.frames,
                report.frames as f64 / wall
            );
            walls.push(wall);
        }
        println!(
            "   {level_name:<9} PNG, pipelined / sequential speed-up: {:.2}x",
            walls[0] / walls[1]
        );
    }

    // 5. IK solves per second.
    let chain = stationarm_chain();
    let solver = IkSolver::default();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut times = Vec::new();
    let t_all = Instant::now();
    for _ in 0..2000 {
        let q: Vec<f64> = chain
            .joints
            .iter()
            .map(|j| rng.gen_range(j.limits.0..j.limits.1))
            .collect();
        let start: Vec<f64> = chain
            .joints
            .iter()
            .map(|j| rng.gen_range(j.limits.0..j.limits.1))
            .collect();
        let target = chain.fk(&q);
        let t = Instant::now();
        let _ = solver.solve(&chain, &target, &start);
        times.push(t.elapsed().as_secs_f64() * 1e6);
    }
    let total = t_all.elapsed().as_secs_f64();
    println!(
        "\n5. IK (random pose, random start, 4 starts): {:.0} solves/s, median {:.0} us/solve",
        2000.0 / total,
        median(times)
    );
    Ok(())
}
