//! Off-screen rendering through mujoco-rs's EGL renderer: the first EGL device that opens a
//! context — an NVIDIA GPU's where EGL finds one, else Mesa's software rasteriser (llvmpipe).
//! A renderer owns its GL context and its own `MjData` (on a copy of the simulation's model),
//! and draws a recorded state, [`FrameState`]: frames are a function of the recorded joint
//! positions only, so one context or several give the same pixels.
//!
//! Architecture invariant: a renderer's GL context is used only by the thread that created
//! it; the simulation's data is never touched here.

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;

use super::camera::CameraChoice;
use super::RenderError;

/// What a frame shows: the simulation's `qpos` when the frame was due.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameState {
    /// Frame number, from 0.
    pub index: usize,
    /// The whole `qpos` of the simulation.
    pub qpos: Vec<f64>,
}

/// An off-screen renderer bound to one model and camera.
pub struct Renderer {
    inner: MjRenderer,
    data: MjData<Box<MjModel>>,
    camera: CameraChoice,
    width: u32,
    height: u32,
}

impl Renderer {
    /// Opens an EGL context and a MuJoCo rendering context for `model` (its visual quality
    /// already set), `width` × `height` px, seen through `camera`.
    pub fn new(
        model: &MjModel,
        width: u32,
        height: u32,
        camera: &CameraChoice,
    ) -> Result<Self, RenderError> {
        let global = &model.vis().global;
        let (max_width, max_height) = (global.offwidth as u32, global.offheight as u32);
        if width == 0 || height == 0 || width > max_width || height > max_height {
            return Err(RenderError::BadSize {
                width,
                height,
                max_width,
                max_height,
            });
        }
        let cam = match camera {
            CameraChoice::Fixed { id, .. } => MjvCamera::new_fixed(*id),
            _ => MjvCamera::new_free(model),
        };
        let inner = MjRenderer::builder()
            .width(width)
            .height(height)
            .rgb(true)
            .depth(false)
            .camera(cam)
            .build(model)
            .map_err(|e| RenderError::Context(e.to_string()))?;
        let mut renderer = Self {
            inner,
            data: MjData::new(Box::new(model.clone())),
            camera: camera.clone(),
            width,
            height,
        };
        let vis = &model.vis().global;
        let cam = renderer.inner.camera_mut();
        cam.azimuth = f64::from(vis.azimuth);
        cam.elevation = f64::from(vis.elevation);
        if let CameraChoice::Route { lookat, distance } = camera {
            cam.lookat = *lookat;
            cam.distance = *distance;
        }
        if let CameraChoice::Follow { distance, .. } = camera {
            cam.distance = *distance;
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

    /// Renders `state` and returns the RGB pixels, row-major from the top.
    pub fn render(&mut self, state: &FrameState) -> Result<&[u8], RenderError> {
        self.data.qpos_mut().copy_from_slice(&state.qpos);
        self.data.forward_kinematics();
        if let CameraChoice::Follow { feet_sites, .. } = self.camera {
            let (a, b) = (
                self.data.site_xpos()[feet_sites[0]],
                self.data.site_xpos()[feet_sites[1]],
            );
            self.inner.camera_mut().lookat = std::array::from_fn(|i| 0.5 * (a[i] + b[i]));
        }
        self.inner
            .sync_data(&mut self.data)
            .map_err(|e| RenderError::Render(e.to_string()))?;
        self.inner
            .render()
            .map_err(|e| RenderError::Render(e.to_string()))?;
        self.inner
            .rgb_flat()
            .ok_or_else(|| RenderError::Render("no RGB buffer".into()))
    }
}
