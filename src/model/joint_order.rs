//! Joint vectors by the order of their joints, as types: [`ModelJoints`] in model order (foot A
//! to foot B, the order of the path in the model) and [`ChainJoints`] in chain order (base foot
//! to swing foot, the order of [`Arm::chain`](super::Arm::chain) for that base). A vector of
//! one order where the other is expected does not compile; the only way across is
//! [`ModelJoints::to_chain`] / [`ChainJoints::to_model`] (or their consuming forms), which take
//! the base foot.
//!
//! The kinematics core knows only chain order and reads plain slices, so [`ChainJoints`]
//! dereferences to `[f64]`; a [`ModelJoints`] is read as a slice only by name
//! ([`ModelJoints::as_slice`]), so a model-order vector is not handed to a chain by accident.
//! Both hold angles, rates or accelerations alike: the order is what they name, the unit is the
//! quantity's.

use std::ops::{Deref, DerefMut, Index, IndexMut};

use super::Foot;

/// A joint vector in model order: foot A to foot B, the order of the path between the feet in
/// the model (what the simulation reads and commands, and a planner's stance holds).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelJoints(Vec<f64>);

/// A joint vector in chain order: from the base foot to the swing foot, the joint order of the
/// chain from that base (what chains, IK, trajectories and planners work in).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ChainJoints(Vec<f64>);

/// Reverses `v` when the base is foot B: model order is chain order for foot A.
fn reorder(base: Foot, mut v: Vec<f64>) -> Vec<f64> {
    if base == Foot::B {
        v.reverse();
    }
    v
}

impl ModelJoints {
    /// The values `q`, which are in model order (foot A to foot B).
    pub fn new(q: impl Into<Vec<f64>>) -> Self {
        Self(q.into())
    }

    /// The same joints in chain order for `base` latched.
    pub fn to_chain(&self, base: Foot) -> ChainJoints {
        self.clone().into_chain(base)
    }

    /// [`ModelJoints::to_chain`], reusing the vector.
    pub fn into_chain(self, base: Foot) -> ChainJoints {
        ChainJoints(reorder(base, self.0))
    }

    /// The values, model order.
    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }

    /// The values, model order.
    pub fn into_vec(self) -> Vec<f64> {
        self.0
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether it has no joints.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The values, model order.
    pub fn iter(&self) -> std::slice::Iter<'_, f64> {
        self.0.iter()
    }

    /// The values, model order, to change in place.
    pub fn iter_mut(&mut self) -> std::slice::IterMut<'_, f64> {
        self.0.iter_mut()
    }
}

impl ChainJoints {
    /// The values `q`, which are in chain order (base foot to swing foot).
    pub fn new(q: impl Into<Vec<f64>>) -> Self {
        Self(q.into())
    }

    /// The same joints in model order, `base` being the foot the chain starts at.
    pub fn to_model(&self, base: Foot) -> ModelJoints {
        self.clone().into_model(base)
    }

    /// [`ChainJoints::to_model`], reusing the vector.
    pub fn into_model(self, base: Foot) -> ModelJoints {
        ModelJoints(reorder(base, self.0))
    }

    /// The values, chain order.
    pub fn into_vec(self) -> Vec<f64> {
        self.0
    }
}

/// Read as the chain-order slice the kinematics core takes.
impl Deref for ChainJoints {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        &self.0
    }
}

/// Changed in place (the order, and the number of joints, stay).
impl DerefMut for ChainJoints {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.0
    }
}

impl Index<usize> for ModelJoints {
    type Output = f64;

    fn index(&self, joint: usize) -> &f64 {
        &self.0[joint]
    }
}

impl IndexMut<usize> for ModelJoints {
    fn index_mut(&mut self, joint: usize) -> &mut f64 {
        &mut self.0[joint]
    }
}

impl FromIterator<f64> for ModelJoints {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        Self(iter.into_iter().collect())
    }
}

impl FromIterator<f64> for ChainJoints {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        Self(iter.into_iter().collect())
    }
}

impl IntoIterator for ModelJoints {
    type Item = f64;
    type IntoIter = std::vec::IntoIter<f64>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl IntoIterator for ChainJoints {
    type Item = f64;
    type IntoIter = std::vec::IntoIter<f64>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl<'a> IntoIterator for &'a ModelJoints {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl<'a> IntoIterator for &'a ChainJoints {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_order_is_model_order_from_foot_a_and_reversed_from_foot_b() {
        let q = ModelJoints::new([1.0, 2.0, 3.0]);
        assert_eq!(&*q.to_chain(Foot::A), &[1.0, 2.0, 3.0]);
        assert_eq!(&*q.to_chain(Foot::B), &[3.0, 2.0, 1.0]);
        for base in Foot::BOTH {
            assert_eq!(q.to_chain(base).to_model(base), q, "{base}");
            assert_eq!(q.clone().into_chain(base).into_model(base), q, "{base}");
        }
    }
}
