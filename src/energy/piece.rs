//! The integral of one trajectory piece (the energy module's quadrature): what an evaluator
//! holds fixed ([`Config`]), the scratch buffers it reuses across pieces and evaluations
//! ([`Workspace`]), the samples of a piece, its kinks and its integrals.

use super::{EnergyError, EnergyOptions};
use crate::drive::{DriveConsts, DriveLimits, DrivePoint};
use crate::quadrature::{GaussLegendre, dot, find_root};
use crate::trajectory::{Piece, Trajectory};
use robot_core::{DcLink, Payload, RobotDynamics};

/// What an evaluator holds fixed: the drives, limits, options and the quadrature rule.
pub(super) struct Config {
    pub n: usize,
    pub consts: Vec<DriveConsts>,
    pub limits: Vec<DriveLimits>,
    pub aux_power: f64,
    /// Where the regeneration policy acts (the options' override or the cabinet's).
    pub dc_link: DcLink,
    /// Efficiency of the supply between grid and DC link.
    pub supply_efficiency: f64,
    /// The fraction of regenerated energy the policy credits.
    pub eta_regen: f64,
    pub payload: Payload,
    pub opts: EnergyOptions,
    pub gl: &'static GaussLegendre,
    /// Interpolation factors of the rule at the piece ends (`x = -1` and `x = 1`).
    fac_lo: Vec<f64>,
    fac_hi: Vec<f64>,
}

impl Config {
    pub fn new<M: RobotDynamics + ?Sized>(model: &M, opts: EnergyOptions) -> Config {
        let n = model.dof();
        let gl = GaussLegendre::cached(opts.nodes);
        let mut fac_lo = vec![0.0; opts.nodes];
        let mut fac_hi = vec![0.0; opts.nodes];
        gl.interpolation_factors(-1.0, &mut fac_lo);
        gl.interpolation_factors(1.0, &mut fac_hi);
        let cabinet = model.cabinet();
        Config {
            n,
            consts: (0..n).map(|i| DriveConsts::of(model, i)).collect(),
            limits: (0..n).map(|i| DriveLimits::of(model, i)).collect(),
            aux_power: cabinet.auxiliary_power,
            dc_link: opts.dc_link.unwrap_or(cabinet.dc_link),
            supply_efficiency: cabinet.supply_efficiency,
            eta_regen: opts.regen.efficiency(),
            payload: opts.payload.unwrap_or_else(|| model.default_payload()),
            opts,
            gl,
            fac_lo,
            fac_hi,
        }
    }

    /// Whether any joint has joint-side friction.
    fn any_joint_friction(&self) -> bool {
        self.consts.iter().any(|c| c.has_joint_friction())
    }

    /// Whether the power after the policy needs its own sign split: per-drive links feeding
    /// a lossy supply (on a shared link it has the sign of the link power).
    fn split_after_policy(&self) -> bool {
        self.dc_link == DcLink::PerDrive && self.supply_efficiency != 1.0
    }
}

/// Integrals over one piece (or over the whole motion).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Acc {
    /// `int P+ dt` of the power the regeneration policy sees: the shared link's, or each
    /// drive's summed (per-drive links).
    pub pos: f64,
    /// `int P- dt` of the same (a positive number): the regenerated energy.
    pub neg: f64,
    /// `int P_after+ dt`, `int P_after- dt` of the power after the policy (per-drive links
    /// with a lossy supply only).
    pub after_pos: f64,
    pub after_neg: f64,
    pub copper: f64,
    /// Motor friction plus gear loss.
    pub friction: f64,
    pub gear: f64,
    pub mech: f64,
    pub rotor: f64,
    pub joint_friction: f64,
    pub inverter: f64,
    /// `int sum_i |P_i| dt`, the scale of the tolerance.
    pub abs: f64,
    /// `int |v_tcp| dt`.
    pub tcp: f64,
}

impl Acc {
    pub fn add(&mut self, o: &Acc) {
        self.pos += o.pos;
        self.neg += o.neg;
        self.after_pos += o.after_pos;
        self.after_neg += o.after_neg;
        self.copper += o.copper;
        self.friction += o.friction;
        self.gear += o.gear;
        self.mech += o.mech;
        self.rotor += o.rotor;
        self.joint_friction += o.joint_friction;
        self.inverter += o.inverter;
        self.abs += o.abs;
        self.tcp += o.tcp;
    }
}

/// One joint's integrals over one piece.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct JointAcc {
    /// `int P_i dt`.
    pub energy: f64,
    pub copper: f64,
    /// Motor friction plus gear loss.
    pub friction: f64,
    pub gear: f64,
    pub mech: f64,
    pub joint_friction: f64,
    pub inverter: f64,
}

