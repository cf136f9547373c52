//! The examples run with no arguments and say what they show: the library in a few lines, and
//! a user's own planner whose unsafe step the executor refuses.

use std::process::Command;

/// The built example `name`: `cargo test` builds examples with the tests; a run of this file
/// alone (`cargo test --test examples`) builds it here.
fn example(name: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let target = exe.parent().unwrap().parent().unwrap();
    let path = target.join("examples").join(name);
    if !path.exists() {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args(["build", "--quiet", "--example", name])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .status()
            .unwrap();
        assert!(status.success(), "cargo build --example {name}");
        return target.parent().unwrap().join("debug/examples").join(name);
    }
    path
}

fn run(name: &str) -> String {
    let path = example(name);
    assert!(path.exists(), "{} is not built", path.display());
    let out = Command::new(&path).output().unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{name}: {}{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn load_plan_run_walks_and_reads_its_report_back() {
    let out = run("load_plan_run");
    assert!(
        out.contains("planned s0 -> s1 -> s2") && out.contains("latched: true"),
        "{out}"
    );
}

#[test]
fn a_users_planner_walks_where_it_is_safe_and_is_refused_where_it_is_not() {
    let out = run("joint_space_planner");
    assert!(
        out.contains("s2 -> s1 with the joint-space planner: landed"),
        "{out}"
    );
    assert!(
        out.contains("s3 -> s2 refused by the executor") && out.contains("no collision-free path"),
        "{out}"
    );
}
