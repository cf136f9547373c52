//! Scenario files: every shipped scenario loads and plans; bad ones are refused with the file,
//! the key and the line, before anything runs.

mod common;

use stationarm::scenario::Scenario;

#[test]
fn every_shipped_scenario_loads() {
    let dir = common::root().join("scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                s.walk.model.is_file(),
                "{}: model {} missing",
                path.display(),
                s.walk.model.display()
            );
            n += 1;
        }
    }
    assert!(n >= 3, "only {n} scenarios shipped");
}

fn write(dir: &tempfile::TempDir, text: &str) -> std::path::PathBuf {
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn bad_scenarios_name_file_key_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "[output]\nfps = \"fast\"\n",
            "line 2, key `output.fps`: invalid type: string \"fast\", expected f64",
        ),
        (
            "[start]\nfoot = \"c\"\n",
            "line 2, key `start.foot`: unknown variant `c`, expected `a` or `b`",
        ),
        (
            "[goal]\nsocket = \"s4\"\nroute = [\"s1\"]\n",
            "line 2, key `goal.socket`: give either",
        ),
        (
            "[step]\njoint_velocity_rad_s = -1.0\n",
            "line 2, key `step.joint_velocity_rad_s`: must be a positive number, got -1",
        ),
        (
            "[stepp]\nlift_m = 0.1\n",
            "line 1, key `stepp`: unknown field `stepp`",
        ),
        ("[step\n", "line 1"),
    ];
    for (text, expected) in cases {
        let path = write(&dir, text);
        let err = Scenario::load(&path).unwrap_err().to_string();
        assert!(
            err.starts_with(&format!("scenario {}", path.display())),
            "{err}"
        );
        assert!(err.contains(expected), "for {text:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}

#[test]
fn missing_scenario_file() {
    let err = Scenario::load(std::path::Path::new("no/such.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("scenario no/such.toml: cannot read it"),
        "{err}"
    );
}
