//! `robot-energy program <file>`: a robotic cell's program at its fastest timing and at the
//! energy-optimal timing for the line's cycle time, the Pareto front of cycle time against
//! energy, and the plots (Pareto front, Gantt chart of the optimised cycle).

use std::path::PathBuf;

use plotters::prelude::*;
use serde_json::Value;

use robot_energy::output::OutputSet;
use robot_energy::program::cell::CellReport;
use robot_energy::program::study::{PARETO_POINTS, Study, study_on};
use robot_energy::program::{CellError, Program};

use super::CliError;

/// A cell's robot programs: energy at the fastest timing, the energy-optimal timing for the
/// cycle time, and the Pareto front of cycle time against energy
///
/// The program file (YAML, docs/program-format.md) lists per robot a start pose and the moves
/// and dwells repeated every cycle, interlocks between robots, and optionally the line's cycle
/// time. Exit code 1 when the program is infeasible (e.g. the cycle time is shorter than the
/// fastest cycle; the message says by how much), 2 for a bad program file.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The program file (YAML); robot paths in it are relative to its directory.
    pub file: PathBuf,
    /// Print JSON (keys: see docs/cli-json.md).
    #[arg(long)]
    pub json: bool,
    /// Write the Pareto front and the Gantt chart of the optimised cycle here (SVG and PNG).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Points of the Pareto front (2 to 200).
    #[arg(long, default_value_t = 20)]
    pub pareto_points: usize,
    /// Threads the moves are evaluated on [default: the machine's cores]; every number is the
    /// same for any number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,
}

fn cell_error(e: CellError) -> CliError {
    match e {
        CellError::Infeasible(m) => CliError::Failed(format!("error: infeasible: {m}")),
        CellError::BadTiming(m) | CellError::Energy(m) => CliError::Failed(format!("error: {m}")),
    }
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    if !PARETO_POINTS.contains(&args.pareto_points) {
        return Err(CliError::Input(format!(
            "error: --pareto-points must be in 2..=200, got {}",
            args.pareto_points
        )));
    }
    let program = robot_energy::program::load(&args.file)?;
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        usize::from,
    );
    let study = study_on(&program, args.pareto_points, threads).map_err(cell_error)?;
    let out = Outcome {
        program: &program,
        study,
    };
    if let Some(dir) = &args.out {
        // Staged, and renamed into place only when every plot is drawn: a failure leaves an
        // earlier run's files as they were.
        let mut files = super::output_dir(dir, &[args.file.as_path()])?;
        plot_pareto(&mut files, &out)?;
        let r = out.optimized.as_ref().map_or(&out.fastest, |o| &o.report);
        plot_gantt(&mut files, &program, r, out.optimized.is_some())?;
        super::commit(files)?;
    }
    if args.json {
        super::print(&format!(
            "{}\n",
            serde_json::to_string_pretty(&out.json()).expect("JSON")
        ))
    } else {
        super::print(&out.text())
    }
}

/// A program and its study.
struct Outcome<'p> {
    program: &'p Program,
    study: Study,
}

impl core::ops::Deref for Outcome<'_> {
    type Target = Study;
    fn deref(&self) -> &Study {
        &self.study
    }
}

