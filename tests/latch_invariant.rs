//! Latches: at start exactly one weld is active; a foot is released only while the other foot
//! is latched; latching where the foot is does not move it.

mod common;

use stationarm::sim::{Foot, Sim, SimError};

#[test]
fn a_foot_is_released_only_while_the_other_holds() {
    let mut sim = Sim::load(&common::model_path()).unwrap();
    let s0 = sim.socket_index("s0").unwrap();
    sim.reset_home(Foot::A, s0).unwrap();
    assert_eq!(sim.latched(Foot::A), Some(s0));
    assert_eq!(sim.latched(Foot::B), None);
    // Releasing the only latched foot is refused and changes nothing.
    match sim.release(Foot::A) {
        Err(SimError::UnsafeRelease { foot: Foot::A }) => {}
        other => panic!("expected UnsafeRelease, got {other:?}"),
    }
    assert_eq!(sim.latched(Foot::A), Some(s0));
    // With foot B latched too, foot A may go.
    let s1 = sim.socket_index("s1").unwrap();
    sim.latch(Foot::B, s1);
    sim.release(Foot::A).unwrap();
    assert_eq!(sim.latched(Foot::A), None);
    assert!(sim.release(Foot::B).is_err());
}

#[test]
fn the_held_arm_stays_put_and_latching_in_place_moves_nothing() {
    let mut sim = Sim::load(&common::model_path()).unwrap();
    sim.reset_home(Foot::B, 0).unwrap();
    let before_b = sim.foot_pose(Foot::B);
    let before_a = sim.foot_pose(Foot::A);
    // Docked exactly on the socket at the start.
    let d = (before_b.translation.vector - sim.socket_pose(0).translation.vector).norm();
    assert!(d < 1e-12, "foot B starts {d} m off its socket");
    // Held by foot B alone, then also by foot A latched where it hangs (on no socket's
    // pose): nothing moves, nothing touches the station.
    for k in 0..1000 {
        if k == 500 {
            sim.latch(Foot::A, 1);
        }
        sim.step().unwrap();
        assert!(sim.unexpected_contact_pairs().is_empty());
    }
    let moved_a = (sim.foot_pose(Foot::A).translation.vector - before_a.translation.vector).norm();
    let moved_b = (sim.foot_pose(Foot::B).translation.vector - before_b.translation.vector).norm();
    assert!(
        moved_a < 1e-6 && moved_b < 1e-6,
        "latching moved the feet by {moved_a} / {moved_b} m"
    );
}
