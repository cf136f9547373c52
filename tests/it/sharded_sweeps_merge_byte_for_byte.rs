//! A sharded sweep merges into the one-process sweep byte for byte: 40 runs as a 4-task job
//! array on a real single-node Slurm cluster started here (the shipped `deploy/slurm` scripts,
//! merge queued `afterok`), and the same through `walk sweep --shard` + `walk merge` alone.
//!
//! The cluster is throw-away: munged, slurmctld and slurmd run as children of the test (no
//! systemd), on their own socket and ports, with every file in a temporary folder, and are
//! killed when the test ends, however it ends. Slurm is installed from Debian packages when it
//! is missing and the test runs as root. Where it cannot be installed or its daemons do not
//! come up, the test prints `SKIPPED: <why>` (with the daemons' log lines) and returns; set
//! `STATIONARM_REQUIRE_SLURM=1` to make that a failure.

use std::ffi::OsStr;
use std::fs;
use std::io::{Read, Write};
use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

const WALK: &str = env!("CARGO_BIN_EXE_walk");
const RUNS: usize = 40;
const SHARDS: usize = 4;
const SEED: &str = "2026";
/// Longest wait for the array and the merge.
const JOB_TIMEOUT: Duration = Duration::from_secs(600);

/// The two tests run one at a time, so the timings printed are not of shared cores.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A line on the real stderr, seen also when libtest captures the test's output.
fn say(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// Skips the test with its reason, or fails it under `STATIONARM_REQUIRE_SLURM`.
fn skip(reason: &str) {
    if std::env::var_os("STATIONARM_REQUIRE_SLURM").is_some() {
        panic!("STATIONARM_REQUIRE_SLURM is set, but: {reason}");
    }
    say(&format!("SKIPPED: {reason}"));
}

/// `program`, without the scheduler variables of whatever runs the tests (a sweep inside a
/// Slurm job or a Kubernetes pod would otherwise take its shard from them).
fn command(program: impl AsRef<OsStr>) -> Command {
    let mut c = Command::new(program);
    for (key, _) in std::env::vars_os() {
        let key = key.to_string_lossy();
        if [
            "SLURM_",
            "SBATCH_",
            "SQUEUE_",
            "SINFO_",
            "SCONTROL_",
            "SCANCEL_",
        ]
        .iter()
        .any(|p| key.starts_with(p))
            || key == "JOB_COMPLETION_INDEX"
        {
            c.env_remove(&*key);
        }
    }
    c.stdin(Stdio::null());
    c
}

/// Runs `c`; its stdout, or why it failed (stderr included).
fn output(c: &mut Command) -> Result<String, String> {
    let out = c.output().map_err(|e| format!("{c:?}: {e}"))?;
    let text = |b: &[u8]| String::from_utf8_lossy(b).trim().to_string();
    if out.status.success() {
        Ok(text(&out.stdout))
    } else {
        Err(format!(
            "{c:?}: {}; stdout: {}; stderr: {}",
            out.status,
            text(&out.stdout),
            text(&out.stderr)
        ))
    }
}

/// A program on PATH or in the sbin folders (not always on a root PATH in containers).
fn find(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/usr/bin", "/sbin", "/bin"].map(PathBuf::from))
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

const PROGRAMS: [&str; 8] = [
    "munged",
    "slurmctld",
    "slurmd",
    "sbatch",
    "squeue",
    "sinfo",
    "scontrol",
    "scancel",
];

/// The Slurm and MUNGE programs, installed from Debian packages if missing. Root only: the
/// cluster runs its daemons as root (`SlurmUser=root`; slurmd starts jobs as their user).
fn slurm_programs() -> Result<Vec<PathBuf>, String> {
    let missing: Vec<&str> = PROGRAMS.into_iter().filter(|p| find(p).is_none()).collect();
    let uid = output(command("id").arg("-u")).unwrap_or_else(|e| e);
    if uid != "0" {
        let install = if missing.is_empty() {
            String::new()
        } else {
            format!(
                ", nor install {}: apt-get install slurm-wlm munge",
                missing.join(", ")
            )
        };
        return Err(format!(
            "not root (uid {uid}): cannot run slurmctld and slurmd as root{install}"
        ));
    }
    if !missing.is_empty() {
        say(&format!(
            "slurm_cluster: installing slurm-wlm munge ({} missing)",
            missing.join(", ")
        ));
        let t = Instant::now();
        output(command("apt-get").args(["update", "-q"]))?;
        output(
            command("apt-get")
                .args(["install", "-y", "-q", "--no-install-recommends"])
                .args(["slurm-wlm", "munge"])
                .env("DEBIAN_FRONTEND", "noninteractive"),
        )?;
        say(&format!(
            "slurm_cluster: installed in {:.0} s",
            t.elapsed().as_secs_f64()
        ));
    }
    PROGRAMS
        .into_iter()
        .map(|p| {
            find(p).ok_or(format!(
                "{p} is still missing after installing slurm-wlm munge"
            ))
        })
        .collect()
}

/// The last `n` lines of a file, indented, or a note that it is missing.
fn tail(path: &Path, n: usize) -> String {
    match fs::read_to_string(path) {
        Ok(text) => {
            let lines: Vec<&str> = text.lines().collect();
            let from = lines.len().saturating_sub(n);
            let body: Vec<String> = lines[from..].iter().map(|l| format!("    {l}")).collect();
            format!("  {}:\n{}", path.display(), body.join("\n"))
        }
        Err(e) => format!("  {}: {e}", path.display()),
    }
}

/// A throw-away cluster: one node, this host, its daemons killed on drop.
struct Cluster {
    root: PathBuf,
    conf: PathBuf,
    node: String,
    bin: Vec<PathBuf>,
    /// munged, slurmctld, slurmd, in start order.
    daemons: Vec<(&'static str, Child)>,
    /// Jobs submitted, cancelled on drop if still there.
    jobs: Vec<String>,
}

impl Cluster {
    /// One of [`PROGRAMS`].
    fn program(&self, name: &str) -> &Path {
        let i = PROGRAMS
            .iter()
            .position(|p| *p == name)
            .expect("known program");
        &self.bin[i]
    }

    /// A Slurm command of this cluster (`SLURM_CONF` set).
    fn slurm(&self, name: &str) -> Command {
        let mut c = command(self.program(name));
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn log(&self, name: &str) -> PathBuf {
        self.root.join("log").join(name)
    }

    /// The daemons' log lines, for a report.
    fn logs(&self) -> String {
        // Their stderr (in the foreground they log there what goes to their log files too).
        ["munged.out", "slurmctld.out", "slurmd.out"]
            .iter()
            .map(|f| tail(&self.log(f), 25))
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Starts a daemon, its stdout and stderr into log/<name>.out.
    fn spawn(&mut self, name: &'static str, mut c: Command) -> Result<(), String> {
        let out = fs::File::create(self.log(&format!("{name}.out"))).map_err(|e| e.to_string())?;
        let err = out.try_clone().map_err(|e| e.to_string())?;
        let child = c
            .stdout(out)
            .stderr(err)
            .spawn()
            .map_err(|e| format!("{name} did not start: {e}"))?;
        self.daemons.push((name, child));
        Ok(())
    }

    /// A daemon that already exited, with its status.
    fn exited(&mut self) -> Option<String> {
        self.daemons.iter_mut().find_map(|(name, child)| {
            child
                .try_wait()
                .ok()
                .flatten()
                .map(|s| format!("{name} exited ({s})"))
        })
    }

    /// Polls `ready` every 200 ms for up to `limit`; an exited daemon or the time limit is an
    /// error that carries the daemons' logs.
    fn wait_for(
        &mut self,
        what: &str,
        limit: Duration,
        mut ready: impl FnMut(&Self) -> bool,
    ) -> Result<(), String> {
        let t = Instant::now();
        loop {
            if ready(self) {
                return Ok(());
            }
            if let Some(gone) = self.exited() {
                return Err(format!("{gone} before {what}; logs:\n{}", self.logs()));
            }
            if t.elapsed() > limit {
                return Err(format!(
                    "no {what} within {} s; logs:\n{}",
                    limit.as_secs(),
                    self.logs()
                ));
            }
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// Writes the configuration and starts munged, slurmctld and slurmd; waits until the node
    /// is idle. An error is why the cluster did not come up.
    fn start(root: &Path, bin: Vec<PathBuf>) -> Result<Cluster, String> {
        let io = |e: std::io::Error| e.to_string();
        // munged wants every folder above its socket searchable by all.
        fs::set_permissions(root, fs::Permissions::from_mode(0o755)).map_err(io)?;
        for d in ["munge", "state", "spool", "log", "work"] {
            fs::create_dir(root.join(d)).map_err(io)?;
        }
        let mut cluster = Cluster {
            root: root.to_path_buf(),
            conf: root.join("slurm.conf"),
            node: String::new(),
            bin,
            daemons: Vec::new(),
            jobs: Vec::new(),
        };

        // MUNGE, with a fresh key, on its own socket.
        let munge = root.join("munge");
        let mut key = [0u8; 128];
        fs::File::open("/dev/urandom")
            .and_then(|mut f| f.read_exact(&mut key))
            .map_err(io)?;
        fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(0o600)
            .open(munge.join("munge.key"))
            .and_then(|mut f| f.write_all(&key))
            .map_err(io)?;
        let socket = munge.join("munge.socket");
        let mut c = command(cluster.program("munged"));
        c.arg("--foreground")
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", munge.join("munge.key").display()))
            .arg(format!("--pid-file={}", munge.join("munged.pid").display()))
            .arg(format!(
                "--seed-file={}",
                munge.join("munged.seed").display()
            ))
            .arg(format!(
                "--log-file={}",
                cluster.log("munged.log").display()
            ));
        cluster.spawn("munged", c)?;
        cluster.wait_for("munge socket", Duration::from_secs(20), |_| socket.exists())?;

        // The node as slurmd sees this machine (name, CPUs, sockets, cores, memory).
        let hardware = output(cluster.slurm("slurmd").arg("-C"))?;
        let node_line = hardware
            .lines()
            .find(|l| l.starts_with("NodeName="))
            .ok_or(format!("slurmd -C printed no NodeName line: {hardware}"))?
            .to_string();
        cluster.node = node_line["NodeName=".len()..]
            .split_whitespace()
            .next()
            .unwrap_or_default()
            .to_string();
        let [ctld_port, slurmd_port] = free_ports();
        let path = |p: &str| root.join(p).display().to_string();
        let conf = format!(
            "# Throw-away single-node cluster of the stationarm tests.\n\
             ClusterName=stationarm-test\n\
             SlurmctldHost={node}(127.0.0.1)\n\
             SlurmctldPort={ctld_port}\n\
             SlurmdPort={slurmd_port}\n\
             SlurmUser=root\n\
             SlurmdUser=root\n\
             AuthType=auth/munge\n\
             CredType=cred/munge\n\
             AuthInfo=socket={socket}\n\
             StateSaveLocation={state}\n\
             SlurmdSpoolDir={spool}\n\
             SlurmctldPidFile={ctld_pid}\n\
             SlurmdPidFile={slurmd_pid}\n\
             SlurmctldLogFile={ctld_log}\n\
             SlurmdLogFile={slurmd_log}\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             JobAcctGatherType=jobacct_gather/none\n\
             AccountingStorageType=accounting_storage/none\n\
             JobCompType=jobcomp/none\n\
             SwitchType=switch/none\n\
             MpiDefault=none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_CPU\n\
             ReturnToService=2\n\
             MailProg=/bin/true\n\
             {node_line} NodeAddr=127.0.0.1 State=UNKNOWN\n\
             PartitionName=test Nodes={node} Default=YES MaxTime=INFINITE State=UP\n",
            node = cluster.node,
            socket = socket.display(),
            state = path("state"),
            spool = path("spool"),
            ctld_pid = path("slurmctld.pid"),
            slurmd_pid = path("slurmd.pid"),
            ctld_log = cluster.log("slurmctld.log").display(),
            slurmd_log = cluster.log("slurmd.log").display(),
        );
        fs::write(&cluster.conf, conf).map_err(io)?;

        let mut c = cluster.slurm("slurmctld");
        c.arg("-D");
        cluster.spawn("slurmctld", c)?;
        cluster.wait_for("slurmctld answering", Duration::from_secs(30), |cl| {
            output(cl.slurm("scontrol").arg("ping")).is_ok_and(|t| t.contains("is UP"))
        })?;
        let mut c = cluster.slurm("slurmd");
        c.args(["-D", "-N", &cluster.node.clone()]);
        cluster.spawn("slurmd", c)?;
        let node = cluster.node.clone();
        cluster.wait_for("idle node", Duration::from_secs(60), |cl| {
            output(cl.slurm("sinfo").args(["-h", "-n", &node, "-o", "%T"]))
                .is_ok_and(|t| t == "idle")
        })?;
        Ok(cluster)
    }

    /// `JobState` of every task of a job (`scontrol -o show job`).
    fn job_states(&self, id: &str) -> Result<Vec<String>, String> {
        let text = output(self.slurm("scontrol").args(["-o", "show", "job", id]))?;
        Ok(text
            .lines()
            .filter_map(|l| {
                l.split_whitespace()
                    .find_map(|f| f.strip_prefix("JobState="))
                    .map(str::to_string)
            })
            .collect())
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // Cancel what is left, so no job step outlives slurmd, then kill the daemons.
        if !self.jobs.is_empty() && self.exited().is_none() {
            let _ = self.slurm("scancel").args(&self.jobs).output();
            let t = Instant::now();
            while t.elapsed() < Duration::from_secs(20)
                && output(self.slurm("squeue").arg("-h")).is_ok_and(|t| !t.is_empty())
            {
                std::thread::sleep(Duration::from_millis(200));
            }
        }
        // SIGTERM first (slurmctld then reaps its slurmscriptd, munged removes its socket),
        // SIGKILL after 5 s; only a child not yet reaped is signalled (its pid is still its).
        for (_, child) in self.daemons.iter_mut().rev() {
            if !matches!(child.try_wait(), Ok(None)) {
                continue;
            }
            let _ = command("kill")
                .args(["-TERM", &child.id().to_string()])
                .output();
            let t = Instant::now();
            while t.elapsed() < Duration::from_secs(5) && matches!(child.try_wait(), Ok(None)) {
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// Two TCP ports free now.
fn free_ports() -> [u16; 2] {
    let a = std::net::TcpListener::bind("0.0.0.0:0").expect("a free port");
    let b = std::net::TcpListener::bind("0.0.0.0:0").expect("a free port");
    [a, b].map(|l| l.local_addr().expect("bound").port())
}

/// `walk sweep` of the whole sweep in one process (threads: one per core).
fn one_process_sweep(runs: usize, out: &Path) -> Duration {
    let t = Instant::now();
    output(
        command(WALK)
            .arg("sweep")
            .arg("--scenario")
            .arg(repo().join("scenarios/default.toml"))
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

#[test]
fn slurm_array_sweep_merges_into_the_one_process_sweep_byte_for_byte() {
    let _serial = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let bin = match slurm_programs() {
        Ok(bin) => bin,
        Err(why) => return skip(&why),
    };
    let tmp = tempfile::tempdir().unwrap();
    let t = Instant::now();
    let mut cluster = match Cluster::start(tmp.path(), bin) {
        Ok(c) => c,
        Err(why) => return skip(&format!("the Slurm cluster did not come up: {why}")),
    };
    say(&format!(
        "slurm_cluster: node {} idle {:.1} s after start",
        cluster.node,
        t.elapsed().as_secs_f64()
    ));

    // Submit through the shipped script, as a user would.
    let work = tmp.path().join("work");
    let sweep = work.join("sweep");
    let t = Instant::now();
    let mut submit = command(repo().join("deploy/slurm/submit.sh"));
    submit
        .current_dir(&work)
        .env("SLURM_CONF", &cluster.conf)
        .env("PATH", path_with(cluster.program("sbatch")))
        .env("WALK", WALK)
        .env("SCENARIO", repo().join("scenarios/default.toml"))
        .env("RUNS", RUNS.to_string())
        .env("SEED", SEED)
        .env("OUT", &sweep)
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

    let job_logs = || {
        let mut names: Vec<PathBuf> = fs::read_dir(sweep.join("logs"))
            .map(|d| d.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        names.sort();
        names
            .iter()
            .map(|p| tail(p, 15))
            .collect::<Vec<_>>()
            .join("\n")
    };
    loop {
        let states = cluster
            .job_states(&merge)
            .unwrap_or_else(|e| panic!("merge job {merge}: {e}\njob logs:\n{}", job_logs()));
        match states.first().map(String::as_str) {
            Some("COMPLETED") => break,
            Some("PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING") => {}
            other => panic!(
                "merge job {merge} is {other:?}; array {array}: {:?}\njob logs:\n{}\n{}",
                cluster.job_states(&array),
                job_logs(),
                cluster.logs()
            ),
        }
        if let Some(gone) = cluster.exited() {
            panic!("{gone} during the sweep; logs:\n{}", cluster.logs());
        }
        assert!(
            t.elapsed() < JOB_TIMEOUT,
            "sweep not merged within {} s; job logs:\n{}\n{}",
            JOB_TIMEOUT.as_secs(),
            job_logs(),
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(200));
    }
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
    let read = |p: PathBuf| fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert!(
        read(merged.join("summary.json")) == read(one.join("summary.json")),
        "merged summary.json differs from the one-process sweep's:\n{}\n{}",
        String::from_utf8_lossy(&read(merged.join("summary.json"))),
        String::from_utf8_lossy(&read(one.join("summary.json")))
    );
    // runs.jsonl holds the runs in the order they finished: the same lines, in any order.
    assert_eq!(
        sorted_lines(&merged.join("runs.jsonl")),
        sorted_lines(&one.join("runs.jsonl"))
    );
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
                .arg(repo().join("scenarios/default.toml"))
                .args([
                    "--runs",
                    &runs.to_string(),
                    "--seed",
                    SEED,
                    "--threads",
                    "1",
                ])
                .args(["--shard", &format!("{i}/{SHARDS}")])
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
    let (a, b) = (merged.join("summary.json"), one.join("summary.json"));
    assert!(
        fs::read(&a).unwrap() == fs::read(&b).unwrap(),
        "{} differs from {}",
        a.display(),
        b.display()
    );
    assert_eq!(
        sorted_lines(&merged.join("runs.jsonl")),
        sorted_lines(&one.join("runs.jsonl"))
    );
}
