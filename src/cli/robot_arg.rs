//! The `<robot>` argument every command takes: a shipped robot's name or a path to a YAML
//! description or a URDF file (`.urdf`).

use std::path::Path;

use robot_generated::Shipped;
use robot_spec::Robot;

use super::CliError;

/// A resolved `<robot>` argument.
#[derive(Debug)]
pub struct RobotArg {
    /// The validated description.
    pub robot: Robot,
    /// The shipped robot it names, or `None` for a file given by path (which has no generated
    /// closed-form model; commands use the numeric model for it).
    pub shipped: Option<&'static Shipped>,
    /// Where the description came from, for messages (`generated/robots/kr5_arc.yaml` or the
    /// path as given).
    pub source: String,
    /// For a URDF, the chain picked out of it (root, tip, merged links).
    pub urdf: Option<robot_spec::urdf::UrdfChain>,
}

/// The `--tip` and `--off-chain` options of the commands that take a URDF directly.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct UrdfArgs {
    /// For a URDF robot: the tip link, the end of the chain (default: the single leaf, or
    /// the end of the one longest chain of movable joints).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// For a URDF robot: what to do with links behind movable joints off the chain (a
    /// gripper's fingers): `refuse` the file, or lock those joints at 0 and `merge` the links
    /// as fixed bodies.
    #[arg(long, value_name = "HOW", value_parser = ["refuse", "merge"])]
    pub off_chain: Option<String>,
}

impl UrdfArgs {
    fn options(&self) -> robot_spec::urdf::UrdfOptions {
        robot_spec::urdf::UrdfOptions {
            tip: self.tip.clone(),
            off_chain: self
                .off_chain
                .as_deref()
                .and_then(robot_spec::urdf::OffChain::parse)
                .unwrap_or_default(),
        }
    }

    fn given(&self) -> bool {
        self.tip.is_some() || self.off_chain.is_some()
    }
}

/// True when `arg` can only be meant as a path.
fn looks_like_path(arg: &str) -> bool {
    arg.contains('/')
        || arg.contains(std::path::MAIN_SEPARATOR)
        || Path::new(arg)
            .extension()
            .is_some_and(|e| e == "yaml" || e == "yml" || e.eq_ignore_ascii_case("urdf"))
}

/// Resolves `arg`: a shipped robot's name (`kr5_arc`), else a path to a YAML or URDF file.
///
/// A name takes precedence over a file of the same name in the working directory, unless the
/// argument looks like a path (contains a `/` or ends in `.yaml`/`.yml`/`.urdf`). Errors:
/// every problem in the description, or an unknown name with the shipped names and a
/// suggestion.
pub fn resolve(arg: &str) -> Result<RobotArg, CliError> {
    resolve_with(arg, &UrdfArgs::default())
}

/// [`resolve`], a URDF's chain picked with `urdf` (given for anything else, it is an error).
pub fn resolve_with(arg: &str, urdf: &UrdfArgs) -> Result<RobotArg, CliError> {
    let path = Path::new(arg);
    if robot_spec::urdf::is_urdf_path(path) {
        if path.exists() {
            robot_energy::caps::check_input_file(path, "robot description", u64::MAX, None)
                .map_err(|e| CliError::Input(format!("error: {e}")))?;
        }
        let u = robot_spec::urdf::load(path, &urdf.options())?;
        return Ok(RobotArg {
            robot: u.robot,
            shipped: None,
            source: arg.to_owned(),
            urdf: Some(u.chain),
        });
    }
    if urdf.given() {
        return Err(CliError::Input(format!(
            "error: --tip and --off-chain apply to a URDF robot, and `{}` is not a `.urdf` file\n  = help: drop them, or give the path to a URDF",
            arg.escape_debug()
        )));
    }
    if !looks_like_path(arg)
        && let Some(shipped) = robot_generated::find(arg)
    {
        let source = format!("generated/{}", shipped.file);
        let robot = robot_spec::load_str(shipped.yaml, &source)?;
        return Ok(RobotArg {
            robot,
            shipped: Some(shipped),
            source,
            urdf: None,
        });
    }
    if looks_like_path(arg) || path.exists() {
        // A FIFO without a writer would block the read forever and a device never ends:
        // only regular files are opened (the parser's budgets bound their size).
        if path.exists() {
            robot_energy::caps::check_input_file(path, "robot description", u64::MAX, None)
                .map_err(|e| CliError::Input(format!("error: {e}")))?;
        }
        let robot = robot_spec::load(path)?;
        return Ok(RobotArg {
            robot,
            shipped: None,
            source: arg.to_owned(),
            urdf: None,
        });
    }
    let names: Vec<&str> = robot_generated::ROBOTS.iter().map(|r| r.name).collect();
    let list = names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let suggestion = robot_spec::error::nearest(arg, &names)
        .map(|n| format!("did you mean `{n}`? "))
        .unwrap_or_default();
    Err(CliError::Input(format!(
        "error: unknown robot `{}`: not a shipped robot and no such file\n  = help: {suggestion}shipped robots: {list}; or give the path to a YAML description or a URDF",
        arg.escape_debug()
    )))
}
