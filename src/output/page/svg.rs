//! Inline SVG drawings of the pages: the station seen from above (x–y) and from the side
//! (x–z) with its sockets, their axes and the feet's tracks; histograms of a sweep's runs.

use std::fmt::Write;

use super::html::{escape, num};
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
}

/// Width of a station view, SVG units.
const VIEW_W: f64 = 520.0;
/// Tallest a station view's drawing area may be, SVG units.
const VIEW_MAX_H: f64 = 380.0;
/// Margin around the drawing area, SVG units.
const MARGIN: f64 = 34.0;
/// Length of a socket's axis arrow, SVG units.
const ARROW: f64 = 26.0;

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
pub fn station_views(scene: &Scene<'_>) -> [String; 2] {
    let frame = Frame::new(scene);
    [TOP, SIDE].map(|plane| station_view(scene, &frame, plane))
}

fn station_view(scene: &Scene<'_>, frame: &Frame, plane: Plane) -> String {
    let (w, h) = (frame.width(plane), frame.height(plane));
    let axes = ["x", "y", "z"];
    let mut out = format!(
        "<svg class=\"station {n}\" id=\"station-{n}\" viewBox=\"0 0 {w:.0} {h:.0}\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"{n} view of the station\">\n",
        n = plane.name
    );
    let _ = writeln!(
        out,
        "<defs><marker id=\"arrow-{}\" viewBox=\"0 0 10 10\" refX=\"8\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#1d2430\"/></marker></defs>",
        plane.name
    );
    out.push_str(&grid(frame, plane));
    let _ = writeln!(
        out,
        "<g font-size=\"12\" font-style=\"italic\" fill=\"#5b6575\"><text x=\"{:.1}\" y=\"{:.1}\">{}</text><text x=\"{MARGIN}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text></g>",
        w - MARGIN + 6.0,
        h - MARGIN + 4.0,
        axes[plane.right],
        MARGIN - 8.0,
        axes[plane.up]
    );
    if scene.track.is_empty() {
        out.push_str(&route_line(scene, frame, plane));
    }
    for (foot, class) in [(0, "track track-a"), (3, "track track-b")] {
        out.push_str(&track_line(scene.track, foot, class, frame, plane));
    }
    for s in scene.sockets {
        out.push_str(&socket_mark(s, scene.route, frame, plane));
    }
    out.push_str(&socket_labels(scene.sockets, frame, plane));
    out.push_str("</svg>\n");
    out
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

fn grid(frame: &Frame, plane: Plane) -> String {
    let mut out = String::from("<g class=\"grid\" stroke=\"#e3e7ec\" stroke-width=\"1\">\n");
    let mut labels = String::from("<g class=\"ticks\" font-size=\"10\" fill=\"#5b6575\">\n");
    let (w, h) = (frame.width(plane), frame.height(plane));
    for (axis, vertical) in [(plane.right, true), (plane.up, false)] {
        let step = nice_step(frame.hi[axis] - frame.lo[axis]);
        let mut v = (frame.lo[axis] / step).ceil() * step;
        while v <= frame.hi[axis] {
            let mut p = [0.0; 3];
            p[axis] = v;
            let (x, y) = frame.px(plane, p);
            let text = format!("{}", (v / step).round() * step);
            let text = if text.len() > 6 {
                format!("{v:.2}")
            } else {
                text
            };
            if vertical {
                let _ = writeln!(
                    out,
                    "<line x1=\"{x:.1}\" y1=\"{MARGIN}\" x2=\"{x:.1}\" y2=\"{:.1}\"/>",
                    h - MARGIN
                );
                let _ = writeln!(
                    labels,
                    "<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{text}</text>",
                    h - MARGIN + 13.0
                );
            } else {
                let _ = writeln!(
                    out,
                    "<line x1=\"{MARGIN}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\"/>",
                    w - MARGIN
                );
                let _ = writeln!(
                    labels,
                    "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{text}</text>",
                    MARGIN - 4.0,
                    y + 3.5
                );
            }
            v += step;
        }
    }
    let _ = writeln!(
        out,
        "<rect x=\"{MARGIN}\" y=\"{MARGIN}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#c3c9d1\"/>",
        w - 2.0 * MARGIN,
        h - 2.0 * MARGIN
    );
    out.push_str("</g>\n");
    labels.push_str("</g>\n");
    out + &labels
}

/// One foot's track (`foot`: 0 for A, 3 for B) as a polyline, points closer than a pixel to
/// the last one kept dropped.
fn track_line(track: &[[f64; 6]], foot: usize, class: &str, frame: &Frame, plane: Plane) -> String {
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
    if points.is_empty() {
        return String::new();
    }
    let colour = if foot == 0 { "#1f77b4" } else { "#d9730d" };
    format!(
        "<polyline class=\"{class}\" points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" stroke-linejoin=\"round\" stroke-opacity=\"0.85\"/>\n",
        points.trim_end()
    )
}

/// The route as straight dashed lines from socket to socket (when there is no telemetry).
fn route_line(scene: &Scene<'_>, frame: &Frame, plane: Plane) -> String {
    let points: Vec<String> = scene
        .route
        .iter()
        .filter_map(|name| scene.sockets.iter().find(|s| &s.name == name))
        .map(|s| {
            let (x, y) = frame.px(plane, s.position);
            format!("{x:.1},{y:.1}")
        })
        .collect();
    if points.len() < 2 {
        return String::new();
    }
    format!(
        "<polyline class=\"route\" points=\"{}\" fill=\"none\" stroke=\"#1f4e8c\" stroke-width=\"1.5\" stroke-dasharray=\"5 4\"/>\n",
        points.join(" ")
    )
}

fn socket_mark(s: &SocketReport, route: &[String], frame: &Frame, plane: Plane) -> String {
    let (x, y) = frame.px(plane, s.position);
    let on_route = route.contains(&s.name);
    let start = route.first().is_some_and(|r| *r == s.name);
    let (ax, ay) = (s.axis[plane.right], -s.axis[plane.up]);
    let towards: f64 = s.axis.iter().zip(plane.out).map(|(a, b)| a * b).sum();
    let mut out = format!(
        "<g class=\"socket{}\" data-socket=\"{}\"><title>{} at ({}, {}, {}) m, axis ({:.2}, {:.2}, {:.2})</title>",
        if on_route { " visited" } else { "" },
        escape(&s.name),
        escape(&s.name),
        num(s.position[0]),
        num(s.position[1]),
        num(s.position[2]),
        s.axis[0],
        s.axis[1],
        s.axis[2]
    );
    if ax.hypot(ay) > 0.3 {
        let _ = write!(
            out,
            "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#1d2430\" stroke-width=\"1.4\" marker-end=\"url(#arrow-{})\"/>",
            x + ARROW * ax,
            y + ARROW * ay,
            plane.name
        );
    } else {
        // The axis along the line of sight: ⊙ towards the viewer, ⊗ away.
        let _ = write!(out, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"9\" fill=\"none\" stroke=\"#1d2430\" stroke-width=\"1.2\"/>");
        if towards < 0.0 {
            let _ = write!(
                out,
                "<path d=\"M{:.1},{:.1} l2.8,2.8 m7.2,7.2 l2.8,2.8 M{:.1},{:.1} l-2.8,2.8 m-7.2,7.2 l-2.8,2.8\" stroke=\"#1d2430\" stroke-width=\"1.2\"/>",
                x - 6.4,
                y - 6.4,
                x + 6.4,
                y - 6.4
            );
        }
    }
    let (fill, stroke) = if on_route {
        ("#1f4e8c", "#1f4e8c")
    } else {
        ("#ffffff", "#5b6575")
    };
    let _ = write!(out, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"5\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"1.5\"/>");
    if start {
        let _ = write!(out, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"12.5\" fill=\"none\" stroke=\"#1b7f4b\" stroke-width=\"2\"/>");
    }
    out.push_str("</g>\n");
    out
}

/// Sockets drawn at one place: the place, their names, the sum of their axes on the page.
struct Place<'a> {
    at: (f64, f64),
    names: Vec<&'a str>,
    dir: (f64, f64),
}

