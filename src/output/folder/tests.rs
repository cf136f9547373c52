//! Unit tests of the output folder: opening, replacing an earlier run, `--force`, and
//! random hostile manifests.

use super::*;

#[test]
fn the_start_time_is_rfc3339_and_now() {
    let started = humantime::parse_rfc3339(&now_rfc3339()).unwrap();
    let age = std::time::SystemTime::now()
        .duration_since(started)
        .unwrap();
    assert!(age.as_secs() < 60, "{age:?}");
}

fn frames() -> Sequence {
    Sequence {
        dir: "frames".into(),
        prefix: "frame_".into(),
        digits: 6,
        suffix: ".png".into(),
    }
}

fn strings(names: &[&str]) -> Vec<String> {
    names.iter().map(|n| n.to_string()).collect()
}

/// A finished earlier run in `dir`: `files` and two frames written, `dirs` made.
fn earlier_run(dir: &Path, files: &[&str], dirs: &[&str]) {
    let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), false).unwrap();
    out.declare(strings(files), vec![frames()], strings(dirs), &[])
        .unwrap();
    for f in files {
        fs::write(dir.join(f), "earlier").unwrap();
    }
    for k in 0..2 {
        fs::write(dir.join(format!("frames/frame_{k:06}.png")), "png").unwrap();
    }
    out.finish(RunState::Complete).unwrap();
}

fn on_disk_manifest(dir: &Path) -> Manifest {
    read_manifest(dir).unwrap().expect("a manifest")
}

#[test]
fn replacing_an_earlier_run_removes_what_it_listed_except_what_is_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    earlier_run(dir, &["report.json", "old.txt", "runs.jsonl"], &["frames"]);
    let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), false).unwrap();
    let earlier = out.earlier().expect("the earlier run's manifest");
    assert_eq!(
        earlier.files,
        strings(&["report.json", "old.txt", "runs.jsonl"])
    );
    out.declare(
        strings(&["report.json"]),
        vec![frames()],
        strings(&["frames"]),
        &["runs.jsonl"],
    )
    .unwrap();
    assert!(!dir.join("old.txt").exists(), "an earlier file was left");
    assert!(
        !dir.join("report.json").exists(),
        "an earlier file was left"
    );
    assert!(
        !dir.join("frames/frame_000000.png").exists(),
        "an earlier frame was left"
    );
    assert!(dir.join("runs.jsonl").exists(), "a kept file was removed");
}

#[test]
fn a_listed_file_already_gone_is_no_obstacle_to_replacing_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    earlier_run(dir, &["report.json", "walk.mp4"], &["frames"]);
    fs::remove_file(dir.join("walk.mp4")).unwrap();
    let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), false).unwrap();
    out.declare(
        strings(&["report.json"]),
        vec![frames()],
        strings(&["frames"]),
        &[],
    )
    .unwrap();
    assert!(
        !dir.join("report.json").exists(),
        "the earlier report removed"
    );
}

#[test]
fn another_kind_of_runs_folder_is_refused_naming_the_command_that_made_it() {
    for (kind, command) in [
        (RunKind::Walk, "`walk`"),
        (RunKind::Sweep, "`walk sweep`"),
        (RunKind::Merge, "`walk merge`"),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let mut out = OutputFolder::open(tmp.path(), kind, Vec::new(), false).unwrap();
        out.declare(strings(&["report.json"]), vec![], vec![], &[])
            .unwrap();
        fs::write(tmp.path().join("report.json"), "{}").unwrap();
        out.finish(RunState::Complete).unwrap();
        drop(out);
        let other = if kind == RunKind::Walk {
            RunKind::Sweep
        } else {
            RunKind::Walk
        };
        let err = OutputFolder::open(tmp.path(), other, Vec::new(), false).unwrap_err();
        assert!(
            err.to_string()
                .contains(&format!("holds the outputs of {command}")),
            "{err}"
        );
    }
}

