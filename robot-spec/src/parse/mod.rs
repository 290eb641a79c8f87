//! YAML text to a raw, span-carrying robot description ([`RawRobot`]).
//!
//! The raw types mirror the YAML schema field for field (the field names are the file format's
//! interface) and wrap every value in [`Spanned`], so that [`crate::validate`] can point each
//! semantic error at the exact number in the file. Unknown fields are rejected here, with a
//! suggestion for the nearest valid name.
//!
//! Why serde-saphyr: `serde_yaml` is deprecated and archived upstream; serde-saphyr is
//! maintained, written without `unsafe` and without panics on bad input, keeps the line and
//! column of every value ([`Spanned`]), reports unknown fields, missing fields and duplicate
//! keys with their positions, has budgets against hostile documents, and its `robotics`
//! feature evaluates angle expressions. The file format is described in `docs/robot-format.md`.
//!
//! Parsing uses serde-saphyr with budgets (nodes, events, depth, aliases, documents, scalar
//! bytes) sized for robot descriptions, so hostile documents (alias bombs, deep nesting, huge
//! inputs) are rejected quickly, before they can take much memory or time. Numbers may be
//! written as expressions or angles in degrees: `deg(90)`, `rad(pi/2)`, `pi/4` (serde-saphyr's
//! robotics extension); they arrive here in radians.

use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};
pub use serde_saphyr::Spanned;

use crate::error::{Source, SpecError, SpecErrors};
pub(crate) use crate::schema::tree::path_in;

mod yaml_error;
use crate::schema::robot as format;

/// Largest accepted input, bytes. A robot description with the maximum number of joints is a
/// few tens of KiB; anything this large is a wrong file, rejected before parsing.
pub const MAX_INPUT_BYTES: usize = 4 * 1024 * 1024;

/// Largest accepted number of joints (the generated code is straight-line, so its size grows
/// quickly with the joint count; industrial arms have 6 or 7).
pub const MAX_JOINTS: usize = 64;

/// Budget on YAML nodes (scalars, sequences, mappings). A 64-joint robot with drives and limits
/// needs about 3000.
pub(crate) const MAX_NODES: usize = 20_000;
/// Budget on parser events; a node is one or two events.
const MAX_EVENTS: usize = 50_000;
/// Budget on nesting depth: the schema itself is five levels deep.
const MAX_DEPTH: usize = 16;
/// Budget on aliases and anchors: a description may use a few anchors for repeated motors.
const MAX_ALIASES: usize = 1_000;
/// Budget on events replayed from aliases in total (alias bombs grow exponentially).
const MAX_REPLAYED_EVENTS: usize = 20_000;

/// DH convention as written in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawConvention {
    /// `standard`.
    Standard,
    /// `modified`.
    Modified,
}

/// `off_chain` as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawOffChain {
    /// `refuse`.
    Refuse,
    /// `merge`.
    Merge,
}

/// A list of numbers, each with its position.
pub type RawVec = Spanned<Vec<Spanned<f64>>>;

/// The whole description, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    /// `name`.
    pub name: Spanned<String>,
    /// `dh_convention` (required without `urdf`, checked in validation).
    #[serde(default)]
    pub dh_convention: Option<Spanned<RawConvention>>,
    /// `gravity`, m/s^2.
    #[serde(default)]
    pub gravity: Option<RawVec>,
    /// `joints`, base to tool (required without `urdf`, checked in validation).
    #[serde(default)]
    pub joints: Option<Spanned<Vec<Spanned<RawJoint>>>>,
    /// `urdf`: the arm from a URDF file instead of `joints`.
    #[serde(default)]
    pub urdf: Option<Spanned<String>>,
    /// `tip`: the URDF link ending the chain.
    #[serde(default)]
    pub tip: Option<Spanned<String>>,
    /// `off_chain`: what to do with URDF links behind movable joints off the chain.
    #[serde(default)]
    pub off_chain: Option<Spanned<RawOffChain>>,
    /// `drives`, joint name to drive (URDF arms).
    #[serde(default)]
    pub drives: Option<Spanned<RawMap<Spanned<RawDrive>>>>,
    /// `friction`, joint name to friction (URDF arms).
    #[serde(default)]
    pub friction: Option<Spanned<RawMap<Spanned<RawFriction>>>>,
    /// `qdd_max`, joint name to acceleration limit (URDF arms: a URDF has none).
    #[serde(default)]
    pub qdd_max: Option<Spanned<RawMap<Spanned<f64>>>>,
    /// `cabinet`.
    #[serde(default)]
    pub cabinet: Option<Spanned<RawCabinet>>,
    /// `payload`.
    #[serde(default)]
    pub payload: Option<Spanned<RawPayload>>,
    /// `tcp`, m.
    #[serde(default)]
    pub tcp: Option<RawVec>,
    /// `poses`, name to joint values in rad, in file order.
    #[serde(default)]
    pub poses: Option<Spanned<RawMap<RawVec>>>,
}

