//! The robot description of robot-energy, and everything that can be done with it at build or
//! run time without proc-macro machinery.
//!
//! The pipeline, one module per phase:
//! - [`parse`]: YAML text to a raw, span-carrying description;
//! - [`schema`]: the file format as data (one table per mapping: fields, kinds, units,
//!   required, defaults, docs), which drives the field checks and the messages;
//! - [`validate`]: raw description to a checked [`Robot`] (SI units, all physics checks),
//!   reporting every problem with file, line, column and key path ([`error`]);
//! - [`numeric`]: the numeric reference model of any [`Robot`], built at run time;
//! - [`sym`]: the symbolic engine (hash-consed expression arena, simplification,
//!   differentiation, common-subexpression elimination);
//! - [`urdf`]: a URDF file to a [`Robot`] whose joints carry their frames;
//! - [`derive`](mod@derive): closed-form kinematics and dynamics of a [`Robot`] as symbolic
//!   expressions, with their operation counts.
//!
//! Turning those expressions into Rust is the separate `robot-emit` crate (the body of the
//! `robot!` macro), so that this crate, and a program that loads robots at run time, does not
//! depend on `proc-macro2`, `quote` or `syn`.
//!
//! Start with [`load`] (file to [`Robot`]) and [`numeric::NumericModel`].
#![deny(missing_docs)]

pub mod derive;
pub mod error;
pub mod model;
pub mod numeric;
pub mod parse;
pub mod schema;
pub mod sym;
pub mod urdf;
pub mod validate;

pub use error::{Source, Span, SpecError, SpecErrors};
pub use model::{DhConvention, Joint, JointFrame, JointKind, Link, Pose, Pose3, Robot};
pub use robot_core::{
    Cabinet, DcLink, Drive, Inertia, Inverter, JointFriction, JointLimits, Motor, Payload,
};

/// Reads, parses and validates the robot description at `path`: a robot YAML, or a URDF
/// (extension `.urdf`, read by [`urdf::load`] with the default chain).
///
/// Errors name the file as `path` displays; a file that cannot be read, or is larger than
/// [`parse::MAX_INPUT_BYTES`], is rejected before parsing.
pub fn load(path: &std::path::Path) -> Result<Robot, SpecErrors> {
    if urdf::is_urdf_path(path) {
        return urdf::load(path, &urdf::UrdfOptions::default()).map(|u| u.robot);
    }
    let file = path.display().to_string();
    let text = read_text(path, &file)?;
    load_str(&text, &file)
}

/// The UTF-8 text of the file at `path` (named `file` in errors), refused before reading when
/// larger than [`parse::MAX_INPUT_BYTES`].
pub(crate) fn read_text(path: &std::path::Path, file: &str) -> Result<String, SpecErrors> {
    use std::io::Read as _;
    let file = file.to_owned();
    let too_large = |len: u64| -> SpecErrors {
        SpecError::without_location(
            &file,
            format!(
                "file is too large: {len} bytes, the limit is {} bytes",
                parse::MAX_INPUT_BYTES
            ),
            Some("a robot description is a few KiB of YAML; is this the right file?".to_owned()),
        )
        .into()
    };
    // The size is checked before reading, so a huge file costs no memory.
    let meta = std::fs::metadata(path).map_err(|e| SpecErrors::io(&file, &e))?;
    if meta.len() > parse::MAX_INPUT_BYTES as u64 {
        return Err(too_large(meta.len()));
    }
    // Read at most one byte past the limit: a special file (`/dev/zero`, a pipe) reports no
    // size, and a file may grow after the check.
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            f.take(parse::MAX_INPUT_BYTES as u64 + 1)
                .read_to_end(&mut bytes)
        })
        .map_err(|e| SpecErrors::io(&file, &e))?;
    if bytes.len() > parse::MAX_INPUT_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        SpecErrors::from(SpecError::without_location(
            &file,
            format!(
                "`{file}` is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
            Some("save the description as UTF-8".to_owned()),
        ))
    })?;
    Ok(text)
}

/// Parses and validates a robot description given as text; `file` names it in errors.
///
/// ```
/// let yaml = "
/// name: pendulum
/// dh_convention: standard
/// joints:
///   - name: q1
///     a: 0.5
///     alpha: 0.0
///     d: 0.0
///     link: {mass: 1.0, com: [-0.25, 0, 0], inertia: {xx: 0, yy: 0.02, zz: 0.02, xy: 0, xz: 0, yz: 0}}
/// ";
/// let robot = robot_spec::load_str(yaml, "pendulum.yaml").unwrap();
/// assert_eq!(robot.dof(), 1);
/// assert_eq!(robot.gravity, [0.0, 0.0, -9.81]);
/// ```
pub fn load_str(text: &str, file: &str) -> Result<Robot, SpecErrors> {
    let raw = parse::parse_str(text, file)?;
    validate::validate(&raw, text, file)
}

/// [`load_str`] for a description that lives in the directory `dir` (where its `urdf:` path,
/// if any, is read from; errors still name files relative to `file`).
pub fn load_str_in(text: &str, file: &str, dir: &std::path::Path) -> Result<Robot, SpecErrors> {
    let raw = parse::parse_str(text, file)?;
    validate::validate_in(&raw, text, file, dir)
}
