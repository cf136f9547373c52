//! A sweep's (or a merge's) `report.html`: the success rate, the provenance, histograms of the
//! runs' worst landing errors, peak latch loads and smallest clearance, failures by cause, and
//! the failed runs with the command that replays each ([`super::failed_runs`]). `runs.jsonl` is
//! streamed twice (ranges, then fixed bins: [`super::run_scan`]), so memory does not grow with
//! the number of runs.

use std::path::Path;

use maud::{html, Markup};

use super::failed_runs::failed_runs;
use super::run_scan::{bin, bin_range, scan, Bins, Metric, Scan, METRICS};
use super::{Judgement, Summary, SweepError};
use crate::output::page::histogram::{histogram, Histogram};
use crate::output::page::html::{
    column, document, facts, fixed, kpis, notes, num, plain, section, table, Cell, Column,
};

/// What a sweep's page is made of.
#[derive(Debug, Clone, Copy)]
pub struct SweepPageInput<'a> {
    /// The sweep's summary (`summary.json`); runs are judged at its tolerances.
    pub summary: &'a Summary,
    /// Its `runs.jsonl`, read twice.
    pub runs_jsonl: &'a Path,
    /// The folder as the user named it, for the replay commands (`walk --replay
    /// DIR/runs.jsonl:INDEX`).
    pub replay_dir: &'a str,
    /// Things the user should know (e.g. a merge's notes).
    pub notes: &'a [String],
    /// Whether the sweep was merged from shards (the title says so).
    pub merged: bool,
}

/// The page of a sweep, one self-contained HTML document (inline style and SVG, no script).
pub fn sweep_page(input: &SweepPageInput<'_>) -> Result<String, SweepError> {
    let s = input.summary;
    let judge = judgement(s);
    let scan = scan(input.runs_jsonl, &judge)?;
    let bins = bin(input.runs_jsonl, &judge, &scan.ranges)?;
    let sections = [
        ("Provenance", Some(provenance(s))),
        (
            "Distributions",
            Some(distributions(s, &scan, &bins, &judge)),
        ),
        ("Failures by cause", Some(causes(s, &scan))),
        (
            "Failed runs",
            failed_runs(s, input.replay_dir, &scan, &judge),
        ),
        ("Notes", notes(input.notes)),
    ];
    let shown = sections
        .into_iter()
        .filter_map(|(title, body)| Some((title, body?)));
    let body = html! {
        (header(input))
        @for (n, (title, body)) in (1..).zip(shown) { (section(n, title, body)) }
        footer {
            "Written by stationarm " (env!("CARGO_PKG_VERSION")) ". The numbers are those of "
            a href="summary.json" { "summary.json" } ", from " a href="runs.jsonl" { "runs.jsonl" }
            " and " a href="sweep.json" { "sweep.json" } "."
        }
    };
    let kind = if input.merged {
        "Merged sweep"
    } else {
        "Sweep"
    };
    let title = format!("{kind}: {} runs of {}", s.runs, s.provenance.scenario);
    Ok(document(&title, body).into_string())
}

/// How the summary judged its runs.
fn judgement(s: &Summary) -> Judgement {
    Judgement {
        tolerance_mm: s.tolerance_mm,
        tolerance_deg: s.tolerance_deg,
        clearance_mm: s.clearance_mm,
    }
}

fn header(input: &SweepPageInput<'_>) -> Markup {
    let s = input.summary;
    let failed = s.runs - s.successes;
    let bad = |b: bool| if b { "big bad" } else { "big" };
    let kind = if input.merged {
        "merged sweep"
    } else {
        "sweep"
    };
    let scenario = Path::new(&s.provenance.scenario)
        .file_name()
        .map_or(s.provenance.scenario.as_str(), |f| {
            f.to_str().unwrap_or_default()
        });
    let rate = html! { (fixed(s.success_rate * 100.0, 1)) " %" };
    let figures = [
        (
            "success rate",
            rate,
            if failed == 0 { "big ok" } else { "big bad" },
        ),
        ("runs", html! { (s.runs) }, "big"),
        ("succeeded", html! { (s.successes) }, "big"),
        ("failed", html! { (failed) }, bad(failed > 0)),
    ];
    html! {
        header.title {
            div.kicker { "stationarm · " (kind) " report" }
            h1 { "Sweep of " span.route { (scenario) } }
            p.lede { (s.runs) " runs on perturbed stations · model " (s.provenance.model) }
        }
        (kpis("success", &figures))
        p {
            "A run succeeds when every step latched within " (plain(s.tolerance_mm)) " mm and "
            (plain(s.tolerance_deg)) " deg, its clearance to the station never fell below "
            (plain(s.clearance_mm)) " mm, and nothing touched."
        }
    }
}

