//! The energy of a motion (MODEL.md section 4, paper Eq. 18), its breakdown, and the check
//! of the drives' limits.
//!
//! Each drive's DC-link power `P_i(t)` ([`crate::drive`]) goes through the DC link and the
//! regeneration policy ([`Regen`]) and then through the supply (efficiency `eta_s`). With
//! `P+ = max(P, 0)` and `P- = max(-P, 0)` of the power the policy sees (the shared link's
//! `sum_i P_i`, so drives exchange power through the link, or each drive's own on per-drive
//! links, summed):
//!
//! ```text
//! regenerated_j = int P- dt                  braking energy that reaches the link(s)
//! recovered_j   = eta_regen regenerated_j    1 for `net` (Eq. 18), 0 for `no_regen`
//! chopper_j     = regenerated_j - recovered_j
//! P_after       = P+ - eta_regen P-          (summed over the drives on per-drive links)
//! energy_j      = int P_after+ / eta_s - eta_s P_after- dt,   supply_j its loss
//! total_j       = energy_j + auxiliary_j,    auxiliary_j = cabinet auxiliary power * T
//! ```
//!
//! and the parts `copper_j`, `friction_j` (motor friction plus gear loss; `gear_j` is the gear
//! part), `joint_friction_j`, `inverter_j`, `mechanical_j` (`int tau qd dt`, the arm's change
//! of kinetic plus potential energy) and `rotor_j` (the rotors' kinetic energy change, zero for
//! a motion from rest to rest), with `int sum_i P_i dt = copper_j + friction_j +
//! joint_friction_j + inverter_j + mechanical_j + rotor_j` and `energy_j = int sum_i P_i dt +
//! chopper_j + supply_j`.
//!
//! # Quadrature
//! Each smooth piece of the trajectory ([`crate::trajectory::Piece`]) gets an `n`-point
//! Gauss-Legendre rule, and the arm's inverse dynamics is evaluated at its nodes only. Inside
//! a piece the integrand has kinks. *Torque kinks* break the smoothness of every part: a
//! lossy gear switching between motoring and braking (`tau_j` changes sign), the joint speed
//! changing sign under Coulomb friction (the trajectories never do this inside a piece, but it
//! is checked), and `tau_e` changing sign under an inverter loss (`|i_q|`). *Power kinks*
//! break only the policy's and the supply's split: the shared link's power changing sign, or
//! on per-drive links each drive's power and (with a lossy supply) the summed power after the
//! policy. Power kinks are found under every policy, since `regenerated_j` is reported for
//! all of them. Kinks are found where the samples at `[a, nodes, b]` change sign, as roots
//! of the degree `n - 1` interpolant of the rigid-body joint torques through the nodes (joint
//! friction and the drive model applied on top, exactly). A piece with torque kinks, or with
//! any power kink on per-drive links, is split at every kink and each part integrated with the
//! same rule applied to the interpolant (with polynomial joint motion the integrand is then a
//! polynomial the rule integrates exactly). A piece with only shared-link power kinks takes
//! every part from the rule on the node values and integrates only the link's negative
//! stretches on the interpolant. Samples at a piece end at rest take the joint friction's
//! one-sided limit inside the piece. Error estimates: a split piece is charged the
//! interpolant's error ([`crate::quadrature::GaussLegendre::interpolation_error`]) propagated
//! through `dP/dtau`, times the piece's length; a piece without kinks is charged the rule's
//! own error, extrapolated from the decay of the Legendre coefficients of each drive's power
//! ([`crate::quadrature::GaussLegendre::error_estimate`]); both divided by `eta_s`. Pieces
//! whose estimate exceeds their share of `rtol` times the scale `int sum_i |P_i| dt` are
//! halved, up to a depth limit.
//!
//! Peaks of current and voltage are the largest values at the nodes and piece ends, refined
//! by a parabola through the neighbouring samples; peak speeds and accelerations are exact.

mod piece;

use crate::drive::{DriveConsts, DrivePoint, LimitKind, Violation};
use crate::trajectory::{Trajectory, TrajectoryError};
use piece::{Acc, Config, PieceResult, Workspace};
use robot_core::{DcLink, DimensionError, Payload, RobotDynamics};

