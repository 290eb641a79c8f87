//! Loading valid descriptions: every field arrives in SI units, defaults apply, positions and
//! key paths of errors are right.

use std::path::Path;

use robot_spec::{DhConvention, load, load_str};

const TWO_LINK: &str = include_str!("robots/two_link.yaml");

#[test]
fn the_example_robot_loads_with_every_field() {
    let r = load(Path::new("tests/robots/two_link.yaml")).unwrap();
    assert_eq!(r.name, "two_link");
    assert_eq!(r.convention, DhConvention::Standard);
    assert_eq!(r.gravity, [0.0, -9.81, 0.0]);
    assert_eq!(r.dof(), 2);
    let s = &r.joints[0];
    assert_eq!(
        (s.name.as_str(), s.a, s.alpha, s.d),
        ("shoulder", 0.5, 0.0, 0.0)
    );
    // deg(170) in the file.
    let q = s.limits.q.unwrap();
    assert!((q[1] - 170f64.to_radians()).abs() < 1e-15 && q[0] == -q[1]);
    assert_eq!(s.limits.qd_max, Some(3.0));
    assert_eq!(s.limits.qdd_max, Some(20.0));
    assert_eq!(s.link.mass, 2.0);
    assert_eq!(s.link.com, [-0.25, 0.0, 0.0]);
    assert_eq!(s.link.inertia.yy, 0.0427);
    let d = s.drive.unwrap();
    assert_eq!((d.gear_ratio, d.gear_efficiency), (100.0, 0.9));
    assert_eq!(d.motor.pole_pairs, 4);
    assert_eq!(
        (d.motor.rs, d.motor.ld, d.motor.lq, d.motor.psi_m),
        (0.6, 0.003, 0.003, 0.1)
    );
    assert_eq!(
        (d.motor.j, d.motor.b, d.motor.tau_c),
        (3.0e-5, 1.0e-5, 0.01)
    );
    assert_eq!(
        (d.motor.i_max, d.motor.speed_max),
        (Some(10.0), Some(628.0))
    );
    let e = &r.joints[1];
    assert_eq!(e.limits.qd_max, None);
    let ed = e.drive.unwrap();
    // Defaults of optional drive fields.
    assert_eq!(
        (ed.gear_ratio, ed.gear_efficiency, ed.motor.tau_c),
        (-80.0, 1.0, 0.0)
    );
    assert_eq!((ed.motor.i_max, ed.motor.speed_max), (None, None));
    assert_eq!(r.cabinet.dc_bus, Some(560.0));
    assert_eq!(r.cabinet.auxiliary_power, 50.0);
    assert_eq!(r.payload.mass, 0.5);
    assert_eq!(r.payload.com, [0.0, 0.0, 0.02]);
    assert_eq!(r.payload.inertia, robot_spec::Inertia::ZERO);
    assert_eq!(r.tcp, [0.05, 0.0, 0.0]);
    assert_eq!(r.poses.len(), 2);
    assert_eq!(r.poses[0].name, "home");
    let reach = &r.pose("reach").unwrap().q;
    assert!((reach[0] - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    assert!((reach[1] + 30f64.to_radians()).abs() < 1e-15);
    assert!((r.moving_mass() - 3.5).abs() < 1e-15);
}

#[test]
fn optional_sections_default() {
    let text = "name: one\ndh_convention: modified\njoints:\n  - name: q\n    a: 0\n    alpha: 0\n    d: 0\n    link: {mass: 0, com: [0, 0, 0], inertia: {xx: 0, yy: 0, zz: 0, xy: 0, xz: 0, yz: 0}}\n";
    let r = load_str(text, "one.yaml").unwrap();
    assert_eq!(r.convention, DhConvention::Modified);
    assert_eq!(r.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(r.joints[0].drive, None);
    assert_eq!(r.joints[0].theta_offset, 0.0);
    assert_eq!(r.joints[0].limits, robot_spec::JointLimits::default());
    assert_eq!(r.cabinet, robot_spec::Cabinet::default());
    assert!(r.payload.is_none());
    assert_eq!(r.tcp, [0.0; 3]);
    assert!(r.poses.is_empty());
}

#[test]
fn an_error_carries_file_line_column_path_and_help() {
    let text = TWO_LINK.replace("      mass: 1.5", "      mass: -1.5");
    let errors = load_str(&text, "arm.yaml").unwrap_err();
    assert_eq!(errors.len(), 1);
    let e = &errors.errors[0];
    let line = TWO_LINK
        .lines()
        .position(|l| l == "      mass: 1.5")
        .unwrap()
        + 1;
    assert_eq!((e.file.as_str(), e.line, e.column), ("arm.yaml", line, 13));
    assert_eq!(e.path, "joints[1].link.mass");
    assert_eq!(e.width, 4);
    assert!(e.help.is_some());
}

#[test]
fn errors_come_in_file_order_even_when_keys_are_not() {
    // `cabinet` before `joints`, and a bad value in each.
    let text = TWO_LINK
        .replace("      mass: 2.0", "      mass: -2.0")
        .replace("cabinet:\n  dc_bus: 560.0\n  auxiliary_power: 50.0\n", "")
        .replace("joints:\n", "cabinet: {dc_bus: 0}\njoints:\n");
    let errors = load_str(&text, "arm.yaml").unwrap_err();
    let paths: Vec<&str> = errors.iter().map(|e| e.path.as_str()).collect();
    assert_eq!(paths, ["cabinet.dc_bus", "joints[0].link.mass"]);
    assert!(errors.errors[0].line < errors.errors[1].line);
}

#[test]
fn near_boundary_inertia_within_tolerance_is_accepted() {
    // A thin disc: zz = xx + yy, with the last digit rounded (relative error 1.5e-7).
    let text = TWO_LINK.replace(
        "xx: 0.001, yy: 0.0205, zz: 0.0205",
        "xx: 0.3333333, yy: 0.3333333, zz: 0.6666667",
    );
    assert!(load_str(&text, "arm.yaml").is_ok());
    // Beyond the tolerance it is an error.
    let text = TWO_LINK.replace(
        "xx: 0.001, yy: 0.0205, zz: 0.0205",
        "xx: 0.3333, yy: 0.3333, zz: 0.6667",
    );
    let errors = load_str(&text, "arm.yaml").unwrap_err();
    assert!(
        errors.errors[0].message.contains("triangle inequality"),
        "{errors}"
    );
}

#[test]
fn the_triangle_inequality_is_checked_in_principal_axes() {
    // Diagonal entries satisfy it, but the principal moments (0.1, 0.1 +- 0.09) do not:
    // 0.01 + 0.1 < 0.19.
    let text = TWO_LINK.replace(
        "xx: 0.001, yy: 0.0205, zz: 0.0205, xy: 0.0",
        "xx: 0.1, yy: 0.1, zz: 0.1, xy: 0.09",
    );
    let errors = load_str(&text, "arm.yaml").unwrap_err();
    assert!(
        errors.errors[0].message.contains("principal axes"),
        "{errors}"
    );
}

#[test]
fn robot_names_must_be_snake_case_identifiers_and_not_keywords() {
    for (name, ok) in [
        ("kr5_arc", true),
        ("a", true),
        ("Kr5", false),
        ("5axis", false),
        ("my-arm", false),
        ("type", false),
        ("\"\"", false),
    ] {
        let text = TWO_LINK.replace("name: two_link", &format!("name: {name}"));
        assert_eq!(load_str(&text, "arm.yaml").is_ok(), ok, "{name}");
    }
}

#[test]
fn joint_names_must_be_unique() {
    let text = TWO_LINK.replace("name: elbow", "name: shoulder");
    let errors = load_str(&text, "arm.yaml").unwrap_err();
    assert_eq!(errors.errors[0].path, "joints[1].name");
    assert!(errors.errors[0].message.contains("duplicate joint name"));
}

#[test]
fn error_text_is_rustc_like() {
    let text = "name: x\ndh_convention: standard\njoints: []\n";
    let errors = load_str(text, "x.yaml").unwrap_err();
    assert_eq!(
        errors.to_string(),
        "error: joints: a robot needs at least one joint, found none\n --> x.yaml:3:9\n  |\n3 | joints: []\n  |         ^\n  = help: list the joints base to tool, each with `name`, `a`, `alpha`, `d` and `link`"
    );
}

#[test]
fn anchors_and_merge_keys_share_a_motor() {
    let shared = TWO_LINK.replace(
        "      motor:\n        pole_pairs: 4",
        "      motor: &m\n        pole_pairs: 4",
    );
    let aliased = shared.replace(
        "motor: {pole_pairs: 3, rs: 0.9, ld: 0.002, lq: 0.0025, psi_m: 0.05, j: 1.0e-5, b: 0.0}",
        "motor: *m",
    );
    let r = load_str(&aliased, "arm.yaml").unwrap();
    assert_eq!(
        r.joints[1].drive.unwrap().motor,
        r.joints[0].drive.unwrap().motor
    );
    let merged = shared.replace(
        "motor: {pole_pairs: 3, rs: 0.9, ld: 0.002, lq: 0.0025, psi_m: 0.05, j: 1.0e-5, b: 0.0}",
        "motor: {<<: *m, rs: 0.9}",
    );
    let r = load_str(&merged, "arm.yaml").unwrap();
    let (m0, m1) = (
        r.joints[0].drive.unwrap().motor,
        r.joints[1].drive.unwrap().motor,
    );
    assert_eq!((m1.rs, m1.ld, m1.pole_pairs), (0.9, m0.ld, m0.pole_pairs));
}

#[test]
fn angles_may_be_written_in_degrees_or_as_expressions() {
    let text = TWO_LINK
        .replacen("    alpha: 0.0", "    alpha: !degrees 90", 1)
        .replacen("    alpha: 0.0", "    alpha: -pi/2", 1);
    let r = load_str(&text, "arm.yaml").unwrap();
    assert!((r.joints[0].alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((r.joints[1].alpha + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn drive_chain_fields_default_to_a_loss_free_chain() {
    let r = load_str(TWO_LINK, "two_link.yaml").unwrap();
    let d = r.joints[0].drive.unwrap();
    // The backward efficiency follows the forward one.
    assert_eq!(d.gear_efficiency_backward, d.gear_efficiency);
    assert_eq!(d.inverter, None);
    assert_eq!(d.motor.winding_temperature, 20.0);
    assert_eq!(d.motor.copper_coefficient, 0.00393);
    // Exactly `rs` at the reference temperature.
    assert_eq!(d.motor.resistance().to_bits(), d.motor.rs.to_bits());
    for j in &r.joints {
        assert_eq!(j.friction, robot_spec::JointFriction::ZERO);
    }
    assert_eq!(r.cabinet.dc_link, robot_spec::DcLink::Shared);
    assert_eq!(r.cabinet.supply_efficiency, 1.0);
}

#[test]
fn drive_chain_fields_reach_the_robot_and_the_numeric_model() {
    use robot_core::RobotDynamics;
    let text = TWO_LINK
        .replace(
            "      gear_efficiency: 0.9\n",
            "      gear_efficiency: 0.9\n      gear_efficiency_backward: 0.8\n      \
             inverter: {v_threshold: 1.1, r_on: 0.05, switching_energy: 2.0e-6, switching_frequency: 8000}\n",
        )
        .replace(
            "        speed_max: 628.0\n",
            "        speed_max: 628.0\n        winding_temperature: 100\n        copper_coefficient: 0.004\n",
        )
        .replace(
            "    drive:\n      gear_ratio: -80.0",
            "    friction: {coulomb: 1.5, viscous: 0.25}\n    drive:\n      gear_ratio: -80.0",
        )
        .replace(
            "  auxiliary_power: 50.0\n",
            "  auxiliary_power: 50.0\n  dc_link: per_drive\n  supply_efficiency: 0.96\n",
        );
    let r = load_str(&text, "chain.yaml").unwrap();
    let d = r.joints[0].drive.unwrap();
    assert_eq!((d.gear_efficiency, d.gear_efficiency_backward), (0.9, 0.8));
    assert_eq!(
        d.inverter,
        Some(robot_spec::Inverter {
            v_threshold: 1.1,
            r_on: 0.05,
            switching_energy: 2.0e-6,
            switching_frequency: 8000.0,
        })
    );
    assert_eq!(
        (d.motor.winding_temperature, d.motor.copper_coefficient),
        (100.0, 0.004)
    );
    assert!((d.motor.resistance() - 0.6 * (1.0 + 0.004 * 80.0)).abs() < 1e-15);
    // Joint 0 has no friction entry, joint 1 has one.
    assert_eq!(r.joints[0].friction, robot_spec::JointFriction::ZERO);
    let f = robot_spec::JointFriction {
        coulomb: 1.5,
        viscous: 0.25,
    };
    assert_eq!(r.joints[1].friction, f);
    assert_eq!(r.cabinet.dc_link, robot_spec::DcLink::PerDrive);
    assert_eq!(r.cabinet.supply_efficiency, 0.96);
    // A file's `friction: {}` is no friction.
    let empty = TWO_LINK.replace(
        "    drive:\n      gear_ratio: -80.0",
        "    friction: {}\n    drive:\n      gear_ratio: -80.0",
    );
    let e = load_str(&empty, "empty.yaml").unwrap();
    assert_eq!(e.joints[1].friction, robot_spec::JointFriction::ZERO);

    let model = robot_spec::numeric::NumericModel::new(r);
    assert_eq!(model.joint_friction(0), robot_spec::JointFriction::ZERO);
    assert_eq!(model.joint_friction(1), f);
    assert_eq!(model.joint_friction(2), robot_spec::JointFriction::ZERO);
    assert_eq!(model.drive(0), Some(d));
    assert_eq!(model.cabinet().supply_efficiency, 0.96);
}

#[test]
fn joint_friction_torque_is_coulomb_sign_plus_viscous() {
    let f = robot_spec::JointFriction {
        coulomb: 2.0,
        viscous: 0.5,
    };
    assert_eq!(f.torque(0.0), 0.0);
    assert_eq!(f.torque(2.0), 3.0);
    assert_eq!(f.torque(-2.0), -3.0);
    // No friction adds exactly nothing, at any speed.
    for qd in [-3.0, 0.0, 1e-300, 7.0] {
        let tau = 1.25_f64;
        assert_eq!(
            (tau + robot_spec::JointFriction::ZERO.torque(qd)).to_bits(),
            tau.to_bits()
        );
    }
}

#[test]
fn names_up_to_the_cap_and_radix_prefixed_integers_are_accepted() {
    let long = "j".repeat(robot_spec::validate::MAX_NAME_CHARS);
    let text = TWO_LINK
        .replace("  - name: elbow\n", &format!("  - name: {long}\n"))
        .replace("        pole_pairs: 4\n", "        pole_pairs: 0o1750\n")
        .replace("      gear_ratio: 100.0\n", "      gear_ratio: 0x64\n");
    let r = load_str(&text, "names.yaml").unwrap();
    assert_eq!(r.joints[1].name, long);
    let d = r.joints[0].drive.unwrap();
    assert_eq!(d.motor.pole_pairs, robot_spec::validate::MAX_POLE_PAIRS);
    assert_eq!(d.gear_ratio, 100.0);
    // One more character is refused.
    let text = TWO_LINK.replace("  - name: elbow\n", &format!("  - name: {long}j\n"));
    let e = load_str(&text, "names.yaml").unwrap_err().to_string();
    assert!(
        e.contains("joint name is too long: 65 characters, at most 64"),
        "{e}"
    );
}

#[test]
fn a_unit_suffix_gets_the_file_spelling_as_help() {
    let text = TWO_LINK.replace("  home: [0.0, 0.0]", "  home: [90deg, 0]");
    let e = load_str(&text, "deg.yaml").unwrap_err().to_string();
    assert!(
        e.contains("help: in a robot file the unit is written as a function: `deg(90)`"),
        "{e}"
    );
}
