//! Inline SVG drawings of the pages: the station seen from above (x–y) and from the side
//! (x–z) with its outline, its sockets, their axes and the feet's tracks.
//! Written with maud like the rest of the page. An SVG element without content is written with
//! an empty body (`line … {}`, an explicit end tag): HTML's parser keeps a void-style `<line>`
//! open in inline SVG. The number lists of a polyline's `points` and of the "away" cross's path
//! `d` are built as strings (numbers only) and spliced as one attribute each.

use std::fmt::{self, Write};

use maud::{html, Markup};

use super::html::num;
use crate::output::SocketReport;

/// A projection of the world: the axes that go right and up on the page, and the world
/// direction that points at the viewer.
#[derive(Debug, Clone, Copy)]
pub struct Plane {
    /// Short name, used in element ids and classes.
    pub name: &'static str,
    /// World axis drawn to the right (0: x, 1: y, 2: z).
    pub right: usize,
    /// World axis drawn upwards.
    pub up: usize,
    /// World direction towards the viewer.
    pub out: [f64; 3],
}

/// Seen from +z: x right, y up.
pub const TOP: Plane = Plane {
    name: "top",
    right: 0,
    up: 1,
    out: [0.0, 0.0, 1.0],
};

/// Seen from −y: x right, z up.
pub const SIDE: Plane = Plane {
    name: "side",
    right: 0,
    up: 2,
    out: [0.0, -1.0, 0.0],
};

/// What the station views show.
pub struct Scene<'a> {
    /// Every socket.
    pub sockets: &'a [SocketReport],
    /// Sockets visited, the start first.
    pub route: &'a [String],
    /// Feet positions over the walk: foot A xyz, foot B xyz, world, m.
    pub track: &'a [[f64; 6]],
    /// Points on each still shape of the model, world, m: drawn as its outline (none: no
    /// outline).
    pub outlines: &'a [Vec<[f64; 3]>],
}

/// Width of a station view, SVG units.
const VIEW_W: f64 = 520.0;
/// Tallest a station view's drawing area may be, SVG units.
const VIEW_MAX_H: f64 = 380.0;
/// Margin around the drawing area, SVG units.
const MARGIN: f64 = 34.0;
/// Length of a socket's axis arrow, SVG units.
const ARROW: f64 = 26.0;

/// An SVG coordinate or length as the drawings write it: to a tenth of a unit.
pub(crate) struct Px(pub(crate) f64);

impl fmt::Display for Px {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.1}", self.0)
    }
}

/// World-to-page mapping shared by both views (one scale, so they line up in x).
struct Frame {
    lo: [f64; 3],
    hi: [f64; 3],
    scale: f64,
}

impl Frame {
    fn new(scene: &Scene<'_>) -> Frame {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let points = scene.sockets.iter().map(|s| s.position).chain(
            scene
                .track
                .iter()
                .flat_map(|r| [[r[0], r[1], r[2]], [r[3], r[4], r[5]]]),
        );
        for p in points.filter(|p| p.iter().all(|v| v.is_finite())) {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        for k in 0..3 {
            if lo[k] > hi[k] {
                (lo[k], hi[k]) = (-0.5, 0.5);
            }
            let pad = (0.12 * (hi[k] - lo[k])).max(0.05);
            let extra = (0.2 - (hi[k] - lo[k]) - 2.0 * pad).max(0.0) / 2.0;
            lo[k] -= pad + extra;
            hi[k] += pad + extra;
        }
        let inner = VIEW_W - 2.0 * MARGIN;
        let scale = (inner / (hi[0] - lo[0]))
            .min(VIEW_MAX_H / (hi[1] - lo[1]))
            .min(VIEW_MAX_H / (hi[2] - lo[2]));
        Frame { lo, hi, scale }
    }

    fn height(&self, plane: Plane) -> f64 {
        (self.hi[plane.up] - self.lo[plane.up]) * self.scale + 2.0 * MARGIN
    }

    fn width(&self, plane: Plane) -> f64 {
        (self.hi[plane.right] - self.lo[plane.right]) * self.scale + 2.0 * MARGIN
    }

