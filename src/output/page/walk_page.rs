//! A walk's `report.html`: the walk as a lab report — what ran (scenario, model, arm), the
//! station with its sockets and the feet's tracks, a key frame per step, the video, every
//! step's measurements, the plots, the notes, and the failure first when there is one.

use std::fmt::Write;

use super::html::{document, escape, facts, fixed, kpis, notes, num, section, table, url, Cell};
use super::step_table::steps;
use super::svg::{station_views, Scene};
use crate::output::{StepReport, WalkReport};

/// What a walk's page is made of: plain data, all of it already in memory.
#[derive(Debug, Clone, Copy)]
pub struct WalkPageInput<'a> {
    /// The walk's report (`report.json`).
    pub report: &'a WalkReport,
    /// The scenario file the walk came from, as given (`None`: not from a file).
    pub scenario: Option<&'a str>,
    /// The feet's positions over the walk, decimated: foot A xyz, foot B xyz, world, m (from
    /// `telemetry.csv`, see [`feet_track`](super::feet_track)); empty draws the route as
    /// straight lines.
    pub feet_track: &'a [[f64; 6]],
    /// A frame per step: the step number and the frame's path relative to the page (see
    /// [`key_frames`](super::key_frames)); every path must exist.
    pub key_frames: &'a [(usize, String)],
}

/// The page of a walk, one self-contained HTML document (inline style and SVG, no script);
/// the frames, video and plots it shows are referenced relative to the page, from the
/// report's own lists.
pub fn walk_page(input: &WalkPageInput<'_>) -> String {
    let r = input.report;
    let mut body = header(r);
    if let Some(f) = &r.failure {
        body.push_str(&failure(f));
    }
    body.push_str(&key_figures(r));
    let _ = write!(
        body,
        "<div class=\"cols\">\n{}{}</div>\n",
        section(1, "What ran", &what_ran(input)),
        section(2, "The arm", &arm(r))
    );
    let sections: [(&str, String); 6] = [
        ("Station and route", station(input)),
        ("Key frames", key_frames_section(r, input.key_frames)),
        ("Video", video(r)),
        ("Steps", steps(r)),
        ("Plots", plots(r)),
        ("Notes", notes(&r.notes)),
    ];
    let shown = sections.iter().filter(|(_, h)| !h.is_empty());
    for (n, (title, html)) in (3..).zip(shown) {
        body.push_str(&section(n, title, html));
    }
    body.push_str(&footer());
    document(&format!("Walk {}", r.route.join(" → ")), &body)
}

fn header(r: &WalkReport) -> String {
    let route = r
        .route
        .iter()
        .map(|s| escape(s))
        .collect::<Vec<_>>()
        .join(" → ");
    let (badge, class) = match &r.failure {
        Some(f) => (format!("failed at step {}", f.step), "badge bad"),
        None if r.steps.iter().all(|s| s.latched) => ("complete".to_string(), "badge"),
        None => ("incomplete".to_string(), "badge bad"),
    };
    format!(
        "<header class=\"title\">\n<div class=\"kicker\">stationarm · walk report</div>\n<h1>Walk <span class=\"route\">{route}</span><span class=\"{class}\">{}</span></h1>\n<p class=\"lede\">{} s simulated in {} s wall clock · arm of {} joints, planner <code>{}</code> · model <code>{}</code></p>\n</header>\n",
        escape(&badge),
        fixed(r.sim_time_s, 1),
        fixed(r.wall_time_s, 1),
        r.arm.joints.len(),
        escape(&r.arm.planner),
        escape(&r.model)
    )
}

