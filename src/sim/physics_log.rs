//! A record of the physics a run stepped, to step it again in a bare `mj_step` loop: what the
//! harness's own cost is measured against (the bench), and a check that nothing but the
//! recorded inputs drives the simulation.
//!
//! [`record_physics`] runs a closure with recording on for the calling thread; every
//! [`Sim::step_physics`](super::Sim::step_physics) in it adds to the log: the model as it was at the first step
//! (a perturbed station included), the controls of every step, MuJoCo's integration state
//! (`mjSTATE_INTEGRATION` less the controls: time, positions, velocities, activations,
//! warm start, latches' `eq_active`, …) wherever it differs from where the previous step left
//! it (the first step; a latch switched, a pose set), the welds' `eq_data` wherever the
//! harness rewrote it (a latch's relative pose lives in the model), and the state after the
//! last step. [`PhysicsLog::replay`] steps a fresh copy of that model through the same inputs and
//! says whether it ends in the same state, bit for bit.
//!
//! Not recorded: model fields other than `eq_data` changed after the first step (the harness
//! changes none: `Sim::perturb` acts before a run), which a replay reports as a different
//! end; and sleeping bodies (MuJoCo's sleep is in no state of `mj_getState`), so a model with
//! sleep enabled is refused.

use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use mujoco_rs::prelude::*;

use super::SimError;

/// The state compared and restored between steps: MuJoCo's integration state less the
/// controls (recorded every step on their own).
const SPEC: u32 = MjtState::mjSTATE_INTEGRATION as u32 & !(MjtState::mjSTATE_CTRL as u32);

/// The next simulation's identity (see [`new_id`]).
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A new identity for a simulation, never given before in this process: a log holds the steps
/// of one simulation, told apart by this (an address could be reused by a later one).
pub(super) fn new_id() -> u64 {
    NEXT_ID.fetch_add(1, Ordering::Relaxed)
}

thread_local! {
    static LOG: RefCell<Option<PhysicsLog>> = const { RefCell::new(None) };
}

/// What changed before one step besides the controls.
#[derive(Debug, Clone)]
enum Change {
    /// The integration state ([`SPEC`]) to set.
    State(Vec<f64>),
    /// Every equality's `eq_data`, row after row.
    EqData(Vec<f64>),
}

/// The inputs of every [`Sim::step_physics`](super::Sim::step_physics) of one simulation, and where it ended
/// (module documentation).
#[derive(Debug, Default)]
pub struct PhysicsLog {
    model: Option<Box<MjModel>>,
    /// Identity of the simulation stepped ([`new_id`]): a log holds one simulation's steps.
    sim_id: u64,
    /// Whether a second simulation stepped while recording.
    mixed: bool,
    nu: usize,
    /// Controls, `nu` per step.
    ctrl: Vec<f64>,
    /// Changes, by the index of the step they precede.
    changes: Vec<(usize, Change)>,
    /// The state after the last step, and the `eq_data` in force.
    last: Vec<f64>,
    eq_data: Vec<f64>,
    /// The state before the step being recorded (kept to spare an allocation a step).
    before: Vec<f64>,
    steps: usize,
}

/// A replay's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Replayed {
    /// Wall-clock seconds of the loop (inputs written, `mj_step` called), s.
    pub seconds: f64,
    /// Whether the replay ended in the recorded final state, bit for bit.
    pub same_end: bool,
}

/// Runs `f` with the steps of the calling thread's simulation recorded; returns its result
/// and the log. Recordings nest: an inner one takes the steps made within it (the outer log
/// then holds the state the inner steps left as a change, not those steps). The log grows with
/// the run: the controls of every step (`nu` numbers) and a state per change.
pub fn record_physics<T>(f: impl FnOnce() -> T) -> (T, PhysicsLog) {
    let scope = Scope {
        outer: Some(LOG.with(|l| l.borrow_mut().replace(PhysicsLog::default()))),
    };
    let out = f();
    let log = LOG.with(|l| l.borrow_mut().take());
    drop(scope);
    (out, log.unwrap_or_default())
}

/// Puts back the recording that was on before [`record_physics`], also when its closure panics.
struct Scope {
    outer: Option<Option<PhysicsLog>>,
}

impl Drop for Scope {
    fn drop(&mut self) {
        if let Some(outer) = self.outer.take() {
            LOG.with(|l| *l.borrow_mut() = outer);
        }
    }
}

/// Called by `Sim::step_physics` (simulation `sim_id`) before `mj_step`: records this step's inputs
/// when recording.
pub(super) fn before_step(sim_id: u64, data: &MjData<Box<MjModel>>) {
    LOG.with(|l| {
        if let Some(log) = l.borrow_mut().as_mut() {
            log.before(sim_id, data);
        }
    });
}

