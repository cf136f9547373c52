//! A walk's `report.html`: the walk as a lab report — what ran (scenario, model, arm), the
//! station with its sockets and the feet's tracks, a key frame per step, the video, every
//! step's measurements, the plots, the notes, and the failure first when there is one.

use maud::{html, Markup};

use super::html::{document, facts, fixed, kpis, notes, num, section, url};
use super::replay_section::replay;
use super::station_section::station;
use super::step_table::steps;
use crate::output::{Replay3d, StepReport, WalkReport};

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
    /// The 3D replay, when the walk recorded one.
    pub replay: Option<&'a Replay3d>,
}

/// The page of a walk, one self-contained HTML document (inline style and SVG; script only for
/// the 3D replay, inline too); the frames, video and plots it shows are referenced relative to
/// the page, from the report's own lists.
pub fn walk_page(input: &WalkPageInput<'_>) -> String {
    let r = input.report;
    let sections: [(&str, Option<Markup>); 7] = [
        ("3D replay", input.replay.map(replay)),
        (
            "Station and route",
            Some(station(r, input.feet_track, input.replay)),
        ),
        ("Key frames", key_frames_section(r, input.key_frames)),
        ("Video", video(r)),
        ("Steps", Some(steps(r))),
        ("Plots", plots(r)),
        ("Notes", notes(&r.notes)),
    ];
    let shown = sections
        .into_iter()
        .filter_map(|(title, body)| Some((title, body?)));
    let body = html! {
        (header(r))
        @if let Some(f) = &r.failure { (failure(f)) }
        (key_figures(r))
        div.cols {
            (section(1, "What ran", what_ran(input)))
            (section(2, "The arm", arm(r)))
        }
        @for (n, (title, body)) in (3..).zip(shown) { (section(n, title, body)) }
        footer {
            "Written by stationarm " (env!("CARGO_PKG_VERSION")) ". The numbers are those of "
            a href="report.json" { "report.json" } "; the time series is "
            a href="telemetry.csv" { "telemetry.csv" } "."
        }
    };
    document(&format!("Walk {}", r.route.join(" → ")), body).into_string()
}

fn header(r: &WalkReport) -> Markup {
    let (badge, class) = match &r.failure {
        Some(f) => (format!("failed at step {}", f.step), "badge bad"),
        None if r.steps.iter().all(|s| s.latched) => ("complete".to_string(), "badge"),
        None => ("incomplete".to_string(), "badge bad"),
    };
    html! {
        header.title {
            div.kicker { "stationarm · walk report" }
            h1 { "Walk " span.route { (r.route.join(" → ")) } span class=(class) { (badge) } }
            p.lede {
                (fixed(r.sim_time_s, 1)) " s simulated in " (fixed(r.wall_time_s, 1))
                " s wall clock · arm of " (r.arm.joints.len()) " joints, planner "
                code { (r.arm.planner) } " · model " code { (r.model) }
            }
        }
    }
}

/// A key figure: `v` in `unit`, `–` for none.
fn figure(v: Option<f64>, unit: &str) -> Markup {
    match v {
        Some(v) => html! { (num(v)) " " small { (unit) } },
        None => html! { "–" },
    }
}

/// The walk's worst figures over its steps.
fn key_figures(r: &WalkReport) -> Markup {
    let worst = |f: fn(&StepReport) -> f64| r.steps.iter().map(f).reduce(f64::max);
    let least = |f: fn(&StepReport) -> f64| r.steps.iter().map(f).reduce(f64::min);
    let latched = r.steps.iter().filter(|s| s.latched).count();
    let planned = r.planned_route.len().saturating_sub(1);
    let contacts: usize = r.steps.iter().map(|s| s.unexpected_contacts).sum();
    let bad = |b: bool| if b { "big bad" } else { "big" };
    kpis(
        "key-figures",
        &[
            (
                "steps latched",
                html! { (latched) " " small { "of " (planned) } },
                if latched == planned {
                    "big ok"
                } else {
                    "big bad"
                },
            ),
            (
                "worst landing error",
                figure(worst(|s| s.landing_position_error_mm), "mm"),
                "big",
            ),
            (
                "worst landing angle",
                figure(worst(|s| s.landing_orientation_error_deg), "deg"),
                "big",
            ),
            (
                "smallest clearance",
                figure(least(|s| s.min_clearance_mm), "mm"),
                "big",
            ),
            (
                "peak latch force",
                figure(worst(|s| s.peak_latch_force_n), "N"),
                "big",
            ),
            (
                "unexpected contacts",
                html! { (contacts) },
                bad(contacts > 0),
            ),
        ],
    )
}

fn failure(f: &crate::output::FailureReport) -> Markup {
    let holding = match (&f.holding_foot, &f.holding_socket) {
        (Some(foot), Some(s)) => {
            html! { "foot " (foot.letter().to_uppercase()) " on socket " code { (s) } }
        }
        (Some(foot), None) => html! { "foot " (foot.letter().to_uppercase()) },
        _ => html! { "no foot" },
    };
    let step = if f.step == 0 {
        "before the first step moved".to_string()
    } else {
        format!("step {}", f.step)
    };
    let items = [
        ("Where", html! { (step) }),
        ("Kind", html! { code { (f.kind) } }),
        ("Held by", holding),
    ];
    html! {
        div.failure #failure role="alert" {
            h2 { "The walk failed: " (f.kind) }
            (facts("facts", &items))
            pre { (f.message) }
        }
    }
}

