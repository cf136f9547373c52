//! What the report page's 3D replay shows, as plain data: the model's shapes, the moving
//! bodies' poses over the walk, the feet's walked and planned tracks, the phases, the sockets,
//! and the events worth a look (each step's closest approach to the station, a contact). The
//! page embeds it as JSON ([`Replay3d::to_json`]).

use serde::Serialize;

use super::SocketReport;
use crate::model::Geometry;

/// At most this many poses are kept: a long walk is thinned evenly to it.
pub const MAX_REPLAY_SAMPLES: usize = 4000;
/// Poses per simulated second recorded.
pub const REPLAY_HZ: f64 = 20.0;

/// The moving bodies' poses over time, as recorded.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Motion {
    /// Time of each sample, s.
    pub times: Vec<f32>,
    /// The walking step under way at each sample (0 before the first).
    pub steps: Vec<u32>,
    /// The phase at each sample, an index into [`Motion::phase_names`].
    pub phases: Vec<u32>,
    /// The phases' names, in the order first seen.
    pub phase_names: Vec<String>,
    /// Each sample's body poses: per body x y z (m), quaternion w x y z.
    pub poses: Vec<f32>,
    /// Each sample's latch origins of foot A and foot B, world, m.
    pub feet: Vec<f32>,
}

/// Rounded to 10 µm (lengths) or 1e-5 (quaternions): what a replay can show, in fewer digits.
fn coarse(v: f32) -> f32 {
    (v * 1e5).round() / 1e5
}

impl Motion {
    /// Starts a sample at time `t`, step `step`, phase `phase`; its poses and feet are pushed
    /// by the caller onto [`Motion::poses`] and [`Motion::feet`] (then [`Motion::round_last`]).
    pub fn begin(&mut self, t: f64, step: usize, phase: &str) {
        let p = match self.phase_names.iter().position(|n| n == phase) {
            Some(p) => p,
            None => {
                self.phase_names.push(phase.to_string());
                self.phase_names.len() - 1
            }
        };
        self.times.push(t as f32);
        self.steps.push(step as u32);
        self.phases.push(p as u32);
    }

    /// Rounds what the last sample pushed.
    pub fn round_last(&mut self, poses_per_sample: usize) {
        let from = self.poses.len().saturating_sub(poses_per_sample);
        self.poses[from..].iter_mut().for_each(|v| *v = coarse(*v));
        let from = self.feet.len().saturating_sub(6);
        self.feet[from..].iter_mut().for_each(|v| *v = coarse(*v));
    }

    /// Samples recorded.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether none was.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Every `k`-th sample and the last, so at most `max` remain.
    pub fn thinned(&self, max: usize) -> Motion {
        let n = self.len();
        if n <= max || max < 2 {
            return self.clone();
        }
        let stride = n.div_ceil(max - 1);
        let mut keep: Vec<usize> = (0..n).step_by(stride).collect();
        if keep.last() != Some(&(n - 1)) {
            keep.push(n - 1);
        }
        let per = self.poses.len() / n;
        let pick = |v: &[f32], w: usize| -> Vec<f32> {
            keep.iter()
                .flat_map(|&k| v[k * w..(k + 1) * w].iter().copied())
                .collect()
        };
        Motion {
            times: keep.iter().map(|&k| self.times[k]).collect(),
            steps: keep.iter().map(|&k| self.steps[k]).collect(),
            phases: keep.iter().map(|&k| self.phases[k]).collect(),
            phase_names: self.phase_names.clone(),
            poses: pick(&self.poses, per),
            feet: pick(&self.feet, 6),
        }
    }

    /// Each run of samples in one phase of one step: (step, phase name, start, end), s; a run
    /// ends where the next begins (the last at the last sample).
    pub fn phase_spans(&self) -> Vec<(usize, String, f64, f64)> {
        let mut out: Vec<(usize, String, f64, f64)> = Vec::new();
        for k in 0..self.len() {
            let (step, phase, t) = (
                self.steps[k] as usize,
                &self.phase_names[self.phases[k] as usize],
                f64::from(self.times[k]),
            );
            match out.last_mut() {
                Some(last) if last.0 == step && &last.1 == phase => last.3 = t,
                Some(last) => {
                    last.3 = t;
                    out.push((step, phase.clone(), t, t));
                }
                None => out.push((step, phase.clone(), t, t)),
            }
        }
        out
    }
}

