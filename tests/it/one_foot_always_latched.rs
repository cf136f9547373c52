//! Latches: at start exactly one weld is active; a foot is released only while the other foot
//! is latched AND holding (confirmed); the simulation refuses to step with no foot latched;
//! latching where the foot is does not move it.

use stationarm::model::{Foot, ModelError};
use stationarm::sim::{Sim, SimError};

use crate::support;

#[test]
fn a_foot_is_released_only_while_the_other_holds() {
    let mut sim = Sim::load(&support::model_path()).unwrap();
    let s0 = sim.socket_index("s0").unwrap();
    sim.reset_home(Foot::A, s0).unwrap();
    assert_eq!(
        (sim.latched(Foot::A), sim.latched(Foot::B)),
        (Some(s0), None)
    );
    match sim.release(Foot::A) {
        Err(SimError::UnsafeRelease { foot: Foot::A }) => {}
        other => panic!("expected UnsafeRelease, got {other:?}"),
    }
    assert_eq!(sim.latched(Foot::A), Some(s0));
    let s1 = sim.socket_index("s1").unwrap();
    sim.latch(Foot::B, s1);
    sim.release(Foot::A).unwrap();
    assert_eq!(sim.latched(Foot::A), None);
    assert!(sim.release(Foot::B).is_err());
}

#[test]
fn a_model_that_starts_with_no_foot_latched_is_refused_before_it_can_step() {
    // The shipped model with every weld off: nothing would hold the arm. (That `Sim::step_physics`
    // itself refuses with no foot latched is a unit test of `sim`: no public call leads there.)
    let xml = support::shipped_xml().replace("active=\"true\"", "active=\"false\"");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("unheld.xml");
    std::fs::write(&path, xml).unwrap();
    match Sim::load(&path) {
        Err(SimError::Model(ModelError::StartLatches { active })) => assert!(active.is_empty()),
        other => panic!("expected StartLatches, got {:?}", other.err()),
    }
}

#[test]
fn releasing_without_a_confirmed_latch_is_refused() {
    let mut sim = Sim::load(&support::model_path()).unwrap();
    sim.reset_home(Foot::A, 0).unwrap();
    // Foot B latched where it hangs, then the weld broken by moving the arm kinematically:
    // the latch is on but does not hold the foot where it latched.
    sim.latch(Foot::B, 1);
    assert!(sim.latch_confirmed(Foot::B));
    let root = sim.root_pose();
    let mut q = sim.joint_positions();
    q[3] += 0.3;
    sim.set_configuration(&root, &q);
    assert!(
        !sim.latch_confirmed(Foot::B),
        "a latch 10 cm off is not confirmed"
    );
    match sim.release(Foot::A) {
        Err(SimError::UnconfirmedLatch { foot: Foot::B }) => {}
        other => panic!("expected UnconfirmedLatch, got {other:?}"),
    }
    assert!(sim.latched(Foot::A).is_some(), "foot A is still latched");
}

#[test]
fn the_held_arm_stays_put_and_latching_in_place_moves_nothing() {
    let mut sim = Sim::load(&support::model_path()).unwrap();
    sim.reset_home(Foot::B, 0).unwrap();
    let (before_b, before_a) = (sim.foot_pose(Foot::B), sim.foot_pose(Foot::A));
    let d = (before_b.translation.vector - sim.socket_pose(0).translation.vector).norm();
    assert!(d < 1e-12, "foot B starts {d} m off its socket");
    let mut touched = 0;
    for k in 0..1000 {
        if k == 500 {
            sim.latch(Foot::A, 1);
        }
        sim.step_physics().unwrap();
        sim.for_each_unexpected_contact(|_, _| touched += 1);
    }
    assert_eq!(touched, 0);
    let moved_a = (sim.foot_pose(Foot::A).translation.vector - before_a.translation.vector).norm();
    let moved_b = (sim.foot_pose(Foot::B).translation.vector - before_b.translation.vector).norm();
    assert!(
        moved_a < 1e-6 && moved_b < 1e-6,
        "latching moved the feet by {moved_a} / {moved_b} m"
    );
}
