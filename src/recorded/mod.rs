//! Recorded motions: joint positions over time from a controller log, optionally with
//! speeds, accelerations and measured torques, currents or electrical power
//! (docs/recorded-format.md).
//!
//! [`load`] reads and checks a CSV log (module `csv`), fills the speeds and accelerations the log
//! lacks with a smoothing differentiator ([`smooth`]), and gives a [`RecordedMotion`];
//! [`energy::evaluate`] computes its energy with the same drive and loss model as the
//! evaluator of planned motions ([`crate::drive`]) and compares it with the measured columns.

mod csv;
pub mod energy;
pub mod smooth;
pub mod synthetic;

use std::path::Path;

/// Largest log file read, bytes (1 GiB: about ten million rows of a six-axis log).
pub const MAX_RECORDED_BYTES: u64 = 1 << 30;

/// Most samples (rows) of one log, by default (raise with `--max-samples`).
pub const MAX_RECORDED_SAMPLES: usize = 2_000_000;

/// Why a log could not be read: the file, the line (1-based) and column when there is one,
/// and what would be valid.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedError {
    /// The file as given.
    pub file: String,
    /// 1-based line, when the error is at one.
    pub line: Option<usize>,
    /// The column's name, when the error is in one.
    pub column: Option<String>,
    /// What is wrong and what would be valid.
    pub message: String,
}

impl core::fmt::Display for RecordedError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "error: {}", crate::text::escape(&self.file))?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        if let Some(c) = &self.column {
            write!(f, ": column `{}`", c.escape_debug())?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for RecordedError {}

/// A log as read: every column the robot's joints and the measurements name, per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Recorded {
    /// Where it came from (the path as given), for messages.
    pub source: String,
    /// Sample times, s, strictly increasing.
    pub t: Vec<f64>,
    /// Joint positions per joint, rad.
    pub q: Vec<Vec<f64>>,
    /// Joint speeds the log gives, per joint, rad/s.
    pub qd_given: Vec<Option<Vec<f64>>>,
    /// Joint accelerations the log gives, per joint, rad/s^2.
    pub qdd_given: Vec<Option<Vec<f64>>>,
    /// Measured joint torques (at the output: rigid-body torque plus joint friction), N m.
    pub tau: Vec<Option<Vec<f64>>>,
    /// Measured q-axis currents, A.
    pub iq: Vec<Option<Vec<f64>>>,
    /// Measured electrical power of the arm or cabinet, W.
    pub power_w: Option<Vec<f64>>,
    /// Columns that hold nothing this tool reads, in file order.
    pub ignored: Vec<String>,
}

/// Where a joint's speed or acceleration came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Derivative {
    /// The log's own column.
    Given,
    /// The smoothing differentiator ([`smooth`]) of the positions.
    FromPositions,
    /// The smoothing differentiator of the log's speeds.
    FromSpeeds,
}

impl Derivative {
    /// `given`, `from_positions` or `from_speeds`, as the JSON output spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Derivative::Given => "given",
            Derivative::FromPositions => "from_positions",
            Derivative::FromSpeeds => "from_speeds",
        }
    }
}

/// How a log is read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedOptions {
    /// Window of the smoothing differentiator, samples (odd, see [`smooth::check_window`]).
    pub window: usize,
    /// Most samples accepted.
    pub max_samples: usize,
}

impl Default for RecordedOptions {
    fn default() -> Self {
        RecordedOptions {
            window: smooth::DEFAULT_WINDOW,
            max_samples: MAX_RECORDED_SAMPLES,
        }
    }
}

/// A recorded motion with speeds and accelerations at every sample.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedMotion {
    /// The log.
    pub log: Recorded,
    /// Joint speeds per joint, rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations per joint, rad/s^2.
    pub qdd: Vec<Vec<f64>>,
    /// Where each joint's speed came from.
    pub qd_source: Vec<Derivative>,
    /// Where each joint's acceleration came from.
    pub qdd_source: Vec<Derivative>,
    /// The differentiator's window, samples.
    pub window: usize,
}

impl RecordedMotion {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.log.t.len()
    }

    /// True when there are no samples (never, for a loaded log).
    pub fn is_empty(&self) -> bool {
        self.log.t.is_empty()
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.log.q.len()
    }

    /// The state at sample `k` into `q`, `qd`, `qdd` (each of length [`Self::dof`]).
    pub fn state(&self, k: usize, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for j in 0..self.dof() {
            q[j] = self.log.q[j][k];
            qd[j] = self.qd[j][k];
            qdd[j] = self.qdd[j][k];
        }
    }

    /// Duration from the first to the last sample, s.
    pub fn duration(&self) -> f64 {
        match (self.log.t.first(), self.log.t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }
}