/// One joint, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    /// `name`.
    pub name: Spanned<String>,
    /// `a`, m.
    pub a: Spanned<f64>,
    /// `alpha`, rad.
    pub alpha: Spanned<f64>,
    /// `d`, m.
    pub d: Spanned<f64>,
    /// `theta_offset`, rad.
    #[serde(default)]
    pub theta_offset: Option<Spanned<f64>>,
    /// `q_limits`, rad.
    #[serde(default)]
    pub q_limits: Option<RawVec>,
    /// `qd_max`, rad/s.
    #[serde(default)]
    pub qd_max: Option<Spanned<f64>>,
    /// `qdd_max`, rad/s^2.
    #[serde(default)]
    pub qdd_max: Option<Spanned<f64>>,
    /// `link`.
    pub link: Spanned<RawLink>,
    /// `drive`.
    #[serde(default)]
    pub drive: Option<Spanned<RawDrive>>,
    /// `friction`: joint-side friction.
    #[serde(default)]
    pub friction: Option<Spanned<RawFriction>>,
}

/// Joint-side friction, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFriction {
    /// `coulomb`, N m.
    #[serde(default)]
    pub coulomb: Option<Spanned<f64>>,
    /// `viscous`, N m s/rad.
    #[serde(default)]
    pub viscous: Option<Spanned<f64>>,
}

/// A link's inertial data, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLink {
    /// `mass`, kg.
    pub mass: Spanned<f64>,
    /// `com`, m.
    pub com: RawVec,
    /// `inertia`, kg m^2.
    pub inertia: Spanned<RawInertia>,
}

/// Inertia tensor entries about the centre of mass, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInertia {
    /// `xx`.
    pub xx: Spanned<f64>,
    /// `yy`.
    pub yy: Spanned<f64>,
    /// `zz`.
    pub zz: Spanned<f64>,
    /// `xy`.
    pub xy: Spanned<f64>,
    /// `xz`.
    pub xz: Spanned<f64>,
    /// `yz`.
    pub yz: Spanned<f64>,
}

/// A joint drive, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDrive {
    /// `gear_ratio` (a revolute joint's drive).
    #[serde(default)]
    pub gear_ratio: Option<Spanned<f64>>,
    /// `lead` (a prismatic joint's drive).
    #[serde(default)]
    pub lead: Option<Spanned<f64>>,
    /// `gear_efficiency`.
    #[serde(default)]
    pub gear_efficiency: Option<Spanned<f64>>,
    /// `gear_efficiency_backward`.
    #[serde(default)]
    pub gear_efficiency_backward: Option<Spanned<f64>>,
    /// `motor`.
    pub motor: Spanned<RawMotor>,
    /// `inverter`.
    #[serde(default)]
    pub inverter: Option<Spanned<RawInverter>>,
}

/// Inverter loss data, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInverter {
    /// `v_threshold`, V.
    pub v_threshold: Spanned<f64>,
    /// `r_on`, ohm.
    pub r_on: Spanned<f64>,
    /// `switching_energy`, J/A.
    #[serde(default)]
    pub switching_energy: Option<Spanned<f64>>,
    /// `switching_frequency`, Hz.
    #[serde(default)]
    pub switching_frequency: Option<Spanned<f64>>,
}