impl JointAcc {
    #[inline]
    fn add_point(&mut self, w: f64, d: &DrivePoint) {
        self.energy += w * d.power_w;
        self.copper += w * d.copper_w;
        self.friction += w * (d.friction_w + d.gear_w);
        self.gear += w * d.gear_w;
        self.mech += w * d.mechanical_w;
        self.joint_friction += w * d.joint_friction_w;
        self.inverter += w * d.inverter_w;
    }
}

/// The integrals of one piece `[a, b]` of trajectory piece `piece`, with its error estimate.
pub(super) struct PieceResult {
    pub piece: Piece,
    pub a: f64,
    pub b: f64,
    pub depth: u32,
    pub acc: Acc,
    pub err: f64,
    /// Index of this piece's first joint in [`Workspace::joint_acc`] (`n` entries).
    pub joint: usize,
}

/// Peaks of one drive over the samples seen so far.
#[derive(Clone, Copy, Default)]
pub(super) struct Peak {
    pub current: f64,
    pub voltage: f64,
    pub torque: f64,
}

/// The samples of one piece at `[a, nodes.., b]`: kink detection and peaks use them.
#[derive(Default)]
struct Samples {
    t: Vec<f64>,
    /// Joint torques, sample-major: `tau[s * n + j]` (interpolated at the ends).
    tau: Vec<f64>,
    /// Total bus power per sample.
    power: Vec<f64>,
    /// Power after the regeneration policy per sample (when [`Config::split_after_policy`]).
    after: Vec<f64>,
    /// Joint speeds, sample-major.
    qd: Vec<f64>,
    /// Drive points, sample-major.
    points: Vec<DrivePoint>,
    /// The drive points the peaks take at the two ends, `peak_ends[e * n + j]` (`e` = 0 at
    /// `a`, 1 at `b`): `points` there, except for a joint at rest at that end (see
    /// [`Workspace::sample`]).
    peak_ends: Vec<DrivePoint>,
}

/// The largest value of the parabola through three samples, when its vertex lies between the
/// outer two; otherwise the middle value.
pub(super) fn parabolic_peak(t0: f64, f0: f64, t1: f64, f1: f64, t2: f64, f2: f64) -> f64 {
    let d1 = (f1 - f0) / (t1 - t0);
    let d2 = (f2 - f1) / (t2 - t1);
    let c = (d2 - d1) / (t2 - t0);
    if c >= 0.0 {
        return f1;
    }
    let b = d1 - c * (t0 + t1);
    let tv = -b / (2.0 * c);
    if tv <= t0 || tv >= t2 {
        return f1;
    }
    let v = f1 + (tv - t1) * (d1 + c * (tv - t0));
    if v.is_finite() { v.max(f1) } else { f1 }
}

/// The scratch buffers of an evaluator, reused across pieces and evaluations so that a sweep
/// allocates little.
pub(super) struct Workspace {
    fac: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    /// Torques at the nodes, joint-major: `node_tau[j * m + k]`.
    node_tau: Vec<f64>,
    /// The same, node-major: `node_tau_km[k * n + j]` (the samples' layout).
    node_tau_km: Vec<f64>,
    /// Joint speeds and accelerations at the nodes, node-major: `node_qd[k * n + j]` (the
    /// samples reuse them instead of evaluating the trajectory again).
    node_qd: Vec<f64>,
    node_qdd: Vec<f64>,
    node_speed: Vec<f64>,
    /// One drive's power at the nodes (for its error estimate).
    node_power: Vec<f64>,
    samples: Samples,
    /// Per joint, the direction of motion inside the current piece (its speed at the middle
    /// node), for the one-sided Coulomb friction at a piece end at rest.
    dir: Vec<f64>,
    /// Per joint, the largest `|dP/dtau|` over the samples.
    sens: Vec<f64>,
    /// Per joint, the sign of the speed just inside the piece at the end being sampled.
    inward: Vec<f64>,
    roots: Vec<f64>,
    cuts: Vec<f64>,
    /// The pieces of the current evaluation.
    pub results: Vec<PieceResult>,
    /// Per-joint integrals of every piece in `results`.
    pub joint_acc: Vec<JointAcc>,
    pub peaks: Vec<Peak>,
    pub tcp_max: f64,
    /// Inverse-dynamics evaluations spent.
    pub evaluations: usize,
}

