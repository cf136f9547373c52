//! The step loop's engine: one physics step at a time through the servos, and at their rates the
//! monitors, frames, telemetry rows, plot samples and progress reports.

use stationarm_kinematics::trajectory::JointTrajectory;

use super::monitor::StepWatch;
use super::progress::{Progress, ProgressEvent};
use super::WalkError;
use crate::config::WalkConfig;
use crate::media::FramePipeline;
use crate::model::{ChainJoints, Foot, ModelJoints};
use crate::output::{Motion, ReplayEvent, Sample, TelemetryRow, TelemetryWriter, REPLAY_HZ};
use crate::planner::CLEARANCE_REACH;
use crate::sensing::FootView;
use crate::sim::Sim;

/// Plot samples per simulated second (fewer than telemetry rows: plots need no more).
const SAMPLE_HZ: f64 = 50.0;
/// Progress reports per simulated second.
const REPORT_HZ: f64 = 20.0;

/// A periodic event: due when the simulated time reaches `next`.
#[derive(Debug, Clone, Copy)]
struct Every {
    period: f64,
    next: f64,
}

impl Every {
    fn new(hz: f64) -> Self {
        Self {
            period: 1.0 / hz,
            next: 0.0,
        }
    }

    /// Whether it is due at `t`; moves on by one period if so.
    fn due(&mut self, t: f64) -> bool {
        if t + 1e-9 >= self.next {
            self.next += self.period;
            true
        } else {
            false
        }
    }
}

/// What the servos are following now, for the commanded rates in the plots.
#[derive(Clone, Copy)]
pub enum Command<'t> {
    /// Holding still.
    Hold,
    /// Following a trajectory (chain order for `base`) at time `t` into it.
    Trajectory {
        /// The trajectory.
        traj: &'t dyn JointTrajectory,
        /// Time into it, s.
        t: f64,
        /// The base foot (sets the joint order).
        base: Foot,
    },
}

/// Steps the simulation and records what a walk records.
pub struct Runner<'a> {
    /// The simulation.
    pub sim: Sim,
    cfg: &'a WalkConfig,
    frames: Option<(FramePipeline, Every)>,
    telemetry: Option<(TelemetryWriter, Every)>,
    samples: Option<(Vec<Sample>, Every)>,
    /// The 3D replay's poses, with the page: the motion, its timer, the moving bodies' ids.
    replay: Option<(Motion, Every, Vec<usize>)>,
    /// The 3D replay's events so far, and the current step's closest approach.
    events: (Vec<ReplayEvent>, Option<ReplayEvent>),
    clearance: Every,
    report: Every,
    /// The servos' control updates, with `servo.control_hz`.
    control: Option<Every>,
    /// The simulation's recent states (time, `qpos`), kept for the camera's latency and frame
    /// rate.
    past: std::collections::VecDeque<(f64, Vec<f64>)>,
    /// Set-points on their way to the servos, with `servo.delay_s`: (when they arrive, angles).
    in_flight: std::collections::VecDeque<(f64, ModelJoints)>,
    progress: &'a mut dyn FnMut(&ProgressEvent),
    /// Progress so far.
    pub status: Progress,
    /// The current step's monitors.
    pub watch: StepWatch,
    /// What the arm is doing, for the telemetry: a phase's name, `look`, `settle`, `hold`, ...
    pub phase: &'static str,
    /// The step and phase last reported as begun.
    reported_phase: (usize, &'static str),
    /// The feet's cameras, with `capture.sensing = "camera"`.
    pub eyes: Option<FootView>,
    /// The live viewer, with `output.view`.
    pub live: Option<super::live::Live>,
    /// The latest camera look's estimate error (mm, deg) and reprojection error (px), for the
    /// telemetry; `None` before the first and after a lost tag.
    pub sighting: Option<[f64; 3]>,
}

