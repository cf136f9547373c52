//! A sweep's (or a merge's) `report.html`: the success rate, the provenance, histograms of the
//! runs' worst landing errors, peak latch loads and smallest clearance, failures by cause, and
//! the failed runs with the command that replays each ([`super::failed_runs`]). `runs.jsonl` is
//! streamed twice (ranges, then fixed bins: [`super::run_scan`]), so memory does not grow with
//! the number of runs.

use std::fmt::Write;
use std::path::Path;

use super::failed_runs::failed_runs;
use super::run_scan::{bin, bin_range, scan, Bins, Scan, METRICS};
use super::{Judgement, Summary, SweepError};
use crate::output::page::html::{document, escape, facts, fixed, notes, num, plain, table, Cell};
use crate::output::page::svg::{histogram, Histogram};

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
    let mut body = header(input);
    let sections = [
        ("Provenance", provenance(s)),
        ("Distributions", distributions(s, &scan, &bins, &judge)),
        ("Failures by cause", causes(s, &scan)),
        (
            "Failed runs",
            failed_runs(s, input.replay_dir, &scan, &judge),
        ),
        ("Notes", notes(input.notes)),
    ];
    let mut n = 0;
    for (title, html) in sections.iter().filter(|(_, h)| !h.is_empty()) {
        n += 1;
        let id = title.to_lowercase().replace(' ', "-");
        let _ = write!(body, "<section id=\"{id}\">\n<h2><span class=\"no\">{n}</span>{title}</h2>\n{html}</section>\n");
    }
    let _ = writeln!(body, "<footer>Written by stationarm {}. The numbers are those of <a href=\"summary.json\">summary.json</a>, from <a href=\"runs.jsonl\">runs.jsonl</a> and <a href=\"sweep.json\">sweep.json</a>.</footer>", env!("CARGO_PKG_VERSION"));
    let kind = if input.merged {
        "Merged sweep"
    } else {
        "Sweep"
    };
    Ok(document(
        &format!("{kind}: {} runs of {}", s.runs, s.provenance.scenario),
        &body,
    ))
}

/// How the summary judged its runs.
fn judgement(s: &Summary) -> Judgement {
    Judgement {
        tolerance_mm: s.tolerance_mm,
        tolerance_deg: s.tolerance_deg,
        clearance_mm: s.clearance_mm,
    }
}

fn header(input: &SweepPageInput<'_>) -> String {
    let s = input.summary;
    let failed = s.runs - s.successes;
    let rate_class = if failed == 0 { "big ok" } else { "big bad" };
    let kind = if input.merged {
        "merged sweep"
    } else {
        "sweep"
    };
    let kpi = |label: &str, value: String, class: &str| {
        format!("<div><div class=\"{class}\">{value}</div><div class=\"label\">{label}</div></div>")
    };
    format!(
        "<header class=\"title\">\n<div class=\"kicker\">stationarm · {kind} report</div>\n<h1>Sweep of <span class=\"route\">{}</span></h1>\n<p class=\"lede\">{} runs on perturbed stations · model {}</p>\n</header>\n<div class=\"kpis\" id=\"success\">{}{}{}{}</div>\n<p>A run succeeds when every step latched within {} mm and {} deg, its clearance to the station never fell below {} mm, and nothing touched.</p>\n",
        escape(Path::new(&s.provenance.scenario).file_name().map_or(s.provenance.scenario.as_str(), |f| f.to_str().unwrap_or_default())),
        s.runs,
        escape(&s.provenance.model),
        kpi("success rate", format!("{} %", fixed(s.success_rate * 100.0, 1)), rate_class),
        kpi("runs", s.runs.to_string(), "big"),
        kpi("succeeded", s.successes.to_string(), "big"),
        kpi("failed", failed.to_string(), if failed == 0 { "big" } else { "big bad" }),
        plain(s.tolerance_mm),
        plain(s.tolerance_deg),
        plain(s.clearance_mm)
    )
}

