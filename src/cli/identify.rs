//! `robot-energy identify <robot> <log.csv>... --out calibrated.yaml`: fits the robot file's
//! inertial, friction and drive loss parameters to recorded motions and writes the
//! calibrated robot file (docs/identification.md; JSON keys in docs/cli-json.md).

use std::path::{Path, PathBuf};

use serde_json::json;

use robot_energy::energy::Regen;
use robot_energy::identify::{self, Identification, IdentifyOptions, files};
use robot_energy::recorded::energy::Comparison;
use robot_energy::recorded::{self, RecordedMotion, RecordedOptions};

use super::motion_arg::parse_regen;
use super::{CliError, num, robot_arg};

/// Identify a robot's parameters from recorded motions and write a calibrated robot file.
///
/// Torque (`tau_<joint>`) and current (`iq_<joint>`) columns give the base inertial
/// parameters and the friction (weighted least squares); an electrical power column
/// (`power_w`) gives the drive loss parameters (auxiliary power, winding resistances,
/// inverter threshold). See docs/identification.md.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`) or the path to a YAML robot description or a
    /// URDF: the nominal values, and what stays when the logs do not determine a parameter.
    /// A robot whose arm comes from a URDF is written as a URDF of its chain beside `--out`
    /// (same name, extension `.urdf`) and the robot YAML `--out` naming it.
    pub robot: String,
    /// Logs to fit (CSV, docs/recorded-format.md).
    #[arg(required = true, num_args = 1..)]
    pub logs: Vec<PathBuf>,
    /// A log not used in the fit, on which the calibrated robot's residuals are reported.
    #[arg(long)]
    pub holdout: Option<PathBuf>,
    /// Where to write the calibrated robot description (YAML; for a URDF arm also the URDF
    /// beside it).
    #[arg(long)]
    pub out: PathBuf,
    /// Window of the smoothing differentiator for speeds and accelerations the logs lack,
    /// samples (odd, at least 5).
    #[arg(long, default_value_t = recorded::smooth::DEFAULT_WINDOW)]
    pub window: usize,
    /// Most samples read from one log.
    #[arg(long, default_value_t = recorded::MAX_RECORDED_SAMPLES)]
    pub max_samples: usize,
    /// Use every N-th sample in the fits (the derivatives use all).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub stride: u64,
    /// Regeneration policy of the cabinet behind a `power_w` column: `net`, `none` or an
    /// efficiency in [0, 1].
    #[arg(long, default_value = "net", allow_hyphen_values = true, value_parser = parse_regen)]
    pub regen: Regen,
    /// Seed of the random states that find the base parameters.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A joint's torque and current samples below this speed are not fitted, rad/s (near
    /// rest friction leaves the Coulomb-plus-viscous model).
    #[arg(long, default_value_t = identify::DEFAULT_MIN_SPEED)]
    pub min_speed: f64,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
}

fn load(
    path: &Path,
    names: &[String],
    ropts: &RecordedOptions,
) -> Result<RecordedMotion, CliError> {
    let m = recorded::load(path, names, ropts).map_err(|e| CliError::Input(e.to_string()))?;
    if !m.log.ignored.is_empty() {
        super::note(&format!(
            "note: {}: columns not read: {}",
            path.display(),
            m.log.ignored.join(", ")
        ));
    }
    Ok(m)
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let arg = robot_arg::resolve(&args.robot)?;
    let robot = &arg.robot;
    let names: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
    let ropts = RecordedOptions {
        window: args.window,
        max_samples: args.max_samples,
    };
    let mut inputs: Vec<&Path> = args.logs.iter().map(PathBuf::as_path).collect();
    if let Some(h) = &args.holdout {
        inputs.push(h);
    }
    if arg.shipped.is_none() {
        inputs.push(Path::new(&arg.source));
    }
    // A description that takes its arm from a URDF: that file is read too.
    let referenced = referenced_urdf(&arg);
    if let Some(u) = &referenced {
        inputs.push(u.as_path());
    }
    let (mut out, file_name) = robot_energy::output::OutputSet::for_file(&args.out)
        .map_err(|e| CliError::Input(e.to_string()))?;
    let urdf_name = files::urdf_name_beside(&file_name);
    let mut written = vec![args.out.clone()];
    if robot.has_joint_frames() {
        written.push(args.out.with_file_name(&urdf_name));
    }
    for i in &inputs {
        out.protect(i);
        // Refused before the work, not after it.
        for w in &written {
            if let (Ok(a), Ok(b)) = (std::fs::canonicalize(w), std::fs::canonicalize(i))
                && a == b
            {
                return Err(CliError::Input(format!(
                    "error: --out {}: {} is an input of this run; choose another file{}",
                    args.out.display(),
                    if *w == args.out {
                        "that file".to_owned()
                    } else {
                        format!("the URDF written beside it, {},", w.display())
                    },
                    if *w == args.out {
                        ""
                    } else {
                        " name (the URDF takes its stem)"
                    }
                )));
            }
        }
    }
    let logs: Vec<RecordedMotion> = args
        .logs
        .iter()
        .map(|p| load(p, &names, &ropts))
        .collect::<Result<_, _>>()?;
    let shown: Vec<String> = args.logs.iter().map(|p| p.display().to_string()).collect();
    let holdout = match &args.holdout {
        Some(p) => Some((p.display().to_string(), load(p, &names, &ropts)?)),
        None => None,
    };
    let pairs: Vec<(&str, &RecordedMotion)> =
        shown.iter().map(String::as_str).zip(logs.iter()).collect();
    let opts = IdentifyOptions {
        payload: None,
        regen: args.regen,
        stride: args.stride as usize,
        seed: args.seed,
        min_speed: args.min_speed,
    };
    if !(args.min_speed.is_finite() && args.min_speed >= 0.0) {
        return Err(CliError::Input(format!(
            "error: --min-speed: a speed >= 0 rad/s, got {}",
            args.min_speed
        )));
    }
    let id = identify::identify(
        robot,
        &pairs,
        holdout.as_ref().map(|(n, m)| (n.as_str(), m)),
        &opts,
    )
    .map_err(|e| CliError::Input(e.to_string()))?;
    let (yaml, urdf) =
        identify::yaml::write_with_urdf(&id.robot, &identify::notes(&id, &arg.source), &urdf_name)
            .map_err(|e| CliError::Input(format!("error: {e}")))?;
    // The files must load like any other; a failure here is a bug, reported as such.
    files::load_written(
        &yaml,
        urdf.as_deref(),
        &urdf_name,
        &args.out.display().to_string(),
    )
    .map_err(|e| {
        CliError::Failed(format!(
            "error: the calibrated description does not validate (a bug, please report):\n{e}"
        ))
    })?;
    if let Some(u) = &urdf {
        super::stage(&mut out, &urdf_name, u.as_bytes())?;
    }
    super::stage(&mut out, &file_name, yaml.as_bytes())?;
    super::commit(out)?;
    let urdf_out = urdf.as_ref().map(|_| args.out.with_file_name(&urdf_name));
    for n in &id.notes {
        super::note(&format!("note: {n}"));
    }
    if args.json {
        let mut doc = robot_energy::report::identification_json(&id);
        doc["robot"] = json!(robot.name);
        doc["nominal"] = json!(arg.source);
        doc["out"] = json!(args.out.display().to_string());
        doc["out_urdf"] = json!(urdf_out.as_ref().map(|p| p.display().to_string()));
        super::print(&super::json_text(&doc))
    } else {
        super::print(&text(&id, &arg.source, &args.out, urdf_out.as_deref()))
    }
}

