//! The power fit: drive loss parameters from a `power_w` column (docs/identification.md,
//! section 4).
//!
//! With the arm's torques and currents from the model (inertial parameters and friction at
//! nominal, or at the torque fit), the modelled cabinet power is
//!
//! ```text
//! P = P_aux + S(sum_j P_j),  P_j = 3/2 Rs_j(T) i_q,j^2 + w_m,j tau_e,j
//!                                 + 3 (2/pi) (v_th,j + f_sw E_sw) |i_q,j| + 3/2 r_on i_q,j^2
//! ```
//!
//! `S` the regeneration policy and the supply (piecewise linear). At fixed currents `P` is
//! piecewise linear in the auxiliary power, a common factor `k` on every winding resistance
//! (`rs_j = k rs_j,nominal`) and a common shift of the inverters' threshold voltage: a
//! Gauss-Newton iteration on those parameters (slopes `dS/dP_j` of the current branch)
//! converges once no sample changes branch. One factor, not one resistance per drive: a
//! meter at the cabinet sees the sum of the copper losses, which separate per drive only
//! for motions that load one drive at a time, while the usual error of a catalogue
//! resistance (the winding temperature) is common to all drives. Friction and gear efficiencies are not fitted
//! here: they change the currents, so the problem is no longer linear, and a torque or
//! current log determines friction much better.

use robot_spec::Robot;
use robot_spec::numeric::NumericModel;

use super::lsq::{self, System};
use super::{Kind, Parameter};
use crate::energy::EnergyOptions;
use crate::recorded::RecordedMotion;
use crate::recorded::energy::evaluate;
use robot_core::DcLink;

/// What the power fit found.
#[derive(Clone, Debug)]
pub struct PowerFit {
    /// Auxiliary power, resistances and the inverter shift.
    pub params: Vec<Parameter>,
    /// Residual RMSE of the power, W.
    pub rmse_w: f64,
    /// Condition number of the column-normalised regressor.
    pub condition: f64,
    /// Samples used.
    pub rows: usize,
    /// Gauss-Newton steps.
    pub iterations: usize,
}

/// `robot` with the power parameters `x` (in the order of [`fit`]'s parameters).
pub fn apply(robot: &Robot, params: &[Parameter], x: &[f64]) -> Robot {
    let mut r = robot.clone();
    for (p, &v) in params.iter().zip(x) {
        match p.kind {
            Kind::Auxiliary => r.cabinet.auxiliary_power = v,
            Kind::ResistanceScale => {
                for (jn, j) in r.joints.iter_mut().enumerate() {
                    if let (Some(d), Some(d0)) = (&mut j.drive, &robot.joints[jn].drive) {
                        d.motor.rs = d0.motor.rs * v;
                    }
                }
            }
            Kind::InverterShift => {
                for (jn, j) in r.joints.iter_mut().enumerate() {
                    if let Some(inv) = j.drive.as_mut().and_then(|d| d.inverter.as_mut()) {
                        inv.v_threshold = robot.joints[jn]
                            .drive
                            .as_ref()
                            .and_then(|d| d.inverter.as_ref())
                            .map_or(0.0, |i| i.v_threshold)
                            + v;
                    }
                }
            }
            _ => {}
        }
    }
    r
}

