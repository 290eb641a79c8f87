//! Text renderings of energy reports and the infeasibility message, shared by `energy`,
//! `simulate` and `sweep`; the JSON documents are the library's ([`robot_energy::report`]).

use robot_energy::drive::{LimitKind, Violation};
use robot_energy::energy::EnergyReport;
pub use robot_energy::report::{energy_json, optimum_json, point_json};

use super::{CliError, num, table};

/// The breakdown of one report as text.
pub fn energy_text(r: &EnergyReport) -> String {
    let mut s = String::new();
    let line = |s: &mut String, k: &str, v: f64, note: &str| {
        s.push_str(&format!("  {k:<14} {:>12} J{note}\n", num(v)));
    };
    line(
        &mut s,
        "energy",
        r.energy_j,
        &format!("  (drives, Eq. 18, regeneration {})", r.regen.label()),
    );
    line(&mut s, "  copper", r.copper_j, "");
    line(
        &mut s,
        "  friction",
        r.friction_j,
        &format!("  (of which gear {} J)", num(r.gear_j)),
    );
    // The drive-chain losses a robot file can switch on, shown when it does.
    for (k, v) in [
        ("  joint fric.", r.joint_friction_j),
        ("  inverter", r.inverter_j),
        ("  supply", r.supply_j),
    ] {
        if v != 0.0 {
            line(&mut s, k, v, "");
        }
    }
    line(
        &mut s,
        "  mechanical",
        r.mechanical_j,
        "  (arm: change of kinetic + potential energy)",
    );
    line(
        &mut s,
        "  regenerated",
        r.regenerated_j,
        &format!("  (fed back; {} J credited)", num(r.recovered_j)),
    );
    line(
        &mut s,
        "auxiliary",
        r.auxiliary_j,
        "  (cabinet auxiliary power x duration)",
    );
    line(&mut s, "total", r.total_j, "");
    s.push_str(&format!(
        "  quadrature error estimate {} J, {} dynamics evaluations\n",
        num(r.error_estimate_j),
        r.evaluations
    ));
    s.push_str(&format!(
        "  TCP speed: max {} m/s, mean {} m/s\n",
        num(r.tcp_speed_max_mps),
        num(r.tcp_speed_mean_mps)
    ));
    let rows: Vec<Vec<String>> = r
        .drives
        .iter()
        .map(|d| {
            vec![
                format!("{}", d.joint + 1),
                num(d.energy_j),
                num(d.copper_j),
                num(d.friction_j),
                num(d.mechanical_j),
                if d.driven {
                    num(d.peak_current_a)
                } else {
                    "-".into()
                },
                if d.driven {
                    num(d.peak_voltage_v)
                } else {
                    "-".into()
                },
                num(d.peak_motor_speed),
            ]
        })
        .collect();
    s.push_str("\nper drive\n");
    s.push_str(&table(
        &[
            "joint",
            "energy [J]",
            "copper [J]",
            "friction [J]",
            "mechanical [J]",
            "peak i_q [A]",
            "peak voltage [V]",
            "peak w_m [rad/s]",
        ],
        &rows,
    ));
    if r.feasible {
        s.push_str("\nfeasible\n");
    } else {
        s.push_str("\nINFEASIBLE: limits exceeded\n");
        let rows: Vec<Vec<String>> = r
            .violations
            .iter()
            .map(|v| {
                let (name, unit) = limit_words(v.kind);
                vec![
                    format!("{}", v.joint + 1),
                    format!("{name} [{unit}]"),
                    num(v.needed),
                    num(v.limit),
                ]
            })
            .collect();
        s.push_str(&table(&["joint", "limit", "needed", "allowed"], &rows));
    }
    s
}

/// The error of an infeasible motion of duration `t`: with the text report (which lists the
/// limits exceeded) it only says so; beside JSON it names them in one short line.
pub fn infeasible(t: f64, violations: &[Violation], json: bool) -> CliError {
    if json {
        CliError::Failed(format!(
            "error: the motion is infeasible in {} s: {}",
            num(t),
            short_reason(violations)
        ))
    } else {
        CliError::Failed(format!(
            "error: the motion is infeasible in {} s (the limits exceeded are listed above)",
            num(t)
        ))
    }
}

/// How text output names a limit, and its unit.
fn limit_words(kind: LimitKind) -> (&'static str, &'static str) {
    match kind {
        LimitKind::Voltage => ("phase voltage", "V"),
        LimitKind::Current => ("current", "A"),
        LimitKind::MotorSpeed => ("motor speed", "rad/s"),
        LimitKind::JointSpeed => ("joint speed", "rad/s"),
        LimitKind::JointAccel => ("joint acceleration", "rad/s^2"),
    }
}

/// Joint numbers as short ranges: `1-3, 5`.
fn joint_ranges(mut joints: Vec<usize>) -> String {
    joints.sort_unstable();
    joints.dedup();
    let mut parts: Vec<String> = Vec::new();
    let mut k = 0;
    while k < joints.len() {
        let start = joints[k];
        while k + 1 < joints.len() && joints[k + 1] == joints[k] + 1 {
            k += 1;
        }
        parts.push(match joints[k] - start {
            0 => format!("{}", start + 1),
            1 => format!("{}, {}", start + 1, joints[k] + 1),
            _ => format!("{}-{}", start + 1, joints[k] + 1),
        });
        k += 1;
    }
    parts.join(", ")
}

/// Which limits a motion exceeds, on which joints, in one short line
/// (`phase voltage on joints 1-3; motor speed on joint 1`); `feasible` for none.
pub fn short_reason(violations: &[Violation]) -> String {
    if violations.is_empty() {
        return "feasible".into();
    }
    let mut kinds: Vec<LimitKind> = Vec::new();
    for v in violations {
        if !kinds.contains(&v.kind) {
            kinds.push(v.kind);
        }
    }
    kinds
        .iter()
        .map(|&k| {
            let joints: Vec<usize> = violations
                .iter()
                .filter(|v| v.kind == k)
                .map(|v| v.joint)
                .collect();
            let plural = if joints.len() > 1 { "s" } else { "" };
            format!(
                "{} on joint{plural} {}",
                limit_words(k).0,
                joint_ranges(joints)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_are_short() {
        let v = |joint, kind| Violation {
            joint,
            kind,
            needed: 2.0,
            limit: 1.0,
        };
        let list = [
            v(0, LimitKind::Voltage),
            v(0, LimitKind::MotorSpeed),
            v(1, LimitKind::Voltage),
            v(2, LimitKind::Voltage),
            v(4, LimitKind::Voltage),
            v(3, LimitKind::MotorSpeed),
        ];
        assert_eq!(
            short_reason(&list),
            "phase voltage on joints 1-3, 5; motor speed on joints 1, 4"
        );
        assert_eq!(
            short_reason(&[v(5, LimitKind::Current)]),
            "current on joint 6"
        );
        assert_eq!(short_reason(&[]), "feasible");
    }
}
