//! The `<robot>` argument every command takes: a shipped robot's name or a path to a YAML
//! description.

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
}

/// True when `arg` can only be meant as a path.
fn looks_like_path(arg: &str) -> bool {
    arg.contains('/')
        || arg.contains(std::path::MAIN_SEPARATOR)
        || Path::new(arg)
            .extension()
            .is_some_and(|e| e == "yaml" || e == "yml")
}

/// Resolves `arg`: a shipped robot's name (`kr5_arc`), else a path to a YAML file.
///
/// A name takes precedence over a file of the same name in the working directory, unless the
/// argument looks like a path (contains a `/` or ends in `.yaml`/`.yml`). Errors: every
/// problem in the description, or an unknown name with the shipped names and a suggestion.
pub fn resolve(arg: &str) -> Result<RobotArg, CliError> {
    if !looks_like_path(arg)
        && let Some(shipped) = robot_generated::find(arg)
    {
        let source = format!("generated/{}", shipped.file);
        let robot = robot_spec::load_str(shipped.yaml, &source)?;
        return Ok(RobotArg {
            robot,
            shipped: Some(shipped),
            source,
        });
    }
    let path = Path::new(arg);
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
        "error: unknown robot `{}`: not a shipped robot and no such file\n  = help: {suggestion}shipped robots: {list}; or give the path to a YAML description",
        arg.escape_debug()
    )))
}
