//! `robot-energy sweep <robot> --from .. --to ..`: energy against duration (the paper's
//! Table 1 and Fig. 9) and the energy-optimal duration.

use std::path::PathBuf;

use serde_json::{Value, json};

use robot_energy::energy::{EnergyReport, MotionSample, sample_motion};
use robot_energy::progress::Progress;
use robot_energy::simulate::simulate_point;
use robot_energy::sweep::{Objective, Optimum, PAPER_DURATIONS, SweepPoint};

use super::motion_arg::{MotionArgs, duration};
use super::plot::{Bars, Curve, Panel, panels, stacked_bars};
use super::report::{optimum_json, point_json, short_reason};
use super::session::{Session, SessionSweeper};
use super::sim_args::SimArgs;
use super::{CliError, csv_num, fixed, num, table};

/// What the optimum minimises (`--objective`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectiveArg {
    /// Drives plus cabinet auxiliary energy.
    Total,
    /// The drives' energy alone (the paper's Eq. 18).
    #[value(alias = "energy")]
    Drives,
}

impl ObjectiveArg {
    fn objective(self) -> Objective {
        match self {
            ObjectiveArg::Total => Objective::Total,
            ObjectiveArg::Drives => Objective::Drives,
        }
    }
}

/// How the swept points are computed (`--method`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The energy evaluator (paper Eq. 18).
    Algebraic,
    /// The full drive simulation of each point (about a second each).
    #[value(alias = "simulation")]
    Simulate,
}

impl Method {
    /// The name in the JSON document.
    pub fn name(self) -> &'static str {
        match self {
            Method::Algebraic => "algebraic",
            Method::Simulate => "simulate",
        }
    }
}

/// Energy against duration (the paper's Table 1 and Fig. 9) and the energy-optimal duration
///
/// A table (duration, TCP speeds, energy and its breakdown, feasible or why not), and the
/// energy-optimal duration by Brent's method over the feasible part of an interval. With `--out DIR`: sweep.csv, sweep.json and plots
/// (SVG and PNG) of energy against duration, joint profiles, i_q and tau_e per drive at the
/// optimum.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`, generated code) or the path to a YAML robot
    /// description (numeric reference model).
    pub robot: String,
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Durations, s, comma separated [default: the paper's 1.3,1.4,1.5,1.6,1.7,2.0].
    #[arg(long, allow_hyphen_values = true)]
    pub durations: Option<String>,
    /// Interval `LO..HI` (s) for the optimal duration [default: the range of --durations].
    #[arg(long, allow_hyphen_values = true)]
    pub optimize: Option<String>,
    /// Quantity to minimise.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Total)]
    pub objective: ObjectiveArg,
    /// Also optimise the acceleration fraction at the optimal duration (trapezoid, S-curve).
    #[arg(long)]
    pub optimize_accel: bool,
    /// Write sweep.csv, sweep.json and the plots into this directory (created if missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the JSON document instead of the table (schema: docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
    /// Print CSV instead of the table.
    #[arg(long)]
    pub csv: bool,
    /// How the swept points are computed (the optimum and the dense curve of the plot stay
    /// algebraic).
    #[arg(long, value_enum, default_value_t = Method::Algebraic)]
    pub method: Method,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Most durations one sweep evaluates (a guard against a mistyped list).
    #[arg(long, value_name = "N", default_value_t = robot_energy::caps::MAX_SWEEP_POINTS)]
    pub max_points: usize,
    /// Threads for the swept points (algebraic method) [default: the machine's cores]; the
    /// points are the same for any number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,
}

fn input(m: String) -> CliError {
    CliError::Input(format!("error: {m}"))
}

fn parse_durations(s: &str) -> Result<Vec<f64>, CliError> {
    let v: Vec<f64> = super::motion_arg::list_fields(s, "--durations")?
        .into_iter()
        .map(|p| duration(p, "--durations"))
        .collect::<Result<_, _>>()?;
    if v.is_empty() {
        return Err(input("--durations: give at least one duration".into()));
    }
    Ok(v)
}

fn parse_interval(s: &str) -> Result<(f64, f64), CliError> {
    let Some((a, b)) = s.split_once("..") else {
        return Err(input(format!(
            "--optimize: expected LO..HI in seconds, got `{s}`"
        )));
    };
    let lo = duration(a, "--optimize")?;
    let hi = duration(b, "--optimize")?;
    if hi <= lo {
        return Err(input(format!("--optimize: LO must be below HI, got `{s}`")));
    }
    Ok((lo, hi))
}

