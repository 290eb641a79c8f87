//! The torque and current fit: base inertial parameters and friction from `tau_<joint>` and
//! `iq_<joint>` columns (docs/identification.md, sections 2-3).
//!
//! A torque row of joint `j` at one sample (the torque at the joint's output):
//!
//! ```text
//! tau_j = Y1_j(q, qd, qdd) b + Yp_j pi_payload + Fv_j qd_j + Fc_j sign(qd_j)
//! ```
//!
//! with `Y1` the base regressor of the link parameters, `b` the base parameters and the
//! payload's part known. A current row (joints with a drive; `k_t` and `N` nominal):
//!
//! ```text
//! N k_t i_q,j = g (tau_j) + Ia_j qdd_j + Fvm_j qd_j + Fcm_j sign(qd_j)
//! ```
//!
//! where `g = 1 / eta_f` while the motor drives the load (`tau_j qd_j >= 0`) and `eta_b`
//! while the load drives the motor, `Ia = N^2 Jm`, `Fvm = N^2 Bm`, `Fcm = |N| tau_c` (the
//! drive model of `src/drive.rs`, multiplied by `N`). The branch of each sample follows from
//! the current estimate; the fit is repeated until no sample changes branch.

use robot_core::{Payload, RobotDynamics};
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::{BaseParameters, FC, FV, IA, PER_JOINT};

use super::lsq::{self, System};
use super::{Kind, Parameter};
use crate::recorded::RecordedMotion;

/// One measured signal: a column kind and joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Signal {
    /// `tau` (0) or `iq` (1).
    pub current: bool,
    /// 0-based joint.
    pub joint: usize,
}

/// What the torque and current fit found.
#[derive(Clone, Debug)]
pub struct RigidFit {
    /// The parameters, base inertial first, then friction and rotor terms.
    pub params: Vec<Parameter>,
    /// The signals fitted, in group order.
    pub signals: Vec<Signal>,
    /// Per signal: residual RMSE of the fit, in the signal's unit (N m or A).
    pub rmse: Vec<f64>,
    /// Per signal: the group weight of Gautier's method, 1 / N m.
    pub weights: Vec<f64>,
    /// Condition number of the weighted, column-normalised regressor.
    pub condition: f64,
    /// Covariance of the parameters, `params.len()` squared, row-major.
    pub cov: Vec<f64>,
    /// Rows used.
    pub rows: usize,
    /// Fits run until the gear branches settled.
    pub iterations: usize,
}