impl<'a> Runner<'a> {
    /// A runner over `sim`, writing to what is given.
    pub fn new(
        sim: Sim,
        cfg: &'a WalkConfig,
        frames: Option<FramePipeline>,
        telemetry: Option<TelemetryWriter>,
        progress: &'a mut dyn FnMut(&ProgressEvent),
        status: Progress,
    ) -> Self {
        let fps = cfg.output.frames.as_ref().map_or(1.0, |f| f.fps);
        let replay = (cfg.output.page && cfg.output.dir.is_some()).then(|| {
            let bodies = sim.geometry().body_ids;
            (Motion::default(), Every::new(REPLAY_HZ), bodies)
        });
        Self {
            sim,
            cfg,
            frames: frames.map(|p| (p, Every::new(fps))),
            telemetry: telemetry.map(|w| (w, Every::new(cfg.output.telemetry_hz))),
            samples: (cfg.output.plots && cfg.output.dir.is_some())
                .then(|| (Vec::new(), Every::new(SAMPLE_HZ))),
            replay,
            events: Default::default(),
            clearance: Every::new(cfg.output.clearance_hz),
            report: Every::new(REPORT_HZ),
            control: cfg.servo.control_hz.map(Every::new),
            past: Default::default(),
            in_flight: Default::default(),
            progress,
            status,
            watch: StepWatch::default(),
            phase: "rest",
            reported_phase: (0, ""),
            eyes: None,
            live: None,
            sighting: None,
        }
    }

    /// Records the state at t = 0 (the first frame and telemetry row).
    pub fn start(&mut self) -> Result<(), WalkError> {
        self.record(Command::Hold)
    }

    /// Resets the clearance timer at the start of a step (the first measurement is now).
    pub fn start_step(&mut self, watch: StepWatch) {
        self.events.0.extend(self.events.1.take());
        self.watch = watch;
        self.clearance.next = self.sim.time();
    }

    fn record(&mut self, cmd: Command<'_>) -> Result<(), WalkError> {
        let t = self.sim.time();
        if self.reported_phase != (self.status.step, self.phase) {
            self.reported_phase = (self.status.step, self.phase);
            (self.progress)(&ProgressEvent::Phase {
                step: self.status.step,
                phase: self.phase,
                t,
            });
        }
        if let Some((pipeline, every)) = &mut self.frames {
            while every.due(t) {
                pipeline.submit(self.sim.qpos())?;
            }
            self.status.frames = pipeline.submitted();
        }
        self.write_telemetry(t)?;
        if let Some((samples, every)) = &mut self.samples {
            if every.due(t) {
                samples.push(sample(&self.sim, cmd, self.phase));
            }
        }
        if self
            .replay
            .as_mut()
            .is_some_and(|(_, every, _)| every.due(t))
        {
            self.record_pose();
        }
        if self.report.due(t) {
            self.status.sim_time = t;
            (self.progress)(&ProgressEvent::Walking(self.status));
        }
        Ok(())
    }

    /// The telemetry rows due by simulated time `t`.
    fn write_telemetry(&mut self, t: f64) -> Result<(), WalkError> {
        let Some((writer, every)) = &mut self.telemetry else {
            return Ok(());
        };
        while every.due(t) {
            let (q, c) = (self.sim.joint_positions(), self.sim.command());
            let (qd, tau) = (self.sim.joint_velocities(), self.sim.joint_torques());
            let base = self.watch.base.map(|(foot, _)| foot);
            let latched = match (self.sim.latched(Foot::A), self.sim.latched(Foot::B)) {
                (Some(_), Some(_)) => "a+b",
                (Some(_), None) => "a",
                (None, Some(_)) => "b",
                (None, None) => "none",
            };
            writer.row(&TelemetryRow {
                time_s: t,
                step: self.status.step,
                phase: self.phase,
                q: q.as_slice(),
                q_cmd: c.as_slice(),
                qd: qd.as_slice(),
                tau: tau.as_slice(),
                latched,
                foot_a: self.sim.foot_pose(Foot::A).translation.vector.into(),
                foot_b: self.sim.foot_pose(Foot::B).translation.vector.into(),
                latch_loads: self.sim.latch_loads(),
                contacts: self.sim.unexpected_contacts(),
                clearance: base.map(|f| {
                    let c = self.sim.clearance_now(f, CLEARANCE_REACH);
                    (c.station, c.self_links)
                }),
                sighting: self.sighting,
            })?;
        }
        Ok(())
    }