/// The report's columns of `sweep.csv` and `optimum.csv`: header (with unit) and value.
const REPORT_COLUMNS: &[(&str, fn(&EnergyReport) -> f64)] = &[
    ("tcp_speed_max_mps", |r| r.tcp_speed_max_mps),
    ("tcp_speed_mean_mps", |r| r.tcp_speed_mean_mps),
    ("energy_j", |r| r.energy_j),
    ("copper_j", |r| r.copper_j),
    ("friction_j", |r| r.friction_j),
    ("gear_j", |r| r.gear_j),
    ("joint_friction_j", |r| r.joint_friction_j),
    ("inverter_j", |r| r.inverter_j),
    ("supply_j", |r| r.supply_j),
    ("chopper_j", |r| r.chopper_j),
    ("mechanical_j", |r| r.mechanical_j),
    ("regenerated_j", |r| r.regenerated_j),
    ("recovered_j", |r| r.recovered_j),
    ("auxiliary_j", |r| r.auxiliary_j),
    ("total_j", |r| r.total_j),
    ("error_estimate_j", |r| r.error_estimate_j),
];

fn report_cells(r: Option<&EnergyReport>) -> Vec<String> {
    REPORT_COLUMNS
        .iter()
        .map(|(_, f)| r.map_or(String::new(), |r| csv_num(f(r))))
        .collect()
}

fn quoted(text: &str) -> String {
    format!("\"{}\"", text.replace('"', "\"\""))
}

/// The CSV of the points: `duration_s`, `feasible`, the report's columns, `reason` (empty
/// report cells where a point has no trajectory).
pub fn csv(points: &[SweepPoint]) -> String {
    let mut s = format!(
        "duration_s,feasible,{},reason\n",
        REPORT_COLUMNS
            .iter()
            .map(|(h, _)| *h)
            .collect::<Vec<_>>()
            .join(",")
    );
    for p in points {
        s.push_str(&format!(
            "{},{},{},{}\n",
            csv_num(p.duration_s),
            p.feasible,
            report_cells(p.report.as_ref()).join(","),
            quoted(&p.reason)
        ));
    }
    s
}

/// The CSV of the optima (`optimum.csv`): a row `duration` for the optimal duration and,
/// with `--optimize-accel`, a row `accel_fraction`; no rows when there is no optimum.
pub fn optimum_csv(out: &Outcome) -> String {
    let mut s = format!(
        "kind,objective,interval_lo,interval_hi,min_feasible_duration_s,accel_fraction,evaluations,duration_s,{}\n",
        REPORT_COLUMNS
            .iter()
            .map(|(h, _)| *h)
            .collect::<Vec<_>>()
            .join(",")
    );
    let rows = [
        ("duration", Some(&out.optimum)),
        ("accel_fraction", out.accel.as_ref()),
    ];
    for (kind, o) in rows {
        let Some(Ok(o)) = o else { continue };
        s.push_str(&format!(
            "{kind},{},{},{},{},{},{},{},{}\n",
            o.objective.field(),
            csv_num(o.interval[0]),
            csv_num(o.interval[1]),
            o.min_feasible_duration_s.map_or(String::new(), csv_num),
            o.accel_fraction.map_or(String::new(), csv_num),
            o.evaluations,
            csv_num(o.duration_s),
            report_cells(Some(&o.report)).join(",")
        ));
    }
    s
}

fn table_text(points: &[SweepPoint]) -> String {
    let rows: Vec<Vec<String>> = points
        .iter()
        .map(|p| {
            let mut row = vec![num(p.duration_s)];
            match &p.report {
                Some(r) => row.extend([
                    fixed(r.tcp_speed_max_mps, 3),
                    fixed(r.tcp_speed_mean_mps, 3),
                    fixed(r.energy_j, 1),
                    fixed(r.copper_j, 1),
                    fixed(r.friction_j, 1),
                    fixed(r.joint_friction_j, 1),
                    fixed(r.inverter_j, 1),
                    fixed(r.supply_j, 1),
                    fixed(r.chopper_j, 1),
                    fixed(r.mechanical_j, 1),
                    fixed(r.regenerated_j, 1),
                    fixed(r.auxiliary_j, 1),
                    fixed(r.total_j, 1),
                ]),
                None => row.extend(std::iter::repeat_n("-".to_string(), 13)),
            }
            row.push(if p.feasible {
                "yes".into()
            } else {
                match &p.report {
                    Some(r) => format!("no: {}", short_reason(&r.violations)),
                    None => format!("no: {}", p.reason),
                }
            });
            row
        })
        .collect();
    table(
        &[
            "T [s]",
            "TCP max [m/s]",
            "TCP mean [m/s]",
            "energy [J]",
            "copper [J]",
            "friction [J]",
            "joint friction [J]",
            "inverter [J]",
            "supply [J]",
            "chopper [J]",
            "mechanical [J]",
            "regenerated [J]",
            "auxiliary [J]",
            "total [J]",
            "feasible",
        ],
        &rows,
    )
}

