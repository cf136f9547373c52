//! The examples run with no arguments and say what they show: the library in a few lines, and
//! a user's own planner whose unsafe step the executor refuses.

use std::process::Command;

/// The example `name`, built now with the profile, workspace and features of this test: `cargo
/// test --workspace` has built every example already, so this is a no-op that puts it at its
/// plain name (and a stale binary of an older source is never run).
fn example(name: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap();
    let release = profile_dir.file_name().is_some_and(|n| n == "release");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--quiet", "--workspace", "--example", name])
        .args(["--profile", if release { "release" } else { "test" }])
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    // The features this test was built with, or the build would make the library anew (about a
    // minute) and the next `cargo test` make it again.
    if cfg!(feature = "viewer") {
        cmd.args(["--features", "viewer"]);
    }
    assert!(
        cmd.status().unwrap().success(),
        "cargo build --example {name}"
    );
    profile_dir.join("examples").join(name)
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

#[test]
fn foot_camera_finds_the_tag_and_writes_its_image_once() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("view.png");
    let out = Command::new(example("foot_camera"))
        .arg(&png)
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("found tag 0 of s0"), "{stdout}");
    let (w, h, _) = stationarm::media::read_png(&png).unwrap();
    assert_eq!((w, h), (640, 480));
    // A second run does not replace the image.
    let again = Command::new(example("foot_camera"))
        .arg(&png)
        .output()
        .unwrap();
    assert!(!again.status.success());
}
