//! What the integration tests share: the repository's paths and shipped models, the `walk`
//! binary and the shape of its failures, output folders written by hand.

pub mod folders;

use std::path::PathBuf;

/// The shipped stationarm model.
pub fn model_path() -> PathBuf {
    root().join("models/stationarm.xml")
}

/// Every shipped arm model with the arm spec its scenario gives (each test that must hold for
/// any arm runs over these).
pub fn models() -> Vec<(PathBuf, stationarm::model::ArmSpec)> {
    model_scenarios()
        .iter()
        .map(|s| {
            let w = stationarm::config::Scenario::load(s).unwrap().walk;
            (w.model, w.arm)
        })
        .collect()
}

/// Each shipped model's own scenario.
pub fn model_scenarios() -> Vec<PathBuf> {
    let mut out = vec![root().join("scenarios/default.toml")];
    let second = root().join("scenarios/longreach.toml");
    if second.exists() {
        out.push(second);
    }
    out
}

/// The `walk` binary.
pub fn walk() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("walk").unwrap()
}

/// Runs `walk` with `args` in `cwd` (or here) and checks the failure shape: exit code 1, one
/// line on stderr starting `Error: `, no panic or backtrace. Returns the line.
pub fn fails_in(cwd: Option<&std::path::Path>, args: &[&str]) -> String {
    let mut cmd = walk();
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    let out = cmd.args(args).env("RUST_BACKTRACE", "1").output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "args {args:?}: stderr {stderr}");
    let lines: Vec<&str> = stderr
        .trim_end()
        .lines()
        .filter(|l| !l.starts_with("walked "))
        .collect();
    assert_eq!(lines.len(), 1, "not one line: {stderr}");
    assert!(lines[0].starts_with("Error: "), "{stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("backtrace"),
        "{stderr}"
    );
    lines[0].to_string()
}

/// [`fails_in`] here.
pub fn fails(args: &[&str]) -> String {
    fails_in(None, args)
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}
