//! `robot-energy excite <robot> --duration T --harmonics K --out excite.csv`: a periodic
//! excitation motion for identification, written as a log (docs/identification.md).

use std::path::PathBuf;

use serde_json::json;

use robot_energy::identify::excite::{ExciteOptions, excite};

use super::{CliError, num, robot_arg};

/// Make a periodic Fourier-series excitation motion (Swevers et al. 1997) inside the joint
/// limits and the drives' (motor speed, current, voltage), optimised for the condition number of the base regressor, and write it as a
/// log in the recorded format (run it on the arm, record torques, currents or power, then
/// `robot-energy identify`).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name or the path to a YAML robot description or a URDF.
    pub robot: String,
    /// Period of the motion, s.
    #[arg(long)]
    pub duration: f64,
    /// Harmonics of the Fourier series (2 to 50).
    #[arg(long, default_value_t = 5)]
    pub harmonics: usize,
    /// Where to write the motion (CSV: `t`, `q_`, `qd_`, `qdd_` per joint).
    #[arg(long)]
    pub out: PathBuf,
    /// Seed of the start point and the optimiser.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Candidates the optimiser tries.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(0..=100_000))]
    pub iterations: u64,
    /// Sample rate of the written motion, Hz.
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Periods written.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub periods: u64,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let arg = robot_arg::resolve(&args.robot)?;
    if !(args.rate.is_finite() && args.rate > 0.0 && args.rate <= 100_000.0) {
        return Err(CliError::Input(format!(
            "error: --rate: the sample rate must be in (0, 100000] Hz, got {}",
            args.rate
        )));
    }
    let samples = args.duration * args.periods as f64 * args.rate;
    if !(samples <= robot_energy::recorded::MAX_RECORDED_SAMPLES as f64) {
        return Err(CliError::Input(format!(
            "error: --duration, --periods, --rate: {} samples exceed the {} a log may have",
            num(samples),
            robot_energy::recorded::MAX_RECORDED_SAMPLES
        )));
    }
    let opts = ExciteOptions {
        period: args.duration,
        harmonics: args.harmonics,
        seed: args.seed,
        iterations: args.iterations as usize,
        ..Default::default()
    };
    let e = excite(&arg.robot, &opts).map_err(|m| CliError::Input(format!("error: {m}")))?;
    let names: Vec<String> = arg.robot.joints.iter().map(|j| j.name.clone()).collect();
    let csv = e.csv(&names, args.rate, args.periods as usize);
    let (mut out, file) = robot_energy::output::OutputSet::for_file(&args.out)
        .map_err(|e| CliError::Input(e.to_string()))?;
    if arg.shipped.is_none() {
        out.protect(std::path::Path::new(&arg.source));
    }
    super::stage(&mut out, &file, csv.as_bytes())?;
    super::commit(out)?;
    if args.json {
        let mut doc = robot_energy::report::excitation_json(&e, args.harmonics, &names);
        doc["robot"] = json!(arg.robot.name);
        doc["out"] = json!(args.out.display().to_string());
        super::print(&super::json_text(&doc))
    } else {
        let n = names.len();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        e.eval(0.0, &mut q, &mut qd, &mut qdd);
        let limit = |x: f64, m: Option<f64>| match m {
            Some(m) => format!("{} / {}", num(x), num(m)),
            None => num(x),
        };
        let rows: Vec<Vec<String>> = e
            .peaks
            .iter()
            .zip(&names)
            .map(|(p, nm)| {
                vec![
                    nm.clone(),
                    limit(p.joint_speed, Some(p.joint_speed_max)),
                    limit(p.motor_speed, p.motor_speed_max),
                    num(p.motor_torque),
                    limit(p.current, p.current_max),
                    limit(p.voltage, p.voltage_max),
                ]
            })
            .collect();
        let table = super::table(
            &[
                "joint",
                "speed / limit",
                "motor rad/s / limit",
                "motor N m",
                "current A / limit",
                "voltage V / limit",
            ],
            &rows,
        );
        super::print(&format!(
            "excitation of {} for {} base parameters: period {} s, {} harmonics; condition \
             number {} (start {}, {} candidates)\nstarts at rest at q = {}\nwrote {}\n\n\
             peaks along the motion (drive model, the file's payload; the motion keeps to 95 % \
             of each limit):\n{table}",
            arg.robot.name,
            e.base_parameters,
            num(e.period),
            args.harmonics,
            num(e.condition),
            num(e.initial_condition),
            e.evaluations,
            super::vec_str(&q),
            args.out.display()
        ))
    }
}
