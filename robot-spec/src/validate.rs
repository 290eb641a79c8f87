//! Raw description ([`RawRobot`]) to a checked [`Robot`]: every physics check, all errors
//! reported together in file order.
//!
//! Checks, each pointing at the offending value:
//! - every number finite;
//! - at least one joint, at most [`MAX_JOINTS`]; joint names non-empty and unique;
//! - names (robot, joints, poses) at most [`MAX_NAME_CHARS`] characters, without control
//!   characters;
//! - no decimal integer written with a redundant leading zero (`062`: YAML 1.1 and 1.2 readers
//!   disagree on its value);
//! - robot `name` a snake_case Rust identifier (the generated type is named after it);
//! - link mass > 0, or exactly 0 with a zero inertia tensor (a massless link); payload mass
//!   >= 0 under the same rule;
//! - inertia tensors positive semi-definite, with principal moments satisfying the triangle
//!   inequality (`I1 + I2 >= I3` for every order), which is what a real body's moments obey;
//!   both within a relative tolerance of [`INERTIA_RTOL`] of the trace;
//! - gear ratio non-zero, gear efficiencies (forward and backward) in (0, 1];
//! - motor: pole pairs a positive integer at most [`MAX_POLE_PAIRS`], `rs`, `ld`, `lq`, `psi_m` > 0, `j`, `b`, `tau_c`
//!   >= 0, `i_max`, `speed_max` > 0, `winding_temperature` in [-50, 250] C,
//!   `copper_coefficient` in [0, 0.01] 1/K;
//! - inverter: `v_threshold`, `r_on`, `switching_energy` >= 0, `switching_frequency` > 0 and
//!   given whenever `switching_energy` > 0;
//! - joint friction: `coulomb`, `viscous` >= 0;
//! - limits: `q_limits` two values with min < max, `qd_max` and `qdd_max` > 0;
//! - vectors (`gravity`, `tcp`, `com`) three components; poses one value per joint, within
//!   the joint's `q_limits` if it has them;
//! - cabinet: `dc_bus` > 0, `auxiliary_power` >= 0, `supply_efficiency` in (0, 1].

use robot_core::{
    Cabinet, DcLink, Drive, Inertia, Inverter, JointFriction, JointLimits, Motor, Payload,
};
use serde_saphyr::Spanned;

use crate::error::{Source, Span, SpecError, SpecErrors, clip, num};
use crate::model::{DhConvention, Joint, Link, Pose, Robot};
use crate::parse::{
    MAX_JOINTS, RawCabinet, RawConvention, RawDcLink, RawDrive, RawFriction, RawInertia,
    RawInverter, RawJoint, RawLink, RawMap, RawMotor, RawOffChain, RawPayload, RawRobot, RawVec,
};
use crate::schema::robot::ROBOT;

/// What a drive's `gear_ratio` is, for the help of a missing or misplaced one.
const GEAR_RATIO_HELP: &str = "motor revolutions per joint revolution, e.g. 121";
/// What a drive's `lead` is, for the help of a missing or misplaced one.
const LEAD_HELP: &str = "metres of travel per motor revolution (a ball screw's lead, a rack \
                         pinion's pitch circumference), any gearbox included, e.g. `lead: 0.01`";

/// Relative tolerance of the inertia checks, as a fraction of the tensor's trace. Inertia data
/// is usually given to about six significant digits, so a tensor that is exactly on the
/// boundary (a thin rod or disc: `I3 = I1 + I2`) can miss it by that much after rounding.
pub const INERTIA_RTOL: f64 = 1e-6;

/// Longest accepted name (robot, joint, pose), characters: names are printed in tables, CSV
/// headers and messages, so their length bounds the output.
pub const MAX_NAME_CHARS: usize = 64;

/// Largest accepted number of pole pairs (servo motors have 2 to about 50; torque motors a
/// few hundred).
pub const MAX_POLE_PAIRS: u32 = 1000;

/// Default gravity when the description gives none, m/s^2 (base z axis up).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Rust keywords: a robot name must not be one, since the generated items are named after it.
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "static", "struct", "super", "trait", "true", "type", "union",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield",
];

/// True when `name` is a Rust keyword (a robot may not be named so).
pub(crate) fn is_keyword(name: &str) -> bool {
    KEYWORDS.contains(&name)
}

/// The unit of the value at `path` (`joints[1].drive.motor.rs` -> `ohm`), from the format's
/// tables; `""` for a unitless value.
fn unit_at(path: &str) -> &'static str {
    let field = path
        .strip_suffix(']')
        .and_then(|p| p.rfind('[').map(|i| &path[..i]));
    crate::schema::field_at(&ROBOT, field.unwrap_or(path)).map_or("", |f| f.unit)
}

/// Collects errors with positions while walking the raw description.
struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    errors: Vec<SpecError>,
}

