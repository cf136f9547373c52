//! The station section of a walk's page: the station seen from above and from the side (the
//! sockets, their axes, the feet's tracks or the route), the views' legend, and the sockets
//! table with where each is on the route.

use maud::{html, Markup};

use super::html::{column, fixed, table, Cell, Column};
use super::outline::still_shape_points;
use super::svg::{station_views, Scene};
use crate::output::{Replay3d, WalkReport};

/// The station section of the page of the walk `r`, whose feet's positions over the walk are
/// `track` (foot A xyz, foot B xyz, world, m; empty draws the route as straight lines), with
/// the station's outline from the model's shapes in `replay` (none without).
pub(super) fn station(r: &WalkReport, track: &[[f64; 6]], replay: Option<&Replay3d>) -> Markup {
    let outlines = replay.map_or_else(Vec::new, |r| {
        still_shape_points(&r.geometry.shapes, &r.geometry.meshes)
    });
    let scene = Scene {
        sockets: &r.sockets,
        route: &r.route,
        track,
        outlines: &outlines,
    };
    let [top, side] = station_views(&scene);
    html! {
        div.views {
            figure { (top) figcaption { "Top view (from +z): x right, y up, m." } }
            figure { (side) figcaption { "Side view (from −y): x right, z up, m." } }
        }
        p.legend {
            @if track.is_empty() {
                span { i style="background:#1f4e8c" {} "route (no telemetry: straight lines)" }
            } @else {
                span { i style="background:#1f77b4" {} "foot A's track" }
                span { i style="background:#d9730d" {} "foot B's track" }
            }
            span { "● socket on the route" }
            span { "○ other socket" }
            span { "◎ start (green ring)" }
            span { "→ socket axis; ⊙ towards the viewer, × away" }
            @if !outlines.is_empty() { span { i.swatch {} "the station's shapes, outlined" } }
        }
        h3 { "Sockets" }
        (sockets_table(r))
    }
}

/// The sockets table's columns.
const SOCKETS_HEAD: [Column; 6] = [
    column("Socket", "", ""),
    column("x", "mm", ""),
    column("y", "mm", ""),
    column("z", "mm", ""),
    column("Axis", "", "latch z, world"),
    column("On route at", "", "position in the route, 0: start"),
];

fn sockets_table(r: &WalkReport) -> Markup {
    let rows = r.sockets.iter().map(|s| {
        let visits: Vec<String> = r
            .route
            .iter()
            .enumerate()
            .filter(|(_, n)| **n == s.name)
            .map(|(i, _)| i.to_string())
            .collect();
        let [ax, ay, az] = s.axis.map(|v| fixed(v, 2));
        vec![
            Cell::text(html! { code { (s.name) } }),
            Cell::num(fixed(s.position[0] * 1000.0, 1)),
            Cell::num(fixed(s.position[1] * 1000.0, 1)),
            Cell::num(fixed(s.position[2] * 1000.0, 1)),
            Cell::num(format!("({ax}, {ay}, {az})").replace("-0.00", "0.00")),
            Cell::text(if visits.is_empty() {
                "–".into()
            } else {
                visits.join(", ")
            }),
        ]
    });
    table("sockets", &SOCKETS_HEAD, rows)
}
