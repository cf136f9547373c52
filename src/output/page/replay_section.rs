//! The walk page's 3D replay section: a canvas, the play button, the time slider, the phases of
//! each step as bands under it, the events to jump to, and the scripts — the replay's data as
//! JSON, three.js 0.147.0 with its licence (vendored: `vendor/three-0.147.0/`) and the page's
//! own `replay3d.js`. All inline, so the page still opens offline from a file.

use maud::{html, Markup, PreEscaped};

use super::html::fixed;
use crate::output::{Replay3d, ReplayEvent};

const THREE_JS: &str = include_str!("../../../vendor/three-0.147.0/three.min.js");
const ORBIT_CONTROLS_JS: &str = include_str!("../../../vendor/three-0.147.0/OrbitControls.js");
const THREE_LICENSE: &str = include_str!("../../../vendor/three-0.147.0/LICENSE");
const REPLAY_JS: &str = include_str!("replay3d.js");

/// Playback speeds offered, the default first.
const SPEEDS: [(&str, &str); 6] = [
    ("1", "1×"),
    ("0.25", "¼×"),
    ("0.5", "½×"),
    ("2", "2×"),
    ("5", "5×"),
    ("10", "10×"),
];

/// The section's body.
pub fn replay(r: &Replay3d) -> Markup {
    let duration = r.duration();
    html! {
        div #replay3d .r3 {
            div.r3-view {
                canvas.r3-canvas width="1040" height="585" aria-label="3D replay of the walk" {}
                div.r3-hud { "start · 0.00 s" }
            }
            noscript { p { "The 3D replay needs JavaScript." } }
            p.r3-msg hidden {}
            div.r3-bar {
                button.r3-play type="button" { "Play" }
                input.r3-time type="range" min="0" max=(fixed(duration, 2)) step="0.01" value="0"
                    aria-label="time, s";
                output.r3-now { "0.00 s" }
                label {
                    "speed "
                    select.r3-speed {
                        @for (value, text) in SPEEDS { option value=(value) { (text) } }
                    }
                }
            }
            (bands(r, duration))
            p.legend {
                "Phases: "
                @for name in &r.motion.phase_names {
                    span { i class=(format!("ph ph-{}", css_name(name))) {} (name) }
                }
            }
            @if !r.events.is_empty() {
                ul.r3-events {
                    @for e in &r.events { li { (event(e)) } }
                }
            }
            p.legend {
                "Drag to orbit, wheel to zoom, right-drag to pan; a band or an event jumps there. "
                span { i style="background:var(--foot-a)" {} "foot A" }
                span { i style="background:var(--foot-b)" {} "foot B" }
                span { i.dashed {} "planned swing path" }
                span { i style="background:var(--bad)" {} "geoms of the event at hand" }
            }
        }
        script #replay3d-data type="application/json" { (PreEscaped(r.to_json())) }
        // Vendored, pinned code and the crate's own script, not input: written as they are.
        script { "/*! three.js 0.147.0 — " (PreEscaped(THREE_LICENSE)) " */\n" (PreEscaped(THREE_JS)) }
        script { (PreEscaped(ORBIT_CONTROLS_JS)) }
        script { (PreEscaped(REPLAY_JS)) }
    }
}

/// One band per phase of each step along the time line, each a button to jump to its start.
fn bands(r: &Replay3d, duration: f64) -> Markup {
    let pct = |t: f64| {
        if duration > 0.0 {
            100.0 * t / duration
        } else {
            0.0
        }
    };
    html! {
        div.r3-phases role="group" aria-label="phases of each step" {
            @for (step, phase, t0, t1) in r.motion.phase_spans() {
                button type="button" class=(format!("r3-band ph-{}", css_name(&phase)))
                    style=(format!("left:{:.3}%;width:{:.3}%", pct(t0), pct(t1 - t0)))
                    data-t=(fixed(t0, 3))
                    title=(format!("{} · {phase} · {}–{} s",
                        if step == 0 { "start".to_string() } else { format!("step {step}") },
                        fixed(t0, 2), fixed(t1, 2))) {}
            }
        }
    }
}

/// A phase's name as a CSS class suffix: letters, digits and `-`.
fn css_name(phase: &str) -> String {
    phase
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect()
}

fn event(e: &ReplayEvent) -> Markup {
    let what = match (e.kind, e.distance_mm) {
        ("closest", Some(d)) => format!("closest approach, {} mm", fixed(d, 1)),
        (kind, _) => kind.to_string(),
    };
    html! {
        button type="button" data-t=(fixed(e.t, 3)) {
            (fixed(e.t, 2)) " s · step " (e.step) " · " (what) ": "
            code { (e.names[0]) } " and " code { (e.names[1]) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Geometry;
    use crate::output::Motion;

    fn sample() -> Replay3d {
        let mut motion = Motion::default();
        for (k, phase) in ["rest", "lift-off", "lift-off", "approach"]
            .iter()
            .enumerate()
        {
            motion.begin(k as f64, 1, phase);
            motion.poses.extend([0.0; 7]);
            motion.feet.extend([0.0; 6]);
        }
        Replay3d {
            geometry: Geometry {
                bodies: vec!["link".into()],
                body_ids: vec![1],
                shapes: vec![],
                meshes: vec![],
            },
            sockets: vec![],
            route: vec![],
            motion,
            planned: vec![],
            events: vec![ReplayEvent {
                t: 2.5,
                kind: "closest",
                step: 1,
                geoms: [3, 9],
                names: ["boom".into(), "<mast>".into()],
                distance_mm: Some(6.04),
            }],
        }
    }

    #[test]
    fn the_section_holds_the_data_the_scripts_and_a_band_per_phase() {
        let html = replay(&sample()).into_string();
        assert!(html.contains("id=\"replay3d-data\""));
        assert!(html.contains("three.js 0.147.0"));
        assert!(html.contains("The MIT License"));
        assert_eq!(html.matches("class=\"r3-band").count(), 3, "{html}");
        assert!(html.contains("left:0.000%;width:33.333%"), "{html}");
        assert!(html.contains("closest approach, 6.0 mm"));
        assert!(html.contains("&lt;mast&gt;"), "names are escaped");
        assert!(html.contains("max=\"3.00\""));
    }
}
