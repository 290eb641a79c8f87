//! The paper's drive structure (docs/simulation.md, "The paper's structure"): every PMSM drive
//! a speed-controlled drive as SimPowerSystems builds it, fed from a DC link that a rectifier
//! feeds from the supply, with the energy taken at the supply input.
//!
//! Per drive, sampled and with a computation delay of one sample in each loop:
//! - a speed PI loop at `speed_rate_hz` on the rotor speed, set-point `N qd_ref(t)` (the
//!   reference motion's speed; no position loop and no torque feed-forward), giving
//!   `i_q_ref = tau_cmd / k_t` clamped to the motor's peak current;
//! - d and q current PI loops at `current_rate_hz` (the PWM rate) with the cross terms and the
//!   back-EMF fed forward (vector control), `i_d_ref = 0`; the voltage vector is limited to
//!   `U_link / sqrt(3)` of the drive's link at the sample;
//! - an average-value inverter holding the voltage over the PWM period (zero-order hold).
//!
//! Per DC link (one shared link, or one per drive, after the cabinet's `dc_link`): a capacitor
//! `C`, a rectifier that is a stiff source `U0` (the cabinet's `dc_bus`) behind a resistance
//! `R_s` (a diode bridge passes current into the link only; with the `net` and efficiency
//! policies it is an active front end that feeds back too), and a brake chopper whose duty rises
//! linearly from 0 at `U_off` to 1 at `U_on` into a resistor `R_b` (an average-value chopper).
//! The plant (arm, motor currents, link voltages and the energy accumulators) is integrated by
//! RK4 with the inverter voltages held between current samples.

use robot_core::{Payload, RobotDynamics};

use super::forward::{DriveConstants, JointSide, MAX_DOF, Workspace, forward_dynamics};
use super::plant::{MotorConsts, electrics, joint_powers, rk4};
use super::{
    DriveSummary, Reference, Regen, ReportContext, SimEnergy, SimError, SimResult, Trace,
    build_violations, sim_report,
};
use crate::drive::{DriveConsts, DriveLimits};

/// Settings of the paper-structure simulation; [`PaperConfig::default`] gives the documented
/// defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperConfig {
    /// Sampling rate of the current controllers and PWM rate of the inverters, Hz (default
    /// 10 kHz).
    pub current_rate_hz: f64,
    /// Sampling rate of the speed controllers, Hz (default 2 kHz).
    pub speed_rate_hz: f64,
    /// Current-loop bandwidth, rad/s (default `2 pi current_rate_hz / 20`: the one-sample
    /// computation delay and the hold cost about 1.5 samples of phase).
    pub current_bandwidth: Option<f64>,
    /// Speed-loop bandwidth, rad/s (default a tenth of the current loop's).
    pub speed_bandwidth: Option<f64>,
    /// RK4 steps of the plant per current-controller period (default 4).
    pub substeps: usize,
    /// DC-link capacitance per drive, F (default 470 uF); a shared link has `n` times it.
    pub capacitance_per_drive: f64,
    /// Source resistance of the rectifier of a shared link, ohm (default 0.05); a per-drive
    /// link's rectifier has `n` times it (the same supply split `n` ways).
    pub source_resistance: f64,
    /// Brake chopper: fully on at `chopper_on * U0` (default 1.25)...
    pub chopper_on: f64,
    /// ...and off below `chopper_off * U0` (default 1.20).
    pub chopper_off: f64,
    /// Brake resistor per link, ohm (default 68 for a shared link; a per-drive link has `n`
    /// times it).
    pub brake_resistance: f64,
}

impl Default for PaperConfig {
    fn default() -> Self {
        PaperConfig {
            current_rate_hz: 10_000.0,
            speed_rate_hz: 2_000.0,
            current_bandwidth: None,
            speed_bandwidth: None,
            substeps: 4,
            capacitance_per_drive: 470e-6,
            source_resistance: 0.05,
            chopper_on: 1.25,
            chopper_off: 1.20,
            brake_resistance: 68.0,
        }
    }
}