/// Called by `Sim::step_physics` after `mj_step`: records where the step left the state.
pub(super) fn after_step(sim_id: u64, data: &MjData<Box<MjModel>>) {
    LOG.with(|l| {
        if let Some(log) = l.borrow_mut().as_mut() {
            // (A mixed log is refused whatever it holds.)
            if log.sim_id == sim_id {
                read_state(data, &mut log.last);
            }
        }
    });
}

/// Equal bit for bit (`-0.0` is not `0.0`; a NaN equals the same NaN).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn read_state(data: &MjData<Box<MjModel>>, into: &mut Vec<f64>) {
    into.resize(data.model().state_size(SPEC), 0.0);
    data.read_state_into(SPEC, into);
}

fn eq_data_of(model: &MjModel) -> &[f64] {
    model.eq_data().as_flattened()
}

impl PhysicsLog {
    fn before(&mut self, sim_id: u64, data: &MjData<Box<MjModel>>) {
        if self.model.is_none() {
            self.model = Some(Box::new(data.model().clone()));
            self.sim_id = sim_id;
            self.nu = data.ctrl().len();
            self.eq_data = eq_data_of(data.model()).to_vec();
        } else if self.sim_id != sim_id || data.ctrl().len() != self.nu {
            self.mixed = true;
        }
        if self.mixed {
            return;
        }
        read_state(data, &mut self.before);
        if self.steps == 0 || !same_bits(&self.before, &self.last) {
            let state = self.before.clone();
            self.changes.push((self.steps, Change::State(state)));
        }
        let eq = eq_data_of(data.model());
        if !same_bits(eq, &self.eq_data) {
            self.eq_data = eq.to_vec();
            let change = Change::EqData(self.eq_data.clone());
            self.changes.push((self.steps, change));
        }
        self.ctrl.extend_from_slice(data.ctrl());
        self.steps += 1;
    }

    /// Steps recorded.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Steps a fresh copy of the recorded model through the recorded inputs: a bare loop of
    /// `mj_step` calls that writes each step's controls, and the state or `eq_data` where the
    /// run changed them. Fails when nothing was recorded or two simulations stepped while
    /// recording, or the model lets bodies sleep (not part of MuJoCo's state).
    pub fn replay(&self) -> Result<Replayed, SimError> {
        let Some(model) = &self.model else {
            return Err(SimError::Replay("no step was recorded".into()));
        };
        if self.mixed {
            return Err(SimError::Replay(
                "more than one simulation stepped while recording".into(),
            ));
        }
        if model.opt().enableflags & MjtEnableBit::mjENBL_SLEEP as i32 != 0 {
            return Err(SimError::Replay(
                "the model lets bodies sleep, which MuJoCo's state does not hold".into(),
            ));
        }
        let mut data = MjData::new(model.clone());
        let mut changes = self.changes.iter().peekable();
        let nu = self.nu;
        let started = Instant::now();
        for i in 0..self.steps {
            while let Some((_, change)) = changes.next_if(|(at, _)| *at == i) {
                apply(&mut data, change)?;
            }
            data.ctrl_mut()
                .copy_from_slice(&self.ctrl[i * nu..(i + 1) * nu]);
            data.step();
        }
        let seconds = started.elapsed().as_secs_f64();
        let mut end = Vec::new();
        read_state(&data, &mut end);
        Ok(Replayed {
            seconds,
            same_end: same_bits(&end, &self.last),
        })
    }
}

