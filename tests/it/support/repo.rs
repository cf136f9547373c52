//! The repository's files the tests read: its root, the shipped models and their scenarios.

use std::path::{Path, PathBuf};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped stationarm model.
pub fn model_path() -> PathBuf {
    root().join("models/stationarm.xml")
}

/// A scenario file `s.toml` in `dir`: the shipped model, then `body`.
pub fn scenario_with(dir: &Path, body: &str) -> PathBuf {
    let path = dir.join("s.toml");
    let model = model_path().display().to_string();
    std::fs::write(&path, format!("model = {model:?}\n{body}")).unwrap();
    path
}

/// The shipped stationarm model's MJCF text (for tests that edit a copy), its textures found in
/// `models/` wherever the copy is written.
pub fn shipped_xml() -> String {
    model_xml("stationarm.xml")
}

/// A shipped model's MJCF text (`models/<file>`), its textures found in `models/` wherever a
/// copy of it is written.
pub fn model_xml(file: &str) -> String {
    let dir = root().join("models");
    std::fs::read_to_string(dir.join(file)).unwrap().replacen(
        "<compiler ",
        &format!("<compiler texturedir=\"{}/\" ", dir.display()),
        1,
    )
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