    fn px(&self, plane: Plane, p: [f64; 3]) -> (f64, f64) {
        (
            MARGIN + (p[plane.right] - self.lo[plane.right]) * self.scale,
            MARGIN + (self.hi[plane.up] - p[plane.up]) * self.scale,
        )
    }
}

/// The two views (top, side) of `scene`, each an `<svg class="station">` with one
/// `<g class="socket">` per socket.
pub fn station_views(scene: &Scene<'_>) -> [Markup; 2] {
    let frame = Frame::new(scene);
    [TOP, SIDE].map(|plane| station_view(scene, &frame, plane))
}

/// The feet's tracks: the foot's first column in a track row (0: A, 3: B), class and colour.
const TRACKS: [(usize, &str, &str); 2] = [
    (0, "track track-a", "#1f77b4"),
    (3, "track track-b", "#d9730d"),
];

fn station_view(scene: &Scene<'_>, frame: &Frame, plane: Plane) -> Markup {
    let (w, h) = (frame.width(plane), frame.height(plane));
    let axes = ["x", "y", "z"];
    let n = plane.name;
    html! {
        svg class={ "station " (n) } id={ "station-" (n) } viewBox=(format!("0 0 {w:.0} {h:.0}"))
            xmlns="http://www.w3.org/2000/svg" role="img"
            aria-label={ (n) " view of the station" } {
            defs {
                marker id={ "arrow-" (n) } viewBox="0 0 10 10" refX="8" refY="5" markerWidth="7"
                    markerHeight="7" orient="auto-start-reverse" {
                    path d="M0,0 L10,5 L0,10 z" fill="#1d2430" {}
                }
            }
            (grid(frame, plane))
            clipPath id={ "clip-" (n) } {
                rect x=(MARGIN) y=(MARGIN) width=(Px(w - 2.0 * MARGIN)) height=(Px(h - 2.0 * MARGIN)) {}
            }
            g.outline fill="#dde3ea" fill-opacity="0.7" stroke="#8e99a8" stroke-width="0.8"
                clip-path={ "url(#clip-" (n) ")" } {
                @for shape in scene.outlines {
                    @if let Some(points) = outline_points(shape, frame, plane) {
                        polygon points=(points) {}
                    }
                }
            }
            g font-size="12" font-style="italic" fill="#5b6575" {
                text x=(Px(w - MARGIN + 6.0)) y=(Px(h - MARGIN + 4.0)) { (axes[plane.right]) }
                text x=(MARGIN) y=(Px(MARGIN - 8.0)) text-anchor="middle" { (axes[plane.up]) }
            }
            @if scene.track.is_empty() {
                @if let Some(points) = route_points(scene, frame, plane) {
                    polyline.route points=(points) fill="none" stroke="#1f4e8c" stroke-width="1.5"
                        stroke-dasharray="5 4" {}
                }
            }
            @for (foot, class, colour) in TRACKS {
                @if let Some(points) = track_points(scene.track, foot, frame, plane) {
                    polyline class=(class) points=(points) fill="none" stroke=(colour)
                        stroke-width="2" stroke-linejoin="round" stroke-opacity="0.85" {}
                }
            }
            @for s in scene.sockets { (socket_mark(s, scene.route, frame, plane)) }
            (socket_labels(scene.sockets, frame, plane))
        }
    }
}

