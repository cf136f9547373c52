//! Denavit–Hartenberg tables, standard and modified (Craig), compiled to a [`Chain`], and read
//! from TOML text with their units stated.
//!
//! Standard (distal) convention, one row per joint i:
//! `A_i = Rz(θ_i + offset_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)` (Spong, *Robot Modeling and
//! Control*, §3.2; the seed report's table uses it).
//! Modified (proximal) convention, row i holds `α_{i-1}, a_{i-1}, d_i, θ_i`:
//! `A_i = Rx(α_{i-1}) · Tx(a_{i-1}) · Rz(θ_i + offset_i) · Tz(d_i)` (Craig, *Introduction to
//! Robotics*, eq. 3.6).
//!
//! A table file (TOML):
//!
//! ```toml
//! convention = "standard"     # or "modified"
//! length_unit = "mm"          # "m" or "mm"
//! angle_unit = "deg"          # "rad" or "deg"
//!
//! [[joint]]
//! name = "shoulder"           # optional; the model's joint name when checked against one
//! a = 0
//! alpha = 90
//! d = 60
//! theta_offset = 0            # optional, default 0
//! limits = [-170, 170]        # optional, default unlimited (a continuous joint)
//!
//! [base]                      # optional: base frame -> frame 0 of the table
//! translation = [0, 0, 0]     # length unit
//! rpy = [0, 0, 0]             # roll, pitch, yaw about fixed x, y, z; angle unit
//! [tool]                      # optional: last frame -> tool (tip) frame, same keys
//! ```

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::chain::{Chain, ChainError, Joint};

/// Which D-H convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    /// Standard (distal) D-H.
    Standard,
    /// Modified (proximal, Craig) D-H.
    Modified,
}

/// One row of a D-H table. Lengths in metres, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    /// Joint name.
    pub name: String,
    /// Link length `a` (standard: `a_i`; modified: `a_{i-1}`), m.
    pub a: f64,
    /// Link twist `α` (standard: `α_i`; modified: `α_{i-1}`), rad.
    pub alpha: f64,
    /// Link offset `d_i`, along the joint axis, m.
    pub d: f64,
    /// Constant added to the joint variable: `θ_i = q_i + theta_offset`, rad.
    pub theta_offset: f64,
    /// Joint limits on `q_i`, radians (`(-∞, ∞)`: continuous).
    pub limits: (f64, f64),
}

