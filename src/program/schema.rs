//! The program file format (`docs/program-format.md`), one table per mapping, with the robot
//! format's machinery ([`robot_spec::schema`]).
//!
//! The tables drive the walk that reports every unknown and missing field of a program at
//! once ([`robot_spec::schema::field_errors`]), the "expected ..." text of a wrongly typed
//! value, the help of a missing field and the unit in range messages; [`super::parse`] checks
//! what the tables cannot say (poses against the robot, ranges, the cyclic-program and
//! interlock checks). `tests/program_format_doc.rs` checks the document against them.

use robot_spec::schema::{Kind, Required, Table, field};

use Kind::{Choice, List, NamedMaps, Number, Other};
use Required::{If, No, Yes};

/// The velocity profiles a move may use.
pub const PROFILES: &[&str] = &["trapezoid", "scurve", "quintic"];

/// What a pose is, for messages.
const POSE: &str = "a pose: a pose name of the robot, or a list of one angle per joint";

/// The document: a cell.
pub static PROGRAM: Table = Table {
    what: "a program",
    many: "programs",
    fields: &[
        field(
            "cycle_time",
            Number,
            "s",
            No,
            None,
            "the cycle time the line imposes, s (without it only the fastest timing is evaluated)",
        ),
        field(
            "regen",
            Other("`net`, `none`, or an efficiency in [0, 1]"),
            "",
            No,
            Some("net"),
            "the regeneration policy: `net`, `none`, or an efficiency in [0, 1]",
        ),
        field(
            "robots",
            NamedMaps {
                key: "robot",
                table: &ROBOT_PROGRAM,
            },
            "",
            Yes,
            None,
            "a mapping from each robot's name in the cell to its program",
        ),
        field(
            "sync",
            List(&SYNC),
            "",
            No,
            None,
            "the interlocks: a list of `{after: robot.index, before: robot.index}`",
        ),
    ],
};

/// One robot's program (a value of `robots`).
pub static ROBOT_PROGRAM: Table = Table {
    what: "a robot's program",
    many: "robot programs",
    fields: &[
        field(
            "robot",
            Other("a robot name or path"),
            "",
            Yes,
            None,
            "a shipped robot's name (e.g. `kr5_arc`) or a path to a description, relative to \
             the program file",
        ),
        field(
            "start",
            Other(POSE),
            "rad",
            Yes,
            None,
            "the start pose: a pose name or one angle per joint",
        ),
        field(
            "moves",
            List(&ENTRY),
            "",
            Yes,
            None,
            "the list of moves and dwells, repeated every cycle",
        ),
    ],
};

/// An entry of `moves`: a move (`to`, ...) or a dwell (`dwell` alone).
pub static ENTRY: Table = Table {
    what: "a move or dwell",
    many: "moves and dwells",
    fields: &[
        field(
            "to",
            Other(POSE),
            "rad",
            If("no `dwell` is given"),
            None,
            "the pose the move ends at: a pose name or one angle per joint",
        ),
        field(
            "via",
            Other("a list of poses, each a pose name or one angle per joint"),
            "rad",
            No,
            None,
            "the poses the move passes through, stopping at each",
        ),
        field(
            "profile",
            Choice(PROFILES),
            "",
            No,
            Some("trapezoid"),
            "the velocity profile: `trapezoid`, `scurve` or `quintic`",
        ),
        field(
            "accel_fraction",
            Other("a number in (0, 0.5], or `optimize`"),
            "",
            No,
            Some("0.25"),
            "the share of the duration spent accelerating (trapezoid, scurve)",
        ),
        field(
            "jerk_fraction",
            Number,
            "",
            No,
            Some("0.25"),
            "the share of each acceleration phase spent changing the acceleration (scurve)",
        ),
        field(
            "duration",
            Number,
            "s",
            No,
            None,
            "a fixed duration of the move, s (without it the timing chooses it)",
        ),
        field(
            "payload_mass",
            Number,
            "kg",
            No,
            None,
            "the payload mass from the end of this move on, kg",
        ),
        field(
            "dwell",
            Number,
            "s",
            No,
            None,
            "a dwell instead of a move: standing still this long, s",
        ),
    ],
};

/// An interlock (an item of `sync`).
pub static SYNC: Table = Table {
    what: "an interlock",
    many: "interlocks",
    fields: &[
        field(
            "after",
            Other("`robot.index`"),
            "",
            Yes,
            None,
            "`robot.index`, the entry (of that robot's `moves`, from 0) that must end first",
        ),
        field(
            "before",
            Other("`robot.index`"),
            "",
            Yes,
            None,
            "`robot.index`, the entry (of that robot's `moves`, from 0) that starts after it",
        ),
    ],
};

#[cfg(test)]
mod tests {
    use super::*;
    use robot_spec::schema::{expected_at, field_at, missing_help, tables};

    #[test]
    fn paths_find_fields_units_and_expected_text() {
        assert_eq!(tables(&PROGRAM).len(), 4);
        assert_eq!(
            field_at(&PROGRAM, "robots.loader.moves[3].duration").map(|f| f.unit),
            Some("s")
        );
        assert_eq!(
            field_at(&PROGRAM, "robots.a.moves[0].payload_mass").map(|f| f.unit),
            Some("kg")
        );
        assert_eq!(
            expected_at(&PROGRAM, "robots.a.moves[0].profile").as_deref(),
            Some("`trapezoid` or `scurve` or `quintic`")
        );
        assert_eq!(
            expected_at(&PROGRAM, "sync[2].after").as_deref(),
            Some("`robot.index`")
        );
        assert_eq!(
            missing_help(&PROGRAM, Some(&ROBOT_PROGRAM), "moves"),
            "add `moves`: the list of moves and dwells, repeated every cycle"
        );
    }
}
