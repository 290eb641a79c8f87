//! The energy of a recorded motion and its comparison with the log's measurements.
//!
//! At every sample the arm's inverse dynamics gives the rigid-body torques, and each drive's
//! state comes from [`crate::drive::DriveConsts::point`], the function the evaluator of
//! planned motions uses: the same joint friction, gear, motor, inverter, DC link, policy and
//! supply (MODEL.md sections 3-4). The sampled powers are integrated with the trapezoidal
//! rule on the log's own sample times; the DC-link policy and the supply are applied at each
//! sample before integrating, so a sign change of the link power between two samples is not
//! located (the error is of the order of one sample interval's power). `error_estimate_j`
//! is `|E - E_2|`, with `E_2` the same rule on every second sample (and the last): the
//! difference the sampling makes, not a bound.
//!
//! The comparison: the model's counterpart of `tau_<joint>` is the torque at the joint's
//! output, `tau + tau_f` (rigid-body torque plus joint friction); of `iq_<joint>` the drive's
//! `i_q`; of `power_w` the grid power of the drives plus the cabinet's auxiliary power (what
//! a meter at the cabinet's supply sees). Energies of measured and modelled power are both
//! integrated with the trapezoidal rule on the sample times.

use super::RecordedMotion;
use crate::drive::{DriveConsts, DriveLimits, DrivePoint, LimitKind, Violation};
use crate::energy::{DriveEnergy, EnergyError, EnergyOptions, EnergyReport, Regen};
use robot_core::{DcLink, RobotDynamics};

/// The state of the arm and its drives at one sample, and the powers that follow.
#[derive(Clone, Debug, PartialEq)]
pub struct TracePoint {
    /// Time, s.
    pub t: f64,
    /// Per drive.
    pub drives: Vec<DrivePoint>,
    /// Summed DC-link power of the drives, before the policy, W.
    pub link_w: f64,
    /// Power the drives draw from the grid, after the policy and the supply, W.
    pub grid_w: f64,
    /// `grid_w` plus the cabinet's auxiliary power, W: the model's `power_w`.
    pub total_w: f64,
    /// Tool centre point speed, m/s.
    pub tcp_speed_mps: f64,
}

/// Measured against modelled values of one quantity per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalComparison {
    /// Per compared joint: `(0-based joint, RMSE, RMS of the measured signal)`.
    pub joints: Vec<(usize, f64, f64)>,
    /// RMSE over all compared joints and samples.
    pub rmse: f64,
}

/// Measured against modelled electrical power.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerComparison {
    /// RMSE of the power, W.
    pub rmse_w: f64,
    /// Trapezoidal integral of the measured power, J.
    pub measured_j: f64,
    /// Trapezoidal integral of the modelled power (`total_j`), J.
    pub modelled_j: f64,
    /// `modelled_j - measured_j`, J.
    pub difference_j: f64,
    /// `difference_j / |measured_j|` (0 when nothing was measured).
    pub relative_difference: f64,
}

/// What the log's measurements say about the model.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Comparison {
    /// Torques, N m.
    pub torque: Option<SignalComparison>,
    /// Currents, A.
    pub current: Option<SignalComparison>,
    /// Electrical power.
    pub power: Option<PowerComparison>,
    /// Measured columns that could not be compared, with why.
    pub notes: Vec<String>,
}

/// The energy of a recorded motion, its trace and the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedEnergy {
    /// The report, with the fields of a planned motion's (module docs for the rule).
    pub report: EnergyReport,
    /// One point per sample.
    pub trace: Vec<TracePoint>,
    /// Against the measured columns.
    pub comparison: Comparison,
}

/// Trapezoidal integral of `f(k)` over the sample times `t`, on every `step`-th sample
/// (and the last).
fn trapezoid(t: &[f64], step: usize, f: impl Fn(usize) -> f64) -> f64 {
    let n = t.len();
    let mut idx: Vec<usize> = (0..n).step_by(step).collect();
    if idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    idx.windows(2)
        .map(|w| 0.5 * (t[w[1]] - t[w[0]]) * (f(w[0]) + f(w[1])))
        .sum()
}

