//! Which method answers a chain's solves ([`IkMethod`]), and the solver's memory of detected
//! closed-form layouts ([`Layouts`]; detection allocates), keyed by the chain itself: [`Chain`]
//! stays plain data, and a changed chain is detected afresh.

use std::fmt;
use std::sync::{Arc, Mutex, PoisonError};

use crate::chain::Chain;
use crate::closed_form::RedundantUr;

/// How the solver answers a chain's solves: see [`IkSolver::method`](crate::IkSolver::method).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IkMethod {
    /// The closed form of a layout the solver knows (the Tianhe layout, from either end), with
    /// the numeric solver as the fallback where it finds no solution.
    ClosedForm,
    /// The numeric solver alone (Levenberg–Marquardt from several starts).
    Numeric,
}

impl fmt::Display for IkMethod {
    /// `closed form` or `numeric`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            IkMethod::ClosedForm => "closed form",
            IkMethod::Numeric => "numeric",
        })
    }
}

/// Chains remembered at most; a walk uses two (one per foot as the base).
const CAPACITY: usize = 8;

/// A chain and its closed form (`None`: not a layout the closed form knows).
type Detected = (Chain, Option<Arc<RedundantUr>>);

/// The closed-form layouts detected so far, each with the chain it was detected from; shared
/// by the clones of a solver. The oldest is forgotten beyond [`CAPACITY`] chains.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layouts(Arc<Mutex<Vec<Detected>>>);

impl Layouts {
    /// The closed form of `chain`'s layout, `None` when it has none the closed form knows.
    pub fn of(&self, chain: &Chain) -> Option<Arc<RedundantUr>> {
        let mut seen = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, ur)) = seen.iter().find(|(c, _)| c == chain) {
            return ur.clone();
        }
        let ur = RedundantUr::detect(chain).map(Arc::new);
        if seen.len() >= CAPACITY {
            seen.remove(0);
        }
        seen.push((chain.clone(), ur.clone()));
        ur
    }
}
