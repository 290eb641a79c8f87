//! Every way a URDF can be refused: each error names the file, line, column and element
//! path, says what is wrong and what would be valid; all problems of a file come together.

use robot_spec::SpecErrors;
use robot_spec::urdf::{OffChain, UrdfOptions, from_str};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1"/><mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#;

/// A two-joint arm; `extra` goes before `</robot>`, `j2` is the second joint's body.
fn arm(j2: &str, extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="l1">{INERTIAL}</link>
  <link name="l2">{INERTIAL}</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="10"/>
  </joint>
  <joint name="j2" type="revolute">
{j2}
  </joint>
{extra}</robot>
"#
    )
}

const J2: &str = r#"    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 1 0"/>"#;

fn errors(text: &str, options: &UrdfOptions) -> SpecErrors {
    match from_str(text, "arm.urdf", options) {
        Ok(r) => panic!("accepted: {:?}", r.chain),
        Err(e) => e,
    }
}

fn one(text: &str) -> robot_spec::SpecError {
    let e = errors(text, &UrdfOptions::default());
    assert_eq!(e.len(), 1, "{e}");
    e.errors[0].clone()
}

/// Line and column of the first occurrence of `needle` in `text` (1-based, characters).
fn position(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap();
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().unwrap().chars().count() + 1;
    (line, col)
}