/// Per sample and joint: the base-regressor row and the payload's torque.
struct Cache {
    base_rows: Vec<f64>,
    payload_tau: Vec<f64>,
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn cache(
    model: &NumericModel,
    base: &BaseParameters,
    pi_payload: &[f64],
    log: &RecordedMotion,
    samples: &[usize],
) -> Cache {
    let n = model.dof();
    let cols = PER_JOINT * n;
    let r = base.len();
    let mut y = vec![0.0; n * cols];
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut base_rows = Vec::with_capacity(samples.len() * n * r);
    let mut payload_tau = Vec::with_capacity(samples.len() * n);
    for &k in samples {
        log.state(k, &mut q, &mut qd, &mut qdd);
        // Lengths are the model's own.
        let _ = model.regressor(&q, &qd, &qdd, &mut y);
        for j in 0..n {
            let row = &y[j * cols..(j + 1) * cols];
            base_rows.extend(base.independent.iter().map(|&c| row[c]));
            payload_tau.push(row.iter().zip(pi_payload).map(|(a, p)| a * p).sum());
        }
    }
    Cache {
        base_rows,
        payload_tau,
    }
}

/// The samples of `log` a fit uses: every `stride`-th, without the half window at either
/// end where the differentiator is one-sided (when it was used).
pub fn samples(log: &RecordedMotion, stride: usize) -> Vec<usize> {
    let derived = log
        .qd_source
        .iter()
        .chain(&log.qdd_source)
        .any(|d| *d != crate::recorded::Derivative::Given);
    let half = if derived { log.window / 2 } else { 0 };
    let n = log.len();
    if n <= 2 * half {
        return Vec::new();
    }
    (half..n - half).step_by(stride.max(1)).collect()
}

/// Fits the base parameters `base` (over the link columns of `model`) and the friction and
/// rotor terms to the torque and current columns of `logs`, on [`samples`]; a joint's rows
/// are left out where its speed is below `min_speed` (rad/s).
pub fn fit(
    model: &NumericModel,
    base: &BaseParameters,
    payload: &Payload,
    logs: &[(&str, &RecordedMotion)],
    stride: usize,
    min_speed: f64,
) -> Option<RigidFit> {
    let robot = model.robot();
    let n = robot.dof();
    let pi_links = model.standard_parameters(&Payload::NONE);
    let pi_all = model.standard_parameters(payload);
    let pi_payload: Vec<f64> = pi_all.iter().zip(&pi_links).map(|(a, b)| a - b).collect();
    let r = base.len();
    // Signals present, and the files they come from.
    let mut signals: Vec<Signal> = Vec::new();
    let mut files: Vec<Vec<String>> = Vec::new();
    for (name, log) in logs {
        for j in 0..n {
            for (current, col) in [(false, &log.log.tau[j]), (true, &log.log.iq[j])] {
                if col.is_none() || (current && robot.joints[j].drive.is_none()) {
                    continue;
                }
                let s = Signal { current, joint: j };
                let g = match signals.iter().position(|x| *x == s) {
                    Some(g) => g,
                    None => {
                        signals.push(s);
                        files.push(Vec::new());
                        signals.len() - 1
                    }
                };
                if !files[g].iter().any(|f| f == name) {
                    files[g].push((*name).to_owned());
                }
            }
        }
    }
    if signals.is_empty() {
        return None;
    }
    let file_list = |pred: &dyn Fn(&Signal) -> bool| -> String {
        let mut out: Vec<String> = Vec::new();
        for (s, f) in signals.iter().zip(&files) {
            if pred(s) {
                for x in f {
                    if !out.contains(x) {
                        out.push(x.clone());
                    }
                }
            }
        }
        out.join(", ")
    };
    // Parameters: the base, then per joint the joint-side friction, then per joint with a
    // current signal the rotor inertia and motor-side friction.
    let pb_nominal = base.values(&pi_links);
    let regroup = base.regrouping();
    let mut params: Vec<Parameter> = Vec::new();
    let torque_files = file_list(&|_| true);
    for k in 0..r {
        params.push(Parameter::new(
            Kind::Base(k),
            format!("base {}", base.names[base.independent[k]]),
            pb_nominal[k],
            &torque_files,
        ));
        params
            .last_mut()
            .map(|p| p.regrouping = Some(regroup[k].clone()));
    }
    let name = |j: usize| &robot.joints[j].name;
    for j in 0..n {
        let f = file_list(&|s| s.joint == j);
        if f.is_empty() {
            continue;
        }
        let fr = robot.joints[j].friction;
        params.push(Parameter::new(
            Kind::JointViscous(j),
            format!("viscous {}", name(j)),
            fr.viscous,
            &f,
        ));
        params.push(Parameter::new(
            Kind::JointCoulomb(j),
            format!("coulomb {}", name(j)),
            fr.coulomb,
            &f,
        ));
    }
    for j in 0..n {
        let f = file_list(&|s| s.joint == j && s.current);
        let Some(d) = &robot.joints[j].drive else {
            continue;
        };
        if f.is_empty() {
            continue;
        }
        let nn = d.gear_ratio;
        params.push(Parameter::new(
            Kind::Rotor(j),
            format!("rotor N^2 Jm {}", name(j)),
            nn * nn * d.motor.j,
            &f,
        ));
        params.push(Parameter::new(
            Kind::MotorViscous(j),
            format!("motor N^2 Bm {}", name(j)),
            nn * nn * d.motor.b,
            &f,
        ));
        params.push(Parameter::new(
            Kind::MotorCoulomb(j),
            format!("motor |N| tau_c {}", name(j)),
            nn.abs() * d.motor.tau_c,
            &f,
        ));
    }
    let cols = params.len();
    let col_of = |kind: Kind| params.iter().position(|p| p.kind == kind);
    let jv: Vec<Option<usize>> = (0..n).map(|j| col_of(Kind::JointViscous(j))).collect();
    let jc: Vec<Option<usize>> = (0..n).map(|j| col_of(Kind::JointCoulomb(j))).collect();
    let ia: Vec<Option<usize>> = (0..n).map(|j| col_of(Kind::Rotor(j))).collect();
    let mv: Vec<Option<usize>> = (0..n).map(|j| col_of(Kind::MotorViscous(j))).collect();
    let mc: Vec<Option<usize>> = (0..n).map(|j| col_of(Kind::MotorCoulomb(j))).collect();
    // Sample selections and caches, per log.
    let picks: Vec<Vec<usize>> = logs.iter().map(|(_, l)| samples(l, stride)).collect();
    let caches: Vec<Cache> = logs
        .iter()
        .zip(&picks)
        .map(|((_, l), p)| cache(model, base, &pi_payload, l, p))
        .collect();
    let mut x: Vec<f64> = params.iter().map(|p| p.nominal).collect();
    let nominal = x.clone();
    let mut branch: Option<Vec<bool>> = None;
    let mut iterations = 0;
    let mut last = None;
    while iterations < 6 {
        iterations += 1;
        let mut sys = System::new(cols);
        let mut motoring = Vec::new();
        let mut row = vec![0.0; cols];
        for (li, (_, log)) in logs.iter().enumerate() {
            let c = &caches[li];
            for (si, &k) in picks[li].iter().enumerate() {
                for j in 0..n {
                    let yb = &c.base_rows[(si * n + j) * r..(si * n + j + 1) * r];
                    let tp = c.payload_tau[si * n + j];
                    let qd = log.qd[j][k];
                    let qdd = log.qdd[j][k];
                    if qd.abs() < min_speed {
                        continue;
                    }
                    let s = sign(qd);
                    let joint_part = |row: &mut [f64], g: f64| {
                        row[..r].iter_mut().zip(yb).for_each(|(a, b)| *a = g * b);
                        if let Some(c) = jv[j] {
                            row[c] = g * qd;
                        }
                        if let Some(c) = jc[j] {
                            row[c] = g * s;
                        }
                    };
                    if let Some(tau) = &log.log.tau[j] {
                        let g = signals.iter().position(|x| {
                            *x == Signal {
                                current: false,
                                joint: j,
                            }
                        });
                        if let Some(g) = g {
                            row.fill(0.0);
                            joint_part(&mut row, 1.0);
                            sys.push(&row, tau[k] - tp, g);
                        }
                    }
                    let (Some(iq), Some(d)) = (&log.log.iq[j], &robot.joints[j].drive) else {
                        continue;
                    };
                    let Some(g) = signals.iter().position(|x| {
                        *x == Signal {
                            current: true,
                            joint: j,
                        }
                    }) else {
                        continue;
                    };
                    // The torque before the gear at the current estimate decides the branch.
                    row.fill(0.0);
                    joint_part(&mut row, 1.0);
                    let tau_j: f64 = row.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>() + tp;
                    let mot = tau_j * qd >= 0.0;
                    motoring.push(mot);
                    let gain = if mot {
                        1.0 / d.gear_efficiency
                    } else {
                        d.gear_efficiency_backward
                    };
                    row.fill(0.0);
                    joint_part(&mut row, gain);
                    if let Some(c) = ia[j] {
                        row[c] = qdd;
                    }
                    if let Some(c) = mv[j] {
                        row[c] = qd;
                    }
                    if let Some(c) = mc[j] {
                        row[c] = s;
                    }
                    let kt = d.motor.torque_constant();
                    sys.push(&row, d.gear_ratio * kt * iq[k] - gain * tp, g);
                }
            }
        }
        // Unknowns are offsets from nominal: a column the data cannot determine stays at
        // its nominal value.
        let mut offset_sys = sys.clone();
        for rr in 0..offset_sys.rows() {
            offset_sys.b[rr] -= sys.predict(rr, &nominal);
        }
        let order: Vec<usize> = (0..cols).collect();
        let sol = lsq::solve(&offset_sys, signals.len(), &order, true)?;
        for c in 0..cols {
            x[c] = nominal[c] + sol.x[c];
        }
        let settled = branch.as_ref() == Some(&motoring);
        branch = Some(motoring);
        last = Some((sol, offset_sys));
        if settled {
            break;
        }
    }
    let (sol, sys) = last?;
    for (c, p) in params.iter_mut().enumerate() {
        p.value = x[c];
        p.std = sol.std[c];
        p.identified = sol.identified[c];
        if !p.identified {
            p.sources.clear();
        }
    }
    let mut sq = vec![0.0; signals.len()];
    let mut count = vec![0usize; signals.len()];
    for rr in 0..sys.rows() {
        sq[sys.group[rr]] += sol.residual[rr] * sol.residual[rr];
        count[sys.group[rr]] += 1;
    }
    let rmse: Vec<f64> = signals
        .iter()
        .enumerate()
        .map(|(g, s)| {
            let e = (sq[g] / count[g].max(1) as f64).sqrt();
            match (&robot.joints[s.joint].drive, s.current) {
                (Some(d), true) => e / (d.gear_ratio * d.motor.torque_constant()).abs(),
                _ => e,
            }
        })
        .collect();
    Some(RigidFit {
        params,
        signals,
        rmse,
        weights: sol.weights,
        condition: sol.condition,
        cov: sol.cov,
        rows: sys.rows(),
        iterations,
    })
}

/// The standard-parameter columns of the links (`PER_JOINT` layout without `Ia`, `Fv`, `Fc`).
pub fn link_columns(dof: usize) -> Vec<usize> {
    (0..dof * PER_JOINT)
        .filter(|c| !matches!(c % PER_JOINT, IA | FV | FC))
        .collect()
}
