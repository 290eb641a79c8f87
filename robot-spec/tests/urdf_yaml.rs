//! A robot YAML that takes its arm from a URDF (`urdf:`, `tip:`) and adds what a URDF lacks:
//! drives and friction per joint name, cabinet, payload, tool point, poses.

use robot_spec::urdf::{UrdfOptions, load as load_urdf};
use std::path::{Path, PathBuf};

const DRIVE: &str = "{gear_ratio: 101, motor: {pole_pairs: 4, rs: 0.5, ld: 1.0e-3, lq: 1.0e-3, psi_m: 0.05, j: 1.0e-5, b: 1.0e-5}}";

/// A scratch directory holding a copy of the shipped UR5 URDF and `robot.yaml` with `body`.
fn scratch(case: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("urdf_yaml_{}_{case}", std::process::id()));
    std::fs::create_dir_all(dir.join("urdf")).unwrap();
    let ur5 = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../generated/robots/urdf/ur5.urdf"
    );
    std::fs::copy(ur5, dir.join("urdf/ur5.urdf")).unwrap();
    let yaml = dir.join("robot.yaml");
    std::fs::write(&yaml, body).unwrap();
    yaml
}

fn good() -> String {
    format!(
        "name: ur5_energy
urdf: urdf/ur5.urdf
tip: tool0
drives:
  shoulder_pan_joint: {DRIVE}
  elbow_joint: {DRIVE}
friction:
  elbow_joint: {{coulomb: 0.5, viscous: 0.2}}
cabinet: {{dc_bus: 48, auxiliary_power: 30}}
payload: {{mass: 1.0, com: [0, 0, 0.05]}}
tcp: [0, 0, 0.1]
poses:
  home: [0, -1.57, 0, -1.57, 0, 0]
"
    )
}

#[test]
fn a_yaml_around_a_urdf_adds_drives_friction_payload_and_poses() {
    let yaml = scratch("good", &good());
    let r = robot_spec::load(&yaml).unwrap();
    assert_eq!(r.name, "ur5_energy");
    assert_eq!(r.dof(), 6);
    assert!(r.has_joint_frames());
    let bare = load_urdf(
        &yaml.parent().unwrap().join("urdf/ur5.urdf"),
        &UrdfOptions {
            tip: Some("tool0".into()),
            ..UrdfOptions::default()
        },
    )
    .unwrap()
    .robot;
    for (j, b) in r.joints.iter().zip(&bare.joints) {
        assert_eq!(j.name, b.name);
        assert_eq!(j.frame, b.frame);
        assert_eq!(j.link, b.link);
        assert_eq!(j.limits, b.limits);
    }
    assert_eq!(r.joints[0].drive.unwrap().gear_ratio, 101.0);
    assert!(r.joints[1].drive.is_none());
    assert_eq!(r.joints[2].friction.coulomb, 0.5);
    assert_eq!(r.joints[2].friction.viscous, 0.2);
    assert_eq!(r.cabinet.dc_bus, Some(48.0));
    assert_eq!(r.payload.mass, 1.0);
    assert_eq!(r.tcp, [0.0, 0.0, 0.1]);
    assert_eq!(r.pose("home").unwrap().q[1], -1.57);
    let _ = std::fs::remove_dir_all(yaml.parent().unwrap());
}

fn errors(case: &str, body: &str) -> robot_spec::SpecErrors {
    let yaml = scratch(case, body);
    let e = robot_spec::load(&yaml).unwrap_err();
    let _ = std::fs::remove_dir_all(yaml.parent().unwrap());
    e
}

#[test]
fn a_drive_for_a_joint_not_on_the_chain_is_refused_with_the_names() {
    let body = good().replace("  elbow_joint: {gear", "  elbow: {gear");
    let e = errors("unknown_joint", &body);
    assert_eq!(e.len(), 1, "{e}");
    let e = &e.errors[0];
    assert_eq!(e.path, "drives.elbow");
    assert!(e.message.contains("not a joint of the chain"), "{e}");
    assert!(
        e.help
            .as_deref()
            .unwrap()
            .contains("did you mean `elbow_joint`"),
        "{e}"
    );
    assert_eq!(e.line, 6);
}

