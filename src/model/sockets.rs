//! The station's sockets, found by the naming conventions: a body `socket_<name>`, its latch
//! site `socket_<name>_latch`, one weld per foot, `weld_<foot>_<name>`, and optionally a tag
//! geom `socket_<name>_tag` (see [`super::socket_tag`]).

use mujoco_rs::prelude::*;

use super::conventions::{socket_site, FeetNames, SOCKET_PREFIX};
use super::socket_tag::{check_unique_ids, socket_tag, SocketTag};
use super::{Foot, ModelError};

/// A base socket of the station.
#[derive(Debug, Clone, PartialEq)]
pub struct Socket {
    /// Name (the body is `socket_<name>`).
    pub name: String,
    /// Body id.
    pub body: usize,
    /// Latch site id.
    pub site: usize,
    /// Weld id for each foot (A, B).
    pub welds: [usize; 2],
    /// Its fiducial, `socket_<name>_tag`, when it has one.
    pub tag: Option<SocketTag>,
}

pub(crate) fn id(
    model: &MjModel,
    kind: &'static str,
    obj: MjtObjBase,
    name: &str,
) -> Result<usize, ModelError> {
    model
        .name_to_id(obj, name)
        .ok_or_else(|| ModelError::MissingElement {
            kind,
            name: name.to_string(),
        })
}

/// Every socket of the model, in body order; each foot's weld is checked to join the socket
/// (body1) and that foot (body2).
pub fn sockets(
    model: &MjModel,
    feet: &FeetNames,
    foot_bodies: [usize; 2],
) -> Result<Vec<Socket>, ModelError> {
    let mut out = Vec::new();
    for b in 0..model.ffi().nbody as usize {
        let Some(name) = model
            .id_to_name(MjtObjBase::mjOBJ_BODY, b)
            .and_then(|n| n.strip_prefix(SOCKET_PREFIX))
        else {
            continue;
        };
        let site = id(model, "site", MjtObjBase::mjOBJ_SITE, &socket_site(name))?;
        let weld = |f: Foot| -> Result<usize, ModelError> {
            let weld_name = feet.weld(f, name);
            let w = id(model, "weld", MjtObjBase::mjOBJ_EQUALITY, &weld_name)?;
            let joins = model.eq_type()[w] == MjtEq::mjEQ_WELD
                && model.eq_objtype()[w] == MjtObjBase::mjOBJ_BODY
                && model.eq_obj1id()[w] as usize == b
                && model.eq_obj2id()[w] as usize == foot_bodies[f.index()];
            if !joins {
                return Err(ModelError::MissingElement {
                    kind: "weld (body1 = the socket, body2 = the foot)",
                    name: weld_name,
                });
            }
            Ok(w)
        };
        out.push(Socket {
            name: name.to_string(),
            body: b,
            site,
            welds: [weld(Foot::A)?, weld(Foot::B)?],
            tag: socket_tag(model, name, b, site)?,
        });
    }
    if out.is_empty() {
        return Err(ModelError::NoSockets);
    }
    check_unique_ids(out.iter().map(|s| (s.name.as_str(), s.tag.as_ref())))?;
    Ok(out)
}