impl Checker<'_> {
    fn source(&self) -> Source<'_> {
        Source {
            file: self.file,
            text: self.text,
        }
    }

    fn error<T>(&mut self, at: &Spanned<T>, path: &str, message: String, help: Option<&str>) {
        self.errors.push(SpecError::at(
            &self.source(),
            Span::of(&at.referenced),
            path,
            message,
            help.map(str::to_owned),
        ));
    }

    /// The value if finite and not written with an ambiguous leading zero, else an error and
    /// `None`.
    fn finite(&mut self, v: &Spanned<f64>, path: &str) -> Option<f64> {
        if let Some(token) = leading_zero_integer(self.text, &v.defined) {
            let digits = token
                .trim_start_matches(['+', '-'])
                .trim_start_matches(['0', '_']);
            let sign = if token.starts_with('-') { "-" } else { "" };
            let decimal = if digits.is_empty() {
                "0".to_owned()
            } else {
                digits.replace('_', "")
            };
            let octal = i64::from_str_radix(&token.replace('_', ""), 8).ok();
            let yaml11 = match octal {
                Some(octal) => format!("octal {octal}"),
                None => "a string".to_owned(),
            };
            let help = match octal {
                Some(_) => {
                    format!(
                        "write `{sign}{decimal}`, or `{sign}0o{decimal}` if an octal number is meant"
                    )
                }
                None => format!("write `{sign}{decimal}`"),
            };
            self.errors.push(SpecError::at(
                &self.source(),
                Span::of(&v.defined),
                path,
                format!(
                    "`{}` has a leading zero: YAML 1.2 reads {sign}{decimal}, YAML 1.1 readers \
                     (PyYAML) read {yaml11}",
                    clip(token)
                ),
                Some(help),
            ));
            return None;
        }
        if v.value.is_finite() {
            Some(v.value)
        } else {
            let unit = unit_at(path);
            self.error(
                v,
                path,
                format!("must be a finite number, found {}", v.value),
                Some(&if unit.is_empty() {
                    "give a finite value".to_owned()
                } else {
                    format!("give a finite value in {unit}")
                }),
            );
            None
        }
    }

    /// A finite value satisfying `ok`, else an error.
    fn check(
        &mut self,
        v: &Spanned<f64>,
        path: &str,
        ok: fn(f64) -> bool,
        requirement: &str,
        help: &str,
    ) -> Option<f64> {
        let x = self.finite(v, path)?;
        if ok(x) {
            Some(x)
        } else {
            self.error(
                v,
                path,
                format!("{requirement}, found {}", num(x)),
                Some(help),
            );
            None
        }
    }

    fn positive(&mut self, v: &Spanned<f64>, path: &str, help: &str) -> Option<f64> {
        self.check(v, path, |x| x > 0.0, "must be positive", help)
    }

    fn non_negative(&mut self, v: &Spanned<f64>, path: &str, help: &str) -> Option<f64> {
        self.check(v, path, |x| x >= 0.0, "must not be negative", help)
    }

    /// A list of exactly `n` finite numbers.
    fn vector(&mut self, v: &RawVec, path: &str, n: usize) -> Option<Vec<f64>> {
        let mut out = Vec::with_capacity(v.value.len());
        let mut ok = true;
        for (i, x) in v.value.iter().enumerate() {
            match self.finite(x, &format!("{path}[{i}]")) {
                Some(x) => out.push(x),
                None => ok = false,
            }
        }
        if v.value.len() != n {
            self.error(
                v,
                path,
                format!("must have {n} values, found {}", v.value.len()),
                Some(&format!(
                    "write it as `[{}]` in {}",
                    vec!["0.0"; n].join(", "),
                    unit_at(path)
                )),
            );
            ok = false;
        }
        ok.then_some(out)
    }

    fn vec3(&mut self, v: &RawVec, path: &str) -> Option<[f64; 3]> {
        self.vector(v, path, 3).map(|v| [v[0], v[1], v[2]])
    }

    /// An inertia tensor about the centre of mass of a body of mass `mass`.
    fn inertia(
        &mut self,
        raw: &Spanned<RawInertia>,
        path: &str,
        mass: Option<f64>,
    ) -> Option<Inertia> {
        let r = &raw.value;
        let entries = [
            ("xx", &r.xx),
            ("yy", &r.yy),
            ("zz", &r.zz),
            ("xy", &r.xy),
            ("xz", &r.xz),
            ("yz", &r.yz),
        ];
        let mut v = [0.0; 6];
        let mut ok = true;
        for (k, (name, x)) in entries.iter().enumerate() {
            match self.finite(x, &format!("{path}.{name}")) {
                Some(x) => v[k] = x,
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let inertia = Inertia::from(v);
        match inertia_problem(&inertia, mass) {
            Some((message, help)) => {
                self.error(raw, path, message, Some(help));
                None
            }
            None => Some(inertia),
        }
    }

    /// An inverter's loss data.
    fn inverter(&mut self, raw: &Spanned<RawInverter>, path: &str) -> Option<Inverter> {
        let r = &raw.value;
        let v_threshold = self.non_negative(
            &r.v_threshold,
            &format!("{path}.v_threshold"),
            "the threshold voltage of a conducting device in V (about 1 V for an IGBT), 0 if unknown",
        );
        let r_on = self.non_negative(
            &r.r_on,
            &format!("{path}.r_on"),
            "the on-state resistance of a conducting device in ohm, 0 if unknown",
        );
        let switching_energy = match &r.switching_energy {
            Some(e) => self.non_negative(
                e,
                &format!("{path}.switching_energy"),
                "the switching energy (turn-on plus turn-off) per ampere of switched current in J/A",
            ),
            None => Some(0.0),
        };
        let switching_frequency = match &r.switching_frequency {
            Some(f) => self.positive(
                f,
                &format!("{path}.switching_frequency"),
                "the PWM switching frequency in Hz, e.g. 8000",
            ),
            None => match (&r.switching_energy, switching_energy) {
                (Some(e), Some(x)) if x > 0.0 => {
                    self.error(
                        e,
                        &format!("{path}.switching_energy"),
                        "a switching energy needs a switching frequency".to_owned(),
                        Some("add `switching_frequency` in Hz (e.g. 8000) to the inverter"),
                    );
                    None
                }
                _ => Some(0.0),
            },
        };
        Some(Inverter {
            v_threshold: v_threshold?,
            r_on: r_on?,
            switching_energy: switching_energy?,
            switching_frequency: switching_frequency?,
        })
    }

    /// A field the document lacks: an error at its start; or, when the key is there with no
    /// value (`joints:`), at that key.
    fn missing(&mut self, field: &str, help: &str) {
        let tree = crate::parse::tree(self.text);
        let empty = tree.as_ref().and_then(|t| match &t.value {
            crate::schema::tree::Value::Map(entries) => entries
                .iter()
                .find(|(k, _)| k.value == field)
                .map(|(_, v)| v.referenced),
            _ => None,
        });
        let error = match (empty, &tree) {
            (Some(at), _) => {
                let expected = crate::schema::expected_at(&ROBOT, field).unwrap_or_default();
                let doc = ROBOT.field(field).map_or("", |f| f.doc);
                SpecError::at(
                    &self.source(),
                    Span::of(&at),
                    field,
                    format!(
                        "wrong type: expected {expected}, found nothing (an empty value or a \
                         nested block)"
                    ),
                    Some(format!("`{field}` is {doc}")),
                )
            }
            (None, t) => SpecError::at(
                &self.source(),
                t.as_ref()
                    .map_or(Span::new(1, 1, 1), |t| Span::start_of(&t.referenced)),
                "",
                format!("missing field `{field}`"),
                Some(help.to_owned()),
            ),
        };
        self.errors.push(error);
    }

    /// A description without `urdf`: `dh_convention` and `joints` are required, the URDF
    /// fields have nothing to apply to.
    fn dh_only(&mut self, raw: &RawRobot) {
        for (field, absent) in [
            ("dh_convention", raw.dh_convention.is_none()),
            ("joints", raw.joints.is_none()),
        ] {
            if absent {
                let doc = ROBOT.field(field).map_or("", |f| f.doc);
                self.missing(
                    field,
                    &format!("add `{field}`: {doc} (or give the arm as `urdf: path`)"),
                );
            }
        }
        let urdf_only = |r: &RawRobot| -> Vec<(&'static str, serde_saphyr::Location)> {
            let mut v = Vec::new();
            if let Some(t) = &r.tip {
                v.push(("tip", t.referenced));
            }
            if let Some(t) = &r.off_chain {
                v.push(("off_chain", t.referenced));
            }
            if let Some(t) = &r.drives {
                v.push(("drives", t.referenced));
            }
            if let Some(t) = &r.friction {
                v.push(("friction", t.referenced));
            }
            if let Some(t) = &r.qdd_max {
                v.push(("qdd_max", t.referenced));
            }
            v
        };
        for (field, at) in urdf_only(raw) {
            let help = if field == "drives" || field == "friction" || field == "qdd_max" {
                "with a DH table, give each joint's `drive`, `friction` and `qdd_max` in its \
                 entry of `joints`"
            } else {
                "it picks the chain of a URDF: add `urdf: path`, or remove it"
            };
            self.errors.push(SpecError::at(
                &self.source(),
                Span::of(&at),
                field,
                format!("`{field}` applies to a robot given by `urdf`"),
                Some(help.to_owned()),
            ));
        }
    }

    /// The arm of a description with `urdf: path`: the URDF's chain, with the drives and
    /// friction named per joint. `Err` holds the URDF's own problems (located in it).
    fn urdf_arm(
        &mut self,
        raw: &RawRobot,
        u: &Spanned<String>,
        dir: &std::path::Path,
    ) -> Result<Vec<Joint>, SpecErrors> {
        for (field, at) in [
            (
                "dh_convention",
                raw.dh_convention.as_ref().map(|x| x.referenced),
            ),
            ("joints", raw.joints.as_ref().map(|x| x.referenced)),
        ] {
            if let Some(at) = at {
                self.errors.push(SpecError::at(
                    &self.source(),
                    Span::of(&at),
                    field,
                    format!("`{field}` and `urdf` exclude each other"),
                    Some(
                        "the arm comes from the URDF: remove the DH table, or remove `urdf`"
                            .to_owned(),
                    ),
                ));
            }
        }
        let path = dir.join(&u.value);
        // Named relative to the description as the caller names it, not to `dir` (a
        // machine's absolute path would make messages differ between machines).
        let shown = std::path::Path::new(self.file)
            .parent()
            .unwrap_or(std::path::Path::new(""))
            .join(&u.value)
            .display()
            .to_string();
        if !crate::urdf::is_urdf_path(&path) {
            self.error(
                u,
                "urdf",
                format!("`{}` is not a `.urdf` file", clip(&u.value)),
                Some("give the path of a URDF file (extension `.urdf`), relative to this file"),
            );
            return Ok(Vec::new());
        }
        let text = match crate::read_text(&path, &shown) {
            Ok(t) => t,
            Err(e) => {
                let why = e
                    .errors
                    .first()
                    .map_or_else(String::new, |e| e.message.clone());
                self.error(
                    u,
                    "urdf",
                    why,
                    Some("the path is relative to the directory of this description"),
                );
                return Ok(Vec::new());
            }
        };
        let options = crate::urdf::UrdfOptions {
            tip: raw.tip.as_ref().map(|t| t.value.clone()),
            off_chain: match raw.off_chain.as_ref().map(|o| o.value) {
                Some(RawOffChain::Merge) => crate::urdf::OffChain::Merge,
                _ => crate::urdf::OffChain::Refuse,
            },
        };
        let mut joints = crate::urdf::from_str(&text, &shown, &options)?.robot.joints;
        let names: Vec<String> = joints.iter().map(|j| j.name.clone()).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let index = |c: &mut Self, name: &Spanned<String>, path: &str| -> Option<usize> {
            let k = names.iter().position(|n| *n == name.value);
            if k.is_none() {
                c.error(
                    name,
                    path,
                    format!(
                        "`{}` is not a joint of the chain from the URDF",
                        clip(&name.value)
                    ),
                    Some(&crate::error::suggestion(&name.value, &names, "joints")),
                );
            }
            k
        };
        if let Some(d) = &raw.drives {
            for (name, drive) in &d.value.0 {
                let p = format!("drives.{}", clip(&name.value));
                let k = index(self, name, &p);
                let Some(k) = k else { continue };
                let prismatic = joints[k]
                    .frame
                    .is_some_and(|f| f.kind == crate::model::JointKind::Prismatic);
                if let Some(d) = self.drive(drive, &p, prismatic) {
                    joints[k].drive = Some(d);
                }
            }
        }
        if let Some(q) = &raw.qdd_max {
            for (name, v) in &q.value.0 {
                let p = format!("qdd_max.{}", clip(&name.value));
                let k = index(self, name, &p);
                let limit = self.positive(
                    v,
                    &p,
                    "the joint acceleration limit is a magnitude in rad/s^2 (m/s^2 for a \
                     prismatic joint)",
                );
                if let (Some(k), Some(x)) = (k, limit) {
                    joints[k].limits.qdd_max = Some(x);
                }
            }
        }
        if let Some(f) = &raw.friction {
            for (name, fr) in &f.value.0 {
                let p = format!("friction.{}", clip(&name.value));
                let k = index(self, name, &p);
                if let (Some(k), Some(f)) = (k, self.friction(Some(fr), &p)) {
                    joints[k].friction = f;
                }
            }
        }
        Ok(joints)
    }

    fn robot_name(&mut self, name: &Spanned<String>) {
        let n = name.value.as_str();
        if n.chars().count() > MAX_NAME_CHARS {
            let (message, _) = name_problem(n, "robot").unwrap_or_default();
            self.error(
                name,
                "name",
                message,
                Some("the robot name is a short snake_case identifier, e.g. `kr5_arc`"),
            );
            return;
        }
        let valid = n.chars().next().is_some_and(|c| c.is_ascii_lowercase())
            && n.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !valid {
            let suggestion: String = n
                .trim()
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() {
                        c.to_ascii_lowercase()
                    } else {
                        '_'
                    }
                })
                .collect();
            let help = if suggestion
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_lowercase())
            {
                format!(
                    "the generated Rust type is named after the robot, so the name must be a \
                     snake_case identifier (lowercase letters, digits, `_`, starting with a \
                     letter), e.g. `{}`",
                    clip(&suggestion)
                )
            } else {
                "the generated Rust type is named after the robot, so the name must be a \
                 snake_case identifier (lowercase letters, digits, `_`, starting with a letter), \
                 e.g. `kr5_arc`"
                    .to_owned()
            };
            self.error(
                name,
                "name",
                format!("invalid robot name `{}`", clip(n)),
                Some(&help),
            );
        } else if KEYWORDS.contains(&n) {
            self.error(
                name,
                "name",
                format!("robot name `{n}` is a Rust keyword"),
                Some("choose another name, e.g. add a suffix such as `_arm`"),
            );
        }
    }
}