/// Something worth a look at a given time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayEvent {
    /// When, s.
    pub t: f64,
    /// `closest` (a step's smallest distance from the arm to the station) or `contact`.
    pub kind: &'static str,
    /// The walking step.
    pub step: usize,
    /// The two geoms (ids in the model): the arm's first.
    pub geoms: [usize; 2],
    /// Their names.
    pub names: [String; 2],
    /// Their distance, mm (negative: penetration; `None` for a contact).
    pub distance_mm: Option<f64>,
}

/// The whole replay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Replay3d {
    /// What the model looks like.
    pub geometry: Geometry,
    /// The sockets as drawn.
    pub sockets: Vec<SocketReport>,
    /// The route's sockets, by name, the start first.
    pub route: Vec<String>,
    /// The bodies' poses over time.
    pub motion: Motion,
    /// Per planned step, the swing foot's planned path (world, m).
    pub planned: Vec<Vec<[f32; 3]>>,
    /// Events, in time order.
    pub events: Vec<ReplayEvent>,
}

impl Replay3d {
    /// As JSON to put inside an HTML `<script>`: `<`, `>` and `&` escaped as `\u003c` ...,
    /// so no name can close the element.
    pub fn to_json(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_else(|_| "null".into());
        text.replace('<', "\\u003c")
            .replace('>', "\\u003e")
            .replace('&', "\\u0026")
    }

    /// Simulated time it covers, s.
    pub fn duration(&self) -> f64 {
        self.motion.times.last().map_or(0.0, |&t| f64::from(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(n: usize) -> Motion {
        let mut m = Motion::default();
        for k in 0..n {
            let phase = if k < n / 2 { "lift-off" } else { "approach" };
            m.begin(k as f64 * 0.05, 1 + k / (n / 2).max(1), phase);
            m.poses.extend([k as f32; 14]);
            m.feet.extend([0.123_456_7; 6]);
            m.round_last(14);
        }
        m
    }

    #[test]
    fn thinning_keeps_the_first_and_last_samples_whole() {
        let m = motion(10_001);
        let t = m.thinned(100);
        assert!(t.len() <= 100 && t.len() >= 50, "{}", t.len());
        assert_eq!(t.times[0], 0.0);
        assert_eq!(t.times.last(), m.times.last());
        assert_eq!(t.poses.len(), 14 * t.len());
        assert_eq!(t.feet.len(), 6 * t.len());
        assert_eq!(*t.poses.last().unwrap(), 10_000.0);
        assert!(t.times.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(motion(50).thinned(100), motion(50));
    }

    #[test]
    fn samples_are_rounded_to_ten_micrometres() {
        let m = motion(4);
        assert_eq!(m.feet[0], 0.12346);
    }

    #[test]
    fn phases_become_spans_that_meet() {
        let spans = motion(10).phase_spans();
        assert_eq!(spans.len(), 2, "{spans:?}");
        assert_eq!((spans[0].0, spans[0].1.as_str()), (1, "lift-off"));
        assert_eq!((spans[1].0, spans[1].1.as_str()), (2, "approach"));
        assert_eq!(spans[0].3, spans[1].2, "they meet");
    }

    #[test]
    fn no_name_can_close_the_script_it_sits_in() {
        let r = Replay3d {
            geometry: Geometry {
                bodies: vec!["</script><b>".into()],
                body_ids: vec![1],
                shapes: vec![],
                meshes: vec![],
            },
            sockets: vec![],
            route: vec!["a&b".into()],
            motion: Motion::default(),
            planned: vec![],
            events: vec![],
        };
        let json = r.to_json();
        assert!(!json.contains('<') && !json.contains('&'), "{json}");
        let back: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(back["geometry"]["bodies"][0], "</script><b>");
    }
}
