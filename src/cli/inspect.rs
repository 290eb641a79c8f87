//! `robot-energy inspect <robot>`: the validated model of a robot, as tables.

use robot_spec::{DhConvention, Robot};

use super::robot_arg::{self, RobotArg, UrdfArgs};
use super::{CliError, num, table, vec_str};

/// Print the validated model of a robot: DH table (or, for a URDF, the chain used), links,
/// drives, limits, poses, total mass.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A shipped robot's name (e.g. `kr5_arc`) or the path to a YAML robot description or a
    /// URDF file.
    pub robot: String,
    #[command(flatten)]
    pub urdf: UrdfArgs,
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), CliError> {
    let resolved = robot_arg::resolve_with(&args.robot, &args.urdf)?;
    super::print(&report(&resolved))
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_owned(), num)
}

fn is_prismatic(j: &robot_spec::Joint) -> bool {
    j.frame
        .is_some_and(|f| f.kind == robot_spec::JointKind::Prismatic)
}

/// The whole report, as printed.
pub fn report(arg: &RobotArg) -> String {
    let r = &arg.robot;
    let mut out = String::new();
    let origin = if arg.shipped.is_some() {
        "shipped"
    } else {
        "file"
    };
    let kinematics = if r.has_joint_frames() {
        "joint frames"
    } else {
        match r.convention {
            DhConvention::Standard => "standard DH",
            DhConvention::Modified => "modified DH",
        }
    };
    out.push_str(&format!(
        "robot {} ({origin}: {})\n  {} joints, {kinematics}, gravity {} m/s^2, tcp {} m\n",
        r.name,
        arg.source,
        r.dof(),
        vec_str(&r.gravity),
        vec_str(&r.tcp),
    ));
    match arg.urdf.clone().or_else(|| yaml_chain(arg)) {
        Some(chain) => urdf_chain(r, &chain, &mut out),
        None if r.has_joint_frames() => frame_table(r, &mut out),
        None => dh_table(r, &mut out),
    }
    links(r, &mut out);
    drives(r, &mut out);
    limits(r, &mut out);
    cabinet_and_payload(r, &mut out);
    poses(r, &mut out);
    let payload = r.payload.mass;
    out.push_str(&format!(
        "\ntotal mass: {} kg (links {} kg + payload {} kg)\n",
        num(r.moving_mass() + payload),
        num(r.moving_mass()),
        num(payload)
    ));
    out
}

fn dh_table(r: &Robot, out: &mut String) {
    let (title, a, alpha) = match r.convention {
        DhConvention::Standard => (
            "standard DH: T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), theta_i = q_i + offset",
            "a [m]",
            "alpha [deg]",
        ),
        DhConvention::Modified => (
            "modified DH: T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i), theta_i = q_i + offset",
            "a_{i-1} [m]",
            "alpha_{i-1} [deg]",
        ),
    };
    let rows: Vec<Vec<String>> = r
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            vec![
                (i + 1).to_string(),
                j.name.clone(),
                num(j.a),
                num(j.alpha.to_degrees()),
                num(j.d),
                num(j.theta_offset.to_degrees()),
            ]
        })
        .collect();
    out.push_str(&format!("\n{title}\n"));
    out.push_str(&table(
        &["#", "joint", a, alpha, "d [m]", "offset [deg]"],
        &rows,
    ));
}

/// The chain of a robot YAML that takes its arm from a URDF (`urdf:`, `tip:`, `off_chain:`),
/// read again from the files: the validated robot keeps the joints, not the report.
fn yaml_chain(arg: &RobotArg) -> Option<robot_spec::urdf::UrdfChain> {
    if arg.shipped.is_some() {
        return None;
    }
    let path = std::path::Path::new(&arg.source);
    let text = std::fs::read_to_string(path).ok()?;
    let raw = robot_spec::parse::parse_str(&text, &arg.source).ok()?;
    let urdf = path.parent()?.join(&raw.urdf?.value);
    let options = robot_spec::urdf::UrdfOptions {
        tip: raw.tip.map(|t| t.value),
        off_chain: match raw.off_chain.map(|o| o.value) {
            Some(robot_spec::parse::RawOffChain::Merge) => robot_spec::urdf::OffChain::Merge,
            _ => robot_spec::urdf::OffChain::Refuse,
        },
    };
    robot_spec::urdf::load(&urdf, &options)
        .ok()
        .map(|u| u.chain)
}

