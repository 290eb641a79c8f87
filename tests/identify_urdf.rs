//! Identification's output for robots read from a URDF: the calibrated robot is written as a
//! URDF of its chain and a robot YAML naming it (`identify::yaml::write_with_urdf`), which
//! read back to the same arm (frames, links, drives, limits; the link frames, and so the
//! regressor's parameters, unchanged); and the UR5 fixtures are what the generator writes.

#[path = "common/lcg.rs"]
mod lcg;
use lcg::Lcg;

#[path = "common/ident_ur5.rs"]
mod ident_ur5;

use robot_energy::identify::yaml;
use robot_energy::{Payload, RobotDynamics};
use robot_spec::Robot;
use robot_spec::numeric::NumericModel;

fn root(p: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("identify_urdf_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `robot` as `<dir>/<stem>.yaml` and `.urdf` and loads it back.
fn round_trip(robot: &Robot, dir: &std::path::Path, stem: &str) -> Robot {
    let urdf_name = format!("{stem}.urdf");
    let (y, u) = yaml::write_with_urdf(robot, &yaml::Notes::default(), &urdf_name).unwrap();
    let u = u.expect("a robot with joint frames gets a URDF");
    std::fs::write(dir.join(&urdf_name), u).unwrap();
    let path = dir.join(format!("{stem}.yaml"));
    std::fs::write(&path, y).unwrap();
    robot_spec::load(&path).unwrap_or_else(|e| panic!("{stem}: {e}"))
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale.max(1.0)
}

/// Same arm: everything but the frames' representation equal, frames and links to rounding,
/// kinematics, dynamics and the standard parameters (link frames) equal at random states.
fn assert_same_arm(a: &Robot, b: &Robot, what: &str) {
    assert_eq!(a.name, b.name, "{what}");
    assert_eq!(a.gravity, b.gravity, "{what}");
    assert_eq!(a.cabinet, b.cabinet, "{what}");
    assert_eq!(a.payload, b.payload, "{what}");
    assert_eq!(a.tcp, b.tcp, "{what}");
    assert_eq!(a.poses, b.poses, "{what}");
    assert_eq!(a.dof(), b.dof(), "{what}");
    for (x, y) in a.joints.iter().zip(&b.joints) {
        assert_eq!(x.name, y.name, "{what}");
        assert_eq!(x.limits, y.limits, "{what} {}", x.name);
        assert_eq!(x.drive, y.drive, "{what} {}", x.name);
        assert_eq!(x.friction, y.friction, "{what} {}", x.name);
        assert_eq!(
            x.frame.map(|f| f.kind),
            y.frame.map(|f| f.kind),
            "{what} {}",
            x.name
        );
        assert_eq!(x.link.mass, y.link.mass, "{what} {}", x.name);
    }
    let (ma, mb) = (NumericModel::new(a.clone()), NumericModel::new(b.clone()));
    let (pa, pb) = (
        ma.standard_parameters(&Payload::NONE),
        mb.standard_parameters(&Payload::NONE),
    );
    let scale = pa.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for (k, (x, y)) in pa.iter().zip(&pb).enumerate() {
        assert!(close(*x, *y, scale), "{what}: parameter {k}: {x} vs {y}");
    }
    let n = a.dof();
    let mut rng = Lcg(5);
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
        let qd: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
        let qdd: Vec<f64> = (0..n).map(|_| 4.0 * rng.next()).collect();
        let (mut ta, mut tb) = (vec![0.0; n], vec![0.0; n]);
        ma.inverse_dynamics(&q, &qd, &qdd, &a.payload, &mut ta)
            .unwrap();
        mb.inverse_dynamics(&q, &qd, &qdd, &b.payload, &mut tb)
            .unwrap();
        let s = ta.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for j in 0..n {
            assert!(
                close(ta[j], tb[j], s),
                "{what}: tau {j}: {} vs {}",
                ta[j],
                tb[j]
            );
        }
        let (mut fa, mut fb) = ([[0.0; 4]; 4], [[0.0; 4]; 4]);
        ma.forward_kinematics(&q, &mut fa).unwrap();
        mb.forward_kinematics(&q, &mut fb).unwrap();
        for r in 0..4 {
            for c in 0..4 {
                assert!(
                    close(fa[r][c], fb[r][c], 1.0),
                    "{what}: pose {fa:?} vs {fb:?}"
                );
            }
        }
    }
}

#[test]
fn urdf_robots_are_written_as_a_urdf_and_a_yaml_that_read_back_to_the_same_arm() {
    let dir = scratch("round_trip");
    let mut robots: Vec<(String, Robot)> = [
        "generated/robots/urdf/ur5.urdf",
        "generated/robots/urdf/panda.urdf",
        "generated/tests/urdf/ur5_tool0.yaml",
        "tests/fixtures/urdf/prismatic_arm.urdf",
        ident_ur5::NOMINAL,
    ]
    .iter()
    .map(|p| (p.to_string(), robot_spec::load(&root(p)).unwrap()))
    .collect();
    // A payload, a tool centre point, gravity and poses survive too.
    let mut r = ident_ur5::nominal();
    r.payload = Payload {
        mass: 1.5,
        com: [0.01, 0.0, 0.04],
        ..Payload::NONE
    };
    r.tcp = [0.0, 0.02, 0.15];
    r.gravity = [0.0, 0.5, -9.8];
    robots.push(("ur5 with payload".into(), r));
    for (k, (what, robot)) in robots.iter().enumerate() {
        let back = round_trip(robot, &dir, &format!("r{k}"));
        assert_same_arm(robot, &back, what);
        // Written again, the files are the same (a fixed point).
        let again = round_trip(&back, &dir, &format!("s{k}"));
        assert_same_arm(&back, &again, what);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_dh_robot_is_one_yaml_file() {
    let r = robot_spec::load_str(
        robot_generated::find("kr5_arc").unwrap().yaml,
        "kr5_arc.yaml",
    )
    .unwrap();
    let (y, u) = yaml::write_with_urdf(&r, &yaml::Notes::default(), "x.urdf").unwrap();
    assert!(u.is_none());
    assert_eq!(robot_spec::load_str(&y, "x.yaml").unwrap(), r);
}

#[test]
fn ur5_fixtures_are_what_the_generator_writes_and_load() {
    let (y, u) = ident_ur5::truth_files();
    for (file, text) in [(ident_ur5::TRUE_YAML, &y), (ident_ur5::TRUE_URDF, &u)] {
        let path = ident_ur5::fixture(file);
        if std::env::var("IDENTIFY_FIXTURES").as_deref() == Ok("write") {
            std::fs::write(&path, text).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            &on_disk, text,
            "{file} is stale: rewrite it (tests/common/ident_ur5.rs)"
        );
    }
    let truth = robot_spec::load(&ident_ur5::fixture(ident_ur5::TRUE_YAML)).unwrap();
    assert_same_arm(&ident_ur5::truth(), &truth, "ur5 truth");
}

/// `excite` on an arm with prismatic joints (the regressor's rows for them are forces): the
/// motion stays inside the travel, in m, and the speed limits.
#[test]
fn excite_handles_prismatic_joints() {
    use robot_energy::identify::excite::{ExciteOptions, excite};
    let r = robot_spec::load(&root("tests/fixtures/urdf/prismatic_arm.urdf")).unwrap();
    assert!(r.has_prismatic_joints());
    let e = excite(
        &r,
        &ExciteOptions {
            period: 4.0,
            harmonics: 3,
            iterations: 10,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(e.condition.is_finite() && e.condition >= 1.0);
    let n = r.dof();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 0..=400 {
        e.eval(4.0 * i as f64 / 400.0, &mut q, &mut qd, &mut qdd);
        for (j, joint) in r.joints.iter().enumerate() {
            if let Some([lo, hi]) = joint.limits.q {
                assert!(q[j] >= lo && q[j] <= hi, "{}: {}", joint.name, q[j]);
            }
            if let Some(v) = joint.limits.qd_max {
                assert!(qd[j].abs() <= v, "{}: {}", joint.name, qd[j]);
            }
        }
    }
}
