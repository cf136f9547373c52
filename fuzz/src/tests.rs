//! Every target's `run` on its seeds: what `cargo xtask fuzz` starts from must pass.

use std::path::{Path, PathBuf};

/// The files of `dir` (`fuzz/seeds/NAME` or the project's `scenarios/`), sorted.
fn inputs(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} holds no inputs", dir.display());
    files
}

fn each(dir: &str, run: fn(&[u8])) {
    for file in inputs(dir) {
        run(&std::fs::read(&file).unwrap());
    }
}

#[test]
fn scenario_runs_on_the_shipped_scenarios() {
    each("../scenarios", crate::scenario::run);
}

#[test]
fn manifest_runs_on_its_seeds() {
    each("seeds/manifest", crate::manifest::run);
}

#[test]
fn runs_jsonl_runs_on_its_seeds() {
    each("seeds/runs_jsonl", crate::runs_jsonl::run);
}

#[test]
fn command_line_runs_on_its_seeds() {
    each("seeds/command_line", crate::command_line::run);
}

/// The unedited model loads; a few inputs of seeded bytes edit it into models that load or are
/// refused (none panics), and the edits are applied: some are refused.
#[test]
fn model_loads_the_shipped_model_and_runs_on_seeded_edits() {
    assert_eq!(crate::model::load(&[]), Some(Ok(())));
    let mut state = 0x2026_u64;
    let mut refused = 0;
    for _ in 0..8 {
        let bytes: Vec<u8> = (0..48)
            .map(|_| {
                // A 64-bit linear congruential generator (Knuth's MMIX constants).
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (state >> 56) as u8
            })
            .collect();
        refused += usize::from(matches!(crate::model::load(&bytes), Some(Err(_))));
    }
    assert!(refused > 0, "every seeded edit left a model that loads");
}
