//! The two ends of the arm, as roles: foot A is the one the model names first (`foot_a` by
//! default), foot B the other. Their element names come from [`super::FeetNames`].

use serde::{Deserialize, Serialize};

/// One end of the arm.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Foot {
    /// The first foot (`foot_a` unless the scenario's `[arm] foot_a` renames it).
    A,
    /// The second foot (`foot_b` unless renamed).
    B,
}

impl Foot {
    /// Both feet, A first.
    pub const BOTH: [Foot; 2] = [Foot::A, Foot::B];

    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::A => Foot::B,
            Foot::B => Foot::A,
        }
    }

    /// Lower-case letter of the role (`a`, `b`).
    pub fn letter(self) -> &'static str {
        match self {
            Foot::A => "a",
            Foot::B => "b",
        }
    }

    /// 0 for A, 1 for B: the index into per-foot arrays.
    pub fn index(self) -> usize {
        match self {
            Foot::A => 0,
            Foot::B => 1,
        }
    }
}

impl std::fmt::Display for Foot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.letter())
    }
}
