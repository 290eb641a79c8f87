//! A [`Robot`] written back as a robot description (docs/robot-format.md) that
//! `robot_spec::load` reads to the same `Robot`: every field explicit, numbers in their
//! shortest exact form, names quoted, and a comment on any value the caller annotates (what
//! was identified from which file). A robot read from a URDF (joints with frames) is written
//! as a URDF of its chain ([`super::urdf`]) and a YAML that names it ([`write_with_urdf`]).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use robot_spec::{DcLink, DhConvention, Inertia, Robot};

/// Comments to put into the file: a header, and one per value, keyed by the value's path
/// as error messages spell it (`joints[1].link.mass`, `cabinet.auxiliary_power`).
#[derive(Clone, Debug, Default)]
pub struct Notes {
    /// Lines of the header comment (without `# `).
    pub header: Vec<String>,
    /// Per value path.
    pub fields: BTreeMap<String, String>,
}

/// A number as YAML reads it back exactly: the shortest round-trip form, always with a
/// decimal point or an exponent.
pub fn number(x: f64) -> String {
    if x == 0.0 {
        return "0.0".to_owned();
    }
    let a = x.abs();
    let s = if (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    };
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}

/// A string as a double-quoted YAML scalar.
fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                let _ = write!(out, "\\x{:02x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|&x| number(x)).collect::<Vec<_>>().join(", ")
    )
}

fn inertia(i: &Inertia) -> String {
    format!(
        "{{xx: {}, yy: {}, zz: {}, xy: {}, xz: {}, yz: {}}}",
        number(i.xx),
        number(i.yy),
        number(i.zz),
        number(i.xy),
        number(i.xz),
        number(i.yz)
    )
}

struct Out<'a> {
    text: String,
    notes: &'a Notes,
}

impl Out<'_> {
    /// `key: value` at `indent`, with the note of `path` as a trailing comment.
    fn line(&mut self, indent: usize, key: &str, value: &str, path: &str) {
        let _ = write!(self.text, "{:indent$}{key}: {value}", "");
        if let Some(n) = self.notes.fields.get(path) {
            let _ = write!(self.text, "  # {}", n.replace('\n', " "));
        }
        self.text.push('\n');
    }

    fn open(&mut self, indent: usize, key: &str) {
        let _ = writeln!(self.text, "{:indent$}{key}:", "");
    }
}

/// The description of `robot` as YAML text, with `notes` as comments. `Err` for a robot
/// whose joints carry their own frames (read from a URDF): the YAML format's joints are DH
/// rows, so such a robot is written as a URDF and a YAML naming it ([`write_with_urdf`]).
pub fn write(robot: &Robot, notes: &Notes) -> Result<String, String> {
    if let Some(j) = robot.joints.iter().find(|j| j.frame.is_some()) {
        return Err(format!(
            "robot {} has joint frames from a URDF (joint {}): a YAML description's joints \
             are DH rows; write it as a URDF with a robot YAML beside it (yaml::write_with_urdf)",
            robot.name, j.name
        ));
    }
    let mut o = Out {
        text: String::new(),
        notes,
    };
    for h in &notes.header {
        let _ = writeln!(o.text, "# {}", h.replace('\n', " "));
    }
    o.line(0, "name", &robot.name, "name");
    let conv = match robot.convention {
        DhConvention::Standard => "standard",
        DhConvention::Modified => "modified",
    };
    o.line(0, "dh_convention", conv, "dh_convention");
    o.line(0, "gravity", &list(&robot.gravity), "gravity");
    o.open(0, "joints");
    for (i, j) in robot.joints.iter().enumerate() {
        let p = |f: &str| format!("joints[{i}].{f}");
        let _ = writeln!(o.text, "  - name: {}", quoted(&j.name));
        o.line(4, "a", &number(j.a), &p("a"));
        o.line(4, "alpha", &number(j.alpha), &p("alpha"));
        o.line(4, "d", &number(j.d), &p("d"));
        o.line(
            4,
            "theta_offset",
            &number(j.theta_offset),
            &p("theta_offset"),
        );
        if let Some(q) = j.limits.q {
            o.line(4, "q_limits", &list(&q), &p("q_limits"));
        }
        if let Some(v) = j.limits.qd_max {
            o.line(4, "qd_max", &number(v), &p("qd_max"));
        }
        if let Some(v) = j.limits.qdd_max {
            o.line(4, "qdd_max", &number(v), &p("qdd_max"));
        }
        o.open(4, "link");
        let l = &j.link;
        o.line(6, "mass", &number(l.mass), &p("link.mass"));
        o.line(6, "com", &list(&l.com), &p("link.com"));
        o.line(6, "inertia", &inertia(&l.inertia), &p("link.inertia"));
        o.open(4, "friction");
        o.line(
            6,
            "coulomb",
            &number(j.friction.coulomb),
            &p("friction.coulomb"),
        );
        o.line(
            6,
            "viscous",
            &number(j.friction.viscous),
            &p("friction.viscous"),
        );
        if let Some(d) = &j.drive {
            drive(&mut o, 4, "drive", d, &p("drive"), false);
        }
    }
    rest(&mut o, robot);
    Ok(o.text)
}

