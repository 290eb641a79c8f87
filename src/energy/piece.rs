//! The integral of one trajectory piece (the energy module's quadrature): what an evaluator
//! holds fixed ([`Config`]), the scratch buffers it reuses across pieces and evaluations
//! ([`Workspace`]), the samples of a piece, its kinks and its integrals.

use super::{EnergyError, EnergyOptions};
use crate::drive::{DriveConsts, DriveLimits, DrivePoint};
use crate::quadrature::{GaussLegendre, find_root};
use crate::trajectory::{Piece, Trajectory};
use robot_core::{Payload, RobotDynamics};

/// What an evaluator holds fixed: the drives, limits, options and the quadrature rule.
pub(super) struct Config {
    pub n: usize,
    pub consts: Vec<DriveConsts>,
    pub limits: Vec<DriveLimits>,
    pub aux_power: f64,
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
        Config {
            n,
            consts: (0..n)
                .map(|i| DriveConsts::new(model.drive(i).as_ref()))
                .collect(),
            limits: (0..n).map(|i| DriveLimits::of(model, i)).collect(),
            aux_power: model.cabinet().auxiliary_power,
            payload: opts.payload.unwrap_or_else(|| model.default_payload()),
            opts,
            gl,
            fac_lo,
            fac_hi,
        }
    }
}

/// Integrals over one piece (or over the whole motion).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Acc {
    /// `int P+ dt` of the total bus power.
    pub pos: f64,
    /// `int P- dt` of the total bus power (a positive number).
    pub neg: f64,
    pub copper: f64,
    /// Motor friction plus gear loss.
    pub friction: f64,
    pub gear: f64,
    pub mech: f64,
    pub rotor: f64,
    /// `int sum_i |P_i| dt`, the scale of the tolerance.
    pub abs: f64,
    /// `int |v_tcp| dt`.
    pub tcp: f64,
}