/// The walk's worst figures over its steps.
fn key_figures(r: &WalkReport) -> String {
    let worst = |f: fn(&StepReport) -> f64| r.steps.iter().map(f).reduce(f64::max);
    let least = |f: fn(&StepReport) -> f64| r.steps.iter().map(f).reduce(f64::min);
    let show = |v: Option<f64>, unit: &str| {
        v.map_or_else(
            || "–".into(),
            |v| format!("{} <small>{unit}</small>", num(v)),
        )
    };
    let length = |v: Option<f64>| match v {
        Some(mm) if mm.abs() < 0.1 => show(Some(mm * 1000.0), "µm"),
        _ => show(v, "mm"),
    };
    let latched = r.steps.iter().filter(|s| s.latched).count();
    let planned = r.planned_route.len().saturating_sub(1);
    let contacts: usize = r.steps.iter().map(|s| s.unexpected_contacts).sum();
    kpis(
        "key-figures",
        &[
            (
                "steps latched",
                format!("{latched} <small>of {planned}</small>"),
                if latched == planned {
                    "big ok"
                } else {
                    "big bad"
                },
            ),
            (
                "worst landing error",
                length(worst(|s| s.landing_position_error_mm)),
                "big",
            ),
            (
                "worst landing angle",
                show(worst(|s| s.landing_orientation_error_deg), "deg"),
                "big",
            ),
            (
                "smallest clearance",
                show(least(|s| s.min_clearance_mm), "mm"),
                "big",
            ),
            (
                "peak latch force",
                show(worst(|s| s.peak_latch_force_n), "N"),
                "big",
            ),
            (
                "unexpected contacts",
                contacts.to_string(),
                if contacts == 0 { "big" } else { "big bad" },
            ),
        ],
    )
}

fn failure(f: &crate::output::FailureReport) -> String {
    let holding = match (&f.holding_foot, &f.holding_socket) {
        (Some(foot), Some(s)) => format!(
            "foot {} on socket <code>{}</code>",
            foot.letter().to_uppercase(),
            escape(s)
        ),
        (Some(foot), None) => format!("foot {}", foot.letter().to_uppercase()),
        _ => "no foot".into(),
    };
    let step = if f.step == 0 {
        "before the first step moved".to_string()
    } else {
        format!("step {}", f.step)
    };
    format!(
        "<div class=\"failure\" id=\"failure\" role=\"alert\">\n<h2>The walk failed: {}</h2>\n{}<pre>{}</pre>\n</div>\n",
        escape(&f.kind),
        facts("facts", &[("Where", escape(&step)), ("Kind", format!("<code>{}</code>", escape(&f.kind))), ("Held by", holding)]),
        escape(&f.message)
    )
}

fn what_ran(input: &WalkPageInput<'_>) -> String {
    let r = input.report;
    let code = |s: &str| format!("<code>{}</code>", escape(s));
    let mut items = vec![
        (
            "Scenario",
            input
                .scenario
                .map_or_else(|| "none (built-in defaults or the library)".into(), code),
        ),
        ("Model", code(&r.model)),
        ("Planned route", escape(&r.planned_route.join(" → "))),
        ("Route walked", escape(&r.route.join(" → "))),
        (
            "Planning",
            format!("{} s before any motion", num(r.planning_time_s)),
        ),
        ("Simulated time", format!("{} s", fixed(r.sim_time_s, 2))),
        ("Wall clock", format!("{} s", fixed(r.wall_time_s, 2))),
    ];
    if r.frames > 0 {
        let camera = r.camera.as_deref().map_or_else(String::new, |c| {
            format!(", camera <code>{}</code>", escape(c))
        });
        items.push((
            "Frames",
            format!(
                "{} at {} fps ({} rendered, the rest unchanged){camera}",
                r.frames,
                num(r.fps),
                r.frames_rendered
            ),
        ));
    } else {
        items.push(("Frames", "none rendered".into()));
    }
    facts("facts", &items)
}