/// The sockets' names, one label per place (sockets that coincide in this view share it),
/// put on the side away from their axes' arrows.
fn socket_labels(sockets: &[SocketReport], frame: &Frame, plane: Plane) -> String {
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
    let mut out = String::from("<g class=\"labels\" font-size=\"12\" fill=\"#1d2430\">\n");
    for Place {
        at: (x, y),
        names,
        dir: (dx, dy),
    } in places
    {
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
        let (lx, ly) = (x + 15.0 * ux, y + 15.0 * uy + 4.0);
        let text = escape(&names.join(", "));
        let _ = writeln!(
            out,
            "<text x=\"{lx:.1}\" y=\"{ly:.1}\" text-anchor=\"{anchor}\" stroke=\"#fff\" stroke-width=\"3\" paint-order=\"stroke\">{text}</text>"
        );
    }
    out.push_str("</g>\n");
    out
}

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
pub fn histogram(h: &Histogram<'_>) -> String {
    let (left, right, top, bottom) = (44.0, 12.0, 14.0, 34.0);
    let (pw, ph) = (HIST_W - left - right, HIST_H - top - bottom);
    let most =
        h.ok.iter()
            .zip(h.failed)
            .map(|(a, b)| a + b)
            .max()
            .unwrap_or(0)
            .max(1);
    let bins = h.ok.len().max(1);
    let bw = pw / bins as f64;
    let mut out = format!(
        "<svg class=\"hist\" viewBox=\"0 0 {HIST_W} {HIST_H}\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\"histogram of {}\">\n",
        escape(h.title)
    );
    let _ = writeln!(
        out,
        "<g stroke=\"#c3c9d1\"><line x1=\"{left}\" y1=\"{top}\" x2=\"{left}\" y2=\"{:.1}\"/><line x1=\"{left}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/></g>",
        top + ph,
        top + ph,
        left + pw,
        top + ph
    );
    for (i, (ok, failed)) in h.ok.iter().zip(h.failed).enumerate() {
        let x = left + i as f64 * bw;
        let (hk, hf) = (
            *ok as f64 / most as f64 * ph,
            *failed as f64 / most as f64 * ph,
        );
        if *ok > 0 {
            let _ = writeln!(out, "<rect class=\"ok\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{hk:.1}\" fill=\"#1f4e8c\"><title>{ok} successful</title></rect>", x + 0.5, top + ph - hk, bw - 1.0);
        }
        if *failed > 0 {
            let _ = writeln!(out, "<rect class=\"failed\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{hf:.1}\" fill=\"#b3261e\"><title>{failed} failed</title></rect>", x + 0.5, top + ph - hk - hf, bw - 1.0);
        }
    }
    out.push_str(&hist_axes(h, most, (left, top, pw, ph)));
    out.push_str("</svg>\n");
    out
}