/// A round step of about a sixth of `span`: 1, 2 or 5 times a power of ten.
fn nice_step(span: f64) -> f64 {
    let raw = span / 6.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// A grid line with its label: whether it is vertical (a value of the axis to the right), where
/// it is on the page, the value as written.
struct Tick {
    vertical: bool,
    at: (f64, f64),
    text: String,
}

/// The grid lines of both axes of `plane`, at round steps.
fn ticks(frame: &Frame, plane: Plane) -> Vec<Tick> {
    let mut ticks = Vec::new();
    for (axis, vertical) in [(plane.right, true), (plane.up, false)] {
        let step = nice_step(frame.hi[axis] - frame.lo[axis]);
        let mut v = (frame.lo[axis] / step).ceil() * step;
        while v <= frame.hi[axis] {
            let mut p = [0.0; 3];
            p[axis] = v;
            let text = format!("{}", (v / step).round() * step);
            let text = if text.len() > 6 {
                format!("{v:.2}")
            } else {
                text
            };
            ticks.push(Tick {
                vertical,
                at: frame.px(plane, p),
                text,
            });
            v += step;
        }
    }
    ticks
}

fn grid(frame: &Frame, plane: Plane) -> Markup {
    let (w, h) = (frame.width(plane), frame.height(plane));
    let ticks = ticks(frame, plane);
    html! {
        g.grid stroke="#e3e7ec" stroke-width="1" {
            @for Tick { vertical, at: (x, y), .. } in &ticks {
                @if *vertical {
                    line x1=(Px(*x)) y1=(MARGIN) x2=(Px(*x)) y2=(Px(h - MARGIN)) {}
                } @else {
                    line x1=(MARGIN) y1=(Px(*y)) x2=(Px(w - MARGIN)) y2=(Px(*y)) {}
                }
            }
            rect x=(MARGIN) y=(MARGIN) width=(Px(w - 2.0 * MARGIN)) height=(Px(h - 2.0 * MARGIN))
                fill="none" stroke="#c3c9d1" {}
        }
        g.ticks font-size="12" fill="#5b6575" {
            @for Tick { vertical, at: (x, y), text } in &ticks {
                @if *vertical {
                    text x=(Px(*x)) y=(Px(h - MARGIN + 13.0)) text-anchor="middle" { (text) }
                } @else {
                    text x=(Px(MARGIN - 4.0)) y=(Px(y + 3.5)) text-anchor="end" { (text) }
                }
            }
        }
    }
}

/// A still shape's outline seen in `plane`: the convex hull of its points, as a polygon's
/// points; none when it is smaller than a unit of the page.
fn outline_points(shape: &[[f64; 3]], frame: &Frame, plane: Plane) -> Option<String> {
    let page: Vec<(f64, f64)> = shape.iter().map(|&p| frame.px(plane, p)).collect();
    let hull = super::outline::convex_hull(&page);
    let (lo, hi) = hull.iter().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), &(x, y)| ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y))),
    );
    if hull.len() < 3 || (hi.0 - lo.0).max(hi.1 - lo.1) < 1.0 {
        return None;
    }
    let mut points = String::new();
    for (x, y) in hull {
        let _ = write!(points, "{x:.1},{y:.1} ");
    }
    Some(points.trim_end().to_string())
}

/// One foot's track (`foot`: 0 for A, 3 for B) as a polyline's points, points closer than a
/// pixel to the last one kept dropped; none without a finite point.
fn track_points(track: &[[f64; 6]], foot: usize, frame: &Frame, plane: Plane) -> Option<String> {
    let mut points = String::new();
    let mut last: Option<(f64, f64)> = None;
    for row in track {
        let p = [row[foot], row[foot + 1], row[foot + 2]];
        if !p.iter().all(|v| v.is_finite()) {
            continue;
        }
        let (x, y) = frame.px(plane, p);
        if last.is_some_and(|(lx, ly)| (x - lx).hypot(y - ly) < 1.0) {
            continue;
        }
        let _ = write!(points, "{x:.1},{y:.1} ");
        last = Some((x, y));
    }
    (!points.is_empty()).then(|| points.trim_end().to_string())
}

/// The route as a polyline's points from socket to socket (drawn when there is no telemetry);
/// none for fewer than two sockets.
fn route_points(scene: &Scene<'_>, frame: &Frame, plane: Plane) -> Option<String> {
    let points: Vec<String> = scene
        .route
        .iter()
        .filter_map(|name| scene.sockets.iter().find(|s| &s.name == name))
        .map(|s| {
            let (x, y) = frame.px(plane, s.position);
            format!("{x:.1},{y:.1}")
        })
        .collect();
    (points.len() >= 2).then(|| points.join(" "))
}

/// The path of the × in a socket's ring at `(x, y)`: its axis points away from the viewer.
fn cross(x: f64, y: f64) -> String {
    format!(
        "M{:.1},{:.1} l2.8,2.8 m7.2,7.2 l2.8,2.8 M{:.1},{:.1} l-2.8,2.8 m-7.2,7.2 l-2.8,2.8",
        x - 6.4,
        y - 6.4,
        x + 6.4,
        y - 6.4
    )
}

