//! What the library's unit tests share: the shipped model, loaded or as text.

use std::path::Path;

use crate::config::WalkConfig;
use crate::sim::Sim;

/// Path of the shipped model.
pub const SHIPPED_MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/stationarm.xml");

/// The shipped model, loaded.
pub fn shipped() -> Sim {
    Sim::load(Path::new(SHIPPED_MODEL)).unwrap()
}

/// The shipped model's MJCF text (for tests that edit it).
pub fn shipped_xml() -> String {
    std::fs::read_to_string(SHIPPED_MODEL).unwrap()
}

/// The default walk's configuration on the shipped model.
pub fn shipped_config() -> WalkConfig {
    WalkConfig::new(SHIPPED_MODEL.into())
}