/// The files of `robot`'s description: the YAML text and, for a robot whose joints carry
/// their frames, the URDF text it names as `urdf_name` (to be written beside it; the notes
/// on links become comments in the URDF). A DH robot is one YAML file ([`write()`]).
pub fn write_with_urdf(
    robot: &Robot,
    notes: &Notes,
    urdf_name: &str,
) -> Result<(String, Option<String>), String> {
    if !robot.has_joint_frames() {
        return Ok((write(robot, notes)?, None));
    }
    let comments = (0..robot.dof())
        .filter_map(|i| {
            notes
                .fields
                .get(&format!("joints[{i}].link.mass"))
                .map(|c| (i, c.clone()))
        })
        .collect();
    let urdf = super::urdf::write(robot, &comments)?;
    Ok((write_urdf_arm(robot, notes, urdf_name)?, Some(urdf)))
}

/// The robot YAML of a robot whose joints carry their frames: `urdf: <urdf>` (the file
/// [`super::urdf::write`] makes of the same robot, relative to the YAML), `tip`, and per
/// joint name the drives and friction, then gravity, cabinet, payload, tool centre point and
/// poses as in [`write()`]. Notes are looked up by the paths of [`write()`]
/// (`joints[1].friction.viscous`), written beside the values they annotate.
pub fn write_urdf_arm(robot: &Robot, notes: &Notes, urdf: &str) -> Result<String, String> {
    if !robot.has_joint_frames() {
        return Err(format!(
            "robot {} has DH rows, not joint frames: write it with yaml::write",
            robot.name
        ));
    }
    let mut o = Out {
        text: String::new(),
        notes,
    };
    for h in &notes.header {
        let _ = writeln!(o.text, "# {}", h.replace('\n', " "));
    }
    o.line(0, "name", &robot.name, "name");
    o.line(0, "urdf", &quoted(urdf), "urdf");
    o.line(0, "tip", &quoted(super::urdf::TIP), "tip");
    o.line(0, "gravity", &list(&robot.gravity), "gravity");
    if robot.joints.iter().any(|j| j.drive.is_some()) {
        o.open(0, "drives");
        for (i, j) in robot.joints.iter().enumerate() {
            if let Some(d) = &j.drive {
                let prismatic = j
                    .frame
                    .is_some_and(|f| f.kind == robot_spec::JointKind::Prismatic);
                drive(
                    &mut o,
                    2,
                    &quoted(&j.name),
                    d,
                    &format!("joints[{i}].drive"),
                    prismatic,
                );
            }
        }
    }
    o.open(0, "friction");
    for (i, j) in robot.joints.iter().enumerate() {
        o.open(2, &quoted(&j.name));
        let p = |f: &str| format!("joints[{i}].friction.{f}");
        o.line(4, "coulomb", &number(j.friction.coulomb), &p("coulomb"));
        o.line(4, "viscous", &number(j.friction.viscous), &p("viscous"));
    }
    rest(&mut o, robot);
    Ok(o.text)
}

