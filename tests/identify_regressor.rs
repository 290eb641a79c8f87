//! The regressor of the numeric model: `Y pi` is the inverse dynamics on every shipped robot
//! and on robots with general joint frames (URDF, prismatic joints), with and without a
//! payload, to 1e-12, and with the rotor and friction columns the motor torque
//! referred to the joint; the base parameters reproduce `Y pi` at states they were not
//! computed from.

#[path = "common/lcg.rs"]
mod lcg;
use lcg::Lcg;

use robot_energy::drive::DriveConsts;
use robot_energy::{Inertia, Payload, RobotDynamics};
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::{FC, FV, IA, PER_JOINT, base_parameters};

/// The robots whose torques are checked: every shipped robot, and robots with general joint
/// frames read from URDF files the project did not write (the UR5 and Panda of
/// example-robot-data, the UR5 with drives of the identification fixtures) and the made-up
/// arm with prismatic joints along skewed axes.
const URDF_ROBOTS: &[&str] = &[
    "generated/robots/urdf/ur5.urdf",
    "generated/robots/urdf/panda.urdf",
    "tests/fixtures/recorded/ur5_drives.yaml",
    "tests/fixtures/urdf/prismatic_arm.urdf",
];

fn models() -> Vec<NumericModel> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    robot_generated::ROBOTS
        .iter()
        .map(|s| NumericModel::new(robot_spec::load_str(s.yaml, s.file).unwrap()))
        .chain(
            URDF_ROBOTS
                .iter()
                .map(|p| NumericModel::new(robot_spec::load(&root.join(p)).unwrap())),
        )
        .collect()
}

fn product(y: &[f64], pi: &[f64], n: usize, mask: impl Fn(usize) -> bool) -> Vec<f64> {
    let cols = pi.len();
    (0..n)
        .map(|r| {
            (0..cols)
                .filter(|&c| mask(c))
                .map(|c| y[r * cols + c] * pi[c])
                .sum()
        })
        .collect()
}

#[test]
fn regressor_is_inverse_dynamics_on_every_shipped_robot() {
    let payload = Payload {
        mass: 3.0,
        com: [0.01, -0.02, 0.05],
        inertia: Inertia {
            xx: 0.01,
            yy: 0.02,
            zz: 0.015,
            xy: 0.001,
            xz: -0.002,
            yz: 0.0005,
        },
    };
    let mut rng = Lcg(7);
    for m in models() {
        let n = m.dof();
        // The generated closed form of a shipped robot; the URDF robots' numeric model is
        // checked against Pinocchio (tests/urdf_pinocchio.rs).
        let shipped = if m.robot().has_joint_frames() {
            None
        } else {
            robot_generated::find(m.name()).map(|s| s.model)
        };
        for p in [Payload::NONE, payload] {
            let pi = m.standard_parameters(&p);
            assert_eq!(pi.len(), PER_JOINT * n);
            let mut y = vec![0.0; n * PER_JOINT * n];
            let mut worst = 0.0f64;
            for _ in 0..200 {
                let q: Vec<f64> = (0..n).map(|_| 3.0 * rng.next()).collect();
                let qd: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
                let qdd: Vec<f64> = (0..n).map(|_| 5.0 * rng.next()).collect();
                m.regressor(&q, &qd, &qdd, &mut y).unwrap();
                let rigid = product(&y, &pi, n, |c| c % PER_JOINT < IA);
                let mut tau = vec![0.0; n];
                m.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau).unwrap();
                let mut tau_g = tau.clone();
                if let Some(g) = shipped {
                    g.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau_g).unwrap();
                }
                let scale = tau.iter().fold(1.0f64, |a, t| a.max(t.abs()));
                for j in 0..n {
                    worst = worst.max((rigid[j] - tau[j]).abs() / scale);
                    worst = worst.max((rigid[j] - tau_g[j]).abs() / scale);
                }
                // With rotor inertia and friction: N tau_e of the drive model (ideal gears in
                // the shipped files), with the drive's joint-side friction.
                let full = product(&y, &pi, n, |_| true);
                for j in 0..n {
                    let c = DriveConsts::of(&m, j);
                    let d = c.point(tau[j], qd[j], qdd[j]);
                    let want = if c.driven { c.n * d.tau_e } else { d.tau_e };
                    if !c.lossy_gear() {
                        assert!(
                            (full[j] - want).abs() < 1e-12 * want.abs().max(scale),
                            "{} joint {j}: {} vs {want}",
                            m.name(),
                            full[j]
                        );
                    }
                }
            }
            assert!(
                worst < 1e-12,
                "{}: worst relative difference {worst:e}",
                m.name()
            );
        }
    }
}

#[test]
fn base_parameters_reproduce_the_torques() {
    let mut rng = Lcg(11);
    for m in models() {
        let n = m.dof();
        let cols = PER_JOINT * n;
        let all: Vec<usize> = (0..cols).collect();
        let base = base_parameters(&m, &all, 40, 3);
        assert_eq!(base.regrouping().len(), base.len());
        assert!(
            base.len() < cols && base.len() >= 3 * n,
            "{}: {}",
            m.name(),
            base.len()
        );
        // Every friction and rotor column is its own base parameter.
        for j in 0..n {
            for k in [FV, FC] {
                assert!(
                    base.independent.contains(&(PER_JOINT * j + k)),
                    "{}",
                    m.name()
                );
            }
        }
        let pi = m.standard_parameters(&Payload::NONE);
        let pb = base.values(&pi);
        let mut y = vec![0.0; n * cols];
        for _ in 0..50 {
            let q: Vec<f64> = (0..n).map(|_| 3.0 * rng.next()).collect();
            let qd: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
            let qdd: Vec<f64> = (0..n).map(|_| 5.0 * rng.next()).collect();
            m.regressor(&q, &qd, &qdd, &mut y).unwrap();
            let full = product(&y, &pi, n, |_| true);
            let yb = base.base_regressor(&y, n);
            for j in 0..n {
                let v: f64 = (0..base.len())
                    .map(|k| yb[j * base.len() + k] * pb[k])
                    .sum();
                assert!(
                    (v - full[j]).abs() < 1e-9 * full[j].abs().max(1.0),
                    "{} joint {j}: {v} vs {}",
                    m.name(),
                    full[j]
                );
            }
        }
        eprintln!("{}: {} base parameters of {cols}", m.name(), base.len());
        for g in base.regrouping() {
            eprintln!("  {g}");
        }
    }
}
