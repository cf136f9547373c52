//! The output folder's manifest (`.stationarm/manifest.json`, read by `Manifest::parse` as
//! `OutputFolder::open` reads it) on arbitrary bytes: not a manifest, a manifest refused for an
//! entry outside its folder, or an accepted manifest whose every entry is confined — a
//! relative path of plain names that stays inside the folder and out of `.stationarm`, each
//! sequence's numbered names too (and the manifest lists them); never a panic, a hang or
//! unbounded memory.

use std::path::{Component, Path};

use stationarm::output::file_names::META_DIR;
use stationarm::output::Manifest;

/// Whether `rel`, joined to the folder, names a path inside it and outside the tool's
/// bookkeeping (stated with `std::path`, apart from the library's own check).
fn confined(rel: &str) -> bool {
    let path = Path::new(rel);
    let mut parts = path.components();
    !rel.is_empty()
        && !rel.contains(['\0', '\\'])
        && path.components().all(|c| matches!(c, Component::Normal(_)))
        && parts.next() != Some(Component::Normal(META_DIR.as_ref()))
}

/// One input: a result or an error, never a panic (the target's contract above).
pub fn run(data: &[u8]) {
    // The folder reads the manifest as UTF-8 text; other bytes are refused before parsing.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let m = match Manifest::parse(text, Path::new("out/.stationarm/manifest.json")) {
        Ok(Some(m)) => m,
        Ok(None) => return,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    for f in &m.files {
        assert!(confined(f), "file {f:?} accepted");
        assert!(m.lists(f));
    }
    for d in &m.dirs {
        assert!(confined(d), "folder {d:?} accepted");
        assert!(m.lists_dir(d));
    }
    for s in &m.sequences {
        assert!(confined(&s.dir), "sequence folder {:?} accepted", s.dir);
        assert!((1..=20).contains(&s.digits), "{} digits accepted", s.digits);
        for n in ["0", "9"] {
            let name = format!("{}/{}{}{}", s.dir, s.prefix, n.repeat(s.digits), s.suffix);
            assert!(confined(&name), "numbered name {name:?} accepted");
            assert!(s.matches(&name) && m.lists(&name), "{name:?} not listed");
        }
    }
}