/// What happens to power the drives feed back while braking (MODEL.md section 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Regen {
    /// Full regeneration: negative power counts as it is (the paper's Eq. 18).
    Net,
    /// No regeneration: negative link power counts as zero (burnt in the brake chopper).
    None,
    /// Negative link power counts as `eta * P`, `eta` in `[0, 1]`.
    Efficiency(f64),
}

impl Regen {
    /// The fraction of fed-back energy that is credited.
    pub fn efficiency(&self) -> f64 {
        match self {
            Regen::Net => 1.0,
            Regen::None => 0.0,
            Regen::Efficiency(e) => *e,
        }
    }

    /// Name as the command line and JSON spell it: `net`, `none`, or the efficiency.
    pub fn label(&self) -> String {
        match self {
            Regen::Net => "net".into(),
            Regen::None => "none".into(),
            Regen::Efficiency(e) => format!("{e}"),
        }
    }

    /// From `net`, `none` (or `no_regen`), or an efficiency in `[0, 1]`.
    pub fn parse(s: &str) -> Result<Regen, String> {
        match s.trim() {
            "net" => Ok(Regen::Net),
            "none" | "no_regen" | "no-regen" => Ok(Regen::None),
            t => match t.parse::<f64>() {
                Ok(e) if (0.0..=1.0).contains(&e) => Ok(Regen::Efficiency(e)),
                _ => Err(format!(
                    "regeneration must be `net`, `none` or an efficiency in [0, 1], got `{s}`"
                )),
            },
        }
    }
}

/// Most quadrature pieces one evaluation refines a trajectory into.
pub const MAX_PIECES: usize = 1 << 16;

/// Settings of the energy evaluator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyOptions {
    /// Regeneration policy.
    pub regen: Regen,
    /// Payload; `None` takes the model's default payload.
    pub payload: Option<Payload>,
    /// Target relative accuracy of the energy (against `int sum |P_i| dt`).
    pub rtol: f64,
    /// Gauss-Legendre nodes per piece (at least 4).
    pub nodes: usize,
    /// Most halvings of one trajectory piece (and at most [`MAX_PIECES`] pieces in all, so
    /// that a tolerance no float can meet costs bounded work; the error estimate then says
    /// what was reached).
    pub max_depth: u32,
    /// Whether to compute the tool centre point speed (one `tcp_velocity` call per node).
    pub tcp_speed: bool,
    /// The DC-link topology; `None` takes the cabinet's.
    pub dc_link: Option<DcLink>,
}

impl Default for EnergyOptions {
    fn default() -> Self {
        EnergyOptions {
            regen: Regen::Net,
            payload: None,
            rtol: 1e-9,
            nodes: 12,
            max_depth: 12,
            tcp_speed: true,
            dc_link: None,
        }
    }
}

/// The energy of one drive over the motion.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DriveEnergy {
    /// 0-based joint index.
    pub joint: usize,
    /// Whether the joint has a drive (otherwise an ideal torque source).
    pub driven: bool,
    /// `int P_i dt` (this drive alone, no regeneration policy), J.
    pub energy_j: f64,
    /// Copper loss, J.
    pub copper_j: f64,
    /// Motor friction plus gear loss, J.
    pub friction_j: f64,
    /// Gear loss (part of `friction_j`), J.
    pub gear_j: f64,
    /// Joint-side friction loss, J.
    pub joint_friction_j: f64,
    /// Inverter conduction and switching loss, J.
    pub inverter_j: f64,
    /// Mechanical work on the arm, J.
    pub mechanical_j: f64,
    /// Peak `|i_q|`, A.
    pub peak_current_a: f64,
    /// Peak phase voltage `sqrt(u_d^2 + u_q^2)`, V.
    pub peak_voltage_v: f64,
    /// Peak `|tau_e|`, N m.
    pub peak_torque_nm: f64,
    /// Peak rotor speed `|w_m|`, rad/s.
    pub peak_motor_speed: f64,
    /// Peak joint speed, rad/s.
    pub peak_joint_speed: f64,
}