/// Everything the command computes.
pub struct Outcome {
    /// How the points were computed.
    pub method: Method,
    /// The sweep.
    pub points: Vec<SweepPoint>,
    /// The optimum, or why there is none.
    pub optimum: Result<Optimum, String>,
    /// The optimum over the acceleration fraction, when asked for.
    pub accel: Option<Result<Optimum, String>>,
}

/// Runs the sweep and the optimum with `sweeper` (of the session's motion).
pub fn compute(
    args: &Args,
    session: &Session,
    sweeper: &mut SessionSweeper<'_>,
) -> Result<Outcome, CliError> {
    let durations = match &args.durations {
        Some(s) => parse_durations(s)?,
        None => PAPER_DURATIONS.to_vec(),
    };
    let (lo, hi) = match &args.optimize {
        Some(s) => parse_interval(s)?,
        None => {
            let lo = durations.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = durations.iter().copied().fold(0.0, f64::max);
            (lo, if hi > lo { hi } else { lo * 2.0 })
        }
    };
    robot_energy::caps::check_count(
        "--durations: number of values",
        durations.len() as u64,
        args.max_points as u64,
        Some("--max-points"),
    )
    .map_err(input)?;
    let objective = args.objective.objective();
    let mut progress = Progress::new(
        format!("sweeping {} durations", durations.len()),
        durations.len() as u64,
    );
    let mut points = Vec::with_capacity(durations.len());
    match args.method {
        Method::Algebraic => {
            let threads = args.threads.map_or_else(
                || std::thread::available_parallelism().map_or(1, |n| n.get()),
                usize::from,
            );
            points = sweeper
                .sweep_parallel(&durations, threads, |k| progress.update(k as u64))
                .map_err(|e| input(e.to_string()))?;
        }
        Method::Simulate => {
            let config = args.sim.config(&session.opts)?;
            for (k, &d) in durations.iter().enumerate() {
                let model = super::sim_args::sim_model(session.model(), &session.opts);
                let (p, _) = simulate_point(&model, &session.motion, d, &config)
                    .map_err(|e| input(e.to_string()))?;
                points.push(p);
                progress.update(k as u64 + 1);
            }
        }
    }
    progress.finish();
    let optimum = sweeper
        .optimal_duration(lo, hi, objective, 1e-4)
        .map_err(|e| e.to_string());
    let accel = if args.optimize_accel {
        Some(match &optimum {
            Ok(o) => sweeper
                .optimal_accel_fraction(o.duration_s, 0.02, 0.5, objective, 1e-5)
                .map_err(|e| e.to_string()),
            Err(e) => Err(e.clone()),
        })
    } else {
        None
    };
    Ok(Outcome {
        method: args.method,
        points,
        optimum,
        accel,
    })
}

/// The JSON document of the outcome (docs/cli-json.md).
pub fn document(session: &Session, out: &Outcome) -> Value {
    let m = session.model();
    json!({
        "robot": m.name(),
        "model": session.model.kind(),
        "profile": session.profile.name(),
        "regen": session.opts.regen.label(),
        "method": out.method.name(),
        "points": out.points.iter().map(point_json).collect::<Vec<_>>(),
        "optimum": match &out.optimum { Ok(o) => optimum_json(o), Err(_) => Value::Null },
        "optimum_error": match &out.optimum { Ok(_) => Value::Null, Err(e) => json!(e) },
        "accel_optimum": match &out.accel { Some(Ok(o)) => optimum_json(o), _ => Value::Null },
    })
}

