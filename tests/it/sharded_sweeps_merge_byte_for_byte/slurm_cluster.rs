//! A throw-away Slurm cluster: one node, this host. munged, slurmctld and slurmd run as
//! children of the test (no systemd), on their own socket and ports, with every file in a
//! temporary folder, and are killed when the cluster is dropped, however the test ends. Its
//! programs come from Debian's `slurm-wlm` and `munge`, which `cargo xtask test` provisions;
//! the daemons run as root.

use std::ffi::OsStr;
use std::fs;
use std::io::{Read, Write};
use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// `program`, without the scheduler variables of whatever runs the tests (a sweep inside a
/// Slurm job or a Kubernetes pod would otherwise take its shard from them).
pub fn command(program: impl AsRef<OsStr>) -> Command {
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
pub fn output(c: &mut Command) -> Result<String, String> {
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

/// The Slurm and MUNGE programs, in the order of [`PROGRAMS`]; `Err(why)` when one is missing
/// or this is not root (the cluster runs its daemons as root: `SlurmUser=root`; slurmd starts
/// jobs as their user).
pub fn programs() -> Result<Vec<PathBuf>, String> {
    let found: Vec<Option<PathBuf>> = PROGRAMS.iter().map(|p| find(p)).collect();
    let missing: Vec<&str> = PROGRAMS
        .iter()
        .zip(&found)
        .filter(|(_, f)| f.is_none())
        .map(|(p, _)| *p)
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "no {} (Debian's slurm-wlm and munge; `cargo xtask test` provisions them)",
            missing.join(", ")
        ));
    }
    let uid = output(command("id").arg("-u")).unwrap_or_else(|e| e);
    if uid != "0" {
        return Err(format!(
            "not root (uid {uid}): cannot run slurmctld and slurmd as root"
        ));
    }
    Ok(found.into_iter().flatten().collect())
}

/// The last `n` lines of a file, indented, or a note that it is missing.
pub fn tail(path: &Path, n: usize) -> String {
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
pub struct Cluster {
    root: PathBuf,
    /// Its `slurm.conf`.
    pub conf: PathBuf,
    /// The node's name.
    pub node: String,
    bin: Vec<PathBuf>,
    /// munged, slurmctld, slurmd, in start order.
    daemons: Vec<(&'static str, Child)>,
    /// Jobs submitted, cancelled on drop if still there.
    pub jobs: Vec<String>,
}

impl Cluster {
    /// One of [`PROGRAMS`].
    pub fn program(&self, name: &str) -> &Path {
        let i = PROGRAMS
            .iter()
            .position(|p| *p == name)
            .expect("known program");
        &self.bin[i]
    }

    /// A Slurm command of this cluster (`SLURM_CONF` set).
    pub fn slurm(&self, name: &str) -> Command {
        let mut c = command(self.program(name));
        c.env("SLURM_CONF", &self.conf);
        c
    }

    fn log(&self, name: &str) -> PathBuf {
        self.root.join("log").join(name)
    }

    /// The daemons' log lines, for a report.
    pub fn logs(&self) -> String {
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
    pub fn exited(&mut self) -> Option<String> {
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

    /// Writes the configuration and starts munged, slurmctld and slurmd in `root`; waits until
    /// the node is idle. An error is why the cluster did not come up.
    pub fn start(root: &Path, bin: Vec<PathBuf>) -> Result<Cluster, String> {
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
        let socket = cluster.start_munge()?;
        let node_line = cluster.read_node()?;
        let conf = cluster.conf_text(&socket, &node_line);
        fs::write(&cluster.conf, conf).map_err(io)?;
        cluster.start_slurm()?;
        Ok(cluster)
    }

    /// Starts munged with a fresh key on its own socket; the socket, once it is there.
    fn start_munge(&mut self) -> Result<PathBuf, String> {
        let munge = self.root.join("munge");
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
        let mut c = command(self.program("munged"));
        c.arg("--foreground")
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", munge.join("munge.key").display()))
            .arg(format!("--pid-file={}", munge.join("munged.pid").display()))
            .arg(format!(
                "--seed-file={}",
                munge.join("munged.seed").display()
            ))
            .arg(format!("--log-file={}", self.log("munged.log").display()));
        self.spawn("munged", c)?;
        self.wait_for("munge socket", Duration::from_secs(20), |_| socket.exists())?;
        Ok(socket)
    }

    /// The node as slurmd sees this machine (name, CPUs, sockets, cores, memory): its
    /// `NodeName=` line; sets the node's name.
    fn read_node(&mut self) -> Result<String, String> {
        let hardware = output(self.slurm("slurmd").arg("-C"))?;
        let node_line = hardware
            .lines()
            .find(|l| l.starts_with("NodeName="))
            .ok_or(format!("slurmd -C printed no NodeName line: {hardware}"))?
            .to_string();
        self.node = node_line["NodeName=".len()..]
            .split_whitespace()
            .next()
            .unwrap_or_default()
            .to_string();
        Ok(node_line)
    }

    /// `slurm.conf` of this cluster: MUNGE on `socket`, the node of `node_line`, two free ports,
    /// every file under the cluster's folder.
    fn conf_text(&self, socket: &Path, node_line: &str) -> String {
        let [ctld_port, slurmd_port] = free_ports();
        let path = |p: &str| self.root.join(p).display().to_string();
        format!(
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
            node = self.node,
            socket = socket.display(),
            state = path("state"),
            spool = path("spool"),
            ctld_pid = path("slurmctld.pid"),
            slurmd_pid = path("slurmd.pid"),
            ctld_log = self.log("slurmctld.log").display(),
            slurmd_log = self.log("slurmd.log").display(),
        )
    }

    /// Starts slurmctld, then slurmd once it answers; waits until the node is idle.
    fn start_slurm(&mut self) -> Result<(), String> {
        let mut c = self.slurm("slurmctld");
        c.arg("-D");
        self.spawn("slurmctld", c)?;
        self.wait_for("slurmctld answering", Duration::from_secs(30), |cl| {
            output(cl.slurm("scontrol").arg("ping")).is_ok_and(|t| t.contains("is UP"))
        })?;
        let node = self.node.clone();
        let mut c = self.slurm("slurmd");
        c.args(["-D", "-N", &node]);
        self.spawn("slurmd", c)?;
        self.wait_for("idle node", Duration::from_secs(60), |cl| {
            output(cl.slurm("sinfo").args(["-h", "-n", &node, "-o", "%T"]))
                .is_ok_and(|t| t == "idle")
        })
    }

    /// `JobState` of every task of a job (`scontrol -o show job`).
    pub fn job_states(&self, id: &str) -> Result<Vec<String>, String> {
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

/// An I/O error as the cluster's errors say it.
fn io(e: std::io::Error) -> String {
    e.to_string()
}

/// Two TCP ports free now.
fn free_ports() -> [u16; 2] {
    let a = std::net::TcpListener::bind("0.0.0.0:0").expect("a free port");
    let b = std::net::TcpListener::bind("0.0.0.0:0").expect("a free port");
    [a, b].map(|l| l.local_addr().expect("bound").port())
}