fn provenance(s: &Summary) -> Markup {
    let p = &s.provenance;
    let b = &p.bounds;
    let judged = html! {
        "landing ≤ " (plain(s.tolerance_mm)) " mm and ≤ " (plain(s.tolerance_deg))
        " deg, clearance ≥ " (plain(s.clearance_mm)) " mm"
        @if (s.tolerance_mm, s.tolerance_deg) != (p.tolerance_mm, p.tolerance_deg) {
            " (the sweep itself used " (plain(p.tolerance_mm)) " mm / " (plain(p.tolerance_deg))
            " deg)"
        }
    };
    let shard = if p.shard.count == 1 {
        "all (one shard)".to_string()
    } else {
        format!("{} ({} shards)", p.shard_text(), p.shard.count)
    };
    let mut bounds = format!(
        "sockets ±{} mm, ±{} deg · encoder bias ±{} deg · servo gain ±{} %",
        plain(b.socket_mm),
        plain(b.socket_deg),
        plain(b.joint_deg),
        plain(b.gain * 100.0)
    );
    if b.camera_mm != 0.0 || b.camera_deg != 0.0 {
        bounds.push_str(&format!(
            " · foot cameras ±{} mm, ±{} deg",
            plain(b.camera_mm),
            plain(b.camera_deg)
        ));
    }
    if b.pixel_noise != 0.0 {
        bounds.push_str(&format!(" · pixel noise σ {}", plain(b.pixel_noise)));
    }
    let code = |s: &str| html! { code { (s) } };
    let items = [
        ("Program", html! { (p.program) }),
        ("Scenario", code(&p.scenario)),
        ("Scenario SHA-256", code(&p.scenario_sha256)),
        ("Model", code(&p.model)),
        ("Seed", html! { (p.seed) }),
        (
            "Runs",
            html! { (s.runs) " recorded of " (p.runs) " in the sweep" },
        ),
        ("Shard", html! { (shard) }),
        ("Perturbation bounds", html! { (bounds) }),
        ("Docking sensed by", html! { (p.sensing.as_str()) }),
        ("Success judged at", judged),
        (
            "Completed",
            html! { (s.completed) " runs latched every step" },
        ),
    ];
    facts("facts", &items)
}

fn distributions(s: &Summary, scan: &Scan, bins: &Bins, judge: &Judgement) -> Markup {
    html! {
        div.hists {
            @for (i, m) in METRICS.iter().enumerate() {
                // A metric no run has (`lo > hi`) has no histogram.
                @if scan.ranges[i].0 <= scan.ranges[i].1 {
                    (metric_figure(i, m, scan, bins, judge))
                }
            }
        }
        @if let Some(q) = quantiles(s) { (q) }
    }
}

/// The histogram of metric `i`, `m`, with its caption.
fn metric_figure(i: usize, m: &Metric, scan: &Scan, bins: &Bins, judge: &Judgement) -> Markup {
    let (lo, hi) = bin_range(scan.ranges[i]);
    let limit = (m.limit)(judge);
    let h = Histogram {
        title: m.title,
        unit: m.unit,
        lo,
        hi,
        ok: &bins.ok[i],
        failed: &bins.failed[i],
        marker: limit.map(|(v, above)| {
            let what = if above { "tolerance" } else { "margin" };
            (v, format!("{what} {} {}", plain(v), m.unit))
        }),
    };
    let note = match limit {
        Some((v, true)) => format!(
            "{} runs above the tolerance of {} {}",
            bins.beyond[i],
            plain(v),
            m.unit
        ),
        Some((v, false)) => format!(
            "{} runs below the margin of {} {}",
            bins.beyond[i],
            plain(v),
            m.unit
        ),
        None => "no limit judged".to_string(),
    };
    let (first, last) = scan.ranges[i];
    html! {
        figure.histogram data-metric=(i) {
            (histogram(&h))
            figcaption {
                "Per run, " (num(first)) " to " (num(last)) " " (m.unit) "; " (note)
                ". Blue: successful runs, red: failed."
            }
        }
    }
}

/// The quantiles table's columns.
const QUANTILES_HEAD: [Column; 4] = [
    column("Per run", "", ""),
    column("Median", "", ""),
    column("Tail", "", "95th percentile (5th for clearance)"),
    column("Extreme", "", ""),
];

fn quantiles(s: &Summary) -> Option<Markup> {
    let high = [
        ("Worst landing position error", "mm", s.landing_position_mm),
        (
            "Worst landing orientation error",
            "deg",
            s.landing_orientation_deg,
        ),
        ("Peak latch force", "N", s.latch_force_n),
        ("Peak latch torque", "N·m", s.latch_torque_nm),
        (
            "Camera's worst estimate error at the last look",
            "mm",
            s.last_look_error_mm,
        ),
        (
            "Camera's worst estimate error at the last look",
            "deg",
            s.last_look_error_deg,
        ),
    ];
    let mut rows: Vec<Vec<Cell>> = high
        .iter()
        .filter_map(|(name, unit, d)| {
            d.map(|d| {
                vec![
                    Cell::text(format!("{name} ({unit})")),
                    Cell::num(num(d.median)),
                    Cell::num(format!("p95 {}", num(d.p95))),
                    Cell::num(format!("max {}", num(d.max))),
                ]
            })
        })
        .collect();
    if let Some(c) = s.min_clearance_mm {
        rows.push(vec![
            Cell::text("Smallest clearance (mm)"),
            Cell::num(num(c.median)),
            Cell::num(format!("p5 {}", num(c.p05))),
            Cell::num(format!("min {}", num(c.min))),
        ]);
    }
    if rows.is_empty() {
        return None;
    }
    Some(html! {
        h3 { "Quantiles (nearest rank, from summary.json)" }
        (table("quantiles", &QUANTILES_HEAD, rows))
    })
}