#[test]
fn the_test_arm_is_valid() {
    let r = from_str(&arm(J2, ""), "arm.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(r.robot.dof(), 2);
    assert_eq!(r.chain.tip, "l2");
}

#[test]
fn malformed_xml_is_located() {
    let text = "<robot name=\"a\">\n  <link name=\"b\">\n</robot>\n";
    let e = one(text);
    assert!(e.message.contains("not well-formed XML"), "{e}");
    assert_eq!(e.line, 3, "{e}");
    assert!(e.to_string().contains("--> arm.urdf:3:"), "{e}");
}

#[test]
fn root_element_must_be_robot() {
    let e = one("<model name=\"x\"/>");
    assert!(e.message.contains("not <robot>"), "{e}");
    assert_eq!((e.line, e.column), (1, 1));
}

#[test]
fn a_bad_number_points_at_the_attribute() {
    let j2 = J2.replace("rpy=\"1.5707963267948966 0 0\"", "rpy=\"1.57 x 0\"");
    let text = arm(&j2, "");
    let e = one(&text);
    assert_eq!(e.path, "/robot/joint[@name='j2']/origin@rpy");
    assert!(e.message.contains("not three finite numbers"), "{e}");
    assert_eq!((e.line, e.column), position(&text, "1.57 x 0"));
    assert!(e.help.as_deref().unwrap().contains("rpy"), "{e}");
    // The rendering shows the line and a caret under the value.
    let shown = e.to_string();
    assert!(
        shown.contains("1.57 x 0") && shown.contains("^^^^^^^^"),
        "{shown}"
    );
}

#[test]
fn non_finite_and_wrong_counts_are_refused() {
    let e = one(&arm(&J2.replace("xyz=\"0.4 0 0\"", "xyz=\"0.4 0\""), ""));
    assert!(e.message.contains("three numbers"), "{e}");
    let e = one(&arm(
        &J2.replace("xyz=\"0.4 0 0\"", "xyz=\"0.4 inf 0\""),
        "",
    ));
    assert_eq!(e.path, "/robot/joint[@name='j2']/origin@xyz");
}

#[test]
fn an_unknown_link_gets_a_suggestion() {
    let text = arm(
        &J2.replace("<child link=\"l2\"/>", "<child link=\"l_2\"/>"),
        "",
    );
    let e = errors(&text, &UrdfOptions::default());
    let e = &e.errors[0];
    assert_eq!(e.path, "/robot/joint[@name='j2']/child@link");
    assert!(e.message.contains("no link named `l_2`"), "{e}");
    assert!(
        e.help.as_deref().unwrap().contains("did you mean `l2`"),
        "{e}"
    );
    assert_eq!((e.line, e.column), position(&text, "l_2"));
}

#[test]
fn negative_mass_and_impossible_inertia_are_refused() {
    let extra = r#"  <link name="l3"><inertial><mass value="-2"/>
      <inertia ixx="1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j3" type="fixed"><parent link="l2"/><child link="l3"/></joint>
"#;
    let text = arm(J2, extra);
    let e = errors(&text, &UrdfOptions::default());
    let paths: Vec<&str> = e.iter().map(|e| e.path.as_str()).collect();
    assert_eq!(
        paths,
        ["/robot/link[@name='l3']/inertial/mass@value"],
        "{e}"
    );
    assert!(e.errors[0].message.contains("must not be negative"), "{e}");
    let extra = extra.replace("value=\"-2\"", "value=\"2\"");
    let e = errors(&arm(J2, &extra), &UrdfOptions::default());
    assert_eq!(e.errors[0].path, "/robot/link[@name='l3']/inertial/inertia");
    assert!(e.errors[0].message.contains("triangle inequality"), "{e}");
}

#[test]
fn unsupported_joint_types_are_refused_with_the_reason() {
    let text = arm(J2, "").replace(
        "name=\"j2\" type=\"revolute\"",
        "name=\"j2\" type=\"floating\"",
    );
    let e = one(&text);
    assert_eq!(e.path, "/robot/joint[@name='j2']@type");
    assert!(e.message.contains("`floating` is not supported"), "{e}");
    let text = arm(J2, "").replace(
        "name=\"j2\" type=\"revolute\"",
        "name=\"j2\" type=\"revolut\"",
    );
    let e = one(&text);
    assert!(
        e.help
            .as_deref()
            .unwrap()
            .contains("did you mean `revolute`"),
        "{e}"
    );
    let e = one(&arm(&format!("{J2}\n    <mimic joint=\"j1\"/>"), ""));
    assert_eq!(e.path, "/robot/joint[@name='j2']/mimic");
}

#[test]
fn a_prismatic_joint_on_the_chain_slides() {
    let text = arm(J2, "").replace(
        "name=\"j2\" type=\"revolute\"",
        "name=\"j2\" type=\"prismatic\"",
    );
    let r = from_str(&text, "arm.urdf", &UrdfOptions::default()).unwrap();
    assert!(r.robot.has_prismatic_joints());
    assert_eq!(r.chain.joints[1].kind, "prismatic");
    assert_eq!(
        r.robot.joints[1].frame.unwrap().kind,
        robot_spec::JointKind::Prismatic
    );
}

#[test]
fn a_misspelt_element_is_not_skipped() {
    let text = arm(J2, "")
        .replacen("<inertial>", "<inertail>", 1)
        .replacen("</inertial>", "</inertail>", 1);
    let e = one(&text);
    assert_eq!(e.path, "/robot/link[@name='l1']/inertail");
    assert!(
        e.help
            .as_deref()
            .unwrap()
            .contains("did you mean `inertial`"),
        "{e}"
    );
}

/// A finger on a prismatic joint off the chain base -> l2 (tip given).
const FINGER: &str = r#"  <link name="finger"><inertial><mass value="0.1"/>
      <inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="finger_joint" type="prismatic"><parent link="l1"/><child link="finger"/>
    <origin xyz="0 0.05 0"/><axis xyz="0 1 0"/></joint>
"#;

#[test]
fn off_chain_movable_joints_are_refused_or_locked_as_asked() {
    let text = arm(J2, FINGER);
    let tip = |off_chain| UrdfOptions {
        tip: Some("l2".into()),
        off_chain,
    };
    let e = errors(&text, &tip(OffChain::Refuse));
    assert_eq!(e.len(), 1, "{e}");
    let e = &e.errors[0];
    assert_eq!(e.path, "/robot/joint[@name='finger_joint']@type");
    assert!(e.message.contains("off the chain"), "{e}");
    assert!(
        e.help.as_deref().unwrap().contains("--off-chain merge"),
        "{e}"
    );
    let r = from_str(&text, "arm.urdf", &tip(OffChain::Merge)).unwrap();
    assert_eq!(r.robot.dof(), 2);
    let m = &r.chain.merged[0];
    assert_eq!(
        (m.link.as_str(), m.into.as_str(), m.locked),
        ("finger", "l1", true)
    );
    assert!((r.robot.joints[0].link.mass - 1.1).abs() < 1e-15);
}

#[test]
fn two_ends_need_a_tip_and_a_wrong_tip_gets_a_suggestion() {
    let text = arm(J2, FINGER);
    // Without a tip: l2 and finger both end a path of two movable joints.
    let e = errors(&text, &UrdfOptions::default());
    assert!(e.errors[0].message.contains("several ends"), "{e}");
    assert!(
        e.errors[0].help.as_deref().unwrap().contains("--tip"),
        "{e}"
    );
    let e = errors(
        &text,
        &UrdfOptions {
            tip: Some("L2".into()),
            ..UrdfOptions::default()
        },
    );
    assert!(e.errors[0].message.contains("tip `L2`"), "{e}");
    assert!(
        e.errors[0]
            .help
            .as_deref()
            .unwrap()
            .contains("did you mean `l2`"),
        "{e}"
    );
}

#[test]
fn the_links_must_form_one_tree() {
    let extra = "  <link name=\"loose\"/>\n";
    let e = one(&arm(J2, extra));
    assert!(e.message.contains("no parent joint"), "{e}");
    assert!(e.message.contains("`loose`"), "{e}");
    let extra = "  <link name=\"l1\"/>\n";
    let e = errors(&arm(J2, extra), &UrdfOptions::default());
    assert!(
        e.errors[0].message.contains("a second link named `l1`"),
        "{e}"
    );
    let cyc = r#"  <joint name="back" type="fixed"><parent link="l2"/><child link="l1"/></joint>
"#;
    let e = one(&arm(J2, cyc));
    assert!(e.message.contains("already the child"), "{e}");
}

#[test]
fn a_zero_axis_is_refused() {
    let e = one(&arm(
        &J2.replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"),
        "",
    ));
    assert_eq!(e.path, "/robot/joint[@name='j2']/axis@xyz");
    assert!(e.message.contains("zero vector"), "{e}");
}

#[test]
fn every_problem_is_reported_in_file_order() {
    let j2 = J2
        .replace("xyz=\"0.4 0 0\"", "xyz=\"0.4 0 zero\"")
        .replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 1\"/>");
    let text = arm(&j2, "").replace("<mass value=\"1\"/>", "<mass value=\"one\"/>");
    let e = errors(&text, &UrdfOptions::default());
    let lines: Vec<usize> = e.iter().map(|e| e.line).collect();
    assert!(e.len() >= 4, "{e}");
    assert!(lines.windows(2).all(|w| w[0] <= w[1]), "{lines:?}");
    assert!(e.to_string().contains("errors in `arm.urdf`"), "{e}");
}

#[test]
fn limits_are_read_and_checked() {
    let r = from_str(&arm(J2, ""), "arm.urdf", &UrdfOptions::default()).unwrap();
    let l = r.robot.joints[0].limits;
    assert_eq!(l.q, Some([-3.0, 3.0]));
    assert_eq!(l.qd_max, Some(2.0));
    let text = arm(J2, "").replace("lower=\"-3\" upper=\"3\"", "lower=\"3\" upper=\"-3\"");
    let e = one(&text);
    assert!(e.message.contains("lower < upper"), "{e}");
    assert_eq!(e.path, "/robot/joint[@name='j1']/limit");
}

#[test]
fn the_robot_name_becomes_an_identifier() {
    let text = arm(J2, "").replace("<robot name=\"arm\">", "<robot name=\"UR5e-Arm\">");
    let r = from_str(&text, "arm.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(r.robot.name, "ur5e_arm");
    assert_eq!(r.chain.urdf_name, "UR5e-Arm");
}