impl Workspace {
    pub fn new(cfg: &Config) -> Workspace {
        let (n, m) = (cfg.n, cfg.gl.len());
        Workspace {
            fac: vec![0.0; m],
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            node_tau: vec![0.0; n * m],
            node_tau_km: vec![0.0; n * m],
            node_qd: vec![0.0; n * m],
            node_qdd: vec![0.0; n * m],
            node_speed: vec![0.0; m],
            node_power: vec![0.0; m],
            samples: Samples {
                t: Vec::with_capacity(m + 2),
                tau: Vec::with_capacity((m + 2) * n),
                power: Vec::with_capacity(m + 2),
                after: Vec::with_capacity(m + 2),
                qd: Vec::with_capacity((m + 2) * n),
                points: Vec::with_capacity((m + 2) * n),
                peak_ends: Vec::with_capacity(2 * n),
            },
            dir: vec![0.0; n],
            sens: Vec::with_capacity(n),
            inward: vec![0.0; n],
            roots: Vec::new(),
            cuts: Vec::new(),
            results: Vec::new(),
            joint_acc: Vec::new(),
            peaks: vec![Peak::default(); n],
            tcp_max: 0.0,
            evaluations: 0,
        }
    }

    /// Forgets the previous evaluation (keeps the buffers).
    pub fn reset(&mut self) {
        self.evaluations = 0;
        self.tcp_max = 0.0;
        self.peaks.iter_mut().for_each(|p| *p = Peak::default());
        self.joint_acc.clear();
    }

    /// Integrates piece `p` over `[a, b]` (a sub-interval of it): the dynamics at the rule's
    /// nodes, the samples, peaks and kinks, then the integrals (module docs of
    /// [`crate::energy`]).
    #[allow(clippy::too_many_arguments)]
    pub fn piece<M: RobotDynamics + ?Sized>(
        &mut self,
        cfg: &Config,
        model: &M,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
        depth: u32,
    ) -> Result<PieceResult, EnergyError> {
        let h = 0.5 * (b - a);
        self.node_dynamics(cfg, model, traj, p, a, b)?;
        self.sample(cfg, traj, p, a, b);
        let err_interp = self.interpolation_error(cfg, h);
        self.record_peaks(cfg);
        let mut acc = Acc::default();
        if cfg.opts.tcp_speed {
            self.tcp(cfg, a, b, &mut acc);
        }
        let torque_kinks = self.find_kinks(cfg, traj, p, a, b);
        let joint = self.joint_acc.len();
        self.joint_acc.resize(joint + cfg.n, JointAcc::default());
        // Per-drive links: the policy's kinks are each drive's, so every part is split.
        let split = torque_kinks || (cfg.dc_link == DcLink::PerDrive && !self.roots.is_empty());
        let mut err = if split {
            self.integrate_split(cfg, traj, p, a, b, &mut acc, joint);
            err_interp
        } else {
            self.integrate_nodes(cfg, traj, p, a, b, &mut acc, joint, err_interp)
        };
        if cfg.supply_efficiency != 1.0 {
            // The supply scales the link power by at most 1 / eta_s.
            err /= cfg.supply_efficiency;
        }
        Ok(PieceResult {
            piece: *p,
            a,
            b,
            depth,
            acc,
            err,
            joint,
        })
    }

    /// The arm's inverse dynamics (and the TCP speed, from the same fused call) at the rule's
    /// nodes on `[a, b]`.
    fn node_dynamics<M: RobotDynamics + ?Sized>(
        &mut self,
        cfg: &Config,
        model: &M,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
    ) -> Result<(), EnergyError> {
        let (n, m) = (cfg.n, cfg.gl.len());
        for k in 0..m {
            let t = cfg.gl.map(a, b, k);
            // Straight into the node-major buffers the samples read.
            let qd = &mut self.node_qd[k * n..(k + 1) * n];
            let qdd = &mut self.node_qdd[k * n..(k + 1) * n];
            let tau = &mut self.node_tau_km[k * n..(k + 1) * n];
            traj.eval_piece(p, t, &mut self.q, qd, qdd);
            let mut v = [0.0; 3];
            if cfg.opts.tcp_speed {
                model.inverse_dynamics_and_tcp_velocity(
                    &self.q,
                    qd,
                    qdd,
                    &cfg.payload,
                    tau,
                    &mut v,
                )?;
                self.node_speed[k] = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            } else {
                model.inverse_dynamics(&self.q, qd, qdd, &cfg.payload, tau)?;
            }
            self.evaluations += 1;
            for (j, &v) in tau.iter().enumerate() {
                if !v.is_finite() {
                    return Err(EnergyError::NonFinite(format!(
                        "the model's joint torque {} is not finite at t = {t:e} s",
                        j + 1
                    )));
                }
                self.node_tau[j * m + k] = v;
            }
        }
        Ok(())
    }

