//! A sharded sweep merges into the one-process sweep byte for byte: 12 runs as a 4-task job
//! array on a real single-node Slurm cluster started here (the shipped `deploy/slurm` scripts,
//! merge queued `afterok`), and the same through `walk sweep --shard` + `walk merge` alone.
//!
//! The cluster (`slurm_cluster`) is throw-away and killed when the test ends, however it ends.
//! Slurm and MUNGE not installed, not root, or daemons that do not come up are a missing
//! prerequisite (`support::prerequisite_missing`: a failure under CI, with the daemons' log
//! lines; a recorded skip elsewhere).

mod slurm_cluster;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use slurm_cluster::{command, output, tail, Cluster};

use crate::support;

const WALK: &str = env!("CARGO_BIN_EXE_walk");
const RUNS: usize = 12;
const SHARDS: usize = 4;
const SEED: &str = "2026";
/// Longest wait for the array and the merge.
const JOB_TIMEOUT: Duration = Duration::from_secs(600);

/// The two tests run one at a time, so the timings they print are not of two sweeps sharing
/// the cores (the other tests of the binary still run beside them).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// A line on the real stderr, seen also when libtest captures the test's output.
fn say(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// The shipped default scenario.
fn scenario() -> PathBuf {
    support::root().join("scenarios/default.toml")
}

/// `walk sweep` of the whole sweep in one process (threads: one per core).
fn one_process_sweep(runs: usize, out: &Path) -> Duration {
    let t = Instant::now();
    output(
        command(WALK)
            .arg("sweep")
            .arg("--scenario")
            .arg(scenario())
            .args(["--runs", &runs.to_string(), "--seed", SEED])
            .arg("-o")
            .arg(out),
    )
    .unwrap();
    t.elapsed()
}

fn lines(path: &Path) -> usize {
    fs::read_to_string(path).unwrap().lines().count()
}

/// The lines of a file, sorted.
fn sorted_lines(path: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(str::to_string)
        .collect();
    v.sort();
    v
}

/// PATH with the folder of `program` first (Slurm's clients for submit.sh).
fn path_with(program: &Path) -> std::ffi::OsString {
    let dir = program.parent().unwrap_or(Path::new("/usr/bin"));
    let rest = std::env::var_os("PATH").unwrap_or_default();
    std::env::join_paths(std::iter::once(dir.to_path_buf()).chain(std::env::split_paths(&rest)))
        .unwrap()
}

/// A cluster up in `root`, or `None` after reporting why there is none.
fn cluster_in(root: &Path) -> Option<Cluster> {
    let bin = match slurm_cluster::programs() {
        Ok(bin) => bin,
        Err(why) => {
            support::prerequisite_missing(&why);
            return None;
        }
    };
    let t = Instant::now();
    match Cluster::start(root, bin) {
        Ok(cluster) => {
            say(&format!(
                "slurm_cluster: node {} idle {:.1} s after start",
                cluster.node,
                t.elapsed().as_secs_f64()
            ));
            Some(cluster)
        }
        Err(why) => {
            support::prerequisite_missing(&format!("the Slurm cluster did not come up: {why}"));
            None
        }
    }
}

/// Submits the sweep into `sweep` through the shipped `submit.sh`, from `work`, as a user
/// would; the array's and the merge's job ids.
fn submit(cluster: &mut Cluster, work: &Path, sweep: &Path) -> (String, String) {
    let mut submit = command(support::root().join("deploy/slurm/submit.sh"));
    submit
        .current_dir(work)
        .env("SLURM_CONF", &cluster.conf)
        .env("PATH", path_with(cluster.program("sbatch")))
        .env("WALK", WALK)
        .env("SCENARIO", scenario())
        .env("RUNS", RUNS.to_string())
        .env("SEED", SEED)
        .env("OUT", sweep)
        .env("SHARDS", SHARDS.to_string())
        .env("CPUS_PER_TASK", "1");
    let printed = output(&mut submit).unwrap();
    let id = |key: &str| {
        printed
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("submit.sh printed no {key}: {printed}"))
            .to_string()
    };
    let (array, merge) = (id("array_job="), id("merge_job="));
    cluster.jobs = vec![array.clone(), merge.clone()];
    (array, merge)
}

