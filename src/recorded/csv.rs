//! Reading a recorded motion from CSV text (docs/recorded-format.md): the header, the
//! columns each joint's quantities come from, and every cell checked where it stands.

use super::{Recorded, RecordedError};

/// The quantities a column can hold for one joint, longest prefix first (so `qdd_a1` is not
/// read as `qd` of joint `d_a1`).
const KINDS: [(&str, Kind); 5] = [
    ("qdd", Kind::Qdd),
    ("qd", Kind::Qd),
    ("q", Kind::Q),
    ("tau", Kind::Tau),
    ("iq", Kind::Iq),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Q,
    Qd,
    Qdd,
    Tau,
    Iq,
}

/// What one column of the file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Time,
    Joint(Kind, usize),
    Power,
    Ignored,
}

/// The joint column `name` names: `<kind>_<joint name>`, `<kind>_<k>` or `<kind><k>` with `k`
/// the 1-based joint number.
fn joint_column(name: &str, joints: &[String]) -> Option<(Kind, usize)> {
    let n = joints.len();
    let number = |s: &str| -> Option<usize> {
        if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        s.parse::<usize>().ok().filter(|k| (1..=n).contains(k))
    };
    for (prefix, kind) in KINDS {
        if let Some(rest) = name.strip_prefix(prefix) {
            if let Some(j) = rest.strip_prefix('_') {
                if let Some(i) = joints.iter().position(|x| x == j) {
                    return Some((kind, i));
                }
                if let Some(k) = number(j) {
                    return Some((kind, k - 1));
                }
            } else if let Some(k) = number(rest) {
                return Some((kind, k - 1));
            }
        }
    }
    None
}

/// True when `name` looks like a joint column of a joint the robot does not have (a typing
/// error worth naming when a joint is missing).
fn looks_like_joint_column(name: &str) -> bool {
    KINDS.iter().any(|(p, _)| {
        name.strip_prefix(p)
            .is_some_and(|r| r.starts_with('_') || r.starts_with(|c: char| c.is_ascii_digit()))
    })
}