/// The energy of a motion, its breakdown, and whether the drives can do it.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyReport {
    /// Duration `T`, s.
    pub duration_s: f64,
    /// The regeneration policy used.
    pub regen: Regen,
    /// The DC-link topology the policy acted on.
    pub dc_link: DcLink,
    /// Energy the drives draw from the grid through the supply, under the policy (Eq. 18 for
    /// `net` and a loss-free supply), J.
    pub energy_j: f64,
    /// Copper loss, J.
    pub copper_j: f64,
    /// Motor friction plus gear loss, J.
    pub friction_j: f64,
    /// Gear loss (part of `friction_j`), J.
    pub gear_j: f64,
    /// Joint-side friction loss, J.
    pub joint_friction_j: f64,
    /// Inverter conduction and switching loss, J.
    pub inverter_j: f64,
    /// Supply (rectifier) loss between grid and DC link, J.
    pub supply_j: f64,
    /// Regenerated energy the policy does not credit (burnt in the brake chopper), J.
    pub chopper_j: f64,
    /// Mechanical work on the arm (`Delta E_k + Delta E_p`), J.
    pub mechanical_j: f64,
    /// Change of the rotors' kinetic energy, J.
    pub rotor_j: f64,
    /// Energy fed back while the power the policy sees is negative (the shared link's, or
    /// each drive's on per-drive links), J (positive number).
    pub regenerated_j: f64,
    /// The part of `regenerated_j` credited by the policy, J.
    pub recovered_j: f64,
    /// Cabinet auxiliary power times the duration, J.
    pub auxiliary_j: f64,
    /// `energy_j + auxiliary_j`, J.
    pub total_j: f64,
    /// Estimated absolute error of `energy_j`, J.
    pub error_estimate_j: f64,
    /// Peak tool centre point speed, m/s (0 when not computed).
    pub tcp_speed_max_mps: f64,
    /// Mean tool centre point speed over the duration, m/s (0 when not computed).
    pub tcp_speed_mean_mps: f64,
    /// True when no limit is exceeded.
    pub feasible: bool,
    /// The limits the motion exceeds.
    pub violations: Vec<Violation>,
    /// Per drive.
    pub drives: Vec<DriveEnergy>,
    /// Inverse-dynamics evaluations spent.
    pub evaluations: usize,
}

impl EnergyReport {
    /// One line per violation, or `"feasible"`.
    pub fn reason(&self) -> String {
        if self.violations.is_empty() {
            "feasible".into()
        } else {
            self.violations
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join("; ")
        }
    }
}

/// Why an energy could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum EnergyError {
    /// The trajectory and the robot disagree on the number of joints, or a model call failed.
    Dimension(DimensionError),
    /// The trajectory could not be built.
    Trajectory(TrajectoryError),
    /// The model returned a non-finite value.
    NonFinite(String),
    /// An option out of range.
    BadOption(String),
}

impl core::fmt::Display for EnergyError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            EnergyError::Dimension(e) => e.fmt(f),
            EnergyError::Trajectory(e) => e.fmt(f),
            EnergyError::NonFinite(m) | EnergyError::BadOption(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for EnergyError {}

impl From<DimensionError> for EnergyError {
    fn from(e: DimensionError) -> Self {
        EnergyError::Dimension(e)
    }
}

impl From<TrajectoryError> for EnergyError {
    fn from(e: TrajectoryError) -> Self {
        EnergyError::Trajectory(e)
    }
}

/// Checks that `p` can be a rigid body: finite values, mass and principal-axis moments not
/// negative (the diagonal of the inertia tensor bounds the principal moments' range, so a
/// negative diagonal entry means a negative moment). The message names the bad value.
pub fn check_payload(p: &Payload) -> Result<(), String> {
    let i = &p.inertia;
    let finite = [
        p.mass, p.com[0], p.com[1], p.com[2], i.xx, i.yy, i.zz, i.xy, i.xz, i.yz,
    ]
    .iter()
    .all(|v| v.is_finite());
    if !finite {
        return Err(format!(
            "the payload has a value that is not a finite number: mass {} kg, com {:?} m, \
             inertia {:?} kg m^2",
            p.mass, p.com, i
        ));
    }
    if p.mass < 0.0 {
        return Err(format!(
            "the payload mass must not be negative, got {} kg",
            p.mass
        ));
    }
    if i.xx < 0.0 || i.yy < 0.0 || i.zz < 0.0 {
        return Err(format!(
            "the payload inertia must have non-negative diagonal entries, got xx {}, yy {}, \
             zz {} kg m^2",
            i.xx, i.yy, i.zz
        ));
    }
    Ok(())
}

/// The energy evaluator of one robot: its configuration (drive constants, limits, options,
/// quadrature rule) and a workspace of scratch buffers, so that evaluating many trajectories
/// (a sweep) allocates little.
pub struct EnergyEvaluator<'m, M: RobotDynamics + ?Sized> {
    model: &'m M,
    cfg: Config,
    ws: Workspace,
}

