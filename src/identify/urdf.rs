//! A robot whose joints carry their frames (a robot read from a URDF) written as a URDF that
//! `robot_spec::urdf` reads back to the same arm: the chain only, one link per joint, with
//! the link's mass properties, and a massless `tip` link on a fixed joint for the last frame.
//! [`super::yaml::write_urdf_arm`] writes the robot YAML that adds the drives, friction,
//! cabinet, payload and poses to it.
//!
//! Frames: URDF link `i` is the robot's link frame `i` rotated to the joint frame's origin,
//! `L_i = J_i (R_i, 0)` with `(R_i, t_i)` the link frame in joint frame `i`
//! ([`robot_spec::JointFrame::link`]); the joint's URDF axis is `R_i^T z` and its origin
//! `(R_{i-1}, 0)^-1 pre_i (R_i, 0)`. For a robot converted from a URDF `t_i = 0` on every
//! joint but the last, so the link frames, and with them the mass properties (and the
//! regressor's parameters), read back as they were; a `t_i` elsewhere moves the link's
//! mass properties to `L_i` (the same body). The last joint's `t_n` is the fixed joint to
//! `tip`, so the last frame, in which the payload and the tool centre point are given, is
//! kept. Numbers are written in their shortest round-trip form; rotations as URDF's
//! roll-pitch-yaw, which the reader turns back into the same matrix to rounding (exactly
//! for quarter turns).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use robot_spec::{JointKind, Pose3, Robot};

use super::yaml::number;

/// The name of the tip link (the last frame) in a written URDF.
pub const TIP: &str = "tip";

/// The name of URDF link `i` (0 = the base).
pub fn link_name(i: usize) -> String {
    format!("link{i}")
}

fn xml_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", number(v[0]), number(v[1]), number(v[2]))
}

fn origin(p: &Pose3) -> String {
    format!(
        "<origin xyz=\"{}\" rpy=\"{}\"/>",
        triple(p.trans),
        triple(p.rpy())
    )
}

/// The URDF of `robot`'s chain (module docs), with `comments[i]` as an XML comment in link
/// `i + 1`'s inertial element. `Err` for a robot without joint frames (a DH robot:
/// [`super::yaml::write`]) or with an acceleration limit (a URDF holds none).
pub fn write(robot: &Robot, comments: &BTreeMap<usize, String>) -> Result<String, String> {
    if !robot.has_joint_frames() {
        return Err(format!(
            "robot {} has DH rows, not joint frames: write it as a robot YAML",
            robot.name
        ));
    }
    if let Some(j) = robot.joints.iter().find(|j| j.limits.qdd_max.is_some()) {
        return Err(format!(
            "joint {} of robot {} has an acceleration limit, which a URDF cannot hold",
            j.name, robot.name
        ));
    }
    let n = robot.dof();
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- Written by robot-energy identify (src/identify/urdf.rs): the chain of robot {}, \
         one link per joint; the robot YAML beside it adds drives, friction and cabinet. -->",
        xml_text(&robot.name)
    );
    let _ = writeln!(s, "<robot name=\"{}\">", xml_text(&robot.name));
    let _ = writeln!(s, "  <link name=\"{}\"/>", link_name(0));
    // The rotation part of the previous link frame, (R_{i-1}, 0).
    let mut prev_rot = Pose3::IDENTITY;
    for (i, joint) in robot.joints.iter().enumerate() {
        let (mut pre, link, kind) = joint.frame.map_or(
            (Pose3::IDENTITY, Pose3::IDENTITY, JointKind::Revolute),
            |f| (f.pre, f.link, f.kind),
        );
        if kind == JointKind::Revolute && joint.theta_offset != 0.0 {
            let (st, ct) = joint.theta_offset.sin_cos();
            pre = pre.compose(&Pose3 {
                rot: [[ct, -st, 0.0], [st, ct, 0.0], [0.0, 0.0, 1.0]],
                trans: [0.0; 3],
            });
        }
        let rot = Pose3 {
            rot: link.rot,
            trans: [0.0; 3],
        };
        let joint_origin = prev_rot.inverse().compose(&pre).compose(&rot);
        // R^T z: the third row of R.
        let axis = link.rot[2];
        // The link frame in L_i: (I, R^T t).
        let shift = rot.inverse().apply(link.trans);
        // The body keeps its inertia tensor (same axes, about the same centre of mass).
        let body = &joint.link;
        let com = [0, 1, 2].map(|k| body.com[k] + shift[k]);
        let ty = match (kind, joint.limits.q) {
            (JointKind::Prismatic, _) => "prismatic",
            (JointKind::Revolute, Some(_)) => "revolute",
            (JointKind::Revolute, None) => "continuous",
        };
        let child = link_name(i + 1);
        let _ = writeln!(s, "  <link name=\"{child}\">");
        let inertia = &body.inertia;
        let zero = body.mass == 0.0
            && [
                inertia.xx, inertia.yy, inertia.zz, inertia.xy, inertia.xz, inertia.yz,
            ]
            .iter()
            .all(|&v| v == 0.0);
        if !zero {
            let _ = writeln!(s, "    <inertial>");
            if let Some(c) = comments.get(&i) {
                let _ = writeln!(s, "      <!-- {} -->", c.replace("--", "- -"));
            }
            let _ = writeln!(
                s,
                "      {}",
                origin(&Pose3 {
                    rot: Pose3::IDENTITY.rot,
                    trans: com,
                })
            );
            let _ = writeln!(s, "      <mass value=\"{}\"/>", number(body.mass));
            let _ = writeln!(
                s,
                "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
                number(inertia.xx),
                number(inertia.xy),
                number(inertia.xz),
                number(inertia.yy),
                number(inertia.yz),
                number(inertia.zz)
            );
            let _ = writeln!(s, "    </inertial>");
        }
        let _ = writeln!(s, "  </link>");
        let _ = writeln!(
            s,
            "  <joint name=\"{}\" type=\"{ty}\">",
            xml_text(&joint.name)
        );
        let _ = writeln!(
            s,
            "    <parent link=\"{}\"/><child link=\"{child}\"/>",
            link_name(i)
        );
        let _ = writeln!(s, "    {}", origin(&joint_origin));
        let _ = writeln!(s, "    <axis xyz=\"{}\"/>", triple(axis));
        let mut limit = String::new();
        if let (Some([lo, hi]), true) = (joint.limits.q, ty != "continuous") {
            let _ = write!(limit, " lower=\"{}\" upper=\"{}\"", number(lo), number(hi));
        }
        if let Some(v) = joint.limits.qd_max {
            let _ = write!(limit, " velocity=\"{}\"", number(v));
        }
        if !limit.is_empty() {
            let _ = writeln!(s, "    <limit{limit}/>");
        }
        let _ = writeln!(s, "  </joint>");
        if i + 1 == n {
            let _ = writeln!(s, "  <link name=\"{TIP}\"/>");
            let _ = writeln!(s, "  <joint name=\"{TIP}_fixed\" type=\"fixed\">");
            let _ = writeln!(s, "    <parent link=\"{child}\"/><child link=\"{TIP}\"/>");
            let _ = writeln!(
                s,
                "    {}",
                origin(&Pose3 {
                    rot: Pose3::IDENTITY.rot,
                    trans: shift,
                })
            );
            let _ = writeln!(s, "  </joint>");
        }
        prev_rot = rot;
    }
    let _ = writeln!(s, "</robot>");
    Ok(s)
}
