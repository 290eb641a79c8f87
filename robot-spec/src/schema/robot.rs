//! The robot description format (`docs/robot-format.md`), one table per mapping.
//!
//! The serde structs of [`crate::parse`] read the same fields; tests check that both list the
//! same fields in the same order with the same required ones, and that the document's tables
//! give the same names, required fields, units and defaults.

use super::{Kind, Required, Table, field};

use Kind::{Choice, List, Map, Name, NamedLists, NamedMaps, Number, Numbers, Range};
use Required::{If, No, Yes};

/// The document: one robot.
pub static ROBOT: Table = Table {
    what: "a robot description",
    many: "robot descriptions",
    fields: &[
        field(
            "name",
            Name,
            "",
            Yes,
            None,
            "the robot's name, a snake_case identifier such as `kr5_arc`",
        ),
        field(
            "dh_convention",
            Choice(&["standard", "modified"]),
            "",
            If("no `urdf` is given"),
            None,
            "`standard` or `modified` (which DH table the joints use)",
        ),
        field(
            "gravity",
            Numbers(3),
            "m/s^2",
            No,
            Some("[0, 0, -9.81]"),
            "the gravity vector `[x, y, z]` in m/s^2, base frame",
        ),
        field(
            "joints",
            List(&JOINT),
            "",
            If("no `urdf` is given"),
            None,
            "the list of joints, base to tool",
        ),
        field(
            "urdf",
            Name,
            "",
            No,
            None,
            "the path of a URDF file (relative to this file) giving the arm instead of `joints`",
        ),
        field(
            "tip",
            Name,
            "",
            No,
            None,
            "the URDF link that ends the chain (the tool flange)",
        ),
        field(
            "off_chain",
            Choice(&["refuse", "merge"]),
            "",
            No,
            Some("refuse"),
            "`refuse` or `merge`: URDF links behind movable joints off the chain",
        ),
        field(
            "drives",
            NamedMaps {
                key: "joint",
                table: &DRIVE,
            },
            "",
            No,
            None,
            "for a URDF arm: a mapping from joint name to that joint's drive",
        ),
        field(
            "friction",
            NamedMaps {
                key: "joint",
                table: &FRICTION,
            },
            "",
            No,
            None,
            "for a URDF arm: a mapping from joint name to that joint's friction",
        ),
        field(
            "qdd_max",
            Kind::Other("a mapping from joint name to a number"),
            "",
            No,
            None,
            "for a URDF arm: a mapping from joint name to that joint's acceleration limit \
             (rad/s^2, m/s^2 for a prismatic joint)",
        ),
        field(
            "cabinet",
            Map(&CABINET),
            "",
            No,
            None,
            "the controller cabinet feeding the drives",
        ),
        field(
            "payload",
            Map(&PAYLOAD),
            "",
            No,
            None,
            "the payload on the last frame: `mass`, `com`, `inertia`",
        ),
        field(
            "tcp",
            Numbers(3),
            "m",
            No,
            Some("[0, 0, 0]"),
            "the tool centre point `[x, y, z]` in m, in the last frame",
        ),
        field(
            "poses",
            NamedLists {
                key: "pose",
                per: "joint",
            },
            "rad",
            No,
            None,
            "named poses: a mapping from pose name to one value per joint in rad",
        ),
    ],
};

