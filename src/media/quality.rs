//! Image settings defined once for the scenario files, the command line and the library:
//! quality presets (MuJoCo's `<visual><quality>`) and PNG compression levels.

use serde::{Deserialize, Serialize};

/// Rendering quality presets: off-screen multisampling and shadow map size. Measured at 640×480
/// on this project's machine kind (Mesa llvmpipe, 2 cores), see README: `draft` is the
/// fastest, `default` the best-looking setting that still renders at least 15 frames per
/// second, `high` for figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Quality {
    /// No multisampling, no shadows: quick looks.
    Draft,
    /// 8× multisampling, 2048 px shadow map.
    #[default]
    Default,
    /// 8× multisampling, 4096 px shadow map: figures.
    High,
}

impl Quality {
    /// `(offsamples, shadowsize)` for `<visual><quality>`.
    pub fn settings(self) -> (i32, i32) {
        match self {
            Quality::Draft => (0, 0),
            Quality::Default => (8, 2048),
            Quality::High => (8, 4096),
        }
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Quality::Draft => "draft",
            Quality::Default => "default",
            Quality::High => "high",
        }
    }
}

/// PNG compression of the frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum PngCompression {
    /// Fastest encoding, larger files (the default: a third larger than `best`, a twentieth of
    /// its time).
    #[default]
    Fast,
    /// zlib's default level.
    Balanced,
    /// Smallest files, slowest.
    Best,
    /// Stored, no compression: fastest, largest.
    None,
}

impl PngCompression {
    /// The `png` crate's level.
    pub fn level(self) -> png::Compression {
        match self {
            PngCompression::Fast => png::Compression::Fast,
            PngCompression::Balanced => png::Compression::Balanced,
            PngCompression::Best => png::Compression::High,
            PngCompression::None => png::Compression::NoCompression,
        }
    }

    /// An upper estimate of a frame's PNG size as a fraction of its raw RGB size, for the
    /// output estimate made before a run (measured on the shipped scenes: fast 0.25, balanced
    /// and best 0.17; rounded up).
    pub fn size_factor(self) -> f64 {
        match self {
            PngCompression::Fast => 0.35,
            PngCompression::Balanced | PngCompression::Best => 0.25,
            PngCompression::None => 1.01,
        }
    }
}