impl<'m, M: RobotDynamics + ?Sized> EnergyEvaluator<'m, M> {
    /// An evaluator of `model` with `opts`.
    pub fn new(model: &'m M, opts: EnergyOptions) -> Result<Self, EnergyError> {
        if !(opts.rtol.is_finite() && opts.rtol > 0.0) {
            return Err(EnergyError::BadOption(format!(
                "relative tolerance must be positive, got {}",
                opts.rtol
            )));
        }
        if !(4..=64).contains(&opts.nodes) {
            return Err(EnergyError::BadOption(format!(
                "quadrature nodes per piece must be in 4..=64, got {}",
                opts.nodes
            )));
        }
        if let Regen::Efficiency(e) = opts.regen
            && !(0.0..=1.0).contains(&e)
        {
            return Err(EnergyError::BadOption(format!(
                "regeneration efficiency must be in [0, 1], got {e}"
            )));
        }
        if let Some(p) = &opts.payload {
            check_payload(p).map_err(EnergyError::BadOption)?;
        }
        let cfg = Config::new(model, opts);
        let ws = Workspace::new(&cfg);
        Ok(EnergyEvaluator { model, cfg, ws })
    }

    /// The model it evaluates.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// The options in use.
    pub fn options(&self) -> &EnergyOptions {
        &self.cfg.opts
    }

    /// The payload in use.
    pub fn payload(&self) -> &Payload {
        &self.cfg.payload
    }

    /// The energy of `traj` (module docs).
    pub fn evaluate(&mut self, traj: &Trajectory) -> Result<EnergyReport, EnergyError> {
        if traj.dof() != self.cfg.n {
            return Err(EnergyError::Dimension(DimensionError {
                argument: "trajectory",
                expected: self.cfg.n,
                got: traj.dof(),
            }));
        }
        self.ws.reset();
        let results = self.integrate(traj)?;
        let (acc, err, mut drives) = self.sum_pieces(&results);
        self.ws.results = results;
        let violations = self.check_limits(traj, &mut drives);
        let big_t = traj.duration();
        let cfg = &self.cfg;
        let opts = &cfg.opts;
        let eta = cfg.eta_regen;
        let recovered = eta * acc.neg;
        // At the DC link(s), after the policy.
        let at_link = acc.pos - recovered;
        let eta_s = cfg.supply_efficiency;
        let (energy, supply) = if eta_s == 1.0 {
            (at_link, 0.0)
        } else {
            // On a shared link the power after the policy has the link power's sign.
            let (after_pos, after_neg) = match cfg.dc_link {
                DcLink::Shared => (acc.pos, recovered),
                DcLink::PerDrive => (acc.after_pos, acc.after_neg),
            };
            let e = after_pos / eta_s - eta_s * after_neg;
            (e, e - at_link)
        };
        let aux = cfg.aux_power * big_t;
        let report = EnergyReport {
            duration_s: big_t,
            regen: opts.regen,
            dc_link: cfg.dc_link,
            energy_j: energy,
            copper_j: acc.copper,
            friction_j: acc.friction,
            gear_j: acc.gear,
            joint_friction_j: acc.joint_friction,
            inverter_j: acc.inverter,
            supply_j: supply,
            chopper_j: acc.neg - recovered,
            mechanical_j: acc.mech,
            rotor_j: acc.rotor,
            regenerated_j: acc.neg,
            recovered_j: recovered,
            auxiliary_j: aux,
            total_j: energy + aux,
            error_estimate_j: err,
            tcp_speed_max_mps: self.ws.tcp_max,
            tcp_speed_mean_mps: if opts.tcp_speed { acc.tcp / big_t } else { 0.0 },
            feasible: violations.is_empty(),
            violations,
            drives,
            evaluations: self.ws.evaluations,
        };
        crate::finite::check_energy_report(&report, self.model, |j| traj.peak_accel(j))
            .map_err(EnergyError::NonFinite)?;
        if !(report.energy_j.is_finite()
            && report.error_estimate_j.is_finite()
            && report.tcp_speed_max_mps.is_finite())
        {
            return Err(EnergyError::NonFinite(
                "the energy integral is not finite (check the robot's parameters)".into(),
            ));
        }
        Ok(report)
    }

