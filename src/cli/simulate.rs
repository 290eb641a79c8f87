//! `robot-energy simulate <robot> --from .. --to .. --duration T`: the full drive simulation
//! (arm, PMSM drives, cascade controllers, inverter limit), its energy from the simulated
//! voltages and currents, and the comparison with the algebraic evaluator.

use std::path::PathBuf;

use serde_json::json;

use robot_energy::progress::Progress;
use robot_energy::simulate::{Command, SimError, SimResult, Simulator, Structure, Trace, simulate};
use robot_energy::{caps, mass_matrix_check};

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
    /// Most integration steps (duration / step); a guard against a mistyped duration or step.
    #[arg(long, value_name = "N", default_value_t = robot_energy::caps::MAX_SIM_STEPS)]
    pub max_steps: u64,
}

fn input(e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("error: {e}"))
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let session = Session::new(&args.robot, &args.motion)?;
    let wrapped = super::sim_args::sim_model(session.model(), &session.opts);
    let m: &dyn robot_energy::RobotDynamics = &wrapped;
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
    // A singular joint-space inertia is a property of the file, not of the run: say which
    // joints before simulating.
    let payload = session.opts.payload.unwrap_or_else(|| m.default_payload());
    let n = m.dof();
    let (mut q0, mut qd0, mut qdd0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    traj.eval(0.0, &mut q0, &mut qd0, &mut qdd0);
    if let Some(why) = mass_matrix_check::diagnose(m, &q0, &payload).map_err(input)? {
        return Err(input(why));
    }
    let run_failed = |e: SimError| match e {
        // Between states the inertia check above did not see.
        SimError::SingularMassMatrix => input(format!(
            "{e} (the start pose is fine; check the links' inertias over the motion)"
        )),
        e => CliError::Failed(format!("error: {e}")),
    };
    let started = std::time::Instant::now();
    let r = match &config.structure {
        Structure::FeedForward => run_feed_forward(m, &traj, &mut config, &args, t, &run_failed)?,
        Structure::Paper(p) => {
            // Whole current-controller periods, each `substeps` RK4 steps.
            let periods = (t * p.current_rate_hz).round().max(1.0);
            let steps = periods * p.substeps as f64;
            caps::check_count(
                &format!(
                    "simulation steps ({} s at {} Hz, {} steps per period)",
                    num(t),
                    num(p.current_rate_hz),
                    p.substeps
                ),
                steps as u64,
                args.max_steps,
                Some("--max-steps"),
            )
            .map_err(input)?;
            if args.out.is_some() || args.sim.decimate.is_some() {
                let periods = periods as usize;
                config.decimation = args.sim.decimate.unwrap_or((periods / 2000).max(1));
                caps::check_count(
                    &format!("trace samples (periods / --decimate {})", config.decimation),
                    (periods / config.decimation) as u64,
                    caps::MAX_TRACE_SAMPLES,
                    Some("a larger --decimate"),
                )
                .map_err(input)?;
            }
            let progress = Progress::new(format!("simulating {} s", num(t)), 1);
            let r = simulate(m, Command::Track(&traj), &config).map_err(|e| match e {
                SimError::BadConfig(_) | SimError::TooManyJoints { .. } => input(e),
                e => run_failed(e),
            })?;
            progress.finish();
            r
        }
    };
    robot_energy::finite::check_sim_result(&r, m).map_err(input)?;
    let wall = started.elapsed().as_secs_f64();
    let names: Vec<String> = (0..m.dof())
        .map(|i| m.joint_name(i).unwrap_or("?").to_string())
        .collect();
    let mut files = Vec::new();
    if let Some(dir) = &args.out {
        let mut set = super::output_dir(dir, &session.inputs())?;
        set.write_with("trace.csv", |p| {
            let file = std::fs::File::create(p).map_err(|e| e.to_string())?;
            let mut w = std::io::BufWriter::new(file);
            r.trace
                .write_csv(&mut w, &names)
                .map_err(|e| e.to_string())?;
            std::io::Write::flush(&mut w).map_err(|e| e.to_string())
        })
        .map_err(|e| super::output_error(set.error_kind(), e))?;
        files.push(dir.join("trace.csv"));
        files.extend(charts(
            &r.trace,
            &names,
            &format!("{}, T = {} s", m.name(), num(t)),
            dir,
            &mut set,
        )?);
        super::commit(set)?;
    }
    let diff = r.energy.energy_j - alg.energy_j;
    let rel = robot_energy::report::relative_difference_pct(diff, alg.energy_j);
    if args.json {
        let mut doc = energy_json(&r.report);
        session.tag_json(&mut doc);
        doc["method"] = json!("simulate");
        let files: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        doc["simulation"] = robot_energy::report::simulation_json(&r, alg.energy_j, &files);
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
        if let Some(p) = &r.paper {
            s.push_str(&format!(
                "  paper structure ({} DC link, {} rectifier; speed / current loops sampled at {} / \
                 {} Hz, one sample delay): supply input {} J = source resistance {} J + chopper \
                 {} J + capacitor change {} J + drives' input (Eq. 14) {} J, through the supply \
                 efficiency; link voltage {} .. {} V; final tracking error {} rad\n",
                p.dc_link,
                if p.regenerative_rectifier { "regenerative" } else { "diode" },
                num(p.speed_rate_hz),
                num(p.current_rate_hz),
                num(p.supply_input_j),
                num(p.source_resistance_j),
                num(p.chopper_j),
                num(p.capacitor_j),
                num(p.motor_input_j),
                num(p.link_voltage_min_v),
                num(p.link_voltage_max_v),
                num(p.final_tracking_error)
            ));
        }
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

/// The feed-forward structure stepped here (for the progress line and the step-count guard).
fn run_feed_forward(
    m: &dyn robot_energy::RobotDynamics,
    traj: &robot_energy::trajectory::Trajectory,
    config: &mut robot_energy::simulate::SimConfig,
    args: &Args,
    t: f64,
    run_failed: &dyn Fn(SimError) -> CliError,
) -> Result<SimResult, CliError> {
    // A configuration the simulator rejects is bad input; a failure while running is not.
    let mut sim = Simulator::new(m, Command::Track(traj), config).map_err(input)?;
    caps::check_count(
        &format!(
            "simulation steps ({} s / step {} s)",
            num(t),
            num(sim.step_size())
        ),
        sim.steps() as u64,
        args.max_steps,
        Some("--max-steps"),
    )
    .map_err(input)?;
    if args.out.is_some() || args.sim.decimate.is_some() {
        config.decimation = args.sim.decimate.unwrap_or((sim.steps() / 2000).max(1));
        caps::check_count(
            &format!("trace samples (steps / --decimate {})", config.decimation),
            (sim.steps() / config.decimation) as u64,
            caps::MAX_TRACE_SAMPLES,
            Some("a larger --decimate"),
        )
        .map_err(input)?;
        sim = Simulator::new(m, Command::Track(traj), config).map_err(input)?;
    }
    let mut progress = Progress::new(format!("simulating {} s", num(t)), sim.steps() as u64);
    let mut k = 0u64;
    while !sim.done() {
        sim.step().map_err(run_failed)?;
        k += 1;
        if k.is_multiple_of(4096) {
            progress.update(k);
        }
    }
    progress.finish();
    sim.finish().map_err(run_failed)
}

/// `i_q.*` (with its reference) and `tau_e.*` per drive (the paper's Figs. 7-8),
/// `tracking_error.*` (`q_ref - q`, mrad or urad), one panel per joint, and `bus_power.*`, as SVG
/// and PNG; returns the paths written. `title` names the robot and the duration.
fn charts(
    trace: &Trace,
    names: &[String],
    title: &str,
    dir: &std::path::Path,
    set: &mut robot_energy::output::OutputSet,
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
        panels(set, stem, &format!("{title}: {what}"), "t [s]", &p)?;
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
        set,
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