/// One joint.
pub static JOINT: Table = Table {
    what: "a joint",
    many: "joints",
    fields: &[
        field("name", Name, "", Yes, None, "the joint's name, e.g. `a1`"),
        field("a", Number, "m", Yes, None, "DH link length in m"),
        field(
            "alpha",
            Number,
            "rad",
            Yes,
            None,
            "DH link twist in rad (or `deg(...)`)",
        ),
        field("d", Number, "m", Yes, None, "DH link offset in m"),
        field(
            "theta_offset",
            Number,
            "rad",
            No,
            Some("0"),
            "the joint angle offset in rad (`theta = q + theta_offset`)",
        ),
        field(
            "q_limits",
            Range,
            "rad",
            No,
            None,
            "the joint position limits `[min, max]` in rad",
        ),
        field(
            "qd_max",
            Number,
            "rad/s",
            No,
            None,
            "the joint speed limit in rad/s",
        ),
        field(
            "qdd_max",
            Number,
            "rad/s^2",
            No,
            None,
            "the joint acceleration limit in rad/s^2",
        ),
        field(
            "link",
            Map(&LINK),
            "",
            Yes,
            None,
            "the link's `mass`, `com` and `inertia`",
        ),
        field(
            "drive",
            Map(&DRIVE),
            "",
            No,
            None,
            "the joint's gear and motor (without it the joint is an ideal torque source)",
        ),
        field(
            "friction",
            Map(&FRICTION),
            "",
            No,
            None,
            "joint-side friction `{coulomb, viscous}`",
        ),
    ],
};

/// Joint-side friction.
pub static FRICTION: Table = Table {
    what: "joint friction",
    many: "joint frictions",
    fields: &[
        field(
            "coulomb",
            Number,
            "N m",
            No,
            Some("0"),
            "the joint-side Coulomb friction in N m",
        ),
        field(
            "viscous",
            Number,
            "N m s/rad",
            No,
            Some("0"),
            "the joint-side viscous friction in N m s/rad",
        ),
    ],
};

/// A link's rigid body.
pub static LINK: Table = Table {
    what: "a link",
    many: "links",
    fields: &[
        field("mass", Number, "kg", Yes, None, "the mass in kg"),
        field(
            "com",
            Numbers(3),
            "m",
            Yes,
            None,
            "the centre of mass `[x, y, z]` in m, in the link frame",
        ),
        field(
            "inertia",
            Map(&INERTIA),
            "",
            Yes,
            None,
            "`{xx, yy, zz, xy, xz, yz}` in kg m^2, about the centre of mass",
        ),
    ],
};

const ENTRY: &str = "an inertia tensor entry in kg m^2";

/// An inertia tensor about the centre of mass.
pub static INERTIA: Table = Table {
    what: "an inertia tensor",
    many: "inertia tensors",
    fields: &[
        field("xx", Number, "kg m^2", Yes, None, ENTRY),
        field("yy", Number, "kg m^2", Yes, None, ENTRY),
        field("zz", Number, "kg m^2", Yes, None, ENTRY),
        field("xy", Number, "kg m^2", Yes, None, ENTRY),
        field("xz", Number, "kg m^2", Yes, None, ENTRY),
        field("yz", Number, "kg m^2", Yes, None, ENTRY),
    ],
};

/// A joint's drive: gear, motor, inverter.
pub static DRIVE: Table = Table {
    what: "a drive",
    many: "drives",
    fields: &[
        field(
            "gear_ratio",
            Number,
            "",
            If("the joint is revolute"),
            None,
            "motor revolutions per joint revolution (non-zero)",
        ),
        field(
            "lead",
            Number,
            "m",
            If("the joint is prismatic"),
            None,
            "the travel per motor revolution in m (non-zero; a ball screw's lead, a rack \
             pinion's pitch circumference), any gearbox included",
        ),
        field(
            "gear_efficiency",
            Number,
            "",
            No,
            Some("1"),
            "the gear efficiency in (0, 1] when the motor drives the load",
        ),
        field(
            "gear_efficiency_backward",
            Number,
            "",
            No,
            Some("gear_efficiency"),
            "the gear efficiency in (0, 1] when the load drives the motor",
        ),
        field("motor", Map(&MOTOR), "", Yes, None, "the PMSM constants"),
        field(
            "inverter",
            Map(&INVERTER),
            "",
            No,
            Some("none (loss-free)"),
            "the inverter's loss data",
        ),
    ],
};

