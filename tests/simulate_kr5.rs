//! The full simulation on the KR 5 arc (numeric reference model): energy balance, work against
//! gravity, tracking, and the DC-bus limit.
//!
//! The numeric model is slow in a debug build (about 3 ms per integration step), so these runs
//! are short and use a 2 kHz PWM (current loop 1257 rad/s, step 0.1 ms).
mod common;

use robot_energy::Payload;
use robot_energy::simulate::{Command, FnReference, SimConfig, SimResult, simulate};
use robot_spec::numeric::NumericModel;

fn kr5() -> (NumericModel, Vec<f64>, Vec<f64>) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots/kr5_arc.yaml");
    let robot = robot_spec::load(&path).expect("kr5_arc.yaml loads");
    let a = robot.pose("start").unwrap().q.clone();
    let b = robot.pose("goal").unwrap().q.clone();
    (NumericModel::new(robot), a, b)
}

/// A quintic rest-to-rest move from `a` to `a + share (b - a)` in `t_f`.
fn run(model: &NumericModel, a: &[f64], b: &[f64], share: f64, t_f: f64) -> SimResult {
    let (a, b) = (a.to_vec(), b.to_vec());
    let reference = FnReference {
        dof: 6,
        duration: t_f,
        f: move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            for i in 0..6 {
                (q[i], qd[i], qdd[i]) =
                    common::sim::quintic(a[i], a[i] + share * (b[i] - a[i]), t_f, t);
            }
        },
    };
    let mut config = SimConfig::default();
    config.bandwidths.pwm_hz = 2000.0;
    config.decimation = 100;
    simulate(model, Command::Track(&reference), &config).unwrap()
}

#[test]
fn kr5_balance_work_and_tracking() {
    let (model, a, b) = kr5();
    let share = 0.1;
    let r = run(&model, &a, &b, share, 0.3);
    let e = r.energy;
    let scale = e.drawn_j + e.regenerated_j;
    let balance = e.net_j
        - (e.copper_j
            + e.friction_j
            + e.joint_friction_j
            + e.inverter_j
            + e.mechanical_j
            + e.rotor_j
            + e.magnetic_j);
    assert!(e.joint_friction_j > 0.0 && e.inverter_j > 0.0);
    // Same argument as the one-drive test: the accumulators share RK4 with the state.
    assert!(
        balance.abs() < 1e-7 * scale,
        "balance off by {balance} J of {scale} J"
    );
    // The work on the arm is its energy change, taken at the simulated end state (the trace
    // ends with it): a check of the forward dynamics against the numeric model's energies.
    let tr = &r.trace;
    let k = tr.len() - 1;
    let (q1, qd1) = (&tr.q[6 * k..6 * k + 6], &tr.qd[6 * k..6 * k + 6]);
    let de = model.potential_energy(q1, &Payload::NONE).unwrap()
        + model.kinetic_energy(q1, qd1, &Payload::NONE).unwrap()
        - model.potential_energy(&a, &Payload::NONE).unwrap();
    assert!(
        (e.mechanical_j - de).abs() < 1e-7 * scale,
        "arm work {} J vs energy change {de} J, tracking error {}",
        e.mechanical_j,
        r.max_tracking_error
    );
    assert!(r.feasible, "{:?}", r.drives);
    // The feed-forward carries the motion; what is left comes from the current loop's lag of
    // 1/w_c = 0.8 ms behind the torque feed-forward (measured 6e-5 rad here).
    assert!(
        r.max_tracking_error < 3e-4,
        "tracking error {}",
        r.max_tracking_error
    );
}

/// The whole default move in 0.25 s needs far more than the 323 V a 560 V bus gives (the
/// rotors would turn at several times their rated speed).
#[test]
fn kr5_too_fast_is_infeasible() {
    let (model, a, b) = kr5();
    let r = run(&model, &a, &b, 1.0, 0.25);
    assert!(!r.feasible);
    assert!(
        r.drives.iter().any(|d| d.voltage_limit_hit),
        "{:?}",
        r.drives
    );
    assert!(r.energy.energy_j.is_finite());
}
