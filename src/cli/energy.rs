//! `robot-energy energy <robot> --from .. --to .. --duration T`: the energy of one motion;
//! `--trajectory log.csv`: of a recorded one.

use super::CliError;
use super::motion_arg::{MotionArgs, duration};
use super::report::{energy_json, energy_text};
use super::session::Session;

/// Energy of one motion (paper Eq. 18), its breakdown, and whether the drives can do it
///
/// The motion is joint-interpolated, all joints synchronised; or, with `--trajectory`, a
/// recorded motion (CSV, docs/recorded-format.md), compared with its measured torques,
/// currents or power when the log has them. Exit code 1 when the motion is infeasible (the
/// report is still printed), 2 for bad input.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`, generated code) or the path to a YAML robot
    /// description (numeric reference model).
    pub robot: String,
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Duration of the whole motion, s (not with `--trajectory`).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "trajectory"
    )]
    pub duration: Option<String>,
    /// A recorded motion instead of a planned one: a CSV log with `t` and `q_<joint>` columns
    /// (docs/recorded-format.md).
    #[arg(long, conflicts_with_all = ["duration", "from", "to", "via", "profile",
        "accel_fraction", "jerk_fraction"])]
    pub trajectory: Option<std::path::PathBuf>,
    /// `--trajectory`: window of the smoothing differentiator that gives the speeds and
    /// accelerations the log lacks, samples (odd, at least 5).
    #[arg(long, requires = "trajectory", default_value_t = robot_energy::recorded::smooth::DEFAULT_WINDOW)]
    pub window: usize,
    /// `--trajectory`: most samples read from the log.
    #[arg(long, requires = "trajectory", default_value_t = robot_energy::recorded::MAX_RECORDED_SAMPLES)]
    pub max_samples: usize,
    /// `--trajectory`: write trace.csv and the plots (power, and measured against modelled
    /// torques and currents) into this directory.
    #[arg(long, requires = "trajectory")]
    pub out: Option<std::path::PathBuf>,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    if let Some(path) = &args.trajectory {
        return super::energy_recorded::run(&args, path);
    }
    let session = Session::new(&args.robot, &args.motion)?;
    let t = duration(args.duration.as_deref().unwrap_or_default(), "--duration")?;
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
