//! ARCHITECTURE.md stays true: every file or folder its code map names exists, and every
//! module of the library is in the code map.

#[test]
fn every_path_in_the_code_map_exists_and_every_module_is_in_it() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let map = text
        .split("## Code map")
        .nth(1)
        .unwrap()
        .split("\n## ")
        .next()
        .unwrap();
    let mut named = Vec::new();
    for (i, part) in map.split('`').enumerate() {
        let looks_like_path = (part.contains('/')
            || part.ends_with(".rs")
            || part.ends_with(".xml")
            || part.ends_with(".toml"))
            && !part.contains(' ')
            && !part.contains("::");
        if i % 2 == 1 && looks_like_path {
            assert!(
                root.join(part).exists(),
                "ARCHITECTURE.md names `{part}`, which does not exist"
            );
            named.push(part.to_string());
        }
    }
    assert!(
        named.len() >= 30,
        "only {} paths found in the code map",
        named.len()
    );
    for dir in ["src", "crates/stationarm-kinematics/src"] {
        for entry in walk(&root.join(dir)) {
            let rel = entry.strip_prefix(root).unwrap().display().to_string();
            let listed = named.iter().any(|n| {
                *n == rel
                    || (n.ends_with('/') && rel.starts_with(n.as_str()))
                    || rel.starts_with(&format!("{n}/"))
            });
            assert!(listed, "{rel} is not in ARCHITECTURE.md's code map");
        }
    }
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}
