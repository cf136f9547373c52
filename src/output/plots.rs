//! Plots written with each run (plotters, SVG and PNG): each step's joint angles against time,
//! commanded and measured (like the seed report's figures 5 and 7), and the landing errors.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kinematics::JOINT_NAMES;

/// One telemetry sample for plotting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Simulated time, s.
    pub t: f64,
    /// Measured joint angles, rad, model order.
    pub q: [f64; 7],
    /// Commanded joint angles, rad.
    pub cmd: [f64; 7],
}

/// A step's time span and label.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSpan {
    /// Step number, from 1.
    pub index: usize,
    /// Label, e.g. `s0 -> s1 (foot b)`.
    pub label: String,
    /// Start and end, simulated seconds.
    pub t0: f64,
    /// End, s.
    pub t1: f64,
    /// Landing position error, mm.
    pub landing_mm: f64,
    /// Landing orientation error, deg.
    pub landing_deg: f64,
}

/// A plot could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[error("could not write plot {path}: {message}")]
pub struct PlotError {
    /// File.
    pub path: PathBuf,
    /// Reason.
    pub message: String,
}

const SIZE: (u32, u32) = (960, 540);
const COLORS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Draws the joint-angle chart of one step.
fn draw_joints<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    span: &StepSpan,
    samples: &[Sample],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let pts: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.t >= span.t0 && s.t <= span.t1)
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &pts {
        for v in s.q.iter().chain(&s.cmd) {
            lo = lo.min(v.to_degrees());
            hi = hi.max(v.to_degrees());
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Step {}: {} — joint angles", span.index, span.label),
            ("sans-serif", 22),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(span.t0..span.t1.max(span.t0 + 1e-3), (lo - pad)..(hi + pad))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("simulated time (s)")
        .y_desc("angle (deg)")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for (j, name) in JOINT_NAMES.iter().enumerate() {
        let color = COLORS[j];
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|s| (s.t, s.q[j].to_degrees())),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!("{name} measured"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        chart
            .draw_series(DashedLineSeries::new(
                pts.iter().map(|s| (s.t, s.cmd[j].to_degrees())),
                6,
                4,
                color.stroke_width(1),
            ))
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    root.draw(&Text::new(
        "solid: measured, dashed: commanded",
        (70, SIZE.1 as i32 - 18),
        ("sans-serif", 13).into_font(),
    ))
    .map_err(err)?;
    root.present().map_err(err)
}

/// One panel of the landing chart: title, unit, value of a step, colour.
type Panel = (&'static str, &'static str, fn(&StepSpan) -> f64, RGBColor);

/// Draws the landing errors of every step.
fn draw_landing<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    spans: &[StepSpan],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(SIZE.0 / 2);
    let n = spans.len().max(1) as f64;
    let position: Panel = (
        "landing position error",
        "error (µm)",
        |s| s.landing_mm * 1000.0,
        COLORS[0],
    );
    let orientation: Panel = (
        "landing orientation error",
        "error (millidegrees)",
        |s| s.landing_deg * 1000.0,
        COLORS[3],
    );
    for (area, (title, unit, value, color)) in [(left, position), (right, orientation)] {
        let top = spans.iter().map(value).fold(0.0, f64::max).max(1e-6) * 1.2;
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0.5..(n + 0.5), 0.0..top)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("step")
            .y_desc(unit)
            .x_labels(spans.len().max(1))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(spans.iter().map(|s| {
                let x = s.index as f64;
                Rectangle::new([(x - 0.3, 0.0), (x + 0.3, value(s))], color.filled())
            }))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

fn write_both(
    dir: &Path,
    stem: &str,
    svg: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
    bitmap: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<Vec<PathBuf>, PlotError> {
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    let fail = |path: &Path, message: String| PlotError {
        path: path.to_path_buf(),
        message,
    };
    svg(SVGBackend::new(&svg_path, SIZE).into_drawing_area()).map_err(|m| fail(&svg_path, m))?;
    bitmap(BitMapBackend::new(&png_path, SIZE).into_drawing_area())
        .map_err(|m| fail(&png_path, m))?;
    Ok(vec![svg_path, png_path])
}

/// Writes `step_NN_joints.{svg,png}` for every step and `landing.{svg,png}` into `dir`.
pub fn write_plots(
    dir: &Path,
    samples: &[Sample],
    spans: &[StepSpan],
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|e| PlotError {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut out = Vec::new();
    for span in spans {
        let stem = format!("step_{:02}_joints", span.index);
        out.extend(write_both(
            dir,
            &stem,
            |a| draw_joints(a, span, samples),
            |a| draw_joints(a, span, samples),
        )?);
    }
    if !spans.is_empty() {
        out.extend(write_both(
            dir,
            "landing",
            |a| draw_landing(a, spans),
            |a| draw_landing(a, spans),
        )?);
    }
    Ok(out)
}