fn provenance(s: &Summary) -> String {
    let p = &s.provenance;
    let b = &p.bounds;
    let mut judged = format!(
        "landing ≤ {} mm and ≤ {} deg, clearance ≥ {} mm",
        plain(s.tolerance_mm),
        plain(s.tolerance_deg),
        plain(s.clearance_mm)
    );
    if (s.tolerance_mm, s.tolerance_deg) != (p.tolerance_mm, p.tolerance_deg) {
        let _ = write!(
            judged,
            " (the sweep itself used {} mm / {} deg)",
            plain(p.tolerance_mm),
            plain(p.tolerance_deg)
        );
    }
    let shard = if p.shard.count == 1 {
        "all (one shard)".to_string()
    } else {
        format!("{} ({} shards)", p.shard_text(), p.shard.count)
    };
    let items = [
        ("Program", escape(&p.program)),
        ("Scenario", format!("<code>{}</code>", escape(&p.scenario))),
        (
            "Scenario SHA-256",
            format!("<code>{}</code>", escape(&p.scenario_sha256)),
        ),
        ("Model", format!("<code>{}</code>", escape(&p.model))),
        ("Seed", p.seed.to_string()),
        (
            "Runs",
            format!("{} recorded of {} in the sweep", s.runs, p.runs),
        ),
        ("Shard", shard),
        (
            "Perturbation bounds",
            format!(
                "sockets ±{} mm, ±{} deg · encoder bias ±{} deg · servo gain ±{} %",
                plain(b.socket_mm),
                plain(b.socket_deg),
                plain(b.joint_deg),
                plain(b.gain * 100.0)
            ),
        ),
        ("Success judged at", judged),
        (
            "Completed",
            format!("{} runs latched every step", s.completed),
        ),
    ];
    facts("facts", &items)
}

fn distributions(s: &Summary, scan: &Scan, bins: &Bins, judge: &Judgement) -> String {
    let mut out = String::from("<div class=\"hists\">\n");
    for (i, m) in METRICS.iter().enumerate() {
        if scan.ranges[i].0 > scan.ranges[i].1 {
            continue;
        }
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
                (
                    v,
                    format!(
                        "{} {} {}",
                        if above { "tolerance" } else { "margin" },
                        plain(v),
                        m.unit
                    ),
                )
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
        let _ = writeln!(
            out,
            "<figure class=\"histogram\" data-metric=\"{i}\">{}<figcaption>Per run, {} to {} {}; {note}. Blue: successful runs, red: failed.</figcaption></figure>",
            histogram(&h),
            num(scan.ranges[i].0),
            num(scan.ranges[i].1),
            escape(m.unit)
        );
    }
    out.push_str("</div>\n");
    out + &quantiles(s)
}

fn quantiles(s: &Summary) -> String {
    let high = [
        ("Worst landing position error", "mm", s.landing_position_mm),
        (
            "Worst landing orientation error",
            "deg",
            s.landing_orientation_deg,
        ),
        ("Peak latch force", "N", s.latch_force_n),
        ("Peak latch torque", "N·m", s.latch_torque_nm),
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
            Cell::text("Smallest clearance (mm)".into()),
            Cell::num(num(c.median)),
            Cell::num(format!("p5 {}", num(c.p05))),
            Cell::num(format!("min {}", num(c.min))),
        ]);
    }
    if rows.is_empty() {
        return String::new();
    }
    let head = [
        ("Per run", ""),
        ("Median", ""),
        ("Tail", "95th percentile (5th for clearance)"),
        ("Extreme", ""),
    ];
    format!(
        "<h3>Quantiles (nearest rank, from summary.json)</h3>\n{}",
        table("quantiles", &head, rows)
    )
}

fn causes(s: &Summary, scan: &Scan) -> String {
    if s.failures.is_empty() {
        return "<p>No run failed.</p>\n".into();
    }
    let rows = s.failures.iter().map(|(kind, n)| {
        let examples = scan.examples.get(kind).map_or_else(String::new, |v| {
            v.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
        });
        vec![
            Cell::text(format!("<code>{}</code>", escape(kind))),
            Cell::num(n.to_string()),
            Cell::num(format!(
                "{} %",
                fixed(*n as f64 / s.runs.max(1) as f64 * 100.0, 1)
            )),
            Cell::text(examples),
        ]
    });
    table(
        "causes",
        &[
            ("Cause", ""),
            ("Runs", ""),
            ("Share", "of all runs"),
            ("e.g. runs", "the smallest run indices"),
        ],
        rows,
    )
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
