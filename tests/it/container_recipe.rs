//! The cluster recipes hold together: `deploy/Containerfile` builds the image the Kubernetes
//! manifest and the docs name (Debian 12, a release `walk`, the scenarios and models, a
//! non-root user); the manifest's volume has a storage class, its merge Job starts with the
//! sweep and waits for the shards' `summary.json`, and its shell scripts, run here under
//! `/bin/sh` after Kubernetes' `$$` expansion, sweep, wait and merge real shards; the Slurm
//! scripts run `walk` from an image (`IMAGE`, through `podman` or `apptainer`, stand-ins here)
//! as well as from the `WALK` binary.
//!
//! The image itself is built, and `walk --version` run in it, only where `podman` is on PATH
//! and can pull the base images; elsewhere (the normal case) that test is skipped through
//! `support::prerequisite_not_provisioned`: recorded with the other skips, and not a failure
//! under CI, since provisioning installs no container tool and a CI machine may not reach a
//! registry.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_yaml::Value;

use crate::support;
use crate::support::children::{bounded, script};

const WALK: &str = env!("CARGO_BIN_EXE_walk");
const MANIFEST: &str = "deploy/k8s/sweep-job.yaml";
const CONTAINERFILE: &str = "deploy/Containerfile";

fn read(rel: &str) -> String {
    let path = support::root().join(rel);
    fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The program's version, from Cargo.toml.
fn version() -> String {
    let manifest: toml::Table = read("Cargo.toml").parse().unwrap();
    manifest["package"]["version"].as_str().unwrap().to_string()
}

/// The tag deploy/README.md builds the image as (`podman build -f deploy/Containerfile -t TAG .`).
fn documented_tag() -> String {
    let readme = read("deploy/README.md");
    let tags: Vec<&str> = readme
        .lines()
        .filter_map(|l| {
            l.trim()
                .strip_prefix("podman build -f deploy/Containerfile -t ")
        })
        .map(|rest| rest.split_whitespace().next().unwrap())
        .collect();
    assert!(
        !tags.is_empty(),
        "deploy/README.md shows no `podman build -f deploy/Containerfile -t TAG .`"
    );
    assert!(
        tags.iter().all(|t| *t == tags[0]),
        "deploy/README.md builds the image under several tags: {tags:?}"
    );
    tags[0].to_string()
}

/// The manifest's documents.
fn manifest() -> Vec<Value> {
    let text = read(MANIFEST);
    serde_yaml::Deserializer::from_str(&text)
        .map(|d| serde::Deserialize::deserialize(d).unwrap_or_else(|e| panic!("{MANIFEST}: {e}")))
        .collect()
}

/// The document of `kind` named `name`.
fn object<'a>(docs: &'a [Value], kind: &str, name: &str) -> &'a Value {
    docs.iter()
        .find(|d| d["kind"].as_str() == Some(kind) && d["metadata"]["name"].as_str() == Some(name))
        .unwrap_or_else(|| panic!("{MANIFEST} has no {kind} {name}"))
}

/// The pod spec of Job `name`.
fn pod<'a>(docs: &'a [Value], name: &str) -> &'a Value {
    &object(docs, "Job", name)["spec"]["template"]["spec"]
}

/// The containers of a pod spec, init containers first.
fn containers(pod: &Value) -> Vec<&Value> {
    ["initContainers", "containers"]
        .iter()
        .filter_map(|k| pod[*k].as_sequence())
        .flatten()
        .collect()
}

/// The container `name` of a pod spec (init or not).
fn container<'a>(pod: &'a Value, name: &str) -> &'a Value {
    containers(pod)
        .into_iter()
        .find(|c| c["name"].as_str() == Some(name))
        .unwrap_or_else(|| panic!("no container {name} in {pod:?}"))
}

/// A container's plain `env` values (not those from `valueFrom`).
fn env_of(container: &Value) -> BTreeMap<String, String> {
    container["env"]
        .as_sequence()
        .into_iter()
        .flatten()
        .filter_map(|e| {
            let value = match &e["value"] {
                Value::String(s) => s.clone(),
                Value::Number(n) => n.to_string(),
                _ => return None,
            };
            Some((e["name"].as_str()?.to_string(), value))
        })
        .collect()
}