impl Outcome<'_> {
    fn json(&self) -> Value {
        robot_energy::report::program_json(self.program, &self.study)
    }

    fn text(&self) -> String {
        use super::{num, table};
        let p = self.program;
        let mut s = format!(
            "program {} ({} robots, regeneration {}); fastest cycle {} s\n",
            p.file,
            p.robots.len(),
            p.regen.label(),
            num(self.fastest_cycle)
        );
        let section = |title: &str, r: &CellReport| {
            let rows: Vec<Vec<String>> = r
                .moves
                .iter()
                .map(|m| {
                    vec![
                        format!("{}.{}", m.robot, m.index),
                        if m.dwell {
                            "dwell".into()
                        } else {
                            "move".into()
                        },
                        num(m.start_s),
                        num(m.duration_s),
                        num(m.min_duration_s),
                        m.accel_fraction.map_or("-".into(), num),
                        num(m.energy_j),
                    ]
                })
                .collect();
            let waits: f64 = r.waits.iter().map(|w| w.energy_j).sum();
            format!(
                "\n{title}: cycle {} s, drives {} J (waiting {} J), auxiliary {} J, total {} J\n{}",
                num(r.cycle_time_s),
                num(r.energy_j),
                num(waits),
                num(r.auxiliary_j),
                num(r.total_j),
                table(
                    &[
                        "entry",
                        "kind",
                        "start [s]",
                        "T [s]",
                        "T_min [s]",
                        "accel",
                        "energy [J]"
                    ],
                    &rows
                )
            )
        };
        s.push_str(&section("fastest timing", &self.fastest));
        if let Some(o) = &self.optimized {
            s.push_str(&section("energy-optimal timing", &o.report));
            let c = &o.certificate;
            s.push_str(&format!(
                "  certificate: drive energy within [{}, {}] J, gap {} J ({:.2e} relative), {} \
                 LP rounds, {} cuts; LP residuals {:.1e} / {:.1e}\n",
                num(c.lower_bound_j),
                num(c.upper_bound_j),
                num(c.gap_j),
                c.relative_gap,
                c.rounds,
                c.cuts,
                c.lp_primal_residual,
                c.lp_dual_residual
            ));
            if !c.nonconvex_moves.is_empty() {
                s.push_str(&format!(
                    "  not convex over the sampled range (convex hull used): {}\n",
                    c.nonconvex_moves.join(", ")
                ));
            }
            if let Some((sj, sp)) = self.saving() {
                s.push_str(&format!(
                    "\nsaving at the cycle time {} s: {} J ({}% of the fastest timing's total)\n",
                    num(o.report.cycle_time_s),
                    num(sj),
                    num(sp)
                ));
            }
        }
        let rows: Vec<Vec<String>> = self
            .pareto
            .iter()
            .map(|q| vec![num(q.cycle_time_s), num(q.energy_j), num(q.total_j)])
            .collect();
        let end = self.pareto.last().map_or(0.0, |q| q.cycle_time_s);
        s.push_str(&format!(
            "\nPareto front (least drive energy against cycle time, to {} s{}; auxiliary {} W):\n{}",
            num(end),
            if end >= self.pareto_limit_s * (1.0 - 1e-9) && self.pareto.len() > 1 {
                ", the span's end: the energy still falls"
            } else {
                ", where the drive energy stops falling"
            },
            num(self.auxiliary_w),
            table(&["cycle [s]", "drives [J]", "total [J]"], &rows)
        ));
        s
    }
}

const BLUE_: RGBColor = RGBColor(31, 119, 180);
const RED_: RGBColor = RGBColor(214, 39, 40);
const GREY_: RGBColor = RGBColor(190, 190, 190);
const ORANGE_: RGBColor = RGBColor(255, 127, 14);

fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        (lo - 0.5, hi + 0.5)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn draw_pareto<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    out: &Outcome,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let pts: Vec<(f64, f64)> = out
        .pareto
        .iter()
        .map(|q| (q.cycle_time_s, q.energy_j))
        .collect();
    let (x0, x1) = padded(
        pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
    );
    let mut ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    if let Some(o) = &out.optimized {
        ys.push(o.report.energy_j);
        ys.push(out.fastest.energy_j);
    }
    let (y0, y1) = padded(
        ys.iter().copied().fold(f64::INFINITY, f64::min),
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Least drive energy of the cell against cycle time",
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("cycle time [s]")
        .y_desc("drive energy per cycle [J]")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(pts.clone(), BLUE_.stroke_width(2)))
        .map_err(|e| e.to_string())?
        .label("Pareto front (energy-optimal timing)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE_.stroke_width(2)));
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, BLUE_.filled())))
        .map_err(|e| e.to_string())?;
    if let Some(o) = &out.optimized {
        let c = o.report.cycle_time_s;
        let f = (c, out.fastest.energy_j);
        chart
            .draw_series(std::iter::once(Circle::new(f, 6, RED_.filled())))
            .map_err(|e| e.to_string())?
            .label(format!("fastest timing, waiting to {} s", super::num(c)))
            .legend(|(x, y)| Circle::new((x + 10, y), 5, RED_.filled()));
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (c, o.report.energy_j),
                8,
                ORANGE_.filled(),
            )))
            .map_err(|e| e.to_string())?
            .label(format!("energy-optimal at {} s", super::num(c)))
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, ORANGE_.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