/// Fits the drive loss parameters of `robot` to the `power_w` columns of `logs` (every
/// `stride`-th sample), the policy and payload from `opts`.
pub fn fit(
    robot: &Robot,
    logs: &[(&str, &RecordedMotion)],
    opts: &EnergyOptions,
    stride: usize,
) -> Option<PowerFit> {
    let used: Vec<&(&str, &RecordedMotion)> = logs
        .iter()
        .filter(|(_, l)| l.log.power_w.is_some())
        .collect();
    if used.is_empty() {
        return None;
    }
    let files = used
        .iter()
        .map(|(n, _)| (*n).to_owned())
        .collect::<Vec<_>>()
        .join(", ");
    let n = robot.dof();
    let mut params = vec![Parameter::new(
        Kind::Auxiliary,
        "auxiliary power".into(),
        robot.cabinet.auxiliary_power,
        &files,
    )];
    if robot.joints.iter().any(|j| j.drive.is_some()) {
        params.push(Parameter::new(
            Kind::ResistanceScale,
            "winding resistance scale (all drives)".into(),
            1.0,
            &files,
        ));
    }
    if robot
        .joints
        .iter()
        .any(|j| j.drive.as_ref().is_some_and(|d| d.inverter.is_some()))
    {
        params.push(Parameter::new(
            Kind::InverterShift,
            "inverter v_threshold shift (all drives)".into(),
            0.0,
            &files,
        ));
    }
    let cols = params.len();
    let nominal: Vec<f64> = params.iter().map(|p| p.nominal).collect();
    let mut x = nominal.clone();
    let eta_r = opts.regen.efficiency();
    let eta_s = robot.cabinet.supply_efficiency;
    let mut last = None;
    let mut iterations = 0;
    while iterations < 8 {
        iterations += 1;
        let current = NumericModel::new(apply(robot, &params, &x));
        let mut sys = System::new(cols);
        let mut row = vec![0.0; cols];
        for (_, log) in &used {
            let r = evaluate(&current, log, opts).ok()?;
            let Some(pw) = &log.log.power_w else { continue };
            for k in super::rigid::samples(log, stride) {
                let tp = &r.trace[k];
                row.fill(0.0);
                let link = tp.link_w;
                let after: f64 = match robot.cabinet.dc_link {
                    DcLink::Shared => {
                        if link >= 0.0 {
                            link
                        } else {
                            eta_r * link
                        }
                    }
                    DcLink::PerDrive => tp
                        .drives
                        .iter()
                        .map(|d| {
                            if d.power_w >= 0.0 {
                                d.power_w
                            } else {
                                eta_r * d.power_w
                            }
                        })
                        .sum(),
                };
                let supply = if after >= 0.0 { 1.0 / eta_s } else { eta_s };
                for (c, p) in params.iter().enumerate() {
                    row[c] = match p.kind {
                        Kind::Auxiliary => 1.0,
                        Kind::ResistanceScale => (0..n)
                            .filter_map(|j| {
                                let m = &robot.joints[j].drive.as_ref()?.motor;
                                let d = &tp.drives[j];
                                // The copper loss at the nominal resistance.
                                Some(
                                    slope(robot.cabinet.dc_link, link, d.power_w, eta_r)
                                        * supply
                                        * 1.5
                                        * m.resistance()
                                        * d.i_q
                                        * d.i_q,
                                )
                            })
                            .sum(),
                        Kind::InverterShift => (0..n)
                            .filter(|&j| {
                                robot.joints[j]
                                    .drive
                                    .as_ref()
                                    .is_some_and(|d| d.inverter.is_some())
                            })
                            .map(|j| {
                                let d = &tp.drives[j];
                                slope(robot.cabinet.dc_link, link, d.power_w, eta_r)
                                    * supply
                                    * 3.0
                                    * core::f64::consts::FRAC_2_PI
                                    * d.i_q.abs()
                            })
                            .sum(),
                        _ => 0.0,
                    };
                }
                sys.push(&row, pw[k] - tp.total_w, 0);
            }
        }
        let order: Vec<usize> = (0..cols).collect();
        let sol = lsq::solve(&sys, 1, &order, false)?;
        let mut step = 0.0f64;
        for c in 0..cols {
            x[c] += sol.x[c];
            if sol.std[c] > 0.0 {
                step = step.max(sol.x[c].abs() / sol.std[c]);
            }
        }
        let rms =
            (sol.residual.iter().map(|e| e * e).sum::<f64>() / sys.rows().max(1) as f64).sqrt();
        let done = step < 1e-3;
        last = Some((sol, rms, sys.rows()));
        if done {
            break;
        }
    }
    let (sol, rmse_w, rows) = last?;
    for (c, p) in params.iter_mut().enumerate() {
        p.value = x[c];
        p.std = sol.std[c];
        p.identified = sol.identified[c];
        if !p.identified {
            p.value = p.nominal;
            p.sources.clear();
        }
    }
    Some(PowerFit {
        params,
        rmse_w,
        condition: sol.condition,
        rows,
        iterations,
    })
}

/// `d(after policy)/dP_j` at the current branch.
fn slope(link: DcLink, total: f64, own: f64, eta_r: f64) -> f64 {
    let p = match link {
        DcLink::Shared => total,
        DcLink::PerDrive => own,
    };
    if p >= 0.0 { 1.0 } else { eta_r }
}
