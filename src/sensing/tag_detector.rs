//! Finding a tag in an image and its pose: the reference AprilTag detector (the AprilRobotics
//! C library through the `apriltag` crate) on the gray image, then the library's pose estimate
//! (orthogonal iteration from both of a square's ambiguous starts, the better one kept), and
//! the reprojection error of the four corners under that pose as its uncertainty.

use apriltag::{Detector, DetectorBuilder, Family, Image, TagParams};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion};

use super::intrinsics::Intrinsics;
use super::SensingError;

/// Orthogonal-iteration steps of the pose estimate (the library's own default is 50).
const POSE_ITERATIONS: usize = 50;

/// A tag found in an image.
#[derive(Debug, Clone, PartialEq)]
pub struct TagSighting {
    /// The tag's id.
    pub id: u32,
    /// Its corners, px: `(-1, 1)`, `(1, 1)`, `(1, -1)`, `(-1, -1)` of the tag's own x/y (y
    /// down), as the library orders them.
    pub corners: [[f64; 2]; 4],
    /// The tag's pose in the camera's optical axes (x right, y down, z forward).
    pub pose: Isometry3<f64>,
    /// RMS distance between the found corners and the corners projected under `pose`, px.
    pub reprojection_px: f64,
}

/// The detector of `tag36h11` tags: one thread, full resolution, edges refined.
pub struct TagDetector {
    inner: Detector,
}

impl std::fmt::Debug for TagDetector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("TagDetector(tag36h11)")
    }
}

impl TagDetector {
    /// A detector that corrects up to one flipped bit of a code.
    pub fn new() -> Result<Self, SensingError> {
        let mut inner = DetectorBuilder::new()
            .add_family_bits(Family::tag_36h11(), 1)
            .build()
            .map_err(|e| SensingError::Detector(e.to_string()))?;
        inner.set_thread_number(1);
        inner.set_decimation(1.0);
        inner.set_refine_edges(true);
        Ok(Self { inner })
    }

    /// Every tag in the RGB image `rgb` (`width` × `height`, rows from the top), each with its
    /// pose for a black square `edge_m` across (an id not in `edge_m` is skipped: `None`).
    pub fn find(
        &mut self,
        rgb: &[u8],
        width: u32,
        height: u32,
        camera: &Intrinsics,
        edge_m: impl Fn(u32) -> Option<f64>,
    ) -> Result<Vec<TagSighting>, SensingError> {
        let image = gray(rgb, width as usize, height as usize)?;
        let mut out = Vec::new();
        for det in self.inner.detect(&image) {
            let id = det.id() as u32;
            let Some(edge) = edge_m(id) else { continue };
            let params = TagParams {
                tagsize: edge,
                fx: camera.fx,
                fy: camera.fy,
                cx: camera.cx,
                cy: camera.cy,
            };
            let best = det
                .estimate_tag_pose_orthogonal_iteration(&params, POSE_ITERATIONS)
                .into_iter()
                .min_by(|a, b| a.error.total_cmp(&b.error));
            let Some(best) = best else { continue };
            let pose = isometry(best.pose.rotation().data(), best.pose.translation().data());
            let corners = det.corners();
            out.push(TagSighting {
                id,
                corners,
                pose,
                reprojection_px: reprojection_px(&pose, edge, camera, &corners),
            });
        }
        Ok(out)
    }
}

/// The image's luma (ITU-R BT.601 weights) in the detector's buffer.
fn gray(rgb: &[u8], width: usize, height: usize) -> Result<Image, SensingError> {
    if rgb.len() != width * height * 3 {
        return Err(SensingError::Detector(format!(
            "an RGB image of {} bytes is not {width} x {height}",
            rgb.len()
        )));
    }
    let mut image = Image::zeros_with_alignment(width, height, 64)
        .map_err(|e| SensingError::Detector(e.to_string()))?;
    let stride = image.stride();
    let buf = image.as_slice_mut();
    for (y, row) in rgb.chunks_exact(width * 3).enumerate() {
        for (x, p) in row.chunks_exact(3).enumerate() {
            let l = 0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2]);
            buf[y * stride + x] = l.round().clamp(0.0, 255.0) as u8;
        }
    }
    Ok(image)
}

/// A pose from the library's row-major rotation and translation.
fn isometry(r: &[f64], t: &[f64]) -> Isometry3<f64> {
    let m = Matrix3::from_row_slice(&r[..9]);
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m));
    Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), rot)
}

/// RMS reprojection error of a square tag's corners under `pose`, px.
pub fn reprojection_px(
    pose: &Isometry3<f64>,
    edge_m: f64,
    camera: &Intrinsics,
    corners: &[[f64; 2]; 4],
) -> f64 {
    let h = edge_m / 2.0;
    let object = [(-h, h), (h, h), (h, -h), (-h, -h)];
    let sum: f64 = object
        .iter()
        .zip(corners)
        .map(|(&(x, y), c)| {
            let p = camera.project(&(pose * Point3::new(x, y, 0.0)));
            (p.x - c[0]).powi(2) + (p.y - c[1]).powi(2)
        })
        .sum();
    (sum / 4.0).sqrt()
}
