//! Off-screen rendering through mujoco-rs's EGL renderer: the first EGL device that opens a
//! context — an NVIDIA GPU's where EGL finds one, else Mesa's software rasteriser (llvmpipe).
//! A renderer owns its GL context and its own `MjData` (on a copy of the simulation's model),
//! and draws a recorded state, [`FrameState`]: frames are a function of the recorded joint
//! positions only, so one context or several give the same pixels.
//!
//! Architecture invariant: a renderer's GL context is used only by the thread that created
//! it; the simulation's data is never touched here.
//!
//! A renderer knows which GL implementation drew its context (`GL_RENDERER`, read once when
//! the context opens): the frames pipeline renders in worker processes on a software
//! rasteriser and on threads on a GPU.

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
    gl_renderer: Option<String>,
}

/// Refuses a frame size of zero or beyond the model's off-screen buffer
/// (`<visual><global offwidth/offheight>`): checked before a walk opens its folder.
pub fn check_size(model: &MjModel, width: u32, height: u32) -> Result<(), RenderError> {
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
    Ok(())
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
        check_size(model, width, height)?;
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
        // The builder leaves its context current on this thread.
        let gl_renderer = current_gl_renderer();
        let mut renderer = Self {
            inner,
            data: MjData::new(Box::new(model.clone())),
            camera: camera.clone(),
            width,
            height,
            gl_renderer,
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

    /// Draws from now on through the model's camera `camera` (a [`CameraChoice::Fixed`]; any
    /// other choice is ignored).
    pub fn use_camera(&mut self, camera: &CameraChoice) {
        if let CameraChoice::Fixed { id, .. } = camera {
            *self.inner.camera_mut() = MjvCamera::new_fixed(*id);
            self.camera = camera.clone();
        }
    }

    /// Frame size, px.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The GL implementation drawing this renderer's frames (`GL_RENDERER`, e.g.
    /// `llvmpipe (LLVM 15.0.6, 256 bits)` or an NVIDIA GPU's name), when it could be read.
    pub fn gl_renderer(&self) -> Option<&str> {
        self.gl_renderer.as_deref()
    }

    /// Whether the frames are drawn on the GPU: a `GL_RENDERER` that was read and names none of
    /// Mesa's software rasterisers (llvmpipe, softpipe, swrast). `false` when it could not be
    /// read.
    pub fn is_hardware(&self) -> bool {
        self.gl_renderer.as_deref().is_some_and(|r| {
            let r = r.to_ascii_lowercase();
            !["llvmpipe", "softpipe", "swrast", "software"]
                .iter()
                .any(|s| r.contains(s))
        })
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

/// `GL_RENDERER` of the GL context current on this thread, through the EGL library already
/// loaded (mujoco-rs opens its contexts with EGL; `eglGetProcAddress` hands out core GL
/// functions too, as EGL 1.5, glvnd, Mesa and NVIDIA do). `None` when EGL is not loaded or
/// gives no `glGetString`.
#[cfg(target_os = "linux")]
fn current_gl_renderer() -> Option<String> {
    use std::ffi::{c_char, c_void, CStr};
    const GL_RENDERER: u32 = 0x1F01;
    type GetProcAddress = unsafe extern "C" fn(*const c_char) -> *mut c_void;
    type GetString = unsafe extern "C" fn(u32) -> *const c_char;
    for name in [c"libEGL.so.1", c"libEGL.so"] {
        // SAFETY: RTLD_NOLOAD only finds a library this process already loaded (it loads
        // nothing); the handle is closed below, which only drops the reference this took.
        let lib = unsafe { libc::dlopen(name.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD) };
        if lib.is_null() {
            continue;
        }
        // SAFETY: `lib` is a live handle; the symbol, when found, is EGL's
        // `eglGetProcAddress`, whose C signature `GetProcAddress` is.
        let found = unsafe { libc::dlsym(lib, c"eglGetProcAddress".as_ptr()) };
        let text = (!found.is_null())
            .then(|| {
                // SAFETY: see above: `found` is `eglGetProcAddress`.
                let get_proc: GetProcAddress = unsafe { std::mem::transmute(found) };
                // SAFETY: a NUL-terminated name; the result is null or `glGetString`.
                let gs = unsafe { get_proc(c"glGetString".as_ptr()) };
                if gs.is_null() {
                    return None;
                }
                // SAFETY: `gs` is `glGetString`, of that C signature; the caller's context is
                // current on this thread; it returns null or a static NUL-terminated string.
                let s = unsafe { std::mem::transmute::<*mut c_void, GetString>(gs)(GL_RENDERER) };
                // SAFETY: non-null: a NUL-terminated string owned by the GL implementation.
                (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
            })
            .flatten();
        // SAFETY: the handle from dlopen above, closed once.
        unsafe { libc::dlclose(lib) };
        if text.is_some() {
            return text;
        }
    }
    None
}

#[cfg(not(target_os = "linux"))]
fn current_gl_renderer() -> Option<String> {
    None
}