    /// The pieces of `traj`, each integrated, then halved while its error estimate exceeds its
    /// share of the budget `rtol * int sum_i |P_i| dt` (in proportion to its length).
    fn integrate(&mut self, traj: &Trajectory) -> Result<Vec<PieceResult>, EnergyError> {
        let (cfg, ws, model) = (&self.cfg, &mut self.ws, self.model);
        // Reuses the piece list of the previous evaluation (a sweep makes thousands).
        let mut results = std::mem::take(&mut ws.results);
        results.clear();
        for p in traj.pieces() {
            let r = ws.piece(cfg, model, traj, p, p.t0, p.t1, 0)?;
            results.push(r);
        }
        let scale: f64 = results.iter().map(|r| r.acc.abs).sum::<f64>().max(1e-300);
        let budget = cfg.opts.rtol * scale / traj.duration();
        let mut k = 0;
        while k < results.len() {
            let r = &results[k];
            if r.err > budget * (r.b - r.a)
                && r.depth < cfg.opts.max_depth
                && results.len() < MAX_PIECES
            {
                let (p, a, b, d) = (r.piece, r.a, r.b, r.depth);
                let mid = 0.5 * (a + b);
                let left = ws.piece(cfg, model, traj, &p, a, mid, d + 1)?;
                let right = ws.piece(cfg, model, traj, &p, mid, b, d + 1)?;
                results[k] = left;
                results.insert(k + 1, right);
            } else {
                k += 1;
            }
        }
        Ok(results)
    }

    /// The pieces' integrals summed: the whole motion's, its error estimate, and per drive.
    fn sum_pieces(&self, results: &[PieceResult]) -> (Acc, f64, Vec<DriveEnergy>) {
        let mut acc = Acc::default();
        let mut err = 0.0;
        let mut drives: Vec<DriveEnergy> = (0..self.cfg.n)
            .map(|j| DriveEnergy {
                joint: j,
                driven: self.cfg.consts[j].driven,
                ..Default::default()
            })
            .collect();
        for r in results {
            acc.add(&r.acc);
            err += r.err;
            for (j, d) in drives.iter_mut().enumerate() {
                let ja = &self.ws.joint_acc[r.joint + j];
                d.energy_j += ja.energy;
                d.copper_j += ja.copper;
                d.friction_j += ja.friction;
                d.gear_j += ja.gear;
                d.joint_friction_j += ja.joint_friction;
                d.inverter_j += ja.inverter;
                d.mechanical_j += ja.mech;
            }
        }
        (acc, err, drives)
    }