/// The causes table's columns.
const CAUSES_HEAD: [Column; 4] = [
    column("Cause", "", ""),
    column("Runs", "", ""),
    column("Share", "", "of all runs"),
    column("e.g. runs", "", "the smallest run indices"),
];

fn causes(s: &Summary, scan: &Scan) -> Markup {
    if s.failures.is_empty() {
        return html! { p { "No run failed." } };
    }
    let rows = s.failures.iter().map(|(kind, n)| {
        let examples = scan.examples.get(kind).map_or_else(String::new, |v| {
            v.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
        });
        let share = fixed(*n as f64 / s.runs.max(1) as f64 * 100.0, 1);
        vec![
            Cell::text(html! { code { (kind) } }),
            Cell::num(n),
            Cell::num(format!("{share} %")),
            Cell::text(examples),
        ]
    });
    table("causes", &CAUSES_HEAD, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{summarize, Provenance, RunRecord};

    /// A record of run `run`: a success, or a failure of `kind` with `error`.
    fn record(run: u64, failure: Option<(&str, &str)>) -> String {
        let rec = RunRecord {
            run,
            seed: 100 + run,
            completed: failure.is_none(),
            success: failure.is_none(),
            steps: 2,
            failed_step: failure.map(|_| 2),
            failure: failure.map(|(k, _)| k.to_string()),
            error: failure.map(|(_, e)| e.to_string()),
            max_landing_position_mm: Some(0.1 + run as f64 * 0.01),
            max_landing_orientation_deg: Some(0.01),
            peak_latch_force_n: Some(1.0 + run as f64),
            peak_latch_torque_nm: Some(0.1),
            min_clearance_mm: Some(9.0 - run as f64),
            min_self_clearance_mm: Some(20.0),
            unexpected_contacts: 0,
            max_last_look_error_mm: None,
            max_last_look_error_deg: None,
        };
        serde_json::to_string(&rec).unwrap() + "\n"
    }

    /// The page of three runs, two failed with crafted kinds and messages, of a sweep whose
    /// scenario and model names are crafted, with a crafted note.
    fn crafted_page() -> String {
        let dir = tempfile::tempdir().unwrap();
        let runs = dir.path().join("runs.jsonl");
        let text = record(0, None)
            + &record(
                1,
                Some(("<b>kind&", "missed <script>alert(\"x\")</script> & more")),
            )
            + &record(2, Some(("planning", "\"quoted\" <i>")));
        std::fs::write(&runs, text).unwrap();
        let provenance: Provenance = serde_json::from_str(
            r#"{"program":"stationarm <0.1>","scenario":"dir/<s>&\"q\".toml",
            "scenario_sha256":"ab<cd>","model":"m&<1>.xml","seed":7,"runs":3,
            "bounds":{"socket_mm":1,"socket_deg":0.5,"joint_deg":0.1,"gain":0.05},
            "tolerance_mm":0.5,"tolerance_deg":0.2,"clearance_mm":5,
            "shard":{"index":0,"count":1}}"#,
        )
        .unwrap();
        let judge = Judgement {
            tolerance_mm: 0.5,
            tolerance_deg: 0.2,
            clearance_mm: 5.0,
        };
        let summary = summarize(&runs, provenance, &judge).unwrap();
        sweep_page(&SweepPageInput {
            summary: &summary,
            runs_jsonl: &runs,
            replay_dir: "out/<d>&\"x\"",
            notes: &["merged <note> & \"more\"".into()],
            merged: true,
        })
        .unwrap()
    }

    #[test]
    fn crafted_names_messages_and_notes_from_runs_jsonl_come_out_escaped() {
        let page = crafted_page();
        for raw in [
            "<script>",
            "<b>kind",
            "<i>",
            "<s>",
            "<note>",
            "<d>",
            "<0.1>",
            "<cd>",
            "m&<1>",
            "\"quoted\"",
            "& more",
            "<d>&",
        ] {
            assert!(!page.contains(raw), "{raw} unescaped");
        }
        for escaped in [
            "missed &lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; more",
            "&lt;b&gt;kind&amp;",
            "&quot;quoted&quot; &lt;i&gt;",
            "m&amp;&lt;1&gt;.xml",
            "merged &lt;note&gt; &amp; &quot;more&quot;",
        ] {
            assert!(page.contains(escaped), "no {escaped}");
        }
        for run in [1, 2] {
            let replay = format!("out/&lt;d&gt;&amp;&quot;x&quot;/runs.jsonl:{run}");
            assert!(page.contains(&replay), "no replay of run {run}");
        }
        assert!(page.contains("id=\"failed-runs\"") && page.contains("id=\"notes\""));
        assert_eq!(page.matches("<svg class=\"hist\"").count(), 5);
    }
}