fn arm(r: &WalkReport) -> String {
    let a = &r.arm;
    let joints: String = a
        .joints
        .iter()
        .map(|j| format!("<li><code>{}</code></li>", escape(j)))
        .collect();
    let feet = format!(
        "<code>foot_{}</code> (A), <code>foot_{}</code> (B)",
        escape(&a.feet[0]),
        escape(&a.feet[1])
    );
    let items = [
        (
            "Joints",
            format!(
                "{} revolute, foot A to foot B<ol class=\"joints\">{joints}</ol>",
                a.joints.len()
            ),
        ),
        ("Feet", feet),
        (
            "Reach",
            format!("{} m from a foot (straight-line bound)", num(a.reach_m)),
        ),
        ("Planner", format!("<code>{}</code>", escape(&a.planner))),
    ];
    facts("facts", &items)
}

fn station(input: &WalkPageInput<'_>) -> String {
    let r = input.report;
    let scene = Scene {
        sockets: &r.sockets,
        route: &r.route,
        track: input.feet_track,
    };
    let [top, side] = station_views(&scene);
    let mut out = format!(
        "<div class=\"views\">\n<figure>{top}<figcaption>Top view (from +z): x right, y up, m.</figcaption></figure>\n<figure>{side}<figcaption>Side view (from −y): x right, z up, m.</figcaption></figure>\n</div>\n"
    );
    let track = if input.feet_track.is_empty() {
        "<span><i style=\"background:#1f4e8c\"></i>route (no telemetry: straight lines)</span>"
    } else {
        "<span><i style=\"background:#1f77b4\"></i>foot A's track</span><span><i style=\"background:#d9730d\"></i>foot B's track</span>"
    };
    let _ = writeln!(
        out,
        "<p class=\"legend\">{track}<span>● socket on the route</span><span>○ other socket</span><span>◎ start (green ring)</span><span>→ socket axis; ⊙ towards the viewer, × away</span></p>"
    );
    out.push_str("<h3>Sockets</h3>\n");
    out.push_str(&sockets_table(r));
    out
}

fn sockets_table(r: &WalkReport) -> String {
    let rows = r.sockets.iter().map(|s| {
        let visits: Vec<String> = r
            .route
            .iter()
            .enumerate()
            .filter(|(_, n)| **n == s.name)
            .map(|(i, _)| i.to_string())
            .collect();
        vec![
            Cell::text(format!("<code>{}</code>", escape(&s.name))),
            Cell::num(fixed(s.position[0] * 1000.0, 1)),
            Cell::num(fixed(s.position[1] * 1000.0, 1)),
            Cell::num(fixed(s.position[2] * 1000.0, 1)),
            Cell::num(
                format!(
                    "({}, {}, {})",
                    fixed(s.axis[0], 2),
                    fixed(s.axis[1], 2),
                    fixed(s.axis[2], 2)
                )
                .replace("-0.00", "0.00"),
            ),
            Cell::text(if visits.is_empty() {
                "–".into()
            } else {
                visits.join(", ")
            }),
        ]
    });
    let head = [
        ("Socket", ""),
        ("x<span class=\"u\">mm</span>", ""),
        ("y<span class=\"u\">mm</span>", ""),
        ("z<span class=\"u\">mm</span>", ""),
        ("Axis", "latch z, world"),
        ("On route at", "position in the route, 0: start"),
    ];
    table("sockets", &head, rows)
}

fn key_frames_section(r: &WalkReport, frames: &[(usize, String)]) -> String {
    if frames.is_empty() {
        return String::new();
    }
    let mut out = String::from("<div class=\"frames\">\n");
    for (step, path) in frames {
        let what = r.steps.iter().find(|s| s.index == *step).map_or_else(
            || format!("Step {step}"),
            |s| {
                format!(
                    "Step {step}, {} → {}: {}",
                    escape(&s.from),
                    escape(&s.to),
                    if s.latched { "latched" } else { "not latched" }
                )
            },
        );
        let _ = writeln!(
            out,
            "<figure class=\"key-frame\"><a href=\"{src}\"><img src=\"{src}\" alt=\"the last frame of step {step}\"></a><figcaption>{what}</figcaption></figure>",
            src = escape(&url(path))
        );
    }
    out.push_str("</div>\n<p class=\"legend\">The last frame of each step.</p>\n");
    out
}