/// What Kubernetes runs for `args` with `env`: `$$` is a `$`, `$(NAME)` of a variable of the
/// container its value, any other `$(...)` left as written.
fn kubernetes_expand(args: &str, env: &BTreeMap<String, String>) -> String {
    let mut out = String::new();
    let mut rest = args;
    while let Some(at) = rest.find('$') {
        out.push_str(&rest[..at]);
        let after = &rest[at + 1..];
        if let Some(tail) = after.strip_prefix('$') {
            out.push('$');
            rest = tail;
        } else if let Some((name, tail)) = after
            .strip_prefix('(')
            .and_then(|a| a.split_once(')'))
            .filter(|(name, _)| env.contains_key(*name))
        {
            out.push_str(&env[name]);
            rest = tail;
        } else {
            out.push('$');
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

/// The `/bin/sh -c` script of a container, as Kubernetes hands it to the shell.
fn shell_script(container: &Value) -> String {
    let command: Vec<&str> = container["command"]
        .as_sequence()
        .unwrap_or_else(|| panic!("{container:?} has no command"))
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(command, ["/bin/sh", "-c"], "{container:?}");
    let args = container["args"].as_sequence().unwrap();
    assert_eq!(args.len(), 1, "one script: {args:?}");
    kubernetes_expand(args[0].as_str().unwrap(), &env_of(container))
}

/// Runs `script` under `/bin/sh` with `env` alone (PATH: `bin` first), bounded.
fn sh(script: &str, bin: &Path, env: &BTreeMap<String, String>) -> Output {
    let mut cmd = Command::new("/bin/sh");
    cmd.arg("-c")
        .arg(script)
        .env_clear()
        .env("PATH", path_with(bin))
        .envs(env)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    bounded(cmd.spawn().unwrap()).0
}

/// `bin`, then the system's folders.
fn path_with(bin: &Path) -> String {
    format!("{}:/usr/local/bin:/usr/bin:/bin", bin.display())
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Fails the test with the output of `out` unless it succeeded; its stdout.
fn ok(what: &str, out: &Output) -> String {
    assert!(
        out.status.success(),
        "{what}: {}\nstdout: {}\nstderr: {}",
        out.status,
        text(&out.stdout),
        text(&out.stderr)
    );
    text(&out.stdout)
}

/// A folder holding `walk`, a link to the binary cargo built.
fn bin_with_walk(dir: &Path) -> PathBuf {
    let bin = dir.join("bin");
    fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(WALK, bin.join("walk")).unwrap();
    bin
}

fn lines(path: &Path) -> usize {
    fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .count()
}

fn scenario() -> String {
    support::root()
        .join("scenarios/default.toml")
        .display()
        .to_string()
}

#[test]
fn the_volume_has_a_storage_class_for_read_write_many() {
    let docs = manifest();
    let pvc = &object(&docs, "PersistentVolumeClaim", "stationarm-sweep")["spec"];
    let class = pvc["storageClassName"].as_str().unwrap_or_default();
    assert!(
        !class.is_empty(),
        "{MANIFEST}: the PersistentVolumeClaim names no storageClassName"
    );
    let modes: Vec<&str> = pvc["accessModes"]
        .as_sequence()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(modes, ["ReadWriteMany"], "{MANIFEST}");
    for job in ["stationarm-sweep", "stationarm-merge"] {
        let claims: Vec<&str> = pod(&docs, job)["volumes"]
            .as_sequence()
            .unwrap()
            .iter()
            .filter_map(|v| v["persistentVolumeClaim"]["claimName"].as_str())
            .collect();
        assert_eq!(claims, ["stationarm-sweep"], "{job}");
    }
}

#[test]
fn every_container_runs_the_image_the_containerfile_builds() {
    let tag = documented_tag();
    let version = version();
    assert!(
        tag.ends_with(&format!("/stationarm:{version}")),
        "deploy/README.md builds {tag}, not REGISTRY/stationarm:{version} (Cargo.toml's version)"
    );
    assert!(
        read(CONTAINERFILE).contains(&format!("-t {tag} ")),
        "{CONTAINERFILE}'s usage builds another tag than deploy/README.md's {tag}"
    );
    let docs = manifest();
    let mut seen = 0;
    for job in ["stationarm-sweep", "stationarm-merge"] {
        for c in containers(pod(&docs, job)) {
            assert_eq!(c["image"].as_str(), Some(tag.as_str()), "{job}: {c:?}");
            seen += 1;
        }
    }
    assert_eq!(seen, 3, "sweep, wait-for-shards and merge");
    assert!(read(MANIFEST).contains(&format!("podman build -f deploy/Containerfile -t {tag} .")));
    for job in ["stationarm-sweep", "stationarm-merge"] {
        let security = &pod(&docs, job)["securityContext"];
        assert_eq!(security["runAsNonRoot"].as_bool(), Some(true), "{job}");
        assert_eq!(security["runAsUser"].as_u64(), Some(10001), "{job}");
    }
}

#[test]
fn the_merge_job_starts_with_the_sweep_and_waits_for_its_shards() {
    let docs = manifest();
    let merge = object(&docs, "Job", "stationarm-merge");
    assert!(
        !merge["spec"]["suspend"].as_bool().unwrap_or(false),
        "{MANIFEST}: the merge Job is created suspended; it must start with the sweep"
    );
    let waits = pod(&docs, "stationarm-merge")["initContainers"]
        .as_sequence()
        .unwrap_or_else(|| panic!("{MANIFEST}: the merge Job has no initContainers"));
    assert_eq!(waits.len(), 1, "{waits:?}");
    let wait = container(pod(&docs, "stationarm-merge"), "wait-for-shards");
    let script = shell_script(wait);
    assert!(script.contains("summary.json"), "{script}");
    assert!(script.contains("WAIT_TIMEOUT_S"), "{script}");
    let timeout: u64 = env_of(wait)["WAIT_TIMEOUT_S"].parse().unwrap();
    assert!(
        (600..=24 * 3600).contains(&timeout),
        "WAIT_TIMEOUT_S={timeout}"
    );
    // A retried pod would wait for the shards again: the merge fails after WAIT_TIMEOUT_S, not
    // a multiple of it.
    assert_eq!(
        merge["spec"]["backoffLimit"].as_u64(),
        Some(0),
        "{MANIFEST}: the merge Job must not be retried"
    );
    let header: String = read(MANIFEST)
        .lines()
        .take_while(|l| l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n");
    assert!(!header.contains("kubectl patch"), "{header}");
    assert!(
        header.contains("kubectl wait --for=condition=complete")
            && header.contains("job/stationarm-merge")
            && header.contains("kubectl logs job/stationarm-merge"),
        "{header}"
    );
}

#[test]
fn both_jobs_agree_on_the_shards_and_the_sweep() {
    let docs = manifest();
    let sweep = &object(&docs, "Job", "stationarm-sweep")["spec"];
    assert_eq!(sweep["completionMode"].as_str(), Some("Indexed"));
    let completions = sweep["completions"].as_u64().unwrap();
    assert_eq!(sweep["parallelism"].as_u64(), Some(completions));
    let mut settings: BTreeMap<&str, Vec<(String, String)>> = BTreeMap::new();
    for job in ["stationarm-sweep", "stationarm-merge"] {
        for c in containers(pod(&docs, job)) {
            let env = env_of(c);
            assert_eq!(
                env.get("SHARDS").map(String::as_str),
                Some(completions.to_string().as_str()),
                "{job}/{}: SHARDS against the sweep's {completions} completions",
                c["name"].as_str().unwrap()
            );
            for key in ["RUNS", "SEED", "OUT"] {
                if let Some(v) = env.get(key) {
                    settings
                        .entry(key)
                        .or_default()
                        .push((format!("{job}/{}", c["name"].as_str().unwrap()), v.clone()));
                }
            }
        }
    }
    for (key, values) in &settings {
        assert!(
            values.iter().all(|(_, v)| *v == values[0].1),
            "{key} differs between the containers: {values:?}"
        );
    }
    assert_eq!(settings["OUT"].len(), 3, "{settings:?}");
    assert_eq!(settings["RUNS"].len(), 2, "{settings:?}");
}

#[test]
fn the_wait_script_passes_once_every_shard_is_finished_and_times_out_otherwise() {
    let docs = manifest();
    let wait = container(pod(&docs, "stationarm-merge"), "wait-for-shards");
    let script = shell_script(wait);
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let mut env = env_of(wait);
    env.insert("OUT".into(), out.display().to_string());
    env.insert("SHARDS".into(), "3".into());
    env.insert("WAIT_TIMEOUT_S".into(), "2".into());
    env.insert("WAIT_INTERVAL_S".into(), "1".into());
    for i in 0..3 {
        fs::create_dir_all(out.join(format!("shard-{i}"))).unwrap();
    }
    for i in [0, 2] {
        fs::write(out.join(format!("shard-{i}/summary.json")), "{}\n").unwrap();
    }
    let t = std::time::Instant::now();
    let missing = sh(&script, tmp.path(), &env);
    let took = t.elapsed();
    assert!(!missing.status.success(), "{missing:?}");
    let stderr = text(&missing.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("Error: ") && stderr.contains("shard-1") && !stderr.contains("shard-0"),
        "{stderr}"
    );
    assert!(
        took.as_secs_f64() < 10.0,
        "WAIT_TIMEOUT_S=2 waited {took:?}"
    );

    fs::write(out.join("shard-1/summary.json"), "{}\n").unwrap();
    let all = sh(&script, tmp.path(), &env);
    let printed = ok("the wait with every summary.json", &all);
    assert!(printed.contains("3 shards"), "{printed}");
}

#[test]
fn the_manifest_scripts_sweep_wait_and_merge_real_shards() {
    let docs = manifest();
    let sweep_pod = pod(&docs, "stationarm-sweep");
    let merge_pod = pod(&docs, "stationarm-merge");
    let tmp = tempfile::tempdir().unwrap();
    let bin = bin_with_walk(tmp.path());
    let out = tmp.path().join("data/sweep");
    let (runs, shards) = (4, 2);
    let settings = |c: &Value| {
        let mut env = env_of(c);
        for (k, v) in [
            ("OUT", out.display().to_string()),
            ("RUNS", runs.to_string()),
            ("SHARDS", shards.to_string()),
            ("SCENARIO", scenario()),
            ("THREADS", "1".to_string()),
            ("WAIT_TIMEOUT_S", "2".to_string()),
            ("WAIT_INTERVAL_S", "1".to_string()),
        ] {
            env.insert(k.into(), v);
        }
        env
    };

    let sweep = container(sweep_pod, "sweep");
    for index in 0..shards {
        let mut env = settings(sweep);
        env.insert("JOB_COMPLETION_INDEX".into(), index.to_string());
        ok(
            &format!("sweep pod {index}"),
            &sh(&shell_script(sweep), &bin, &env),
        );
        assert_eq!(
            lines(&out.join(format!("shard-{index}/runs.jsonl"))),
            runs / shards
        );
    }
    let wait = container(merge_pod, "wait-for-shards");
    ok(
        "the wait for finished shards",
        &sh(&shell_script(wait), &bin, &settings(wait)),
    );

    let merge = container(merge_pod, "merge");
    let mut wrong = settings(merge);
    wrong.insert("RUNS".into(), (runs + 1).to_string());
    let refused = sh(&shell_script(merge), &bin, &wrong);
    assert!(
        !refused.status.success()
            && text(&refused.stderr).contains("holds 4 runs, the sweep has 5"),
        "the merge's run count check: {refused:?}"
    );
    ok(
        "the merge",
        &sh(&shell_script(merge), &bin, &settings(merge)),
    );
    assert_eq!(lines(&out.join("merged/runs.jsonl")), runs);
    assert!(out.join("merged/summary.json").is_file());
}

#[test]
fn kubernetes_expansion_is_modelled_as_kubernetes_does_it() {
    let env = BTreeMap::from([("OUT".to_string(), "/data".to_string())]);
    assert_eq!(
        kubernetes_expand("$$((i + 1)) $(OUT) $(NOPE) $OUT $${X:-1} $$(date)", &env),
        "$((i + 1)) /data $(NOPE) $OUT ${X:-1} $(date)"
    );
}

/// The Containerfile's instructions, continuation lines joined, comments dropped.
fn instructions() -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for line in read(CONTAINERFILE).lines() {
        let line = line.trim();
        if line.starts_with('#') || (line.is_empty() && current.is_empty()) {
            continue;
        }
        if let Some(head) = line.strip_suffix('\\') {
            current.push_str(head);
            current.push(' ');
        } else {
            current.push_str(line);
            out.push(std::mem::take(&mut current));
        }
    }
    assert!(current.is_empty(), "{CONTAINERFILE} ends in a continuation");
    out
}

#[test]
fn the_containerfile_builds_walk_on_debian_12_and_runs_it_as_a_non_root_user() {
    let all = instructions();
    let stages: Vec<usize> = (0..all.len())
        .filter(|&i| all[i].starts_with("FROM "))
        .collect();
    assert!(stages.len() >= 2, "a build and a runtime stage: {all:#?}");
    for &i in &stages {
        let image = all[i].split_whitespace().nth(1).unwrap();
        assert!(
            image.contains("debian:12") || image.contains("debian:bookworm"),
            "not Debian 12: {}",
            all[i]
        );
    }
    let (build, runtime) = (
        &all[stages[0]..stages[stages.len() - 1]],
        &all[stages[stages.len() - 1]..],
    );
    let has = |stage: &[String], f: &dyn Fn(&str) -> bool| stage.iter().any(|l| f(l.as_str()));

    // The build stage provisions as a developer does, on the pinned toolchain.
    assert!(has(build, &|l| l.starts_with("RUN ")
        && l.contains("cargo xtask provision")));
    assert!(has(build, &|l| l.starts_with("RUN ")
        && l.contains("cargo build --release")
        && l.contains("--bin walk")));
    assert!(has(build, &|l| l.starts_with("COPY rust-toolchain.toml")));
    assert!(
        !read(CONTAINERFILE).contains(&read_channel()),
        "the toolchain is read from rust-toolchain.toml, not written in {CONTAINERFILE}"
    );

    // The runtime stage: walk, MuJoCo's library of provisioning, the run-time packages.
    let mujoco = mujoco_version();
    assert!(has(runtime, &|l| l.starts_with("COPY --from=")
        && l.contains(&format!(
            ".deps/mujoco-{mujoco}/lib/libmujoco.so.{mujoco}"
        ))
        && l.ends_with(" /usr/local/lib/")));
    assert!(has(runtime, &|l| l.starts_with("RUN ")
        && l.contains("ldconfig")));
    assert!(has(runtime, &|l| l.starts_with("COPY --from=")
        && l.contains("target/release/walk")
        && l.ends_with(" /usr/local/bin/walk")));
    for dir in ["scenarios", "models"] {
        assert!(
            has(runtime, &|l| l
                == format!("COPY {dir} /opt/stationarm/{dir}")),
            "{dir}/ is not copied to /opt/stationarm/{dir}"
        );
    }
    let install = runtime
        .iter()
        .find(|l| l.contains("apt-get install"))
        .expect("the runtime stage installs its packages");
    for package in provisioned_packages() {
        let runtime_name = match package.as_str() {
            "libfontconfig1-dev" => "libfontconfig1".to_string(),
            p => p.to_string(),
        };
        assert!(
            install.split_whitespace().any(|w| w == runtime_name),
            "the runtime stage lacks {runtime_name} (provisioning installs {package})"
        );
    }
    assert!(
        !install.contains("-dev"),
        "build packages at run time: {install}"
    );

    // Not root, in a folder of its own.
    let user = runtime
        .iter()
        .rev()
        .find_map(|l| l.strip_prefix("USER "))
        .expect("the runtime stage sets a USER");
    let uid = user.split(':').next().unwrap();
    let gid = user.split(':').nth(1).unwrap_or(uid);
    assert!(
        uid != "0" && uid != "root" && uid.parse::<u32>().is_ok_and(|u| u >= 1000),
        "USER {user}: a numeric non-root uid (Kubernetes' runAsNonRoot checks it)"
    );
    // The group is made with its number first: `useradd --user-group` would take the next
    // free gid, not necessarily the one USER, README and the manifest's fsGroup name.
    assert!(has(runtime, &|l| l.starts_with("RUN ")
        && l.contains(&format!("groupadd --gid {gid}"))
        && l.contains(&format!("useradd --uid {uid} --gid {gid}"))
        && !l.contains("--user-group")));
    assert!(has(runtime, &|l| l.starts_with("WORKDIR /")));

    // Labelled with the program's version.
    assert!(
        all.contains(&format!("ARG VERSION={}", version())),
        "{CONTAINERFILE}'s VERSION is not Cargo.toml's {}",
        version()
    );
    assert!(has(runtime, &|l| l.starts_with("LABEL ")
        && l.contains("org.opencontainers.image.version=\"$VERSION\"")));
}

/// The toolchain rust-toolchain.toml pins.
fn read_channel() -> String {
    let t: toml::Table = read("rust-toolchain.toml").parse().unwrap();
    t["toolchain"]["channel"].as_str().unwrap().to_string()
}

/// A `const NAME: ... = "VALUE";` of xtask's provisioning, or its `&[...]` list.
fn provision_const(name: &str) -> String {
    let source = read("xtask/src/provision.rs");
    let start = source
        .find(&format!("const {name}: "))
        .unwrap_or_else(|| panic!("xtask/src/provision.rs has no {name}"));
    let rest = &source[start..];
    rest[..rest.find(";\n").unwrap()].to_string()
}

fn mujoco_version() -> String {
    provision_const("MUJOCO_VERSION")
        .split('"')
        .nth(1)
        .unwrap()
        .to_string()
}

/// The Debian packages provisioning installs for a walk.
fn provisioned_packages() -> Vec<String> {
    let list = provision_const("RUN_PACKAGES");
    let names: Vec<String> = list
        .split('"')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    assert!(names.len() >= 3, "{list}");
    names
}

#[test]
fn the_build_context_leaves_out_builds_dependencies_and_runs() {
    let containerignore = read(".containerignore");
    assert_eq!(
        containerignore,
        read(".dockerignore"),
        ".containerignore (podman, buildah) and .dockerignore (docker) differ"
    );
    for dir in ["target/", ".deps/", "out/"] {
        assert!(
            containerignore.lines().any(|l| l.trim() == dir),
            ".containerignore does not leave out {dir}"
        );
    }
}

/// Stand-ins for `podman` and `apptainer` in `dir`: each logs its arguments, one per line, to
/// `$FAKE_LOG` and runs what follows `$FAKE_IMAGE` (which must be `walk ...`) with `$FAKE_WALK`.
fn fake_container_tools(dir: &Path) {
    let body = r#"printf '%s\n' "$(basename "$0")" "$@" >> "$FAKE_LOG"
while [ "$#" -gt 0 ] && [ "$1" != "$FAKE_IMAGE" ]; do shift; done
[ "$#" -ge 2 ] && [ "$2" = walk ] || { echo "fake: no 'IMAGE walk' in the arguments" >&2; exit 2; }
shift 2
exec "$FAKE_WALK" "$@""#;
    script(dir, "podman", body);
    script(dir, "apptainer", body);
}

/// Runs `deploy/slurm/NAME` with bash in `work`, with `env` alone (PATH: `bin` first).
fn slurm_script(name: &str, work: &Path, bin: &Path, env: &[(&str, String)]) -> Output {
    let mut cmd = Command::new("bash");
    cmd.arg(support::root().join("deploy/slurm").join(name))
        .current_dir(work)
        .env_clear()
        .env("PATH", path_with(bin))
        .envs(env.iter().map(|(k, v)| (*k, v)))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    bounded(cmd.spawn().unwrap()).0
}

/// Runs a 4-run, 2-shard sweep through `sweep.sbatch` (as array tasks 0 and 1) and
/// `merge.sbatch` in `work`, into `work/OUT`, with `env` added; the merged summary.
fn slurm_sweep(work: &Path, bin: &Path, env: &[(&str, String)]) -> Vec<u8> {
    fs::create_dir_all(work).unwrap();
    let common = [
        ("RUNS", "4".to_string()),
        ("SEED", "2026".to_string()),
        ("OUT", "sweep".to_string()),
        ("SHARDS", "2".to_string()),
        ("SCENARIO", scenario()),
    ];
    for task in 0..2 {
        let mut task_env: Vec<(&str, String)> = common.to_vec();
        task_env.extend([
            ("SLURM_ARRAY_TASK_ID", task.to_string()),
            ("SLURM_ARRAY_TASK_COUNT", "2".to_string()),
        ]);
        task_env.extend(env.iter().cloned());
        ok(
            &format!("sweep.sbatch, task {task}"),
            &slurm_script("sweep.sbatch", work, bin, &task_env),
        );
    }
    let mut merge_env: Vec<(&str, String)> = common.to_vec();
    merge_env.extend(env.iter().cloned());
    ok(
        "merge.sbatch",
        &slurm_script("merge.sbatch", work, bin, &merge_env),
    );
    let merged = work.join("sweep/merged");
    assert_eq!(lines(&merged.join("runs.jsonl")), 4);
    fs::read(merged.join("summary.json")).unwrap()
}

#[test]
fn slurm_scripts_run_walk_from_the_binary_or_from_the_image() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = tmp.path().join("bin");
    fs::create_dir_all(&bin).unwrap();
    fake_container_tools(&bin);
    let image = "registry.example.com/stationarm:test".to_string();
    let log = tmp.path().join("container.log");

    let by_binary = slurm_sweep(
        &tmp.path().join("binary"),
        &bin,
        &[("WALK", WALK.to_string())],
    );
    assert!(!log.exists(), "no IMAGE, yet a container tool ran");

    let fake = [
        ("FAKE_LOG", log.display().to_string()),
        ("FAKE_IMAGE", image.clone()),
        ("FAKE_WALK", WALK.to_string()),
        ("IMAGE", image.clone()),
        // A WALK that does not exist: with IMAGE, the binary is not used.
        ("WALK", "/nonexistent/walk".to_string()),
    ];
    for tool in ["podman", "apptainer"] {
        let work = tmp.path().join(tool);
        let mut env = fake.to_vec();
        env.push(("CONTAINER", tool.to_string()));
        if tool == "apptainer" {
            // Apptainer runs a .sif or a URI: a registry reference is given as docker://.
            if let Some(fake_image) = env.iter_mut().find(|(k, _)| *k == "FAKE_IMAGE") {
                fake_image.1 = format!("docker://{image}");
            }
        }
        let by_image = slurm_sweep(&work, &bin, &env);
        assert_eq!(
            text(&by_image),
            text(&by_binary),
            "{tool}: the image's sweep differs from the binary's"
        );
        let logged = fs::read_to_string(&log).unwrap();
        fs::remove_file(&log).unwrap();
        // One call per line that is the tool's name, its arguments on the lines after it.
        let mut calls: Vec<Vec<&str>> = Vec::new();
        for line in logged.lines() {
            if line == tool {
                calls.push(Vec::new());
            } else {
                calls.last_mut().unwrap().push(line);
            }
        }
        assert_eq!(
            calls.len(),
            3,
            "two shards and a merge through {tool}:\n{logged}"
        );
        let work = work.display().to_string();
        let out = format!("{work}/sweep");
        let (bind_work, bind_out) = (format!("{work}:{work}"), format!("{out}:{out}"));
        let expected: Vec<Vec<&str>> = match tool {
            "podman" => vec![
                vec!["run", "--rm"],
                vec!["-v", &bind_work],
                vec!["-v", &bind_out],
                vec!["-w", &work],
            ],
            _ => vec![
                vec!["exec"],
                vec!["--bind", &work],
                vec!["--bind", &out],
                vec!["--pwd", &work],
            ],
        };
        for (call, args) in calls.iter().enumerate() {
            assert_eq!(
                args.first(),
                expected[0].first(),
                "{tool} call {call}: {args:?}"
            );
            for pair in &expected {
                assert!(
                    args.windows(pair.len()).any(|w| w == pair.as_slice()),
                    "{tool} call {call} was not given {pair:?}: {args:?}"
                );
            }
        }
    }

    let mut env = fake.to_vec();
    env.extend([
        ("CONTAINER", "docker".to_string()),
        ("SLURM_ARRAY_TASK_ID", "0".to_string()),
        ("SHARDS", "2".to_string()),
        ("OUT", "sweep".to_string()),
    ]);
    let refused = slurm_script("sweep.sbatch", tmp.path(), &bin, &env);
    let stderr = text(&refused.stderr);
    assert!(
        !refused.status.success()
            && stderr.trim_end().lines().count() == 1
            && stderr.starts_with("Error: CONTAINER is 'docker'"),
        "{refused:?}"
    );
}

/// The first container tool on PATH that builds images.
fn container_tool() -> Option<PathBuf> {
    ["podman", "buildah"].into_iter().find_map(support::on_path)
}

fn run(cmd: &mut Command) -> Output {
    cmd.stdin(Stdio::null())
        .output()
        .unwrap_or_else(|e| panic!("{cmd:?}: {e}"))
}

#[test]
fn the_image_builds_and_runs_walk_where_a_container_tool_can_build() {
    let Some(tool) = container_tool() else {
        return support::prerequisite_not_provisioned(
            "no podman or buildah on PATH: the image is not built here",
        );
    };
    let bases: Vec<String> = instructions()
        .iter()
        .filter_map(|l| l.strip_prefix("FROM "))
        .map(|l| l.split_whitespace().next().unwrap().to_string())
        .collect();
    for base in &bases {
        let pulled = run(Command::new(&tool).args(["pull", "-q", base]));
        if !pulled.status.success() {
            return support::prerequisite_not_provisioned(&format!(
                "{} cannot pull {base}: the image is not built here ({})",
                tool.display(),
                text(&pulled.stderr).trim()
            ));
        }
    }
    let tag = format!(
        "localhost/stationarm-test:{}-{}",
        version(),
        std::process::id()
    );
    let is_buildah = tool.ends_with("buildah");
    let mut build = Command::new(&tool);
    build
        .arg(if is_buildah { "bud" } else { "build" })
        .args(["-f", CONTAINERFILE, "-t", &tag, "."])
        .current_dir(support::root());
    let built = run(&mut build);
    let log = text(&built.stdout) + &text(&built.stderr);
    let tail: Vec<&str> = log.lines().rev().take(40).collect();
    assert!(
        built.status.success(),
        "{} build failed:\n{}",
        tool.display(),
        tail.into_iter().rev().collect::<Vec<_>>().join("\n")
    );
    let in_image = |args: &[&str]| -> String {
        let out = if is_buildah {
            let ctr = ok(
                "buildah from",
                &run(Command::new(&tool).args(["from", &tag])),
            );
            let ctr = ctr.trim().to_string();
            let out = run(Command::new(&tool).args(["run", &ctr, "--"]).args(args));
            run(Command::new(&tool).args(["rm", &ctr]));
            out
        } else {
            run(Command::new(&tool).args(["run", "--rm", &tag]).args(args))
        };
        ok(&format!("{args:?} in {tag}"), &out).trim().to_string()
    };
    assert_eq!(
        in_image(&["walk", "--version"]),
        format!("stationarm {}", version())
    );
    assert_eq!(in_image(&["id", "-u"]), "10001");
    let scenarios = in_image(&["ls", "/opt/stationarm/scenarios"]);
    assert!(
        scenarios.lines().any(|l| l == "default.toml"),
        "{scenarios}"
    );
    run(Command::new(&tool).args(["rmi", &tag]));
}