/// What is wrong with the inertia tensor `i` about the centre of mass of a body of mass
/// `mass` (the checks of the module documentation), with the help text; `None` when it is a
/// real body's. Shared by the YAML and URDF readers.
pub(crate) fn inertia_problem(i: &Inertia, mass: Option<f64>) -> Option<(String, &'static str)> {
    let v = [i.xx, i.yy, i.zz, i.xy, i.xz, i.yz];
    if mass == Some(0.0) {
        if *i != Inertia::ZERO {
            return Some((
                "a massless body must have a zero inertia tensor".to_owned(),
                "give the mass in kg, or set every inertia entry to 0",
            ));
        }
        return None;
    }
    let m =
        nalgebra::Matrix3::from_row_slice(&[v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]]);
    let mut eig: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    let trace = v[0] + v[1] + v[2];
    let tol = INERTIA_RTOL * trace.abs().max(f64::MIN_POSITIVE);
    if eig[0] < -tol {
        return Some((
            format!(
                "inertia tensor is not positive semi-definite: principal moments {:.6e}, {:.6e}, {:.6e}",
                eig[0], eig[1], eig[2]
            ),
            "the tensor is about the centre of mass, with xx, yy, zz >= 0 and products \
             of inertia (xy, xz, yz) as the off-diagonal entries I = [[xx,xy,xz],[xy,yy,yz],[xz,yz,zz]]",
        ));
    }
    // Diagonal first: a violation there has the clearest message.
    let diag = [("xx", v[0]), ("yy", v[1]), ("zz", v[2])];
    for k in 0..3 {
        let (n3, i3) = diag[k];
        let (n1, i1) = diag[(k + 1) % 3];
        let (n2, i2) = diag[(k + 2) % 3];
        if i1 + i2 < i3 - tol {
            return Some((
                format!(
                    "inertia violates the triangle inequality: {n1} + {n2} = {} < {n3} = {}",
                    num(i1 + i2),
                    num(i3)
                ),
                "no rigid body has one moment of inertia larger than the sum of the other \
                 two; check the units (kg m^2) and the axes",
            ));
        }
    }
    if eig[0] + eig[1] < eig[2] - tol {
        return Some((
            format!(
                "inertia violates the triangle inequality in its principal axes: {:.6e} + {:.6e} < {:.6e}",
                eig[0], eig[1], eig[2]
            ),
            "no rigid body has one principal moment larger than the sum of the other two; \
             check the products of inertia (xy, xz, yz)",
        ));
    }
    None
}