    /// The samples at `[a, nodes, b]`: torques (interpolated at the ends), drive points, total
    /// power, and each joint's largest `|dP/dtau|`.
    fn sample(&mut self, cfg: &Config, traj: &Trajectory, p: &Piece, a: f64, b: f64) {
        let (n, m) = (cfg.n, cfg.gl.len());
        let ns = m + 2;
        let sm = &mut self.samples;
        sm.t.clear();
        sm.tau.clear();
        sm.points.clear();
        sm.peak_ends.clear();
        sm.power.clear();
        sm.after.clear();
        sm.qd.clear();
        sm.t.push(a);
        for k in 0..m {
            sm.t.push(cfg.gl.map(a, b, k));
        }
        sm.t.push(b);
        let rows = || self.node_tau.chunks_exact(m);
        sm.tau.extend(rows().map(|row| dot(row, &cfg.fac_lo)));
        sm.tau.extend_from_slice(&self.node_tau_km);
        sm.tau.extend(rows().map(|row| dot(row, &cfg.fac_hi)));
        self.sens.clear();
        self.sens.resize(n, 0.0);
        if cfg.any_joint_friction() {
            // The speeds at the middle node.
            self.dir
                .copy_from_slice(&self.node_qd[(m / 2) * n..(m / 2 + 1) * n]);
        }
        let split_after = cfg.split_after_policy();
        for s in 0..ns {
            let mut tot = 0.0;
            if s > 0 && s < ns - 1 {
                // A node: its speeds and accelerations are those of the dynamics call.
                let k = s - 1;
                let qd = &self.node_qd[k * n..(k + 1) * n];
                let qdd = &self.node_qdd[k * n..(k + 1) * n];
                let tau = &sm.tau[s * n..(s + 1) * n];
                let joints = cfg.consts.iter().zip(&mut self.sens);
                for (((c, sens), &tau), (&qd, &qdd)) in joints.zip(tau).zip(qd.iter().zip(qdd)) {
                    let d = c.point(tau, qd, qdd);
                    *sens = sens.max(c.dpower_dtau(&d, qd).abs());
                    tot += d.power_w;
                    sm.points.push(d);
                }
                sm.qd.extend_from_slice(qd);
            } else {
                // The direction each joint moves in just inside the piece, from the nearest node.
                let k_in = if s == 0 { 0 } else { m - 1 };
                for j in 0..n {
                    self.inward[j] = sign(self.node_qd[k_in * n + j]);
                }
                let (qd, qdd) = (&mut self.qd, &mut self.qdd);
                rates(traj, p, sm.t[s], qd, qdd);
                for j in 0..n {
                    let c = &cfg.consts[j];
                    let d = c.point_moving(sm.tau[s * n + j], qd[j], qdd[j], self.dir[j]);
                    self.sens[j] = self.sens[j].max(c.dpower_dtau(&d, qd[j]).abs());
                    tot += d.power_w;
                    let inward = self.inward[j];
                    sm.peak_ends
                        .push(if inward != 0.0 && qd[j] * inward <= 0.0 {
                            // A joint at rest at a piece end (the start and the end of a
                            // rest-to-rest motion, where the acceleration jumps; its speed there is
                            // zero or a rounding error of either sign) has its peak taken as the
                            // limit from inside the piece: already moving the way the piece moves
                            // it, so with the gear mode and the Coulomb friction of the motion, not
                            // those of a joint at rest (whose motoring branch, with this piece's
                            // acceleration, no instant of the motion has).
                            c.point_moving(
                                sm.tau[s * n + j],
                                inward * f64::MIN_POSITIVE,
                                qdd[j],
                                inward,
                            )
                        } else {
                            d
                        });
                    sm.points.push(d);
                }
                sm.qd.extend_from_slice(qd);
            }
            sm.power.push(tot);
            if split_after {
                let pts = &sm.points[s * n..(s + 1) * n];
                sm.after.push(after_policy(cfg, pts));
            }
        }
    }

    /// The interpolant's error propagated to the power: what integrating the interpolant
    /// between kinks may cost (used when there are kinks).
    fn interpolation_error(&self, cfg: &Config, h: f64) -> f64 {
        let m = cfg.gl.len();
        let mut err = 0.0;
        for (j, sj) in self.sens.iter().enumerate() {
            err += 2.0
                * h
                * sj
                * cfg
                    .gl
                    .interpolation_error(&self.node_tau[j * m..(j + 1) * m]);
        }
        err
    }