/// What the paper-structure simulation reports beyond the common [`SimResult`].
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize)]
pub struct PaperSummary {
    /// Current-controller sampling rate, Hz.
    pub current_rate_hz: f64,
    /// Speed-controller sampling rate, Hz.
    pub speed_rate_hz: f64,
    /// Computation delay of the current loop (one sample), s.
    pub current_delay_s: f64,
    /// Computation delay of the speed loop (one sample), s.
    pub speed_delay_s: f64,
    /// `"shared"` or `"per_drive"`.
    pub dc_link: &'static str,
    /// Whether the rectifier feeds energy back (`net` and efficiency policies) or is a diode
    /// bridge (`none`).
    pub regenerative_rectifier: bool,
    /// Energy at the supply input (the grid side of the rectifier, through the supply
    /// efficiency), J: the simulation's `energy_j`.
    pub supply_input_j: f64,
    /// Energy the rectifiers delivered, `integral U0 i_r dt`, J.
    pub rectifier_j: f64,
    /// Loss in the rectifiers' source resistance, J.
    pub source_resistance_j: f64,
    /// Energy burnt in the brake choppers, J.
    pub chopper_j: f64,
    /// Change of the energy stored in the DC-link capacitors, J.
    pub capacitor_j: f64,
    /// Drives' input `integral 3/2 sum(u_d i_d + u_q i_q) dt` (the paper's Eq. 14), J.
    pub motor_input_j: f64,
    /// Lowest and highest link voltage over the motion, V (over all links).
    pub link_voltage_min_v: f64,
    /// See `link_voltage_min_v`.
    pub link_voltage_max_v: f64,
    /// Largest joint tracking error at the end of the motion, rad (no position loop: what the
    /// speed loop's integral leaves).
    pub final_tracking_error: f64,
}

// Flat state layout: per joint q, qd, i_d, i_q; per link U; per drive the energy accumulators;
// then scalar accumulators.
const S: usize = MAX_DOF;
const Q: usize = 0;
const QD: usize = S;
const ID: usize = 2 * S;
const IQ: usize = 3 * S;
const U: usize = 4 * S;
const EIN: usize = 5 * S;
const ECU: usize = 6 * S;
const EFR: usize = 7 * S;
const EGEAR: usize = 8 * S;
const EMECH: usize = 9 * S;
const EJF: usize = 10 * S;
const EINV: usize = 11 * S;
// Supply input (through the supply efficiency), rectifier output U0 i_r, source-resistance
// loss, chopper loss, and the negative part of the links' drive power (braking fed back).
const EGRID: usize = 12 * S;
const ESRC: usize = EGRID + 1;
const ERES: usize = EGRID + 2;
const ECHOP: usize = EGRID + 3;
const EBRAKE: usize = EGRID + 4;
const NS: usize = EGRID + 5;

/// The held inverter voltages and what the plant derivative reports.
#[derive(Clone, Copy)]
struct Held {
    u_d: [f64; S],
    u_q: [f64; S],
}

#[derive(Clone, Copy)]
struct PlantOut {
    tau_e: [f64; S],
    power: [f64; S],
}

struct Plant<'a, M: RobotDynamics + ?Sized> {
    model: &'a M,
    n: usize,
    links: usize,
    drives: DriveConstants,
    motors: [MotorConsts; S],
    payload: Payload,
    ws: Workspace,
    u0: f64,
    r_s: f64,
    cap: f64,
    r_b: f64,
    u_on: f64,
    u_off: f64,
    diode: bool,
    supply_eta: f64,
}