/// The text of a number written as a decimal integer with a redundant leading zero (`062`,
/// `-007`), which YAML 1.1 and YAML 1.2 readers disagree on.
fn leading_zero_integer<'t>(text: &'t str, at: &serde_saphyr::Location) -> Option<&'t str> {
    let span = at.span();
    let start = usize::try_from(span.byte_offset()?).ok()?;
    let len = usize::try_from(span.byte_len()?).ok()?;
    let token = text.get(start..start.checked_add(len)?)?.trim();
    let digits = token.strip_prefix(['+', '-']).unwrap_or(token);
    let ambiguous = digits.len() >= 2
        && digits.starts_with('0')
        && digits.bytes().all(|b| b.is_ascii_digit() || b == b'_');
    ambiguous.then_some(token)
}

/// A name's problem for a terminal or a file: a control character, or too many characters.
pub(crate) fn name_problem(name: &str, what: &str) -> Option<(String, String)> {
    if let Some(c) = name.chars().find(|c| c.is_control()) {
        return Some((
            format!(
                "{what} name `{}` contains the control character {}",
                clip(name),
                c.escape_unicode()
            ),
            "names are printed to terminals and files; use letters, digits, `_`, `-` and spaces"
                .to_owned(),
        ));
    }
    let n = name.chars().count();
    (n > MAX_NAME_CHARS).then(|| {
        (
            format!("{what} name is too long: {n} characters, at most {MAX_NAME_CHARS}"),
            format!("give a short name, e.g. `{}`", clip_to(name, 12)),
        )
    })
}