    /// Peak current, voltage and torque of each drive over the samples, refined by a parabola
    /// through the neighbouring samples.
    fn record_peaks(&mut self, cfg: &Config) {
        let n = cfg.n;
        let sm = &self.samples;
        let ns = sm.t.len();
        for j in 0..n {
            if !cfg.consts[j].driven {
                continue;
            }
            let point = |s: usize| -> &DrivePoint {
                if s == 0 {
                    &sm.peak_ends[j]
                } else if s == ns - 1 {
                    &sm.peak_ends[n + j]
                } else {
                    &sm.points[s * n + j]
                }
            };
            let get = |s: usize| -> [f64; 3] {
                let d = point(s);
                [
                    d.i_q.abs(),
                    (d.u_d * d.u_d + d.u_q * d.u_q).sqrt(),
                    d.tau_e.abs(),
                ]
            };
            // The three quantities' largest samples in one pass (the first of equal ones).
            let mut v = get(0);
            let mut best = [0usize; 3];
            for s in 1..ns {
                let x = get(s);
                for w in 0..3 {
                    if x[w] > v[w] {
                        best[w] = s;
                        v[w] = x[w];
                    }
                }
            }
            let pk = &mut self.peaks[j];
            for (w, slot) in [&mut pk.current, &mut pk.voltage, &mut pk.torque]
                .into_iter()
                .enumerate()
            {
                let (b, mut vw) = (best[w], v[w]);
                if b > 0 && b < ns - 1 {
                    vw = parabolic_peak(
                        sm.t[b - 1],
                        get(b - 1)[w],
                        sm.t[b],
                        vw,
                        sm.t[b + 1],
                        get(b + 1)[w],
                    );
                }
                *slot = slot.max(vw);
            }
        }
    }

    /// The TCP speed's integral and peak over `[a, b]` from its node values.
    fn tcp(&mut self, cfg: &Config, a: f64, b: f64, acc: &mut Acc) {
        let m = cfg.gl.len();
        let t = &self.samples.t;
        acc.tcp = cfg.gl.integrate(a, b, &self.node_speed);
        for k in 0..m {
            let mut v = self.node_speed[k];
            if k > 0 && k + 1 < m {
                v = parabolic_peak(
                    t[k],
                    self.node_speed[k - 1],
                    t[k + 1],
                    v,
                    t[k + 2],
                    self.node_speed[k + 1],
                );
            }
            self.tcp_max = self.tcp_max.max(v);
        }
    }

    /// The kinks inside `[a, b]` into `self.roots`, found where the samples change sign.
    /// Torque kinks, which break the smoothness of every part: the gear torque `tau_j` of a
    /// lossy gear, the joint speed where Coulomb friction or a gear switches direction, and
    /// `tau_e` of a drive with an inverter (`|i_q|`). Power kinks, under every policy
    /// (`regenerated_j` is reported for all of them): the shared link's power, or each drive's
    /// and (with a lossy supply) the summed power after the policy on per-drive links.
    /// Returns whether there is a torque kink.
    fn find_kinks(&mut self, cfg: &Config, traj: &Trajectory, p: &Piece, a: f64, b: f64) -> bool {
        let n = cfg.n;
        let ns = self.samples.t.len();
        self.roots.clear();
        for j in 0..n {
            let c = &cfg.consts[j];
            if c.lossy_gear() {
                self.sign_changes(
                    a,
                    b,
                    |sm, s| {
                        let d = &sm.points[s * n + j];
                        if c.has_joint_friction() {
                            d.tau + d.tau_f
                        } else {
                            sm.tau[s * n + j]
                        }
                    },
                    |ws, t| ws.gear_torque(cfg, traj, p, a, b, t, j),
                );
            }
            if c.kink_at_rest() {
                // Between the nodes only: at a piece end at rest the speed is zero up to
                // rounding, and its sign there means nothing.
                self.sign_changes(
                    a,
                    b,
                    |sm, s| {
                        if s == 0 || s == ns - 1 {
                            0.0
                        } else {
                            sm.qd[s * n + j]
                        }
                    },
                    |_, t| joint_rates(traj, p, t, j).0,
                );
            }
            if c.has_inverter() {
                self.sign_changes(
                    a,
                    b,
                    |sm, s| sm.points[s * n + j].tau_e,
                    |ws, t| ws.drive_point(cfg, traj, p, a, b, t, j).tau_e,
                );
            }
        }
        let torque_kinks = !self.roots.is_empty();
        match cfg.dc_link {
            DcLink::Shared => {
                self.sign_changes(
                    a,
                    b,
                    |sm, s| sm.power[s],
                    |ws, t| {
                        ws.interp_tau(cfg, a, b, t);
                        ws.total_power(cfg, traj, p, t)
                    },
                );
            }
            DcLink::PerDrive => {
                for j in 0..n {
                    self.sign_changes(
                        a,
                        b,
                        |sm, s| sm.points[s * n + j].power_w,
                        |ws, t| ws.drive_point(cfg, traj, p, a, b, t, j).power_w,
                    );
                }
                if cfg.split_after_policy() {
                    self.sign_changes(
                        a,
                        b,
                        |sm, s| sm.after[s],
                        |ws, t| {
                            ws.interp_tau(cfg, a, b, t);
                            ws.after_policy_at(cfg, traj, p, t)
                        },
                    );
                }
            }
        }
        torque_kinks
    }

