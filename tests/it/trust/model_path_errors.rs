//! `--model` that is not a regular file: a directory, `/dev/zero`, a FIFO are refused by kind
//! before MuJoCo opens them (a FIFO never blocks), not reported as a file that does not exist;
//! so are the files the model reads (an `<include>` that is a FIFO, a mesh linked to
//! `/dev/zero`), named with the model that reads them.

use std::path::Path;
use std::time::Duration;

use crate::support::{self, folders::mkfifo};

/// `walk --model <model> --no-render -o <tmp>`: one line `Error: ...`, exit 1, within seconds
/// (a FIFO opened to read would block for ever), the output folder not created.
fn refused(model: &Path) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = support::walk()
        .args(["--model", model.to_str().unwrap(), "--no-render", "-o"])
        .arg(&out)
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    let stderr = String::from_utf8(run.stderr).unwrap();
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.trim_end().lines().collect();
    assert!(
        lines.len() == 1 && lines[0].starts_with("Error: "),
        "{stderr}"
    );
    assert!(!out.exists(), "the refused walk created its folder");
    lines[0].to_string()
}

#[test]
fn a_model_path_that_is_a_directory_is_not_said_not_to_exist() {
    let dir = tempfile::tempdir().unwrap();
    let e = refused(dir.path());
    assert_eq!(
        e,
        format!(
            "Error: model file `{}` is a directory, not a file",
            dir.path().display()
        )
    );
}

#[test]
fn a_model_path_that_is_a_device_is_not_read_until_memory_runs_out() {
    let e = refused(Path::new("/dev/zero"));
    assert_eq!(e, "Error: model file `/dev/zero` is not a regular file");
}

#[test]
fn a_model_path_that_is_a_fifo_does_not_block_the_walk() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("model.xml");
    mkfifo(&fifo);
    let e = refused(&fifo);
    assert_eq!(
        e,
        format!(
            "Error: model file `{}` is not a regular file",
            fifo.display()
        )
    );
}

#[test]
fn a_model_path_that_does_not_exist_still_says_so() {
    let e = refused(Path::new("no/such/model.xml"));
    assert!(
        e.contains("no/such/model.xml") && e.contains("does not exist"),
        "{e}"
    );
}

/// A copy of the shipped model in `dir` with `extra` added just inside `<mujoco>`.
fn model_with(dir: &Path, extra: &str) -> std::path::PathBuf {
    let xml = support::shipped_xml();
    let at = xml.find("<mujoco").unwrap();
    let at = at + xml[at..].find('>').unwrap() + 1;
    let model = dir.join("arm.xml");
    std::fs::write(&model, format!("{}\n{extra}\n{}", &xml[..at], &xml[at..])).unwrap();
    model
}

#[test]
fn an_included_file_that_is_a_fifo_does_not_block_the_walk() {
    let dir = tempfile::tempdir().unwrap();
    mkfifo(&dir.path().join("parts.xml"));
    let model = model_with(dir.path(), r#"<include file="parts.xml"/>"#);
    let e = refused(&model);
    assert_eq!(
        e,
        format!(
            "Error: `{}` is not a regular file (referenced by {})",
            dir.path().join("parts.xml").display(),
            model.display()
        )
    );
}

#[test]
fn a_mesh_linked_to_dev_zero_is_not_read_until_memory_runs_out() {
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("zero.stl")).unwrap();
    let model = model_with(
        dir.path(),
        r#"<asset><mesh name="zero" file="zero.stl"/></asset>"#,
    );
    let e = refused(&model);
    assert_eq!(
        e,
        format!(
            "Error: `{}` is not a regular file (referenced by {})",
            dir.path().join("zero.stl").display(),
            model.display()
        )
    );
}
