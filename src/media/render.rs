//! Off-screen rendering through mujoco-rs's EGL renderer (Mesa llvmpipe here, no GPU) and PNG
//! encoding. This module owns the GL context; it borrows the simulation's data to update the
//! scene and never changes the simulation.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;

use crate::sim::{Foot, Sim};

/// Errors of the renderer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The camera is not in the model.
    #[error("unknown camera `{name}`; the model has: {known}")]
    UnknownCamera {
        /// Name asked for.
        name: String,
        /// Comma-separated camera names.
        known: String,
    },
    /// The requested size is zero or larger than the model's off-screen buffer.
    #[error(
        "frame size {width}x{height} is outside 1x1..{max_width}x{max_height} \
         (the model's <visual><global offwidth/offheight>)"
    )]
    BadSize {
        /// Width asked for, px.
        width: u32,
        /// Height asked for, px.
        height: u32,
        /// Off-screen buffer width, px.
        max_width: u32,
        /// Off-screen buffer height, px.
        max_height: u32,
    },
    /// The GL context or MuJoCo's renderer failed.
    #[error(
        "renderer failed: {0} (headless rendering needs Mesa's EGL: run `cargo xtask provision`)"
    )]
    Gl(String),
    /// Writing a PNG failed.
    #[error("could not write {path}: {message}")]
    Write {
        /// File path.
        path: String,
        /// Reason.
        message: String,
    },
}

/// Rendering quality presets: MuJoCo's `<visual><quality>` off-screen multisampling and shadow
/// map size. Measured at 640×480 on this project's machine kind (Mesa llvmpipe, 2 cores), see
/// README: `draft` is the fastest, `default` the best-looking setting that still renders at
/// least 15 frames per second, `high` for figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Quality {
    /// No multisampling, no shadows.
    Draft,
    /// 8× multisampling, 2048 px shadow map.
    #[default]
    Default,
    /// 8× multisampling, 4096 px shadow map.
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

/// Name of the virtual camera that follows the midpoint of the two feet.
pub const FOLLOW_CAMERA: &str = "follow";

/// What to render.
#[derive(Debug, Clone)]
pub struct RenderSettings {
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
    /// Name of a camera in the model.
    pub camera: String,
    /// PNG compression.
    pub compression: png::Compression,
    /// Quality preset (`None`: the model's own `<visual><quality>`).
    pub quality: Option<Quality>,
}

/// An off-screen renderer bound to one model and camera.
pub struct Renderer {
    inner: MjRenderer,
    /// Whether the camera follows the feet's midpoint.
    follow: bool,
    width: u32,
    height: u32,
}

impl Renderer {
    /// Opens an EGL context and a MuJoCo rendering context for `sim`'s model, after applying
    /// the quality preset to the model's visual settings.
    pub fn new(sim: &mut Sim, settings: &RenderSettings) -> Result<Self, RenderError> {
        if let Some(q) = settings.quality {
            let (samples, shadow) = q.settings();
            sim.set_visual_quality(samples, shadow);
        }
        let sim: &Sim = sim;
        let model = sim.model();
        let cameras = sim.cameras();
        let fixed = cameras.iter().position(|c| *c == settings.camera);
        let follow = fixed.is_none() && settings.camera == FOLLOW_CAMERA;
        if fixed.is_none() && !follow {
            return Err(RenderError::UnknownCamera {
                name: settings.camera.clone(),
                known: format!("{}, {FOLLOW_CAMERA}", cameras.join(", ")),
            });
        }
        let global = &model.vis().global;
        let (max_width, max_height) = (global.offwidth as u32, global.offheight as u32);
        let (width, height) = (settings.width, settings.height);
        if width == 0 || height == 0 || width > max_width || height > max_height {
            return Err(RenderError::BadSize {
                width,
                height,
                max_width,
                max_height,
            });
        }
        let inner = MjRenderer::builder()
            .width(width)
            .height(height)
            .rgb(true)
            .depth(false)
            .camera(match fixed {
                Some(id) => MjvCamera::new_fixed(id),
                None => MjvCamera::new_free(model),
            })
            .build(model)
            .map_err(|e| RenderError::Gl(e.to_string()))?;
        let mut renderer = Self {
            inner,
            follow,
            width,
            height,
        };
        if follow {
            let cam = renderer.inner.camera_mut();
            cam.distance = 1.0;
            cam.azimuth = model.vis().global.azimuth as f64;
            cam.elevation = model.vis().global.elevation as f64;
        }
        Ok(renderer)
    }

    /// Shows or hides MuJoCo geom group `group` (0–5). The shipped model draws the station in
    /// group 0 and the arm in group 1.
    pub fn set_geom_group_visible(&mut self, group: usize, visible: bool) {
        if let Some(flag) = self.inner.opts_mut().geomgroup.get_mut(group) {
            *flag = u8::from(visible);
        }
    }

    /// Frame size, px.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Renders the current state and returns the RGB pixels, row-major from the top.
    pub fn render_rgb(&mut self, sim: &mut Sim) -> Result<&[u8], RenderError> {
        if self.follow {
            let mid = 0.5
                * (sim.foot_pose(Foot::A).translation.vector
                    + sim.foot_pose(Foot::B).translation.vector);
            self.inner.camera_mut().lookat = mid.into();
        }
        self.inner
            .sync_data(sim.data_mut())
            .map_err(|e| RenderError::Gl(e.to_string()))?;
        self.inner
            .render()
            .map_err(|e| RenderError::Gl(e.to_string()))?;
        self.inner
            .rgb_flat()
            .ok_or_else(|| RenderError::Gl("no RGB buffer".into()))
    }
}

/// Reads an 8-bit RGB PNG file (as [`write_png`] writes them): `(width, height, pixels)`,
/// pixels row-major from the top.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<u8>), RenderError> {
    let fail = |message: String| RenderError::Write {
        path: path.display().to_string(),
        message,
    };
    let file = File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| fail(e.to_string()))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| fail("image too large".into()))?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| fail(e.to_string()))?;
    if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
        return Err(fail(format!(
            "not 8-bit RGB ({:?}, {:?})",
            info.color_type, info.bit_depth
        )));
    }
    buf.truncate(info.buffer_size());
    Ok((info.width, info.height, buf))
}

/// Writes 8-bit RGB pixels as a PNG file.
pub fn write_png(
    path: &Path,
    rgb: &[u8],
    width: u32,
    height: u32,
    compression: png::Compression,
) -> Result<(), RenderError> {
    let fail = |e: &dyn std::fmt::Display| RenderError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let file = File::create(path).map_err(|e| fail(&e))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(compression);
    let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
    writer.write_image_data(rgb).map_err(|e| fail(&e))?;
    writer.finish().map_err(|e| fail(&e))
}