    /// Pushes onto `self.roots` a root of `f` between every two neighbouring samples where
    /// `sample` changes sign (neither being zero).
    fn sign_changes(
        &mut self,
        a: f64,
        b: f64,
        sample: impl Fn(&Samples, usize) -> f64,
        mut f: impl FnMut(&mut Workspace, f64) -> f64,
    ) {
        // A root off by d moves the split integral by O(d^2): 1e-11 is plenty.
        let tol = 1e-11 * (b - a);
        let ns = self.samples.t.len();
        // Each sample once: no root search writes what a scan reads (`after_policy_at` uses
        // slot 0 of `points` as scratch, and only in the last scan, which reads `after`).
        let mut f0 = sample(&self.samples, 0);
        for s in 0..ns - 1 {
            let f1 = sample(&self.samples, s + 1);
            if (f0 < 0.0) != (f1 < 0.0) && f0 != 0.0 && f1 != 0.0 {
                let (t0, t1) = (self.samples.t[s], self.samples.t[s + 1]);
                let r = find_root(|t| f(self, t), t0, t1, f0, f1, tol);
                self.roots.push(r);
            }
            f0 = f1;
        }
    }

    /// The torque joint `j`'s gear carries at `t`: the interpolated rigid-body torque plus the
    /// joint friction.
    #[allow(clippy::too_many_arguments)]
    fn gear_torque(
        &mut self,
        cfg: &Config,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
        t: f64,
        j: usize,
    ) -> f64 {
        // Only joint `j`'s torque decides this root: one row of the interpolant.
        let v = self.interp_one(cfg, a, b, t, j);
        let c = &cfg.consts[j];
        if c.has_joint_friction() {
            v + c.joint_friction.torque(joint_rates(traj, p, t, j).0)
        } else {
            v
        }
    }