/// A permanent-magnet synchronous motor.
pub static MOTOR: Table = Table {
    what: "a motor",
    many: "motors",
    fields: &[
        field(
            "pole_pairs",
            Number,
            "",
            Yes,
            None,
            "the number of pole pairs (a positive integer)",
        ),
        field(
            "rs",
            Number,
            "ohm",
            Yes,
            None,
            "the phase resistance in ohm",
        ),
        field("ld", Number, "H", Yes, None, "the d-axis inductance in H"),
        field("lq", Number, "H", Yes, None, "the q-axis inductance in H"),
        field(
            "psi_m",
            Number,
            "Wb",
            Yes,
            None,
            "the permanent-magnet flux linkage in Wb",
        ),
        field(
            "j",
            Number,
            "kg m^2",
            Yes,
            None,
            "the rotor inertia in kg m^2",
        ),
        field(
            "b",
            Number,
            "N m s/rad",
            Yes,
            None,
            "the viscous friction at the motor shaft in N m s/rad",
        ),
        field(
            "tau_c",
            Number,
            "N m",
            No,
            Some("0"),
            "the Coulomb friction at the motor shaft in N m",
        ),
        field(
            "i_max",
            Number,
            "A",
            No,
            None,
            "the peak phase current in A",
        ),
        field(
            "speed_max",
            Number,
            "rad/s",
            No,
            None,
            "the rotor speed limit in rad/s",
        ),
        field(
            "winding_temperature",
            Number,
            "C",
            No,
            Some("20"),
            "the winding's temperature in C (`rs` is given at 20 C)",
        ),
        field(
            "copper_coefficient",
            Number,
            "1/K",
            No,
            Some("0.00393"),
            "the temperature coefficient of the winding resistance in 1/K",
        ),
    ],
};

/// A drive's inverter.
pub static INVERTER: Table = Table {
    what: "an inverter",
    many: "inverters",
    fields: &[
        field(
            "v_threshold",
            Number,
            "V",
            Yes,
            None,
            "the threshold voltage of a conducting inverter device in V",
        ),
        field(
            "r_on",
            Number,
            "ohm",
            Yes,
            None,
            "the on-state resistance of a conducting inverter device in ohm",
        ),
        field(
            "switching_energy",
            Number,
            "J/A",
            No,
            Some("0"),
            "the switching energy per ampere switched in J/A",
        ),
        field(
            "switching_frequency",
            Number,
            "Hz",
            If("`switching_energy` > 0"),
            None,
            "the PWM switching frequency in Hz",
        ),
    ],
};

/// The controller cabinet.
pub static CABINET: Table = Table {
    what: "a cabinet",
    many: "cabinets",
    fields: &[
        field("dc_bus", Number, "V", No, None, "the DC bus voltage in V"),
        field(
            "auxiliary_power",
            Number,
            "W",
            No,
            Some("0"),
            "the constant power of controller and electronics in W",
        ),
        field(
            "dc_link",
            Choice(&["shared", "per_drive"]),
            "",
            No,
            Some("shared"),
            "`shared` (one DC link) or `per_drive` (a link and brake chopper per drive)",
        ),
        field(
            "supply_efficiency",
            Number,
            "",
            No,
            Some("1"),
            "the supply efficiency in (0, 1] between grid and DC link",
        ),
    ],
};

/// The payload on the last frame.
pub static PAYLOAD: Table = Table {
    what: "a payload",
    many: "payloads",
    fields: &[
        field("mass", Number, "kg", Yes, None, "the payload mass in kg"),
        field(
            "com",
            Numbers(3),
            "m",
            No,
            Some("[0, 0, 0]"),
            "the payload's centre of mass `[x, y, z]` in m, in the last frame",
        ),
        field(
            "inertia",
            Map(&INERTIA),
            "",
            No,
            Some("zero"),
            "the payload's inertia `{xx, yy, zz, xy, xz, yz}` in kg m^2, about its centre of mass",
        ),
    ],
};
