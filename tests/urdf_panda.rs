//! The URDF Panda (generated/robots/urdf/panda.urdf, example-robot-data) against the shipped
//! DH Panda (generated/robots/panda.yaml, Franka's modified-DH table with the link parameters
//! of Gaz et al. 2019, the same numbers the URDF carries): two descriptions of one arm, in
//! different frames and formats, must give the same joint-space dynamics and tool pose.
//!
//! The DH description ends at the flange and has no hand, so the URDF's hand and fingers are
//! made massless here (their inertials removed) and its chain ends at `panda_link8`, the
//! flange. The DH Panda's link 1 has its centre of mass at z = 0 where the URDF has
//! -0.04762 m: along joint 1's axis, which changes no torque.

#[path = "common/lcg.rs"]
mod lcg;
use lcg::Lcg;

use robot_core::{Payload, RobotDynamics};
use robot_spec::numeric::NumericModel;
use robot_spec::urdf::{UrdfOptions, from_str};

fn urdf_arm() -> robot_spec::Robot {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/urdf/panda.urdf"
    );
    let mut text = std::fs::read_to_string(path).unwrap();
    for link in ["panda_hand", "panda_leftfinger", "panda_rightfinger"] {
        let start = text.find(&format!("<link name=\"{link}\">")).unwrap();
        let from = start + text[start..].find("<inertial>").unwrap();
        let to = from + text[from..].find("</inertial>").unwrap() + "</inertial>".len();
        text.replace_range(from..to, "");
    }
    let options = UrdfOptions {
        tip: Some("panda_link8".into()),
        ..UrdfOptions::default()
    };
    from_str(&text, path, &options).unwrap().robot
}

fn dh_arm() -> robot_spec::Robot {
    robot_spec::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/panda.yaml"
    )))
    .unwrap()
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn urdf_panda_matches_the_dh_panda() {
    let urdf = NumericModel::new(urdf_arm());
    let dh = NumericModel::new(dh_arm());
    let generated = robot_generated::find("panda").unwrap().model;
    assert_eq!(urdf.dof(), 7);
    let names: Vec<&str> = (0..7).map(|i| urdf.joint_name(i).unwrap()).collect();
    assert_eq!(names[0], "panda_joint1");
    let p = Payload::NONE;
    let n = 7;
    let mut rng = Lcg(17);
    let mut largest = [0.0f64; 6];
    for _ in 0..20 {
        let q: Vec<f64> = (0..n).map(|_| 2.5 * rng.next()).collect();
        let qd: Vec<f64> = (0..n).map(|_| 2.0 * rng.next()).collect();
        let qdd: Vec<f64> = (0..n).map(|_| 5.0 * rng.next()).collect();
        let models: [&dyn RobotDynamics; 3] = [&urdf, &dh, generated];
        let eval = |m: &dyn RobotDynamics| {
            let mut b = vec![0.0; n * n];
            let mut c = vec![0.0; n * n];
            let mut g = vec![0.0; n];
            let mut tau = vec![0.0; n];
            let mut t = [[0.0; 4]; 4];
            m.mass_matrix(&q, &p, &mut b).unwrap();
            m.coriolis_matrix(&q, &qd, &p, &mut c).unwrap();
            m.gravity(&q, &p, &mut g).unwrap();
            m.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau).unwrap();
            m.forward_kinematics(&q, &mut t).unwrap();
            (b, c, g, tau, t)
        };
        let (b, c, g, tau, t) = eval(models[0]);
        for m in &models[1..] {
            let (b2, c2, g2, tau2, t2) = eval(*m);
            largest[0] = largest[0].max(worst(&b, &b2));
            largest[1] = largest[1].max(worst(&c, &c2));
            largest[2] = largest[2].max(worst(&g, &g2));
            largest[3] = largest[3].max(worst(&tau, &tau2));
            // The URDF's tip is the flange: the DH robot's tool centre point, with frame 7's
            // axes.
            let d = m.tcp();
            let tcp: Vec<f64> = (0..3)
                .map(|r| t2[r][3] + (0..3).map(|k| t2[r][k] * d[k]).sum::<f64>())
                .collect();
            let pos = [t[0][3], t[1][3], t[2][3]];
            largest[4] = largest[4].max(worst(&pos, &tcp));
            let rot = |t: &[[f64; 4]; 4]| -> Vec<f64> {
                (0..3).flat_map(|r| t[r][..3].to_vec()).collect()
            };
            largest[5] = largest[5].max(worst(&rot(&t), &rot(&t2)));
        }
    }
    eprintln!(
        "largest |URDF - DH| over 20 states: B, C, g, tau, flange position, rotation: {largest:?}"
    );
    for d in largest {
        assert!(d < 1e-12, "{largest:?}");
    }
}

#[test]
fn the_hand_and_fingers_are_merged_into_link_7() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/urdf/panda.urdf"
    );
    let r = robot_spec::urdf::load(std::path::Path::new(path), &UrdfOptions::default()).unwrap();
    // Default tip: after locking the fingers, the hand's frames all hang on joint 7.
    assert_eq!(r.chain.tip, "panda_link7");
    let merged: Vec<&str> = r.chain.merged.iter().map(|m| m.link.as_str()).collect();
    for l in [
        "panda_link8",
        "panda_hand",
        "panda_hand_tcp",
        "panda_leftfinger",
        "panda_rightfinger",
    ] {
        assert!(merged.contains(&l), "{merged:?}");
    }
    let m7 = r.robot.joints[6].link.mass;
    assert!((m7 - (0.735522 + 0.73 + 2.0 * 0.015)).abs() < 1e-12, "{m7}");
}