    /// Joint `j`'s drive at `t` from its row of the interpolant of the piece `[a, b]` (a root
    /// of one drive's quantity needs only that joint).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn drive_point(
        &mut self,
        cfg: &Config,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
        t: f64,
        j: usize,
    ) -> DrivePoint {
        let tau = self.interp_one(cfg, a, b, t, j);
        let (qd, qdd) = joint_rates(traj, p, t, j);
        cfg.consts[j].point(tau, qd, qdd)
    }

    /// The joint speeds and accelerations at `t` of piece `p` into `self.qd`, `self.qdd`.
    #[inline]
    fn rates(&mut self, traj: &Trajectory, p: &Piece, t: f64) {
        rates(traj, p, t, &mut self.qd, &mut self.qdd);
    }

    /// The power after the regeneration policy at `t` from the interpolated torques.
    fn after_policy_at(&mut self, cfg: &Config, traj: &Trajectory, p: &Piece, t: f64) -> f64 {
        self.rates(traj, p, t);
        let n = cfg.n;
        for j in 0..n {
            self.samples.points[j] = cfg.consts[j].point(self.tau[j], self.qd[j], self.qdd[j]);
        }
        after_policy(cfg, &self.samples.points[..n])
    }

    /// A piece whose only kinks are sign changes of the total power: every part from the rule
    /// on the node values, its error from the decay of each drive's power's Legendre
    /// coefficients; then the negative stretches of the total power on the interpolant.
    /// Returns the error estimate.
    #[allow(clippy::too_many_arguments)]
    fn integrate_nodes(
        &mut self,
        cfg: &Config,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
        acc: &mut Acc,
        joint: usize,
        err_interp: f64,
    ) -> f64 {
        let (n, m) = (cfg.n, cfg.gl.len());
        let h = 0.5 * (b - a);
        let mut e = 0.0;
        for j in 0..n {
            for k in 0..m {
                self.node_power[k] = self.samples.points[(k + 1) * n + j].power_w;
            }
            e += cfg.gl.error_estimate(a, b, &self.node_power);
        }
        let mut e_neg = 0.0;
        if self.roots.is_empty() {
            for k in 0..m {
                let w = h * cfg.gl.weights()[k];
                self.accumulate(cfg, acc, joint, k + 1, w);
            }
        } else {
            // Net power into `pos` from the nodes, then the negative stretches integrated on
            // the interpolant and added to both parts (int P+ = int P + int P-).
            for k in 0..m {
                let w = h * cfg.gl.weights()[k];
                self.accumulate_net(cfg, acc, joint, k + 1, w);
            }
            self.roots.sort_by(f64::total_cmp);
            let mut c0 = a;
            for i in 0..=self.roots.len() {
                let c1 = if i < self.roots.len() {
                    self.roots[i].clamp(c0, b)
                } else {
                    b
                };
                if c1 > c0 {
                    let mid = 0.5 * (c0 + c1);
                    self.interp_tau(cfg, a, b, mid);
                    if self.total_power(cfg, traj, p, mid) < 0.0 {
                        let hh = 0.5 * (c1 - c0);
                        let mut neg = 0.0;
                        for k in 0..m {
                            let t = cfg.gl.map(c0, c1, k);
                            self.interp_tau(cfg, a, b, t);
                            neg -= hh * cfg.gl.weights()[k] * self.total_power(cfg, traj, p, t);
                        }
                        acc.neg += neg;
                        acc.pos += neg;
                        e_neg += err_interp * (c1 - c0) / (b - a);
                    }
                }
                c0 = c1;
            }
        }
        e + e_neg
    }

    /// A piece with torque kinks: split at every kink, each part integrated with the rule
    /// applied to the torques' interpolant.
    #[allow(clippy::too_many_arguments)]
    fn integrate_split(
        &mut self,
        cfg: &Config,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
        acc: &mut Acc,
        joint: usize,
    ) {
        let (n, m) = (cfg.n, cfg.gl.len());
        self.roots.sort_by(f64::total_cmp);
        let mut cuts = std::mem::take(&mut self.cuts);
        cuts.clear();
        cuts.push(a);
        for &r in &self.roots {
            if r > *cuts.last().unwrap() && r < b {
                cuts.push(r);
            }
        }
        cuts.push(b);
        for w2 in cuts.windows(2) {
            let (c0, c1) = (w2[0], w2[1]);
            if c1 <= c0 {
                continue;
            }
            let hh = 0.5 * (c1 - c0);
            for k in 0..m {
                let t = cfg.gl.map(c0, c1, k);
                self.interp_tau(cfg, a, b, t);
                self.rates(traj, p, t);
                // The drive points go straight into the sums (not through memory).
                let (tau, qd, qdd) = (&self.tau, &self.qd, &self.qdd);
                accumulate_points(
                    cfg,
                    acc,
                    &mut self.joint_acc[joint..joint + n],
                    hh * cfg.gl.weights()[k],
                    cfg.consts
                        .iter()
                        .zip(tau)
                        .zip(qd)
                        .zip(qdd)
                        .map(|(((c, &tau), &qd), &qdd)| c.point(tau, qd, qdd)),
                );
            }
        }
        self.cuts = cuts;
    }

    /// The torques of the interpolant at `t` of the piece `[a, b]` into `self.tau`.
    #[inline]
    fn interp_tau(&mut self, cfg: &Config, a: f64, b: f64, t: f64) {
        let x = ((2.0 * t - a - b) / (b - a)).clamp(-1.0, 1.0);
        cfg.gl.interpolation_factors(x, &mut self.fac);
        let rows = self.node_tau.chunks_exact(cfg.gl.len());
        for (tau, row) in self.tau.iter_mut().zip(rows) {
            *tau = dot(row, &self.fac);
        }
    }

    /// Joint `j`'s torque of the interpolant at `t` of the piece `[a, b]`.
    #[inline]
    fn interp_one(&mut self, cfg: &Config, a: f64, b: f64, t: f64, j: usize) -> f64 {
        let x = ((2.0 * t - a - b) / (b - a)).clamp(-1.0, 1.0);
        cfg.gl.interpolation_factors(x, &mut self.fac);
        let m = cfg.gl.len();
        dot(&self.node_tau[j * m..(j + 1) * m], &self.fac)
    }

    /// Total power at `t` from the interpolated torques (`self.tau` must hold them).
    #[inline]
    fn total_power(&mut self, cfg: &Config, traj: &Trajectory, p: &Piece, t: f64) -> f64 {
        self.rates(traj, p, t);
        let mut s = 0.0;
        for j in 0..cfg.n {
            s += cfg.consts[j]
                .point(self.tau[j], self.qd[j], self.qdd[j])
                .power_w;
        }
        s
    }

    /// Like [`Self::accumulate`], but puts the net power into `pos` whatever its sign.
    #[inline]
    fn accumulate_net(&mut self, cfg: &Config, acc: &mut Acc, joint: usize, s: usize, w: f64) {
        let neg = acc.neg;
        let pos = acc.pos;
        self.accumulate(cfg, acc, joint, s, w);
        acc.pos = pos + (acc.pos - pos) - (acc.neg - neg);
        acc.neg = neg;
    }

    /// Adds the drive points of sample `s` with weight `w`.
    #[inline]
    fn accumulate(&mut self, cfg: &Config, acc: &mut Acc, joint: usize, s: usize, w: f64) {
        let n = cfg.n;
        let pts = &self.samples.points[s * n..(s + 1) * n];
        accumulate_points(
            cfg,
            acc,
            &mut self.joint_acc[joint..joint + n],
            w,
            pts.iter().copied(),
        );
    }
}

