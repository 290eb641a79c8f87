//! The regressor `robot!` generates (`regressor`, inherent and through `RobotDynamics`)
//! against the numeric model's, and `Y pi` against the generated inverse dynamics, at 1e-12
//! on every shipped robot and on the UR5 of example-robot-data built from its URDF.

mod support;

use robot_core::{Payload, RegressorError, RobotDynamics};
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::{IA, PER_JOINT};
use support::Rng;

robot_dynamics::robot!("robots/urdf/ur5.urdf");

fn check(generated: &dyn RobotDynamics, numeric: &NumericModel) {
    let n = generated.dof();
    let cols = PER_JOINT * n;
    let pi = numeric.standard_parameters(&Payload::NONE);
    let (mut yg, mut yn) = (vec![0.0; n * cols], vec![0.0; n * cols]);
    let mut tau = vec![0.0; n];
    let mut rng = Rng::new(0x9e5 ^ n as u64);
    let (mut worst_y, mut worst_tau) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let q = rng.vec(n, -3.1, 3.1);
        let qd = rng.vec(n, -3.0, 3.0);
        let qdd = rng.vec(n, -10.0, 10.0);
        generated.regressor(&q, &qd, &qdd, &mut yg).unwrap();
        numeric.regressor(&q, &qd, &qdd, &mut yn).unwrap();
        let scale = yn.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for (a, b) in yg.iter().zip(&yn) {
            worst_y = worst_y.max((a - b).abs() / scale);
        }
        generated
            .inverse_dynamics(&q, &qd, &qdd, &Payload::NONE, &mut tau)
            .unwrap();
        let ts = tau.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for j in 0..n {
            let rigid: f64 = (0..cols)
                .filter(|c| c % PER_JOINT < IA)
                .map(|c| yg[j * cols + c] * pi[c])
                .sum();
            worst_tau = worst_tau.max((rigid - tau[j]).abs() / ts);
        }
    }
    eprintln!(
        "{}: regressor {worst_y:.1e}, Y pi against tau {worst_tau:.1e}",
        generated.name()
    );
    assert!(worst_y < 1e-12, "{}: {worst_y:e}", generated.name());
    assert!(worst_tau < 1e-12, "{}: {worst_tau:e}", generated.name());
}

#[test]
fn generated_regressor_is_the_numeric_one_and_gives_the_inverse_dynamics() {
    for s in robot_generated::ROBOTS {
        let robot = robot_spec::load_str(s.yaml, s.file).unwrap();
        check(s.model, &NumericModel::new(robot));
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/urdf/ur5.urdf");
    check(
        &Ur5,
        &NumericModel::new(robot_spec::load(std::path::Path::new(path)).unwrap()),
    );
}

#[test]
fn wrong_lengths_are_errors_and_the_inherent_function_fills_every_entry() {
    let m = robot_generated::find("planar2").unwrap().model;
    let mut y = vec![0.0; 2 * 26 - 1];
    let e = m
        .regressor(&[0.0; 2], &[0.0; 2], &[0.0; 2], &mut y)
        .unwrap_err();
    assert!(matches!(e, RegressorError::Dimension(d) if d.argument == "y" || d.argument == "out"));
    let e = m
        .regressor(&[0.0; 3], &[0.0; 2], &[0.0; 2], &mut y)
        .unwrap_err();
    assert!(matches!(e, RegressorError::Dimension(d) if d.argument == "q"));
    let mut out = vec![f64::NAN; 2 * 26];
    robot_generated::Planar2
        .regressor(&[0.3, -0.2], &[0.5, 0.0], &[1.0, 2.0], &mut out)
        .unwrap();
    assert!(out.iter().all(|v| v.is_finite()));
    // Row 1, joint 1's Coulomb column: sign(0) = 0; joint 0's: sign(0.5) = 1.
    assert_eq!(out[12], 1.0);
    assert_eq!(out[26 + 2 * PER_JOINT - 1], 0.0);
}
