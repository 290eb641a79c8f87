//! `robot!` on URDF arms, compiled in this (downstream) crate: a bare URDF
//! (`robot!("robots/urdf/ur5.urdf")`, the default chain), a robot YAML that takes its arm
//! from one (`urdf:` and `tip: tool0`), and a made-up arm with prismatic joints. Their generated code is compared with Pinocchio's
//! answers (fixtures of `tools/urdf/pinocchio_check.py`) and with the numeric model.

use robot_core::{Payload, RobotDynamics};
use robot_spec::numeric::NumericModel;

robot_dynamics::robot!("robots/urdf/ur5.urdf");
robot_dynamics::robot!("robots/urdf/panda.urdf");
robot_dynamics::robot!("tests/urdf/ur5_tool0.yaml");
robot_dynamics::robot!("../tests/fixtures/urdf/prismatic_arm.urdf");

fn floats(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().flat_map(floats).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Largest difference from the fixture over its samples: tau, B, g, tip pose.
fn against_pinocchio(m: &dyn RobotDynamics, fixture: &str) -> f64 {
    let path = format!(
        "{}/../tests/fixtures/urdf/pinocchio_{fixture}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fx: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let n = m.dof();
    let p = Payload::NONE;
    let mut largest = 0.0f64;
    for s in fx["samples"].as_array().unwrap() {
        let (q, qd, qdd) = (floats(&s["q"]), floats(&s["qd"]), floats(&s["qdd"]));
        let (mut tau, mut b, mut g) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
        let mut t = [[0.0; 4]; 4];
        m.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau).unwrap();
        m.mass_matrix(&q, &p, &mut b).unwrap();
        m.gravity(&q, &p, &mut g).unwrap();
        m.forward_kinematics(&q, &mut t).unwrap();
        let t: Vec<f64> = t.iter().flatten().copied().collect();
        largest = largest
            .max(worst(&tau, &floats(&s["tau"])))
            .max(worst(&b, &floats(&s["mass_matrix"])))
            .max(worst(&g, &floats(&s["gravity_torque"])))
            .max(worst(&t, &floats(&s["tip_pose"])));
    }
    largest
}

#[test]
fn generated_urdf_robots_agree_with_pinocchio() {
    // The fixtures end the UR5 at `tool0` and the Panda at `panda_hand_tcp`; the dynamics do
    // not depend on the tip frame, the pose does, so the bare UR5 (chain ending at
    // `wrist_3_link`) is compared through the YAML that names `tool0`.
    let d = against_pinocchio(&Ur5Tool0, "ur5");
    assert!(d < 1e-9, "ur5_tool0: {d:e}");
    eprintln!("generated UR5 (tip tool0) vs Pinocchio: {d:e}");
    // Two prismatic joints, one on a skewed axis; the chain ends at `tool`, as the fixture's.
    let d = against_pinocchio(&PrismaticArm, "prismatic_arm");
    assert!(d < 1e-9, "prismatic_arm: {d:e}");
    eprintln!("generated prismatic arm vs Pinocchio: {d:e}");
}

/// Largest difference of `d tau / d q` and `d tau / d qd` from Pinocchio's
/// `computeRNEADerivatives` over the fixture's samples, relative to `max(1, |Pinocchio's|)`;
/// the torque of the same call is checked to equal `inverse_dynamics` bit for bit.
fn derivatives_against_pinocchio(m: &dyn RobotDynamics, fixture: &str) -> f64 {
    let path = format!(
        "{}/../tests/fixtures/urdf/pinocchio_{fixture}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fx: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let n = m.dof();
    let p = Payload::NONE;
    let rel = |a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
            .fold(0.0, f64::max)
    };
    let mut largest = 0.0f64;
    for s in fx["samples"].as_array().unwrap() {
        let (q, qd, qdd) = (floats(&s["q"]), floats(&s["qd"]), floats(&s["qdd"]));
        let (mut tau, mut dq, mut dqd) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
        m.inverse_dynamics_derivatives(&q, &qd, &qdd, &p, &mut tau, &mut dq, &mut dqd)
            .unwrap();
        let mut alone = vec![0.0; n];
        m.inverse_dynamics(&q, &qd, &qdd, &p, &mut alone).unwrap();
        assert_eq!(tau, alone, "{fixture}: tau of the derivatives call");
        largest = largest
            .max(rel(&dq, &floats(&s["dtau_dq"])))
            .max(rel(&dqd, &floats(&s["dtau_dqd"])));
    }
    largest
}

#[test]
fn generated_derivatives_agree_with_pinocchio() {
    for (m, fixture) in [
        (&Ur5 as &dyn RobotDynamics, "ur5"),
        (&Panda, "panda"),
        (&PrismaticArm, "prismatic_arm"),
    ] {
        let d = derivatives_against_pinocchio(m, fixture);
        eprintln!("generated {fixture} d tau / d (q, qd) vs computeRNEADerivatives: {d:e}");
        assert!(d < 1e-10, "{fixture}: {d:e}");
    }
}

#[test]
fn the_bare_urdf_type_matches_the_numeric_model() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/urdf/ur5.urdf");
    for (generated, file) in [
        (&Ur5 as &dyn RobotDynamics, path.to_owned()),
        (
            &Panda as &dyn RobotDynamics,
            path.replace("ur5.urdf", "panda.urdf"),
        ),
        (
            &PrismaticArm as &dyn RobotDynamics,
            path.replace(
                "robots/urdf/ur5.urdf",
                "../tests/fixtures/urdf/prismatic_arm.urdf",
            ),
        ),
    ] {
        let robot = robot_spec::load(std::path::Path::new(&file)).unwrap();
        let numeric = NumericModel::new(robot);
        let n = generated.dof();
        assert_eq!(n, numeric.dof());
        let p = Payload::NONE;
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.7).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 1.0 + 0.4 * i as f64).collect();
        let mut a = vec![0.0; n];
        let mut b = vec![0.0; n];
        generated
            .inverse_dynamics(&q, &qd, &qdd, &p, &mut a)
            .unwrap();
        numeric.inverse_dynamics(&q, &qd, &qdd, &p, &mut b).unwrap();
        assert!(worst(&a, &b) < 1e-12, "{file}: {a:?} {b:?}");
        let (mut ca, mut cb) = (vec![0.0; n * n], vec![0.0; n * n]);
        generated.coriolis_matrix(&q, &qd, &p, &mut ca).unwrap();
        numeric.coriolis_matrix(&q, &qd, &p, &mut cb).unwrap();
        assert!(worst(&ca, &cb) < 1e-12, "{file}");
        generated.mass_matrix(&q, &p, &mut ca).unwrap();
        numeric.mass_matrix(&q, &p, &mut cb).unwrap();
        assert!(worst(&ca, &cb) < 1e-12, "{file}");
        generated.gravity(&q, &p, &mut a).unwrap();
        numeric.gravity(&q, &p, &mut b).unwrap();
        assert!(worst(&a, &b) < 1e-12, "{file}");
        let (mut ta, mut tb) = ([[0.0; 4]; 4], [[0.0; 4]; 4]);
        generated.forward_kinematics(&q, &mut ta).unwrap();
        numeric.forward_kinematics(&q, &mut tb).unwrap();
        assert!(
            worst(ta.as_flattened(), tb.as_flattened()) < 1e-12,
            "{file}"
        );
        let (mut va, mut vb) = ([0.0; 3], [0.0; 3]);
        generated.tcp_velocity(&q, &qd, &mut va).unwrap();
        numeric.tcp_velocity(&q, &qd, &mut vb).unwrap();
        assert!(worst(&va, &vb) < 1e-12, "{file}");
    }
    assert_eq!(Ur5::JOINT_NAMES[0], "shoulder_pan_joint");
    assert_eq!(Ur5::DH_A, [0.0; 6]);
}
