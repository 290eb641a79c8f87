//! `robot-energy simulate <robot> --from .. --to .. --duration T`: the full drive simulation
//! (arm, PMSM drives, cascade controllers, inverter limit), its energy from the simulated
//! voltages and currents, and the comparison with the algebraic evaluator.

use std::path::PathBuf;

use serde_json::json;

use robot_energy::simulate::{Command, SimResult, Simulator, Trace};

use super::motion_arg::{MotionArgs, duration};
use super::plot::{Curve, Panel, chart, panels};
use super::report::{energy_json, energy_text};
use super::session::Session;
use super::sim_args::SimArgs;
use super::{CliError, num, table};

/// Full drive simulation of one motion: currents, voltages, torques, energy (Eq. 14)
///
/// The arm's dynamics and every PMSM drive are integrated together, each drive with field-oriented current control (PI on i_d and i_q
/// with decoupling), speed and position loops with torque feed-forward, and an inverter
/// limited to U_dc/sqrt(3). The energy comes from the simulated voltages and currents
/// (3/2 sum(u_d i_d + u_q i_q)); the algebraic evaluator's energy is printed beside it.
/// With --out, writes trace.csv and charts (SVG and PNG) of i_q and tau_e per drive, the
/// tracking error and the bus power. Exit code 1 when a drive hits a limit (the report is still printed), 2 for bad
/// input.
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
    #[command(flatten)]
    pub sim: SimArgs,
    /// Directory for `trace.csv` and the charts (created if missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON (the `energy` command's keys plus a `simulation` object; see
    /// docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
}

fn input(e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("error: {e}"))
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let session = Session::new(&args.robot, &args.motion)?;
    let m = session.model();
    let t = duration(&args.duration, "--duration")?;
    let mut config = args.sim.config(&session.opts)?;
    // The algebraic evaluator checks the motion (poses, limits) and gives the comparison.
    let mut sweeper = session.sweeper()?;
    let point = sweeper.point(t).map_err(input)?;
    let Some(alg) = point.report else {
        return Err(CliError::Failed(format!(
            "error: the motion is infeasible in {t} s: {}",
            point.reason
        )));
    };
    let traj = sweeper.trajectory(t).map_err(input)?;
    // A configuration the simulator rejects is bad input; a failure while running is not.
    let mut sim = Simulator::new(m, Command::Track(&traj), &config).map_err(input)?;
    if args.out.is_some() || args.sim.decimate.is_some() {
        config.decimation = args.sim.decimate.unwrap_or((sim.steps() / 2000).max(1));
        sim = Simulator::new(m, Command::Track(&traj), &config).map_err(input)?;
    }
    let started = std::time::Instant::now();
    let r = sim
        .run()
        .map_err(|e| CliError::Failed(format!("error: {e}")))?;
    let wall = started.elapsed().as_secs_f64();
    let names: Vec<String> = (0..m.dof())
        .map(|i| m.joint_name(i).unwrap_or("?").to_string())
        .collect();
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let failed = |e: std::io::Error| {
            CliError::Failed(format!("error: cannot write into {}: {e}", dir.display()))
        };
        std::fs::create_dir_all(dir).map_err(failed)?;
        let csv = dir.join("trace.csv");
        let file = std::fs::File::create(&csv).map_err(failed)?;
        r.trace
            .write_csv(std::io::BufWriter::new(file), &names)
            .map_err(failed)?;
        files.push(csv);
        files.extend(charts(
            &r.trace,
            &names,
            &format!("{}, T = {} s", m.name(), num(t)),
            dir,
        )?);
    }
    let diff = r.energy.energy_j - alg.energy_j;
    let rel = if alg.energy_j != 0.0 {
        100.0 * diff / alg.energy_j.abs()
    } else {
        0.0
    };
    if args.json {
        let mut doc = energy_json(&r.report);
        session.tag_json(&mut doc);
        doc["method"] = json!("simulate");
        doc["simulation"] = simulation_json(&r, &alg.energy_j, diff, rel, &files);
        super::print(&super::json_text(&doc))?;
    } else {
        let mut s = format!(
            "{}, {} s, {} profile, full drive simulation\n",
            session.heading(),
            num(t),
            session.profile.name(),
        );
        s.push_str(&format!(
            "  {} RK4 steps of {} s in {} s wall; current/speed/position loops {} / {} / {} \
             rad/s (joint 1)\n",
            r.steps,
            num(r.step_s),
            num(wall),
            num(r.gains[0].current_bandwidth),
            num(r.gains[0].speed_bandwidth),
            num(r.gains[0].kp_position),
        ));
        s.push_str(&energy_text(&r.report));
        s.push_str(&format!(
            "\n  magnetic energy change {} J; max tracking error {} rad\n",
            num(r.energy.magnetic_j),
            num(r.max_tracking_error)
        ));
        s.push_str(&format!(
            "  algebraic evaluator (i_d = 0, di_q/dt neglected): {} J; simulated - algebraic = \
             {} J ({} %)\n",
            num(alg.energy_j),
            num(diff),
            num(rel)
        ));
        let rows: Vec<Vec<String>> = r
            .drives
            .iter()
            .enumerate()
            .map(|(j, d)| {
                vec![
                    names[j].clone(),
                    num(d.max_tracking_error),
                    num(d.max_voltage_demand),
                    num(d.max_current_demand),
                    yes(d.voltage_limit_hit),
                    yes(d.current_limit_hit),
                ]
            })
            .collect();
        s.push_str("\ncontrol per drive\n");
        s.push_str(&table(
            &[
                "joint",
                "max error rad",
                "voltage demand V",
                "current demand A",
                "U limit hit",
                "I limit hit",
            ],
            &rows,
        ));
        for f in &files {
            s.push_str(&format!("wrote {}\n", f.display()));
        }
        super::print(&s)?;
    }
    if r.feasible {
        Ok(())
    } else {
        Err(super::report::infeasible(
            t,
            &r.report.violations,
            args.json,
        ))
    }
}