/// PMSM constants, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotor {
    /// `pole_pairs` (read as a number so that `4.5` or `-4` get a physics message, not a type
    /// error).
    pub pole_pairs: Spanned<f64>,
    /// `rs`, ohm.
    pub rs: Spanned<f64>,
    /// `ld`, H.
    pub ld: Spanned<f64>,
    /// `lq`, H.
    pub lq: Spanned<f64>,
    /// `psi_m`, Wb.
    pub psi_m: Spanned<f64>,
    /// `j`, kg m^2.
    pub j: Spanned<f64>,
    /// `b`, N m s/rad.
    pub b: Spanned<f64>,
    /// `tau_c`, N m.
    #[serde(default)]
    pub tau_c: Option<Spanned<f64>>,
    /// `i_max`, A.
    #[serde(default)]
    pub i_max: Option<Spanned<f64>>,
    /// `speed_max`, rad/s.
    #[serde(default)]
    pub speed_max: Option<Spanned<f64>>,
    /// `winding_temperature`, degrees C.
    #[serde(default)]
    pub winding_temperature: Option<Spanned<f64>>,
    /// `copper_coefficient`, 1/K.
    #[serde(default)]
    pub copper_coefficient: Option<Spanned<f64>>,
}

/// Cabinet data, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCabinet {
    /// `dc_bus`, V.
    #[serde(default)]
    pub dc_bus: Option<Spanned<f64>>,
    /// `auxiliary_power`, W.
    #[serde(default)]
    pub auxiliary_power: Option<Spanned<f64>>,
    /// `dc_link`.
    #[serde(default)]
    pub dc_link: Option<Spanned<RawDcLink>>,
    /// `supply_efficiency`.
    #[serde(default)]
    pub supply_efficiency: Option<Spanned<f64>>,
}

/// DC-link arrangement as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RawDcLink {
    /// `shared`.
    Shared,
    /// `per_drive`.
    PerDrive,
}

/// Payload, as written (`com` and `inertia` default to zero: a point mass at the flange).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPayload {
    /// `mass`, kg.
    pub mass: Spanned<f64>,
    /// `com`, m.
    #[serde(default)]
    pub com: Option<RawVec>,
    /// `inertia`, kg m^2.
    #[serde(default)]
    pub inertia: Option<Spanned<RawInertia>>,
}

/// A YAML mapping with string keys, kept in file order (duplicate keys are rejected by the
/// parser before they get here).
#[derive(Clone, Debug)]
pub struct RawMap<V>(pub Vec<(Spanned<String>, V)>);

impl<'de, V: Deserialize<'de>> Deserialize<'de> for RawMap<V> {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MapVisitor<V>(core::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for MapVisitor<V> {
            type Value = RawMap<V>;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a mapping from names to values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut entries = Vec::new();
                while let Some(key) = map.next_key::<Spanned<String>>()? {
                    let value = map.next_value::<V>()?;
                    entries.push((key, value));
                }
                Ok(RawMap(entries))
            }
        }
        deserializer.deserialize_map(MapVisitor(core::marker::PhantomData))
    }
}

/// The parser options: budgets against hostile documents, duplicate keys as errors, angle
/// expressions on.
fn options(
    duplicate_keys: serde_saphyr::DuplicateKeyPolicy,
    max_depth: usize,
) -> serde_saphyr::Options {
    let mut budget = serde_saphyr::Budget::default();
    budget.max_nodes = MAX_NODES;
    budget.max_events = MAX_EVENTS;
    budget.max_depth = max_depth;
    budget.max_aliases = MAX_ALIASES;
    budget.max_anchors = MAX_ALIASES;
    budget.max_documents = 1;
    budget.max_total_scalar_bytes = MAX_INPUT_BYTES;
    budget.max_recorded_anchor_events = MAX_REPLAYED_EVENTS;
    budget.max_merge_keys = MAX_ALIASES;
    budget.max_reader_input_bytes = Some(MAX_INPUT_BYTES);
    let mut alias_limits = serde_saphyr::options::AliasLimits::default();
    alias_limits.max_total_replayed_events = MAX_REPLAYED_EVENTS;
    alias_limits.max_replay_stack_depth = max_depth;
    let mut options = serde_saphyr::Options::default();
    options.budget = Some(budget);
    options.alias_limits = alias_limits;
    options.duplicate_keys = duplicate_keys;
    options.angle_conversions = true;
    // Our own error type renders snippets; the library's would duplicate them.
    options.with_snippet = false;
    options
}

