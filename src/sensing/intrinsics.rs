//! A pinhole camera's intrinsics from MuJoCo's `fovy` (the vertical field of view) and the image
//! size: square pixels, the principal point at the image centre (MuJoCo renders that way), in
//! pixel coordinates whose pixel `(i, j)` covers `[i, i + 1) × [j, j + 1)`, rows from the top.

use nalgebra::{Point2, Point3};

/// Focal lengths and principal point, px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics {
    /// Horizontal focal length, px.
    pub fx: f64,
    /// Vertical focal length, px.
    pub fy: f64,
    /// Principal point, px from the left.
    pub cx: f64,
    /// Principal point, px from the top.
    pub cy: f64,
}

impl Intrinsics {
    /// A camera of vertical field of view `fovy_deg` rendering `width` × `height` px.
    pub fn from_fovy(fovy_deg: f64, width: u32, height: u32) -> Self {
        let f = f64::from(height) / 2.0 / (fovy_deg.to_radians() / 2.0).tan();
        Self {
            fx: f,
            fy: f,
            cx: f64::from(width) / 2.0,
            cy: f64::from(height) / 2.0,
        }
    }

    /// Where a point in the camera's optical axes (x right, y down, z forward; m) appears, px.
    pub fn project(&self, p: &Point3<f64>) -> Point2<f64> {
        Point2::new(self.cx + self.fx * p.x / p.z, self.cy + self.fy * p.y / p.z)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::Intrinsics;

    #[test]
    fn a_point_at_the_edge_of_the_vertical_field_projects_onto_the_image_edge() {
        let k = Intrinsics::from_fovy(60.0, 320, 240);
        let edge = 30f64.to_radians().tan();
        let top = k.project(&Point3::new(0.0, -edge, 1.0));
        assert!((top.x - 160.0).abs() < 1e-9 && top.y.abs() < 1e-9, "{top}");
        let bottom_right = k.project(&Point3::new(edge * 4.0 / 3.0, edge, 2.0 / 2.0));
        assert!((bottom_right.x - 320.0).abs() < 1e-9 && (bottom_right.y - 240.0).abs() < 1e-9);
    }
}
