//! Forward dynamics of the arm with its drives inverts the drive-side inverse dynamics.
mod common;

use common::Planar2;
use common::sim::motor;
use robot_energy::simulate::{
    DriveConstants, JointSide, MAX_DOF, Workspace, cholesky_solve, forward_dynamics,
};
use robot_energy::{Drive, Payload, RobotDynamics};

/// Motor torque that produces `qdd` at `(q, qd)`, by the gear convention of MODEL.md section 3
/// (loss on the driven side).
fn motor_torque(robot: &Planar2, q: &[f64], qd: &[f64], qdd: &[f64]) -> [f64; 2] {
    let mut tau = [0.0; 2];
    robot
        .inverse_dynamics(q, qd, qdd, &Payload::NONE, &mut tau)
        .unwrap();
    let mut out = [0.0; 2];
    for i in 0..2 {
        let d = robot.drives[i].unwrap();
        let (nr, eta, m) = (d.gear_ratio, d.gear_efficiency, d.motor);
        let tau_load = if tau[i] * qd[i] >= 0.0 {
            tau[i] / (nr * eta)
        } else {
            tau[i] * eta / nr
        };
        let w = nr * qd[i];
        out[i] = tau_load + m.j * nr * qdd[i] + m.b * w + m.tau_c * w.signum();
    }
    out
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let mut m = motor();
    m.tau_c = 0.03;
    let drives = [
        Drive {
            gear_ratio: 120.0,
            gear_efficiency: 0.8,
            gear_efficiency_backward: 0.8,
            inverter: None,
            motor: m,
        },
        Drive {
            gear_ratio: -60.0,
            gear_efficiency: 0.9,
            gear_efficiency_backward: 0.9,
            inverter: None,
            motor: m,
        },
    ];
    let robot = Planar2::on_bus(drives);
    let dc = DriveConstants::from_model(&robot).unwrap();
    let mut ws = Workspace::default();
    let mut side = JointSide {
        tau_joint: [0.0; MAX_DOF],
        tau_load: [0.0; MAX_DOF],
    };
    // Every sign combination of speed and acceleration, so that each joint is seen motoring
    // and braking, against and with gravity.
    let mut worst: f64 = 0.0;
    for (k, &(q1, q2)) in [(0.3, -0.7), (-1.2, 1.9), (2.5, 0.1)].iter().enumerate() {
        for s1 in [-1.0, 1.0] {
            for s2 in [-1.0, 1.0] {
                for a in [-1.0, 1.0] {
                    let q = [q1, q2];
                    let qd = [0.8 * s1, 1.3 * s2];
                    let qdd = [4.0 * a, -7.0 * a * (k as f64 - 1.0)];
                    let tau_e = motor_torque(&robot, &q, &qd, &qdd);
                    let mut got = [0.0; 2];
                    forward_dynamics(
                        &robot,
                        &dc,
                        &q,
                        &qd,
                        &tau_e,
                        &Payload::NONE,
                        &mut ws,
                        &mut got,
                        &mut side,
                    )
                    .unwrap();
                    for i in 0..2 {
                        worst = worst.max((got[i] - qdd[i]).abs());
                    }
                }
            }
        }
    }
    // Round-off of a 2x2 solve on values of order 10.
    assert!(worst < 1e-10, "largest qdd error {worst}");
}

#[test]
fn cholesky_solves_spd_systems() {
    // A = M M^T + n I for a fixed non-symmetric M is symmetric positive definite.
    let n = 7;
    let mut a = [0.0; MAX_DOF * MAX_DOF];
    let m = |i: usize, j: usize| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0;
    for i in 0..n {
        for j in 0..n {
            let mut s = if i == j { n as f64 } else { 0.0 };
            for k in 0..n {
                s += m(i, k) * m(j, k);
            }
            a[i * MAX_DOF + j] = s;
        }
    }
    let x: Vec<f64> = (0..n).map(|i| i as f64 - 2.5).collect();
    let mut b = [0.0; MAX_DOF];
    for i in 0..n {
        b[i] = (0..n).map(|j| a[i * MAX_DOF + j] * x[j]).sum();
    }
    let mut f = a;
    assert!(cholesky_solve(n, &mut f, &mut b));
    for i in 0..n {
        assert!((b[i] - x[i]).abs() < 1e-12, "x[{i}] = {} vs {}", b[i], x[i]);
    }
    // Not positive definite: reported, not a NaN solution.
    let mut bad = [0.0; MAX_DOF * MAX_DOF];
    bad[0] = 1.0;
    bad[1] = 2.0;
    bad[MAX_DOF] = 2.0;
    bad[MAX_DOF + 1] = 1.0;
    let mut rhs = [1.0; MAX_DOF];
    assert!(!cholesky_solve(2, &mut bad, &mut rhs));
}

/// The full simulation of the two-link arm tracks a move and the work it does on the arm is
/// the potential energy change (at rest at both ends).
#[test]
fn two_link_tracks_and_balances() {
    use common::sim::quintic;
    use robot_energy::simulate::{Command, FnReference, SimConfig, simulate};
    let m = motor();
    let robot = Planar2::on_bus([
        Drive {
            gear_ratio: 120.0,
            gear_efficiency: 0.9,
            gear_efficiency_backward: 0.9,
            inverter: None,
            motor: m,
        },
        Drive {
            gear_ratio: 80.0,
            gear_efficiency: 0.9,
            gear_efficiency_backward: 0.9,
            inverter: None,
            motor: m,
        },
    ]);
    let (a, b) = ([-0.3, 0.4], [0.9, -0.6]);
    let t_f = 1.2;
    let reference = FnReference {
        dof: 2,
        duration: t_f,
        f: move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            for i in 0..2 {
                (q[i], qd[i], qdd[i]) = quintic(a[i], b[i], t_f, t);
            }
        },
    };
    let r = simulate(&robot, Command::Track(&reference), &SimConfig::default()).unwrap();
    assert!(r.feasible, "{:?}", r.drives);
    assert!(
        r.max_tracking_error < 1e-3,
        "tracking error {}",
        r.max_tracking_error
    );
    let dep = robot.potential(&b) - robot.potential(&a);
    let e = r.energy;
    // RK4 global error at the default step is far below this; the residual speed at the end
    // (the arm is at rest to the tracking accuracy) dominates.
    assert!(
        (e.mechanical_j - dep).abs() < 1e-4 * dep.abs(),
        "work {} vs {dep}",
        e.mechanical_j
    );
}