impl<M: RobotDynamics + ?Sized> Plant<'_, M> {
    fn link_of(&self, i: usize) -> usize {
        if self.links == 1 { 0 } else { i }
    }

    fn derivative(
        &mut self,
        x: &[f64; NS],
        held: &Held,
        dx: &mut [f64; NS],
        out: &mut PlantOut,
    ) -> Result<(), SimError> {
        let n = self.n;
        let d = self.drives;
        let mut tau_e = [0.0; S];
        let mut link_power = [0.0; S];
        for i in 0..n {
            let w_m = d.gear_ratio[i] * x[QD + i];
            let (u_d, u_q) = (held.u_d[i], held.u_q[i]);
            let (i_d, i_q) = (x[ID + i], x[IQ + i]);
            let el = electrics(self.model, i, &self.motors[i], i_d, i_q, u_d, u_q, w_m)?;
            dx[ID + i] = el.di_d;
            dx[IQ + i] = el.di_q;
            tau_e[i] = el.tau_e;
            out.power[i] = el.power;
            out.tau_e[i] = el.tau_e;
            link_power[self.link_of(i)] += el.power;
            dx[EIN + i] = el.power;
            dx[ECU + i] = el.copper;
            dx[EINV + i] = el.inverter;
            dx[EFR + i] = d.viscous_friction[i] * w_m * w_m + d.coulomb_friction[i] * w_m.abs();
        }
        let mut qdd = [0.0; S];
        let mut side = JointSide {
            tau_joint: [0.0; S],
            tau_load: [0.0; S],
        };
        forward_dynamics(
            self.model,
            &d,
            &x[Q..Q + n],
            &x[QD..QD + n],
            &tau_e[..n],
            &self.payload,
            &mut self.ws,
            &mut qdd[..n],
            &mut side,
        )?;
        for i in 0..n {
            let qd = x[QD + i];
            dx[Q + i] = qd;
            dx[QD + i] = qdd[i];
            let jp = joint_powers(&d, &side, self.ws.joint_friction()[i], i, qd);
            dx[EGEAR + i] = jp.gear;
            dx[EJF + i] = jp.joint_friction;
            dx[EMECH + i] = jp.mechanical;
        }
        let (mut grid, mut src, mut res, mut chop, mut brake) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for l in 0..self.links {
            let u = x[U + l];
            let mut i_r = (self.u0 - u) / self.r_s;
            if self.diode {
                i_r = i_r.max(0.0);
            }
            let duty = ((u - self.u_off) / (self.u_on - self.u_off)).clamp(0.0, 1.0);
            let i_ch = duty * u / self.r_b;
            let i_inv = link_power[l] / u;
            dx[U + l] = (i_r - i_inv - i_ch) / self.cap;
            let p_src = self.u0 * i_r;
            src += p_src;
            grid += if p_src >= 0.0 {
                p_src / self.supply_eta
            } else {
                p_src * self.supply_eta
            };
            res += self.r_s * i_r * i_r;
            chop += i_ch * u;
            brake += link_power[l].min(0.0);
        }
        dx[EGRID] = grid;
        dx[ESRC] = src;
        dx[ERES] = res;
        dx[ECHOP] = chop;
        dx[EBRAKE] = brake;
        Ok(())
    }
}

