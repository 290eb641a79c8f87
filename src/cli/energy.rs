//! `robot-energy energy <robot> --from .. --to .. --duration T`: the energy of one motion.

use super::CliError;
use super::motion_arg::{MotionArgs, duration};
use super::report::{energy_json, energy_text};
use super::session::Session;

/// Energy of one motion (paper Eq. 18), its breakdown, and whether the drives can do it
///
/// The motion is joint-interpolated, all joints synchronised. Exit code 1 when the motion is infeasible
/// (the report is still printed), 2 for bad input.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`, generated code) or the path to a YAML robot
    /// description (numeric reference model).
    pub robot: String,
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Duration of the whole motion, s.
    #[arg(long, allow_hyphen_values = true)]
    pub duration: String,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let session = Session::new(&args.robot, &args.motion)?;
    let t = duration(&args.duration, "--duration")?;
    let p = session
        .sweeper()?
        .point(t)
        .map_err(|e| CliError::Input(format!("error: {e}")))?;
    let Some(r) = p.report.as_ref() else {
        return Err(CliError::Failed(format!(
            "error: the motion is infeasible in {t} s: {}",
            p.reason
        )));
    };
    if args.json {
        let mut doc = energy_json(r);
        session.tag_json(&mut doc);
        super::print(&super::json_text(&doc))?;
    } else {
        super::print(&format!(
            "{}, {} s, {} profile\n{}",
            session.heading(),
            super::num(t),
            session.profile.name(),
            energy_text(r)
        ))?;
    }
    if r.feasible {
        Ok(())
    } else {
        Err(super::report::infeasible(t, &r.violations, args.json))
    }
}
