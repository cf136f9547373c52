//! Every name in a model is UTF-8: MuJoCo compiles names as bytes, and mujoco-rs reads a
//! name that is not UTF-8 with a panic. Checked first when a model is resolved, so every later
//! read of a name is of text.

use mujoco_rs::prelude::*;

use super::ModelError;

/// Refuses a model with a name that is not UTF-8, naming it (lossily).
pub fn check_utf8_names(model: &MjModel) -> Result<(), ModelError> {
    // `c_char` is `i8` or `u8` by platform: each is one byte of a name.
    let bytes: Vec<u8> = model.names().iter().map(|c| *c as u8).collect();
    match bytes
        .split(|b| *b == 0)
        .find(|name| std::str::from_utf8(name).is_err())
    {
        None => Ok(()),
        Some(name) => Err(ModelError::NameNotUtf8 {
            name: String::from_utf8_lossy(name).into_owned(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load_mjcf;
    use crate::test_support::shipped_xml;

    #[test]
    fn a_name_that_is_not_utf8_is_refused_naming_it() {
        let xml = shipped_xml();
        let geom = b"<geom name=\"socket_s0\"";
        let mut bytes = xml.into_bytes();
        let at = bytes.windows(geom.len()).position(|w| w == geom).unwrap();
        // The geom's `socket_s0` becomes `socket_s` and a lone continuation byte.
        bytes[at + geom.len() - 2] = 0x80;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("stationarm.xml");
        std::fs::write(&path, bytes).unwrap();
        // Resolving the model refuses it (mujoco-rs would panic reading the name).
        let spec = crate::model::ArmSpec::default();
        let refused = crate::model::StationModel::new(&load_mjcf(&path).unwrap(), &spec);
        assert!(
            matches!(refused, Err(ModelError::NameNotUtf8 { .. })),
            "{refused:?}"
        );
        let model = load_mjcf(&path).unwrap();
        let err = check_utf8_names(&model).unwrap_err();
        assert!(
            matches!(&err, ModelError::NameNotUtf8 { name } if name == "socket_s\u{FFFD}"),
            "{err}"
        );
    }

    #[test]
    fn the_shipped_models_names_are_text() {
        let model = crate::model::load_mjcf_str(&shipped_xml()).unwrap();
        assert!(check_utf8_names(&model).is_ok());
    }
}