/// Reads the log `path` for a robot whose joints are named `joints`.
pub fn load(
    path: &Path,
    joints: &[String],
    opts: &RecordedOptions,
) -> Result<RecordedMotion, RecordedError> {
    let shown = path.display().to_string();
    let fail = |message: String| RecordedError {
        file: shown.clone(),
        line: None,
        column: None,
        message,
    };
    crate::caps::check_input_file(path, "recorded log", MAX_RECORDED_BYTES, None)
        .map_err(|e| fail(e))?;
    let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read the file: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        fail(format!(
            "the file is not UTF-8 text (invalid byte at offset {}); give a CSV text file",
            e.utf8_error().valid_up_to()
        ))
    })?;
    parse_str(&text, &shown, joints, opts)
}

/// Reads the log text `text` (named `source` in messages) for a robot whose joints are named
/// `joints`.
pub fn parse_str(
    text: &str,
    source: &str,
    joints: &[String],
    opts: &RecordedOptions,
) -> Result<RecordedMotion, RecordedError> {
    let fail = |message: String| RecordedError {
        file: source.to_owned(),
        line: None,
        column: None,
        message,
    };
    smooth::check_window(opts.window).map_err(fail)?;
    let log = csv::parse(text, source, joints, opts.max_samples)?;
    let n = joints.len();
    let samples = log.t.len();
    let needs_fit = (0..n).any(|j| log.qd_given[j].is_none() || log.qdd_given[j].is_none());
    let least = if needs_fit { opts.window } else { 2 };
    if samples < least {
        let why = if needs_fit {
            format!(
                "the smoothing differentiator's window is {} samples (give fewer with \
                 --window, or speed and acceleration columns)",
                opts.window
            )
        } else {
            "the energy integral needs two".into()
        };
        return Err(fail(format!(
            "{samples} samples, too few: at least {least} are needed, since {why}"
        )));
    }
    // One pass of the differentiator over every series that needs it (the weights depend
    // on the sample times only).
    let qs: Vec<&[f64]> = log.q.iter().map(Vec::as_slice).collect();
    let (pos_d1, pos_d2) = if needs_fit {
        smooth::differentiate(&log.t, &qs, opts.window)
    } else {
        (Vec::new(), Vec::new())
    };
    let speeds: Vec<&[f64]> = log.qd_given.iter().flatten().map(Vec::as_slice).collect();
    let speed_fit = if (0..n).any(|j| log.qd_given[j].is_some() && log.qdd_given[j].is_none()) {
        smooth::differentiate(&log.t, &speeds, opts.window).0
    } else {
        Vec::new()
    };
    let mut qd = Vec::with_capacity(n);
    let mut qdd = Vec::with_capacity(n);
    let mut qd_source = Vec::with_capacity(n);
    let mut qdd_source = Vec::with_capacity(n);
    let mut speed_index = 0;
    for j in 0..n {
        match &log.qd_given[j] {
            Some(v) => {
                qd.push(v.clone());
                qd_source.push(Derivative::Given);
            }
            None => {
                qd.push(pos_d1[j].clone());
                qd_source.push(Derivative::FromPositions);
            }
        }
        match (&log.qdd_given[j], &log.qd_given[j]) {
            (Some(a), _) => {
                qdd.push(a.clone());
                qdd_source.push(Derivative::Given);
            }
            (None, Some(_)) => {
                qdd.push(speed_fit[speed_index].clone());
                qdd_source.push(Derivative::FromSpeeds);
            }
            (None, None) => {
                qdd.push(pos_d2[j].clone());
                qdd_source.push(Derivative::FromPositions);
            }
        }
        if log.qd_given[j].is_some() {
            speed_index += 1;
        }
    }
    Ok(RecordedMotion {
        log,
        qd,
        qdd,
        qd_source,
        qdd_source,
        window: opts.window,
    })
}

/// The joint names of `model`, in order (`j1`, `j2`, .. for joints without a name).
pub fn joint_names<M: robot_core::RobotDynamics + ?Sized>(model: &M) -> Vec<String> {
    (0..model.dof())
        .map(|i| {
            model
                .joint_name(i)
                .map_or_else(|| format!("j{}", i + 1), str::to_owned)
        })
        .collect()
}
