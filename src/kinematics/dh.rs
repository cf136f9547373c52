//! Denavit–Hartenberg tables, standard and modified (Craig), compiled to a [`Chain`].
//!
//! Standard (distal) convention, one row per joint i:
//! `A_i = Rz(θ_i + offset_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)` (Spong, *Robot Modeling and
//! Control*, §3.2; the seed report's table uses it).
//! Modified (proximal) convention, row i holds `α_{i-1}, a_{i-1}, d_i, θ_i`:
//! `A_i = Rx(α_{i-1}) · Tx(a_{i-1}) · Rz(θ_i + offset_i) · Tz(d_i)` (Craig, *Introduction to
//! Robotics*, eq. 3.6).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::chain::{Chain, Joint};

/// Which D-H convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// Link length `a` (standard: `a_i`; modified: `a_{i-1}`).
    pub a: f64,
    /// Link twist `α` (standard: `α_i`; modified: `α_{i-1}`).
    pub alpha: f64,
    /// Link offset `d_i`, along the joint axis.
    pub d: f64,
    /// Constant added to the joint variable: `θ_i = q_i + theta_offset`.
    pub theta_offset: f64,
    /// Joint limits on `q_i`, radians.
    pub limits: (f64, f64),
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
    /// Compiles the table to a chain whose joint `i` rotates about its frame's z axis.
    pub fn to_chain(&self) -> Chain {
        let z = Vector3::z_axis();
        let n = self.rows.len();
        match self.convention {
            DhConvention::Standard => Chain {
                base: self.base,
                joints: self
                    .rows
                    .iter()
                    .enumerate()
                    .map(|(i, r)| {
                        let mut then = rz(r.theta_offset) * tz(r.d) * tx(r.a) * rx(r.alpha);
                        if i + 1 == n {
                            then *= self.tool;
                        }
                        Joint {
                            name: r.name.clone(),
                            axis: z,
                            limits: r.limits,
                            then,
                        }
                    })
                    .collect(),
            },
            DhConvention::Modified => {
                let pre = |r: &DhRow| rx(r.alpha) * tx(r.a);
                let base = match self.rows.first() {
                    Some(first) => self.base * pre(first),
                    None => self.base * self.tool,
                };
                let joints = (0..n)
                    .map(|i| {
                        let r = &self.rows[i];
                        let next = if i + 1 < n {
                            pre(&self.rows[i + 1])
                        } else {
                            self.tool
                        };
                        let then = rz(r.theta_offset) * tz(r.d) * next;
                        Joint {
                            name: r.name.clone(),
                            axis: z,
                            limits: r.limits,
                            then,
                        }
                    })
                    .collect();
                Chain { base, joints }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

    fn row(a: f64, alpha: f64, d: f64) -> DhRow {
        DhRow {
            name: String::new(),
            a,
            alpha,
            d,
            theta_offset: 0.0,
            limits: (-3.0, 3.0),
        }
    }

    /// A 3-joint arm (RRR, first joint vertical) written in both conventions.
    #[test]
    fn standard_and_modified_tables_agree() {
        let std_table = DhTable {
            convention: DhConvention::Standard,
            rows: vec![
                row(0.0, FRAC_PI_2, 0.3),
                row(0.4, 0.0, 0.0),
                row(0.25, 0.0, 0.0),
            ],
            base: Isometry3::identity(),
            tool: Isometry3::identity(),
        };
        // Craig: row i carries alpha_{i-1}, a_{i-1}; the last standard a/alpha move to the tool.
        let mod_table = DhTable {
            convention: DhConvention::Modified,
            rows: vec![
                row(0.0, 0.0, 0.3),
                row(0.0, FRAC_PI_2, 0.0),
                row(0.4, 0.0, 0.0),
            ],
            base: Isometry3::identity(),
            tool: tx(0.25),
        };
        let (a, b) = (std_table.to_chain(), mod_table.to_chain());
        for q in [[0.0, 0.0, 0.0], [0.4, -0.8, 1.3], [-2.0, 0.5, -0.1]] {
            assert_relative_eq!(
                a.fk(&q).translation.vector,
                b.fk(&q).translation.vector,
                epsilon = 1e-12
            );
        }
        // Closed form of the standard arm's tip position.
        let q: [f64; 3] = [0.4, -0.8, 1.3];
        let r = 0.4 * q[1].cos() + 0.25 * (q[1] + q[2]).cos();
        let z = 0.3 + 0.4 * q[1].sin() + 0.25 * (q[1] + q[2]).sin();
        let p = a.fk(&q).translation.vector;
        assert_relative_eq!(
            p,
            Vector3::new(r * q[0].cos(), r * q[0].sin(), z),
            epsilon = 1e-12
        );
    }

    #[test]
    fn any_number_of_joints() {
        for n in [1usize, 2, 6, 9] {
            let table = DhTable {
                convention: DhConvention::Standard,
                rows: (0..n).map(|_| row(0.1, 0.0, 0.0)).collect(),
                base: Isometry3::identity(),
                tool: Isometry3::identity(),
            };
            let chain = table.to_chain();
            assert_eq!(chain.dof(), n);
            let p = chain.fk(&vec![0.0; n]).translation.vector;
            assert_relative_eq!(p.x, 0.1 * n as f64, epsilon = 1e-12);
        }
    }
}
