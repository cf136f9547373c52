//! Plots written with each run (plotters, SVG and PNG): each step's joint positions, velocities
//! and accelerations against time, commanded and measured (like the seed report's figures 5
//! and 7), each phase a shaded band, and the landing errors (`landing_plot.rs`). Joint names
//! and count come from the model. Every text is at least 12 px at the plot's own size (the
//! report page never shows a plot smaller than 11/12 of it).

use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::file_names::{step_plot_stem, LANDING_PLOT_STEM, PLOT_EXTENSIONS};
use super::landing_plot::draw_landing;
use super::plot_style::{font, CAPTION_FONT, COLORS, JOINT_SIZE, LABEL_FONT, PHASE_FONT, SIZE};
use super::rgb_png::encode_rgb_png;
use super::step_span::StepSpan;

/// One sample for plotting: measured and commanded joint positions, velocities and
/// accelerations, model order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Simulated time, s.
    pub t: f64,
    /// What the arm was doing (the telemetry's `phase`).
    pub phase: &'static str,
    /// Measured (index 0) and commanded (index 1) joint angles, rad.
    pub q: [Vec<f64>; 2],
    /// Measured and commanded joint rates, rad/s.
    pub qd: [Vec<f64>; 2],
    /// Measured and commanded joint accelerations, rad/s².
    pub qdd: [Vec<f64>; 2],
}

/// Which quantity a panel shows.
#[derive(Debug, Clone, Copy)]
enum Quantity {
    Position,
    Velocity,
    Acceleration,
}

impl Quantity {
    fn of(self, s: &Sample, which: usize, j: usize) -> f64 {
        let v = match self {
            Quantity::Position => &s.q[which],
            Quantity::Velocity => &s.qd[which],
            Quantity::Acceleration => &s.qdd[which],
        };
        v.get(j).copied().unwrap_or(f64::NAN).to_degrees()
    }

    fn label(self) -> &'static str {
        match self {
            Quantity::Position => "angle (deg)",
            Quantity::Velocity => "rate (deg/s)",
            Quantity::Acceleration => "acceleration (deg/s²)",
        }
    }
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

/// Draws one step's three panels (positions, rates, accelerations), measured solid and
/// commanded dashed.
fn draw_joints<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    span: &StepSpan,
    names: &[String],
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
    let panels = root.split_evenly((3, 1));
    for (k, (area, quantity)) in panels
        .into_iter()
        .zip([
            Quantity::Position,
            Quantity::Velocity,
            Quantity::Acceleration,
        ])
        .enumerate()
    {
        let caption = (k == 0).then(|| format!("Step {}: {}", span.index, span.label));
        draw_panel(area, span, names, &pts, quantity, caption).map_err(|e| e.to_string())?;
    }
    root.draw(&Text::new(
        "solid: measured, dashed: commanded; shaded: the phases",
        (70, JOINT_SIZE.1 as i32 - 20),
        font(LABEL_FONT),
    ))
    .map_err(err)?;
    root.present().map_err(err)
}

/// The range of `quantity` over `pts`, measured and commanded, every joint; `(-1, 1)` when it
/// has no finite value.
fn value_range(pts: &[&Sample], joints: usize, quantity: Quantity) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in pts {
        for j in 0..joints {
            for which in 0..2 {
                let v = quantity.of(s, which, j);
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    (lo, hi)
}

fn draw_panel<DB: DrawingBackend>(
    area: DrawingArea<DB, Shift>,
    span: &StepSpan,
    names: &[String],
    pts: &[&Sample],
    quantity: Quantity,
    caption: Option<String>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = value_range(pts, names.len(), quantity);
    let pad = ((hi - lo) * 0.05).max(1.0);
    let mut builder = ChartBuilder::on(&area);
    // The phases are named in the top panel only.
    let caption_row = caption.is_some();
    if let Some(c) = caption {
        builder.caption(c, font(CAPTION_FONT));
    }
    let mut chart = builder
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(76)
        .build_cartesian_2d(span.t0..span.t1.max(span.t0 + 1e-3), (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("simulated time (s)")
        .y_desc(quantity.label())
        .label_style(font(LABEL_FONT))
        .axis_desc_style(font(LABEL_FONT))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    draw_phase_marks(&mut chart, pts, (lo - pad, hi + pad), caption_row)?;
    draw_joint_lines(&mut chart, names, pts, quantity)?;
    if matches!(quantity, Quantity::Position) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(font(LABEL_FONT))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

/// Where each phase of the step begins, from `pts`: its time and its name (the closing looks
/// and approaches as one `approach`).
fn phase_starts(pts: &[&Sample]) -> Vec<(f64, &'static str)> {
    let mut out: Vec<(f64, &'static str)> = Vec::new();
    for s in pts {
        let name = if s.phase == "look" {
            "approach"
        } else {
            s.phase
        };
        if out.last().is_none_or(|(_, last)| *last != name) {
            out.push((s.t, name));
        }
    }
    out
}

/// The colour of a phase's band (the page's 3D replay uses the same).
fn phase_colour(name: &str) -> RGBColor {
    match name {
        "lift-off" | "back-off" => RGBColor(127, 167, 214),
        "transfer" => RGBColor(31, 78, 140),
        "look" => RGBColor(155, 107, 194),
        "approach" => RGBColor(224, 160, 64),
        "settle" => RGBColor(27, 127, 75),
        "hold" => RGBColor(179, 38, 30),
        _ => RGBColor(184, 192, 204),
    }
}

/// A light band over each phase of the step, over the value range `y`, a thin line where each
/// begins (but the first), and with `named`, the phase's name at the top.
fn draw_phase_marks<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    pts: &[&Sample],
    (y0, y1): (f64, f64),
    named: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB::ErrorType: 'static,
{
    let grey = RGBColor(150, 150, 150);
    let starts = phase_starts(pts);
    let end = pts.last().map_or(0.0, |s| s.t);
    let (t_lo, t_hi) = (chart.x_range().start, chart.x_range().end);
    let px_per_s = f64::from(chart.plotting_area().dim_in_pixel().0) / (t_hi - t_lo).max(1e-9);
    for (k, &(t, name)) in starts.iter().enumerate() {
        let until = starts.get(k + 1).map_or(end, |next| next.0);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(t, y0), (until, y1)],
            phase_colour(name).mix(0.12).filled(),
        )))?;
        if k > 0 {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(t, y0), (t, y1)],
                grey.stroke_width(1),
            )))?;
        }
        // A name is written where its band is wide enough for it (about 0.6 em a letter).
        let fits = (until - t) * px_per_s >= 0.6 * PHASE_FONT / 1.24 * (name.len() as f64 + 1.0);
        if named && fits {
            chart.draw_series(std::iter::once(Text::new(
                name,
                (t, y1),
                font(PHASE_FONT).color(&RGBColor(70, 70, 70)),
            )))?;
        }
    }
    Ok(())
}

