//! The code stays readable in small pieces: outside tests, no source file is longer than 500
//! lines and no function longer than 60. Tests are the test folders, files named `tests.rs`
//! (a test module kept out of line) and every `#[cfg(test)]` item.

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
    let tested = format!("const A: u8 = 0;\n#[cfg(test)]\nmod tests {{\n{long_fn}{long_file}}}\n");
    assert!(too_long("a.rs", &tested).is_empty());
    // Only the test item is left out: code after it still counts.
    let after = format!("#[cfg(test)]\nfn helper() {{}}\n{long_fn}");
    assert_eq!(too_long("a.rs", &after).len(), 1, "{after}");
    // Attributes, visibilities and qualifiers before `fn`.
    for head in [
        "#[inline] pub(crate) fn f()",
        "pub(in crate::a) const unsafe fn f()",
    ] {
        let f = format!("{head} {{\n{body}}}\n");
        assert_eq!(too_long("a.rs", &f).len(), 1, "{f}");
    }
}

#[test]
fn braces_in_literals_and_comments_do_not_end_a_function() {
    let body = "    let x = 1;\n".repeat(MAX_FN_LINES - 6);
    let tricky = format!(
        "fn f<'a>(s: &'a str) {{\n    let s = \"}}\";\n    let c = '}}'; let u = '\\u{{7d}}';\n    \
         let r = r#\"a\"}}\"#; // }}\n    /* }} */ let m = \"line\n}}\";\n{body}}}\n"
    );
    assert_eq!(too_long("a.rs", &tricky).len(), 1, "{tricky}");
}

/// What is too long in `text` (the file `name`): the file, and each function, one line each.
fn too_long(name: &str, text: &str) -> Vec<String> {
    let code = code_only(text);
    let lines: Vec<&str> = code.lines().collect();
    let mut out = Vec::new();
    let (mut i, mut counted) = (0, 0);
    while i < lines.len() {
        let line = lines[i].trim_start();
        if line.starts_with("#[cfg(test)]") {
            // The test item: to the end of its body (or its `;`).
            i += item_end(&lines[i..]).map_or(1, |last| last + 1);
            continue;
        }
        counted += 1;
        if is_fn_start(line) {
            if let Some(last) = item_end(&lines[i..]) {
                let n = last + 1;
                if n > MAX_FN_LINES {
                    out.push(format!("{name}:{}: a function of {n} lines", i + 1));
                }
            }
        }
        i += 1;
    }
    if counted > MAX_FILE_LINES {
        out.push(format!("{name}: {counted} lines outside tests"));
    }
    out
}

/// Whether `line` starts a function: `fn` after attributes, the visibility and qualifiers.
fn is_fn_start(line: &str) -> bool {
    let mut rest = line.trim_start();
    while let Some(attr) = rest.strip_prefix("#[") {
        match attr.find(']') {
            Some(end) => rest = attr[end + 1..].trim_start(),
            None => return false,
        }
    }
    if let Some(vis) = rest.strip_prefix("pub(") {
        match vis.find(')') {
            Some(end) => rest = vis[end + 1..].trim_start(),
            None => return false,
        }
    }
    let mut words = rest.split_whitespace().peekable();
    while words
        .peek()
        .is_some_and(|w| ["pub", "const", "unsafe", "async", "extern", "\"C\""].contains(w))
    {
        words.next();
    }
    words.next() == Some("fn")
}

/// The index of the line that closes the item starting at `lines[0]` (code only): where its
/// first `{` is matched, or its `;` when it has no body.
fn item_end(lines: &[&str]) -> Option<usize> {
    let mut depth = 0usize;
    let mut opened = false;
    for (k, line) in lines.iter().enumerate() {
        for c in line.chars() {
            match c {
                '{' => (depth, opened) = (depth + 1, true),
                '}' => depth = depth.saturating_sub(1),
                ';' if !opened => return Some(k),
                _ => {}
            }
            if opened && depth == 0 {
                return Some(k);
            }
        }
    }
    None
}

/// `text` with its comments and the contents of its string and character literals blanked out,
/// line breaks kept: braces and `;` left are the code's.
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    // Blanks chars[from..to], keeping line breaks.
    let blank = |out: &mut String, from: usize, to: usize| {
        for &c in &chars[from..to.min(chars.len())] {
            out.push(if c == '\n' { '\n' } else { ' ' });
        }
    };
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        let end = if c == '/' && next == Some('/') {
            (i..chars.len())
                .find(|&k| chars[k] == '\n')
                .unwrap_or(chars.len())
        } else if c == '/' && next == Some('*') {
            block_comment_end(&chars, i)
        } else if c == 'r' && matches!(next, Some('"' | '#')) && !ident_before(&chars, i) {
            raw_string_end(&chars, i).unwrap_or(i + 1)
        } else if c == '"' {
            string_end(&chars, i)
        } else if c == '\'' {
            char_end(&chars, i).unwrap_or(i + 1)
        } else {
            i + 1
        };
        if end == i + 1 {
            out.push(c);
        } else {
            blank(&mut out, i, end);
        }
        i = end;
    }
    out
}

fn ident_before(chars: &[char], i: usize) -> bool {
    i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_')
}

/// The index after the block comment opening at `i` (nested comments included).
fn block_comment_end(chars: &[char], i: usize) -> usize {
    let (mut k, mut depth) = (i, 0usize);
    while k + 1 < chars.len() {
        match (chars[k], chars[k + 1]) {
            ('/', '*') => (depth, k) = (depth + 1, k + 2),
            ('*', '/') => {
                depth -= 1;
                k += 2;
                if depth == 0 {
                    return k;
                }
            }
            _ => k += 1,
        }
    }
    chars.len()
}

/// The index after the raw string (`r"…"`, `r#"…"#`, …) opening at `i`, if one does.
fn raw_string_end(chars: &[char], i: usize) -> Option<usize> {
    let hashes = chars[i + 1..].iter().take_while(|&&c| c == '#').count();
    let open = i + 1 + hashes;
    if chars.get(open) != Some(&'"') {
        return None;
    }
    let close: Vec<char> = std::iter::once('"')
        .chain(std::iter::repeat_n('#', hashes))
        .collect();
    (open + 1..chars.len())
        .find(|&k| chars[k..].starts_with(&close))
        .map(|k| k + close.len())
}

/// The index after the string opening at `i`.
fn string_end(chars: &[char], i: usize) -> usize {
    let mut k = i + 1;
    while k < chars.len() {
        match chars[k] {
            '\\' => k += 2,
            '"' => return k + 1,
            _ => k += 1,
        }
    }
    chars.len()
}

/// The index after the character literal opening at `i` (`'x'`, `'\n'`, `'\u{7d}'`); `None`
/// for a lifetime or a label.
fn char_end(chars: &[char], i: usize) -> Option<usize> {
    match chars.get(i + 1)? {
        '\\' => (i + 2..chars.len().min(i + 12))
            .find(|&k| chars[k] == '\'')
            .map(|k| k + 1),
        _ => (chars.get(i + 2) == Some(&'\'')).then_some(i + 3),
    }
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
        } else if path.extension().is_some_and(|e| e == "rs") && name != "tests.rs" {
            out.push(path);
        }
    }
    out.sort();
    out
}