impl Acc {
    pub fn add(&mut self, o: &Acc) {
        self.pos += o.pos;
        self.neg += o.neg;
        self.copper += o.copper;
        self.friction += o.friction;
        self.gear += o.gear;
        self.mech += o.mech;
        self.rotor += o.rotor;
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
}

impl JointAcc {
    #[inline]
    fn add_point(&mut self, w: f64, d: &DrivePoint) {
        self.energy += w * d.power_w;
        self.copper += w * d.copper_w;
        self.friction += w * (d.friction_w + d.gear_w);
        self.gear += w * d.gear_w;
        self.mech += w * d.mechanical_w;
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
    /// Drive points, sample-major.
    points: Vec<DrivePoint>,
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
    node_speed: Vec<f64>,
    /// One drive's power at the nodes (for its error estimate).
    node_power: Vec<f64>,
    samples: Samples,
    /// Per joint, the largest `|dP/dtau|` over the samples.
    sens: Vec<f64>,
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
            node_speed: vec![0.0; m],
            node_power: vec![0.0; m],
            samples: Samples {
                t: Vec::with_capacity(m + 2),
                tau: Vec::with_capacity((m + 2) * n),
                power: Vec::with_capacity(m + 2),
                points: Vec::with_capacity((m + 2) * n),
            },
            sens: Vec::with_capacity(n),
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
        let err = if torque_kinks {
            self.integrate_split(cfg, traj, p, a, b, &mut acc, joint);
            err_interp
        } else {
            self.integrate_nodes(cfg, traj, p, a, b, &mut acc, joint, err_interp)
        };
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

    /// The arm's inverse dynamics (and the TCP speed) at the rule's nodes on `[a, b]`.
    fn node_dynamics<M: RobotDynamics + ?Sized>(
        &mut self,
        cfg: &Config,
        model: &M,
        traj: &Trajectory,
        p: &Piece,
        a: f64,
        b: f64,
    ) -> Result<(), EnergyError> {
        let m = cfg.gl.len();
        for k in 0..m {
            let t = cfg.gl.map(a, b, k);
            traj.eval_piece(p, t, &mut self.q, &mut self.qd, &mut self.qdd);
            model.inverse_dynamics(&self.q, &self.qd, &self.qdd, &cfg.payload, &mut self.tau)?;
            self.evaluations += 1;
            for (j, &v) in self.tau.iter().enumerate() {
                if !v.is_finite() {
                    return Err(EnergyError::NonFinite(format!(
                        "the model's joint torque {} is not finite at t = {t:e} s",
                        j + 1
                    )));
                }
                self.node_tau[j * m + k] = v;
            }
            if cfg.opts.tcp_speed {
                let mut v = [0.0; 3];
                model.tcp_velocity(&self.q, &self.qd, &mut v)?;
                self.node_speed[k] = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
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
        sm.power.clear();
        sm.t.push(a);
        for k in 0..m {
            sm.t.push(cfg.gl.map(a, b, k));
        }
        sm.t.push(b);
        for s in 0..ns {
            for j in 0..n {
                let row = &self.node_tau[j * m..(j + 1) * m];
                let v = if s == 0 {
                    row.iter().zip(&cfg.fac_lo).map(|(x, y)| x * y).sum()
                } else if s == ns - 1 {
                    row.iter().zip(&cfg.fac_hi).map(|(x, y)| x * y).sum()
                } else {
                    row[s - 1]
                };
                sm.tau.push(v);
            }
        }
        self.sens.clear();
        self.sens.resize(n, 0.0);
        for s in 0..ns {
            let t = sm.t[s];
            traj.eval_piece(p, t, &mut self.q, &mut self.qd, &mut self.qdd);
            let mut tot = 0.0;
            for j in 0..n {
                let c = &cfg.consts[j];
                let d = c.point(sm.tau[s * n + j], self.qd[j], self.qdd[j]);
                self.sens[j] = self.sens[j].max(c.dpower_dtau(&d, self.qd[j]).abs());
                tot += d.power_w;
                sm.points.push(d);
            }
            sm.power.push(tot);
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
            let pk = &mut self.peaks[j];
            for (w, slot) in [&mut pk.current, &mut pk.voltage, &mut pk.torque]
                .into_iter()
                .enumerate()
            {
                let get = |s: usize| -> f64 {
                    let d = &sm.points[s * n + j];
                    match w {
                        0 => d.i_q.abs(),
                        1 => (d.u_d * d.u_d + d.u_q * d.u_q).sqrt(),
                        _ => d.tau_e.abs(),
                    }
                };
                let (mut best, mut v) = (0usize, get(0));
                for s in 1..ns {
                    let x = get(s);
                    if x > v {
                        best = s;
                        v = x;
                    }
                }
                if best > 0 && best < ns - 1 {
                    v = parabolic_peak(
                        sm.t[best - 1],
                        get(best - 1),
                        sm.t[best],
                        v,
                        sm.t[best + 1],
                        get(best + 1),
                    );
                }
                *slot = slot.max(v);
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

    /// The kinks inside `[a, b]` into `self.roots`: sign changes of lossy-gear joint torques,
    /// and of the total power (always: `regenerated_j` is reported under every policy).
    /// Returns whether there is a torque kink (which breaks the smoothness of every part).
    fn find_kinks(&mut self, cfg: &Config, traj: &Trajectory, p: &Piece, a: f64, b: f64) -> bool {
        let n = cfg.n;
        let ns = self.samples.t.len();
        // A root off by d moves the split integral by O(d^2): 1e-11 is plenty.
        let tol = 1e-11 * (b - a);
        self.roots.clear();
        for j in 0..n {
            if !cfg.consts[j].lossy_gear() {
                continue;
            }
            for s in 0..ns - 1 {
                let sm = &self.samples;
                let (f0, f1) = (sm.tau[s * n + j], sm.tau[(s + 1) * n + j]);
                if (f0 < 0.0) != (f1 < 0.0) && f0 != 0.0 && f1 != 0.0 {
                    let (t0, t1) = (sm.t[s], sm.t[s + 1]);
                    // Only joint `j`'s torque decides this root: one row of the interpolant.
                    let r = find_root(|t| self.interp_one(cfg, a, b, t, j), t0, t1, f0, f1, tol);
                    self.roots.push(r);
                }
            }
        }
        let torque_kinks = !self.roots.is_empty();
        for s in 0..ns - 1 {
            let sm = &self.samples;
            let (f0, f1) = (sm.power[s], sm.power[s + 1]);
            if (f0 < 0.0) != (f1 < 0.0) && f0 != 0.0 && f1 != 0.0 {
                let (t0, t1) = (sm.t[s], sm.t[s + 1]);
                let r = find_root(
                    |t| {
                        self.interp_tau(cfg, a, b, t);
                        self.total_power(cfg, traj, p, t)
                    },
                    t0,
                    t1,
                    f0,
                    f1,
                    tol,
                );
                self.roots.push(r);
            }
        }
        torque_kinks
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
                traj.eval_piece(p, t, &mut self.q, &mut self.qd, &mut self.qdd);
                // Sample slot 0 holds this point.
                for j in 0..n {
                    self.samples.points[j] =
                        cfg.consts[j].point(self.tau[j], self.qd[j], self.qdd[j]);
                }
                self.accumulate(cfg, acc, joint, 0, hh * cfg.gl.weights()[k]);
            }
        }
        self.cuts = cuts;
    }

    /// The torques of the interpolant at `t` of the piece `[a, b]` into `self.tau`.
    #[inline]
    fn interp_tau(&mut self, cfg: &Config, a: f64, b: f64, t: f64) {
        let x = ((2.0 * t - a - b) / (b - a)).clamp(-1.0, 1.0);
        cfg.gl.interpolation_factors(x, &mut self.fac);
        let m = cfg.gl.len();
        for j in 0..cfg.n {
            let row = &self.node_tau[j * m..(j + 1) * m];
            self.tau[j] = row.iter().zip(&self.fac).map(|(f, v)| f * v).sum();
        }
    }

    /// Joint `j`'s torque of the interpolant at `t` of the piece `[a, b]`.
    #[inline]
    fn interp_one(&mut self, cfg: &Config, a: f64, b: f64, t: f64, j: usize) -> f64 {
        let x = ((2.0 * t - a - b) / (b - a)).clamp(-1.0, 1.0);
        cfg.gl.interpolation_factors(x, &mut self.fac);
        let m = cfg.gl.len();
        let row = &self.node_tau[j * m..(j + 1) * m];
        row.iter().zip(&self.fac).map(|(f, v)| f * v).sum()
    }

    /// Total power at `t` from the interpolated torques (`self.tau` must hold them).
    #[inline]
    fn total_power(&mut self, cfg: &Config, traj: &Trajectory, p: &Piece, t: f64) -> f64 {
        traj.eval_piece(p, t, &mut self.q, &mut self.qd, &mut self.qdd);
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
        let mut tot = 0.0;
        for j in 0..n {
            let d = &self.samples.points[s * n + j];
            tot += d.power_w;
            acc.copper += w * d.copper_w;
            acc.friction += w * (d.friction_w + d.gear_w);
            acc.gear += w * d.gear_w;
            acc.mech += w * d.mechanical_w;
            acc.rotor += w * d.rotor_w;
            acc.abs += w * d.power_w.abs();
            self.joint_acc[joint + j].add_point(w, d);
        }
        if tot >= 0.0 {
            acc.pos += w * tot;
        } else {
            acc.neg -= w * tot;
        }
    }
}
