//! IK: median time per 6-D solve, success rate and worst residual over random reachable poses
//! from random starts, on the chain read from the model (both feet as base); and the same from
//! starts near the answer, as the planner mostly calls it.

use std::time::Instant;

use anyhow::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stationarm::kinematics::{pose_error, Chain, IkOptions, IkSolver};
use stationarm::model::Foot;
use stationarm::sim::Sim;

use crate::{goal, median, model};

fn sample(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| rng.gen_range(j.limits.0.max(-3.1)..j.limits.1.min(3.1)))
        .collect()
}

/// Where a solve starts: anywhere within limits, or within `±spread` rad of the answer per
/// joint (as a planner tracking a line or refining a pose calls it).
#[derive(Clone, Copy)]
enum Start {
    Random,
    Near(f64),
}

/// `(median µs, success fraction, worst residual)` of `n` solves.
fn measure(chain: &Chain, solver: &IkSolver, n: usize, seed: u64, from: Start) -> (f64, f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut times, mut ok, mut worst) = (Vec::with_capacity(n), 0usize, 0.0f64);
    for _ in 0..n {
        let q = sample(chain, &mut rng);
        let start = match from {
            Start::Random => sample(chain, &mut rng),
            Start::Near(spread) => q
                .iter()
                .map(|v| v + rng.gen_range(-spread..spread))
                .collect(),
        };
        let Ok(target) = chain.fk(&q) else { continue };
        let t = Instant::now();
        let sol = solver.solve(chain, &target, &start);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        if let Ok(sol) = sol {
            if let Ok(tip) = chain.fk(&sol.q) {
                let e = pose_error(&tip, &target);
                let r = e.fixed_rows::<3>(0).norm().max(e.fixed_rows::<3>(3).norm());
                if r <= 1e-9 && chain.within_limits(&sol.q, 1e-12) {
                    ok += 1;
                }
                worst = worst.max(r);
            }
        }
    }
    (median(times), ok as f64 / n as f64, worst)
}

/// Prints the IK figures.
pub fn report(quick: bool) -> Result<()> {
    let sim = Sim::load(&model())?;
    let n = if quick { 2000 } else { 10_000 };
    println!("\n2. IK: {n} random reachable poses from random starts, per foot as base");
    let numeric = IkSolver::new(IkOptions {
        closed_form: false,
        ..IkOptions::default()
    });
    let mut medians = Vec::new();
    let mut rates = Vec::new();
    let mut worsts = Vec::new();
    for base in Foot::BOTH {
        let chain = sim.arm().chain(base);
        let (m, r, w) = measure(chain, &IkSolver::default(), n, 3, Start::Random);
        let (nm, nr, _) = measure(chain, &numeric, n / 10, 3, Start::Random);
        let (near, near_ok, _) = measure(chain, &IkSolver::default(), n, 4, Start::Near(0.1));
        println!(
            "   foot {base}: median {m:>7.1} us, {:.2} % within 1e-9, worst {w:.1e}  (numeric only: {nm:.0} us, {:.2} %)",
            r * 100.0,
            nr * 100.0
        );
        println!(
            "           from a start within 0.1 rad of the answer per joint: median {near:>5.1} us, {:.2} % within 1e-9",
            near_ok * 100.0
        );
        medians.push(m);
        rates.push(r);
        worsts.push(w);
    }
    goal(
        "IK median per 6-D solve",
        medians.iter().cloned().fold(0.0, f64::max),
        20.0,
        false,
        " us",
    );
    goal(
        "IK solved within 1e-9",
        rates.iter().cloned().fold(1.0, f64::min) * 100.0,
        99.99,
        true,
        " %",
    );
    goal(
        "IK worst residual",
        worsts.iter().cloned().fold(0.0, f64::max),
        1e-9,
        false,
        "",
    );
    Ok(())
}