fn hist_axes(h: &Histogram<'_>, most: u64, (left, top, pw, ph): (f64, f64, f64, f64)) -> String {
    let mut out = String::from("<g font-size=\"11\" fill=\"#5b6575\">\n");
    let _ = writeln!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{most}</text>",
        left - 5.0,
        top + 4.0
    );
    let _ = writeln!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">0</text>",
        left - 5.0,
        top + ph + 4.0
    );
    for (f, anchor) in [(0.0, "start"), (0.5, "middle"), (1.0, "end")] {
        let v = h.lo + f * (h.hi - h.lo);
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"{anchor}\">{}</text>",
            left + f * pw,
            top + ph + 14.0,
            num(v)
        );
    }
    let _ = writeln!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{} ({})</text>",
        left + pw / 2.0,
        top + ph + 29.0,
        escape(h.title),
        escape(h.unit)
    );
    if let Some((v, label)) = &h.marker {
        if *v >= h.lo && *v <= h.hi && h.hi > h.lo {
            let x = left + (v - h.lo) / (h.hi - h.lo) * pw;
            let _ = writeln!(out, "<line x1=\"{x:.1}\" y1=\"{top}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#b3261e\" stroke-dasharray=\"4 3\"/>", top + ph);
            let anchor = if x > left + pw * 0.7 { "end" } else { "start" };
            let dx = if anchor == "end" { -4.0 } else { 4.0 };
            let _ = writeln!(
                out,
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#b3261e\" text-anchor=\"{anchor}\">{}</text>",
                x + dx,
                top + 10.0,
                escape(label)
            );
        }
    }
    out.push_str("</g>\n");
    out
}
