//! Scenario files: every shipped scenario loads; `scenarios/default.toml` spells out every key
//! with exactly the built-in defaults (one source of truth); README's scenario reference lists
//! every range the code enforces; bad scenarios are refused with the file, the key and the
//! line, before anything runs; a walk's report names the program and the hash of every file
//! the walk read.

use std::collections::BTreeSet;

use stationarm::config::bounds::RangeKey;
use stationarm::config::{Scenario, ScenarioFile, WalkConfig};

use crate::support;

#[test]
fn every_shipped_scenario_loads() {
    let dir = support::root().join("scenarios");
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

/// Dotted keys of a TOML table.
fn keys(value: &toml::Value, prefix: &str, out: &mut BTreeSet<String>) {
    if let toml::Value::Table(t) = value {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            if v.is_table() {
                keys(v, &key, out);
            } else {
                out.insert(key);
            }
        }
    }
}

#[test]
fn the_default_scenario_file_and_the_built_in_defaults_cannot_drift() {
    let path = support::root().join("scenarios/default.toml");
    let scenario = Scenario::load(&path).unwrap();
    // Every value equals the built-in default (the whole config compared).
    let mut expected = WalkConfig::new(scenario.walk.model.clone());
    expected.output.dir = scenario.walk.output.dir.clone();
    expected.output.frames = Some(scenario.frames.clone());
    assert_eq!(
        scenario.walk, expected,
        "scenarios/default.toml differs from WalkConfig::new"
    );
    assert_eq!(
        scenario.frames,
        stationarm::config::FrameSettings::default()
    );
    // And every key the format has a default for is spelled out, nothing more.
    let written = ScenarioFile::from_config(&expected, "m.xml".into(), true);
    let mut want = BTreeSet::new();
    keys(&toml::Value::try_from(&written).unwrap(), "", &mut want);
    let mut have = BTreeSet::new();
    keys(
        &std::fs::read_to_string(&path)
            .unwrap()
            .parse::<toml::Value>()
            .unwrap(),
        "",
        &mut have,
    );
    assert_eq!(
        have, want,
        "keys of scenarios/default.toml (left) against the defaults (right)"
    );
}

#[test]
fn readme_lists_every_range_the_code_enforces() {
    let readme = std::fs::read_to_string(support::root().join("README.md")).unwrap();
    for r in RangeKey::ALL.iter().map(|k| k.range()) {
        let row = format!(
            "| `{}` | {} | {} |",
            r.key,
            r.describe().trim_start_matches("in "),
            r.unit
        );
        assert!(
            readme.contains(&row),
            "README's scenario reference lacks the row\n{row}"
        );
    }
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
            "line 2, key `step.joint_velocity_rad_s`: must be in [0.01, 10] rad/s, got -1",
        ),
        (
            "[stepp]\nlift_m = 0.1\n",
            "line 1, key `stepp`: unknown field `stepp`",
        ),
        (
            "[output] # the outputs\nwidth = 0\n",
            "line 2, key `output.width`: must be in [1, 8192] px, got 0",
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
    assert!(err == "scenario no/such.toml: does not exist", "{err}");
}

#[test]
fn a_walk_report_names_the_program_and_the_hash_of_every_file_it_read() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.xml");
    std::fs::write(&model, support::shipped_xml()).unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(&scenario, "model = \"m.xml\"\n[goal]\nroute = [\"s1\"]\n").unwrap();
    let out = dir.path().join("out");
    support::walk()
        .args([
            "--scenario",
            scenario.to_str().unwrap(),
            "--no-render",
            "--no-plots",
        ])
        .args(["--no-page", "-o", out.to_str().unwrap()])
        .assert()
        .success();
    let text = std::fs::read_to_string(out.join("report.json")).unwrap();
    let report: stationarm::output::WalkReport = serde_json::from_str(&text).unwrap();
    assert_eq!(
        report.program,
        format!("stationarm {}", env!("CARGO_PKG_VERSION"))
    );
    let sha = |p: &std::path::Path| -> String {
        use sha2::Digest;
        sha2::Sha256::digest(std::fs::read(p).unwrap())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    };
    let listed: Vec<(&str, &str)> = report
        .files
        .iter()
        .map(|f| (f.path.as_str(), f.sha256.as_str()))
        .collect();
    // The scenario, the model, and the model's textures: the sockets' tags.
    let mut read = vec![scenario.clone(), model.clone()];
    read.extend((0..7).map(|i| support::root().join(format!("models/tags/tag36h11_{i}.png"))));
    let expected: Vec<(String, String)> = read
        .iter()
        .map(|p| (p.display().to_string(), sha(p)))
        .collect();
    let expected: Vec<(&str, &str)> = expected
        .iter()
        .map(|(p, h)| (p.as_str(), h.as_str()))
        .collect();
    assert_eq!(listed, expected);
}