/// Reads `text` (the file `source`) for a robot with joints `joints`; `max_samples` bounds the
/// rows.
pub(super) fn parse(
    text: &str,
    source: &str,
    joints: &[String],
    max_samples: usize,
) -> Result<Recorded, RecordedError> {
    let n = joints.len();
    let err = |line: Option<usize>, column: Option<&str>, message: String| RecordedError {
        file: source.to_owned(),
        line,
        column: column.map(str::to_owned),
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        });
    let Some((header_line, header)) = lines.next() else {
        return Err(err(
            None,
            None,
            "the file has no header row; the first line that is not a `#` comment must name \
             the columns (`t`, then `q_<joint>` per joint)"
                .into(),
        ));
    };
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_owned()).collect();
    let mut roles = Vec::with_capacity(names.len());
    for (c, name) in names.iter().enumerate() {
        if name.is_empty() {
            return Err(err(
                Some(header_line),
                None,
                format!("column {} of the header has no name", c + 1),
            ));
        }
        if names[..c].contains(name) {
            return Err(err(
                Some(header_line),
                Some(name),
                "the column is named twice in the header".into(),
            ));
        }
        let role = if name == "t" {
            Role::Time
        } else if name == "power_w" {
            Role::Power
        } else if let Some((kind, i)) = joint_column(name, joints) {
            if roles.contains(&Role::Joint(kind, i)) {
                return Err(err(
                    Some(header_line),
                    Some(name),
                    format!(
                        "a second column for the same quantity of joint {} ({})",
                        i + 1,
                        joints[i].escape_debug()
                    ),
                ));
            }
            Role::Joint(kind, i)
        } else {
            Role::Ignored
        };
        roles.push(role);
    }
    if !roles.contains(&Role::Time) {
        return Err(err(
            Some(header_line),
            None,
            "no time column `t` (seconds) in the header".into(),
        ));
    }
    let missing: Vec<usize> = (0..n)
        .filter(|&i| !roles.contains(&Role::Joint(Kind::Q, i)))
        .collect();
    if !missing.is_empty() {
        let want: Vec<String> = missing
            .iter()
            .map(|&i| format!("`q_{}` (or `q{}`)", joints[i], i + 1))
            .collect();
        let unmatched: Vec<&str> = names
            .iter()
            .zip(&roles)
            .filter(|(nm, r)| **r == Role::Ignored && looks_like_joint_column(nm))
            .map(|(nm, _)| nm.as_str())
            .collect();
        let hint = if unmatched.is_empty() {
            String::new()
        } else {
            format!(
                "; columns that name no joint of this robot: {}",
                unmatched.join(", ")
            )
        };
        return Err(err(
            Some(header_line),
            None,
            format!(
                "no position column for joint(s) {}: give {} (rad){hint}; the robot's joints \
                 are {}",
                missing
                    .iter()
                    .map(|i| (i + 1).to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                want.join(", "),
                joints.join(", ")
            ),
        ));
    }
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut rows = 0usize;
    let mut last_t: Option<f64> = None;
    for (line, l) in lines {
        rows += 1;
        if rows > max_samples {
            return Err(err(
                Some(line),
                None,
                format!(
                    "more than {max_samples} samples; the cap bounds memory and work (raise it \
                     with --max-samples if this is intended)"
                ),
            ));
        }
        let cells: Vec<&str> = l.split(',').collect();
        if cells.len() != names.len() {
            return Err(err(
                Some(line),
                None,
                format!(
                    "{} fields, but the header has {} columns",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        for (c, cell) in cells.iter().enumerate() {
            if roles[c] == Role::Ignored {
                continue;
            }
            let s = cell.trim();
            let v: f64 = s.parse().map_err(|_| {
                err(
                    Some(line),
                    Some(&names[c]),
                    format!("`{}` is not a number", s.escape_debug()),
                )
            })?;
            if !v.is_finite() {
                return Err(err(
                    Some(line),
                    Some(&names[c]),
                    format!("`{s}` is not a finite number; every value must be finite"),
                ));
            }
            if roles[c] == Role::Time {
                if let Some(p) = last_t
                    && v <= p
                {
                    return Err(err(
                        Some(line),
                        Some("t"),
                        format!(
                            "time {v} s does not increase (the previous sample is at {p} s); \
                             samples must be in strictly increasing time"
                        ),
                    ));
                }
                last_t = Some(v);
            }
            cols[c].push(v);
        }
    }
    let take = |role: Role, cols: &mut Vec<Vec<f64>>| -> Option<Vec<f64>> {
        roles
            .iter()
            .position(|r| *r == role)
            .map(|c| std::mem::take(&mut cols[c]))
    };
    let t = take(Role::Time, &mut cols).unwrap_or_default();
    let per_joint = |kind: Kind, cols: &mut Vec<Vec<f64>>| -> Vec<Option<Vec<f64>>> {
        (0..n).map(|i| take(Role::Joint(kind, i), cols)).collect()
    };
    let q: Vec<Vec<f64>> = per_joint(Kind::Q, &mut cols)
        .into_iter()
        .map(Option::unwrap_or_default)
        .collect();
    let qd = per_joint(Kind::Qd, &mut cols);
    let qdd = per_joint(Kind::Qdd, &mut cols);
    let tau = per_joint(Kind::Tau, &mut cols);
    let iq = per_joint(Kind::Iq, &mut cols);
    let power_w = take(Role::Power, &mut cols);
    let ignored = names
        .iter()
        .zip(&roles)
        .filter(|(_, r)| **r == Role::Ignored)
        .map(|(nm, _)| nm.clone())
        .collect();
    Ok(Recorded {
        source: source.to_owned(),
        t,
        q,
        qd_given: qd,
        qdd_given: qdd,
        tau,
        iq,
        power_w,
        ignored,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joints() -> Vec<String> {
        vec!["a1".into(), "a2".into()]
    }

    #[test]
    fn columns_by_name_and_number() {
        let j = joints();
        assert_eq!(joint_column("q_a1", &j), Some((Kind::Q, 0)));
        assert_eq!(joint_column("qd_a2", &j), Some((Kind::Qd, 1)));
        assert_eq!(joint_column("qdd2", &j), Some((Kind::Qdd, 1)));
        assert_eq!(joint_column("q1", &j), Some((Kind::Q, 0)));
        assert_eq!(joint_column("tau_2", &j), Some((Kind::Tau, 1)));
        assert_eq!(joint_column("iq_a1", &j), Some((Kind::Iq, 0)));
        assert_eq!(joint_column("q3", &j), None);
        assert_eq!(joint_column("temperature", &j), None);
    }

    #[test]
    fn located_errors() {
        let j = joints();
        let e = parse("t,q_a1\n0,0\n", "x.csv", &j, 10).unwrap_err();
        assert!(e.to_string().contains("joint(s) 2"), "{e}");
        let e = parse("t,q_a1,q_a2\n0,0,0\n0,1,1\n", "x.csv", &j, 10).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().contains("does not increase"), "{e}");
        let e = parse("t,q_a1,q_a2\n0,0,nan\n", "x.csv", &j, 10).unwrap_err();
        assert_eq!(
            (e.line, e.column.as_deref()),
            (Some(2), Some("q_a2")),
            "{e}"
        );
        let e = parse("t,q_a1,q_a2\n0,0\n", "x.csv", &j, 10).unwrap_err();
        assert!(e.to_string().contains("2 fields"), "{e}");
        let e = parse("t,q1,q2\n0,0,0\n1,0,0\n2,0,0\n", "x.csv", &j, 2).unwrap_err();
        assert!(e.to_string().contains("more than 2 samples"), "{e}");
    }

    #[test]
    fn extras_are_listed() {
        let r = parse(
            "# a comment\nt,q1,q2,temp,power_w\n0,0,0,20,5\n0.1,0,0,21,6\n",
            "x.csv",
            &joints(),
            10,
        )
        .unwrap();
        assert_eq!(r.ignored, vec!["temp".to_string()]);
        assert_eq!(r.power_w, Some(vec![5.0, 6.0]));
        assert_eq!(r.t, vec![0.0, 0.1]);
    }
}