/// The first `n` characters of `s`.
fn clip_to(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

/// An optional field after checking: outer `None` = not given (fine), `Some(None)` = given but
/// invalid (error already reported). Returns `None` for invalid, else the optional value.
fn given_and_valid(v: Option<Option<f64>>) -> Option<Option<f64>> {
    match v {
        None => Some(None),
        Some(checked) => checked.map(Some),
    }
}

/// The sections of a description, one method each; every method reports the problems of its
/// section and returns the checked value, or `None` when something in it is wrong.
impl Checker<'_> {
    /// The joint list: its length, then each joint.
    fn joints(&mut self, raw: &Spanned<Vec<Spanned<RawJoint>>>) -> Vec<Joint> {
        let joints_raw = &raw.value;
        if joints_raw.is_empty() {
            self.error(
                raw,
                "joints",
                "a robot needs at least one joint, found none".to_owned(),
                Some(
                    "list the joints base to tool, each with `name`, `a`, `alpha`, `d` and `link`",
                ),
            );
        } else if joints_raw.len() > MAX_JOINTS {
            self.error(
                raw,
                "joints",
                format!(
                    "too many joints: {}, at most {MAX_JOINTS} are supported",
                    joints_raw.len()
                ),
                Some("the generated closed-form code grows quickly with the joint count"),
            );
        }
        (0..joints_raw.len().min(MAX_JOINTS))
            .filter_map(|i| self.joint(joints_raw, i))
            .collect()
    }

    /// Joint `i` of `joints_raw`: name (unique), DH parameters, limits, link, drive, friction.
    fn joint(&mut self, joints_raw: &[Spanned<RawJoint>], i: usize) -> Option<Joint> {
        let sj = &joints_raw[i];
        let j = &sj.value;
        let p = format!("joints[{i}]");
        if j.name.value.trim().is_empty() {
            self.error(
                &j.name,
                &format!("{p}.name"),
                "joint name is empty".to_owned(),
                Some("give each joint a name, e.g. `a1`"),
            );
        } else if let Some((message, help)) = name_problem(&j.name.value, "joint") {
            self.error(&j.name, &format!("{p}.name"), message, Some(&help));
        } else if let Some(k) = joints_raw[..i]
            .iter()
            .position(|o| o.value.name.value == j.name.value)
        {
            self.error(
                &j.name,
                &format!("{p}.name"),
                format!(
                    "duplicate joint name `{}` (also joints[{k}])",
                    clip(&j.name.value)
                ),
                Some("joint names must be unique"),
            );
        }
        let a = self.finite(&j.a, &format!("{p}.a"));
        let alpha = self.finite(&j.alpha, &format!("{p}.alpha"));
        let d = self.finite(&j.d, &format!("{p}.d"));
        let theta_offset = match &j.theta_offset {
            Some(t) => self.finite(t, &format!("{p}.theta_offset")),
            None => Some(0.0),
        };
        let limits = self.limits(j, &p);
        let (mass, com, inertia) = self.link(&j.link, &format!("{p}.link"));
        let drive = j
            .drive
            .as_ref()
            .map(|sd| self.drive(sd, &format!("{p}.drive"), false));
        let friction = self.friction(j.friction.as_ref(), &format!("{p}.friction"));
        let (a, alpha, d, theta_offset, mass, com, inertia, friction) = (
            a?,
            alpha?,
            d?,
            theta_offset?,
            mass?,
            com?,
            inertia?,
            friction?,
        );
        Some(Joint {
            name: j.name.value.clone(),
            a,
            alpha,
            d,
            theta_offset,
            limits,
            link: Link { mass, com, inertia },
            drive: drive.flatten(),
            friction,
            frame: None,
        })
    }

    /// `q_limits`, `qd_max`, `qdd_max` of joint `p` (a wrong limit is reported and left out).
    fn limits(&mut self, j: &RawJoint, p: &str) -> JointLimits {
        let q = match &j.q_limits {
            None => None,
            Some(ql) => {
                let path = format!("{p}.q_limits");
                match self.vector(ql, &path, 2) {
                    Some(v) if v[0] < v[1] => Some([v[0], v[1]]),
                    Some(v) => {
                        self.error(
                            ql,
                            &path,
                            format!(
                                "limits must be ordered [min, max] with min < max, found [{}, {}]",
                                v[0], v[1]
                            ),
                            Some("write the lower limit first, in rad"),
                        );
                        None
                    }
                    None => None,
                }
            }
        };
        let qd_max = j.qd_max.as_ref().and_then(|v| {
            self.positive(
                v,
                &format!("{p}.qd_max"),
                "the joint speed limit is a magnitude in rad/s",
            )
        });
        let qdd_max = j.qdd_max.as_ref().and_then(|v| {
            self.positive(
                v,
                &format!("{p}.qdd_max"),
                "the joint acceleration limit is a magnitude in rad/s^2",
            )
        });
        JointLimits { q, qd_max, qdd_max }
    }

    /// A link's mass, centre of mass and inertia tensor.
    #[allow(clippy::type_complexity)]
    fn link(
        &mut self,
        raw: &Spanned<RawLink>,
        lp: &str,
    ) -> (Option<f64>, Option<[f64; 3]>, Option<Inertia>) {
        let l = &raw.value;
        let mass = self.check(
            &l.mass,
            &format!("{lp}.mass"),
            |m| m >= 0.0,
            "mass must not be negative",
            "a link's mass is in kg; use 0 only for a massless link with zero inertia",
        );
        let com = self.vec3(&l.com, &format!("{lp}.com"));
        let inertia = self.inertia(&l.inertia, &format!("{lp}.inertia"), mass);
        (mass, com, inertia)
    }

    /// A drive: gear ratio (revolute joint) or lead (prismatic joint), efficiencies,
    /// inverter, motor. A lead `L` in m per motor turn is the transmission ratio
    /// `N = 2 pi / L` motor radians per metre (docs/MODEL.md section 3), so every later phase
    /// treats both alike.
    fn drive(&mut self, sd: &Spanned<RawDrive>, dp: &str, prismatic: bool) -> Option<Drive> {
        let dr = &sd.value;
        let gear_ratio = match (prismatic, &dr.gear_ratio, &dr.lead) {
            (false, Some(g), None) => self.check(
                g,
                &format!("{dp}.gear_ratio"),
                |x| x != 0.0,
                "gear ratio must not be zero",
                "the gear ratio is motor revolutions per joint revolution (its sign gives the \
                 direction), e.g. 121",
            ),
            (true, None, Some(l)) => self
                .check(
                    l,
                    &format!("{dp}.lead"),
                    |x| x != 0.0 && (std::f64::consts::TAU / x).is_finite(),
                    "lead must not be zero",
                    "the lead is metres of travel per motor revolution (its sign gives the \
                     direction), e.g. 0.01 for a 10 mm ball screw on the motor shaft",
                )
                .map(|l| std::f64::consts::TAU / l),
            (false, _, Some(l)) => {
                self.error(
                    l,
                    &format!("{dp}.lead"),
                    "`lead` is for the drive of a prismatic joint, and this joint is revolute"
                        .to_owned(),
                    Some(format!("give `gear_ratio`: {GEAR_RATIO_HELP}").as_str()),
                );
                None
            }
            (true, Some(g), _) => {
                self.error(
                    g,
                    &format!("{dp}.gear_ratio"),
                    "the joint is prismatic: its drive takes `lead`, not `gear_ratio`".to_owned(),
                    Some(format!("give `lead`: {LEAD_HELP}").as_str()),
                );
                None
            }
            (false, None, None) => {
                self.error(
                    sd,
                    &format!("{dp}.gear_ratio"),
                    "the drive has no `gear_ratio`".to_owned(),
                    Some(format!("add `gear_ratio`: {GEAR_RATIO_HELP}").as_str()),
                );
                None
            }
            (true, None, None) => {
                self.error(
                    sd,
                    &format!("{dp}.lead"),
                    "the joint is prismatic: its drive needs `lead`".to_owned(),
                    Some(format!("add `lead`: {LEAD_HELP}").as_str()),
                );
                None
            }
        };
        let gear_efficiency = match &dr.gear_efficiency {
            Some(e) => self.check(
                e,
                &format!("{dp}.gear_efficiency"),
                |x| x > 0.0 && x <= 1.0,
                "gear efficiency must be in (0, 1]",
                "1 is an ideal gear; typical harmonic and cycloidal gears are 0.7 to 0.9",
            ),
            None => Some(1.0),
        };
        let gear_efficiency_backward = match &dr.gear_efficiency_backward {
            Some(e) => self.check(
                e,
                &format!("{dp}.gear_efficiency_backward"),
                |x| x > 0.0 && x <= 1.0,
                "backward gear efficiency must be in (0, 1]",
                "the efficiency when the load drives the motor; 1 is an ideal gear, leave it \
                 out to use `gear_efficiency`",
            ),
            None => gear_efficiency,
        };
        let inverter = dr
            .inverter
            .as_ref()
            .map(|inv| self.inverter(inv, &format!("{dp}.inverter")));
        let motor = self.motor(&dr.motor.value, &format!("{dp}.motor"));
        Some(Drive {
            gear_ratio: gear_ratio?,
            gear_efficiency: gear_efficiency?,
            gear_efficiency_backward: gear_efficiency_backward?,
            inverter: match inverter {
                None => None,
                Some(checked) => Some(checked?),
            },
            motor: motor?,
        })
    }

    /// A motor's constants.
    fn motor(&mut self, m: &RawMotor, mp: &str) -> Option<Motor> {
        let pole_pairs = {
            let path = format!("{mp}.pole_pairs");
            self.finite(&m.pole_pairs, &path).and_then(|x| {
                if x >= 1.0 && x.fract() == 0.0 && x <= f64::from(MAX_POLE_PAIRS) {
                    Some(x as u32)
                } else {
                    self.error(
                        &m.pole_pairs,
                        &path,
                        format!(
                            "pole pairs must be a positive integer at most {MAX_POLE_PAIRS}, \
                             found {}",
                            num(x)
                        ),
                        Some("the number of pole pairs p (electrical speed = p times mechanical speed), e.g. 4"),
                    );
                    None
                }
            })
        };
        let rs = self.positive(
            &m.rs,
            &format!("{mp}.rs"),
            "the phase resistance in ohm, e.g. 0.6",
        );
        let ld = self.positive(
            &m.ld,
            &format!("{mp}.ld"),
            "the d-axis inductance in H, e.g. 0.003",
        );
        let lq = self.positive(
            &m.lq,
            &format!("{mp}.lq"),
            "the q-axis inductance in H, e.g. 0.003",
        );
        let psi_m = self.positive(
            &m.psi_m,
            &format!("{mp}.psi_m"),
            "the permanent-magnet flux linkage in Wb, e.g. 0.1",
        );
        let jm = self.non_negative(&m.j, &format!("{mp}.j"), "the rotor inertia in kg m^2");
        let b = self.non_negative(
            &m.b,
            &format!("{mp}.b"),
            "viscous friction at the motor shaft in N m s/rad",
        );
        let tau_c = match &m.tau_c {
            Some(t) => self.non_negative(
                t,
                &format!("{mp}.tau_c"),
                "Coulomb friction at the motor shaft is a magnitude in N m",
            ),
            None => Some(0.0),
        };
        let i_max = m
            .i_max
            .as_ref()
            .map(|v| self.positive(v, &format!("{mp}.i_max"), "the peak phase current in A"));
        let speed_max = m.speed_max.as_ref().map(|v| {
            self.positive(
                v,
                &format!("{mp}.speed_max"),
                "the rotor speed limit in rad/s",
            )
        });
        let winding_temperature = match &m.winding_temperature {
            Some(t) => self.check(
                t,
                &format!("{mp}.winding_temperature"),
                |x| (-50.0..=250.0).contains(&x),
                "winding temperature must be in [-50, 250] C",
                "the temperature of the winding in degrees C (`rs` is given at 20 C); \
                 class H insulation allows 180 C",
            ),
            None => Some(Motor::REFERENCE_TEMPERATURE),
        };
        let copper_coefficient = match &m.copper_coefficient {
            Some(a) => self.check(
                a,
                &format!("{mp}.copper_coefficient"),
                |x| (0.0..=0.01).contains(&x),
                "copper coefficient must be in [0, 0.01] 1/K",
                "the temperature coefficient of the winding resistance in 1/K; annealed \
                 copper is 0.00393 (the default)",
            ),
            None => Some(Motor::COPPER_COEFFICIENT),
        };
        Some(Motor {
            pole_pairs: pole_pairs?,
            rs: rs?,
            ld: ld?,
            lq: lq?,
            psi_m: psi_m?,
            j: jm?,
            b: b?,
            tau_c: tau_c?,
            i_max: given_and_valid(i_max)?,
            speed_max: given_and_valid(speed_max)?,
            winding_temperature: winding_temperature?,
            copper_coefficient: copper_coefficient?,
        })
    }

    /// Joint-side friction (none when not given).
    fn friction(&mut self, raw: Option<&Spanned<RawFriction>>, fp: &str) -> Option<JointFriction> {
        match raw {
            None => Some(JointFriction::ZERO),
            Some(f) => {
                let coulomb = match &f.value.coulomb {
                    Some(v) => self.non_negative(
                        v,
                        &format!("{fp}.coulomb"),
                        "joint-side Coulomb friction is a magnitude in N m",
                    ),
                    None => Some(0.0),
                };
                let viscous = match &f.value.viscous {
                    Some(v) => self.non_negative(
                        v,
                        &format!("{fp}.viscous"),
                        "joint-side viscous friction is a coefficient in N m s/rad, >= 0",
                    ),
                    None => Some(0.0),
                };
                coulomb
                    .zip(viscous)
                    .map(|(coulomb, viscous)| JointFriction { coulomb, viscous })
            }
        }
    }

    /// The cabinet (the defaults when not given).
    fn cabinet(&mut self, raw: Option<&Spanned<RawCabinet>>) -> Cabinet {
        match raw {
            None => Cabinet::default(),
            Some(cab) => Cabinet {
                dc_bus: cab.value.dc_bus.as_ref().and_then(|v| {
                    self.positive(
                        v,
                        "cabinet.dc_bus",
                        "the DC bus voltage in V, e.g. 560",
                    )
                }),
                auxiliary_power: cab
                    .value
                    .auxiliary_power
                    .as_ref()
                    .and_then(|v| {
                        self.non_negative(
                            v,
                            "cabinet.auxiliary_power",
                            "the constant power of controller and electronics in W (0 if unknown)",
                        )
                    })
                    .unwrap_or(0.0),
                dc_link: match cab.value.dc_link.as_ref().map(|l| l.value) {
                    None | Some(RawDcLink::Shared) => DcLink::Shared,
                    Some(RawDcLink::PerDrive) => DcLink::PerDrive,
                },
                supply_efficiency: cab
                    .value
                    .supply_efficiency
                    .as_ref()
                    .and_then(|v| {
                        self.check(
                            v,
                            "cabinet.supply_efficiency",
                            |x| x > 0.0 && x <= 1.0,
                            "supply efficiency must be in (0, 1]",
                            "the efficiency of the rectifier / power supply between grid and DC link; \
                             1 is loss-free, typical supplies are 0.95 to 0.98",
                        )
                    })
                    .unwrap_or(1.0),
            },
        }
    }

    /// The payload (none when not given).
    fn payload(&mut self, raw: Option<&Spanned<RawPayload>>) -> Payload {
        match raw {
            None => Payload::NONE,
            Some(sp) => {
                let pl = &sp.value;
                let mass = self.check(
                    &pl.mass,
                    "payload.mass",
                    |m| m >= 0.0,
                    "payload mass must not be negative",
                    "the payload mass in kg (0 for none)",
                );
                let com = match &pl.com {
                    Some(v) => self.vec3(v, "payload.com"),
                    None => Some([0.0; 3]),
                };
                let inertia = match &pl.inertia {
                    Some(i) => self.inertia(i, "payload.inertia", mass),
                    None => Some(Inertia::ZERO),
                };
                Payload {
                    mass: mass.unwrap_or(0.0),
                    com: com.unwrap_or([0.0; 3]),
                    inertia: inertia.unwrap_or(Inertia::ZERO),
                }
            }
        }
    }

    /// The named poses that are valid (one value per joint, within the joint's limits).
    /// Named poses, each within the limits of `joints` (name and position limits, base to
    /// tool).
    fn poses(
        &mut self,
        raw: Option<&Spanned<RawMap<RawVec>>>,
        joints: &[(String, Option<[f64; 2]>)],
    ) -> Vec<Pose> {
        let mut poses = Vec::new();
        if let Some(sp) = raw {
            let n = joints.len();
            for (name, values) in &sp.value.0 {
                let path = format!("poses.{}", clip(&name.value));
                if name.value.trim().is_empty() {
                    self.error(
                        name,
                        &path,
                        "pose name is empty".to_owned(),
                        Some("name each pose, e.g. `home`"),
                    );
                    continue;
                }
                if let Some((message, help)) = name_problem(&name.value, "pose") {
                    self.error(name, &path, message, Some(&help));
                    continue;
                }
                let Some(q) = self.vector(values, &path, n) else {
                    continue;
                };
                let mut inside = true;
                for (i, (x, (joint, limits))) in q.iter().zip(joints).enumerate() {
                    if let Some([lo, hi]) = *limits
                        && !(lo..=hi).contains(x)
                    {
                        self.error(
                            &values.value[i],
                            &format!("{path}[{i}]"),
                            format!(
                                "pose value {} rad is outside the limits [{}, {}] of joint `{}`",
                                num(*x),
                                num(lo),
                                num(hi),
                                clip(joint)
                            ),
                            Some("a named pose must be reachable: keep it within `q_limits`"),
                        );
                        inside = false;
                    }
                }
                if inside {
                    poses.push(Pose {
                        name: name.value.clone(),
                        q,
                    });
                }
            }
        }
        poses
    }
}