#[test]
fn a_bookkeeping_folder_that_is_a_file_is_refused_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    fs::write(tmp.path().join(META_DIR), "mine").unwrap();
    for force in [false, true] {
        let err = OutputFolder::open(tmp.path(), RunKind::Walk, Vec::new(), force).unwrap_err();
        assert!(
            matches!(&err, OutputError::NotAFolder { path } if path.ends_with(META_DIR)),
            "{err}"
        );
    }
    assert_eq!(
        fs::read_to_string(tmp.path().join(META_DIR)).unwrap(),
        "mine"
    );
}

#[test]
fn with_force_a_users_file_among_the_frames_stays() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    earlier_run(dir, &["report.json"], &["frames"]);
    fs::write(dir.join("frames/notes.txt"), "mine").unwrap();
    let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), true).unwrap();
    out.declare(
        strings(&["report.json"]),
        vec![frames()],
        strings(&["frames"]),
        &[],
    )
    .unwrap();
    assert_eq!(
        fs::read_to_string(dir.join("frames/notes.txt")).unwrap(),
        "mine"
    );
    assert!(!dir.join("frames/frame_000001.png").exists());
}

#[test]
fn a_replacement_that_fails_leaves_a_manifest_listing_old_and_new_once() {
    // The earlier run's `old.txt` is now a folder (forced past the refusal): removing it
    // fails, and the write-ahead manifest on disk lists both runs' outputs, each once.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    earlier_run(dir, &["report.json", "old.txt"], &["frames", "plots"]);
    fs::remove_file(dir.join("old.txt")).unwrap();
    fs::create_dir_all(dir.join("old.txt/inside")).unwrap();
    let mut out = OutputFolder::open(dir, RunKind::Walk, Vec::new(), true).unwrap();
    let err = out
        .declare(
            strings(&["report.json", "new.txt"]),
            vec![],
            strings(&["frames"]),
            &[],
        )
        .unwrap_err();
    assert!(err.to_string().contains("old.txt"), "{err}");
    let m = on_disk_manifest(dir);
    let mut files = m.files.clone();
    files.sort();
    assert_eq!(files, strings(&["new.txt", "old.txt", "report.json"]));
    assert_eq!(m.sequences, vec![frames()]);
    let mut dirs = m.dirs.clone();
    dirs.sort();
    assert_eq!(dirs, strings(&["frames", "plots"]));
}

mod hostile_manifests {
    //! Random manifests — entries with `..`, absolute paths, links planted in the folder,
    //! duplicates — thrown at the replacement logic, with and without `--force`: nothing
    //! outside the output folder changes, whatever is refused.

    use super::super::*;
    use proptest::prelude::*;
    use std::collections::BTreeMap;

