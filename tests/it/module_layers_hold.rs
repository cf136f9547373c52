//! The library's module graph is the one ARCHITECTURE.md draws. Its *Layers* table names each
//! top-level module of `src/` with the modules it may use; the code's `crate::` paths (outside
//! comments and unit tests) must be exactly those edges: a new import that the table does not
//! allow fails, and so does an allowed edge the code no longer has (the table would then lie).
//! A module may use only modules of a lower layer, so the graph has no cycle. Inside each
//! folder, the files' `super::` imports have no cycle either (the folder's `mod.rs`, its public
//! face, aside).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::support::root;

/// One row of the table: the module's layer and the modules it may use.
struct Row {
    layer: u32,
    uses: BTreeSet<String>,
}

#[test]
fn the_code_uses_exactly_the_modules_the_layer_table_allows() {
    let table = layer_table();
    let code = top_level_edges(&root().join("src"));
    let mut problems = Vec::new();
    for (module, uses) in &code {
        let Some(row) = table.get(module) else {
            problems.push(format!("module `{module}` is not in the Layers table"));
            continue;
        };
        for used in uses.difference(&row.uses) {
            problems.push(format!(
                "`{module}` uses `{used}`, which the table does not allow"
            ));
        }
        for stale in row.uses.difference(uses) {
            problems.push(format!(
                "the table lets `{module}` use `{stale}`, which it no longer does"
            ));
        }
    }
    for module in table.keys().filter(|m| !code.contains_key(*m)) {
        let uses_nothing = table[module].uses.is_empty();
        if !uses_nothing || !module_exists(module) {
            problems.push(format!(
                "the table names `{module}`, which the code does not have"
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "ARCHITECTURE.md's Layers table and the code disagree:\n{}",
        problems.join("\n")
    );
}

#[test]
fn every_module_uses_only_modules_of_lower_layers() {
    let table = layer_table();
    for (module, row) in &table {
        for used in &row.uses {
            let lower = table.get(used).map(|r| r.layer);
            assert!(
                lower.is_some_and(|l| l < row.layer),
                "`{module}` (layer {}) may use `{used}` (layer {lower:?}): only lower layers",
                row.layer
            );
        }
    }
}

#[test]
fn no_folder_has_an_import_cycle_between_its_files() {
    let roots = [
        root().join("src"),
        root().join("crates/stationarm-kinematics/src"),
    ];
    for folder in roots.iter().flat_map(|r| folders(r.as_path())) {
        let graph = file_edges(&folder);
        if let Some(cycle) = find_cycle(&graph) {
            panic!(
                "{}: the files import each other in a cycle: {}",
                folder.display(),
                cycle.join(" -> ")
            );
        }
    }
}

#[test]
fn a_cycle_and_an_upward_edge_are_found() {
    // The checks themselves: a three-file cycle is found, a chain is not.
    let graph = |edges: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            g.entry(a.to_string()).or_default().insert(b.to_string());
        }
        g
    };
    let cycle = find_cycle(&graph(&[("a", "b"), ("b", "c"), ("c", "a")]));
    assert_eq!(cycle.map(|c| c.len()), Some(4), "a -> b -> c -> a");
    assert!(find_cycle(&graph(&[("a", "b"), ("b", "c"), ("a", "c")])).is_none());
    let text = "// crate::sweep in a comment\nuse crate::model::Foot;\nuse crate::{config::{A, B},\n output};\n#[cfg(test)]\nmod tests { use crate::sim::Sim; }\n";
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<BTreeSet<_>>();
    assert_eq!(
        paths_used(text, "crate::"),
        names(&["config", "model", "output"])
    );
}

/// The Layers table of ARCHITECTURE.md: rows `| layer | module | may use |`.
fn layer_table() -> BTreeMap<String, Row> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let section = text
        .split("\n## Layers")
        .nth(1)
        .expect("ARCHITECTURE.md has a Layers section");
    let section = section.split("\n## ").next().unwrap();
    let mut table = BTreeMap::new();
    for line in section.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let [layer, module, uses] = cells[..] else {
            continue;
        };
        let Ok(layer) = layer.parse::<u32>() else {
            continue;
        };
        let names = |s: &str| -> BTreeSet<String> {
            s.split(',')
                .map(|m| m.trim().trim_matches('`').to_string())
                .filter(|m| !m.is_empty() && m != "–")
                .collect()
        };
        table.insert(
            module.trim_matches('`').to_string(),
            Row {
                layer,
                uses: names(uses),
            },
        );
    }
    assert!(
        table.len() >= 8,
        "the Layers table has only {} rows",
        table.len()
    );
    table
}

fn module_exists(module: &str) -> bool {
    let src = root().join("src");
    src.join(module).is_dir() || src.join(format!("{module}.rs")).is_file()
}

/// For each top-level module of `src` (the binaries, `lib.rs` and the unit tests' own
/// `test_support` aside), the other top-level modules its code names by `crate::`.
fn top_level_edges(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in rust_files(src) {
        let rel = file.strip_prefix(src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let top = top.trim_end_matches(".rs").to_string();
        if ["bin", "lib", "test_support"].contains(&top.as_str()) {
            continue;
        }
        let used = paths_used(&std::fs::read_to_string(&file).unwrap(), "crate::");
        let entry = edges.entry(top.clone()).or_default();
        entry.extend(used.into_iter().filter(|m| *m != top));
    }
    edges
}

/// Within one folder, the files (stems, `mod.rs` aside) each file names by `super::`.
fn file_edges(folder: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let stems: BTreeSet<String> = std::fs::read_dir(folder)
        .unwrap()
        .flatten()
        .filter_map(|e| {
            e.path()
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
        })
        .filter(|s| s != "mod")
        .collect();
    let mut edges = BTreeMap::new();
    for stem in &stems {
        let path = folder.join(format!("{stem}.rs"));
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let used: BTreeSet<String> = paths_used(&text, "super::")
            .into_iter()
            .filter(|u| stems.contains(u) && u != stem)
            .collect();
        edges.insert(stem.clone(), used);
    }
    edges
}

/// The first path segment after each `prefix` in `text` (each item's, for a `{…}` group),
/// outside comments and outside the unit tests (from the first `#[cfg(test)]` at the start of
/// a line on).
fn paths_used(text: &str, prefix: &str) -> BTreeSet<String> {
    let code = text.split("\n#[cfg(test)]").next().unwrap_or_default();
    let code: String = code
        .lines()
        .map(|l| l.split("//").next().unwrap_or_default())
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices(prefix) {
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let rest = &code[i + prefix.len()..];
        match rest.strip_prefix('{') {
            Some(group) => out.extend(group_heads(group)),
            None => out.extend(Some(ident(rest)).filter(|n| !n.is_empty())),
        }
    }
    out
}

/// The first segment of each item of a `use` group, `group` starting after its `{`.
fn group_heads(group: &str) -> Vec<String> {
    let (mut depth, mut heads, mut at_item) = (0usize, Vec::new(), true);
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => at_item = true,
            c if at_item && (c.is_alphanumeric() || c == '_') => {
                heads.push(ident(&group[i..]));
                at_item = false;
            }
            _ => {}
        }
    }
    heads.into_iter().filter(|h| h != "self").collect()
}

fn ident(text: &str) -> String {
    text.chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

/// A cycle of `graph` as the nodes along it (the first again at the end), if it has one.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|n| n == node) {
            let mut cycle = path[at..].to_vec();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut Vec::new(), &mut done))
}

fn folders(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![dir.to_path_buf()];
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        if e.path().is_dir() {
            out.extend(folders(&e.path()));
        }
    }
    out
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(rust_files(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}
