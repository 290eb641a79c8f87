//! Per shipped robot, every dynamics function of the generated closed-form code (its inherent
//! array API), of the numeric reference model and, where CasADi is installed, of CasADi's
//! generated C, on the same seeded states; the table at the end gives generated / other ratios
//! of this run's medians.
//!
//! Run: `cargo bench --bench dynamics` (add `-- kr5_arc/` to time one robot).
//!
//! Besides Criterion's hot set of 64 states, `--large N P [ROBOT]` times the generated code and
//! CasADi's C on N states (the same seeded stream, so the first 64 are the hot set), each sample
//! one pass over all of them in order, P samples per function: a set larger than the caches and
//! the branch predictors' memory (both checked against the numeric model on the hot set
//! first). `tools/compare/pinocchio.py --large N --rounds R` runs it interleaved with
//! Pinocchio's harness on the same states.
mod common;

use std::hint::black_box;
use std::time::{Instant, SystemTime};

use common::{STATES, State, payload, payload_vec, states};
use criterion::Criterion;
use robot_core::{Payload, PmsmState, RobotDynamics};
use robot_energy::simulate::{DriveConstants, JointSide, Workspace, forward_dynamics};
use robot_spec::numeric::NumericModel;

/// The robots timed here: the shipped arms.
const ROBOTS: [&str; 2] = ["kr5_arc", "panda"];

/// The quantities timed, one Criterion group each (`<robot>/<op>`).
const OPS: [&str; 9] = [
    "mass_matrix",
    "coriolis_matrix",
    "gravity",
    "inverse_dynamics",
    "b_c_g",
    "forward_kinematics",
    "tcp_velocity",
    "pmsm_all_drives",
    "forward_dynamics",
];

/// The implementations, in the order of the ratio table (`generated / each other`).
const IMPLS: [&str; 4] = ["generated", "numeric", "casadi_c", "casadi_c_rnea"];

const SEED: u64 = 0x5EED_0008;

fn numeric_model(name: &str) -> NumericModel {
    let s = robot_generated::find(name).expect("shipped robot");
    let robot = robot_spec::load_str(s.yaml, s.file).expect("shipped YAML is valid");
    NumericModel::new(robot)
}

/// Motor-side torques for the forward-dynamics benchmark, one per state.
fn motor_torques(n: usize, count: usize) -> Vec<Vec<f64>> {
    let mut rng = common::Rng::new(SEED ^ 0xF0);
    (0..count)
        .map(|_| (0..n).map(|_| rng.range(-2.0, 2.0)).collect())
        .collect()
}

/// Per-drive PMSM inputs `(state, u_d, u_q, w_m)`, one set per state.
fn pmsm_inputs(n: usize, count: usize) -> Vec<Vec<(PmsmState, f64, f64, f64)>> {
    let mut rng = common::Rng::new(SEED ^ 0x9A);
    (0..count)
        .map(|_| {
            (0..n)
                .map(|_| {
                    let st = PmsmState {
                        i_d: rng.range(-1.0, 1.0),
                        i_q: rng.range(-10.0, 10.0),
                    };
                    (
                        st,
                        rng.range(-50.0, 50.0),
                        rng.range(-300.0, 300.0),
                        rng.range(-400.0, 400.0),
                    )
                })
                .collect()
        })
        .collect()
}