    /// Fills the drives' peaks and returns the limits the motion exceeds.
    fn check_limits(&self, traj: &Trajectory, drives: &mut [DriveEnergy]) -> Vec<Violation> {
        let mut violations = Vec::new();
        for (j, d) in drives.iter_mut().enumerate() {
            let pk = self.ws.peaks[j];
            let c = &self.cfg.consts[j];
            d.peak_current_a = pk.current;
            d.peak_voltage_v = pk.voltage;
            d.peak_torque_nm = pk.torque;
            d.peak_joint_speed = traj.peak_speed(j);
            d.peak_motor_speed = if c.driven {
                c.n.abs() * d.peak_joint_speed
            } else {
                d.peak_joint_speed
            };
            let lim = &self.cfg.limits[j];
            let checks = [
                (LimitKind::Voltage, pk.voltage, lim.u_max),
                (LimitKind::Current, pk.current, lim.i_max),
                (LimitKind::MotorSpeed, d.peak_motor_speed, lim.speed_max),
                (LimitKind::JointSpeed, d.peak_joint_speed, lim.qd_max),
                (LimitKind::JointAccel, traj.peak_accel(j), lim.qdd_max),
            ];
            for (kind, needed, limit) in checks {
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
        }
        violations
    }
}

/// The energy of `traj` on `model` with `opts` (builds an [`EnergyEvaluator`]; reuse one for
/// many trajectories).
pub fn energy<M: RobotDynamics + ?Sized>(
    model: &M,
    traj: &Trajectory,
    opts: &EnergyOptions,
) -> Result<EnergyReport, EnergyError> {
    EnergyEvaluator::new(model, *opts)?.evaluate(traj)
}

/// The state of the arm and its drives at one instant of a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSample {
    /// Time, s.
    pub t: f64,
    /// Joint values, rad.
    pub q: Vec<f64>,
    /// Joint speeds, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations, rad/s^2.
    pub qdd: Vec<f64>,
    /// Per drive.
    pub drives: Vec<DrivePoint>,
    /// Total input power, W.
    pub power_w: f64,
    /// Tool centre point speed, m/s.
    pub tcp_speed_mps: f64,
}

/// Most samples [`sample_motion`] takes (each holds a few vectors of the robot's size).
pub const MAX_SAMPLES: usize = 10_000_000;

/// `count >= 2` (at most [`MAX_SAMPLES`]) evenly spaced samples of `traj` from 0 to its duration, with the arm's
/// dynamics and the drives evaluated exactly at each (for plots and tables).
pub fn sample_motion<M: RobotDynamics + ?Sized>(
    model: &M,
    traj: &Trajectory,
    payload: &Payload,
    count: usize,
) -> Result<Vec<MotionSample>, EnergyError> {
    let n = model.dof();
    if traj.dof() != n {
        return Err(EnergyError::Dimension(DimensionError {
            argument: "trajectory",
            expected: n,
            got: traj.dof(),
        }));
    }
    let consts: Vec<DriveConsts> = (0..n).map(|i| DriveConsts::of(model, i)).collect();
    if count > MAX_SAMPLES {
        return Err(EnergyError::BadOption(format!(
            "at most {MAX_SAMPLES} samples of a motion, {count} asked"
        )));
    }
    let count = count.max(2);
    let big_t = traj.duration();
    let mut out = Vec::with_capacity(count);
    let mut tau = vec![0.0; n];
    for k in 0..count {
        let t = big_t * k as f64 / (count - 1) as f64;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        traj.eval(t, &mut q, &mut qd, &mut qdd);
        model.inverse_dynamics(&q, &qd, &qdd, payload, &mut tau)?;
        let drives: Vec<DrivePoint> = (0..n)
            .map(|j| consts[j].point(tau[j], qd[j], qdd[j]))
            .collect();
        let mut v = [0.0; 3];
        model.tcp_velocity(&q, &qd, &mut v)?;
        let power_w = drives.iter().map(|d| d.power_w).sum();
        if !drives.iter().all(|d| d.power_w.is_finite()) {
            return Err(EnergyError::NonFinite(format!(
                "the drive power is not finite at t = {t:e} s"
            )));
        }
        out.push(MotionSample {
            t,
            q,
            qd,
            qdd,
            drives,
            power_w,
            tcp_speed_mps: (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::piece::parabolic_peak;
    use super::*;

    #[test]
    fn parabola_peak() {
        // f = 1 - (t - 0.3)^2 sampled at 0, 0.5, 1.
        let f = |t: f64| 1.0 - (t - 0.3) * (t - 0.3);
        let v = parabolic_peak(0.0, f(0.0), 0.5, f(0.5), 1.0, f(1.0));
        assert!((v - 1.0).abs() < 1e-14);
    }

    #[test]
    fn regen_parse() {
        assert_eq!(Regen::parse("net"), Ok(Regen::Net));
        assert_eq!(Regen::parse("none"), Ok(Regen::None));
        assert_eq!(Regen::parse("0.7"), Ok(Regen::Efficiency(0.7)));
        assert!(Regen::parse("1.5").is_err());
        assert!(Regen::parse("x").is_err());
    }
}