fn apply(data: &mut MjData<Box<MjModel>>, change: &Change) -> Result<(), SimError> {
    match change {
        Change::State(s) => data
            .set_state(s, SPEC)
            .map_err(|e| SimError::Replay(format!("cannot restore a state: {e}"))),
        Change::EqData(rows) => {
            // SAFETY: eq_data is a plain array of numbers owned by the model; rewriting its
            // values (as the latches do) changes no sizes or indices.
            let eq = unsafe { data.model_mut().eq_data_mut() };
            eq.as_flattened_mut().copy_from_slice(rows);
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{record_physics, Change};
    use crate::model::{Foot, ModelJoints};
    use crate::sim::{Perturbation, Sim, SimError};
    use crate::test_support::{shipped, shipped_xml};

    /// Foot A latched on socket 0: `n` steps with the servos swept, foot B latched where it is
    /// half way (a weld switched on, its relative pose written into the model), and, with
    /// `reset`, the arm put back home (a state set between steps) after three quarters.
    fn drive_with(sim: &mut Sim, n: usize, reset: bool) {
        sim.reset_home(Foot::A, 0).unwrap();
        let home = sim.command();
        for k in 0..n {
            let s = (k as f64 / n as f64 * 6.0).sin() * 0.2;
            let q: ModelJoints = home.iter().map(|v| v + s).collect();
            sim.set_command(&q);
            if k == n / 2 {
                sim.latch(Foot::B, 1);
            }
            if reset && k == 3 * n / 4 {
                sim.reset_home(Foot::A, 0).unwrap();
            }
            sim.step_physics().unwrap();
        }
    }

    fn drive(sim: &mut Sim, n: usize) {
        drive_with(sim, n, true);
    }

    #[test]
    fn a_replay_ends_where_the_run_did() {
        let mut sim = shipped();
        let ((), log) = record_physics(|| drive(&mut sim, 400));
        assert_eq!(log.steps(), 400);
        let kinds = |f: fn(&Change) -> bool| log.changes.iter().filter(|(_, c)| f(c)).count();
        // The first step, the latch, the reset: states; the latch's relative pose: eq_data.
        assert_eq!(kinds(|c| matches!(c, Change::State(_))), 3);
        assert!(kinds(|c| matches!(c, Change::EqData(_))) >= 1);
        let replayed = log.replay().unwrap();
        assert!(replayed.same_end);
        assert!(replayed.seconds > 0.0);
    }

    #[test]
    fn a_replay_with_other_inputs_ends_elsewhere() {
        let mut sim = shipped();
        let ((), mut log) = record_physics(|| drive(&mut sim, 200));
        log.ctrl[log.nu * 150] += 1e-3;
        assert!(!log.replay().unwrap().same_end);
        // A fresh model: the first run's latch left its relative pose in this one's.
        let mut sim = shipped();
        let ((), mut log) = record_physics(|| drive_with(&mut sim, 200, false));
        assert!(log.replay().unwrap().same_end);
        log.changes.retain(|(_, c)| !matches!(c, Change::EqData(_)));
        assert!(!log.replay().unwrap().same_end);
    }

    /// A perturbed station (sockets moved, servo gains changed in the model before the run)
    /// replays on the perturbed model.
    #[test]
    fn a_perturbed_run_replays() {
        let mut sim = shipped();
        sim.perturb(&Perturbation {
            seed: 4,
            socket_position: 0.003,
            socket_angle: 0.03,
            joint_offset: 0.01,
            gain_error: 0.2,
            ..Default::default()
        });
        let ((), log) = record_physics(|| drive(&mut sim, 300));
        assert!(log.replay().unwrap().same_end);
    }

    #[test]
    fn refuses_a_model_whose_bodies_may_sleep() {
        let xml = shipped_xml().replacen(
            r#"integrator="implicitfast"/>"#,
            r#"integrator="implicitfast"><flag sleep="enable"/></option>"#,
            1,
        );
        let mut sim = Sim::from_xml_str(&xml, &Default::default()).unwrap();
        let ((), log) = record_physics(|| drive(&mut sim, 5));
        let e = log.replay().unwrap_err().to_string();
        assert!(e.contains("sleep"), "{e}");
    }

    #[test]
    fn refuses_an_empty_or_mixed_recording() {
        let ((), empty) = record_physics(|| ());
        assert!(matches!(empty.replay(), Err(SimError::Replay(_))));
        let (mut a, mut b) = (shipped(), shipped());
        let ((), mixed) = record_physics(|| {
            drive(&mut a, 5);
            drive(&mut b, 5);
        });
        let e = mixed.replay().unwrap_err().to_string();
        assert!(e.contains("more than one simulation"), "{e}");
    }

    #[test]
    fn recordings_nest_and_end() {
        let mut sim = shipped();
        let (((), inner), outer) = record_physics(|| {
            drive(&mut sim, 10);
            record_physics(|| drive(&mut sim, 20))
        });
        assert_eq!((outer.steps(), inner.steps()), (10, 20));
        // The outer log holds the state the inner steps left as a change.
        assert!(outer.replay().unwrap().same_end);
        assert!(inner.replay().unwrap().same_end);
        drive(&mut sim, 5);
        let ((), after) = record_physics(|| ());
        assert_eq!(after.steps(), 0);
        // A panic inside ends the recording too.
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            record_physics(|| {
                drive(&mut sim, 3);
                panic!("inside");
            })
        }));
        assert!(caught.is_err());
        super::LOG.with(|l| assert!(l.borrow().is_none()));
    }
}