/// The energy of `motion` on `model` with the policy, payload and DC link of `opts` (the
/// quadrature settings of `opts` do not apply: the samples are the log's).
pub fn evaluate<M: RobotDynamics + ?Sized>(
    model: &M,
    motion: &RecordedMotion,
    opts: &EnergyOptions,
) -> Result<RecordedEnergy, EnergyError> {
    let n = model.dof();
    if motion.dof() != n {
        return Err(EnergyError::Dimension(robot_core::DimensionError {
            argument: "recorded motion",
            expected: n,
            got: motion.dof(),
        }));
    }
    if let Regen::Efficiency(e) = opts.regen
        && !(0.0..=1.0).contains(&e)
    {
        return Err(EnergyError::BadOption(format!(
            "regeneration efficiency must be in [0, 1], got {e}"
        )));
    }
    let payload = opts.payload.unwrap_or_else(|| model.default_payload());
    crate::energy::check_payload(&payload).map_err(EnergyError::BadOption)?;
    let cabinet = model.cabinet();
    let dc_link = opts.dc_link.unwrap_or(cabinet.dc_link);
    let eta_r = opts.regen.efficiency();
    let eta_s = cabinet.supply_efficiency;
    let aux = cabinet.auxiliary_power;
    let consts: Vec<DriveConsts> = (0..n).map(|i| DriveConsts::of(model, i)).collect();
    let t = &motion.log.t;
    let count = t.len();
    let (mut q, mut qd, mut qdd, mut tau) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut trace = Vec::with_capacity(count);
    // Per sample: the power the policy sees negative (regenerated) and after the policy.
    let mut neg = Vec::with_capacity(count);
    let mut after = Vec::with_capacity(count);
    for k in 0..count {
        motion.state(k, &mut q, &mut qd, &mut qdd);
        model.inverse_dynamics(&q, &qd, &qdd, &payload, &mut tau)?;
        let drives: Vec<DrivePoint> = (0..n)
            .map(|j| consts[j].point(tau[j], qd[j], qdd[j]))
            .collect();
        let link: f64 = drives.iter().map(|d| d.power_w).sum();
        let policy = |p: f64| {
            if p >= 0.0 { p } else { eta_r * p }
        };
        let (ng, af) = match dc_link {
            DcLink::Shared => ((-link).max(0.0), policy(link)),
            DcLink::PerDrive => (
                drives.iter().map(|d| (-d.power_w).max(0.0)).sum(),
                drives.iter().map(|d| policy(d.power_w)).sum(),
            ),
        };
        let grid = if eta_s == 1.0 {
            af
        } else if af >= 0.0 {
            af / eta_s
        } else {
            af * eta_s
        };
        let mut v = [0.0; 3];
        model.tcp_velocity(&q, &qd, &mut v)?;
        if !(link.is_finite() && grid.is_finite()) {
            return Err(EnergyError::NonFinite(format!(
                "the drive power is not finite at sample {} (t = {} s) of {}",
                k + 1,
                t[k],
                motion.log.source
            )));
        }
        neg.push(ng);
        after.push(af);
        trace.push(TracePoint {
            t: t[k],
            drives,
            link_w: link,
            grid_w: grid,
            total_w: grid + aux,
            tcp_speed_mps: (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(),
        });
    }
    let integral = |f: &dyn Fn(usize) -> f64| trapezoid(t, 1, f);
    let energy = integral(&|k| trace[k].grid_w);
    let energy_2 = trapezoid(t, 2, |k| trace[k].grid_w);
    let at_policy = integral(&|k| after[k]);
    let regenerated = integral(&|k| neg[k]);
    let recovered = eta_r * regenerated;
    let sum_d = |f: &dyn Fn(&DrivePoint) -> f64| integral(&|k| trace[k].drives.iter().map(f).sum());
    let duration = motion.duration();
    let mut drives = Vec::with_capacity(n);
    let mut violations = Vec::new();
    for (j, c) in consts.iter().enumerate() {
        let of = |f: &dyn Fn(&DrivePoint) -> f64| integral(&|k| f(&trace[k].drives[j]));
        let peak = |f: &dyn Fn(&DrivePoint) -> f64| {
            trace
                .iter()
                .map(|p| f(&p.drives[j]).abs())
                .fold(0.0f64, f64::max)
        };
        let peak_joint_speed = motion.qd[j].iter().map(|v| v.abs()).fold(0.0, f64::max);
        let peak_accel = motion.qdd[j].iter().map(|v| v.abs()).fold(0.0, f64::max);
        let d = DriveEnergy {
            joint: j,
            driven: c.driven,
            energy_j: of(&|d| d.power_w),
            copper_j: of(&|d| d.copper_w),
            friction_j: of(&|d| d.friction_w + d.gear_w),
            gear_j: of(&|d| d.gear_w),
            joint_friction_j: of(&|d| d.joint_friction_w),
            inverter_j: of(&|d| d.inverter_w),
            mechanical_j: of(&|d| d.mechanical_w),
            peak_current_a: peak(&|d| d.i_q),
            peak_voltage_v: peak(&|d| d.voltage()),
            peak_torque_nm: peak(&|d| d.tau_e),
            peak_motor_speed: peak(&|d| d.w_m),
            peak_joint_speed,
        };
        let lim = DriveLimits::of(model, j);
        for (kind, needed, limit) in [
            (LimitKind::Voltage, d.peak_voltage_v, lim.u_max),
            (LimitKind::Current, d.peak_current_a, lim.i_max),
            (LimitKind::MotorSpeed, d.peak_motor_speed, lim.speed_max),
            (LimitKind::JointSpeed, d.peak_joint_speed, lim.qd_max),
            (LimitKind::JointAccel, peak_accel, lim.qdd_max),
        ] {
            if let Some(limit) = limit
                && needed > limit
            {
                violations.push(Violation {
                    joint: j,
                    kind,
                    needed,
                    limit,
                });
            }
        }
        drives.push(d);
    }
    let auxiliary = aux * duration;
    let report = EnergyReport {
        duration_s: duration,
        regen: opts.regen,
        dc_link,
        energy_j: energy,
        copper_j: sum_d(&|d| d.copper_w),
        friction_j: sum_d(&|d| d.friction_w + d.gear_w),
        gear_j: sum_d(&|d| d.gear_w),
        joint_friction_j: sum_d(&|d| d.joint_friction_w),
        inverter_j: sum_d(&|d| d.inverter_w),
        supply_j: energy - at_policy,
        chopper_j: regenerated - recovered,
        mechanical_j: sum_d(&|d| d.mechanical_w),
        rotor_j: sum_d(&|d| d.rotor_w),
        regenerated_j: regenerated,
        recovered_j: recovered,
        auxiliary_j: auxiliary,
        total_j: energy + auxiliary,
        error_estimate_j: if count >= 3 {
            (energy - energy_2).abs()
        } else {
            energy.abs()
        },
        tcp_speed_max_mps: trace.iter().map(|p| p.tcp_speed_mps).fold(0.0, f64::max),
        tcp_speed_mean_mps: if duration > 0.0 {
            integral(&|k| trace[k].tcp_speed_mps) / duration
        } else {
            0.0
        },
        feasible: violations.is_empty(),
        violations,
        drives,
        evaluations: count,
    };
    let peak_accel: Vec<f64> = motion
        .qdd
        .iter()
        .map(|a| a.iter().map(|v| v.abs()).fold(0.0, f64::max))
        .collect();
    crate::finite::check_energy_report(&report, model, |j| peak_accel[j])
        .map_err(EnergyError::NonFinite)?;
    let comparison = compare(model, motion, &trace, &report);
    Ok(RecordedEnergy {
        report,
        trace,
        comparison,
    })
}

fn signal(
    measured: &[Option<Vec<f64>>],
    modelled: impl Fn(usize, usize) -> Option<f64>,
) -> Option<SignalComparison> {
    let mut joints = Vec::new();
    let (mut sum, mut count) = (0.0, 0usize);
    for (j, m) in measured.iter().enumerate() {
        let Some(m) = m else { continue };
        if modelled(j, 0).is_none() {
            continue;
        }
        let (mut se, mut ss) = (0.0, 0.0);
        for (k, &v) in m.iter().enumerate() {
            let e = modelled(j, k).unwrap_or(0.0) - v;
            se += e * e;
            ss += v * v;
        }
        let len = m.len().max(1) as f64;
        joints.push((j, (se / len).sqrt(), (ss / len).sqrt()));
        sum += se;
        count += m.len();
    }
    (!joints.is_empty()).then(|| SignalComparison {
        joints,
        rmse: (sum / count.max(1) as f64).sqrt(),
    })
}

fn compare<M: RobotDynamics + ?Sized>(
    model: &M,
    motion: &RecordedMotion,
    trace: &[TracePoint],
    report: &EnergyReport,
) -> Comparison {
    let log = &motion.log;
    let mut notes = Vec::new();
    let torque = signal(&log.tau, |j, k| {
        let d = &trace[k].drives[j];
        Some(d.tau + d.tau_f)
    });
    for (j, m) in log.iq.iter().enumerate() {
        if m.is_some() && model.drive(j).is_none() {
            notes.push(format!(
                "the current of joint {} is not compared: the robot file gives the joint no drive",
                j + 1
            ));
        }
    }
    let current = signal(&log.iq, |j, k| {
        model.drive(j).map(|_| trace[k].drives[j].i_q)
    });
    let power = log.power_w.as_ref().map(|p| {
        let t = &log.t;
        let measured = trapezoid(t, 1, |k| p[k]);
        let modelled = report.total_j;
        let se: f64 = p
            .iter()
            .zip(trace)
            .map(|(m, tp)| (tp.total_w - m) * (tp.total_w - m))
            .sum();
        let diff = modelled - measured;
        PowerComparison {
            rmse_w: (se / p.len().max(1) as f64).sqrt(),
            measured_j: measured,
            modelled_j: modelled,
            difference_j: diff,
            relative_difference: if measured != 0.0 {
                diff / measured.abs()
            } else {
                0.0
            },
        }
    });
    Comparison {
        torque,
        current,
        power,
        notes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_every_second_sample_keeps_the_last() {
        let t = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(trapezoid(&t, 1, |k| t[k]), 4.5);
        // Samples 0, 2, 3.
        assert_eq!(trapezoid(&t, 2, |k| t[k]), 4.5);
    }
}
