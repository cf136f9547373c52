//! ARCHITECTURE.md stays true: every file or folder its code map names exists.

#[test]
fn every_path_in_the_code_map_exists() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let map = text
        .split("## Code map")
        .nth(1)
        .unwrap()
        .split("\n## ")
        .next()
        .unwrap();
    let mut checked = 0;
    for (i, part) in map.split('`').enumerate() {
        // Odd parts are inside backticks; paths contain a slash or a dot and no spaces.
        let looks_like_path =
            (part.contains('/') || part.ends_with(".rs") || part.ends_with(".xml"))
                && !part.contains(' ')
                && !part.contains("::");
        if i % 2 == 1 && looks_like_path {
            assert!(
                root.join(part).exists(),
                "ARCHITECTURE.md names `{part}`, which does not exist"
            );
            checked += 1;
        }
    }
    assert!(checked >= 15, "only {checked} paths found in the code map");
}