fn what_ran(input: &WalkPageInput<'_>) -> Markup {
    let r = input.report;
    let code = |s: &str| html! { code { (s) } };
    let frames = if r.frames > 0 {
        html! {
            (r.frames) " at " (num(r.fps)) " fps (" (r.frames_rendered)
            " rendered, the rest unchanged)"
            @if let Some(c) = &r.camera { ", camera " code { (c) } }
        }
    } else {
        html! { "none rendered" }
    };
    let scenario = input
        .scenario
        .map_or_else(|| html! { "none (built-in defaults or the library)" }, code);
    let items = [
        ("Scenario", scenario),
        ("Model", code(&r.model)),
        ("Planned route", html! { (r.planned_route.join(" → ")) }),
        ("Route walked", html! { (r.route.join(" → ")) }),
        (
            "Planning",
            html! { (num(r.planning_time_s)) " s before any motion" },
        ),
        ("Simulated time", html! { (fixed(r.sim_time_s, 2)) " s" }),
        ("Wall clock", html! { (fixed(r.wall_time_s, 2)) " s" }),
        ("Frames", frames),
    ];
    facts("facts", &items)
}

fn arm(r: &WalkReport) -> Markup {
    let a = &r.arm;
    let items = [
        (
            "Joints",
            html! {
                (a.joints.len()) " revolute, foot A to foot B"
                ol.joints { @for j in &a.joints { li { code { (j) } } } }
            },
        ),
        (
            "Feet",
            html! { code { "foot_" (a.feet[0]) } " (A), " code { "foot_" (a.feet[1]) } " (B)" },
        ),
        (
            "Reach",
            html! { (num(a.reach_m)) " m from a foot (straight-line bound)" },
        ),
        ("Planner", html! { code { (a.planner) } }),
    ];
    let ik = (!a.ik[0].is_empty()).then(|| {
        let methods = html! { (a.ik[0]) " from foot A, " (a.ik[1]) " from foot B" };
        ("Inverse kinematics", methods)
    });
    let items: Vec<_> = items.into_iter().chain(ik).collect();
    facts("facts", &items)
}

/// A key frame's caption: the step, its sockets and whether it latched.
fn frame_caption(r: &WalkReport, step: usize) -> String {
    r.steps.iter().find(|s| s.index == step).map_or_else(
        || format!("Step {step}"),
        |s| {
            let latched = if s.latched { "latched" } else { "not latched" };
            format!("Step {step}, {} → {}: {latched}", s.from, s.to)
        },
    )
}

fn key_frames_section(r: &WalkReport, frames: &[(usize, String)]) -> Option<Markup> {
    if frames.is_empty() {
        return None;
    }
    Some(html! {
        div.frames {
            @for (step, path) in frames {
                @let src = url(path);
                figure.key-frame {
                    a href=(src) { img src=(src) alt={ "the last frame of step " (step) }; }
                    figcaption { (frame_caption(r, *step)) }
                }
            }
        }
        p.legend { "The last frame of each step." }
    })
}

fn video(r: &WalkReport) -> Option<Markup> {
    if let Some(v) = &r.video {
        let src = url(v);
        Some(html! {
            div.video { video src=(src) controls preload="metadata" {} }
            p.legend { a href=(src) { (v) } }
        })
    } else {
        r.animation.as_ref().map(|a| {
            html! {
                div.video { img src=(url(a)) alt="the walk, animated"; }
                p.legend { "An animated PNG (no ffmpeg was found for an MP4)." }
            }
        })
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

/// A plot's caption, from its file name.
fn plot_caption(name: &str) -> String {
    match name.strip_prefix("step_").and_then(|n| n.split('_').next()) {
        Some(n) => format!(
            "Step {}: joint angles and rates, measured and commanded.",
            n.trim_start_matches('0')
        ),
        None if name.starts_with("landing") => "Landing errors per step.".into(),
        None => name.into(),
    }
}

fn plots(r: &WalkReport) -> Option<Markup> {
    let shown = shown_plots(r);
    if shown.is_empty() {
        return None;
    }
    Some(html! {
        div.plots {
            @for p in shown {
                @let (name, src) = (p.rsplit('/').next().unwrap_or(p), url(p));
                figure.plot {
                    a href=(src) { img src=(src) alt=(name); }
                    figcaption { (plot_caption(name)) }
                }
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> WalkReport {
        let step = r#"{"index":1,"from":"s0","to":"<s&1>","swing_from":null,"base_foot":"a","swing_foot":"b",
            "duration_s":2.0,"landing_position_error_mm":0.25,"landing_orientation_error_deg":0.01,
            "base_drift_mm":0.0,"latch_jump_mm":0.0,"min_clearance_mm":9.0,"min_self_clearance_mm":12.0,
            "unexpected_contacts":0,"via_height_m":0.06,"replanned":true,"correction_mm":0.0,
            "correction_deg":0.0,"capture_attempts":3,"looks":3,"peak_latch_force_n":0.1,"peak_latch_torque_nm":0.05,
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
            replay: None,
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
        assert!(key_frames_section(&r, &[]).is_none());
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
            replay: None,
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