impl DhRow {
    /// A row in metres and radians, unlimited (continuous) until [`DhRow::with_limits`].
    pub fn new(name: impl Into<String>, a: f64, alpha: f64, d: f64, theta_offset: f64) -> Self {
        Self {
            name: name.into(),
            a,
            alpha,
            d,
            theta_offset,
            limits: (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// A row in millimetres and degrees: `DhRow::mm_deg("elbow", 215.0, 0.0, 0.0, 0.0)`.
    pub fn mm_deg(name: impl Into<String>, a: f64, alpha: f64, d: f64, theta_offset: f64) -> Self {
        Self::new(
            name,
            a / 1000.0,
            alpha.to_radians(),
            d / 1000.0,
            theta_offset.to_radians(),
        )
    }

    /// The same row with joint limits, radians.
    pub fn with_limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits = (lower, upper);
        self
    }

    /// The same row with joint limits, degrees.
    pub fn with_limits_deg(self, lower: f64, upper: f64) -> Self {
        self.with_limits(lower.to_radians(), upper.to_radians())
    }
}

/// A D-H table with the transforms before its first and after its last row.
#[derive(Debug, Clone, PartialEq)]
pub struct DhTable {
    /// Convention of the rows.
    pub convention: DhConvention,
    /// Rows, base to tip.
    pub rows: Vec<DhRow>,
    /// Base frame to frame 0 of the table.
    pub base: Isometry3<f64>,
    /// Last frame of the table to the tool (tip) frame.
    pub tool: Isometry3<f64>,
}

/// A table file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DhError {
    /// The TOML text is malformed or holds unknown keys or units.
    #[error("{0}")]
    Parse(String),
    /// A value is not finite.
    #[error("joint {index} (`{name}`): `{key}` is not a finite number")]
    NotFinite {
        /// Row, from 1.
        index: usize,
        /// Joint name.
        name: String,
        /// Key.
        key: &'static str,
    },
    /// The rows do not make a chain (e.g. inverted limits).
    #[error(transparent)]
    Chain(#[from] ChainError),
}

fn rz(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn rx(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

fn tz(d: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, d)
}

fn tx(a: f64) -> Isometry3<f64> {
    Isometry3::translation(a, 0.0, 0.0)
}

impl DhTable {
    /// A standard table with identity base and tool.
    pub fn standard(rows: Vec<DhRow>) -> Self {
        Self {
            convention: DhConvention::Standard,
            rows,
            base: Isometry3::identity(),
            tool: Isometry3::identity(),
        }
    }

    /// A modified (Craig) table with identity base and tool.
    pub fn modified(rows: Vec<DhRow>) -> Self {
        Self {
            convention: DhConvention::Modified,
            ..Self::standard(rows)
        }
    }

    /// The same table with a base transform.
    pub fn with_base(mut self, base: Isometry3<f64>) -> Self {
        self.base = base;
        self
    }

    /// The same table with a tool transform.
    pub fn with_tool(mut self, tool: Isometry3<f64>) -> Self {
        self.tool = tool;
        self
    }

    /// Compiles the table to a chain whose joint `i` rotates about its frame's z axis. Fails
    /// when a row's limits are not an interval or a value is not finite.
    pub fn to_chain(&self) -> Result<Chain, ChainError> {
        let z = Vector3::z();
        let n = self.rows.len();
        let joint = |r: &DhRow, then| Joint::revolute(r.name.clone(), z, r.limits, then);
        if n == 0 {
            return Chain::new(self.base * self.tool, Vec::new());
        }
        match self.convention {
            DhConvention::Standard => {
                let joints = self
                    .rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| {
                        let mut then = rz(r.theta_offset) * tz(r.d) * tx(r.a) * rx(r.alpha);
                        if i + 1 == n {
                            then *= self.tool;
                        }
                        joint(r, then)
                    })
                    .collect();
                Chain::new(self.base, joints)
            }
            DhConvention::Modified => {
                let pre = |r: &DhRow| rx(r.alpha) * tx(r.a);
                let joints = (0..n)
                    .map(|i| {
                        let r = &self.rows[i];
                        let next = match self.rows.get(i + 1) {
                            Some(next) => pre(next),
                            None => self.tool,
                        };
                        joint(r, rz(r.theta_offset) * tz(r.d) * next)
                    })
                    .collect();
                Chain::new(self.base * pre(&self.rows[0]), joints)
            }
        }
    }

    /// Reads a table from TOML text (see the module's documentation for the format).
    pub fn from_toml_str(text: &str) -> Result<DhTable, DhError> {
        let file: TableFile = toml::from_str(text).map_err(|e| {
            DhError::Parse(
                e.to_string()
                    .lines()
                    .map(str::trim)
                    .collect::<Vec<_>>()
                    .join(" "),
            )
        })?;
        file.into_table()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum LengthUnit {
    M,
    Mm,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum AngleUnit {
    Rad,
    Deg,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    convention: DhConvention,
    length_unit: LengthUnit,
    angle_unit: AngleUnit,
    #[serde(default)]
    joint: Vec<RowFile>,
    base: Option<FrameFile>,
    tool: Option<FrameFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RowFile {
    name: Option<String>,
    a: f64,
    alpha: f64,
    d: f64,
    #[serde(default)]
    theta_offset: f64,
    limits: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameFile {
    #[serde(default)]
    translation: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

impl TableFile {
    fn into_table(self) -> Result<DhTable, DhError> {
        let len = match self.length_unit {
            LengthUnit::M => 1.0,
            LengthUnit::Mm => 1e-3,
        };
        let ang = match self.angle_unit {
            AngleUnit::Rad => 1.0,
            AngleUnit::Deg => std::f64::consts::PI / 180.0,
        };
        let frame = |f: &Option<FrameFile>| match f {
            None => Isometry3::identity(),
            Some(f) => Isometry3::from_parts(
                Translation3::from(Vector3::from(f.translation) * len),
                UnitQuaternion::from_euler_angles(f.rpy[0] * ang, f.rpy[1] * ang, f.rpy[2] * ang),
            ),
        };
        let mut rows = Vec::with_capacity(self.joint.len());
        for (i, r) in self.joint.iter().enumerate() {
            let name = r.name.clone().unwrap_or_else(|| format!("joint{}", i + 1));
            for (key, v) in [
                ("a", r.a),
                ("alpha", r.alpha),
                ("d", r.d),
                ("theta_offset", r.theta_offset),
            ] {
                if !v.is_finite() {
                    return Err(DhError::NotFinite {
                        index: i + 1,
                        name,
                        key,
                    });
                }
            }
            let mut row = DhRow::new(
                name,
                r.a * len,
                r.alpha * ang,
                r.d * len,
                r.theta_offset * ang,
            );
            if let Some([lo, hi]) = r.limits {
                row = row.with_limits(lo * ang, hi * ang);
            }
            rows.push(row);
        }
        let table = DhTable {
            convention: self.convention,
            rows,
            base: frame(&self.base),
            tool: frame(&self.tool),
        };
        table.to_chain()?; // limits and finiteness are checked once, here
        Ok(table)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

    fn row(a: f64, alpha: f64, d: f64) -> DhRow {
        DhRow::new("", a, alpha, d, 0.0).with_limits(-3.0, 3.0)
    }

    /// A 3-joint arm (RRR, first joint vertical) written in both conventions.
    #[test]
    fn standard_and_modified_tables_agree() {
        let std_table = DhTable::standard(vec![
            row(0.0, FRAC_PI_2, 0.3),
            row(0.4, 0.0, 0.0),
            row(0.25, 0.0, 0.0),
        ]);
        // Craig: row i carries alpha_{i-1}, a_{i-1}; the last standard a/alpha move to the tool.
        let mod_table = DhTable::modified(vec![
            row(0.0, 0.0, 0.3),
            row(0.0, FRAC_PI_2, 0.0),
            row(0.4, 0.0, 0.0),
        ])
        .with_tool(tx(0.25));
        let (a, b) = (std_table.to_chain().unwrap(), mod_table.to_chain().unwrap());
        for q in [[0.0, 0.0, 0.0], [0.4, -0.8, 1.3], [-2.0, 0.5, -0.1]] {
            assert_relative_eq!(
                a.fk(&q).unwrap().translation.vector,
                b.fk(&q).unwrap().translation.vector,
                epsilon = 1e-12
            );
        }
        // Closed form of the standard arm's tip position.
        let q: [f64; 3] = [0.4, -0.8, 1.3];
        let r = 0.4 * q[1].cos() + 0.25 * (q[1] + q[2]).cos();
        let z = 0.3 + 0.4 * q[1].sin() + 0.25 * (q[1] + q[2]).sin();
        let p = a.fk(&q).unwrap().translation.vector;
        assert_relative_eq!(
            p,
            Vector3::new(r * q[0].cos(), r * q[0].sin(), z),
            epsilon = 1e-12
        );
    }

    #[test]
    fn any_number_of_joints() {
        for n in [1usize, 2, 6, 9] {
            let chain = DhTable::standard((0..n).map(|_| row(0.1, 0.0, 0.0)).collect())
                .to_chain()
                .unwrap();
            assert_eq!(chain.dof(), n);
            let p = chain.fk(&vec![0.0; n]).unwrap().translation.vector;
            assert_relative_eq!(p.x, 0.1 * n as f64, epsilon = 1e-12);
        }
    }

    #[test]
    fn a_table_with_no_rows_keeps_its_tool_in_either_convention() {
        let tool = Isometry3::translation(0.1, 0.2, 0.3);
        for table in [DhTable::standard(vec![]), DhTable::modified(vec![])] {
            let chain = table.with_tool(tool).to_chain().unwrap();
            assert_eq!(chain.dof(), 0);
            assert_relative_eq!(
                chain.fk(&[]).unwrap().translation.vector,
                tool.translation.vector,
                epsilon = 1e-15
            );
        }
    }

    #[test]
    fn inverted_limits_are_a_typed_error() {
        let table = DhTable::standard(vec![
            DhRow::new("j1", 0.1, 0.0, 0.0, 0.0).with_limits(1.0, -1.0)
        ]);
        assert!(matches!(
            table.to_chain(),
            Err(ChainError::BadLimits { .. })
        ));
    }

    #[test]
    fn a_toml_table_in_millimetres_and_degrees_equals_the_same_table_in_code() {
        let text = r#"
            convention = "standard"
            length_unit = "mm"
            angle_unit = "deg"
            [[joint]]
            name = "j1"
            a = 0
            alpha = -90
            d = 50
            limits = [-180, 180]
            [[joint]]
            name = "j2"
            a = 260
            alpha = 0
            d = 50
            theta_offset = -90
            [tool]
            translation = [0, 0, 10]
        "#;
        let read = DhTable::from_toml_str(text).unwrap();
        let code = DhTable::standard(vec![
            DhRow::mm_deg("j1", 0.0, -90.0, 50.0, 0.0).with_limits_deg(-180.0, 180.0),
            DhRow::mm_deg("j2", 260.0, 0.0, 50.0, -90.0),
        ])
        .with_tool(Isometry3::translation(0.0, 0.0, 0.01));
        let (a, b) = (read.to_chain().unwrap(), code.to_chain().unwrap());
        let q = [0.3, -1.1];
        assert_relative_eq!(
            a.fk(&q).unwrap().to_homogeneous(),
            b.fk(&q).unwrap().to_homogeneous(),
            epsilon = 1e-12
        );
        assert!(b.joints()[1].is_continuous());
    }

    #[test]
    fn toml_errors_name_the_problem() {
        let e = DhTable::from_toml_str(
            "convention = \"standard\"\nlength_unit = \"inch\"\nangle_unit = \"deg\"\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("inch"), "{e}");
        let e = DhTable::from_toml_str(
            "convention = \"standard\"\nlength_unit = \"m\"\nangle_unit = \"rad\"\n[[joint]]\na = 0\nalpha = 0\nd = 0\nlimits = [1, -1]\n",
        )
        .unwrap_err();
        assert!(
            matches!(e, DhError::Chain(ChainError::BadLimits { .. })),
            "{e}"
        );
    }
}