/// Relative difference of two vectors in the infinity norm of the first.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The generated model through its inherent fixed-size-array API (what a controller embedding
/// one robot calls), on the same seeded states.
macro_rules! bench_generated {
    ($c:expr, $robot:literal, $ty:ty, $n:literal) => {{
        const N: usize = $n;
        let m: $ty = <$ty>::default();
        let st = states(&m, STATES, SEED);
        let arr = |v: &[f64]| -> [f64; N] { v.try_into().expect("state length") };
        let st: Vec<([f64; N], [f64; N], [f64; N])> = st
            .iter()
            .map(|s| (arr(&s.q), arr(&s.qd), arr(&s.qdd)))
            .collect();
        let p = payload();
        let mut k = 0usize;
        let mut next = move || {
            k = (k + 1) % STATES;
            k
        };
        let c: &mut Criterion = $c;
        let mut g = c.benchmark_group(concat!($robot, "/mass_matrix"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                black_box(m.mass_matrix(black_box(&s.0), black_box(&p)))
            })
        });
        g.finish();
        let mut g = c.benchmark_group(concat!($robot, "/coriolis_matrix"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                black_box(m.coriolis_matrix(black_box(&s.0), black_box(&s.1), black_box(&p)))
            })
        });
        g.finish();
        let mut g = c.benchmark_group(concat!($robot, "/gravity"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                black_box(m.gravity(black_box(&s.0), black_box(&p)))
            })
        });
        g.finish();
        let mut g = c.benchmark_group(concat!($robot, "/inverse_dynamics"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                black_box(m.inverse_dynamics(
                    black_box(&s.0),
                    black_box(&s.1),
                    black_box(&s.2),
                    black_box(&p),
                ))
            })
        });
        g.finish();
        let mut g = c.benchmark_group(concat!($robot, "/b_c_g"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                let (q, qd, p) = (black_box(&s.0), black_box(&s.1), black_box(&p));
                black_box((
                    m.mass_matrix(q, p),
                    m.coriolis_matrix(q, qd, p),
                    m.gravity(q, p),
                ))
            })
        });
        g.finish();
        let mut g = c.benchmark_group(concat!($robot, "/forward_kinematics"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                black_box(m.forward_kinematics(black_box(&s.0)))
            })
        });
        g.finish();
        let mut g = c.benchmark_group(concat!($robot, "/tcp_velocity"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                let s = &st[next()];
                black_box(m.tcp_velocity(black_box(&s.0), black_box(&s.1)))
            })
        });
        g.finish();
        let pm = pmsm_inputs(N, STATES);
        let mut g = c.benchmark_group(concat!($robot, "/pmsm_all_drives"));
        g.bench_function("generated", |b| {
            b.iter(|| {
                for (i, &(s, ud, uq, w)) in black_box(&pm[next()]).iter().enumerate() {
                    black_box(m.pmsm_derivatives(i, s, ud, uq, w));
                }
            })
        });
        g.finish();
        let st_slices = states(&m, STATES, SEED);
        bench_forward_dynamics(c, $robot, "generated", &m, &st_slices);
        check_generated(&m, $robot);
    }};
}

/// Refuses to report generated timings for a model that disagrees with the numeric one.
fn check_generated<M: RobotDynamics>(m: &M, robot: &str) {
    let reference = numeric_model(robot);
    let n = m.dof();
    let p = payload();
    let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
    let mut worst: f64 = 0.0;
    for s in states(m, STATES, SEED) {
        m.mass_matrix(&s.q, &p, &mut a).unwrap();
        reference.mass_matrix(&s.q, &p, &mut b).unwrap();
        worst = worst.max(rel_diff(&b, &a));
        m.coriolis_matrix(&s.q, &s.qd, &p, &mut a).unwrap();
        reference.coriolis_matrix(&s.q, &s.qd, &p, &mut b).unwrap();
        worst = worst.max(rel_diff(&b, &a));
        m.inverse_dynamics(&s.q, &s.qd, &s.qdd, &p, &mut a[..n])
            .unwrap();
        reference
            .inverse_dynamics(&s.q, &s.qd, &s.qdd, &p, &mut b[..n])
            .unwrap();
        worst = worst.max(rel_diff(&b[..n], &a[..n]));
    }
    assert!(
        worst < 1e-9,
        "{robot}: generated and numeric models disagree ({worst:.2e})"
    );
    println!(
        "{robot}: generated model agrees with the numeric model to {worst:.1e} on the bench states"
    );
}