fn plot_pareto(dir: &mut OutputSet, out: &Outcome) -> Result<(), CliError> {
    super::plot::write_both(
        dir,
        "pareto",
        (900, 540),
        |a| draw_pareto(a, out),
        |a| draw_pareto(a, out),
    )
}

fn draw_gantt<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    program: &Program,
    r: &CellReport,
    optimized: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let c = r.cycle_time_s;
    let n = program.robots.len();
    let title = format!(
        "{} timing over one cycle of {} s ({} J total)",
        if optimized {
            "Energy-optimal"
        } else {
            "Fastest"
        },
        super::num(c),
        super::num(r.total_j)
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(110)
        .build_cartesian_2d(0.0..c * 1.0001, 0.0..n as f64)
        .map_err(|e| e.to_string())?;
    let names: Vec<String> = program.robots.iter().map(|r| r.name.clone()).collect();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc("time in the cycle [s]")
        .y_labels(n * 2 + 1)
        .y_label_formatter(&|y| {
            let k = (y - 0.5).round();
            if (y - 0.5 - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < n {
                names[n - 1 - k as usize].clone()
            } else {
                String::new()
            }
        })
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    let row = |robot: &str| {
        let i = program
            .robots
            .iter()
            .position(|p| p.name == robot)
            .unwrap_or(0);
        (n - 1 - i) as f64
    };
    let font = ("sans-serif", 13).into_font();
    for m in &r.moves {
        let y = row(&m.robot);
        let (x0, x1) = (m.start_s, m.start_s + m.duration_s);
        let col = if m.dwell { ORANGE_ } else { BLUE_ };
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, y + 0.2), (x1, y + 0.8)],
                col.mix(if m.fixed && !m.dwell { 0.55 } else { 0.85 })
                    .filled(),
            )))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, y + 0.2), (x1, y + 0.8)],
                BLACK.stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{}", m.index),
                (x0 + 0.02 * c / 4.0, y + 0.62),
                font.clone(),
            )))
            .map_err(|e| e.to_string())?;
    }
    for w in &r.waits {
        let y = row(&w.robot);
        // The wait after the last entry runs past the cycle end into the next cycle's start.
        let mut spans = vec![(w.start_s, (w.start_s + w.duration_s).min(c))];
        if w.start_s + w.duration_s > c * (1.0 + 1e-12) {
            spans.push((0.0, w.start_s + w.duration_s - c));
        }
        for (a, b) in spans {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(a, y + 0.35), (b, y + 0.65)],
                    GREY_.filled(),
                )))
                .map_err(|e| e.to_string())?;
        }
    }
    // Legend as drawn boxes.
    for (k, (label, col)) in [
        ("move (number: entry index)", BLUE_),
        ("dwell", ORANGE_),
        ("wait", GREY_),
    ]
    .into_iter()
    .enumerate()
    {
        let x = c * (0.02 + 0.3 * k as f64);
        let y = n as f64 - 0.02;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x, y - 0.1), (x + 0.03 * c, y - 0.02)],
                col.filled(),
            )))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(Text::new(
                label.to_string(),
                (x + 0.04 * c, y - 0.02),
                font.clone(),
            )))
            .map_err(|e| e.to_string())?;
    }
    for s in &program.sync {
        let end_of = |(ri, ei): (usize, usize)| {
            r.moves
                .iter()
                .find(|m| m.robot == program.robots[ri].name && m.index == ei)
                .map(|m| (m.start_s, m.duration_s))
        };
        if let (Some(a), Some(b)) = (end_of(s.after), end_of(s.before)) {
            let ya = row(&program.robots[s.after.0].name) + 0.5;
            let yb = row(&program.robots[s.before.0].name) + 0.5;
            chart
                .draw_series(LineSeries::new(
                    vec![(a.0 + a.1, ya), (b.0, yb)],
                    RED_.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
        }
    }
    root.present().map_err(|e| e.to_string())
}

fn plot_gantt(
    dir: &mut OutputSet,
    program: &Program,
    r: &CellReport,
    optimized: bool,
) -> Result<(), CliError> {
    let h = 160 + 90 * program.robots.len() as u32;
    super::plot::write_both(
        dir,
        "gantt",
        (1000, h),
        |a| draw_gantt(a, program, r, optimized),
        |a| draw_gantt(a, program, r, optimized),
    )
}