/// The stacked entries of the breakdown picture: label and the value at each point (`NaN`
/// where a point has no report). They add up to the drives' energy (the energy balance of
/// docs/MODEL.md section 4): every loss of the drive chain (copper, motor friction, gear,
/// joint friction, inverter, supply, brake chopper), the rotors' change of kinetic energy
/// (zero from rest to rest) and the arm's change of mechanical energy (potential energy for a
/// motion from rest to rest; negative when the arm is lowered).
pub fn breakdown_entries(points: &[SweepPoint]) -> Vec<(String, Vec<f64>)> {
    type Field = fn(&EnergyReport) -> f64;
    let entries: [(&str, Field); 9] = [
        ("copper", |r| r.copper_j),
        ("motor friction", |r| r.friction_j - r.gear_j),
        ("gear", |r| r.gear_j),
        ("joint friction", |r| r.joint_friction_j),
        ("inverter", |r| r.inverter_j),
        ("supply", |r| r.supply_j),
        ("brake chopper", |r| r.chopper_j),
        ("rotor kinetic", |r| r.rotor_j),
        ("potential (mechanical)", |r| r.mechanical_j),
    ];
    entries
        .iter()
        .map(|(label, f)| {
            (
                (*label).to_owned(),
                points
                    .iter()
                    .map(|p| p.report.as_ref().map_or(f64::NAN, f))
                    .collect(),
            )
        })
        .collect()
}

