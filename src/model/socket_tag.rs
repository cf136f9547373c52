//! The sockets' fiducials, found by the naming convention `socket_<name>_tag`: a box geom in
//! the socket's body, square in its x and y, whose material's texture is an AprilTag of the
//! `tag36h11` family named `tag36h11_<id>` (the whole tag image, white border included, on the
//! box's +z face, which faces the approaching foot). The foot's camera finds the socket by it.
//! A socket without one can only be sensed from the simulation's ground truth.

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::conventions::SOCKET_PREFIX;
use super::local_pose::body_local_pose;
use super::ModelError;

/// The AprilTag family of the sockets' tags.
pub const TAG_FAMILY: &str = "tag36h11";
/// Cells across a `tag36h11` image (its 1-cell white border included).
pub const TAG_CELLS: u32 = 10;
/// Cells across its black square, the edge the AprilTag pose is measured by.
pub const TAG_BLACK_CELLS: u32 = 8;

/// Largest angle between a tag's face and the socket's axis, deg.
pub const MAX_TAG_TILT_DEG: f64 = 30.0;

/// A socket's tag as the model draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct SocketTag {
    /// Geom id.
    pub geom: usize,
    /// The tag's id in [`TAG_FAMILY`].
    pub id: u32,
    /// Edge of its black square, m.
    pub edge_m: f64,
    /// The tag's pose relative to the socket's latch site, in AprilTag axes: centred on the
    /// face, x to the right and y down as the tag is seen from in front, z into the face.
    pub in_socket: Isometry3<f64>,
}

/// Name of socket `name`'s tag geom: `socket_<name>_tag`.
pub fn socket_tag_name(name: &str) -> String {
    format!("{SOCKET_PREFIX}{name}_tag")
}

/// The tag id a texture's name gives (`tag36h11_<id>`), if it names one.
pub fn tag_id_of_texture(texture: &str) -> Option<u32> {
    let id = texture.strip_prefix(TAG_FAMILY)?.strip_prefix('_')?;
    (!id.is_empty() && id.bytes().all(|b| b.is_ascii_digit()))
        .then(|| id.parse().ok())
        .flatten()
}

/// Socket `name`'s tag (its body and latch site given), `None` when it has none.
pub fn socket_tag(
    model: &MjModel,
    name: &str,
    body: usize,
    site: usize,
) -> Result<Option<SocketTag>, ModelError> {
    let geom_name = socket_tag_name(name);
    let Some(geom) = model.name_to_id(MjtObjBase::mjOBJ_GEOM, &geom_name) else {
        return Ok(None);
    };
    let bad = |reason: String| ModelError::BadSensor {
        element: geom_name.clone(),
        reason,
    };
    if model.geom_bodyid()[geom] as usize != body {
        return Err(bad(format!(
            "is not in the socket's body `{SOCKET_PREFIX}{name}`"
        )));
    }
    let size = model.geom_size()[geom];
    if model.geom_type()[geom] != MjtGeomBase::mjGEOM_BOX || (size[0] - size[1]).abs() > 1e-9 {
        return Err(bad("must be a box, square in its x and y".into()));
    }
    let id = tag_texture_id(model, geom).ok_or_else(|| {
        bad(format!(
            "has no material with a 2D texture named `{TAG_FAMILY}_<id>` (`walk tag ID` writes \
             the image)"
        ))
    })?;
    let mat = model.geom_matid()[geom] as usize;
    if model.mat_texrepeat()[mat] != [1.0, 1.0] || model.mat_texuniform()[mat] {
        return Err(bad(
            "has a material that repeats its texture (texrepeat must be \"1 1\", texuniform \
             false): the tag would not fill the face once"
                .into(),
        ));
    }
    let geom_pose = body_local_pose(&model.geom_pos()[geom], &model.geom_quat()[geom]);
    let latch = body_local_pose(&model.site_pos()[site], &model.site_quat()[site]);
    // The +z face's centre; AprilTag's y and z are the box's −y and −z.
    let face = Translation3::new(0.0, 0.0, size[2])
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let in_socket = latch.inverse() * geom_pose * face;
    // AprilTag's z goes into the face: a tag facing the approaching foot has it along −z.
    let facing = (in_socket.rotation * -Vector3::z())
        .angle(&Vector3::z())
        .to_degrees();
    if facing > MAX_TAG_TILT_DEG {
        return Err(bad(format!(
            "faces {facing:.1} deg away from the socket's axis (at most {MAX_TAG_TILT_DEG} deg): \
             its +z face must face the approaching foot"
        )));
    }
    Ok(Some(SocketTag {
        geom,
        id,
        edge_m: 2.0 * size[0] * f64::from(TAG_BLACK_CELLS) / f64::from(TAG_CELLS),
        in_socket,
    }))
}

/// The tag id of the texture on `geom`'s material, when it is a 2D tag texture.
fn tag_texture_id(model: &MjModel, geom: usize) -> Option<u32> {
    let mat = usize::try_from(model.geom_matid()[geom]).ok()?;
    model.mat_texid()[mat].iter().find_map(|&tex| {
        let tex = usize::try_from(tex).ok()?;
        if model.tex_type()[tex] != MjtTexture::mjTEXTURE_2D {
            return None;
        }
        tag_id_of_texture(model.id_to_name(MjtObjBase::mjOBJ_TEXTURE, tex)?)
    })
}

/// Refuses two sockets with the same tag id: the camera could not tell them apart.
pub fn check_unique_ids<'a>(
    tags: impl Iterator<Item = (&'a str, Option<&'a SocketTag>)>,
) -> Result<(), ModelError> {
    let mut seen: Vec<(u32, &str)> = Vec::new();
    for (socket, tag) in tags {
        let Some(tag) = tag else { continue };
        if let Some((_, first)) = seen.iter().find(|(id, _)| *id == tag.id) {
            return Err(ModelError::BadSensor {
                element: socket_tag_name(socket),
                reason: format!("has tag id {} as socket `{first}` does", tag.id),
            });
        }
        seen.push((tag.id, socket));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::tag_id_of_texture;

    #[test]
    fn a_tag_texture_name_gives_its_id_and_nothing_else_does() {
        assert_eq!(tag_id_of_texture("tag36h11_0"), Some(0));
        assert_eq!(tag_id_of_texture("tag36h11_586"), Some(586));
        for other in [
            "tag36h11",
            "tag36h11_",
            "tag36h11_x",
            "tag25h9_3",
            "hull",
            "tag36h11_-1",
        ] {
            assert_eq!(tag_id_of_texture(other), None, "{other}");
        }
    }
}
