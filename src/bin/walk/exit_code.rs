//! The exit code of a failed `walk`, one per class of failure a script may tell apart
//! (README, *Exit codes*; `walk --help` lists them): the first error of the chain whose
//! library type says which.

use stationarm::exec::{WalkError, WalkFailure};
use stationarm::media::RenderError;
use stationarm::output::OutputError;
use stationarm::sim::SimError;
use stationarm::sweep::SweepError;

/// Bad input or usage: arguments, a scenario, a model, a setting, an output folder refused.
pub const INPUT: u8 = 1;
/// Planning refused: a step without a plan, or no route to the goal.
pub const PLANNING: u8 = 2;
/// A step did not dock: it landed outside the capture tolerance or touched the station.
pub const DOCKING: u8 = 3;
/// An invariant stop: the simulation stopped a step (a refused latch operation, a MuJoCo
/// warning, a divergence), or a base foot was not latched.
pub const STOPPED: u8 = 4;
/// The outputs could not be written: the file system, rendering, ffmpeg, standard output.
pub const OUTPUT: u8 = 5;

/// The exit code of `e`: standard output that cannot be written (an `io::Error` itself, as
/// [`crate::console::fail`] reports it) is [`OUTPUT`]; else the first error of the chain that is
/// a walk's, a sweep's or an output folder's says; anything else is [`INPUT`].
pub fn of(e: &anyhow::Error) -> u8 {
    if e.downcast_ref::<std::io::Error>().is_some() {
        return OUTPUT;
    }
    for cause in e.chain() {
        let code = if let Some(f) = cause.downcast_ref::<WalkFailure>() {
            Some(of_walk(&f.error))
        } else if let Some(w) = cause.downcast_ref::<WalkError>() {
            Some(of_walk(w))
        } else if let Some(s) = cause.downcast_ref::<SweepError>() {
            Some(of_sweep(s))
        } else {
            cause.downcast_ref::<OutputError>().map(of_output)
        };
        if let Some(code) = code {
            return code;
        }
    }
    INPUT
}

fn of_walk(e: &WalkError) -> u8 {
    match e {
        WalkError::Plan { .. }
        | WalkError::NoRoute { .. }
        | WalkError::RouteOutOfTime { .. }
        | WalkError::GoalUndockable { .. } => PLANNING,
        WalkError::NotCaptured { .. } | WalkError::Contact { .. } | WalkError::TagLost { .. } => {
            DOCKING
        }
        WalkError::Sensing(stationarm::sensing::SensingError::Render(r)) => of_render(r),
        WalkError::Stopped { .. }
        | WalkError::BaseNotLatched { .. }
        | WalkError::StartsInCollision { .. } => STOPPED,
        WalkError::Sim(SimError::Model(_)) => INPUT,
        WalkError::Sim(_) => STOPPED,
        WalkError::Render(r) => of_render(r),
        WalkError::Video(_) | WalkError::Plot(_) => OUTPUT,
        WalkError::Output(o) => of_output(o),
        _ => INPUT,
    }
}

fn of_sweep(e: &SweepError) -> u8 {
    match e {
        SweepError::Walk(w) => of_walk(w),
        SweepError::Output(o) => of_output(o),
        SweepError::Io { .. } => OUTPUT,
        _ => INPUT,
    }
}

fn of_output(e: &OutputError) -> u8 {
    match e {
        OutputError::Io { .. }
        | OutputError::Encode { .. }
        | OutputError::Outside { .. }
        | OutputError::Undeclared { .. } => OUTPUT,
        _ => INPUT,
    }
}

fn of_render(e: &RenderError) -> u8 {
    match e {
        RenderError::UnknownCamera { .. } | RenderError::BadSize { .. } | RenderError::NoViewer => {
            INPUT
        }
        _ => OUTPUT,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn code(e: WalkError) -> u8 {
        of(&anyhow::Error::from(WalkFailure::from(e)).context("walk"))
    }

    #[test]
    fn each_class_of_failure_has_its_code() {
        let io = || std::io::Error::other("disk full");
        assert_eq!(
            code(WalkError::AlreadyThere {
                socket: "s0".into()
            }),
            INPUT
        );
        let no_route = WalkError::NoRoute {
            start: "s0".into(),
            goal: "s4".into(),
            max_steps: 12,
            reachable: "s0".into(),
        };
        assert_eq!(code(no_route), PLANNING);
        let landed = WalkError::NotCaptured {
            index: 1,
            foot: stationarm::model::Foot::B,
            socket: "s1".into(),
            position_mm: 9.0,
            orientation_deg: 1.0,
        };
        assert_eq!(code(landed), DOCKING);
        let touched = WalkError::Contact {
            index: 1,
            time: 1.0,
            between: "a, b".into(),
        };
        assert_eq!(code(touched), DOCKING);
        let stopped = WalkError::Stopped {
            index: 1,
            source: SimError::Replay("diverged".into()),
        };
        assert_eq!(code(stopped), STOPPED);
        let write = OutputError::Io {
            path: "out/report.json".into(),
            source: io(),
        };
        assert_eq!(code(WalkError::Output(write)), OUTPUT);
        assert_eq!(code(WalkError::Output(OutputError::EmptyPath)), INPUT);
        assert_eq!(of(&anyhow::Error::from(io())), OUTPUT);
        assert_eq!(of(&anyhow::anyhow!("unknown socket `s9`")), INPUT);
    }
}
