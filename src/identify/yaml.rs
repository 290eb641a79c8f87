//! A [`Robot`] written back as a robot description (docs/robot-format.md) that
//! `robot_spec::load` reads to the same `Robot`: every field explicit, numbers in their
//! shortest exact form, names quoted, and a comment on any value the caller annotates (what
//! was identified from which file).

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
/// whose joints carry their own frames (read from a URDF): the YAML format has DH rows only.
pub fn write(robot: &Robot, notes: &Notes) -> Result<String, String> {
    if let Some(j) = robot.joints.iter().find(|j| j.frame.is_some()) {
        return Err(format!(
            "robot {} has joint frames from a URDF (joint {}): a YAML description holds DH rows \
             only, so it cannot be written as one; give the robot as a YAML description",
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
        let Some(d) = &j.drive else { continue };
        o.open(4, "drive");
        o.line(
            6,
            "gear_ratio",
            &number(d.gear_ratio),
            &p("drive.gear_ratio"),
        );
        o.line(
            6,
            "gear_efficiency",
            &number(d.gear_efficiency),
            &p("drive.gear_efficiency"),
        );
        o.line(
            6,
            "gear_efficiency_backward",
            &number(d.gear_efficiency_backward),
            &p("drive.gear_efficiency_backward"),
        );
        o.open(6, "motor");
        let m = &d.motor;
        let mp = |f: &str| p(&format!("drive.motor.{f}"));
        o.line(
            8,
            "pole_pairs",
            &m.pole_pairs.to_string(),
            &mp("pole_pairs"),
        );
        o.line(8, "rs", &number(m.rs), &mp("rs"));
        o.line(8, "ld", &number(m.ld), &mp("ld"));
        o.line(8, "lq", &number(m.lq), &mp("lq"));
        o.line(8, "psi_m", &number(m.psi_m), &mp("psi_m"));
        o.line(8, "j", &number(m.j), &mp("j"));
        o.line(8, "b", &number(m.b), &mp("b"));
        o.line(8, "tau_c", &number(m.tau_c), &mp("tau_c"));
        if let Some(v) = m.i_max {
            o.line(8, "i_max", &number(v), &mp("i_max"));
        }
        if let Some(v) = m.speed_max {
            o.line(8, "speed_max", &number(v), &mp("speed_max"));
        }
        o.line(
            8,
            "winding_temperature",
            &number(m.winding_temperature),
            &mp("winding_temperature"),
        );
        o.line(
            8,
            "copper_coefficient",
            &number(m.copper_coefficient),
            &mp("copper_coefficient"),
        );
        if let Some(v) = &d.inverter {
            o.open(6, "inverter");
            let vp = |f: &str| p(&format!("drive.inverter.{f}"));
            o.line(8, "v_threshold", &number(v.v_threshold), &vp("v_threshold"));
            o.line(8, "r_on", &number(v.r_on), &vp("r_on"));
            o.line(
                8,
                "switching_energy",
                &number(v.switching_energy),
                &vp("switching_energy"),
            );
            o.line(
                8,
                "switching_frequency",
                &number(v.switching_frequency),
                &vp("switching_frequency"),
            );
        }
    }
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
    Ok(o.text)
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