/// Simulates `model` tracking `reference` with the paper's drive structure (module doc).
pub fn simulate_paper<M: RobotDynamics + ?Sized>(
    model: &M,
    reference: &dyn Reference,
    config: &super::SimConfig,
    paper: &PaperConfig,
) -> Result<SimResult, SimError> {
    let n = model.dof();
    let drives = DriveConstants::from_model(model)?;
    if reference.dof() != n {
        return Err(robot_core::DimensionError {
            argument: "reference",
            expected: n,
            got: reference.dof(),
        }
        .into());
    }
    if let Some(j) = (0..n).find(|&i| !drives.driven[i]) {
        return Err(SimError::BadConfig(format!(
            "joint {} has no drive: the paper structure needs a drive on every joint",
            j + 1
        )));
    }
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(SimError::BadConfig(format!(
                "{name} must be positive and finite, got {v}"
            )))
        }
    };
    let f_c = positive("the current-controller rate", paper.current_rate_hz)?;
    let f_s = positive("the speed-controller rate", paper.speed_rate_hz)?;
    let ratio = f_c / f_s;
    if ratio < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio {
        return Err(SimError::BadConfig(format!(
            "the current-controller rate ({f_c} Hz) must be a whole multiple of the \
             speed-controller rate ({f_s} Hz)"
        )));
    }
    let per_speed = ratio.round() as usize;
    if paper.substeps == 0 {
        return Err(SimError::BadConfig("substeps must be at least 1".into()));
    }
    let w_c = positive(
        "the current-loop bandwidth",
        paper
            .current_bandwidth
            .unwrap_or(2.0 * core::f64::consts::PI * f_c / 20.0),
    )?;
    let w_s = positive(
        "the speed-loop bandwidth",
        paper.speed_bandwidth.unwrap_or(w_c / 10.0),
    )?;
    positive("the DC-link capacitance", paper.capacitance_per_drive)?;
    positive("the source resistance", paper.source_resistance)?;
    positive("the brake resistance", paper.brake_resistance)?;
    if !(paper.chopper_on > paper.chopper_off && paper.chopper_off > 1.0) {
        return Err(SimError::BadConfig(format!(
            "the chopper thresholds must satisfy on > off > 1 (times U0), got on {} and off {}",
            paper.chopper_on, paper.chopper_off
        )));
    }
    let duration = reference.duration();
    positive("the duration", duration)?;
    let cabinet = model.cabinet();
    let u0 = cabinet.dc_bus.ok_or_else(|| {
        SimError::BadConfig(
            "the paper structure needs the cabinet's dc_bus (the rectified supply voltage)".into(),
        )
    })?;
    if let Some(p) = &config.payload {
        crate::energy::check_payload(p).map_err(SimError::BadConfig)?;
    }
    let payload = config.payload.unwrap_or_else(|| model.default_payload());
    let mut motors = [MotorConsts::default(); S];
    for (i, m) in motors.iter_mut().enumerate().take(n) {
        if let Some(d) = model.drive(i) {
            *m = MotorConsts::of(&d);
        }
    }
    // The steps: whole current periods, the last one stretched or shrunk by at most half.
    let t_c = 1.0 / f_c;
    let periods = ((duration / t_c).round() as usize).max(1);
    if periods.saturating_mul(paper.substeps) > super::MAX_STEPS {
        return Err(SimError::BadConfig(format!(
            "{duration} s at {f_c} Hz with {} substeps needs more than {:e} steps",
            paper.substeps,
            super::MAX_STEPS
        )));
    }
    let t_c = duration / periods as f64;
    let h = t_c / paper.substeps as f64;
    let t_s = t_c * per_speed as f64;
    let shared = cabinet.dc_link == robot_core::DcLink::Shared;
    let links = if shared { 1 } else { n };
    let nf = n as f64;
    let (cap, r_s, r_b) = if shared {
        (
            nf * paper.capacitance_per_drive,
            paper.source_resistance,
            paper.brake_resistance,
        )
    } else {
        (
            paper.capacitance_per_drive,
            nf * paper.source_resistance,
            nf * paper.brake_resistance,
        )
    };
    let regen = config.regen;
    // Gains: the same rules as the feed-forward simulation's (controls.rs), at these
    // bandwidths, with the arm's inertia at the start pose.
    let mut q0 = [0.0; S];
    let (mut qd0, mut qdd0) = ([0.0; S], [0.0; S]);
    reference.sample(0.0, &mut q0[..n], &mut qd0[..n], &mut qdd0[..n]);
    let mut drives = drives;
    if drives.has_joint_friction() {
        let mut b = [0.0; S * S];
        model.mass_matrix(&q0[..n], &payload, &mut b[..n * n])?;
        let diag: Vec<f64> = (0..n).map(|i| b[i * n + i]).collect();
        drives.set_coulomb_bands(h, &diag);
    }
    let mut plant = Plant {
        model,
        n,
        links,
        drives,
        motors,
        payload,
        ws: Workspace::default(),
        u0,
        r_s,
        cap,
        r_b,
        u_on: paper.chopper_on * u0,
        u_off: paper.chopper_off * u0,
        diode: matches!(regen, Regen::None),
        supply_eta: cabinet.supply_efficiency,
    };
    let bw = super::Bandwidths {
        pwm_hz: f_c,
        current: Some(w_c),
        speed: Some(w_s),
        position: Some(w_s / 10.0),
    };
    let mut gains = super::default_gains(model, &q0[..n], &payload, &bw)?;
    for g in &mut gains {
        g.kp_position = 0.0;
    }
    let consts: Vec<DriveConsts> = (0..n).map(|i| DriveConsts::of(model, i)).collect();
    let limits: Vec<DriveLimits> = (0..n).map(|i| DriveLimits::of(model, i)).collect();

    // Start at rest on the reference, in the steady state that holds the start pose.
    let mut x = [0.0; NS];
    x[Q..Q + n].copy_from_slice(&q0[..n]);
    let mut tau0 = [0.0; S];
    model.inverse_dynamics(
        &q0[..n],
        &[0.0; S][..n],
        &[0.0; S][..n],
        &payload,
        &mut tau0[..n],
    )?;
    let mut x_w = [0.0; S];
    let mut iq_ref = [0.0; S];
    let mut iq_next = [0.0; S];
    let mut x_d = [0.0; S];
    let mut x_q = [0.0; S];
    let mut held = Held {
        u_d: [0.0; S],
        u_q: [0.0; S],
    };
    let mut next = held;
    let mut link_load = [0.0; S];
    for i in 0..n {
        let tau_m = consts[i].point(tau0[i], 0.0, 0.0).tau_e;
        let m = &motors[i];
        let iq = tau_m / m.kt;
        x[IQ + i] = iq;
        x_w[i] = tau_m;
        iq_ref[i] = iq;
        iq_next[i] = iq;
        x_q[i] = m.rs * iq;
        held.u_q[i] = m.rs * iq;
        next.u_q[i] = m.rs * iq;
        link_load[plant.link_of(i)] += 1.5 * m.rs * iq * iq;
    }
    for l in 0..links {
        // U = U0 - R_s P / U: the link voltage that carries the holding load.
        let disc = (u0 * u0 - 4.0 * r_s * link_load[l]).max(0.0);
        x[U + l] = 0.5 * (u0 + disc.sqrt());
    }
    let x0 = x;

    let mut summary = [DriveSummary::default(); S];
    let mut trace = Trace {
        n,
        ..Trace::default()
    };
    let decimation = config.decimation;
    let (mut u_min, mut u_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut tcp_max, mut tcp_int, mut tcp_last) = (0.0f64, 0.0, 0.0);
    let mut bus_trap = 0.0;
    let mut bus_last = 0.0;
    let mut out = PlantOut {
        tau_e: [0.0; S],
        power: [0.0; S],
    };
    let mut dx = [0.0; NS];
    let (mut r_q, mut r_qd, mut r_qdd) = ([0.0; S], [0.0; S], [0.0; S]);
    let mut i_demand = [0.0; S];
    let mut u_demand = [0.0; S];
    let mut v_sat = [false; S];
    let mut i_sat = [false; S];
    for k in 0..=periods {
        let t = k as f64 * t_c;
        reference.sample(
            t.min(duration),
            &mut r_q[..n],
            &mut r_qd[..n],
            &mut r_qdd[..n],
        );
        // Outputs at the sample (for the summary, the trace and the energy check).
        plant.derivative(&x, &held, &mut dx, &mut out)?;
        let bus: f64 = (0..n).map(|i| out.power[i]).sum();
        let mut v = [0.0; 3];
        model.tcp_velocity(&x[Q..Q + n], &x[QD..QD + n], &mut v)?;
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        tcp_max = tcp_max.max(speed);
        if k > 0 {
            tcp_int += 0.5 * t_c * (tcp_last + speed);
            bus_trap += 0.5 * t_c * (bus_last + bus);
        }
        tcp_last = speed;
        bus_last = bus;
        for l in 0..links {
            u_min = u_min.min(x[U + l]);
            u_max = u_max.max(x[U + l]);
        }
        if k == periods {
            observe(
                &mut summary,
                &x,
                &r_q,
                &r_qdd,
                &out,
                &motors,
                &drives,
                n,
                &i_demand,
                &u_demand,
                &v_sat,
                &i_sat,
            );
            if decimation > 0 {
                record(&mut trace, t, &x, &r_q, &iq_ref, &held, &out, bus, n);
            }
            break;
        }
        // Speed controllers: the set-point computed at the previous speed sample takes effect
        // now (computation delay), and a new one is computed from this sample.
        if k % per_speed == 0 {
            iq_ref = iq_next;
            for i in 0..n {
                let m = &motors[i];
                let g = &gains[i];
                let nr = drives.gear_ratio[i];
                let e_w = nr * r_qd[i] - nr * x[QD + i];
                let tau_cmd = g.kp_speed * e_w + x_w[i];
                let cmd = tau_cmd / m.kt;
                let lim = cmd.clamp(-m.i_max, m.i_max);
                i_sat[i] = lim != cmd;
                i_demand[i] = cmd.abs();
                // Conditional integration: the integrator stops while the output is clamped.
                if !i_sat[i] {
                    x_w[i] += g.ki_speed * t_s * e_w;
                }
                iq_next[i] = lim;
            }
        }
        // Current controllers: the voltages computed at the previous sample are applied now.
        held = next;
        for i in 0..n {
            let m = &motors[i];
            let g = &gains[i];
            let w_e = m.p * drives.gear_ratio[i] * x[QD + i];
            let (i_d, i_q) = (x[ID + i], x[IQ + i]);
            let e_d = -i_d;
            let e_q = iq_ref[i] - i_q;
            let ud_cmd = g.kp_d * e_d + x_d[i] - m.lq * w_e * i_q;
            let uq_cmd = g.kp_q * e_q + x_q[i] + m.ld * w_e * i_d + m.psi * w_e;
            let lim = x[U + plant.link_of(i)] / 3f64.sqrt();
            let demand = ud_cmd.hypot(uq_cmd);
            let (ud, uq) = if demand > lim {
                let ud = ud_cmd.clamp(-lim, lim);
                let uq_max = (lim * lim - ud * ud).max(0.0).sqrt();
                (ud, uq_cmd.clamp(-uq_max, uq_max))
            } else {
                (ud_cmd, uq_cmd)
            };
            v_sat[i] = demand > lim;
            u_demand[i] = demand;
            if !v_sat[i] {
                x_d[i] += g.ki_d * t_c * e_d;
                x_q[i] += g.ki_q * t_c * e_q;
            }
            next.u_d[i] = ud;
            next.u_q[i] = uq;
        }
        observe(
            &mut summary,
            &x,
            &r_q,
            &r_qdd,
            &out,
            &motors,
            &drives,
            n,
            &i_demand,
            &u_demand,
            &v_sat,
            &i_sat,
        );
        if decimation > 0 && k % decimation == 0 {
            record(&mut trace, t, &x, &r_q, &iq_ref, &held, &out, bus, n);
        }
        // The plant over one current period, voltages held.
        for _ in 0..paper.substeps {
            let mut k1 = [0.0; NS];
            let mut scratch = out;
            plant.derivative(&x, &held, &mut k1, &mut scratch)?;
            let finite = rk4(&mut x, h, &k1, |_, xs, dx| {
                plant.derivative(xs, &held, dx, &mut scratch)
            })?;
            if !finite {
                return Err(SimError::Diverged { t });
            }
        }
    }

    // Results.
    let mut magnetic = 0.0;
    let mut rotor = 0.0;
    for i in 0..n {
        let m = &motors[i];
        let em = |x: &[f64; NS]| 0.75 * (m.ld * x[ID + i].powi(2) + m.lq * x[IQ + i].powi(2));
        magnetic += em(&x) - em(&x0);
        let nr = drives.gear_ratio[i];
        let ek = |x: &[f64; NS]| 0.5 * drives.rotor_inertia[i] * (nr * x[QD + i]).powi(2);
        rotor += ek(&x) - ek(&x0);
    }
    let capacitor: f64 = (0..links)
        .map(|l| 0.5 * cap * (x[U + l].powi(2) - x0[U + l].powi(2)))
        .sum();
    let sum = |base: usize| (0..n).map(|i| x[base + i]).sum::<f64>();
    let motor_input = sum(EIN);
    let energy_j = x[EGRID];
    let auxiliary_j = cabinet.auxiliary_power * duration;
    let regenerated = -x[EBRAKE];
    let chopper = x[ECHOP];
    let energy = SimEnergy {
        energy_j,
        net_j: motor_input,
        drawn_j: motor_input + regenerated,
        regenerated_j: regenerated,
        recovered_j: regenerated - chopper,
        copper_j: sum(ECU),
        friction_j: sum(EFR) + sum(EGEAR),
        gear_j: sum(EGEAR),
        joint_friction_j: sum(EJF),
        inverter_j: sum(EINV),
        chopper_j: chopper,
        supply_j: energy_j - x[ESRC],
        mechanical_j: sum(EMECH),
        rotor_j: rotor,
        magnetic_j: magnetic,
        auxiliary_j,
        total_j: energy_j + auxiliary_j,
    };
    let mut out_drives: Vec<DriveSummary> = summary[..n].to_vec();
    for (i, d) in out_drives.iter_mut().enumerate() {
        d.input_j = x[EIN + i];
        d.copper_j = x[ECU + i];
        d.friction_j = x[EFR + i] + x[EGEAR + i];
        d.gear_j = x[EGEAR + i];
        d.joint_friction_j = x[EJF + i];
        d.inverter_j = x[EINV + i];
        d.mechanical_j = x[EMECH + i];
    }
    let max_tracking_error = out_drives
        .iter()
        .map(|d| d.max_tracking_error)
        .fold(0.0, f64::max);
    let final_tracking_error = (0..n)
        .map(|i| (r_q[i] - x[Q + i]).abs())
        .fold(0.0, f64::max);
    let u_lim = u0 / 3f64.sqrt();
    let violations = build_violations(&out_drives, &limits);
    let feasible = violations.is_empty();
    let report = sim_report(
        &energy,
        &out_drives,
        ReportContext {
            duration,
            regen,
            dc_link: if shared {
                robot_core::DcLink::Shared
            } else {
                robot_core::DcLink::PerDrive
            },
            error_estimate_j: (bus_trap - motor_input).abs(),
            tcp_speed_max_mps: tcp_max,
            tcp_speed_mean_mps: tcp_int / duration,
            violations: &violations,
            driven: &[true; S][..n],
            u_max: u_lim,
            evaluations: 4 * periods * paper.substeps,
        },
    );
    Ok(SimResult {
        duration_s: duration,
        step_s: h,
        steps: periods * paper.substeps,
        energy,
        drives: out_drives,
        max_tracking_error,
        tcp_speed_max_mps: tcp_max,
        tcp_speed_mean_mps: tcp_int / duration,
        feasible,
        violations,
        report,
        gains: gains.clone(),
        trace,
        paper: Some(PaperSummary {
            current_rate_hz: 1.0 / t_c,
            speed_rate_hz: 1.0 / t_s,
            current_delay_s: t_c,
            speed_delay_s: t_s,
            dc_link: if shared { "shared" } else { "per_drive" },
            regenerative_rectifier: !plant.diode,
            supply_input_j: energy_j,
            rectifier_j: x[ESRC],
            source_resistance_j: x[ERES],
            chopper_j: chopper,
            capacitor_j: capacitor,
            motor_input_j: motor_input,
            link_voltage_min_v: u_min,
            link_voltage_max_v: u_max,
            final_tracking_error,
        }),
    })
}

