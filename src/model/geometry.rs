//! The model's visible shapes as plain data, for drawing outside MuJoCo (the report page's 3D
//! replay): each visible geom's kind, size, colour and pose — on its body for a body that moves,
//! in the world for one that does not — and the meshes' triangles. Groups 0–2 are what MuJoCo's
//! own viewer shows by default, so collision-only geoms kept in group 3 are left out.

use mujoco_rs::prelude::*;
use serde::Serialize;

/// The highest geom group drawn.
pub const MAX_VISIBLE_GROUP: i32 = 2;
/// A geom's colour MuJoCo uses when the geom sets none: its material's colour shows instead.
const DEFAULT_RGBA: [f32; 4] = [0.5, 0.5, 0.5, 1.0];

/// One visible geom.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shape {
    /// The geom's id in the model.
    pub geom: usize,
    /// The geom's name (`geom<id>` when it has none).
    pub name: String,
    /// `box`, `sphere`, `capsule`, `cylinder`, `ellipsoid`, `plane` or `mesh`.
    pub kind: &'static str,
    /// MuJoCo's `size` (half extents, radius and half length, ...), m.
    pub size: [f64; 3],
    /// Position on its body ([`Shape::body`]) or in the world, m.
    pub pos: [f64; 3],
    /// Orientation on its body or in the world, quaternion w x y z.
    pub quat: [f64; 4],
    /// Colour, 0–1.
    pub rgba: [f32; 4],
    /// Index of its body in [`Geometry::bodies`]; `None`: it does not move, `pos` and `quat`
    /// are in the world.
    pub body: Option<usize>,
    /// Index of its mesh in [`Geometry::meshes`], for a mesh.
    pub mesh: Option<usize>,
}

/// One mesh: vertices in the mesh's frame and triangles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshShape {
    /// x y z of each vertex, m.
    pub vertices: Vec<f32>,
    /// Three vertex indices per triangle.
    pub faces: Vec<u32>,
}

/// What the model looks like.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Geometry {
    /// The bodies that move (those with a joint up their tree), by name; their poses over time
    /// come in this order.
    pub bodies: Vec<String>,
    /// Their ids in the model.
    #[serde(skip)]
    pub body_ids: Vec<usize>,
    /// The visible geoms.
    pub shapes: Vec<Shape>,
    /// The meshes they use.
    pub meshes: Vec<MeshShape>,
}

/// The geometry of `model`, with `world(body)` the pose (position, quaternion w x y z) of a body
/// that does not move.
pub fn geometry(model: &MjModel, world: impl Fn(usize) -> ([f64; 3], [f64; 4])) -> Geometry {
    let weld = model.body_weldid();
    let body_ids: Vec<usize> = (1..weld.len()).filter(|&b| weld[b] != 0).collect();
    let bodies = body_ids
        .iter()
        .map(|&b| super::element_name(model, MjtObjBase::mjOBJ_BODY, b, "body"))
        .collect();
    let mut meshes = Vec::new();
    let mut mesh_index = std::collections::BTreeMap::new();
    let mut shapes = Vec::new();
    for g in 0..model.geom_type().len() {
        let Some(kind) = kind_name(model.geom_type()[g]) else {
            continue;
        };
        let rgba = colour(model, g);
        if model.geom_group()[g] > MAX_VISIBLE_GROUP || rgba[3] <= 0.0 {
            continue;
        }
        let mesh = (kind == "mesh").then(|| {
            let id = model.geom_dataid()[g] as usize;
            *mesh_index.entry(id).or_insert_with(|| {
                meshes.push(mesh_shape(model, id));
                meshes.len() - 1
            })
        });
        let b = model.geom_bodyid()[g] as usize;
        let body = body_ids.iter().position(|&m| m == b);
        let (local_pos, local_quat) = (model.geom_pos()[g], model.geom_quat()[g]);
        let (pos, quat) = match body {
            Some(_) => (local_pos, local_quat),
            None => compose(world(b), (local_pos, local_quat)),
        };
        shapes.push(Shape {
            geom: g,
            name: super::element_name(model, MjtObjBase::mjOBJ_GEOM, g, "geom"),
            kind,
            size: model.geom_size()[g],
            pos,
            quat,
            rgba,
            body,
            mesh,
        });
    }
    Geometry {
        bodies,
        body_ids,
        shapes,
        meshes,
    }
}

/// The kinds drawn; height fields, SDFs and flexes are not.
fn kind_name(kind: MjtGeomBase) -> Option<&'static str> {
    type G = MjtGeomBase;
    Some(match kind {
        G::mjGEOM_PLANE => "plane",
        G::mjGEOM_SPHERE => "sphere",
        G::mjGEOM_CAPSULE => "capsule",
        G::mjGEOM_ELLIPSOID => "ellipsoid",
        G::mjGEOM_CYLINDER => "cylinder",
        G::mjGEOM_BOX => "box",
        G::mjGEOM_MESH => "mesh",
        _ => return None,
    })
}