    /// Every entry under `dir` (links not followed): its kind and content.
    fn snapshot(dir: &Path) -> BTreeMap<String, String> {
        let mut out = BTreeMap::new();
        let mut todo = vec![dir.to_path_buf()];
        while let Some(d) = todo.pop() {
            for e in fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                let m = fs::symlink_metadata(&p).unwrap();
                let what = if m.file_type().is_symlink() {
                    format!("link {}", fs::read_link(&p).unwrap().display())
                } else if m.is_dir() {
                    todo.push(p);
                    "dir".into()
                } else {
                    format!("file {}", fs::read_to_string(&p).unwrap())
                };
                out.insert(rel, what);
            }
        }
        out
    }

    /// A user's folder beside the output folder.
    fn victim(root: &Path) -> PathBuf {
        let v = root.join("victim");
        fs::create_dir_all(v.join("frames")).unwrap();
        fs::create_dir_all(v.join("some_empty_dir")).unwrap();
        fs::write(v.join("victim.txt"), "mine").unwrap();
        fs::write(v.join("landing.png"), "my figure").unwrap();
        fs::write(v.join("frames/frame_000000.png"), "my frame").unwrap();
        fs::write(v.join("frames/frame_999999.png"), "my other frame").unwrap();
        v
    }

    /// An entry; `{ABS}` stands for the user's folder's absolute path.
    fn entry() -> impl Strategy<Value = &'static str> {
        prop::sample::select(vec![
            "report.json",
            "plots/landing.png",
            "plots",
            "frames",
            "link/landing.png",
            "link",
            "../victim/victim.txt",
            "../victim/some_empty_dir",
            "../victim",
            "frames/../../victim/landing.png",
            "./report.json",
            ".stationarm/lock",
            "",
            "{ABS}/victim.txt",
            "{ABS}/frames",
            "{ABS}",
        ])
    }

    fn place(entries: &[&str], victim: &Path) -> Vec<String> {
        let abs = victim.display().to_string();
        entries.iter().map(|e| e.replace("{ABS}", &abs)).collect()
    }

    /// The folder's links: none, `link`, `frames` or `plots` to the user's folder, or
    /// `plots/landing.png` to the user's figure.
    fn plant_links(out: &Path, victim: &Path, which: u8) {
        let link = |rel: &str, to: &Path| std::os::unix::fs::symlink(to, out.join(rel)).unwrap();
        match which {
            1 => link("link", victim),
            2 => link("frames", &victim.join("frames")),
            3 => link("plots", victim),
            4 => {
                fs::create_dir_all(out.join("plots")).unwrap();
                link("plots/landing.png", &victim.join("landing.png"));
            }
            _ => {}
        }
    }

    fn manifest_text(files: &[String], dirs: &[String], seq_dir: &str) -> String {
        serde_json::json!({
            "program": "stationarm 0.1.0", "kind": "walk", "command": [],
            "started": "2026-01-01T00:00:00Z", "pid": 1, "state": "complete",
            "files": files, "dirs": dirs,
            "sequences": [{"dir": seq_dir, "prefix": "frame_", "digits": 6, "suffix": ".png"}],
        })
        .to_string()
    }

    fn replace(out: &Path, force: bool) {
        let Ok(mut folder) = OutputFolder::open(out, RunKind::Walk, Vec::new(), force) else {
            return;
        };
        let frames = Sequence {
            dir: "frames".into(),
            prefix: "frame_".into(),
            digits: 6,
            suffix: ".png".into(),
        };
        let files = vec!["report.json".to_string(), "plots/landing.png".into()];
        let dirs = vec!["frames".to_string(), "plots".into()];
        if folder.declare(files, vec![frames], dirs, &[]).is_ok() {
            let _ = folder.write_atomic("plots/landing.png", b"new");
            if let Ok(dir) = folder.path("frames") {
                let _ = fs::write(dir.join("frame_000000.png"), "new frame");
            }
            let _ = folder.finish(RunState::Complete);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]
        #[test]
        fn nothing_outside_the_folder_changes(
            extra_files in prop::collection::vec(entry(), 0..4),
            extra_dirs in prop::collection::vec(entry(), 0..3),
            seq in prop_oneof![3 => Just("frames"), 1 => entry()],
            force in any::<bool>(),
            links in 0u8..5,
        ) {
            let tmp = tempfile::tempdir().unwrap();
            let v = victim(tmp.path());
            let out = tmp.path().join("out");
            fs::create_dir_all(out.join(META_DIR)).unwrap();
            fs::write(out.join("report.json"), "earlier").unwrap();
            plant_links(&out, &v, links);
            let files = [&["report.json", "plots/landing.png"][..], &extra_files].concat();
            let dirs = [&["frames", "plots"][..], &extra_dirs].concat();
            let (files, dirs) = (place(&files, &v), place(&dirs, &v));
            let seq = place(&[seq], &v).remove(0);
            fs::write(
                out.join(META_DIR).join(MANIFEST),
                manifest_text(&files, &dirs, &seq),
            )
            .unwrap();
            let before = snapshot(&v);
            replace(&out, force);
            replace(&out, force);
            prop_assert_eq!(snapshot(&v), before, "files {:?} dirs {:?} seq {:?}", files, dirs, seq);
        }
    }
}
