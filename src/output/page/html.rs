//! HTML building blocks of the pages, as maud templates: numbers for people, relative links,
//! the page shell with its inline style, facts, tables, sections, key figures and notes. Text
//! spliced into a template is escaped by construction; only [`Markup`] (a template's output)
//! goes in as it is.

use std::fmt::Write;

use maud::{html, Markup, PreEscaped, Render, DOCTYPE};

/// The pages' style sheet, inlined into every page.
const STYLE: &str = include_str!("style.css");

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

/// A whole page: `title` and `body` in a document with the inline style.
pub fn document(title: &str, body: Markup) -> Markup {
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                meta name="generator" content=(concat!("stationarm ", env!("CARGO_PKG_VERSION")));
                title { (title) }
                // The crate's own style sheet, not input: written as it is.
                style { (PreEscaped(STYLE)) }
            }
            body { main { (body) } }
        }
    }
}

/// A definition list of `(term, value)` pairs.
pub fn facts(class: &str, items: &[(&str, Markup)]) -> Markup {
    html! {
        dl class=(class) {
            @for (term, value) in items {
                dt { (term) }
                dd { (value) }
            }
        }
    }
}

/// A table cell: its content and its class (`""` for none).
pub struct Cell {
    /// Content.
    pub html: Markup,
    /// Class attribute.
    pub class: &'static str,
}

impl Cell {
    /// A number cell (right-aligned): `content` is text (escaped) or [`Markup`].
    pub fn num(content: impl Render) -> Cell {
        Cell {
            html: content.render(),
            class: "n",
        }
    }

    /// A text cell.
    pub fn text(content: impl Render) -> Cell {
        Cell {
            html: content.render(),
            class: "",
        }
    }

    /// A cell marked bad (`bad: true`) or good.
    pub fn flag(content: impl Render, bad: bool) -> Cell {
        Cell {
            html: content.render(),
            class: if bad { "bad" } else { "ok" },
        }
    }
}

/// A table column's header.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Its title.
    pub title: &'static str,
    /// Its unit, set small after the title (`""`: none).
    pub unit: &'static str,
    /// What it means, the header's tooltip (`""`: none).
    pub tip: &'static str,
}

/// The column `title`, in `unit`, meaning `tip` (`""` for no unit, no tooltip).
pub const fn column(title: &'static str, unit: &'static str, tip: &'static str) -> Column {
    Column { title, unit, tip }
}

/// A table with header `head` and `rows`; a column whose first row's cell has a class gets
/// class `n` on its header too (numbers align right).
pub fn table(class: &str, head: &[Column], rows: impl IntoIterator<Item = Vec<Cell>>) -> Markup {
    let rows: Vec<Vec<Cell>> = rows.into_iter().collect();
    let align = |i: usize| {
        rows.first()
            .and_then(|r| r.get(i))
            .is_some_and(|c| !c.class.is_empty())
            .then_some("n")
    };
    let some = |text: &'static str| (!text.is_empty()).then_some(text);
    html! {
        div.scroll {
            table class=(class) {
                thead {
                    tr {
                        @for (i, c) in head.iter().enumerate() {
                            th class=[align(i)] title=[some(c.tip)] {
                                (c.title)
                                @if !c.unit.is_empty() { span.u { (c.unit) } }
                            }
                        }
                    }
                }
                tbody {
                    @for row in &rows {
                        tr { @for c in row { td class=[some(c.class)] { (c.html) } } }
                    }
                }
            }
        }
    }
}

/// A numbered section: `<section id=…><h2>N title</h2>body</section>`, its id the title in
/// lower case with dashes for spaces.
pub fn section(n: usize, title: &str, body: Markup) -> Markup {
    let id = title.to_lowercase().replace(' ', "-");
    html! {
        section id=(id) {
            h2 { span.no { (n) } (title) }
            (body)
        }
    }
}

/// A row of key figures: `(label, value, class)`.
pub fn kpis(id: &str, items: &[(&str, Markup, &str)]) -> Markup {
    html! {
        div.kpis id=(id) {
            @for (label, value, class) in items {
                div {
                    div class=(class) { (value) }
                    div.label { (label) }
                }
            }
        }
    }
}

/// A list of notes (`<ul class="notes">`), or none when there are none.
pub fn notes(notes: &[String]) -> Option<Markup> {
    (!notes.is_empty()).then(|| html! { ul.notes { @for n in notes { li { (n) } } } })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_are_an_escaped_list_or_nothing() {
        assert!(notes(&[]).is_none());
        assert_eq!(
            notes(&["a <b>".into(), "c".into()]).unwrap().into_string(),
            "<ul class=\"notes\"><li>a &lt;b&gt;</li><li>c</li></ul>"
        );
    }

    #[test]
    fn text_is_escaped_everywhere_and_markup_kept() {
        let crafted = r#"<a href="x">&'</a>"#;
        let escaped = "&lt;a href=&quot;x&quot;&gt;&amp;'&lt;/a&gt;";
        let page = document(crafted, html! { p { (crafted) } }).into_string();
        assert_eq!(page.matches(escaped).count(), 2, "{page}");
        let block = section(
            3,
            crafted,
            facts("facts", &[(crafted, html! { code { "c" } })]),
        );
        let block = block.into_string();
        assert_eq!(block.matches(escaped).count(), 2, "{block}");
        assert!(block.contains("<dd><code>c</code></dd>"), "{block}");
        let cells = [Cell::text(crafted), Cell::num(html! { b { "1" } })];
        let t = table("t", &[column(crafted, "mm", crafted)], [Vec::from(cells)]);
        let t = t.into_string();
        assert!(
            t.contains(&format!(
                "<th title=\"{escaped}\">{escaped}<span class=\"u\">mm</span></th>"
            )),
            "{t}"
        );
        assert!(
            t.contains(&format!(
                "<tr><td>{escaped}</td><td class=\"n\"><b>1</b></td></tr>"
            )),
            "{t}"
        );
        let k = kpis("k", &[(crafted, html! { (crafted) }, "big")]).into_string();
        assert_eq!(k.matches(escaped).count(), 2, "{k}");
    }

    #[test]
    fn a_column_of_numbers_aligns_its_header_right() {
        let head = [column("a", "", ""), column("b", "", "")];
        let t = table("t", &head, [vec![Cell::text("x"), Cell::num(1)]]).into_string();
        assert!(
            t.contains("<tr><th>a</th><th class=\"n\">b</th></tr>"),
            "{t}"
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