/// Every function through the object-safe trait with slices: how the numeric model is used.
fn bench_trait_model(c: &mut Criterion, robot: &str, label: &str, m: &dyn RobotDynamics) {
    let n = m.dof();
    let st: Vec<State> = states(m, STATES, SEED);
    let p = payload();
    let mut mat = vec![0.0; n * n];
    let mut mat2 = vec![0.0; n * n];
    let mut vec_ = vec![0.0; n];
    let mut k = 0usize;
    let mut next = move || {
        k = (k + 1) % STATES;
        k
    };
    let mut g = c.benchmark_group(format!("{robot}/mass_matrix"));
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            m.mass_matrix(black_box(&s.q), black_box(&p), &mut mat)
                .unwrap();
            black_box(&mat);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/coriolis_matrix"));
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            m.coriolis_matrix(black_box(&s.q), black_box(&s.qd), black_box(&p), &mut mat)
                .unwrap();
            black_box(&mat);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/gravity"));
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            m.gravity(black_box(&s.q), black_box(&p), &mut vec_)
                .unwrap();
            black_box(&vec_);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/inverse_dynamics"));
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            m.inverse_dynamics(
                black_box(&s.q),
                black_box(&s.qd),
                black_box(&s.qdd),
                black_box(&p),
                &mut vec_,
            )
            .unwrap();
            black_box(&vec_);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/b_c_g"));
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            let (q, qd, p) = (black_box(&s.q), black_box(&s.qd), black_box(&p));
            m.mass_matrix(q, p, &mut mat).unwrap();
            m.coriolis_matrix(q, qd, p, &mut mat2).unwrap();
            m.gravity(q, p, &mut vec_).unwrap();
            black_box((&mat, &mat2, &vec_));
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/forward_kinematics"));
    let mut t = [[0.0; 4]; 4];
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            m.forward_kinematics(black_box(&s.q), &mut t).unwrap();
            black_box(&t);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/tcp_velocity"));
    let mut v = [0.0; 3];
    g.bench_function(label, |b| {
        b.iter(|| {
            let s = &st[next()];
            m.tcp_velocity(black_box(&s.q), black_box(&s.qd), &mut v)
                .unwrap();
            black_box(&v);
        })
    });
    g.finish();
    let pm = pmsm_inputs(n, STATES);
    let mut g = c.benchmark_group(format!("{robot}/pmsm_all_drives"));
    g.bench_function(label, |b| {
        b.iter(|| {
            for (i, &(s, ud, uq, w)) in black_box(&pm[next()]).iter().enumerate() {
                black_box(m.pmsm_derivatives(i, s, ud, uq, w));
            }
        })
    });
    g.finish();
    bench_forward_dynamics(c, robot, label, m, &st);
}

/// The simulator's forward dynamics (B, C, g through the trait, Cholesky solve).
fn bench_forward_dynamics<M: RobotDynamics + ?Sized>(
    c: &mut Criterion,
    robot: &str,
    label: &str,
    m: &M,
    st: &[State],
) {
    let n = m.dof();
    let drives = DriveConstants::from_model(m).expect("drive constants");
    let taus = motor_torques(n, STATES);
    let p = payload();
    let mut ws = Workspace::default();
    let mut side = JointSide {
        tau_joint: [0.0; robot_energy::simulate::MAX_DOF],
        tau_load: [0.0; robot_energy::simulate::MAX_DOF],
    };
    let mut qdd = vec![0.0; n];
    let mut k = 0usize;
    let mut g = c.benchmark_group(format!("{robot}/forward_dynamics"));
    g.bench_function(label, |b| {
        b.iter(|| {
            k = (k + 1) % STATES;
            let s = &st[k];
            forward_dynamics(
                m,
                &drives,
                black_box(&s.q),
                black_box(&s.qd),
                black_box(&taus[k]),
                black_box(&p),
                &mut ws,
                &mut qdd,
                &mut side,
            )
            .unwrap();
            black_box(&qdd);
        })
    });
    g.finish();
}

