//! The station's outline in the page's station views: each still shape of the model (the hull's
//! cylinders, panels, masts, sockets) as points on its surface, world, and the convex outline
//! of those points seen along a view's axis. A shape's outline is its projection's convex hull,
//! exact for boxes, cylinders, spheres and capsules up to the circles' sampling (24 points).

use crate::model::{MeshShape, Shape};

/// Points on a circle drawn for round shapes.
const CIRCLE: usize = 24;
/// The most vertices of a mesh taken (evenly): its outline needs no more.
const MESH_POINTS: usize = 2000;

/// Points on the surface of each still shape (planes left out: they have no outline),
/// world, m; with `meshes` the model's meshes.
pub fn still_shape_points(shapes: &[Shape], meshes: &[MeshShape]) -> Vec<Vec<[f64; 3]>> {
    shapes
        .iter()
        .filter(|s| s.body.is_none())
        .filter_map(|s| {
            let local = local_points(s, meshes)?;
            Some(local.into_iter().map(|p| place(s, p)).collect())
        })
        .collect()
}

fn circle(r: [f64; 2], z: f64, axes: (usize, usize, usize)) -> impl Iterator<Item = [f64; 3]> {
    (0..CIRCLE).map(move |k| {
        let a = std::f64::consts::TAU * k as f64 / CIRCLE as f64;
        let mut p = [0.0; 3];
        p[axes.0] = r[0] * a.cos();
        p[axes.1] = r[1] * a.sin();
        p[axes.2] = z;
        p
    })
}

/// Three great circles of an ellipsoid of half axes `r` centred at height `z`.
fn ellipsoid(r: [f64; 3], z: f64) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = circle([r[0], r[1]], 0.0, (0, 1, 2)).collect();
    out.extend(circle([r[0], r[2]], 0.0, (0, 2, 1)));
    out.extend(circle([r[1], r[2]], 0.0, (1, 2, 0)));
    out.iter_mut().for_each(|p| p[2] += z);
    out
}

fn local_points(s: &Shape, meshes: &[MeshShape]) -> Option<Vec<[f64; 3]>> {
    let [a, b, c] = s.size;
    Some(match s.kind {
        "box" => (0..8)
            .map(|k| {
                let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                [a * sign(1), b * sign(2), c * sign(4)]
            })
            .collect(),
        "sphere" => ellipsoid([a; 3], 0.0),
        "ellipsoid" => ellipsoid([a, b, c], 0.0),
        "cylinder" => circle([a, a], -b, (0, 1, 2))
            .chain(circle([a, a], b, (0, 1, 2)))
            .collect(),
        "capsule" => [ellipsoid([a; 3], -b), ellipsoid([a; 3], b)].concat(),
        "mesh" => {
            let v = &meshes.get(s.mesh?)?.vertices;
            let n = v.len() / 3;
            let stride = n.div_ceil(MESH_POINTS).max(1);
            (0..n)
                .step_by(stride)
                .map(|i| [v[3 * i], v[3 * i + 1], v[3 * i + 2]].map(f64::from))
                .collect()
        }
        _ => return None,
    })
}

/// `p` in the shape's frame, put in the world.
fn place(s: &Shape, p: [f64; 3]) -> [f64; 3] {
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        s.quat[0], s.quat[1], s.quat[2], s.quat[3],
    ));
    let w = q * nalgebra::Vector3::from(p);
    [w.x + s.pos[0], w.y + s.pos[1], w.z + s.pos[2]]
}

/// The convex hull of `points`, counter-clockwise, without repeats (Andrew's monotone chain);
/// fewer than three points come back as they are.
pub fn convex_hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in [p.clone(), p.into_iter().rev().collect()] {
        let start = hull.len();
        for q in pass {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(kind: &'static str, size: [f64; 3], body: Option<usize>) -> Shape {
        Shape {
            geom: 0,
            name: "g".into(),
            kind,
            size,
            pos: [1.0, 0.0, 0.0],
            quat: [1.0, 0.0, 0.0, 0.0],
            rgba: [1.0; 4],
            body,
            mesh: None,
        }
    }

    #[test]
    fn a_square_s_hull_is_its_corners() {
        let pts = [
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
            (0.5, 0.0),
        ];
        let hull = convex_hull(&pts);
        assert_eq!(hull.len(), 4, "{hull:?}");
        for corner in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            assert!(hull.contains(&corner), "{corner:?} missing");
        }
    }

    #[test]
    fn still_shapes_are_sampled_in_the_world_and_moving_ones_left_out() {
        let shapes = [
            shape("box", [0.1, 0.2, 0.3], None),
            shape("cylinder", [0.5, 2.0, 0.0], None),
            shape("plane", [0.0; 3], None),
            shape("box", [0.1; 3], Some(0)),
        ];
        let points = still_shape_points(&shapes, &[]);
        assert_eq!(points.len(), 2, "the box and the cylinder");
        assert!(points[0].contains(&[1.1, 0.2, 0.3]));
        let top = points[1].iter().map(|p| p[2]).fold(f64::MIN, f64::max);
        let side = points[1].iter().map(|p| p[0]).fold(f64::MIN, f64::max);
        assert!((top - 2.0).abs() < 1e-12 && (side - 1.5).abs() < 1e-12);
    }
}
