//! What a sweep is made of, by content: the scenario, its model, the files the model reads
//! (includes, meshes, textures, height fields, skins; [`crate::model::model_files`]) and the
//! scenario's D-H table, each with the SHA-256 of its bytes. `sweep.json` and `summary.json`
//! list them; a resume, a merge and a replay compare them and name the file that differs.

use std::path::Path;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::error::SweepError;
use crate::config::WalkConfig;
use crate::input_file::{open_regular, Links};
use crate::model::model_files;

/// One file of a sweep and its hash.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContentFile {
    /// The path: the scenario, the model and the D-H table as the sweep was given them; the
    /// files the model reads relative to the model's folder, as the model names them.
    pub path: String,
    /// SHA-256 of its bytes, hex.
    pub sha256: String,
}

/// The files of a sweep of `scenario`, whose walk is `walk`: the scenario, the model, every
/// file the model reads, the D-H table. A file that cannot be read (or a model that cannot be
/// parsed) is an error naming it.
pub fn sweep_files(scenario: &Path, walk: &WalkConfig) -> Result<Vec<ContentFile>, SweepError> {
    let mut files = vec![hashed(scenario)?, hashed(&walk.model)?];
    for r in model_files(&walk.model)? {
        let sha256 = sha256_of(&r.resolved).map_err(|source| SweepError::Referenced {
            by: r.by.clone(),
            source,
        })?;
        files.push(ContentFile {
            path: r.given.display().to_string(),
            sha256,
        });
    }
    if let Some(dh) = &walk.arm.dh {
        files.push(hashed(dh)?);
    }
    Ok(files)
}

/// `path` as given, with its hash.
fn hashed(path: &Path) -> Result<ContentFile, SweepError> {
    Ok(ContentFile {
        path: path.display().to_string(),
        sha256: sha256_of(path)?,
    })
}

/// SHA-256 of a regular file's bytes, streamed.
pub fn sha256_of(path: &Path) -> Result<String, crate::input_file::InputFileError> {
    let mut file = open_regular(path, Links::Follow)?;
    let mut hasher = Sha256::new();
    std::io::copy(&mut file, &mut hasher).map_err(|source| {
        crate::input_file::InputFileError::Io {
            path: path.to_path_buf(),
            source,
        }
    })?;
    Ok(hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The first file that differs between `ours` and `theirs`: `(file PATH, ours, theirs)` with
/// `SHA-256 …` or `absent` for each side (a file that changed, appeared or disappeared).
pub fn first_change(
    ours: &[ContentFile],
    theirs: &[ContentFile],
) -> Option<(String, String, String)> {
    let find = |list: &[ContentFile], path: &str| {
        list.iter()
            .find(|f| f.path == path)
            .map_or_else(|| "absent".to_string(), |f| format!("SHA-256 {}", f.sha256))
    };
    ours.iter()
        .chain(theirs)
        .map(|f| f.path.as_str())
        .map(|p| (p, find(ours, p), find(theirs, p)))
        .find(|(_, a, b)| a != b)
        .map(|(p, a, b)| (format!("file {p}"), a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(path: &str, sha: &str) -> ContentFile {
        ContentFile {
            path: path.into(),
            sha256: sha.into(),
        }
    }

    #[test]
    fn a_file_that_changed_appeared_or_disappeared_is_named() {
        let a = [f("s.toml", "1"), f("m.xml", "2")];
        assert_eq!(first_change(&a, &a), None);
        let changed = [f("s.toml", "1"), f("m.xml", "3")];
        assert_eq!(
            first_change(&a, &changed),
            Some(("file m.xml".into(), "SHA-256 2".into(), "SHA-256 3".into()))
        );
        let more = [f("s.toml", "1"), f("m.xml", "2"), f("mesh.stl", "4")];
        assert_eq!(
            first_change(&a, &more),
            Some(("file mesh.stl".into(), "absent".into(), "SHA-256 4".into()))
        );
        assert_eq!(
            first_change(&more, &a),
            Some(("file mesh.stl".into(), "SHA-256 4".into(), "absent".into()))
        );
    }

    #[test]
    fn the_hash_is_of_the_bytes() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("x");
        std::fs::write(&p, b"abc").unwrap();
        assert_eq!(
            sha256_of(&p).unwrap(),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
