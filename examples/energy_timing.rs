//! Times the energy runtime on the shipped KR 5 arc (generated model) and its numeric
//! reference model: one point-to-point energy at the default accuracy, a 1000-duration
//! sweep, and the optimum search. Run with
//! `cargo run --release --example energy_timing`.
//!
//! `EVALS=K` instead makes `K` PTP energies of the generated model with one evaluator and
//! prints the last one's numbers to all digits, for instruction counts (`EVALS=200 valgrind
//! --tool=callgrind target/release/examples/energy_timing`, minus the same with `EVALS=0`)
//! and for comparing two builds' results.

use std::time::Instant;

use robot_energy::RobotDynamics;
use robot_energy::energy::{EnergyEvaluator, EnergyOptions, Regen, energy};
use robot_energy::sweep::{Motion, Objective, Sweeper, joint_limits};
use robot_energy::trajectory::{Profile, Trajectory};

fn base() -> EnergyOptions {
    // NODES=n overrides the Gauss-Legendre nodes per piece, for experiments.
    let nodes = std::env::var("NODES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(12);
    EnergyOptions {
        nodes,
        ..Default::default()
    }
}

fn run(name: &str, model: &(dyn RobotDynamics + Sync), start: &[f64], goal: &[f64]) {
    let limits = joint_limits(model);
    let tr = Trajectory::ptp(start, goal, 1.5, Profile::trapezoid(0.25), &limits).unwrap();
    for regen in [Regen::Net, Regen::None] {
        let opts = EnergyOptions { regen, ..base() };
        let r = energy(model, &tr, &opts).unwrap();
        let reps = 2000;
        let t0 = Instant::now();
        let mut acc = 0.0;
        for _ in 0..reps {
            acc += std::hint::black_box(energy(model, &tr, &opts).unwrap().energy_j);
        }
        let dt = t0.elapsed().as_secs_f64() / reps as f64;
        println!(
            "{name} {}: one PTP energy {:.2} us ({} dynamics evaluations, E = {:.3} J, estimate {:.1e} J) {acc:.0}",
            regen.label(),
            dt * 1e6,
            r.evaluations,
            r.energy_j,
            r.error_estimate_j
        );
    }
    let motion = Motion::ptp(start, goal, Profile::trapezoid(0.25));
    let mut s = Sweeper::new(model, motion, base()).unwrap();
    let d: Vec<f64> = (0..1000).map(|k| 1.0 + 2.0 * k as f64 / 999.0).collect();
    let t0 = Instant::now();
    let pts = s.sweep(&d).unwrap();
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "{name}: 1000-duration sweep {:.2} ms ({} feasible)",
        dt * 1e3,
        pts.iter().filter(|p| p.feasible).count()
    );
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let t0 = Instant::now();
    let par = s.sweep_parallel(&d, threads, |_| {}).unwrap();
    let dt_par = t0.elapsed().as_secs_f64();
    assert_eq!(par.len(), pts.len());
    println!(
        "{name}: the same sweep on {threads} threads {:.2} ms ({:.2}x)",
        dt_par * 1e3,
        dt / dt_par
    );
    let t0 = Instant::now();
    let o = s
        .optimal_duration(1.0, 4.0, Objective::Total, 1e-4)
        .unwrap();
    println!(
        "{name}: optimum {:.4} s, {:.2} J total, T_min {:.4} s, {} evaluations, {:.2} ms",
        o.duration_s,
        o.report.total_j,
        o.min_feasible_duration_s.unwrap(),
        o.evaluations,
        t0.elapsed().as_secs_f64() * 1e3
    );
}

fn main() {
    let shipped = robot_generated::find("kr5_arc").unwrap();
    let robot = robot_spec::load_str(shipped.yaml, shipped.file).unwrap();
    let start = robot.pose("start").unwrap().q.clone();
    let goal = robot.pose("goal").unwrap().q.clone();
    if let Some(k) = std::env::var("EVALS").ok().and_then(|s| s.parse().ok()) {
        return evals(shipped.model, &start, &goal, k);
    }
    model_calls(shipped.model, &start);
    run("generated", shipped.model, &start, &goal);
    let numeric = robot_spec::numeric::NumericModel::new(robot);
    run("numeric", &numeric, &start, &goal);
}

/// Cost of the model calls the energy loop makes, for the report.
#[allow(dead_code)]
pub fn model_calls(model: &dyn RobotDynamics, q: &[f64]) {
    let n = model.dof();
    let qd = vec![0.3; n];
    let qdd = vec![0.7; n];
    let mut tau = vec![0.0; n];
    let p = model.default_payload();
    let reps = 200_000;
    let t0 = Instant::now();
    for _ in 0..reps {
        model
            .inverse_dynamics(std::hint::black_box(q), &qd, &qdd, &p, &mut tau)
            .unwrap();
        std::hint::black_box(&tau);
    }
    let id = t0.elapsed().as_secs_f64() / reps as f64;
    let mut v = [0.0; 3];
    let t0 = Instant::now();
    for _ in 0..reps {
        model
            .tcp_velocity(std::hint::black_box(q), &qd, &mut v)
            .unwrap();
        std::hint::black_box(&v);
    }
    let tv = t0.elapsed().as_secs_f64() / reps as f64;
    println!(
        "{}: inverse_dynamics {:.0} ns, tcp_velocity {:.0} ns",
        model.name(),
        id * 1e9,
        tv * 1e9
    );
}

/// `k` PTP energies with one evaluator (the `EVALS` mode, module docs).
fn evals(model: &(dyn RobotDynamics + Sync), start: &[f64], goal: &[f64], k: usize) {
    let limits = joint_limits(model);
    let tr = Trajectory::ptp(start, goal, 1.5, Profile::trapezoid(0.25), &limits).unwrap();
    let mut ev = EnergyEvaluator::new(model, base()).unwrap();
    for _ in 0..k {
        std::hint::black_box(ev.evaluate(std::hint::black_box(&tr)).unwrap());
    }
    let r = ev.evaluate(&tr).unwrap();
    println!(
        "{k} evaluations: E = {:.17e} J, total {:.17e}, copper {:.17e}, inverter {:.17e}, \
         regenerated {:.17e}, estimate {:.3e}, {} dynamics evaluations",
        r.energy_j,
        r.total_j,
        r.copper_j,
        r.inverter_j,
        r.regenerated_j,
        r.error_estimate_j,
        r.evaluations
    );
}