/// `i_q.*` (with its reference) and `tau_e.*` per drive (the paper's Figs. 7-8),
/// `tracking_error.*` (`q_ref - q`, mrad or urad), one panel per joint, and `bus_power.*`, as SVG
/// and PNG; returns the paths written. `title` names the robot and the duration.
fn charts(
    trace: &Trace,
    names: &[String],
    title: &str,
    dir: &std::path::Path,
) -> Result<Vec<PathBuf>, CliError> {
    let n = trace.n;
    let series = |v: &[f64], j: usize| -> Vec<(f64, f64)> {
        (0..trace.len())
            .map(|k| (trace.t[k], v[k * n + j]))
            .collect()
    };
    let per_joint = |y_label: &str, curves: &dyn Fn(usize) -> Vec<Curve>| -> Vec<Panel> {
        (0..n)
            .map(|j| Panel {
                title: names[j].clone(),
                y_label: y_label.to_owned(),
                curves: curves(j),
                zero_line: true,
            })
            .collect()
    };
    // The error in mrad, or in urad when it stays below a milliradian.
    let largest = trace
        .q_ref
        .iter()
        .zip(&trace.q)
        .map(|(r, q)| (r - q).abs())
        .fold(0.0, f64::max);
    let (scale, unit) = if largest < 1e-3 {
        (1e6, "error [urad]")
    } else {
        (1e3, "error [mrad]")
    };
    let error: Vec<f64> = trace
        .q_ref
        .iter()
        .zip(&trace.q)
        .map(|(r, q)| scale * (r - q))
        .collect();
    let list = [
        (
            "i_q",
            "q-axis current per drive",
            per_joint("i_q [A]", &|j| {
                vec![
                    Curve::line("i_q", series(&trace.i_q, j)),
                    Curve::line("reference", series(&trace.i_q_ref, j)),
                ]
            }),
        ),
        (
            "tau_e",
            "electromagnetic torque per drive (motor side)",
            per_joint("tau_e [N m]", &|j| {
                vec![Curve::line("", series(&trace.tau_e, j))]
            }),
        ),
        (
            "tracking_error",
            "tracking error q_ref - q",
            per_joint(unit, &|j| vec![Curve::line("", series(&error, j))]),
        ),
    ];
    let mut out = Vec::new();
    for (stem, what, p) in list {
        panels(dir, stem, &format!("{title}: {what}"), "t [s]", &p)?;
        out.push(dir.join(format!("{stem}.svg")));
        out.push(dir.join(format!("{stem}.png")));
    }
    let bus = vec![Curve::line(
        "",
        trace
            .t
            .iter()
            .copied()
            .zip(trace.bus_power.iter().copied())
            .collect(),
    )];
    chart(
        dir,
        "bus_power",
        &format!("{title}: total input power of the drives"),
        "t [s]",
        "P [W]",
        bus,
    )?;
    out.push(dir.join("bus_power.svg"));
    out.push(dir.join("bus_power.png"));
    Ok(out)
}

fn yes(b: bool) -> String {
    if b { "yes" } else { "no" }.to_string()
}

fn simulation_json(
    r: &SimResult,
    algebraic_j: &f64,
    diff: f64,
    rel: f64,
    files: &[PathBuf],
) -> serde_json::Value {
    // No wall time here: the same command must give the same bytes (the text output has it).
    json!({
        "step_s": r.step_s,
        "steps": r.steps,
        "net_j": r.energy.net_j,
        "magnetic_j": r.energy.magnetic_j,
        "rotor_j": r.energy.rotor_j,
        "max_tracking_error_rad": r.max_tracking_error,
        "algebraic_energy_j": algebraic_j,
        "difference_j": diff,
        "difference_pct": rel,
        "drives": r.drives.iter().enumerate().map(|(j, d)| json!({
            "joint": j + 1,
            "max_tracking_error_rad": d.max_tracking_error,
            "max_voltage_demand_v": d.max_voltage_demand,
            "max_current_a": d.max_current,
            "max_current_demand_a": d.max_current_demand,
            "max_motor_speed_radps": d.max_speed,
            "voltage_limit_hit": d.voltage_limit_hit,
            "current_limit_hit": d.current_limit_hit,
            "speed_limit_hit": d.speed_limit_hit,
        })).collect::<Vec<_>>(),
        "gains": r.gains,
        "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
    })
}
