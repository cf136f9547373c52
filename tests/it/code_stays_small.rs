//! The code stays readable in small pieces: outside tests, no source file is longer than 500
//! lines and no function longer than 60 (a file's `#[cfg(test)]` module and the test folders
//! are tests).

use std::path::{Path, PathBuf};

const MAX_FILE_LINES: usize = 500;
const MAX_FN_LINES: usize = 60;

/// The project's source folders, test folders left out.
const ROOTS: [&str; 4] = ["src", "crates", "xtask/src", "fuzz"];

#[test]
fn no_file_over_500_lines_and_no_function_over_60_outside_tests() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut long = Vec::new();
    for dir in ROOTS {
        for file in rust_files(&root.join(dir)) {
            let text = std::fs::read_to_string(&file).unwrap();
            let name = file.strip_prefix(root).unwrap().display().to_string();
            long.extend(too_long(&name, &text));
        }
    }
    assert!(long.is_empty(), "too long:\n{}", long.join("\n"));
}

#[test]
fn a_long_function_and_a_long_file_are_found_and_tests_are_not_counted() {
    let body = "    let x = 1;\n".repeat(MAX_FN_LINES - 1);
    let long_fn = format!("fn f() {{\n{body}}}\n");
    assert_eq!(too_long("a.rs", &long_fn).len(), 1, "{long_fn}");
    let short_fn = format!(
        "fn f() {{\n{}}}\n",
        "    let x = 1;\n".repeat(MAX_FN_LINES - 2)
    );
    assert!(too_long("a.rs", &short_fn).is_empty());
    let long_file = "const A: u8 = 0;\n".repeat(MAX_FILE_LINES + 1);
    assert_eq!(too_long("a.rs", &long_file).len(), 1);
    let tested = format!(
        "{}#[cfg(test)]\nmod tests {{\n{long_fn}{long_file}}}\n",
        "const A: u8 = 0;\n".repeat(10)
    );
    assert!(too_long("a.rs", &tested).is_empty());
    // Braces in strings, characters and comments do not end a function early.
    let tricky = format!("fn f() {{\n    let s = \"}}\"; let c = '}}'; // }}\n{body}}}\n");
    assert_eq!(too_long("a.rs", &tricky).len(), 1, "{tricky}");
}

/// What is too long in `text` (the file `name`): the file, and each function, one line each.
fn too_long(name: &str, text: &str) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let end = lines
        .iter()
        .position(|l| l.starts_with("#[cfg(test)]"))
        .unwrap_or(lines.len());
    let mut out = Vec::new();
    if end > MAX_FILE_LINES {
        out.push(format!("{name}: {end} lines"));
    }
    let mut i = 0;
    while i < end {
        if !is_fn_start(lines[i]) {
            i += 1;
            continue;
        }
        match body_end(&lines[i..end]) {
            Some(last) => {
                let n = last + 1;
                if n > MAX_FN_LINES {
                    out.push(format!("{name}:{}: a function of {n} lines", i + 1));
                }
                i += n;
            }
            None => i += 1,
        }
    }
    out
}

/// Whether `line` starts a function (`fn`, after the visibility and qualifiers).
fn is_fn_start(line: &str) -> bool {
    let mut words = line.split_whitespace().peekable();
    while let Some(w) = words.peek() {
        let qualifier =
            w.starts_with("pub") || ["const", "unsafe", "async", "extern", "\"C\""].contains(w);
        if !qualifier {
            break;
        }
        words.next();
    }
    words.next() == Some("fn")
}

/// The index of the line that closes the function starting at `lines[0]`; `None` for a
/// declaration without a body.
fn body_end(lines: &[&str]) -> Option<usize> {
    let mut depth = 0usize;
    let mut opened = false;
    for (k, line) in lines.iter().enumerate() {
        for c in code_of(line).chars() {
            match c {
                '{' => (depth, opened) = (depth + 1, true),
                '}' => depth = depth.saturating_sub(1),
                _ => {}
            }
            if opened && depth == 0 {
                return Some(k);
            }
        }
        if !opened && code_of(line).trim_end().ends_with(';') {
            return None;
        }
    }
    None
}

/// `line` without its comment and with string and character literals emptied.
fn code_of(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => break,
            '"' => {
                while let Some(s) = chars.next() {
                    match s {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '\'' => {
                // A character literal ('x', '\n', '}'), not a lifetime ('a).
                let rest: String = chars.clone().take(3).collect();
                let escaped = rest.starts_with('\\');
                let literal = escaped || rest.chars().nth(1) == Some('\'');
                if literal {
                    let skip = if escaped { 3 } else { 2 };
                    for _ in 0..skip {
                        chars.next();
                    }
                }
            }
            _ => out.push(c),
        }
    }
    out
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for entry in entries.map(Result::unwrap) {
        let path = entry.path();
        let name = entry.file_name();
        if path.is_dir() {
            if name != "tests" && name != "target" {
                out.extend(rust_files(&path));
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out.sort();
    out
}