fn socket_mark(s: &SocketReport, route: &[String], frame: &Frame, plane: Plane) -> Markup {
    let (x, y) = frame.px(plane, s.position);
    let on_route = route.contains(&s.name);
    let start = route.first().is_some_and(|r| *r == s.name);
    let (ax, ay) = (s.axis[plane.right], -s.axis[plane.up]);
    let towards: f64 = s.axis.iter().zip(plane.out).map(|(a, b)| a * b).sum();
    let [px, py, pz] = s.position.map(num);
    let [sx, sy, sz] = s.axis;
    let (fill, stroke) = if on_route {
        ("#1f4e8c", "#1f4e8c")
    } else {
        ("#ffffff", "#5b6575")
    };
    let (x, y) = (Px(x), Px(y));
    html! {
        g.socket.visited[on_route] data-socket=(s.name) {
            title {
                (s.name) (format!(" at ({px}, {py}, {pz}) m, axis ({sx:.2}, {sy:.2}, {sz:.2})"))
            }
            @if ax.hypot(ay) > 0.3 {
                line x1=(x) y1=(y) x2=(Px(x.0 + ARROW * ax)) y2=(Px(y.0 + ARROW * ay))
                    stroke="#1d2430" stroke-width="1.4"
                    marker-end={ "url(#arrow-" (plane.name) ")" } {}
            } @else {
                // The axis along the line of sight: ⊙ towards the viewer, ⊗ away.
                circle cx=(x) cy=(y) r="9" fill="none" stroke="#1d2430" stroke-width="1.2" {}
                @if towards < 0.0 {
                    path d=(cross(x.0, y.0)) stroke="#1d2430" stroke-width="1.2" {}
                }
            }
            circle cx=(x) cy=(y) r="5" fill=(fill) stroke=(stroke) stroke-width="1.5" {}
            @if start {
                circle cx=(x) cy=(y) r="12.5" fill="none" stroke="#1b7f4b" stroke-width="2" {}
            }
        }
    }
}

/// Sockets drawn at one place: the place, their names, the sum of their axes on the page.
struct Place<'a> {
    at: (f64, f64),
    names: Vec<&'a str>,
    dir: (f64, f64),
}

impl Place<'_> {
    /// Where the label goes and its anchor: on the side away from the axes' arrows.
    fn label(&self) -> (Px, Px, &'static str) {
        let ((x, y), (dx, dy)) = (self.at, self.dir);
        let n = dx.hypot(dy);
        let (ux, uy) = if n > 0.3 {
            (-dx / n, -dy / n)
        } else {
            (0.7, -0.7)
        };
        let anchor = if ux > 0.3 {
            "start"
        } else if ux < -0.3 {
            "end"
        } else {
            "middle"
        };
        (Px(x + 15.0 * ux), Px(y + 15.0 * uy + 4.0), anchor)
    }
}

/// The places of `sockets` in this view: sockets that coincide share one.
fn places<'a>(sockets: &'a [SocketReport], frame: &Frame, plane: Plane) -> Vec<Place<'a>> {
    let mut places: Vec<Place<'_>> = Vec::new();
    for s in sockets {
        let p = frame.px(plane, s.position);
        let dir = (s.axis[plane.right], -s.axis[plane.up]);
        match places
            .iter_mut()
            .find(|q| (q.at.0 - p.0).hypot(q.at.1 - p.1) < 8.0)
        {
            Some(place) => {
                place.names.push(&s.name);
                place.dir = (place.dir.0 + dir.0, place.dir.1 + dir.1);
            }
            None => places.push(Place {
                at: p,
                names: vec![&s.name],
                dir,
            }),
        }
    }
    places
}

/// The sockets' names, one label per place, put on the side away from their axes' arrows.
fn socket_labels(sockets: &[SocketReport], frame: &Frame, plane: Plane) -> Markup {
    html! {
        g.labels font-size="12" fill="#1d2430" {
            @for place in places(sockets, frame, plane) {
                @let (x, y, anchor) = place.label();
                text x=(x) y=(y) text-anchor=(anchor) stroke="#fff" stroke-width="3"
                    paint-order="stroke" { (place.names.join(", ")) }
            }
        }
    }
}
