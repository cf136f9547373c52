//! The plots' shared look: sizes, fonts and colours (plotters).

use plotters::prelude::*;

/// The landing plot's size, px.
pub const SIZE: (u32, u32) = (960, 540);
/// A joint plot's size, px.
pub const JOINT_SIZE: (u32, u32) = (960, 1080);
/// Tick labels, axis names, legends (plotters writes a size `s` as `s / 1.24` px in SVG and
/// draws it so in PNG: 15 is 12.1 px).
pub const LABEL_FONT: f64 = 15.0;
/// The phases' names.
pub const PHASE_FONT: f64 = 16.0;
/// Captions.
pub const CAPTION_FONT: f64 = 24.0;

/// The plots' font of size `size`.
pub fn font(size: f64) -> FontDesc<'static> {
    ("sans-serif", size).into_font()
}

pub const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