/// The chain picked out of a URDF: root to tip, the movable joints, the merged links, and
/// the joint frames.
fn urdf_chain(r: &Robot, chain: &robot_spec::urdf::UrdfChain, out: &mut String) {
    out.push_str(&format!(
        "\nURDF chain: robot `{}`, root link `{}` (base frame) to tip link `{}` (last frame)\n",
        chain.urdf_name, chain.root, chain.tip
    ));
    let rows: Vec<Vec<String>> = chain
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            vec![
                (i + 1).to_string(),
                j.name.clone(),
                j.kind.to_owned(),
                format!("{} -> {}", j.parent, j.child),
                vec_str(&j.axis),
            ]
        })
        .collect();
    out.push_str(&table(
        &["#", "joint", "type", "parent -> child", "axis"],
        &rows,
    ));
    if chain.merged.is_empty() {
        out.push_str("merged links: none\n");
    } else {
        let rows: Vec<Vec<String>> = chain
            .merged
            .iter()
            .map(|m| {
                vec![
                    m.link.clone(),
                    m.joint.clone(),
                    m.into.clone(),
                    if m.locked { "locked at 0" } else { "fixed" }.to_owned(),
                ]
            })
            .collect();
        out.push_str("merged links (rigid with the body they join; mass properties combined)\n");
        out.push_str(&table(&["link", "joint", "into", "joint kind"], &rows));
    }
    frame_table(r, out);
}

/// Joint frames: `J_i = J_{i-1} P_i Rz(q_i)`, link frame `J_i X_i`.
fn frame_table(r: &Robot, out: &mut String) {
    let rows: Vec<Vec<String>> = r
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let f = j.frame.unwrap_or(robot_spec::JointFrame {
                pre: robot_spec::Pose3::IDENTITY,
                link: robot_spec::Pose3::IDENTITY,
                kind: robot_spec::JointKind::Revolute,
            });
            let deg = |p: &robot_spec::Pose3| p.rpy().map(f64::to_degrees);
            vec![
                (i + 1).to_string(),
                j.name.clone(),
                vec_str(&f.pre.trans),
                vec_str(&deg(&f.pre)),
                vec_str(&f.link.trans),
                vec_str(&deg(&f.link)),
            ]
        })
        .collect();
    out.push_str(if r.has_prismatic_joints() {
        "\njoint frames: J_i = J_{i-1} P_i Rz(q_i) (Tz(q_i) if prismatic; each axis turned to z), \
         link frame i = J_i X_i\n"
    } else {
        "\njoint frames: J_i = J_{i-1} P_i Rz(q_i) (each axis turned to z), link frame i = J_i X_i\n"
    });
    out.push_str(&table(
        &[
            "#",
            "joint",
            "P_i xyz [m]",
            "P_i rpy [deg]",
            "X_i xyz [m]",
            "X_i rpy [deg]",
        ],
        &rows,
    ));
}

fn links(r: &Robot, out: &mut String) {
    let rows: Vec<Vec<String>> = r
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let l = &j.link;
            let t = &l.inertia;
            vec![
                (i + 1).to_string(),
                j.name.clone(),
                num(l.mass),
                vec_str(&l.com),
                vec_str(&[t.xx, t.yy, t.zz]),
                vec_str(&[t.xy, t.xz, t.yz]),
            ]
        })
        .collect();
    out.push_str(
        "\nlinks (centre of mass in frame i; inertia about the centre of mass, frame-i axes)\n",
    );
    out.push_str(&table(
        &[
            "#",
            "joint",
            "mass [kg]",
            "com [m]",
            "xx, yy, zz [kg m^2]",
            "xy, xz, yz [kg m^2]",
        ],
        &rows,
    ));
}

