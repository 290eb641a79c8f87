//! URDF robots on the command line: `.urdf` paths where a robot is accepted, `inspect`
//! printing the chain used, `fk` printing the tool pose, `--tip` / `--off-chain`, and located
//! errors with exit code 2. Numbers are checked against the Pinocchio fixtures.

mod common;

use common::cli::{json_ok, run, text};

const UR5: &str = "generated/robots/urdf/ur5.urdf";
const PANDA: &str = "generated/robots/urdf/panda.urdf";

fn fixture(name: &str) -> serde_json::Value {
    let path = format!(
        "{}/tests/fixtures/urdf/pinocchio_{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().flat_map(floats).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn dynamics_and_fk_of_a_urdf_agree_with_pinocchio() {
    for name in ["ur5", "panda"] {
        let fx = fixture(name);
        let path = fx["urdf"].as_str().unwrap();
        let tip = fx["tip"].as_str().unwrap();
        for s in fx["samples"].as_array().unwrap().iter().take(3) {
            let (q, qd, qdd) = (floats(&s["q"]), floats(&s["qd"]), floats(&s["qdd"]));
            let d = json_ok(&run(&[
                "dynamics",
                path,
                "--q",
                &list(&q),
                "--qd",
                &list(&qd),
                "--qdd",
                &list(&qdd),
                "--tip",
                tip,
                "--json",
            ]));
            assert_eq!(d["model"], "numeric");
            assert!(
                worst(&floats(&d["tau"]), &floats(&s["tau"])) < 1e-9,
                "{name}"
            );
            assert!(worst(&floats(&d["mass_matrix"]), &floats(&s["mass_matrix"])) < 1e-9);
            assert!(worst(&floats(&d["gravity"]), &floats(&s["gravity_torque"])) < 1e-9);
            let f = json_ok(&run(&[
                "fk",
                path,
                "--q",
                &list(&q),
                "--tip",
                tip,
                "--json",
            ]));
            assert!(
                worst(&floats(&f["transform"]), &floats(&s["tip_pose"])) < 1e-12,
                "{name}"
            );
            assert_eq!(f["frame"], format!("tip link `{tip}`"));
        }
    }
}

#[test]
fn fk_prints_position_rotation_and_rpy() {
    let out = run(&["fk", UR5, "--q", "0,0,0,0,0,0", "--tip", "tool0"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("pose of the tip link `tool0`"), "{s}");
    assert!(
        s.contains("position [m]: [0.81725, 0.19145, -0.005491]"),
        "{s}"
    );
    assert!(s.contains("rpy [deg]: [90, "), "{s}");
    // rpy reproduces the rotation.
    let f = json_ok(&run(&[
        "fk",
        UR5,
        "--q",
        "0.3,-1,0.5,1,2,-0.7",
        "--tip",
        "tool0",
        "--json",
    ]));
    let [r, p, y] = <[f64; 3]>::try_from(floats(&f["rpy"])).unwrap();
    let (cr, sr, cp, sp, cy, sy) = (r.cos(), r.sin(), p.cos(), p.sin(), y.cos(), y.sin());
    let from_rpy = [
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    ];
    assert!(worst(&from_rpy, &floats(&f["rotation"])) < 1e-12);
    // A shipped DH robot: the flange frame and its tool centre point.
    let f = json_ok(&run(&["fk", "kr5_arc", "--q", "0,0,0,0,0,0", "--json"]));
    assert_eq!(f["model"], "generated");
    assert_eq!(floats(&f["position"]).len(), 3);
}

#[test]
fn inspect_prints_the_chain_used() {
    let out = run(&["inspect", UR5]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("6 joints, joint frames"), "{s}");
    assert!(
        s.contains("root link `world` (base frame) to tip link `wrist_3_link`"),
        "{s}"
    );
    assert!(
        s.contains(
            "| shoulder_lift_joint | revolute | shoulder_link -> upper_arm_link | [0, 1, 0]"
        ),
        "{s}"
    );
    assert!(
        s.contains("tool0     | wrist_3_link-tool0_fixed_joint | wrist_3_link | fixed"),
        "{s}"
    );
    let out = run(&["inspect", PANDA, "--tip", "panda_hand_tcp"]);
    let s = text(&out.stdout);
    assert!(s.contains("to tip link `panda_hand_tcp`"), "{s}");
    assert!(s.contains("panda_leftfinger"), "{s}");
}

#[test]
fn a_urdf_works_in_the_motion_commands() {
    let out = run(&[
        "energy",
        UR5,
        "--from",
        "0,0,0,0,0,0",
        "--to",
        "1,-1,1,-1,1,-1",
        "--duration",
        "2",
        "--json",
    ]);
    let e = json_ok(&out);
    assert_eq!(e["model"], "numeric");
    assert!(e.to_string().contains("energy"));
}

#[test]
fn urdf_errors_are_located_and_exit_2() {
    let dir = std::env::temp_dir().join(format!("urdf_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.urdf");
    let text_in = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/urdf/ur5.urdf"
    ))
    .unwrap()
    .replacen("<mass value=\"3.7\"/>", "<mass value=\"-3.7\"/>", 1);
    std::fs::write(&bad, &text_in).unwrap();
    let out = run(&["inspect", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "/robot/link[@name='shoulder_link']/inertial/mass@value: mass must not be negative"
        ),
        "{err}"
    );
    assert!(err.contains("bad.urdf:"), "{err}");
    // --tip names a link that does not exist.
    let out = run(&["fk", UR5, "--q", "0,0,0,0,0,0", "--tip", "tool1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("did you mean `tool0`"));
    // --tip on a YAML robot.
    let out = run(&["inspect", "kr5_arc", "--tip", "x"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("apply to a URDF robot"));
    // --off-chain takes refuse or merge.
    let out = run(&["inspect", UR5, "--off-chain", "drop"]);
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_robot_yaml_around_a_urdf_runs_with_its_drives() {
    let dir = std::env::temp_dir().join(format!("urdf_cli_yaml_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/urdf/ur5.urdf"
    );
    let drive = "{gear_ratio: 101, motor: {pole_pairs: 4, rs: 0.5, ld: 1.0e-3, lq: 1.0e-3, psi_m: 0.05, j: 1.0e-5, b: 1.0e-5}}";
    let yaml = dir.join("ur5_energy.yaml");
    std::fs::write(
        &yaml,
        format!(
            "name: ur5_energy\nurdf: {urdf}\ntip: tool0\ndrives:\n  shoulder_lift_joint: {drive}\n"
        ),
    )
    .unwrap();
    let y = yaml.to_str().unwrap();
    let d = json_ok(&run(&["dynamics", y, "--q", "0,-1,1,0,0,0", "--json"]));
    let drives = d["drives"].as_array().unwrap();
    assert_eq!(drives[1]["driven"], true);
    assert_eq!(drives[0]["driven"], false);
    let bare = json_ok(&run(&[
        "dynamics",
        UR5,
        "--tip",
        "tool0",
        "--q",
        "0,-1,1,0,0,0",
        "--json",
    ]));
    assert_eq!(d["tau"], bare["tau"]);
    let out = run(&["inspect", y]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("6 joints, joint frames"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_prismatic_arm_runs_on_the_numeric_model_and_ops_counts_its_closed_form() {
    let arm = "tests/fixtures/urdf/prismatic_arm.urdf";
    let d = json_ok(&run(&[
        "dynamics",
        arm,
        "--q",
        "0.3,0.5,0.1,1",
        "--qd",
        "0.2,0.1,-0.1,0.5",
        "--json",
    ]));
    assert_eq!(d["model"], "numeric");
    assert_eq!(floats(&d["tau"]).len(), 4);
    let out = run(&["ops", arm]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // Two revolute joints: two `sin_cos` calls in the mass matrix.
    let ops = text(&out.stdout);
    let row = ops.lines().find(|l| l.starts_with("mass_matrix")).unwrap();
    assert_eq!(row.split_whitespace().nth(7), Some("2"), "{ops}");
    let out = run(&["inspect", arm]);
    assert!(
        text(&out.stdout).contains("| reach      | prismatic"),
        "{}",
        text(&out.stdout)
    );
}

/// `inspect` on a robot YAML around a URDF prints the chain as for the bare URDF, and a
/// prismatic joint's drive by its lead, its limits in m.
#[test]
fn inspect_of_a_yaml_around_a_urdf_prints_the_chain_and_leads() {
    let out = run(&["inspect", "tests/robots/screw_arm.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    for want in [
        "URDF chain: robot `prismatic_arm`, root link `base` (base frame) to tip link `tool` (last frame)",
        "  3 | reach      | prismatic  | upper -> slider   | [0.36, 0.48, 0.8]",
        "  tool | tool_mount | wrist | fixed",
        "  1 | lift       | lead 0.01 m   |  0.9 |",
        "  1 | lift       | 0 m         | 0.8 m       | 0.5 m/s        |",
    ] {
        assert!(s.contains(want), "missing {want:?} in\n{s}");
    }
}
