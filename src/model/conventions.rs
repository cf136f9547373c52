//! The naming conventions a user's MJCF model follows: the public interface between a model and
//! the harness, documented at the top of `models/stationarm.xml` and in README's "Bring your
//! own arm".
//!
//! - a socket is a body `socket_<name>` with a site `socket_<name>_latch` whose z axis is the
//!   socket axis (outward normal of the hull);
//! - the feet are bodies `foot_<a>` / `foot_<b>` with sites `foot_<a>_latch` /
//!   `foot_<b>_latch` (`<a>`, `<b>` default to `a`, `b`; a scenario's `[arm]` section renames
//!   them); a foot's latch site coincides with a socket's when docked;
//! - one weld `weld_<foot>_<socket>` per (foot, socket) pair, body1 = socket, body2 = foot;
//! - one position actuator per arm joint, bound to it by its `joint` attribute;
//! - a keyframe `home` holding the arm's start posture with foot A as base.

use super::Foot;

/// Prefix of socket bodies.
pub const SOCKET_PREFIX: &str = "socket_";
/// Name of the start-posture keyframe.
pub const HOME_KEY: &str = "home";

/// The names of the two feet in model element names (`foot_<name>`, `weld_<name>_<socket>`).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct FeetNames {
    /// Foot A's name.
    pub a: String,
    /// Foot B's name.
    pub b: String,
}

impl Default for FeetNames {
    fn default() -> Self {
        Self {
            a: "a".into(),
            b: "b".into(),
        }
    }
}

impl FeetNames {
    /// The name of `foot`.
    pub fn name(&self, foot: Foot) -> &str {
        match foot {
            Foot::A => &self.a,
            Foot::B => &self.b,
        }
    }

    /// Body of `foot`: `foot_<name>`.
    pub fn body(&self, foot: Foot) -> String {
        format!("foot_{}", self.name(foot))
    }

    /// Latch site of `foot`: `foot_<name>_latch`.
    pub fn site(&self, foot: Foot) -> String {
        format!("foot_{}_latch", self.name(foot))
    }

    /// Weld of `foot` on socket `socket`: `weld_<name>_<socket>`.
    pub fn weld(&self, foot: Foot, socket: &str) -> String {
        format!("weld_{}_{socket}", self.name(foot))
    }
}

/// Latch site of socket `name`: `socket_<name>_latch`.
pub fn socket_site(name: &str) -> String {
    format!("{SOCKET_PREFIX}{name}_latch")
}
