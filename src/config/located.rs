//! Where a key or an error is in a TOML text: spans from `toml_edit`'s parser, so lines are
//! right whatever the layout (trailing comments on section headers, dotted keys, inline
//! tables).

use toml_edit::{ImDocument, Item, Table, Value};

/// Line (1-based) of byte `offset` in `text`.
pub fn line_at(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Line of the value of dotted key `key` (e.g. `output.fps`), if the text holds it.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let doc = ImDocument::parse(text).ok()?;
    let mut parts = key.split('.').peekable();
    let mut table: &Table = doc.as_table();
    loop {
        let part = parts.next()?;
        let (k, item) = table.get_key_value(part)?;
        if parts.peek().is_none() {
            let span = item.span().or_else(|| k.span())?;
            return Some(line_at(text, span.start));
        }
        match item {
            Item::Table(t) => table = t,
            _ => return k.span().map(|s| line_at(text, s.start)),
        }
    }
}

/// The dotted key whose key or value contains byte `offset` (the deepest one), if any.
pub fn key_at(text: &str, offset: usize) -> Option<String> {
    let doc = ImDocument::parse(text).ok()?;
    let mut path = Vec::new();
    find_in_table(doc.as_table(), offset, &mut path).then(|| path.join("."))
}

fn contains(span: Option<std::ops::Range<usize>>, offset: usize) -> bool {
    span.is_some_and(|s| s.start <= offset && offset < s.end.max(s.start + 1))
}

fn find_in_table(table: &Table, offset: usize, path: &mut Vec<String>) -> bool {
    for (key, item) in table.iter() {
        let k = table.key(key);
        path.push(key.to_string());
        let in_key = contains(k.and_then(|k| k.span()), offset);
        let found = match item {
            Item::Table(t) => find_in_table(t, offset, path) || in_key,
            Item::Value(Value::InlineTable(t)) => {
                find_in_table(&t.clone().into_table(), offset, path)
                    || in_key
                    || contains(item.span(), offset)
            }
            _ => in_key || contains(item.span(), offset),
        };
        if found {
            return true;
        }
        path.pop();
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trailing_comment_on_a_section_header_keeps_the_line() {
        let text = "model = \"m.xml\"\n[output]  # frames and telemetry\n\nfps = 0\n";
        assert_eq!(line_of_key(text, "output.fps"), Some(4));
        assert_eq!(line_of_key(text, "model"), Some(1));
        assert_eq!(line_of_key(text, "output.width"), None);
    }

    #[test]
    fn an_offset_names_its_key() {
        let text = "[output]\nwidth = 320\nfps = \"fast\"\n";
        let at = text.find("\"fast\"").unwrap();
        assert_eq!(key_at(text, at).as_deref(), Some("output.fps"));
        let dotted = "output.fps = 3\n";
        assert_eq!(
            key_at(dotted, dotted.find('3').unwrap()).as_deref(),
            Some("output.fps")
        );
    }
}
