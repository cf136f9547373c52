//! HTML building blocks of the pages: escaping, numbers for people, relative links, the page
//! shell with its inline style, and small tables.

use std::fmt::Write;

/// The pages' style sheet, inlined into every page.
const STYLE: &str = include_str!("style.css");

/// `text` with the HTML special characters (`& < > " '`) replaced by entities, safe in element
/// content and in quoted attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// A relative path as a URL for `src`/`href`: every byte but unreserved characters and `/`
/// percent-encoded (so `#`, `?`, `%` and spaces in names stay part of the path).
pub fn url(rel: &str) -> String {
    let mut out = String::with_capacity(rel.len());
    for b in rel.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(char::from(b));
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

/// `v` with three significant digits: fixed notation from 0.001 up, scientific below
/// (`3.32e-4`); `–` for non-finite values.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if a < 1e-3 {
        return format!("{v:.2e}");
    }
    // The exponent after rounding to three digits (9.9956 rounds to 10.0).
    let exponent = (a / (1.0 - 5e-4)).log10().floor() as i32;
    let decimals = (2 - exponent).clamp(0, 6) as usize;
    format!("{v:.decimals$}")
}

/// `v` as a setting is written: the shortest text that reads back as `v` (`0.5`, `3`).
pub fn plain(v: f64) -> String {
    format!("{v}")
}

/// `v` rounded to `decimals`.
pub fn fixed(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "–".into()
    }
}

/// A whole page: `title` (escaped here) and `body` (HTML) in a document with the inline style.
pub fn document(title: &str, body: &str) -> String {
    let mut out = String::with_capacity(body.len() + STYLE.len() + 512);
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str("<meta name=\"generator\" content=\"stationarm ");
    out.push_str(env!("CARGO_PKG_VERSION"));
    let _ = write!(
        out,
        "\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<main>\n",
        escape(title)
    );
    out.push_str(body);
    out.push_str("</main>\n</body>\n</html>\n");
    out
}

/// A definition list of `(term, value HTML)` pairs.
pub fn facts(class: &str, items: &[(&str, String)]) -> String {
    let mut out = format!("<dl class=\"{class}\">\n");
    for (term, value) in items {
        let _ = writeln!(out, "<dt>{}</dt><dd>{value}</dd>", escape(term));
    }
    out.push_str("</dl>\n");
    out
}

/// A table cell: its HTML and its class (`""` for none).
pub struct Cell {
    /// Content, HTML.
    pub html: String,
    /// Class attribute.
    pub class: &'static str,
}

impl Cell {
    /// A number cell (right-aligned).
    pub fn num(html: String) -> Cell {
        Cell { html, class: "n" }
    }

    /// A text cell.
    pub fn text(html: String) -> Cell {
        Cell { html, class: "" }
    }

    /// A cell marked bad (`bad: true`) or good.
    pub fn flag(html: String, bad: bool) -> Cell {
        Cell {
            html,
            class: if bad { "bad" } else { "ok" },
        }
    }
}

/// A table with header cells `head` (HTML, with `title` tooltips) and `rows`; a column whose
/// first row's cell has a class gets it on its header too (numbers align right).
pub fn table(
    class: &str,
    head: &[(&str, &str)],
    rows: impl IntoIterator<Item = Vec<Cell>>,
) -> String {
    let rows: Vec<Vec<Cell>> = rows.into_iter().collect();
    let mut out = format!("<div class=\"scroll\"><table class=\"{class}\">\n<thead><tr>");
    for (i, (h, tip)) in head.iter().enumerate() {
        let align = rows.first().and_then(|r| r.get(i)).map_or("", |c| {
            if c.class.is_empty() {
                ""
            } else {
                " class=\"n\""
            }
        });
        let tip = if tip.is_empty() {
            String::new()
        } else {
            format!(" title=\"{}\"", escape(tip))
        };
        let _ = write!(out, "<th{align}{tip}>{h}</th>");
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in rows {
        out.push_str("<tr>");
        for c in row {
            if c.class.is_empty() {
                let _ = write!(out, "<td>{}</td>", c.html);
            } else {
                let _ = write!(out, "<td class=\"{}\">{}</td>", c.class, c.html);
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table></div>\n");
    out
}

/// A numbered section: `<section id=…><h2>N title</h2>html</section>`.
pub fn section(n: usize, title: &str, html: &str) -> String {
    let id = title.to_lowercase().replace(' ', "-");
    format!(
        "<section id=\"{id}\">\n<h2><span class=\"no\">{n}</span>{}</h2>\n{html}</section>\n",
        escape(title)
    )
}

/// A row of key figures: `(label, value HTML, class)`.
pub fn kpis(id: &str, items: &[(&str, String, &str)]) -> String {
    let mut out = format!("<div class=\"kpis\" id=\"{id}\">");
    for (label, value, class) in items {
        let _ = write!(
            out,
            "<div><div class=\"{class}\">{value}</div><div class=\"label\">{}</div></div>",
            escape(label)
        );
    }
    out.push_str("</div>\n");
    out
}

/// A list of notes (`<ul class="notes">`), or nothing when there are none.
pub fn notes(notes: &[String]) -> String {
    if notes.is_empty() {
        return String::new();
    }
    let items: String = notes
        .iter()
        .map(|n| format!("<li>{}</li>", escape(n)))
        .collect();
    format!("<ul class=\"notes\">{items}</ul>\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_are_an_escaped_list_or_nothing() {
        assert_eq!(notes(&[]), "");
        assert_eq!(
            notes(&["a <b>".into(), "c".into()]),
            "<ul class=\"notes\"><li>a &lt;b&gt;</li><li>c</li></ul>\n"
        );
    }

    #[test]
    fn escapes_every_special_character() {
        assert_eq!(
            escape(r#"<a href="x">&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
    }

    #[test]
    fn urls_keep_slashes_and_encode_the_rest() {
        assert_eq!(url("plots/step 01#.svg"), "plots/step%2001%23.svg");
    }

    #[test]
    fn numbers_have_three_significant_digits() {
        assert_eq!(num(9.9956), "10.0");
        assert_eq!(num(0.09982), "0.0998");
        assert_eq!(num(123.4), "123");
        assert_eq!(num(0.000332), "3.32e-4");
        assert_eq!(num(0.0), "0");
    }
}
