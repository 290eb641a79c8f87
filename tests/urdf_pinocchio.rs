//! The shipped URDF arms against Pinocchio's own URDF parser and algorithms: fixtures written
//! by `tools/urdf/pinocchio_check.py fixtures` (Pinocchio 4.1, `buildModelFromUrdf`, gravity
//! -9.81 z), compared with the numeric model and with the closed-form expressions that
//! `robot!` compiles. No Python is needed here.

use robot_core::{Payload, RobotDynamics};
use robot_spec::numeric::NumericModel;
use robot_spec::urdf::{UrdfOptions, load};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn fixture(name: &str) -> Value {
    let path = format!(
        "{}/tests/fixtures/urdf/pinocchio_{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(floats).collect(),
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

/// Largest difference per quantity over the fixture's samples, numeric model and closed form.
fn compare(name: &str) -> Vec<(&'static str, f64)> {
    let fx = fixture(name);
    let path = format!(
        "{}/{}",
        env!("CARGO_MANIFEST_DIR"),
        fx["urdf"].as_str().unwrap()
    );
    let options = UrdfOptions {
        tip: fx["tip"].as_str().map(str::to_owned),
        ..UrdfOptions::default()
    };
    let robot = load(std::path::Path::new(&path), &options).unwrap().robot;
    let names: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<&str> = fx["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        names, expected,
        "{name}: the chain's joints are Pinocchio's"
    );
    let n = robot.dof();
    let dy = robot_spec::derive::derive(&robot);
    let model = NumericModel::new(robot);
    let p = Payload::NONE;
    let mut out: Vec<(&str, f64)> = vec![
        ("tau", 0.0),
        ("mass_matrix", 0.0),
        ("gravity", 0.0),
        ("coriolis_qd", 0.0),
        ("tip_pose", 0.0),
        ("closed_form", 0.0),
    ];
    for s in fx["samples"].as_array().unwrap() {
        let (q, qd, qdd) = (floats(&s["q"]), floats(&s["qd"]), floats(&s["qdd"]));
        let mut tau = vec![0.0; n];
        let mut b = vec![0.0; n * n];
        let mut g = vec![0.0; n];
        let mut c = vec![0.0; n * n];
        let mut t = [[0.0; 4]; 4];
        model.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau).unwrap();
        model.mass_matrix(&q, &p, &mut b).unwrap();
        model.gravity(&q, &p, &mut g).unwrap();
        model.coriolis_matrix(&q, &qd, &p, &mut c).unwrap();
        model.forward_kinematics(&q, &mut t).unwrap();
        let cqd: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| c[i * n + j] * qd[j]).sum())
            .collect();
        let t: Vec<f64> = t.iter().flatten().copied().collect();
        let got = [
            worst(&tau, &floats(&s["tau"])),
            worst(&b, &floats(&s["mass_matrix"])),
            worst(&g, &floats(&s["gravity_torque"])),
            worst(&cqd, &floats(&s["coriolis_qd"])),
            worst(&t, &floats(&s["tip_pose"])),
        ];
        // The expressions `robot!` turns into code, interpreted.
        let pm = [0.0; 7];
        let mut closed = 0.0f64;
        let cqd_closed: Vec<f64> = {
            let c = dy.eval(&dy.coriolis_matrix, &q, &qd, &qdd, &p, &pm);
            (0..n)
                .map(|i| (0..n).map(|j| c[i * n + j] * qd[j]).sum())
                .collect()
        };
        closed = closed.max(worst(&cqd_closed, &floats(&s["coriolis_qd"])));
        for (ids, want) in [
            (&dy.inverse_dynamics, floats(&s["tau"])),
            (&dy.mass_matrix, floats(&s["mass_matrix"])),
            (&dy.gravity, floats(&s["gravity_torque"])),
            (&dy.forward_kinematics, floats(&s["tip_pose"])),
        ] {
            let v = dy.eval(ids, &q, &qd, &qdd, &p, &pm);
            closed = closed.max(worst(&v, &want));
        }
        for (k, d) in got.iter().chain([closed].iter()).enumerate() {
            out[k].1 = out[k].1.max(*d);
        }
    }
    out
}

fn assert_agrees(name: &str) {
    let diffs = compare(name);
    for (what, d) in &diffs {
        assert!(
            d.is_finite() && *d < TOL,
            "{name} {what}: {d:e} from Pinocchio\n{diffs:?}"
        );
    }
    eprintln!("{name}: largest differences from Pinocchio {diffs:?}");
}

#[test]
fn ur5_agrees_with_pinocchio() {
    assert_agrees("ur5");
}

#[test]
fn panda_agrees_with_pinocchio() {
    assert_agrees("panda");
}

/// Prismatic joints (numeric model and closed form): a made-up arm with a vertical lift, a skewed revolute
/// axis, a prismatic joint along a skewed axis and a continuous joint
/// (`tests/fixtures/urdf/prismatic_arm.urdf`).
#[test]
fn a_prismatic_arm_agrees_with_pinocchio() {
    assert_agrees("prismatic_arm");
}

/// Prismatic joints in the parts of the numeric model the fixtures do not cover: kinetic
/// energy against `1/2 qd^T B qd`, the tool point's velocity against a difference of positions.
#[test]
fn prismatic_kinetic_energy_and_tcp_velocity_are_consistent() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/urdf/prismatic_arm.urdf"
    );
    let mut robot = load(std::path::Path::new(path), &UrdfOptions::default())
        .unwrap()
        .robot;
    robot.tcp = [0.05, -0.02, 0.1];
    let model = NumericModel::new(robot);
    let (q, qd) = ([0.3, 0.5, 0.1, 1.0], [0.2, 0.1, -0.1, 0.5]);
    let mut b = vec![0.0; 16];
    model.mass_matrix(&q, &Payload::NONE, &mut b).unwrap();
    let quad: f64 = (0..4)
        .map(|i| (0..4).map(|j| qd[i] * b[i * 4 + j] * qd[j]).sum::<f64>())
        .sum();
    let ke = model.kinetic_energy(&q, &qd, &Payload::NONE).unwrap();
    assert!((ke - 0.5 * quad).abs() < 1e-13, "{ke} {}", 0.5 * quad);
    let mut v = [0.0; 3];
    model.tcp_velocity(&q, &qd, &mut v).unwrap();
    let h = 1e-6;
    let at = |s: f64| {
        let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
        model.tcp_position(&qs).unwrap()
    };
    let (p1, p0) = (at(h), at(-h));
    for k in 0..3 {
        let fd = (p1[k] - p0[k]) / (2.0 * h);
        assert!((fd - v[k]).abs() < 1e-8, "{k}: {fd} {}", v[k]);
    }
}