fn video(r: &WalkReport) -> String {
    if let Some(v) = &r.video {
        let src = escape(&url(v));
        format!("<div class=\"video\"><video src=\"{src}\" controls preload=\"metadata\"></video></div>\n<p class=\"legend\"><a href=\"{src}\">{}</a></p>\n", escape(v))
    } else if let Some(a) = &r.animation {
        format!("<div class=\"video\"><img src=\"{}\" alt=\"the walk, animated\"></div>\n<p class=\"legend\">An animated PNG (no ffmpeg was found for an MP4).</p>\n", escape(&url(a)))
    } else {
        String::new()
    }
}

/// The plots to show: the SVG of each plot the report lists, else its PNG.
fn shown_plots(r: &WalkReport) -> Vec<&str> {
    let mut shown: Vec<&str> = Vec::new();
    for p in &r.plots {
        let stem = p.rsplit_once('.').map_or(p.as_str(), |(s, _)| s);
        let has_svg = r.plots.iter().any(|q| q.strip_suffix(".svg") == Some(stem));
        if p.ends_with(".svg") || (!has_svg && p.ends_with(".png")) {
            shown.push(p);
        }
    }
    shown
}

fn plots(r: &WalkReport) -> String {
    let shown = shown_plots(r);
    if shown.is_empty() {
        return String::new();
    }
    let mut out = String::from("<div class=\"plots\">\n");
    for p in shown {
        let name = p.rsplit('/').next().unwrap_or(p);
        let caption = match name.strip_prefix("step_").and_then(|n| n.split('_').next()) {
            Some(n) => format!(
                "Step {}: joint angles and rates, measured and commanded.",
                n.trim_start_matches('0')
            ),
            None if name.starts_with("landing") => "Landing errors per step.".into(),
            None => escape(name),
        };
        let _ = writeln!(out, "<figure class=\"plot\"><a href=\"{src}\"><img src=\"{src}\" alt=\"{}\"></a><figcaption>{caption}</figcaption></figure>", escape(name), src = escape(&url(p)));
    }
    out.push_str("</div>\n");
    out
}