    /// One physics step with set-point `q_model` (model order), handed to the servos when
    /// their control update is due (every step without `servo.control_hz`).
    pub fn advance(&mut self, q_model: &ModelJoints, cmd: Command<'_>) -> Result<(), WalkError> {
        let t = self.sim.time();
        let due = match &mut self.control {
            Some(every) => every.due(t),
            None => true,
        };
        match self.cfg.servo.delay_s {
            None => {
                if due {
                    self.sim.set_command(q_model);
                }
            }
            Some(delay) => {
                if due {
                    self.in_flight.push_back((t + delay, q_model.clone()));
                }
                // The latest set-point that has reached the servos by now.
                let mut arrived = None;
                while self
                    .in_flight
                    .front()
                    .is_some_and(|(at, _)| *at <= t + 1e-9)
                {
                    arrived = self.in_flight.pop_front().map(|(_, q)| q);
                }
                if let Some(q) = arrived {
                    self.sim.set_command(&q);
                }
            }
        }
        let index = self.status.step;
        self.sim
            .step_physics()
            .map_err(|source| WalkError::Stopped { index, source })?;
        self.remember_state();
        if let Some(live) = &mut self.live {
            live.after_step(&self.sim)?;
        }
        let with_clearance = self.clearance.due(self.sim.time());
        let touched = self.watch.contacts.len();
        self.watch.measure(&mut self.sim, with_clearance);
        if let Some((d, pair)) = self.watch.closer.take() {
            self.events.1 = Some(self.event("closest", pair, Some(d * 1000.0)));
        }
        if self.watch.contacts.len() > touched {
            // The walk stops at its first contact, so the watch holds just the new pairs.
            let (a, b) = self.watch.contacts.iter().next().copied().unwrap_or((0, 0));
            let contact = self.event("contact", (a, b), None);
            self.events.0.push(contact);
            return Err(WalkError::Contact {
                index,
                time: self.sim.time(),
                between: format!("{} and {}", self.sim.geom_name(a), self.sim.geom_name(b)),
            });
        }
        self.record(cmd)
    }

    /// The oldest a look's image can be, s: the camera's latency and, with a frame rate, one
    /// frame period (0: every look sees the current state).
    fn longest_image_age(&self) -> f64 {
        let c = &self.cfg.capture;
        c.camera_latency_s + c.camera_hz.map_or(0.0, |hz| 1.0 / hz)
    }

    /// Keeps the state just reached while a look's image may be that old.
    fn remember_state(&mut self) {
        let age = self.longest_image_age();
        if age <= 0.0 || self.eyes.is_none() {
            return;
        }
        let t = self.sim.time();
        self.past.push_back((t, self.sim.qpos().to_vec()));
        // Keep the newest state at least `age` old, drop the older ones.
        while self.past.len() > 1 && self.past[1].0 <= t - age + 1e-9 {
            self.past.pop_front();
        }
    }

    /// The `qpos` the feet's cameras show now: the state when their last frame was taken
    /// (`capture.camera_hz`: frames at whole periods of simulated time) and
    /// `capture.camera_latency_s` before that — the newest state kept that old (the oldest kept
    /// when the walk is younger than that); the current state without either.
    pub fn seen_qpos(&self) -> Vec<f64> {
        let c = &self.cfg.capture;
        let t = self.sim.time();
        let frame = c.camera_hz.map_or(t, |hz| (t * hz + 1e-9).floor() / hz);
        let at = frame - c.camera_latency_s;
        if self.longest_image_age() <= 0.0 || at >= t - 1e-12 {
            return self.sim.qpos().to_vec();
        }
        self.past
            .iter()
            .rev()
            .find(|(ts, _)| *ts <= at + 1e-9)
            .or(self.past.front())
            .map_or_else(|| self.sim.qpos().to_vec(), |(_, q)| q.clone())
    }

    /// Holds the current command for `seconds`.
    pub fn hold(&mut self, seconds: f64) -> Result<(), WalkError> {
        let q = self.sim.command();
        let n = (seconds / self.sim.timestep()).round() as usize;
        for _ in 0..n {
            self.advance(&q, Command::Hold)?;
        }
        Ok(())
    }

    /// Plays a joint trajectory (chain order for `base`).
    pub fn play(&mut self, base: Foot, traj: &dyn JointTrajectory) -> Result<(), WalkError> {
        let dt = self.sim.timestep();
        let n = (traj.duration() / dt).ceil() as usize;
        for k in 1..=n {
            let t = k as f64 * dt;
            let q = ChainJoints::new(traj.position(t)).into_model(base);
            self.advance(&q, Command::Trajectory { traj, t, base })?;
        }
        Ok(())
    }