/// Adds the drive points `points` (one per joint) of one instant with weight `w` to `acc` and
/// to the joints' sums `joint_acc`.
#[inline(always)]
fn accumulate_points(
    cfg: &Config,
    acc: &mut Acc,
    joint_acc: &mut [JointAcc],
    w: f64,
    points: impl Iterator<Item = DrivePoint>,
) {
    let mut tot = 0.0;
    let (mut pd_pos, mut pd_neg) = (0.0, 0.0);
    for (ja, d) in joint_acc.iter_mut().zip(points) {
        let d = &d;
        tot += d.power_w;
        if d.power_w >= 0.0 {
            pd_pos += d.power_w;
        } else {
            pd_neg -= d.power_w;
        }
        acc.copper += w * d.copper_w;
        acc.friction += w * (d.friction_w + d.gear_w);
        acc.gear += w * d.gear_w;
        acc.mech += w * d.mechanical_w;
        acc.rotor += w * d.rotor_w;
        acc.joint_friction += w * d.joint_friction_w;
        acc.inverter += w * d.inverter_w;
        acc.abs += w * d.power_w.abs();
        ja.add_point(w, d);
    }
    match cfg.dc_link {
        DcLink::Shared => {
            if tot >= 0.0 {
                acc.pos += w * tot;
            } else {
                acc.neg -= w * tot;
            }
        }
        DcLink::PerDrive => {
            acc.pos += w * pd_pos;
            acc.neg += w * pd_neg;
            if cfg.split_after_policy() {
                let after = pd_pos - cfg.eta_regen * pd_neg;
                if after >= 0.0 {
                    acc.after_pos += w * after;
                } else {
                    acc.after_neg -= w * after;
                }
            }
        }
    }
}

/// The power after the regeneration policy from the drives' powers `pts` at one instant:
/// `P+ - eta_regen P-` of the shared link's power, or summed over the drives' own links.
fn after_policy(cfg: &Config, pts: &[DrivePoint]) -> f64 {
    let eta = cfg.eta_regen;
    match cfg.dc_link {
        DcLink::Shared => {
            let tot: f64 = pts.iter().map(|d| d.power_w).sum();
            if tot >= 0.0 { tot } else { eta * tot }
        }
        DcLink::PerDrive => pts
            .iter()
            .map(|d| {
                if d.power_w >= 0.0 {
                    d.power_w
                } else {
                    eta * d.power_w
                }
            })
            .sum(),
    }
}

/// `sign(x)` with `sign(0) = 0`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Joint `j`'s speed and acceleration at `t` of piece `p`, as [`Trajectory::eval_piece`] gives
/// them.
#[inline]
fn joint_rates(traj: &Trajectory, p: &Piece, t: f64, j: usize) -> (f64, f64) {
    let (_, sd, sdd) = traj.norm_piece(p, t);
    let d = traj.segments()[p.segment].dq[j];
    (d * sd, d * sdd)
}

/// The joint speeds and accelerations at `t` of piece `p`, as [`Trajectory::eval_piece`] gives
/// them (the drive model does not need the joint values).
#[inline]
fn rates(traj: &Trajectory, p: &Piece, t: f64, qd: &mut [f64], qdd: &mut [f64]) {
    let (_, sd, sdd) = traj.norm_piece(p, t);
    let dq = &traj.segments()[p.segment].dq;
    for ((v, a), &d) in qd.iter_mut().zip(qdd.iter_mut()).zip(dq) {
        *v = d * sd;
        *a = d * sdd;
    }
}
