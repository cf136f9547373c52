//! Documented arms, for tests, benchmarks and examples: the stationarm's own table (the file
//! `models/stationarm.dh.toml`, which a test checks against `models/stationarm.xml`) and the
//! seed lab report's 4-joint table (`models/seed_report.dh.toml`).

use crate::chain::Chain;
use crate::dh::DhTable;

/// The stationarm's D-H table as shipped in `models/stationarm.dh.toml`.
pub const STATIONARM_DH: &str = include_str!("../../../models/stationarm.dh.toml");

/// The seed report's 4-row table as shipped in `models/seed_report.dh.toml`.
pub const SEED_REPORT_DH: &str = include_str!("../../../models/seed_report.dh.toml");

/// The stationarm, foot A's latch frame to foot B's: 7 joints in the Tianhe layout (shoulder
/// roll, yaw, pitch; elbow pitch; wrist pitch, yaw, roll), 0.62 m straight span.
pub fn stationarm() -> Chain {
    table(STATIONARM_DH)
}

/// The seed report's 4-joint arm (continuous joints).
pub fn seed_report() -> Chain {
    table(SEED_REPORT_DH)
}

fn table(text: &str) -> Chain {
    DhTable::from_toml_str(text)
        .and_then(|t| t.to_chain().map_err(Into::into))
        .expect("shipped tables are valid (checked by the tests below)")
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector3;

    #[test]
    fn straight_span_is_62_cm_and_foot_b_faces_foot_a() {
        let tip = stationarm().fk(&[0.0; 7]).unwrap();
        assert_relative_eq!(
            tip.translation.vector,
            Vector3::new(0.0, 0.0, 0.62),
            epsilon = 1e-12
        );
        // Foot B's latch z axis points back into the arm (-z of foot A).
        assert_relative_eq!(tip.rotation * Vector3::z(), -Vector3::z(), epsilon = 1e-12);
    }

    #[test]
    fn seed_table_has_four_continuous_joints() {
        let chain = seed_report();
        assert_eq!(chain.dof(), 4);
        assert!(chain.joints().iter().all(|j| j.is_continuous()));
    }
}
