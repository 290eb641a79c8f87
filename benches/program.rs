//! Cell timing (docs/program-format.md) on a 2-robot, 20-move program (a KR 5 arc and a Panda,
//! ten moves each, payload changes, dwells, two interlocks):
//! - the cell's energy at one timing (20 move energies);
//! - the energy-optimal timing at 1.3 times the fastest cycle, from the program (shortest
//!   feasible durations, holding powers, then the cutting-plane LP);
//! - the 20-point Pareto front, from the program.
//!
//! Each on 1 thread and on 2 (the cell's independent moves evaluated in parallel; the results
//! are the same).
//!
//! Run: `cargo bench --bench program`. Instruction counts (noise-free on a shared machine):
//! `valgrind --tool=callgrind --callgrind-out-file=/dev/null <bench binary> --instructions
//! PART K` runs PART (`evaluate`, `optimize` or `pareto`) K times after the setup, on one
//! thread; the difference between K = 1 and K = 0 is one call.
mod common;

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use robot_energy::RobotDynamics;
use robot_energy::program::optimize::Optimizer;
use robot_energy::program::{Cell, Program, load_str};

const PROGRAM: &str = "
robots:
  kr5:
    robot: kr5_arc
    start: home
    moves:
      - to: [-60deg, -60deg, 100deg, 0deg, 50deg, 0deg]
      - to: [-60deg, -50deg, 105deg, 0deg, 35deg, 0deg]
        payload_mass: 3
      - dwell: 0.3
      - to: [-30deg, -70deg, 95deg, 10deg, 60deg, 20deg]
      - to: [60deg, -75deg, 95deg, 0deg, 70deg, 0deg]
        profile: scurve
      - to: [60deg, -60deg, 100deg, 0deg, 50deg, 0deg]
        payload_mass: 0
      - dwell: 0.2
      - to: [60deg, -75deg, 95deg, 0deg, 70deg, 0deg]
      - to: [20deg, -100deg, 120deg, 0deg, 40deg, 0deg]
      - to: [0deg, -80deg, 100deg, 0deg, 30deg, 0deg]
      - to: [-20deg, -90deg, 95deg, 0deg, 20deg, 0deg]
      - to: home
  panda:
    robot: panda
    start: ready
    moves:
      - to: [40deg, 10deg, 0deg, -120deg, 0deg, 130deg, 45deg]
      - to: [40deg, 30deg, 0deg, -110deg, 0deg, 140deg, 45deg]
        payload_mass: 2
      - dwell: 0.3
      - to: [10deg, 0deg, 0deg, -125deg, 0deg, 135deg, 45deg]
      - to: [-50deg, 0deg, 0deg, -130deg, 0deg, 130deg, 45deg]
        payload_mass: 0
      - to: [-50deg, -20deg, 10deg, -140deg, 0deg, 120deg, 30deg]
      - to: [-20deg, -30deg, 0deg, -135deg, 0deg, 110deg, 45deg]
      - to: [0deg, -40deg, 0deg, -130deg, 0deg, 100deg, 45deg]
      - to: [20deg, -30deg, 0deg, -140deg, 0deg, 100deg, 45deg]
      - to: [10deg, -45deg, 0deg, -135deg, 0deg, 90deg, 45deg]
      - to: ready
sync:
  - {after: kr5.7, before: panda.1}
  - {after: panda.4, before: kr5.9}
";

fn main() {
    let mut p: Program = load_str(PROGRAM, "bench.yaml", Path::new(".")).expect("program");
    let handles = p.models();
    let models: Vec<&(dyn RobotDynamics + Sync)> = handles.iter().map(|h| h.get()).collect();
    let fastest = {
        let cell = Cell::new(&p, &models).expect("cell");
        cell.fastest_timing(None).expect("fastest").cycle_time
    };
    let cycle = 1.3 * fastest;
    p.cycle_time = Some(cycle);
    let mut cell = Cell::with_threads(&p, &models, 1).expect("cell");
    let timing = cell.fastest_timing(Some(cycle)).expect("timing");
    let moves = p
        .robots
        .iter()
        .flat_map(|r| &r.entries)
        .filter(|e| matches!(e, robot_energy::program::Entry::Move(_)))
        .count();
    {
        let before = cell.evaluations();
        let r = cell.evaluate(&timing).expect("evaluate");
        println!(
            "program: {moves} moves, fastest cycle {fastest:.4} s, cycle {cycle:.4} s, fastest timing {:.4} J total, {} move evaluations per timing",
            r.total_j,
            cell.evaluations() - before
        );
    }
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--instructions") {
        let part = args.get(i + 1).map(String::as_str).unwrap_or("evaluate");
        let k: usize = args.get(i + 2).and_then(|s| s.parse().ok()).unwrap_or(1);
        for _ in 0..k {
            match part {
                "evaluate" => {
                    black_box(cell.evaluate(black_box(&timing)).unwrap().total_j);
                }
                "optimize" => {
                    let mut cell = Cell::with_threads(&p, &models, 1).unwrap();
                    let mut opt = Optimizer::new(&mut cell).unwrap();
                    black_box(opt.optimize(cycle).unwrap().report.total_j);
                }
                "pareto" => {
                    let mut cell = Cell::with_threads(&p, &models, 1).unwrap();
                    let mut opt = Optimizer::new(&mut cell).unwrap();
                    black_box(opt.pareto(20, 3.0 * fastest).unwrap().len());
                }
                other => panic!("unknown part {other}: evaluate, optimize or pareto"),
            }
        }
        return;
    }
    let mut c = common::criterion();
    let mut g = c.benchmark_group("program/evaluate");
    g.sample_size(20);
    for threads in [1, 2] {
        let mut cell = Cell::with_threads(&p, &models, threads).expect("cell");
        g.bench_function(format!("kr5+panda 20 moves, {threads} threads"), |b| {
            b.iter(|| black_box(cell.evaluate(black_box(&timing)).unwrap().total_j))
        });
    }
    g.finish();

    {
        let mut cell = Cell::new(&p, &models).expect("cell");
        let mut opt = Optimizer::new(&mut cell).expect("optimizer");
        let o = opt.optimize(cycle).expect("optimum");
        let n = opt.cell().evaluations();
        println!(
            "program: optimised {:.4} J total, gap {:.2e} relative, {} rounds, {} cuts, {n} move evaluations (with the shortest durations)",
            o.report.total_j, o.certificate.relative_gap, o.certificate.rounds, o.certificate.cuts
        );
        let front = opt.pareto(20, 3.0 * fastest).expect("pareto");
        println!(
            "program: Pareto front {} points to {:.4} s, {} move evaluations in all",
            front.len(),
            front.last().unwrap().cycle_time_s,
            opt.cell().evaluations()
        );
    }
    let mut g = c.benchmark_group("program/optimize");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(3));
    for threads in [1, 2] {
        g.bench_function(format!("kr5+panda 20 moves, {threads} threads"), |b| {
            b.iter(|| {
                let mut cell = Cell::with_threads(&p, &models, threads).unwrap();
                let mut opt = Optimizer::new(&mut cell).unwrap();
                black_box(opt.optimize(cycle).unwrap().report.total_j)
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("program/pareto_20");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(5));
    for threads in [1, 2] {
        g.bench_function(format!("kr5+panda 20 moves, {threads} threads"), |b| {
            b.iter(|| {
                let mut cell = Cell::with_threads(&p, &models, threads).unwrap();
                let mut opt = Optimizer::new(&mut cell).unwrap();
                black_box(opt.pareto(20, 3.0 * fastest).unwrap().len())
            })
        });
    }
    g.finish();
    c.final_summary();
}