#[allow(clippy::too_many_arguments)]
fn observe(
    summary: &mut [DriveSummary; S],
    x: &[f64; NS],
    r_q: &[f64; S],
    r_qdd: &[f64; S],
    out: &PlantOut,
    motors: &[MotorConsts; S],
    drives: &DriveConstants,
    n: usize,
    i_demand: &[f64; S],
    u_demand: &[f64; S],
    v_sat: &[bool; S],
    i_sat: &[bool; S],
) {
    for i in 0..n {
        let s = &mut summary[i];
        let m = &motors[i];
        s.max_tracking_error = s.max_tracking_error.max((r_q[i] - x[Q + i]).abs());
        s.max_torque = s.max_torque.max(out.tau_e[i].abs());
        s.max_joint_speed = s.max_joint_speed.max(x[QD + i].abs());
        s.max_reference_accel = s.max_reference_accel.max(r_qdd[i].abs());
        s.max_current_demand = s.max_current_demand.max(i_demand[i]);
        let cur = x[ID + i].hypot(x[IQ + i]);
        let w = (drives.gear_ratio[i] * x[QD + i]).abs();
        s.max_voltage_demand = s.max_voltage_demand.max(u_demand[i]);
        s.max_current = s.max_current.max(cur);
        s.max_speed = s.max_speed.max(w);
        s.voltage_limit_hit |= v_sat[i];
        s.current_limit_hit |= i_sat[i] || cur > m.i_max * (1.0 + 1e-6);
        s.speed_limit_hit |= w > m.speed_max * (1.0 + 1e-6);
    }
}

#[allow(clippy::too_many_arguments)]
fn record(
    tr: &mut Trace,
    t: f64,
    x: &[f64; NS],
    r_q: &[f64; S],
    iq_ref: &[f64; S],
    held: &Held,
    out: &PlantOut,
    bus: f64,
    n: usize,
) {
    tr.t.push(t);
    tr.bus_power.push(bus);
    for i in 0..n {
        tr.q_ref.push(r_q[i]);
        tr.q.push(x[Q + i]);
        tr.qd.push(x[QD + i]);
        tr.i_d.push(x[ID + i]);
        tr.i_q.push(x[IQ + i]);
        tr.i_q_ref.push(iq_ref[i]);
        tr.u_d.push(held.u_d[i]);
        tr.u_q.push(held.u_q[i]);
        tr.tau_e.push(out.tau_e[i]);
        tr.power.push(out.power[i]);
    }
}
