//! `robot-energy ops <robot>`: what the `robot!` macro generates for a robot, in numbers.
//!
//! The counts come from the derived expressions (`robot_spec::derive`), which are what the
//! generated code computes, so the command needs no code generator. Only `--dump`, which
//! writes the generated source, needs it: the `codegen` feature links `robot-emit` (and
//! with it `proc-macro2`, `quote` and `syn`) into the binary.

use super::CliError;
use super::robot_arg::{self, UrdfArgs};

/// Print the operation counts of every function `robot!` generates for a robot (adds, muls,
/// divs, negations, sin_cos; before and after common-subexpression elimination), and
/// optionally write the generated Rust source to a file.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`) or the path to a YAML robot description or a
    /// URDF file.
    pub robot: String,
    /// Write the generated source (one line of tokens; run `rustfmt` on it to read) here.
    /// Needs a binary built with the `codegen` feature.
    #[arg(long, value_name = "FILE")]
    pub dump: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub urdf: UrdfArgs,
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let resolved = robot_arg::resolve_with(&args.robot, &args.urdf)?;
    let robot = &resolved.robot;
    let t0 = std::time::Instant::now();
    let dy = robot_spec::derive::derive(robot);
    let derive_ms = t0.elapsed().as_secs_f64() * 1e3;
    let mut out = dy.ops_table(&robot.name);
    out.push_str(&format!(
        "expression graph: {} nodes, derived in {derive_ms:.1} ms\n",
        dy.arena.len()
    ));
    if let Some(path) = &args.dump {
        out.push_str(&dump(&resolved, &dy, path)?);
    }
    super::print(&out)
}

#[cfg(feature = "codegen")]
fn dump(
    resolved: &robot_arg::RobotArg,
    dy: &robot_spec::derive::Dynamics,
    path: &std::path::Path,
) -> Result<String, CliError> {
    let t1 = std::time::Instant::now();
    let tokens = robot_emit::robot_tokens_from(&resolved.robot, dy, None);
    let text = tokens.to_string();
    let emit_ms = t1.elapsed().as_secs_f64() * 1e3;
    let (mut set, name) = robot_energy::output::OutputSet::for_file(path)
        .map_err(|e| CliError::Input(e.to_string()))?;
    // `ops arm.yaml --dump arm.yaml` must not replace the description with Rust.
    if resolved.shipped.is_none() {
        set.protect(std::path::Path::new(&resolved.source));
    }
    super::stage(&mut set, &name, text.as_bytes())?;
    super::commit(set)?;
    Ok(format!(
        "generated source: {} bytes written to {} (emitted in {emit_ms:.1} ms)\n",
        text.len(),
        path.display()
    ))
}

#[cfg(not(feature = "codegen"))]
fn dump(
    _resolved: &robot_arg::RobotArg,
    _dy: &robot_spec::derive::Dynamics,
    _path: &std::path::Path,
) -> Result<String, CliError> {
    Err(CliError::Input(
        "error: `--dump` needs the code generator, which this binary was built without\n  \
         = help: build with `--features codegen` to dump the source; without `--dump` the \
         op counts need no generator"
            .to_owned(),
    ))
}
