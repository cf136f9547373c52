//! A sweep's histograms as inline SVG: counts of successful and failed runs per bin, stacked,
//! with an optional threshold line. Written with maud like the rest of the page.

use maud::{html, Markup};

use super::html::num;
use super::svg::Px;

/// A histogram: counts of successful and failed runs per bin over `[lo, hi]`.
pub struct Histogram<'a> {
    /// The quantity, e.g. `worst landing position error`.
    pub title: &'a str,
    /// Its unit, e.g. `mm`.
    pub unit: &'a str,
    /// Lower edge of the first bin.
    pub lo: f64,
    /// Upper edge of the last bin.
    pub hi: f64,
    /// Successful runs per bin.
    pub ok: &'a [u64],
    /// Failed runs per bin.
    pub failed: &'a [u64],
    /// A threshold drawn as a vertical line with its label, when it is within `[lo, hi]`.
    pub marker: Option<(f64, String)>,
}

const HIST_W: f64 = 480.0;
const HIST_H: f64 = 200.0;

/// The histogram as `<svg class="hist">`, bars stacked (successes below, failures above).
pub fn histogram(h: &Histogram<'_>) -> Markup {
    let (left, right, top, bottom) = (44.0, 12.0, 14.0, 34.0);
    let (pw, ph) = (HIST_W - left - right, HIST_H - top - bottom);
    let most =
        h.ok.iter()
            .zip(h.failed)
            .map(|(a, b)| a + b)
            .max()
            .unwrap_or(0)
            .max(1);
    let bw = pw / h.ok.len().max(1) as f64;
    let height = |n: u64| n as f64 / most as f64 * ph;
    let base = Px(top + ph);
    html! {
        svg.hist viewBox=(format!("0 0 {HIST_W} {HIST_H}")) xmlns="http://www.w3.org/2000/svg"
            role="img" aria-label={ "histogram of " (h.title) } {
            g stroke="#c3c9d1" {
                line x1=(left) y1=(top) x2=(left) y2=(base) {}
                line x1=(left) y1=(base) x2=(Px(left + pw)) y2=(base) {}
            }
            @for (i, (ok, failed)) in h.ok.iter().zip(h.failed).enumerate() {
                @let (x, hk, hf) = (Px(left + i as f64 * bw + 0.5), height(*ok), height(*failed));
                @if *ok > 0 {
                    rect.ok x=(x) y=(Px(top + ph - hk)) width=(Px(bw - 1.0)) height=(Px(hk))
                        fill="#1f4e8c" { title { (ok) " successful" } }
                }
                @if *failed > 0 {
                    rect.failed x=(x) y=(Px(top + ph - hk - hf)) width=(Px(bw - 1.0))
                        height=(Px(hf)) fill="#b3261e" { title { (failed) " failed" } }
                }
            }
            (hist_axes(h, most, (left, top, pw, ph)))
        }
    }
}

fn hist_axes(h: &Histogram<'_>, most: u64, (left, top, pw, ph): (f64, f64, f64, f64)) -> Markup {
    let marker = h
        .marker
        .as_ref()
        .filter(|(v, _)| *v >= h.lo && *v <= h.hi && h.hi > h.lo);
    html! {
        g font-size="12" fill="#5b6575" {
            text x=(Px(left - 5.0)) y=(Px(top + 4.0)) text-anchor="end" { (most) }
            text x=(Px(left - 5.0)) y=(Px(top + ph + 4.0)) text-anchor="end" { "0" }
            @for (f, anchor) in [(0.0, "start"), (0.5, "middle"), (1.0, "end")] {
                text x=(Px(left + f * pw)) y=(Px(top + ph + 14.0)) text-anchor=(anchor) {
                    (num(h.lo + f * (h.hi - h.lo)))
                }
            }
            text x=(Px(left + pw / 2.0)) y=(Px(top + ph + 29.0)) text-anchor="middle" {
                (h.title) " (" (h.unit) ")"
            }
            @if let Some((v, label)) = marker {
                @let x = left + (v - h.lo) / (h.hi - h.lo) * pw;
                @let (anchor, dx) = if x > left + pw * 0.7 {
                    ("end", -4.0)
                } else {
                    ("start", 4.0)
                };
                line x1=(Px(x)) y1=(top) x2=(Px(x)) y2=(Px(top + ph)) stroke="#b3261e"
                    stroke-dasharray="4 3" {}
                text x=(Px(x + dx)) y=(Px(top + 10.0)) fill="#b3261e" text-anchor=(anchor) {
                    (label)
                }
            }
        }
    }
}