#[test]
fn drive_values_are_checked_as_in_a_dh_table() {
    let body = good().replacen("rs: 0.5", "rs: -0.5", 1);
    let e = errors("bad_drive", &body);
    assert_eq!(e.errors[0].path, "drives.shoulder_pan_joint.motor.rs");
    assert!(e.to_string().contains("ohm"), "{e}");
}

#[test]
fn dh_fields_and_urdf_fields_exclude_each_other() {
    let body = good().replace("tip: tool0\n", "tip: tool0\ndh_convention: standard\n");
    let e = errors("both", &body);
    assert_eq!(e.errors[0].path, "dh_convention");
    assert!(e.errors[0].message.contains("exclude each other"), "{e}");
    let dh = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/robots/two_link.yaml"
    ))
    .unwrap();
    let e = errors("tip_without_urdf", &format!("{dh}tip: tool0\n"));
    assert_eq!(e.errors[0].path, "tip");
    assert!(
        e.errors[0]
            .message
            .contains("applies to a robot given by `urdf`"),
        "{e}"
    );
    // Neither a DH table nor a URDF.
    let e = errors("neither", "name: nothing\n");
    let messages: Vec<&str> = e.iter().map(|e| e.message.as_str()).collect();
    assert_eq!(
        messages,
        ["missing field `dh_convention`", "missing field `joints`"],
        "{e}"
    );
    assert!(
        e.errors[1].help.as_deref().unwrap().contains("urdf: path"),
        "{e}"
    );
}

#[test]
fn a_missing_urdf_is_named_at_its_key() {
    let body = good().replace("urdf/ur5.urdf", "urdf/ur10.urdf");
    let e = errors("missing_urdf", &body);
    let e = &e.errors[0];
    assert_eq!(e.path, "urdf");
    assert_eq!(e.line, 2);
    assert!(e.message.contains("ur10.urdf"), "{e}");
    assert!(
        e.help
            .as_deref()
            .unwrap()
            .contains("relative to the directory"),
        "{e}"
    );
}

#[test]
fn urdf_problems_are_reported_in_the_urdf() {
    let yaml = scratch("bad_urdf", &good());
    let urdf = yaml.parent().unwrap().join("urdf/ur5.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap().replacen(
        "<mass value=\"3.7\"/>",
        "<mass value=\"-3.7\"/>",
        1,
    );
    std::fs::write(&urdf, text).unwrap();
    let e = robot_spec::load(&yaml).unwrap_err();
    let e0 = &e.errors[0];
    assert!(Path::new(&e0.file).ends_with("urdf/ur5.urdf"), "{e}");
    assert_eq!(
        e0.path,
        "/robot/link[@name='shoulder_link']/inertial/mass@value"
    );
    let _ = std::fs::remove_dir_all(yaml.parent().unwrap());
}

#[test]
fn poses_are_checked_against_the_urdf_limits() {
    let body = good().replace(
        "home: [0, -1.57, 0, -1.57, 0, 0]",
        "home: [0, -1.57, 4, -1.57, 0, 0]",
    );
    let e = errors("pose_limits", &body);
    assert_eq!(e.errors[0].path, "poses.home[2]");
    assert!(e.errors[0].message.contains("elbow_joint"), "{e}");
    let body = good().replace("home: [0, -1.57, 0, -1.57, 0, 0]", "home: [0, 0]");
    let e = errors("pose_length", &body);
    assert_eq!(e.errors[0].path, "poses.home");
}

#[test]
fn a_misspelt_field_in_a_named_drive_is_found_by_the_schema_walk() {
    let body = good().replacen("psi_m:", "psi:", 1);
    let e = errors("psi", &body);
    assert_eq!(e.errors[0].path, "drives.shoulder_pan_joint.motor.psi");
    assert!(
        e.errors[0]
            .help
            .as_deref()
            .unwrap()
            .contains("did you mean `psi_m`"),
        "{e}"
    );
}