/// Each joint's line in `chart`: measured solid (labelled with its name), commanded dashed.
fn draw_joint_lines<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    names: &[String],
    pts: &[&Sample],
    quantity: Quantity,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB::ErrorType: 'static,
{
    for (j, name) in names.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|s| (s.t, quantity.of(s, 0, j))),
                color.stroke_width(2),
            ))?
            .label(name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        chart.draw_series(DashedLineSeries::new(
            pts.iter().map(|s| (s.t, quantity.of(s, 1, j))),
            6,
            4,
            color.stroke_width(1),
        ))?;
    }
    Ok(())
}

fn write_both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    svg: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
    bitmap: impl FnOnce(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<Vec<PathBuf>, PlotError> {
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    let fail = |path: &Path, message: String| PlotError {
        path: path.to_path_buf(),
        message,
    };
    svg(SVGBackend::new(&svg_path, size).into_drawing_area()).map_err(|m| fail(&svg_path, m))?;
    let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    bitmap(BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area())
        .map_err(|m| fail(&png_path, m))?;
    let bytes = encode_rgb_png(&rgb, size.0, size.1, png::Compression::default())
        .map_err(|e| fail(&png_path, e.to_string()))?;
    std::fs::write(&png_path, bytes).map_err(|e| fail(&png_path, e.to_string()))?;
    Ok(vec![svg_path, png_path])
}

/// The plot files [`write_plots`] writes for `steps` steps, relative to its folder.
pub fn plot_files(steps: usize) -> Vec<String> {
    let mut stems: Vec<String> = (1..=steps).map(step_plot_stem).collect();
    if steps > 0 {
        stems.push(LANDING_PLOT_STEM.to_string());
    }
    stems
        .iter()
        .flat_map(|stem| PLOT_EXTENSIONS.map(|ext| format!("{stem}.{ext}")))
        .collect()
}

/// Writes `step_NN_joints.{svg,png}` for every step and `landing.{svg,png}` into `dir`
/// (which must exist), joints named `names`.
pub fn write_plots(
    dir: &Path,
    names: &[String],
    samples: &[Sample],
    spans: &[StepSpan],
) -> Result<Vec<PathBuf>, PlotError> {
    let mut out = Vec::new();
    for span in spans {
        let stem = step_plot_stem(span.index);
        out.extend(write_both(
            dir,
            &stem,
            JOINT_SIZE,
            |a| draw_joints(a, span, names, samples),
            |a| draw_joints(a, span, names, samples),
        )?);
    }
    if !spans.is_empty() {
        out.extend(write_both(
            dir,
            LANDING_PLOT_STEM,
            SIZE,
            |a| draw_landing(a, spans),
            |a| draw_landing(a, spans),
        )?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample at `t` in `phase`, one joint at rest.
    fn at(t: f64, phase: &'static str) -> Sample {
        Sample {
            t,
            phase,
            q: [vec![t], vec![t]],
            qd: [vec![0.0], vec![0.0]],
            qdd: [vec![0.0], vec![0.0]],
        }
    }

    #[test]
    fn the_closing_looks_and_approaches_are_one_phase() {
        let samples = [
            at(0.0, "lift-off"),
            at(1.0, "transfer"),
            at(2.0, "look"),
            at(2.5, "approach"),
            at(3.0, "look"),
            at(3.5, "approach"),
            at(4.0, "settle"),
        ];
        let pts: Vec<&Sample> = samples.iter().collect();
        assert_eq!(
            phase_starts(&pts),
            [
                (0.0, "lift-off"),
                (1.0, "transfer"),
                (2.0, "approach"),
                (4.0, "settle")
            ]
        );
    }

    #[test]
    fn a_joint_plot_names_the_phases_of_its_step() {
        let dir = tempfile::tempdir().unwrap();
        let samples: Vec<Sample> = (0..40)
            .map(|k| {
                at(
                    k as f64 * 0.1,
                    ["lift-off", "transfer", "approach", "hold"][k / 10],
                )
            })
            .collect();
        let span = StepSpan {
            index: 1,
            label: "s0 -> s1 (foot b)".into(),
            t0: 0.0,
            t1: 3.9,
            landing_mm: 0.001,
            landing_deg: 0.001,
            tolerance_mm: 0.5,
            tolerance_deg: 2.0,
        };
        write_plots(dir.path(), &["j1".into()], &samples, &[span]).unwrap();
        let svg = std::fs::read_to_string(dir.path().join("step_01_joints.svg")).unwrap();
        for phase in ["lift-off", "transfer", "approach", "hold"] {
            assert!(svg.contains(phase), "{phase} not named");
        }
    }
}
