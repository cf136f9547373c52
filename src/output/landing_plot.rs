//! The landing plot: each step's landing position error (mm) and orientation error (deg) as
//! bars on a logarithmic axis, with the capture tolerance the magnet latches within drawn as a
//! dashed line, so an error of a micrometre and a tolerance of half a millimetre read on one
//! chart.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot_style::{font, CAPTION_FONT, COLORS, LABEL_FONT, SIZE};
use super::step_span::StepSpan;

/// One panel: title, axis name, unit, a step's value, the tolerance of a step, colour.
type Panel = (
    &'static str,
    &'static str,
    &'static str,
    fn(&StepSpan) -> f64,
    fn(&StepSpan) -> f64,
    RGBColor,
);

/// The tolerance line's colour.
const TOLERANCE: RGBColor = RGBColor(179, 38, 30);
/// The smallest error drawn, mm or deg: a bar of an exact landing still shows.
const FLOOR: f64 = 1e-7;

/// Draws the landing errors of every step.
pub fn draw_landing<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    spans: &[StepSpan],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(SIZE.0 / 2);
    let position: Panel = (
        "landing position error",
        "error (mm)",
        "mm",
        |s| s.landing_mm,
        |s| s.tolerance_mm,
        COLORS[0],
    );
    let orientation: Panel = (
        "landing orientation error",
        "error (deg)",
        "deg",
        |s| s.landing_deg,
        |s| s.tolerance_deg,
        COLORS[3],
    );
    for (area, panel) in [(left, position), (right, orientation)] {
        draw_panel(&area, spans, panel).map_err(err)?;
    }
    root.present().map_err(err)
}

/// The axis range: a decade below the smallest value to twice the largest value or tolerance.
fn range(spans: &[StepSpan], value: fn(&StepSpan) -> f64, tol: fn(&StepSpan) -> f64) -> (f64, f64) {
    let finite = |v: f64| v.is_finite().then_some(v.max(FLOOR));
    let values = spans.iter().filter_map(|s| finite(value(s)));
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values
        .chain(spans.iter().filter_map(|s| finite(tol(s))))
        .fold(FLOOR, f64::max);
    let lo = if lo.is_finite() { lo / 10.0 } else { FLOOR };
    (lo.min(hi / 10.0), hi * 2.0)
}

/// An axis value as written: plain from 0.01 up, else with an exponent.
fn label(v: f64) -> String {
    if v >= 0.01 {
        format!("{v}")
    } else {
        format!("{v:.0e}")
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    spans: &[StepSpan],
    (title, axis, unit, value, tol, color): Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB::ErrorType: 'static,
{
    let n = spans.len().max(1) as f64;
    let (lo, hi) = range(spans, value, tol);
    let mut chart = ChartBuilder::on(area)
        .caption(title, font(CAPTION_FONT))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(80)
        .build_cartesian_2d(0.5..(n + 0.5), (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("step")
        .y_desc(axis)
        .label_style(font(LABEL_FONT))
        .axis_desc_style(font(LABEL_FONT))
        .x_labels(spans.len().max(1))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|v| label(*v))
        .draw()?;
    chart.draw_series(spans.iter().map(|s| {
        let x = s.index as f64;
        Rectangle::new(
            [(x - 0.3, lo), (x + 0.3, value(s).max(FLOOR))],
            color.filled(),
        )
    }))?;
    for s in spans.iter().filter(|s| tol(s).is_finite() && tol(s) > 0.0) {
        let (x, t) = (s.index as f64, tol(s));
        chart.draw_series(DashedLineSeries::new(
            [(x - 0.45, t), (x + 0.45, t)],
            6,
            4,
            TOLERANCE.stroke_width(2),
        ))?;
    }
    if let Some(t) = spans.iter().map(tol).find(|t| t.is_finite() && *t > 0.0) {
        chart.draw_series(std::iter::once(Text::new(
            format!("capture tolerance {} {unit}", label(t)),
            (0.55, t / 1.3),
            font(LABEL_FONT).color(&TOLERANCE),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn span(index: usize, mm: f64) -> StepSpan {
        StepSpan {
            index,
            label: String::new(),
            t0: 0.0,
            t1: 1.0,
            landing_mm: mm,
            landing_deg: 0.0,
            tolerance_mm: 0.5,
            tolerance_deg: 2.0,
        }
    }

    #[test]
    fn the_axis_holds_the_errors_and_the_tolerance() {
        let spans = [span(1, 1e-4), span(2, 3e-3)];
        let (lo, hi) = range(&spans, |s| s.landing_mm, |s| s.tolerance_mm);
        assert!(lo <= 1e-5 && hi >= 1.0, "{lo}..{hi}");
        let (lo, hi) = range(&spans, |s| s.landing_deg, |s| s.tolerance_deg);
        assert!(lo > 0.0 && lo <= FLOOR && hi >= 4.0, "{lo}..{hi}");
    }

    #[test]
    fn the_landing_plot_draws_the_tolerance_in_mm_and_deg() {
        let dir = tempfile::tempdir().unwrap();
        super::super::plots::write_plots(dir.path(), &["j1".into()], &[], &[span(1, 1e-4)])
            .unwrap();
        let svg = std::fs::read_to_string(dir.path().join("landing.svg")).unwrap();
        for text in [
            "error (mm)",
            "error (deg)",
            "capture tolerance 0.5 mm",
            "capture tolerance 2 deg",
        ] {
            assert!(svg.contains(text), "no `{text}`");
        }
        assert!(!svg.contains("µm") && !svg.contains("millidegrees"));
    }
}
