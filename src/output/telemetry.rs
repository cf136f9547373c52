//! `telemetry.csv`: one row per telemetry period — time, the step under way and its phase, each
//! joint's measured and commanded angle, its rate and its servo's torque (columns named after
//! the model's joints), which feet are latched, both feet's positions, each held latch's load,
//! the unexpected contacts (count, deepest) and the clearance; with camera sensing also
//! the latest look's estimate error against the truth and its reprojection error (empty before
//! the first look and after a lost tag). Written with the `csv` crate (quoting, if a joint's
//! name needs it).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::error::OutputError;

/// One row.
#[derive(Debug, Clone, PartialEq)]
pub struct TelemetryRow<'a> {
    /// Simulated time, s.
    pub time_s: f64,
    /// The step under way (0 before the first).
    pub step: usize,
    /// What the arm is doing: `rest`, `lift-off`, `transfer`, `look`, `approach`, `settle`,
    /// `back-off`, `hold`.
    pub phase: &'a str,
    /// Measured joint angles, rad, model order.
    pub q: &'a [f64],
    /// Commanded joint angles, rad.
    pub q_cmd: &'a [f64],
    /// Joint rates, rad/s.
    pub qd: &'a [f64],
    /// The servos' torques on the joints, N·m.
    pub tau: &'a [f64],
    /// `a`, `b`, `a+b` or `none`.
    pub latched: &'a str,
    /// Foot A's latch origin, world, m.
    pub foot_a: [f64; 3],
    /// Foot B's latch origin, world, m.
    pub foot_b: [f64; 3],
    /// Each foot's latch load (force N, torque N·m) while its weld is active.
    pub latch_loads: [Option<(f64, f64)>; 2],
    /// Unexpected contacts in the last physics step and the deepest one's penetration, m.
    pub contacts: (usize, f64),
    /// Clearance to the station and between the arm's links, m (capped at the watch's reach),
    /// while a foot is the base.
    pub clearance: Option<(f64, f64)>,
    /// The latest look's estimate error (mm, deg) and reprojection error (px), with camera
    /// sensing; `None` before the first look and after a lost tag.
    pub sighting: Option<[f64; 3]>,
}

/// Writes telemetry rows.
pub struct TelemetryWriter {
    csv: csv::Writer<BufWriter<File>>,
    path: PathBuf,
    field: String,
    /// Whether the rows have the camera's columns.
    sensing: bool,
}

fn fail(path: &Path) -> impl Fn(csv::Error) -> OutputError + '_ {
    move |e| OutputError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl TelemetryWriter {
    /// Creates `path` and writes the header for joints `names`, with the camera's columns when
    /// `sensing`.
    pub fn create(path: &Path, names: &[String], sensing: bool) -> Result<Self, OutputError> {
        let file = File::create(path).map_err(super::error::io_at(path))?;
        let mut csv = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(BufWriter::new(file));
        let mut header = vec!["time_s".to_string(), "step".into(), "phase".into()];
        for kind in ["q", "q_cmd", "qd", "tau"] {
            header.extend(names.iter().map(|n| format!("{kind}_{n}")));
        }
        header.push("latched".into());
        for f in ["a", "b"] {
            header.extend(["x", "y", "z"].iter().map(|c| format!("foot_{f}_{c}")));
        }
        for f in ["a", "b"] {
            header.extend([format!("latch_{f}_force_n"), format!("latch_{f}_torque_nm")]);
        }
        header.extend(
            [
                "contacts",
                "deepest_contact_mm",
                "clearance_mm",
                "self_clearance_mm",
            ]
            .map(String::from),
        );
        if sensing {
            header.extend(["seen_error_mm", "seen_error_deg", "reprojection_px"].map(String::from));
        }
        csv.write_record(&header).map_err(fail(path))?;
        Ok(Self {
            csv,
            path: path.to_path_buf(),
            field: String::new(),
            sensing,
        })
    }

    fn number(&mut self, v: f64, decimals: usize) -> Result<(), OutputError> {
        use std::fmt::Write;
        self.field.clear();
        let _ = write!(self.field, "{v:.decimals$}");
        self.csv.write_field(&self.field).map_err(fail(&self.path))
    }

    /// A number, or an empty field for `None`.
    fn maybe(&mut self, v: Option<f64>, decimals: usize) -> Result<(), OutputError> {
        match v {
            Some(v) => self.number(v, decimals),
            None => self.csv.write_field("").map_err(fail(&self.path)),
        }
    }

    /// Writes one row.
    pub fn row(&mut self, r: &TelemetryRow<'_>) -> Result<(), OutputError> {
        self.number(r.time_s, 4)?;
        let step = r.step.to_string();
        self.csv.write_field(&step).map_err(fail(&self.path))?;
        self.csv.write_field(r.phase).map_err(fail(&self.path))?;
        for v in r.q.iter().chain(r.q_cmd).chain(r.qd).chain(r.tau) {
            self.number(*v, 6)?;
        }
        self.csv.write_field(r.latched).map_err(fail(&self.path))?;
        for v in r.foot_a.iter().chain(&r.foot_b) {
            self.number(*v, 6)?;
        }
        for load in r.latch_loads {
            self.maybe(load.map(|l| l.0), 4)?;
            self.maybe(load.map(|l| l.1), 4)?;
        }
        let count = r.contacts.0.to_string();
        self.csv.write_field(&count).map_err(fail(&self.path))?;
        self.number(1000.0 * r.contacts.1, 3)?;
        self.maybe(r.clearance.map(|c| 1000.0 * c.0), 3)?;
        self.maybe(r.clearance.map(|c| 1000.0 * c.1), 3)?;
        if self.sensing {
            match r.sighting {
                Some(s) => {
                    for v in s {
                        self.number(v, 6)?;
                    }
                }
                None => {
                    for _ in 0..3 {
                        self.csv.write_field("").map_err(fail(&self.path))?;
                    }
                }
            }
        }
        self.csv
            .write_record(None::<&[u8]>)
            .map_err(fail(&self.path))
    }

    /// Flushes what is buffered.
    pub fn flush(&mut self) -> Result<(), OutputError> {
        self.csv.flush().map_err(super::error::io_at(&self.path))
    }
}