/// CasADi's C on the same states, after checking that it computes what the numeric model does.
fn bench_casadi(c: &mut Criterion, robot: &str, reference: &NumericModel) {
    let mut cs = match casadi_c_bench::robot(robot) {
        Ok(cs) => cs,
        Err(why) => {
            println!("\n*** {robot}: CasADi C comparison SKIPPED: {why}\n");
            return;
        }
    };
    let n = cs.dof();
    let st = states(reference, STATES, SEED);
    let p = payload();
    let pv = payload_vec(&p);
    check_casadi(&mut cs, robot, reference, &st, &p, &pv);
    let mut mat = vec![0.0; n * n];
    let mut mat2 = vec![0.0; n * n];
    let mut vec_ = vec![0.0; n];
    let mut k = 0usize;
    let mut next = move || {
        k = (k + 1) % STATES;
        k
    };
    let mut g = c.benchmark_group(format!("{robot}/mass_matrix"));
    g.bench_function("casadi_c", |b| {
        b.iter(|| {
            let s = &st[next()];
            cs.mass_matrix(black_box(&s.q), black_box(&pv), &mut mat);
            black_box(&mat);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/coriolis_matrix"));
    g.bench_function("casadi_c", |b| {
        b.iter(|| {
            let s = &st[next()];
            cs.coriolis_matrix_col_major(
                black_box(&s.q),
                black_box(&s.qd),
                black_box(&pv),
                &mut mat,
            );
            black_box(&mat);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/gravity"));
    g.bench_function("casadi_c", |b| {
        b.iter(|| {
            let s = &st[next()];
            cs.gravity(black_box(&s.q), black_box(&pv), &mut vec_);
            black_box(&vec_);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/inverse_dynamics"));
    g.bench_function("casadi_c", |b| {
        b.iter(|| {
            let s = &st[next()];
            cs.inverse_dynamics(
                black_box(&s.q),
                black_box(&s.qd),
                black_box(&s.qdd),
                black_box(&pv),
                &mut vec_,
            );
            black_box(&vec_);
        })
    });
    g.bench_function("casadi_c_rnea", |b| {
        b.iter(|| {
            let s = &st[next()];
            cs.inverse_dynamics_rnea(
                black_box(&s.q),
                black_box(&s.qd),
                black_box(&s.qdd),
                black_box(&pv),
                &mut vec_,
            );
            black_box(&vec_);
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("{robot}/b_c_g"));
    g.bench_function("casadi_c", |b| {
        b.iter(|| {
            let s = &st[next()];
            let (q, qd, pv) = (black_box(&s.q), black_box(&s.qd), black_box(&pv));
            cs.mass_matrix(q, pv, &mut mat);
            cs.coriolis_matrix_col_major(q, qd, pv, &mut mat2);
            cs.gravity(q, pv, &mut vec_);
            black_box((&mat, &mat2, &vec_));
        })
    });
    g.finish();
}

/// Refuses to time CasADi functions that do not compute the same B, C, g, tau as the numeric
/// reference model (to 1e-9 of each result's largest entry) on the bench states.
fn check_casadi(
    cs: &mut casadi_c_bench::CasadiRobot,
    robot: &str,
    m: &NumericModel,
    st: &[State],
    p: &Payload,
    pv: &[f64; 10],
) {
    let n = cs.dof();
    let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
    let (mut u, mut v) = (vec![0.0; n], vec![0.0; n]);
    let mut worst: f64 = 0.0;
    for s in st {
        m.mass_matrix(&s.q, p, &mut a).unwrap();
        cs.mass_matrix(&s.q, pv, &mut b);
        worst = worst.max(rel_diff(&a, &b));
        m.coriolis_matrix(&s.q, &s.qd, p, &mut a).unwrap();
        cs.coriolis_matrix_col_major(&s.q, &s.qd, pv, &mut b);
        let bt: Vec<f64> = (0..n * n).map(|k| b[(k % n) * n + k / n]).collect();
        worst = worst.max(rel_diff(&a, &bt));
        m.gravity(&s.q, p, &mut u).unwrap();
        cs.gravity(&s.q, pv, &mut v);
        worst = worst.max(rel_diff(&u, &v));
        m.inverse_dynamics(&s.q, &s.qd, &s.qdd, p, &mut u).unwrap();
        cs.inverse_dynamics(&s.q, &s.qd, &s.qdd, pv, &mut v);
        worst = worst.max(rel_diff(&u, &v));
        cs.inverse_dynamics_rnea(&s.q, &s.qd, &s.qdd, pv, &mut v);
        worst = worst.max(rel_diff(&u, &v));
    }
    assert!(
        worst < 1e-9,
        "{robot}: CasADi C and the numeric model disagree ({worst:.2e} relative): not timing it"
    );
    println!("{robot}: CasADi C agrees with the numeric model to {worst:.1e} on the bench states");
}

/// Instruction-count mode (`--instructions K [ROBOT]`, run under `valgrind --tool=callgrind`, see
/// `benches/callgrind.sh`): calls every trait function of the generated and numeric models,
/// and every CasADi C function, exactly `K` times on the bench states, without Criterion, so
/// that each function's inclusive instruction count divided by `K` is its cost per call.
fn instruction_mode(k: usize, only: Option<&str>) {
    let p = payload();
    let pv = payload_vec(&p);
    for robot in ROBOTS.into_iter().filter(|r| only.is_none_or(|o| o == *r)) {
        let generated = robot_generated::find(robot).expect("shipped robot").model;
        let numeric = numeric_model(robot);
        let models: [&dyn RobotDynamics; 2] = [generated, &numeric];
        let n = numeric.dof();
        let st = states(&numeric, STATES, SEED);
        let (mut mat, mut v, mut t, mut w) =
            (vec![0.0; n * n], vec![0.0; n], [[0.0; 4]; 4], [0.0; 3]);
        for m in models {
            for i in 0..k {
                let s = &st[i % STATES];
                m.mass_matrix(black_box(&s.q), &p, &mut mat).unwrap();
                m.coriolis_matrix(black_box(&s.q), &s.qd, &p, &mut mat)
                    .unwrap();
                m.gravity(black_box(&s.q), &p, &mut v).unwrap();
                m.inverse_dynamics(black_box(&s.q), &s.qd, &s.qdd, &p, &mut v)
                    .unwrap();
                m.forward_kinematics(black_box(&s.q), &mut t).unwrap();
                m.tcp_velocity(black_box(&s.q), &s.qd, &mut w).unwrap();
                black_box((&mat, &v, &t, &w));
            }
        }
        if let Ok(mut cs) = casadi_c_bench::robot(robot) {
            for i in 0..k {
                let s = &st[i % STATES];
                cs.mass_matrix(black_box(&s.q), &pv, &mut mat);
                cs.coriolis_matrix_col_major(black_box(&s.q), &s.qd, &pv, &mut mat);
                cs.gravity(black_box(&s.q), &pv, &mut v);
                cs.inverse_dynamics(black_box(&s.q), &s.qd, &s.qdd, &pv, &mut v);
                cs.inverse_dynamics_rnea(black_box(&s.q), &s.qd, &s.qdd, &pv, &mut v);
                black_box((&mat, &v));
            }
        }
    }
}

/// Median and minimum over `passes` samples of the mean time per call (ns) of one pass of `f`
/// over the states `0..count`, in order.
fn time_passes(count: usize, passes: usize, mut f: impl FnMut(usize)) -> (f64, f64) {
    let mut per_call: Vec<f64> = (0..passes)
        .map(|_| {
            let t0 = Instant::now();
            for k in 0..count {
                f(k);
            }
            t0.elapsed().as_secs_f64() * 1e9 / count as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    (per_call[passes / 2], per_call[0])
}

fn report(robot: &str, op: &str, implementation: &str, (median, min): (f64, f64)) {
    println!("time {robot} {op} {implementation} {median:.2} {min:.2}");
}

/// The large-set timings of the generated model's inherent API (see the module comment).
macro_rules! large_generated {
    ($robot:literal, $ty:ty, $n:literal, $count:expr, $passes:expr) => {{
        const N: usize = $n;
        let (count, passes) = ($count, $passes);
        let m: $ty = <$ty>::default();
        check_generated(&m, $robot);
        let arr = |v: &[f64]| -> [f64; N] { v.try_into().expect("state length") };
        let st: Vec<([f64; N], [f64; N], [f64; N])> = states(&m, count, SEED)
            .iter()
            .map(|s| (arr(&s.q), arr(&s.qd), arr(&s.qdd)))
            .collect();
        let p = payload();
        let t = time_passes(count, passes, |k| {
            black_box(m.mass_matrix(black_box(&st[k].0), &p));
        });
        report($robot, "mass_matrix", "generated", t);
        let t = time_passes(count, passes, |k| {
            let s = &st[k];
            black_box(m.coriolis_matrix(black_box(&s.0), black_box(&s.1), &p));
        });
        report($robot, "coriolis_matrix", "generated", t);
        let t = time_passes(count, passes, |k| {
            black_box(m.gravity(black_box(&st[k].0), &p));
        });
        report($robot, "gravity", "generated", t);
        let t = time_passes(count, passes, |k| {
            let s = &st[k];
            black_box(m.inverse_dynamics(black_box(&s.0), black_box(&s.1), black_box(&s.2), &p));
        });
        report($robot, "inverse_dynamics", "generated", t);
        let t = time_passes(count, passes, |k| {
            let s = &st[k];
            let (q, qd) = (black_box(&s.0), black_box(&s.1));
            black_box((
                m.mass_matrix(q, &p),
                m.coriolis_matrix(q, qd, &p),
                m.gravity(q, &p),
            ));
        });
        report($robot, "b_c_g", "generated", t);
        let t = time_passes(count, passes, |k| {
            let s = &st[k];
            let (q, qd, qdd) = (black_box(&s.0), black_box(&s.1), black_box(&s.2));
            black_box((
                m.inverse_dynamics_derivatives(q, qd, qdd, &p),
                m.mass_matrix(q, &p),
            ));
        });
        report($robot, "rnea_derivatives", "generated", t);
        // At each state's own torque, so that the accelerations are the states' (as in the
        // C++ harness); the torques are computed before the timing.
        let tau: Vec<[f64; N]> = st
            .iter()
            .map(|s| m.inverse_dynamics(&s.0, &s.1, &s.2, &p))
            .collect();
        let t = time_passes(count, passes, |k| {
            let s = &st[k];
            black_box(
                robot_energy::simulate::forward_dynamics_derivatives(
                    &m,
                    black_box(&s.0),
                    black_box(&s.1),
                    black_box(&tau[k]),
                    &p,
                )
                .unwrap(),
            );
        });
        report($robot, "aba_derivatives", "generated", t);
        // robot_energy::batch over the whole set, per state, on 1 and 2 threads (the
        // same single-state calls through the trait, so the 1-thread row is the trait's cost).
        let flat = |f: fn(&([f64; N], [f64; N], [f64; N])) -> &[f64; N]| -> Vec<f64> {
            st.iter().flat_map(|s| f(s).iter().copied()).collect()
        };
        let (q, qd, qdd) = (flat(|s| &s.0), flat(|s| &s.1), flat(|s| &s.2));
        let mut out = vec![0.0; count * N];
        for (threads, name) in [(1, "batch_1_thread"), (2, "batch_2_threads")] {
            let (med, min) = time_passes(1, passes, |_| {
                robot_energy::batch::inverse_dynamics(&m, &q, &qd, &qdd, &p, &mut out, threads)
                    .unwrap();
                black_box(&out);
            });
            report(
                $robot,
                "inverse_dynamics",
                name,
                (med / count as f64, min / count as f64),
            );
        }
    }};
}

/// The large-set timings of CasADi's C (skipped, with the reason, where it is not built).
fn large_casadi(robot: &str, count: usize, passes: usize) {
    let mut cs = match casadi_c_bench::robot(robot) {
        Ok(cs) => cs,
        Err(why) => {
            println!("skipped {robot} casadi_c {why}");
            return;
        }
    };
    let reference = numeric_model(robot);
    let n = cs.dof();
    let st = states(&reference, count, SEED);
    let p = payload();
    let pv = payload_vec(&p);
    check_casadi(
        &mut cs,
        robot,
        &reference,
        &st[..STATES.min(count)],
        &p,
        &pv,
    );
    let (mut mat, mut mat2, mut v) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
    let t = time_passes(count, passes, |k| {
        cs.mass_matrix(black_box(&st[k].q), &pv, &mut mat);
        black_box(&mat);
    });
    report(robot, "mass_matrix", "casadi_c", t);
    let t = time_passes(count, passes, |k| {
        let s = &st[k];
        cs.coriolis_matrix_col_major(black_box(&s.q), black_box(&s.qd), &pv, &mut mat);
        black_box(&mat);
    });
    report(robot, "coriolis_matrix", "casadi_c", t);
    let t = time_passes(count, passes, |k| {
        cs.gravity(black_box(&st[k].q), &pv, &mut v);
        black_box(&v);
    });
    report(robot, "gravity", "casadi_c", t);
    let t = time_passes(count, passes, |k| {
        let s = &st[k];
        cs.inverse_dynamics_rnea(
            black_box(&s.q),
            black_box(&s.qd),
            black_box(&s.qdd),
            &pv,
            &mut v,
        );
        black_box(&v);
    });
    report(robot, "inverse_dynamics", "casadi_c_rnea", t);
    let t = time_passes(count, passes, |k| {
        let s = &st[k];
        let (q, qd) = (black_box(&s.q), black_box(&s.qd));
        cs.mass_matrix(q, &pv, &mut mat);
        cs.coriolis_matrix_col_major(q, qd, &pv, &mut mat2);
        cs.gravity(q, &pv, &mut v);
        black_box((&mat, &mat2, &v));
    });
    report(robot, "b_c_g", "casadi_c", t);
}

/// `--large N P [ROBOT]`: the large-set mode of the module comment, one `time ROBOT OP IMPL
/// MEDIAN_NS MIN_NS` line per function.
fn large_mode(count: usize, passes: usize, only: Option<&str>) {
    let wanted = |r: &str| only.is_none_or(|o| o == r);
    if wanted("kr5_arc") {
        large_generated!("kr5_arc", robot_generated::Kr5Arc, 6, count, passes);
        large_casadi("kr5_arc", count, passes);
    }
    if wanted("panda") {
        large_generated!("panda", robot_generated::Panda, 7, count, passes);
        large_casadi("panda", count, passes);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--instructions") {
        let k = args.get(i + 1).and_then(|s| s.parse().ok()).unwrap_or(1000);
        instruction_mode(k, args.get(i + 2).map(String::as_str));
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--large") {
        let number = |j: usize, default: usize| {
            args.get(i + j)
                .and_then(|s| s.parse().ok())
                .filter(|&v| v > 0)
                .unwrap_or(default)
        };
        large_mode(
            number(1, 20_000),
            number(2, 21),
            args.get(i + 3).map(String::as_str),
        );
        return;
    }
    let since = SystemTime::now();
    let mut c = common::criterion();
    bench_generated!(&mut c, "kr5_arc", robot_generated::Kr5Arc, 6);
    bench_generated!(&mut c, "panda", robot_generated::Panda, 7);
    for robot in ROBOTS {
        let numeric = numeric_model(robot);
        bench_trait_model(&mut c, robot, "numeric", &numeric);
        bench_casadi(&mut c, robot, &numeric);
    }
    c.final_summary();
    let groups: Vec<String> = ROBOTS
        .iter()
        .flat_map(|r| OPS.iter().map(move |o| format!("{r}/{o}")))
        .collect();
    common::print_ratios("dynamics", &groups, &IMPLS, since);
}
