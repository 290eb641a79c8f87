//! `simulate::forward_dynamics_derivatives` against Pinocchio's `computeABADerivatives`
//! (fixtures of `tools/urdf/pinocchio_check.py`: each sample's `tau` is the inverse dynamics at
//! its `qdd`, so the forward dynamics must give that `qdd` back), and its errors.

use robot_energy::simulate::{SimError, forward_dynamics_derivatives};
use robot_energy::{Payload, RobotDynamics};
use serde_json::Value;

robot_energy::robot!("generated/robots/urdf/ur5.urdf");
robot_energy::robot!("tests/fixtures/urdf/prismatic_arm.urdf");

fn floats(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(floats).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

/// Largest `|ours - Pinocchio's| / max(1, |Pinocchio's|)` over the fixture's samples.
fn against_pinocchio(m: &dyn RobotDynamics, name: &str) -> f64 {
    let path = format!(
        "{}/tests/fixtures/urdf/pinocchio_{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fx: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let rel = |a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
            .fold(0.0, f64::max)
    };
    let mut largest = 0.0f64;
    for s in fx["samples"].as_array().unwrap() {
        let (q, qd, tau) = (floats(&s["q"]), floats(&s["qd"]), floats(&s["tau"]));
        let d = forward_dynamics_derivatives(m, &q, &qd, &tau, &Payload::NONE).unwrap();
        largest = largest
            .max(rel(&d.qdd, &floats(&s["qdd"])))
            .max(rel(&d.dqdd_dq, &floats(&s["dqdd_dq"])))
            .max(rel(&d.dqdd_dqd, &floats(&s["dqdd_dqd"])))
            .max(rel(&d.dqdd_dtau, &floats(&s["dqdd_dtau"])));
    }
    largest
}

#[test]
fn forward_dynamics_derivatives_agree_with_pinocchio() {
    for (m, name) in [
        (&Ur5 as &dyn RobotDynamics, "ur5"),
        (&PrismaticArm, "prismatic_arm"),
    ] {
        let d = against_pinocchio(m, name);
        eprintln!("{name}: d qdd / d (q, qd, tau) vs computeABADerivatives: {d:e}");
        assert!(d < 1e-10, "{name}: {d:e}");
    }
}

#[test]
fn the_numeric_model_gives_the_generated_derivatives() {
    // The numeric model interprets the derivation robot! compiles: the same numbers to rounding.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/urdf/ur5.urdf"
    );
    let numeric = robot_spec::numeric::NumericModel::new(
        robot_spec::load(std::path::Path::new(path)).unwrap(),
    );
    let q = [0.3, -1.1, 0.7, 2.0, -0.4, 1.3];
    let qd = [0.5, -0.2, 1.1, -0.8, 0.3, 0.9];
    let tau = [10.0, -40.0, 12.0, 1.0, -0.5, 0.2];
    let p = Payload::NONE;
    let a = forward_dynamics_derivatives(&Ur5, &q, &qd, &tau, &p).unwrap();
    let b = forward_dynamics_derivatives(&numeric, &q, &qd, &tau, &p).unwrap();
    let worst = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .map(|(u, v)| (u - v).abs() / v.abs().max(1.0))
            .fold(0.0, f64::max)
    };
    assert!(worst(&a.qdd, &b.qdd) < 1e-12);
    assert!(worst(&a.dqdd_dq, &b.dqdd_dq) < 1e-12);
    assert!(worst(&a.dqdd_dqd, &b.dqdd_dqd) < 1e-12);
    assert!(worst(&a.dqdd_dtau, &b.dqdd_dtau) < 1e-12);
}

#[test]
fn forward_dynamics_derivatives_refuse_what_they_cannot_give() {
    let n = Ur5.dof();
    let z = vec![0.0; n];
    let e = forward_dynamics_derivatives(&Ur5, &z, &z, &z[1..], &Payload::NONE).unwrap_err();
    assert!(
        matches!(e, SimError::Dimension(d) if d.argument == "tau"),
        "{e:?}"
    );
    let e = forward_dynamics_derivatives(&Ur5, &z[1..], &z, &z, &Payload::NONE).unwrap_err();
    assert!(
        matches!(e, SimError::Dimension(d) if d.argument == "q"),
        "{e:?}"
    );
    let mut bad = z.clone();
    bad[2] = f64::NAN;
    let e = forward_dynamics_derivatives(&Ur5, &bad, &z, &z, &Payload::NONE).unwrap_err();
    assert!(
        matches!(e, SimError::NonFinite | SimError::SingularMassMatrix),
        "{e:?}"
    );
}