fn drives(r: &Robot, out: &mut String) {
    let rows: Vec<Vec<String>> = r
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| match &j.drive {
            None => vec![
                (i + 1).to_string(),
                j.name.clone(),
                "ideal torque source".to_owned(),
            ],
            Some(d) => {
                let m = &d.motor;
                // A prismatic joint's drive was given as a lead (m per motor turn).
                let gear = if is_prismatic(j) {
                    format!("lead {} m", num(std::f64::consts::TAU / d.gear_ratio))
                } else {
                    num(d.gear_ratio)
                };
                vec![
                    (i + 1).to_string(),
                    j.name.clone(),
                    gear,
                    num(d.gear_efficiency),
                    m.pole_pairs.to_string(),
                    num(m.rs),
                    num(m.ld * 1e3),
                    num(m.lq * 1e3),
                    num(m.psi_m),
                    num(m.torque_constant()),
                    num(m.j),
                    num(m.b),
                    num(m.tau_c),
                    opt(m.i_max),
                    opt(m.speed_max),
                ]
            }
        })
        .collect();
    out.push_str(if r.has_prismatic_joints() {
        "\ndrives (gear ratio = motor turns per joint turn, or lead = m per motor turn; motor \
         constants at the motor shaft)\n"
    } else {
        "\ndrives (gear ratio = motor turns per joint turn; motor constants at the motor shaft)\n"
    });
    out.push_str(&table(
        &[
            "#",
            "joint",
            "gear",
            "eff",
            "p",
            "rs [ohm]",
            "ld [mH]",
            "lq [mH]",
            "psi_m [Wb]",
            "kt [N m/A]",
            "j [kg m^2]",
            "b [N m s/rad]",
            "tau_c [N m]",
            "i_max [A]",
            "speed_max [rad/s]",
        ],
        &rows,
    ));
}

fn limits(r: &Robot, out: &mut String) {
    let rows: Vec<Vec<String>> = r
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let l = &j.limits;
            // A prismatic joint's limits are lengths: m, m/s, m/s^2, marked with their unit.
            let (pos, unit): (fn(f64) -> f64, &str) = if is_prismatic(j) {
                (|x| x, " m")
            } else {
                (f64::to_degrees, "")
            };
            let with = |x: Option<f64>, u: &str| match x {
                Some(x) if !unit.is_empty() => format!("{} {u}", num(x)),
                x => opt(x),
            };
            vec![
                (i + 1).to_string(),
                j.name.clone(),
                l.q.map_or_else(|| "-".to_owned(), |q| format!("{}{unit}", num(pos(q[0])))),
                l.q.map_or_else(|| "-".to_owned(), |q| format!("{}{unit}", num(pos(q[1])))),
                with(l.qd_max, "m/s"),
                with(l.qdd_max, "m/s^2"),
            ]
        })
        .collect();
    out.push_str(if r.has_prismatic_joints() {
        "\nlimits (- = not given; a prismatic joint's in m, m/s, m/s^2)\n"
    } else {
        "\nlimits (- = not given)\n"
    });
    out.push_str(&table(
        &[
            "#",
            "joint",
            "q_min [deg]",
            "q_max [deg]",
            "qd_max [rad/s]",
            "qdd_max [rad/s^2]",
        ],
        &rows,
    ));
}

fn cabinet_and_payload(r: &Robot, out: &mut String) {
    out.push_str(&format!(
        "\ncabinet: DC bus {}, auxiliary power {} W\n",
        r.cabinet
            .dc_bus
            .map_or_else(|| "not given".to_owned(), |u| format!("{} V", num(u))),
        num(r.cabinet.auxiliary_power)
    ));
    let p = &r.payload;
    if p.is_none() {
        out.push_str("payload: none\n");
    } else {
        let t = &p.inertia;
        out.push_str(&format!(
            "payload: {} kg, com {} m, inertia xx, yy, zz {} xy, xz, yz {} kg m^2\n",
            num(p.mass),
            vec_str(&p.com),
            vec_str(&[t.xx, t.yy, t.zz]),
            vec_str(&[t.xy, t.xz, t.yz]),
        ));
    }
}

fn poses(r: &Robot, out: &mut String) {
    if r.poses.is_empty() {
        out.push_str("\nposes: none\n");
        return;
    }
    let rows: Vec<Vec<String>> = r
        .poses
        .iter()
        .map(|p| {
            let deg: Vec<f64> = p.q.iter().map(|q| q.to_degrees()).collect();
            vec![p.name.clone(), vec_str(&p.q), vec_str(&deg)]
        })
        .collect();
    out.push_str("\nposes\n");
    out.push_str(&table(&["name", "q [rad]", "q [deg]"], &rows));
}