/// `key:` and the drive `d` below it at `indent`; `at` is the note path of the drive
/// (`joints[2].drive`). A prismatic joint's drive is written with its `lead` (m per motor
/// turn, `2 pi / gear_ratio`), as the format takes it.
fn drive(o: &mut Out<'_>, i: usize, key: &str, d: &robot_spec::Drive, at: &str, prismatic: bool) {
    let p = |f: &str| format!("{at}{f}");
    o.open(i, key);
    if prismatic {
        let lead = std::f64::consts::TAU / d.gear_ratio;
        o.line(i + 2, "lead", &number(lead), &p(".gear_ratio"));
    } else {
        o.line(
            i + 2,
            "gear_ratio",
            &number(d.gear_ratio),
            &p(".gear_ratio"),
        );
    }
    o.line(
        i + 2,
        "gear_efficiency",
        &number(d.gear_efficiency),
        &p(".gear_efficiency"),
    );
    o.line(
        i + 2,
        "gear_efficiency_backward",
        &number(d.gear_efficiency_backward),
        &p(".gear_efficiency_backward"),
    );
    o.open(i + 2, "motor");
    let m = &d.motor;
    let mp = |f: &str| p(&format!(".motor.{f}"));
    o.line(
        i + 4,
        "pole_pairs",
        &m.pole_pairs.to_string(),
        &mp("pole_pairs"),
    );
    o.line(i + 4, "rs", &number(m.rs), &mp("rs"));
    o.line(i + 4, "ld", &number(m.ld), &mp("ld"));
    o.line(i + 4, "lq", &number(m.lq), &mp("lq"));
    o.line(i + 4, "psi_m", &number(m.psi_m), &mp("psi_m"));
    o.line(i + 4, "j", &number(m.j), &mp("j"));
    o.line(i + 4, "b", &number(m.b), &mp("b"));
    o.line(i + 4, "tau_c", &number(m.tau_c), &mp("tau_c"));
    if let Some(v) = m.i_max {
        o.line(i + 4, "i_max", &number(v), &mp("i_max"));
    }
    if let Some(v) = m.speed_max {
        o.line(i + 4, "speed_max", &number(v), &mp("speed_max"));
    }
    o.line(
        i + 4,
        "winding_temperature",
        &number(m.winding_temperature),
        &mp("winding_temperature"),
    );
    o.line(
        i + 4,
        "copper_coefficient",
        &number(m.copper_coefficient),
        &mp("copper_coefficient"),
    );
    if let Some(v) = &d.inverter {
        o.open(i + 2, "inverter");
        let vp = |f: &str| p(&format!(".inverter.{f}"));
        o.line(
            i + 4,
            "v_threshold",
            &number(v.v_threshold),
            &vp("v_threshold"),
        );
        o.line(i + 4, "r_on", &number(v.r_on), &vp("r_on"));
        o.line(
            i + 4,
            "switching_energy",
            &number(v.switching_energy),
            &vp("switching_energy"),
        );
        o.line(
            i + 4,
            "switching_frequency",
            &number(v.switching_frequency),
            &vp("switching_frequency"),
        );
    }
}

/// The cabinet, payload, tool centre point and poses, the fields after the arm.
fn rest(o: &mut Out<'_>, robot: &Robot) {
    let c = &robot.cabinet;
    o.open(0, "cabinet");
    if let Some(v) = c.dc_bus {
        o.line(2, "dc_bus", &number(v), "cabinet.dc_bus");
    }
    let link = match c.dc_link {
        DcLink::Shared => "shared",
        DcLink::PerDrive => "per_drive",
    };
    o.line(2, "dc_link", link, "cabinet.dc_link");
    o.line(
        2,
        "supply_efficiency",
        &number(c.supply_efficiency),
        "cabinet.supply_efficiency",
    );
    o.line(
        2,
        "auxiliary_power",
        &number(c.auxiliary_power),
        "cabinet.auxiliary_power",
    );
    let pl = &robot.payload;
    o.open(0, "payload");
    o.line(2, "mass", &number(pl.mass), "payload.mass");
    o.line(2, "com", &list(&pl.com), "payload.com");
    o.line(2, "inertia", &inertia(&pl.inertia), "payload.inertia");
    o.line(0, "tcp", &list(&robot.tcp), "tcp");
    if !robot.poses.is_empty() {
        o.open(0, "poses");
        for pose in &robot.poses {
            let _ = writeln!(o.text, "  {}: {}", quoted(&pose.name), list(&pose.q));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly() {
        for x in [
            0.1,
            1.0 / 3.0,
            1e-300,
            6.3e-4,
            120.0,
            -2.5e20,
            1.5707963267948966,
        ] {
            let s = number(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            assert!(s.contains('.') || s.contains('e'));
        }
    }
}