/// A scratch directory holding the prismatic test arm's URDF and `robot.yaml` with `drives`.
fn prismatic_errors(case: &str, drives: &str) -> String {
    let dir = std::env::temp_dir().join(format!("urdf_yaml_{}_{case}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arm = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/urdf/prismatic_arm.urdf"
    );
    std::fs::copy(arm, dir.join("arm.urdf")).unwrap();
    let yaml = dir.join("robot.yaml");
    std::fs::write(
        &yaml,
        format!("name: arm\nurdf: arm.urdf\ndrives:\n{drives}"),
    )
    .unwrap();
    let e = robot_spec::load(&yaml).unwrap_err().to_string();
    let _ = std::fs::remove_dir_all(&dir);
    e
}

const MOTOR: &str =
    "{pole_pairs: 4, rs: 0.5, ld: 1.0e-3, lq: 1.0e-3, psi_m: 0.05, j: 1.0e-5, b: 1.0e-5}";

#[test]
fn a_prismatic_drive_takes_lead_in_metres_per_motor_turn() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/robots/screw_arm.yaml"
    );
    let r = robot_spec::load(Path::new(path)).unwrap();
    assert_eq!(
        r.joints[0].drive.unwrap().gear_ratio,
        std::f64::consts::TAU / 0.01
    );
    assert_eq!(r.joints[1].drive.unwrap().gear_ratio, 100.0);
    assert_eq!(
        r.joints[2].drive.unwrap().gear_ratio,
        std::f64::consts::TAU / -0.005
    );
}

#[test]
fn a_prismatic_drive_without_lead_is_refused_naming_lead() {
    let e = prismatic_errors(
        "no_lead",
        &format!("  lift: {{gear_efficiency: 0.9, motor: {MOTOR}}}\n"),
    );
    assert!(
        e.contains("error: drives.lift.lead: the joint is prismatic: its drive needs `lead`"),
        "{e}"
    );
    assert!(e.contains("robot.yaml:4:9"), "{e}");
    assert!(e.contains("metres of travel per motor revolution"), "{e}");
    // `gear_ratio` on a prismatic joint, `lead` on a revolute one, a zero lead: each located.
    let e = prismatic_errors(
        "swapped",
        &format!(
            "  reach: {{gear_ratio: 100, motor: {MOTOR}}}\n  shoulder: {{lead: 0.01, motor: {MOTOR}}}\n  lift: {{lead: 0, motor: {MOTOR}}}\n"
        ),
    );
    assert!(e.contains("error: drives.reach.gear_ratio: the joint is prismatic: its drive takes `lead`, not `gear_ratio`"), "{e}");
    assert!(
        e.contains("error: drives.shoulder.lead: `lead` is for the drive of a prismatic joint"),
        "{e}"
    );
    assert!(
        e.contains("error: drives.lift.lead: lead must not be zero"),
        "{e}"
    );
    assert!(e.contains("3 errors"), "{e}");
}

#[test]
fn a_dh_drive_is_revolute_and_refuses_lead() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/robots/two_link.yaml");
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains("gear_ratio: "));
    let bad = text.replacen("gear_ratio: ", "lead: ", 1);
    let e = robot_spec::load_str(&bad, "two_link.yaml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(
            ".drive.lead: `lead` is for the drive of a prismatic joint, and this joint is revolute"
        ),
        "{e}"
    );
}

#[test]
fn acceleration_limits_are_given_per_joint_name() {
    let body = good().replace(
        "friction:\n",
        "qdd_max: {shoulder_pan_joint: 10, elbow_joint: 8}\nfriction:\n",
    );
    let yaml = scratch("qdd_max", &body);
    let r = robot_spec::load(&yaml).unwrap();
    let _ = std::fs::remove_dir_all(yaml.parent().unwrap());
    assert_eq!(r.joints[0].limits.qdd_max, Some(10.0));
    assert_eq!(r.joints[1].limits.qdd_max, None);
    assert_eq!(r.joints[2].limits.qdd_max, Some(8.0));
    let bad = good().replace(
        "friction:\n",
        "qdd_max: {shoulder_pan_joint: -1, elbw_joint: 8}\nfriction:\n",
    );
    let e = errors("qdd_max_bad", &bad).to_string();
    assert!(
        e.contains("error: qdd_max.shoulder_pan_joint: must be positive"),
        "{e}"
    );
    assert!(
        e.contains("error: qdd_max.elbw_joint: `elbw_joint` is not a joint of the chain"),
        "{e}"
    );
    assert!(e.contains("did you mean `elbow_joint`?"), "{e}");
}