    /// An event of the current step, now, between geoms `pair`.
    fn event(
        &self,
        kind: &'static str,
        pair: (usize, usize),
        distance_mm: Option<f64>,
    ) -> ReplayEvent {
        ReplayEvent {
            t: self.sim.time(),
            kind,
            step: self.status.step,
            geoms: [pair.0, pair.1],
            names: [self.sim.geom_name(pair.0), self.sim.geom_name(pair.1)],
            distance_mm,
        }
    }

    /// Records the moving bodies' poses and the feet now, for the 3D replay.
    fn record_pose(&mut self) {
        let Some((motion, _, bodies)) = &mut self.replay else {
            return;
        };
        motion.begin(self.sim.time(), self.status.step, self.phase);
        self.sim.push_body_poses(bodies, &mut motion.poses);
        for foot in Foot::BOTH {
            let p = self.sim.foot_pose(foot).translation.vector;
            motion.feet.extend(p.iter().map(|&v| v as f32));
        }
        motion.round_last(7 * bodies.len());
    }

    /// The 3D replay's motion, ending on the last state, and events (in time order), with the
    /// page; `None` without.
    pub fn take_replay(&mut self) -> Option<(Motion, Vec<ReplayEvent>)> {
        let last = self.replay.as_ref()?.0.times.last().copied();
        if last.is_some_and(|t| f64::from(t) < self.sim.time() - 1e-6) {
            self.record_pose();
        }
        let (motion, _, _) = self.replay.take()?;
        let (mut events, last) = std::mem::take(&mut self.events);
        events.extend(last);
        events.sort_by(|a, b| a.t.total_cmp(&b.t));
        Some((motion, events))
    }

    /// Ends the run: flushes telemetry, waits for every frame; returns the frames' counts and
    /// the plot samples.
    pub fn finish(&mut self) -> Result<(crate::media::PipelineStats, Vec<Sample>), WalkError> {
        if let Some((w, _)) = &mut self.telemetry {
            w.flush()?;
        }
        let stats = match self.frames.take() {
            Some((mut p, _)) => p.finish()?,
            None => Default::default(),
        };
        let samples = self.samples.take().map(|(s, _)| s).unwrap_or_default();
        Ok((stats, samples))
    }

    /// The config.
    pub fn cfg(&self) -> &WalkConfig {
        self.cfg
    }
}

fn sample(sim: &Sim, cmd: Command<'_>, phase: &'static str) -> Sample {
    let n = sim.arm().dof();
    let (qd_cmd, qdd_cmd) = match cmd {
        Command::Hold => (vec![0.0; n], vec![0.0; n]),
        Command::Trajectory { traj, t, base } => (
            ChainJoints::new(traj.velocity(t))
                .into_model(base)
                .into_vec(),
            ChainJoints::new(traj.acceleration(t))
                .into_model(base)
                .into_vec(),
        ),
    };
    Sample {
        t: sim.time(),
        phase,
        q: [sim.joint_positions().into_vec(), sim.command().into_vec()],
        qd: [sim.joint_velocities().into_vec(), qd_cmd],
        qdd: [sim.joint_accelerations().into_vec(), qdd_cmd],
    }
}

#[cfg(test)]
mod tests {
    use super::Every;

    /// How many of `steps` physics steps of `dt` (time summed as MuJoCo sums it) an event at
    /// `hz` is due in.
    fn due_count(hz: f64, dt: f64, steps: usize) -> usize {
        let (mut every, mut t) = (Every::new(hz), 0.0);
        let mut due = 0;
        for _ in 0..steps {
            due += usize::from(every.due(t));
            t += dt;
        }
        due
    }

    #[test]
    fn an_event_at_the_physics_rate_is_due_at_every_step() {
        // 1/(1/dt) need not be dt to the last bit; the summed times drift apart by far less than
        // the tolerance.
        for dt in [0.001, 0.002, 0.0025, 1.0 / 600.0] {
            assert_eq!(due_count(1.0 / dt, dt, 100_000), 100_000, "dt = {dt}");
        }
    }

    #[test]
    fn an_event_at_a_fraction_of_the_physics_rate_is_due_at_that_fraction() {
        assert_eq!(due_count(100.0, 0.001, 10_000), 1000);
        assert_eq!(due_count(30.0, 0.001, 10_000), 300);
        assert_eq!(
            due_count(0.5, 0.001, 10_000),
            5,
            "due at 0, 2, 4, 6 and 8 s"
        );
    }
}