/// Parses `text` (the contents of `file`) into a [`RawRobot`].
///
/// Errors: input larger than [`MAX_INPUT_BYTES`], YAML syntax errors (tabs in indentation,
/// unbalanced brackets, ...), duplicate keys, unknown fields (with the nearest valid name),
/// missing fields, wrong types and exhausted budgets. YAML stops at its first error, so this
/// returns one error; the semantic checks of [`crate::validate`] report all of theirs together.
pub fn parse_str(text: &str, file: &str) -> Result<RawRobot, SpecErrors> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(SpecErrors::from(SpecError::without_location(
            file,
            format!(
                "file is too large: {} bytes, the limit is {} bytes",
                text.len(),
                MAX_INPUT_BYTES
            ),
            Some(format!(
                "a robot description with {MAX_JOINTS} joints is a few tens of KiB; is this the right file?"
            )),
        )));
    }
    serde_saphyr::from_str_with_options::<RawRobot>(
        text,
        options(serde_saphyr::DuplicateKeyPolicy::Error, MAX_DEPTH),
    )
    .map_err(|e| {
        let mut inner = e.without_snippet();
        if let serde_saphyr::Error::AliasError { error, .. } = inner {
            inner = error.without_snippet();
        }
        // One generic parse serves both the field check and the key path: on a hostile
        // document it is the expensive part of the error path.
        // A breached budget would breach again: no tree then (and no key path).
        let breached = matches!(
            inner,
            serde_saphyr::Error::Budget { .. }
                | serde_saphyr::Error::AliasReplayLimitExceeded { .. }
                | serde_saphyr::Error::AliasExpansionLimitExceeded { .. }
                | serde_saphyr::Error::AliasReplayStackDepthExceeded { .. }
        );
        let tree = if breached { None } else { tree(text) };
        if matches!(
            inner,
            serde_saphyr::Error::SerdeUnknownField { .. }
                | serde_saphyr::Error::SerdeMissingField { .. }
        ) && let Some(tree) = &tree
        {
            let all = crate::schema::field_errors(tree, &format::ROBOT, &Source { file, text });
            if !all.is_empty() {
                return SpecErrors { errors: all };
            }
        }
        SpecErrors::from(yaml_error::translate(
            &e,
            &Source { file, text },
            tree.as_ref(),
        ))
    })
}

/// A document as generic YAML with positions.
pub(crate) type Tree = crate::schema::tree::Node;

/// `text` as generic YAML, or `None` when it is not well-formed YAML within the budgets (then
/// errors have no key path).
pub(crate) fn tree(text: &str) -> Option<Tree> {
    serde_saphyr::from_str_with_options(
        text,
        // A wrongly nested block (a mapping where a list belongs) may be deeper than the schema
        // allows, and still deserves a path; the other budgets stay.
        // Every entry, duplicates too, so that a duplicate key's position maps to its own path.
        options(serde_saphyr::DuplicateKeyPolicy::PassThrough, 4 * MAX_DEPTH),
    )
    .ok()
}