/// The URDF a robot YAML takes its arm from (`urdf:`), as a path.
fn referenced_urdf(arg: &robot_arg::RobotArg) -> Option<PathBuf> {
    if arg.shipped.is_some() || arg.urdf.is_some() {
        return None;
    }
    files::referenced_urdf(Path::new(&arg.source))
}

fn text(id: &Identification, nominal: &str, out: &Path, urdf: Option<&Path>) -> String {
    let mut s = match urdf {
        Some(u) => format!(
            "identified from the nominal {nominal}; wrote {} and the chain it names, {}\n",
            out.display(),
            u.display()
        ),
        None => format!(
            "identified from the nominal {nominal}; wrote {}\n",
            out.display()
        ),
    };
    if let Some(r) = &id.rigid {
        s.push_str(&format!(
            "\ntorque/current fit: {} rows, condition number {} (weighted, column-normalised)\n",
            r.rows,
            num(r.condition)
        ));
    }
    if let Some(p) = &id.power {
        s.push_str(&format!(
            "power fit: {} samples, condition number {}, residual RMSE {} W\n",
            p.rows,
            num(p.condition),
            num(p.rmse_w)
        ));
    }
    let rows: Vec<Vec<String>> = id
        .parameters()
        .into_iter()
        .map(|p| {
            vec![
                p.name.clone(),
                num(p.nominal),
                num(p.value),
                if p.identified { num(p.std) } else { "-".into() },
                if p.identified {
                    "identified".into()
                } else {
                    "nominal (not determined)".into()
                },
            ]
        })
        .collect();
    s.push('\n');
    s.push_str(&super::table(
        &["parameter", "nominal", "value", "std", "status"],
        &rows,
    ));
    let rows: Vec<Vec<String>> = id
        .checks
        .iter()
        .map(|c| {
            let f = |c: &Comparison| {
                let mut v = Vec::new();
                if let Some(t) = &c.torque {
                    v.push(format!("{} N m", num(t.rmse)));
                }
                if let Some(t) = &c.current {
                    v.push(format!("{} A", num(t.rmse)));
                }
                if let Some(p) = &c.power {
                    v.push(format!("{} W", num(p.rmse_w)));
                }
                v.join(", ")
            };
            vec![
                c.file.clone(),
                if c.held_out { "held out" } else { "fitted" }.into(),
                f(&c.nominal),
                f(&c.calibrated),
            ]
        })
        .collect();
    s.push_str("\nresidual RMSE per log\n");
    s.push_str(&super::table(
        &["log", "use", "nominal robot", "calibrated robot"],
        &rows,
    ));
    if let Some(c) = &id.consistency {
        let adjusted: Vec<String> = c
            .links
            .iter()
            .filter(|l| l.adjusted)
            .map(|l| (l.joint + 1).to_string())
            .collect();
        s.push_str(&format!(
            "\nphysical consistency: links by construction (positive mass, triangle \
             inequality); they reproduce the identified base parameters to {} standard \
             deviations RMS (worst {}); links adjusted: {}\n",
            num(c.rms_sigma),
            num(c.worst_sigma.0),
            if adjusted.is_empty() {
                "none".to_owned()
            } else {
                adjusted.join(", ")
            }
        ));
    }
    s
}