fn footer() -> String {
    format!(
        "<footer>Written by stationarm {}. The numbers are those of <a href=\"report.json\">report.json</a>; the time series is <a href=\"telemetry.csv\">telemetry.csv</a>.</footer>\n",
        env!("CARGO_PKG_VERSION")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> WalkReport {
        let step = r#"{"index":1,"from":"s0","to":"<s&1>","swing_from":null,"base_foot":"a","swing_foot":"b",
            "duration_s":2.0,"landing_position_error_mm":0.25,"landing_orientation_error_deg":0.01,
            "base_drift_mm":0.0,"latch_jump_mm":0.0,"min_clearance_mm":9.0,"min_self_clearance_mm":12.0,
            "unexpected_contacts":0,"via_height_m":0.06,"replanned":true,"correction_mm":0.0,
            "correction_deg":0.0,"capture_attempts":3,"peak_latch_force_n":0.1,"peak_latch_torque_nm":0.05,
            "slowdown":1.0,"latched":false}"#;
        let json = format!(
            r#"{{"model":"m<1>.xml","arm":{{"joints":["j\"1"],"feet":["a","b"],"reach_m":0.6,"planner":"search"}},
            "sockets":[{{"name":"s0","position":[0,0,0.1],"axis":[0,0,1]}},{{"name":"<s&1>","position":[0.2,0.1,0],"axis":[0,1,0]}}],
            "planned_route":["s0","<s&1>"],"route":["s0"],"planning_time_s":0.1,"steps":[{step}],
            "failure":{{"step":1,"kind":"not_captured","message":"missed <it>","holding_foot":"a","holding_socket":"s0"}},
            "frames":0,"frames_rendered":0,"fps":0,"camera":null,"video":null,"animation":null,
            "plots":["plots/step_01_joints.svg","plots/step_01_joints.png","plots/landing.png"],"page":null,
            "notes":["a <note>"],"sim_time_s":2.0,"wall_time_s":1.0}}"#
        );
        serde_json::from_str(&json).unwrap()
    }

    #[test]
    fn names_are_escaped_and_the_failure_comes_first() {
        let r = report();
        let page = walk_page(&WalkPageInput {
            report: &r,
            scenario: Some("a&b.toml"),
            feet_track: &[],
            key_frames: &[],
        });
        for raw in ["<s&1>", "m<1>", "<it>", "<note>", "j\"1", "a&b"] {
            assert!(!page.contains(raw), "{raw} unescaped");
        }
        assert!(page.contains("&lt;s&amp;1&gt;") && page.contains("a&amp;b.toml"));
        let failure = page.find("id=\"failure\"").unwrap();
        assert!(failure < page.find("id=\"steps\"").unwrap());
        assert_eq!(
            page.matches("data-socket=").count(),
            4,
            "a mark per socket in each view"
        );
        assert!(
            page.contains("class=\"route\""),
            "no telemetry: the route as lines"
        );
    }

    #[test]
    fn plots_show_the_svg_else_the_png_and_no_frames_section_without_frames() {
        let r = report();
        assert_eq!(
            shown_plots(&r),
            ["plots/step_01_joints.svg", "plots/landing.png"]
        );
        assert!(key_frames_section(&r, &[]).is_empty());
    }

    /// The report with `<script>`, quotes and ampersands in every text it holds: a socket's
    /// name, the route, the failure's kind and message, the camera, the video, a plot, a note.
    fn crafted() -> WalkReport {
        let mut r = report();
        let evil = "<script>x\"&</script>";
        r.sockets[1].name = evil.into();
        r.planned_route[1] = evil.into();
        r.route.push(evil.into());
        r.steps[0].to = evil.into();
        let f = r.failure.as_mut().unwrap();
        f.kind = format!("kind{evil}");
        f.message = format!("message{evil}");
        f.holding_socket = Some(evil.into());
        r.frames = 4;
        r.fps = 2.0;
        r.camera = Some(format!("cam{evil}"));
        r.video = Some(format!("walk{evil}.mp4"));
        r.plots.push(format!("plots/a{evil}.svg"));
        r.notes.push(format!("note{evil}"));
        r
    }

    #[test]
    fn script_quotes_and_ampersands_in_the_report_come_out_escaped() {
        let r = crafted();
        let frames = [(1, "frames/frame \"<1>&.png".to_string())];
        let page = walk_page(&WalkPageInput {
            report: &r,
            scenario: Some("<script>s\"&</script>.toml"),
            feet_track: &[
                [0.0, 0.0, 0.1, 0.2, 0.1, 0.0],
                [0.1, 0.0, 0.1, 0.2, 0.1, 0.0],
            ],
            key_frames: &frames,
        });
        assert!(!page.contains("<script"), "a script got through");
        assert!(
            !page.contains("x\"&"),
            "a quote or an ampersand got through"
        );
        let text = "&lt;script&gt;x&quot;&amp;&lt;/script&gt;";
        for context in ["kind", "message", "cam", "note", ""] {
            assert!(
                page.contains(&format!("{context}{text}")),
                "no {context}{text}"
            );
        }
        assert!(page.contains("&lt;script&gt;s&quot;&amp;&lt;/script&gt;.toml"));
        assert!(
            page.contains("data-socket=\"&lt;script&gt;x&quot;&amp;&lt;/script&gt;\""),
            "the socket's mark"
        );
        for src in [
            "walk%3Cscript%3Ex%22%26%3C/script%3E.mp4",
            "plots/a%3Cscript%3Ex%22%26%3C/script%3E.svg",
            "frames/frame%20%22%3C1%3E%26.png",
        ] {
            assert!(page.contains(&format!("src=\"{src}\"")), "no src {src}");
        }
    }
}
