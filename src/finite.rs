//! The last line of defence against non-finite numbers in results: inputs that are each
//! finite and allowed can still overflow together (a motor resistance of 1e300 ohm, an
//! auxiliary power of 1e308 W over a long motion, joint speeds of 1e200 rad/s). Every
//! result that reaches a user passes one of these checks, which turn the first non-finite
//! value into an error naming the quantity and the inputs it is computed from.

use crate::energy::EnergyReport;
use robot_core::RobotDynamics;

/// The first of `values` (named) that is not finite, as `name = value`.
pub fn first_non_finite<'a>(values: impl IntoIterator<Item = (&'a str, f64)>) -> Option<String> {
    values
        .into_iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(n, v)| format!("{n} = {}", short(v)))
}

/// The index of the first entry of `v` that is not finite.
pub fn first_bad(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// A number for a message: plain for moderate magnitudes, exponent form for the extremes
/// that cause overflows (`1e300`, not three hundred digits).
pub fn short(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn joint_label<M: RobotDynamics + ?Sized>(model: &M, j: usize) -> String {
    match model.joint_name(j) {
        Some(n) => format!("joint {} ({})", j + 1, n.escape_debug()),
        None => format!("joint {}", j + 1),
    }
}

/// The drive parameters of joint `j`, for messages.
fn drive_params<M: RobotDynamics + ?Sized>(model: &M, j: usize) -> String {
    match model.drive(j) {
        Some(d) => {
            let m = d.motor;
            format!(
                "gear_ratio {}, motor rs {} ohm, ld {} H, lq {} H, psi_m {} Wb, pole_pairs {}, \
                 j {} kg m^2, b {} N m s/rad, tau_c {} N m",
                short(d.gear_ratio),
                short(m.rs),
                short(m.ld),
                short(m.lq),
                short(m.psi_m),
                m.pole_pairs,
                short(m.j),
                short(m.b),
                short(m.tau_c)
            )
        }
        None => "no drive".into(),
    }
}

/// Checks every number of an energy report. The message names the quantity, the joint, and
/// the inputs it is computed from with their values.
pub fn check_energy_report<M: RobotDynamics + ?Sized>(
    r: &EnergyReport,
    model: &M,
    peak_accel: impl Fn(usize) -> f64,
) -> Result<(), String> {
    let cabinet = model.cabinet();
    if !r.auxiliary_j.is_finite() || (!r.total_j.is_finite() && r.energy_j.is_finite()) {
        return Err(format!(
            "the auxiliary energy overflows: auxiliary_power {} W (the robot's cabinet) times \
             the duration {} s is not a finite number; give a realistic auxiliary_power or \
             duration",
            short(cabinet.auxiliary_power),
            short(r.duration_s)
        ));
    }
    for d in &r.drives {
        let j = d.joint;
        let speeds = first_non_finite([
            ("peak joint speed [rad/s]", d.peak_joint_speed),
            ("peak motor speed [rad/s]", d.peak_motor_speed),
        ]);
        if let Some(what) = speeds {
            return Err(format!(
                "{}: {what}: the motion's speed overflows (displacement over duration {} s)",
                joint_label(model, j),
                short(r.duration_s)
            ));
        }
        let torque = first_non_finite([
            ("peak torque [N m]", d.peak_torque_nm),
            ("peak current [A]", d.peak_current_a),
        ]);
        if let Some(what) = torque {
            return Err(format!(
                "{}: {what}: the joint torque overflows; it comes from the link masses and \
                 inertias, the payload and the motion's acceleration (peak {} rad/s^2), and \
                 the drive ({})",
                joint_label(model, j),
                short(peak_accel(j)),
                drive_params(model, j)
            ));
        }
        let drive = first_non_finite([
            ("peak phase voltage [V]", d.peak_voltage_v),
            ("energy_j", d.energy_j),
            ("copper_j", d.copper_j),
            ("friction_j", d.friction_j),
            ("gear_j", d.gear_j),
            ("mechanical_j", d.mechanical_j),
        ]);
        if let Some(what) = drive {
            return Err(format!(
                "{}: {what}: a drive quantity overflows; its parameters are {} (peak current \
                 {} A, peak motor speed {} rad/s)",
                joint_label(model, j),
                drive_params(model, j),
                short(d.peak_current_a),
                short(d.peak_motor_speed)
            ));
        }
    }
    let totals = first_non_finite([
        ("energy_j", r.energy_j),
        ("copper_j", r.copper_j),
        ("friction_j", r.friction_j),
        ("gear_j", r.gear_j),
        ("mechanical_j", r.mechanical_j),
        ("rotor_j", r.rotor_j),
        ("regenerated_j", r.regenerated_j),
        ("recovered_j", r.recovered_j),
        ("total_j", r.total_j),
        ("error_estimate_j", r.error_estimate_j),
        ("tcp_speed_max_mps", r.tcp_speed_max_mps),
        ("tcp_speed_mean_mps", r.tcp_speed_mean_mps),
    ]);
    if let Some(what) = totals {
        return Err(format!(
            "{what}: the energy integral overflows although every drive's peak values are \
             finite; check the robot's parameters (link masses, inertias, drive constants) \
             and the duration {} s",
            short(r.duration_s)
        ));
    }
    for v in &r.violations {
        if let Some(what) = first_non_finite([("needed", v.needed), ("limit", v.limit)]) {
            return Err(format!(
                "{}: the {} limit check has {what}",
                joint_label(model, v.joint),
                v.kind.name()
            ));
        }
    }
    Ok(())
}

/// The path of the first `null` in `v` (a non-finite number serialised by serde_json), for
/// documents whose every value is a number, a boolean or a string.
pub fn first_null(v: &serde_json::Value, path: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(path.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_null(x, &format!("{path}[{i}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .find_map(|(k, x)| first_null(x, &format!("{path}.{k}"))),
        _ => None,
    }
}

/// Checks every number of a simulation result (energies, per-drive summaries, the report).
pub fn check_sim_result<M: RobotDynamics + ?Sized>(
    r: &crate::simulate::SimResult,
    model: &M,
) -> Result<(), String> {
    if let Some(what) = first_non_finite([
        ("tcp_speed_max_mps", r.tcp_speed_max_mps),
        ("tcp_speed_mean_mps", r.tcp_speed_mean_mps),
        ("max_tracking_error", r.max_tracking_error),
    ]) {
        return Err(format!("the simulation's {what}"));
    }
    let energy = serde_json::to_value(r.energy).unwrap_or(serde_json::Value::Null);
    if let Some(p) = first_null(&energy, "energy") {
        return Err(format!(
            "the simulated {p} is not a finite number; check the robot's drive parameters and \
             the duration {} s",
            short(r.duration_s)
        ));
    }
    for (j, d) in r.drives.iter().enumerate() {
        let v = serde_json::to_value(d).unwrap_or(serde_json::Value::Null);
        if let Some(p) = first_null(&v, "") {
            return Err(format!(
                "{}: the simulated {} is not a finite number; its drive: {}",
                joint_label(model, j),
                p.trim_start_matches('.'),
                drive_params(model, j)
            ));
        }
    }
    check_energy_report(&r.report, model, |_| f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_first_bad_value() {
        assert_eq!(first_non_finite([("a", 1.0), ("b", 2.0)]), None);
        assert_eq!(
            first_non_finite([("a", 1.0), ("b", f64::INFINITY), ("c", f64::NAN)]),
            Some("b = inf".into())
        );
        assert_eq!(first_bad(&[0.0, f64::NAN]), Some(1));
        assert_eq!(first_bad(&[0.0, 1e308]), None);
    }
}
