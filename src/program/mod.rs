//! Robot programs and the energy-optimal timing of a robotic cell (docs/program-format.md).
//!
//! A [`Program`] is what a cell planner writes: per robot of the cell, a start pose and a
//! cyclic list of moves (with payload changes) and dwells, precedence constraints between the
//! robots (interlocks), and optionally the cycle time the line imposes. The pipeline:
//!
//! - [`schema`]: the file format as tables (fields, kinds, units, defaults), which report
//!   every unknown and missing field and are checked against docs/program-format.md;
//! - [`parse`]: program file to [`Program`] (every error located: file, line, column, key
//!   path, what would be valid), robots resolved by shipped name or path;
//! - [`cell`]: the cell's energy at a given timing ([`Cell::evaluate`]): each move's energy
//!   from [`crate::energy::EnergyEvaluator`] (the same numbers as `robot-energy energy`),
//!   each move's shortest feasible duration (bisection on feasibility), holding power while a
//!   robot waits or dwells, every cabinet's auxiliary power over the cycle;
//! - [`optimize`]: the fastest timing, the energy-optimal timing at a cycle time (a linear
//!   program over tangent cuts of each move's energy-duration function, solved by Clarabel,
//!   with an optimality-gap certificate) and the Pareto front of cycle time against energy.
//!
//! Everything works on any [`crate::RobotDynamics`]: [`Cell::new`] takes one model per robot
//! of the program ([`Program::models`] gives the shipped generated code or the numeric model).

pub mod cell;
pub mod optimize;
pub mod parse;
pub mod schema;
pub mod study;
pub mod yaml;

pub use cell::{Cell, CellError, CellReport, MoveReport, Timing};
pub use optimize::{Certificate, Optimized, ParetoPoint};
pub use parse::{load, load_str};

use crate::energy::Regen;
use crate::trajectory::Profile;
use robot_spec::Robot;

/// Most robots in one cell.
pub const MAX_ROBOTS: usize = 16;
/// Most entries (moves and dwells) in one robot's program.
pub const MAX_ENTRIES: usize = 256;
/// Most via poses of one move.
pub const MAX_VIA: usize = 32;
/// Most precedence constraints.
pub const MAX_SYNC: usize = 1024;
/// Longest cycle time, fixed move duration or dwell, s.
pub const MAX_TIME_S: f64 = 1.0e4;
/// Heaviest payload, kg.
pub const MAX_PAYLOAD_KG: f64 = 1.0e4;

/// A robot program for a cell.
#[derive(Clone, Debug)]
pub struct Program {
    /// The file it was read from, as named in messages.
    pub file: String,
    /// The cycle time the line imposes, s; `None`: evaluate the fastest timing only.
    pub cycle_time: Option<f64>,
    /// Regeneration policy of every robot's drives.
    pub regen: Regen,
    /// The robots, in file order.
    pub robots: Vec<RobotProgram>,
    /// Precedence constraints between entries.
    pub sync: Vec<Precedence>,
}

/// One robot of the cell and its program.
#[derive(Clone, Debug)]
pub struct RobotProgram {
    /// Its name in the cell (a key of `robots`).
    pub name: String,
    /// Its description.
    pub robot: Robot,
    /// The shipped robot, when named by its shipped name (its generated code is used).
    pub shipped: Option<&'static robot_generated::Shipped>,
    /// Where the description came from (shipped name or path).
    pub source: String,
    /// Start pose, rad; the program returns to it at the end of every cycle.
    pub start: Vec<f64>,
    /// The program, repeated every cycle.
    pub entries: Vec<Entry>,
}

/// One entry of a robot's program.
#[derive(Clone, Debug, PartialEq)]
pub enum Entry {
    /// A motion to a pose.
    Move(Move),
    /// Standing still at the current pose, s.
    Dwell(f64),
}

/// A motion from the robot's current pose to `to`, through `via`.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// Goal pose, rad.
    pub to: Vec<f64>,
    /// Poses passed through (stopping at each), rad.
    pub via: Vec<Vec<f64>>,
    /// Profile of every segment (with its acceleration fraction; 0.25 when it is optimised).
    pub profile: Profile,
    /// `accel_fraction: optimize`: the fraction is chosen with the duration (trapezoid and
    /// S-curve only).
    pub optimize_accel: bool,
    /// A fixed duration, s; `None`: the timing chooses it.
    pub duration: Option<f64>,
    /// The payload mass from the end of this move on, kg; `None`: unchanged.
    pub payload_mass: Option<f64>,
}

/// `before` starts no earlier than `after` ends (within one cycle).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Precedence {
    /// (robot index, entry index) that must end first.
    pub after: (usize, usize),
    /// (robot index, entry index) that starts after it.
    pub before: (usize, usize),
}

/// A model per robot of a program.
pub enum ModelHandle {
    /// A shipped robot's generated code.
    Generated(&'static (dyn crate::RobotDynamics + Sync)),
    /// The numeric reference model of a description given by path.
    Numeric(Box<robot_spec::numeric::NumericModel>),
}

impl ModelHandle {
    /// The model.
    pub fn get(&self) -> &(dyn crate::RobotDynamics + Sync) {
        match self {
            ModelHandle::Generated(m) => *m,
            ModelHandle::Numeric(m) => m.as_ref(),
        }
    }

    /// `generated` or `numeric`.
    pub fn kind(&self) -> &'static str {
        match self {
            ModelHandle::Generated(_) => "generated",
            ModelHandle::Numeric(_) => "numeric",
        }
    }
}

impl Program {
    /// One model per robot: the generated code of a shipped robot, the numeric reference
    /// model of a description given by path (as the `energy` command chooses).
    pub fn models(&self) -> Vec<ModelHandle> {
        self.robots
            .iter()
            .map(|r| match r.shipped {
                Some(s) => ModelHandle::Generated(s.model),
                None => ModelHandle::Numeric(Box::new(robot_spec::numeric::NumericModel::new(
                    r.robot.clone(),
                ))),
            })
            .collect()
    }

    /// `robot.index` for an entry, as the file writes it.
    pub fn entry_name(&self, (r, e): (usize, usize)) -> String {
        format!("{}.{e}", self.robots[r].name)
    }
}

impl RobotProgram {
    /// The pose before entry `e` (the start pose, or where the previous move ended).
    pub fn pose_before(&self, e: usize) -> &[f64] {
        self.entries[..e]
            .iter()
            .rev()
            .find_map(|x| match x {
                Entry::Move(m) => Some(m.to.as_slice()),
                Entry::Dwell(_) => None,
            })
            .unwrap_or(&self.start)
    }

    /// The payload mass carried during entry `e`: the one set by the latest earlier move that
    /// sets one, or, since the program repeats, by the last such move of the list; `None`
    /// when no move sets one (the description's payload).
    pub fn payload_during(&self, e: usize) -> Option<f64> {
        let set = |x: &Entry| match x {
            Entry::Move(m) => m.payload_mass,
            Entry::Dwell(_) => None,
        };
        self.entries[..e]
            .iter()
            .rev()
            .find_map(set)
            .or_else(|| self.entries.iter().rev().find_map(set))
    }

    /// The payload mass after entry `e` (what a wait after it holds).
    pub fn payload_after(&self, e: usize) -> Option<f64> {
        self.payload_during(e + 1)
    }
}