/// The key path (`joints[2].link.mass`) of the node at `line:column` of `text`, and whether that
/// position is the key itself; `None` when the text is not well-formed YAML.
#[cfg(test)]
fn path_at(text: &str, line: usize, column: usize) -> Option<(String, bool)> {
    path_in(&tree(text)?, line, column)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::Table;

    const TEXT: &str =
        "name: x\njoints:\n  - name: a\n    link: {mass: 1, com: [0, 1, 2]}\n  - name: b\n";

    #[test]
    fn path_at_names_keys_values_and_indices() {
        assert_eq!(path_at(TEXT, 1, 1), Some(("name".to_owned(), true)));
        assert_eq!(path_at(TEXT, 1, 7), Some(("name".to_owned(), false)));
        assert_eq!(
            path_at(TEXT, 3, 13),
            Some(("joints[0].name".to_owned(), false))
        );
        assert_eq!(
            path_at(TEXT, 4, 18),
            Some(("joints[0].link.mass".to_owned(), false))
        );
        assert_eq!(
            path_at(TEXT, 4, 33),
            Some(("joints[0].link.com[2]".to_owned(), false))
        );
        assert_eq!(
            path_at(TEXT, 5, 5),
            Some(("joints[1].name".to_owned(), true))
        );
        assert_eq!(path_at("a: [", 1, 1), None);
    }

    #[test]
    fn the_budget_stops_an_alias_bomb_in_the_generic_parse() {
        let mut bomb = String::from("a: &a [x, x, x, x, x, x, x, x, x, x]\n");
        for (prev, cur) in ["a", "b", "c", "d", "e", "f", "g", "h"]
            .iter()
            .zip(["b", "c", "d", "e", "f", "g", "h", "i"])
        {
            bomb.push_str(&format!(
                "{cur}: &{cur} [{}]\n",
                vec![format!("*{prev}"); 10].join(", ")
            ));
        }
        let start = std::time::Instant::now();
        // 10^9 values if expanded.
        assert_eq!(path_at(&bomb, 1, 1), None);
        assert!(start.elapsed() < std::time::Duration::from_secs(2));
    }

    #[test]
    fn the_schema_field_lists_match_serde() {
        // Serde's "expected" list of an unknown-field error is the struct's field list.
        fn expected_of<T: for<'de> Deserialize<'de> + core::fmt::Debug>(
            yaml: &str,
        ) -> Vec<&'static str> {
            match serde_saphyr::from_str::<T>(yaml)
                .unwrap_err()
                .without_snippet()
            {
                serde_saphyr::Error::SerdeUnknownField { expected, .. } => expected.clone(),
                other => panic!("{other}"),
            }
        }
        let y = "zz_unknown: 1\n";
        assert_eq!(expected_of::<RawRobot>(y), format::ROBOT.names());
        assert_eq!(expected_of::<RawJoint>(y), format::JOINT.names());
        assert_eq!(expected_of::<RawLink>(y), format::LINK.names());
        assert_eq!(expected_of::<RawInertia>(y), format::INERTIA.names());
        assert_eq!(expected_of::<RawDrive>(y), format::DRIVE.names());
        assert_eq!(expected_of::<RawMotor>(y), format::MOTOR.names());
        assert_eq!(expected_of::<RawCabinet>(y), format::CABINET.names());
        assert_eq!(expected_of::<RawPayload>(y), format::PAYLOAD.names());
        assert_eq!(expected_of::<RawFriction>(y), format::FRICTION.names());
        assert_eq!(expected_of::<RawInverter>(y), format::INVERTER.names());
    }

    #[test]
    fn the_schema_required_lists_match_serde() {
        fn missing_of<T: for<'de> Deserialize<'de> + core::fmt::Debug>(
            yaml: &str,
        ) -> Result<(), String> {
            match serde_saphyr::from_str::<T>(yaml) {
                Ok(_) => Ok(()),
                Err(e) => Err(match e.without_snippet() {
                    serde_saphyr::Error::SerdeMissingField { field, .. } => (*field).to_owned(),
                    other => format!("other error: {other}"),
                }),
            }
        }
        let inertia = "{xx: 1, yy: 1, zz: 1, xy: 0, xz: 0, yz: 0}";
        let motor = "{pole_pairs: 1, rs: 1, ld: 1, lq: 1, psi_m: 1, j: 1, b: 1}";
        let link = format!("{{mass: 1, com: [0, 0, 0], inertia: {inertia}}}");
        let samples: Vec<(&Table, Vec<(&str, String)>)> = vec![
            (
                &format::ROBOT,
                vec![
                    ("name", "x".into()),
                    ("dh_convention", "standard".into()),
                    ("gravity", "[0, 0, 0]".into()),
                    ("joints", "[]".into()),
                    ("urdf", "arm.urdf".into()),
                    ("tip", "tool0".into()),
                    ("off_chain", "merge".into()),
                    ("drives", "{}".into()),
                    ("friction", "{}".into()),
                    ("qdd_max", "{}".into()),
                    ("cabinet", "{}".into()),
                    ("payload", "{mass: 1}".into()),
                    ("tcp", "[0, 0, 0]".into()),
                    ("poses", "{}".into()),
                ],
            ),
            (
                &format::JOINT,
                vec![
                    ("name", "q".into()),
                    ("a", "0".into()),
                    ("alpha", "0".into()),
                    ("d", "0".into()),
                    ("theta_offset", "0".into()),
                    ("q_limits", "[0, 1]".into()),
                    ("qd_max", "1".into()),
                    ("qdd_max", "1".into()),
                    ("link", link.clone()),
                    ("drive", format!("{{gear_ratio: 1, motor: {motor}}}")),
                    ("friction", "{}".into()),
                ],
            ),
            (
                &format::LINK,
                vec![
                    ("mass", "1".into()),
                    ("com", "[0, 0, 0]".into()),
                    ("inertia", inertia.into()),
                ],
            ),
            (
                &format::INERTIA,
                ["xx", "yy", "zz", "xy", "xz", "yz"]
                    .iter()
                    .map(|k| (*k, "0".to_owned()))
                    .collect(),
            ),
            (
                &format::DRIVE,
                vec![
                    ("gear_ratio", "1".into()),
                    ("lead", "0.01".into()),
                    ("gear_efficiency", "1".into()),
                    ("gear_efficiency_backward", "1".into()),
                    ("motor", motor.into()),
                    ("inverter", "{v_threshold: 1, r_on: 1}".into()),
                ],
            ),
            (
                &format::MOTOR,
                format::MOTOR
                    .names()
                    .iter()
                    .map(|k| (*k, "1".to_owned()))
                    .collect(),
            ),
            (
                &format::CABINET,
                vec![
                    ("dc_bus", "1".into()),
                    ("auxiliary_power", "1".into()),
                    ("dc_link", "shared".into()),
                    ("supply_efficiency", "1".into()),
                ],
            ),
            (
                &format::PAYLOAD,
                vec![
                    ("mass", "1".into()),
                    ("com", "[0, 0, 0]".into()),
                    ("inertia", inertia.into()),
                ],
            ),
            (
                &format::FRICTION,
                vec![("coulomb", "1".into()), ("viscous", "1".into())],
            ),
            (
                &format::INVERTER,
                format::INVERTER
                    .names()
                    .iter()
                    .map(|k| (*k, "1".to_owned()))
                    .collect(),
            ),
        ];
        for (schema, sample) in &samples {
            let keys: Vec<&str> = sample.iter().map(|(k, _)| *k).collect();
            assert_eq!(
                keys,
                schema.names(),
                "{}: sample covers every field",
                schema.many
            );
            for (left_out, _) in sample {
                let mut yaml: String = sample
                    .iter()
                    .filter(|(k, _)| k != left_out)
                    .map(|(k, v)| format!("{k}: {v}\n"))
                    .collect();
                if yaml.is_empty() {
                    yaml = "{}".to_owned();
                }
                let got = if std::ptr::eq(*schema, &format::ROBOT) {
                    missing_of::<RawRobot>(&yaml)
                } else if std::ptr::eq(*schema, &format::JOINT) {
                    missing_of::<RawJoint>(&yaml)
                } else if std::ptr::eq(*schema, &format::LINK) {
                    missing_of::<RawLink>(&yaml)
                } else if std::ptr::eq(*schema, &format::INERTIA) {
                    missing_of::<RawInertia>(&yaml)
                } else if std::ptr::eq(*schema, &format::DRIVE) {
                    missing_of::<RawDrive>(&yaml)
                } else if std::ptr::eq(*schema, &format::MOTOR) {
                    missing_of::<RawMotor>(&yaml)
                } else if std::ptr::eq(*schema, &format::CABINET) {
                    missing_of::<RawCabinet>(&yaml)
                } else if std::ptr::eq(*schema, &format::PAYLOAD) {
                    missing_of::<RawPayload>(&yaml)
                } else if std::ptr::eq(*schema, &format::FRICTION) {
                    missing_of::<RawFriction>(&yaml)
                } else {
                    missing_of::<RawInverter>(&yaml)
                };
                let expected = if schema.required().contains(left_out) {
                    Err((*left_out).to_owned())
                } else {
                    Ok(())
                };
                assert_eq!(got, expected, "{} without {left_out}", schema.many);
            }
        }
    }

    #[test]
    fn the_budget_stops_deep_nesting() {
        let deep = format!("x: {}0{}", "[".repeat(10_000), "]".repeat(10_000));
        assert!(parse_str(&deep, "deep.yaml").is_err());
        assert_eq!(path_at(&deep, 1, 1), None);
    }
}