/// Checks `raw` (parsed from `text`, the contents of `file`) and builds the [`Robot`]. A
/// `urdf:` path is relative to the directory of `file`.
///
/// Returns every problem found, sorted in file order.
pub fn validate(raw: &RawRobot, text: &str, file: &str) -> Result<Robot, SpecErrors> {
    let dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    validate_in(raw, text, file, dir)
}

/// [`validate`], with a `urdf:` path relative to `dir`.
pub fn validate_in(
    raw: &RawRobot,
    text: &str,
    file: &str,
    dir: &std::path::Path,
) -> Result<Robot, SpecErrors> {
    let mut c = Checker {
        file,
        text,
        errors: Vec::new(),
    };
    // Problems in the URDF a description points to: located in that file, after this one's.
    let mut urdf_errors = Vec::new();
    c.robot_name(&raw.name);
    let gravity = match &raw.gravity {
        Some(g) => c.vec3(g, "gravity").unwrap_or(DEFAULT_GRAVITY),
        None => DEFAULT_GRAVITY,
    };
    let (convention, joints, limits) = match &raw.urdf {
        None => {
            c.dh_only(raw);
            let convention = match raw.dh_convention.as_ref().map(|c| c.value) {
                Some(RawConvention::Modified) => DhConvention::Modified,
                _ => DhConvention::Standard,
            };
            let (joints, limits) = match &raw.joints {
                Some(js) => {
                    let limits = js
                        .value
                        .iter()
                        .map(|j| {
                            let q = j.value.q_limits.as_ref().and_then(|ql| {
                                match ql.value.as_slice() {
                                    [lo, hi] if lo.value < hi.value => Some([lo.value, hi.value]),
                                    _ => None,
                                }
                            });
                            (j.value.name.value.clone(), q)
                        })
                        .collect();
                    (c.joints(js), limits)
                }
                None => (Vec::new(), Vec::new()),
            };
            (convention, joints, limits)
        }
        Some(u) => {
            let joints = match c.urdf_arm(raw, u, dir) {
                Ok(j) => j,
                Err(e) => {
                    urdf_errors = e.errors;
                    Vec::new()
                }
            };
            let limits = joints
                .iter()
                .map(|j| (j.name.clone(), j.limits.q))
                .collect();
            (DhConvention::Modified, joints, limits)
        }
    };
    let cabinet = c.cabinet(raw.cabinet.as_ref());
    let payload = c.payload(raw.payload.as_ref());
    let tcp = match &raw.tcp {
        Some(t) => c.vec3(t, "tcp").unwrap_or([0.0; 3]),
        None => [0.0; 3],
    };
    let poses = if urdf_errors.is_empty() {
        c.poses(raw.poses.as_ref(), &limits)
    } else {
        Vec::new()
    };

    if c.errors.is_empty() && urdf_errors.is_empty() {
        Ok(Robot {
            name: raw.name.value.clone(),
            convention,
            gravity,
            joints,
            cabinet,
            payload,
            tcp,
            poses,
        })
    } else {
        c.errors.sort_by_key(|e| (e.line, e.column));
        c.errors.extend(urdf_errors);
        Err(SpecErrors { errors: c.errors })
    }
}