/// The geom's colour, or its material's where the geom keeps MuJoCo's default one.
fn colour(model: &MjModel, g: usize) -> [f32; 4] {
    let own = model.geom_rgba()[g];
    match usize::try_from(model.geom_matid()[g]) {
        Ok(mat) if own == DEFAULT_RGBA => model.mat_rgba()[mat],
        _ => own,
    }
}

fn mesh_shape(model: &MjModel, id: usize) -> MeshShape {
    let (v0, nv) = (
        model.mesh_vertadr()[id] as usize,
        model.mesh_vertnum()[id] as usize,
    );
    let (f0, nf) = (
        model.mesh_faceadr()[id] as usize,
        model.mesh_facenum()[id] as usize,
    );
    MeshShape {
        vertices: model.mesh_vert()[v0..v0 + nv]
            .iter()
            .flatten()
            .copied()
            .collect(),
        faces: model.mesh_face()[f0..f0 + nf]
            .iter()
            .flatten()
            .map(|&i| i as u32)
            .collect(),
    }
}

/// `outer` ∘ `inner`: a pose given in a frame, put in that frame's parent.
fn compose(outer: ([f64; 3], [f64; 4]), inner: ([f64; 3], [f64; 4])) -> ([f64; 3], [f64; 4]) {
    use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
    let iso = |(p, q): ([f64; 3], [f64; 4])| {
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    };
    let c = iso(outer) * iso(inner);
    let q = c.rotation.quaternion();
    (c.translation.vector.into(), [q.w, q.i, q.j, q.k])
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<mujoco>
      <asset>
        <mesh name="tri" vertex="0 0 0  1 0 0  0 1 0  0 0 1"/>
        <material name="red" rgba="1 0 0 1"/>
      </asset>
      <worldbody>
        <body name="fixed" pos="1 2 3">
          <geom name="post" type="box" size="0.1 0.2 0.3" pos="0 0 1"/>
          <geom name="hidden" type="sphere" size="0.1" group="3"/>
        </body>
        <body name="link" pos="0 0 1">
          <joint type="hinge"/>
          <geom name="rod" type="capsule" size="0.05 0.2" material="red"/>
          <geom name="blue" type="sphere" size="0.05" material="red" rgba="0 0 1 1"/>
          <geom name="shell" type="mesh" mesh="tri"/>
        </body>
      </worldbody>
    </mujoco>"#;

    fn sample() -> Geometry {
        let model = MjModel::from_xml_string(XML).unwrap();
        geometry(&model, |b| {
            if b == 1 {
                ([1.0, 2.0, 3.0], [1.0, 0.0, 0.0, 0.0])
            } else {
                ([0.0; 3], [1.0, 0.0, 0.0, 0.0])
            }
        })
    }

    #[test]
    fn moving_bodies_are_listed_and_still_ones_are_put_in_the_world() {
        let g = sample();
        assert_eq!(g.bodies, ["link"]);
        let post = g.shapes.iter().find(|s| s.name == "post").unwrap();
        assert_eq!((post.kind, post.body), ("box", None));
        assert_eq!(post.pos, [1.0, 2.0, 4.0]);
        assert_eq!(post.size, [0.1, 0.2, 0.3]);
        let rod = g.shapes.iter().find(|s| s.name == "rod").unwrap();
        assert_eq!((rod.kind, rod.body), ("capsule", Some(0)));
    }

    #[test]
    fn hidden_groups_are_left_out_and_colours_follow_mujoco() {
        let g = sample();
        assert!(g.shapes.iter().all(|s| s.name != "hidden"));
        let colour = |n: &str| g.shapes.iter().find(|s| s.name == n).unwrap().rgba;
        assert_eq!(colour("rod"), [1.0, 0.0, 0.0, 1.0], "the material's");
        assert_eq!(colour("blue"), [0.0, 0.0, 1.0, 1.0], "the geom's own");
    }

    #[test]
    fn a_mesh_keeps_its_triangles() {
        let g = sample();
        let shell = g.shapes.iter().find(|s| s.name == "shell").unwrap();
        let mesh = &g.meshes[shell.mesh.unwrap()];
        assert_eq!(mesh.vertices.len() % 3, 0);
        assert!(mesh.faces.len() >= 12, "{} indices", mesh.faces.len());
        let n = (mesh.vertices.len() / 3) as u32;
        assert!(mesh.faces.iter().all(|&i| i < n));
    }
}