fn breakdown_bars(points: &[SweepPoint]) -> Bars {
    let of = |f: fn(&EnergyReport) -> f64| -> Vec<f64> {
        points
            .iter()
            .map(|p| p.report.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    Bars {
        categories: points
            .iter()
            .map(|p| format!("{} s", num(p.duration_s)))
            .collect(),
        stacked: breakdown_entries(points),
        beside: Some((
            "regenerated (fed back to the bus)".into(),
            of(|r| -r.regenerated_j),
        )),
        total: Some(("drives' energy (Eq. 18)".into(), of(|r| r.energy_j))),
        note: points.iter().map(|p| !p.feasible).collect(),
        notes: vec![
            "Coloured: where the drives'".into(),
            "energy goes; the stack above".into(),
            "zero less the part below zero".into(),
            "(potential energy given up by".into(),
            "a lowered arm) is that energy (x).".into(),
            "Grey, beside: braking energy the".into(),
            "drives fed back to the DC link.".into(),
        ],
    }
}

fn plots(
    session: &Session,
    s: &mut SessionSweeper<'_>,
    out: &Outcome,
    dir: &mut robot_energy::output::OutputSet,
) -> Result<(), CliError> {
    let m = session.model();
    // Fig. 9: a dense curve over the swept range, the swept points as markers; the drives'
    // energy and the total each on an axis of their own (the cabinet's share would flatten
    // the drives' curve).
    let lo = out
        .points
        .iter()
        .map(|p| p.duration_s)
        .fold(f64::INFINITY, f64::min);
    let hi = out.points.iter().map(|p| p.duration_s).fold(0.0, f64::max);
    let dense: Vec<SweepPoint> = if hi > lo {
        (0..=80)
            .map(|k| s.point(lo + (hi - lo) * k as f64 / 80.0))
            .collect::<Result<_, _>>()
            .map_err(|e| input(e.to_string()))?
    } else {
        Vec::new()
    };
    let feas = |v: &[SweepPoint], f: fn(&EnergyReport) -> f64| -> Vec<(f64, f64)> {
        v.iter()
            .filter(|p| p.feasible)
            .filter_map(|p| p.report.as_ref().map(|r| (p.duration_s, f(r))))
            .collect()
    };
    let swept = match out.method {
        Method::Algebraic => "swept durations",
        Method::Simulate => "swept durations (full simulation)",
    };
    let panel = |title: String, f: fn(&EnergyReport) -> f64| {
        let mut curves = vec![
            Curve::line("algebraic, feasible durations", feas(&dense, f)),
            Curve::markers(swept, feas(&out.points, f)),
        ];
        if let Ok(o) = &out.optimum {
            curves.push(Curve::rings(
                format!(
                    "optimum of {}: {} s",
                    o.objective.field(),
                    num(o.duration_s)
                ),
                vec![(o.duration_s, f(&o.report))],
            ));
        }
        Panel {
            title,
            y_label: "energy [J]".into(),
            curves,
            zero_line: false,
        }
    };
    let aux_w = out
        .points
        .iter()
        .find_map(|p| p.report.as_ref().map(|r| r.auxiliary_j / p.duration_s))
        .unwrap_or(0.0);
    // Without auxiliary power the total is the drives' energy: one panel says so.
    let energy_panels = if aux_w > 0.0 {
        vec![
            panel("drives (Eq. 18)".into(), |r| r.energy_j),
            panel(
                format!("total: drives + cabinet auxiliary ({} W x T)", num(aux_w)),
                |r| r.total_j,
            ),
        ]
    } else {
        vec![panel(
            "drives (Eq. 18); no cabinet auxiliary power, so total = drives".into(),
            |r| r.energy_j,
        )]
    };
    panels(
        dir,
        "energy_vs_duration",
        &format!("{}: energy against duration", m.name()),
        "duration [s]",
        &energy_panels,
    )?;
    stacked_bars(
        dir,
        "breakdown",
        &format!(
            "{}: where the drives' energy goes (regeneration {})",
            m.name(),
            session.opts.regen.label()
        ),
        "energy [J]",
        &breakdown_bars(&out.points),
    )?;
    // Figs. 6-8 at the optimum (or the first swept duration), one panel per joint.
    let (t, which) = match &out.optimum {
        Ok(o) => (o.duration_s, "the optimum"),
        Err(_) => (out.points[0].duration_s, "the first swept duration"),
    };
    let tr = s.trajectory(t).map_err(|e| input(e.to_string()))?;
    let pl = session.opts.payload.unwrap_or_else(|| m.default_payload());
    let samples = sample_motion(m, &tr, &pl, 400).map_err(|e| input(e.to_string()))?;
    let n = m.dof();
    // `drive_only`: the quantity exists only for a joint with a drive model; a joint without
    // one (an ideal torque source) gets an empty panel that says so.
    let per_joint =
        |y_label: &str, drive_only: bool, f: &dyn Fn(&MotionSample, usize) -> f64| -> Vec<Panel> {
            (0..n)
                .map(|j| {
                    let name = m
                        .joint_name(j)
                        .map_or(format!("joint {}", j + 1), |s| s.to_string());
                    let undriven = drive_only && m.drive(j).is_none();
                    Panel {
                        title: if undriven {
                            format!("{name}: no drive model (ideal torque source)")
                        } else {
                            name
                        },
                        y_label: y_label.to_owned(),
                        curves: if undriven {
                            Vec::new()
                        } else {
                            vec![Curve::line(
                                "",
                                samples.iter().map(|x| (x.t, f(x, j))).collect(),
                            )]
                        },
                        zero_line: true,
                    }
                })
                .collect()
        };
    let at = format!("T = {} s ({which})", num(t));
    for (stem, title, y_label, drive_only, f) in [
        (
            "joint_positions",
            "joint positions",
            "q [rad]",
            false,
            &(|x: &MotionSample, j: usize| x.q[j]) as &dyn Fn(&MotionSample, usize) -> f64,
        ),
        (
            "joint_speeds",
            "joint speeds",
            "qd [rad/s]",
            false,
            &|x: &MotionSample, j: usize| x.qd[j],
        ),
        (
            "iq_per_drive",
            "q-axis current per drive",
            "i_q [A]",
            true,
            &|x: &MotionSample, j: usize| x.drives[j].i_q,
        ),
        (
            "tau_e_per_drive",
            "electromagnetic torque per drive (motor side)",
            "tau_e [N m]",
            true,
            &|x: &MotionSample, j: usize| x.drives[j].tau_e,
        ),
    ] {
        panels(
            dir,
            stem,
            &format!("{}: {title}, {at}", m.name()),
            "time [s]",
            &per_joint(y_label, drive_only, f),
        )?;
    }
    Ok(())
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let session = Session::new(&args.robot, &args.motion)?;
    let mut sweeper = session.sweeper()?;
    let out = compute(&args, &session, &mut sweeper)?;
    let json_text = || super::json_text(&document(&session, &out));
    if let Some(dir) = &args.out {
        // Every file is staged first and renamed into place at the end: a run that fails
        // midway leaves an earlier run's files as they were.
        let mut files = super::output_dir(dir, &session.inputs())?;
        super::stage(&mut files, "sweep.csv", csv(&out.points).as_bytes())?;
        super::stage(&mut files, "sweep.json", json_text().as_bytes())?;
        super::stage(&mut files, "optimum.csv", optimum_csv(&out).as_bytes())?;
        plots(&session, &mut sweeper, &out, &mut files)?;
        super::commit(files)?;
    }
    // Like `energy` on an infeasible motion: the report is printed, the exit code is 1.
    let none_feasible = || -> Result<(), CliError> {
        if out.points.iter().any(|p| p.feasible) {
            Ok(())
        } else {
            Err(CliError::Failed(format!(
                "error: no duration is feasible ({} tried, {}..{} s)",
                out.points.len(),
                num(out
                    .points
                    .iter()
                    .map(|p| p.duration_s)
                    .fold(f64::INFINITY, f64::min)),
                num(out.points.iter().map(|p| p.duration_s).fold(0.0, f64::max)),
            )))
        }
    };
    if args.json {
        super::print(&json_text())?;
        return none_feasible();
    }
    if args.csv {
        super::print(&csv(&out.points))?;
        return none_feasible();
    }
    let mut text = format!(
        "{}, {} profile, regeneration {}{}\n",
        session.heading(),
        session.profile.name(),
        session.opts.regen.label(),
        match out.method {
            Method::Simulate => ", points from the full drive simulation (optimum: algebraic)",
            Method::Algebraic => "",
        }
    );
    text.push_str(&table_text(&out.points));
    match &out.optimum {
        Ok(o) => text.push_str(&format!(
            "\noptimum ({} minimised over {}..{} s): T = {} s, {} = {} J (drives {} J), shortest feasible {} s, {} evaluations\n",
            o.objective.field(),
            num(o.interval[0]),
            num(o.interval[1]),
            num(o.duration_s),
            o.objective.field(),
            fixed(match o.objective { Objective::Total => o.report.total_j, Objective::Drives => o.report.energy_j }, 1),
            fixed(o.report.energy_j, 1),
            o.min_feasible_duration_s.map_or("-".into(), num),
            o.evaluations
        )),
        Err(e) => text.push_str(&format!("\nno optimum: {e}\n")),
    }
    if let Some(a) = &out.accel {
        match a {
            Ok(o) => text.push_str(&format!(
                "best acceleration fraction at {} s: {} ({} J)\n",
                num(o.duration_s),
                o.accel_fraction.map_or("-".into(), num),
                fixed(
                    match o.objective {
                        Objective::Total => o.report.total_j,
                        Objective::Drives => o.report.energy_j,
                    },
                    1
                )
            )),
            Err(e) => text.push_str(&format!("no acceleration-fraction optimum: {e}\n")),
        }
    }
    if let Some(dir) = &args.out {
        text.push_str(&format!(
            "wrote sweep.csv, optimum.csv, sweep.json and plots (SVG, PNG) to {}\n",
            dir.display()
        ));
    }
    super::print(&text)?;
    none_feasible()
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot_energy::energy::{EnergyOptions, Regen};
    use robot_energy::sweep::{Motion, Sweeper};
    use robot_energy::trajectory::Profile;

    #[test]
    fn the_breakdown_stack_adds_up_to_the_drives_energy() {
        let s = robot_generated::find("kr5_arc").unwrap();
        let robot = robot_spec::load_str(s.yaml, s.file).unwrap();
        let motion = Motion::ptp(
            &robot.pose("start").unwrap().q,
            &robot.pose("goal").unwrap().q,
            Profile::trapezoid(0.25),
        );
        for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.6)] {
            let opts = EnergyOptions {
                regen,
                ..Default::default()
            };
            let mut sw = Sweeper::new(s.model, motion.clone(), opts).unwrap();
            let points = sw.sweep(&[1.3, 2.0]).unwrap();
            let entries = breakdown_entries(&points);
            // One entry per loss of the drive chain, the rotors' and the arm's energy.
            let labels: Vec<&str> = entries.iter().map(|(l, _)| l.as_str()).collect();
            for want in [
                "copper",
                "motor friction",
                "gear",
                "joint friction",
                "inverter",
                "supply",
                "brake chopper",
                "rotor kinetic",
                "potential (mechanical)",
            ] {
                assert!(labels.contains(&want), "{want} missing from {labels:?}");
            }
            for (k, p) in points.iter().enumerate() {
                let r = p.report.as_ref().unwrap();
                let sum: f64 = entries.iter().map(|(_, v)| v[k]).sum();
                let scale = r.copper_j + r.friction_j + r.mechanical_j.abs() + r.regenerated_j;
                assert!(
                    (sum - r.energy_j).abs() <= 1e-9 * scale,
                    "{}: stack {sum} J, energy {} J",
                    regen.label(),
                    r.energy_j
                );
            }
        }
    }
}