/// The last lines of every job log of the sweep in `sweep`, for a report.
fn job_logs(sweep: &Path) -> String {
    let mut names: Vec<PathBuf> = fs::read_dir(sweep.join("logs"))
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    names.sort();
    names
        .iter()
        .map(|p| tail(p, 15))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Waits for the merge job to complete, failing the test with the logs when it does not (or
/// when a daemon dies) within [`JOB_TIMEOUT`] of `since`.
fn wait_for_merge(
    cluster: &mut Cluster,
    (array, merge): (&str, &str),
    sweep: &Path,
    since: Instant,
) {
    loop {
        let states = cluster
            .job_states(merge)
            .unwrap_or_else(|e| panic!("merge job {merge}: {e}\njob logs:\n{}", job_logs(sweep)));
        match states.first().map(String::as_str) {
            Some("COMPLETED") => return,
            Some("PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING") => {}
            other => panic!(
                "merge job {merge} is {other:?}; array {array}: {:?}\njob logs:\n{}\n{}",
                cluster.job_states(array),
                job_logs(sweep),
                cluster.logs()
            ),
        }
        if let Some(gone) = cluster.exited() {
            panic!("{gone} during the sweep; logs:\n{}", cluster.logs());
        }
        assert!(
            since.elapsed() < JOB_TIMEOUT,
            "sweep not merged within {} s; job logs:\n{}\n{}",
            JOB_TIMEOUT.as_secs(),
            job_logs(sweep),
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// The merged sweep in `merged` and the one-process sweep in `one` have the same summary, byte
/// for byte, and the same runs (`runs.jsonl` holds them in the order they finished).
fn same_sweep(merged: &Path, one: &Path) {
    let read = |p: PathBuf| fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert!(
        read(merged.join("summary.json")) == read(one.join("summary.json")),
        "merged summary.json differs from the one-process sweep's:\n{}\n{}",
        String::from_utf8_lossy(&read(merged.join("summary.json"))),
        String::from_utf8_lossy(&read(one.join("summary.json")))
    );
    assert_eq!(
        sorted_lines(&merged.join("runs.jsonl")),
        sorted_lines(&one.join("runs.jsonl"))
    );
}

#[test]
fn slurm_array_sweep_merges_into_the_one_process_sweep_byte_for_byte() {
    let _serial = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let Some(mut cluster) = cluster_in(tmp.path()) else {
        return;
    };
    let sweep = tmp.path().join("work/sweep");
    let t = Instant::now();
    let (array, merge) = submit(&mut cluster, &tmp.path().join("work"), &sweep);
    wait_for_merge(&mut cluster, (&array, &merge), &sweep, t);
    let slurm_time = t.elapsed();
    let states = cluster.job_states(&array).unwrap();
    assert_eq!(
        states,
        vec!["COMPLETED".to_string(); SHARDS],
        "array {array}"
    );
    for i in 0..SHARDS {
        let shard = sweep.join(format!("shard-{i}/runs.jsonl"));
        assert_eq!(lines(&shard), RUNS / SHARDS, "{}", shard.display());
    }
    let one = tmp.path().join("one");
    let one_time = one_process_sweep(RUNS, &one);
    say(&format!(
        "slurm_cluster: {RUNS} runs as {SHARDS} array tasks + merge: {:.1} s from submission; \
         in one process: {:.1} s",
        slurm_time.as_secs_f64(),
        one_time.as_secs_f64()
    ));
    let merged = sweep.join("merged");
    assert_eq!(lines(&merged.join("runs.jsonl")), RUNS);
    same_sweep(&merged, &one);
}

#[test]
fn cli_shards_merge_into_the_one_process_sweep_byte_for_byte() {
    let _serial = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let runs = 8;
    let tmp = tempfile::tempdir().unwrap();
    let mut dirs = Vec::new();
    for i in 0..SHARDS {
        let dir = tmp.path().join(format!("shard-{i}"));
        output(
            command(WALK)
                .arg("sweep")
                .arg("--scenario")
                .arg(scenario())
                .args(["--runs", &runs.to_string(), "--seed", SEED])
                .args(["--threads", "1", "--shard", &format!("{i}/{SHARDS}")])
                .arg("-o")
                .arg(&dir),
        )
        .unwrap();
        dirs.push(dir);
    }
    let merged = tmp.path().join("merged");
    output(
        command(WALK)
            .arg("merge")
            .args(&dirs)
            .arg("-o")
            .arg(&merged),
    )
    .unwrap();
    let one = tmp.path().join("one");
    one_process_sweep(runs, &one);
    same_sweep(&merged, &one);
}
