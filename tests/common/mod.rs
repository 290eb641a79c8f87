//! Shared support for the integration tests: hand-made robot models with closed forms small
//! enough to check by eye, the simulation tests' robots (`sim`) and the CLI runner (`cli`).
// Each test binary compiles the whole module but uses only part of it.
#![allow(dead_code)]

pub mod cli;
pub mod losses;
pub mod sim;

use robot_energy::{
    Cabinet, DimensionError, Drive, JointLimits, Motor, Payload, RobotDynamics, check_len,
};

pub const G: f64 = 9.81;

/// A motor with round numbers, roughly a 0.5 kW servo.
pub fn motor(rs: f64, b: f64, tau_c: f64) -> Motor {
    Motor {
        pole_pairs: 4,
        rs,
        ld: 2.0e-3,
        lq: 2.5e-3,
        psi_m: 0.09,
        j: 1.5e-4,
        b,
        tau_c,
        i_max: None,
        speed_max: None,
        winding_temperature: 20.0,
        copper_coefficient: 0.00393,
    }
}

/// One link turning about a horizontal axis (base z), gravity along -y of the base:
/// `B = I + m l^2`, `g = m g l cos q`, `E_p = m g l sin q`. The payload is a rigid body in the
/// link frame (x along the link).
#[derive(Clone, Debug)]
pub struct OneLink {
    pub mass: f64,
    pub l: f64,
    pub izz: f64,
    pub drive: Option<Drive>,
    pub limits: JointLimits,
    pub cabinet: Cabinet,
}

impl OneLink {
    fn inertia(&self, p: &Payload) -> f64 {
        self.izz
            + self.mass * self.l * self.l
            + p.mass * (p.com[0] * p.com[0] + p.com[1] * p.com[1])
            + p.inertia.zz
    }
    fn grav(&self, q: f64, p: &Payload) -> f64 {
        let (s, c) = q.sin_cos();
        self.mass * G * self.l * c + p.mass * G * (p.com[0] * c - p.com[1] * s)
    }
    pub fn potential(&self, q: f64) -> f64 {
        self.mass * G * self.l * q.sin()
    }
}

impl RobotDynamics for OneLink {
    fn name(&self) -> &str {
        "one_link"
    }
    fn dof(&self) -> usize {
        1
    }
    fn joint_name(&self, i: usize) -> Option<&str> {
        (i == 0).then_some("j1")
    }
    fn joint_limits(&self, i: usize) -> Option<JointLimits> {
        (i == 0).then_some(self.limits)
    }
    fn drive(&self, i: usize) -> Option<Drive> {
        if i == 0 { self.drive } else { None }
    }
    fn cabinet(&self) -> Cabinet {
        self.cabinet
    }
    fn gravity_vector(&self) -> [f64; 3] {
        [0.0, -G, 0.0]
    }
    fn tcp(&self) -> [f64; 3] {
        [self.l, 0.0, 0.0]
    }
    fn default_payload(&self) -> Payload {
        Payload::NONE
    }
    fn mass_matrix(&self, q: &[f64], p: &Payload, b: &mut [f64]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 1)?;
        check_len("b", b.len(), 1)?;
        b[0] = self.inertia(p);
        Ok(())
    }
    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        _p: &Payload,
        c: &mut [f64],
    ) -> Result<(), DimensionError> {
        check_len("q", q.len(), 1)?;
        check_len("qd", qd.len(), 1)?;
        check_len("c", c.len(), 1)?;
        c[0] = 0.0;
        Ok(())
    }
    fn gravity(&self, q: &[f64], p: &Payload, g: &mut [f64]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 1)?;
        check_len("g", g.len(), 1)?;
        g[0] = self.grav(q[0], p);
        Ok(())
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        p: &Payload,
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        check_len("q", q.len(), 1)?;
        check_len("qd", qd.len(), 1)?;
        check_len("qdd", qdd.len(), 1)?;
        check_len("tau", tau.len(), 1)?;
        tau[0] = self.inertia(p) * qdd[0] + self.grav(q[0], p);
        Ok(())
    }
    fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 1)?;
        let (s, c) = q[0].sin_cos();
        *t = [
            [c, -s, 0.0, 0.0],
            [s, c, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        Ok(())
    }
    fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 1)?;
        check_len("qd", qd.len(), 1)?;
        let (s, c) = q[0].sin_cos();
        *v = [-self.l * s * qd[0], self.l * c * qd[0], 0.0];
        Ok(())
    }
}

/// A planar two-link arm in a vertical plane (joint axes horizontal, gravity along -y), the
/// textbook closed form with the Christoffel-symbol `C`. Ignores the payload.
#[derive(Clone, Debug)]
pub struct Planar2 {
    pub m: [f64; 2],
    pub a: [f64; 2],
    pub lc: [f64; 2],
    pub izz: [f64; 2],
    pub drives: [Option<Drive>; 2],
    pub limits: [JointLimits; 2],
    pub cabinet: Cabinet,
}

impl Planar2 {
    /// A 1 m arm with drives (lossy gears, Coulomb friction) on both joints.
    pub fn with_drives(eta: f64) -> Planar2 {
        let d = |n: f64| Drive {
            gear_ratio: n,
            gear_efficiency: eta,
            gear_efficiency_backward: eta,
            inverter: None,
            motor: motor(0.6, 2e-4, 0.03),
        };
        Planar2 {
            m: [12.0, 6.0],
            a: [0.6, 0.4],
            lc: [0.3, 0.2],
            izz: [0.4, 0.1],
            drives: [Some(d(100.0)), Some(d(-60.0))],
            limits: [JointLimits::default(); 2],
            cabinet: Cabinet {
                dc_bus: None,
                auxiliary_power: 150.0,
                ..Cabinet::default()
            },
        }
    }

    pub fn potential(&self, q: &[f64]) -> f64 {
        G * ((self.m[0] * self.lc[0] + self.m[1] * self.a[0]) * q[0].sin()
            + self.m[1] * self.lc[1] * (q[0] + q[1]).sin())
    }

    fn b(&self, q: &[f64]) -> [f64; 4] {
        let c2 = q[1].cos();
        let (m1, m2) = (self.m[0], self.m[1]);
        let (a1, lc1, lc2) = (self.a[0], self.lc[0], self.lc[1]);
        let b11 = self.izz[0]
            + self.izz[1]
            + m1 * lc1 * lc1
            + m2 * (a1 * a1 + lc2 * lc2 + 2.0 * a1 * lc2 * c2);
        let b12 = self.izz[1] + m2 * (lc2 * lc2 + a1 * lc2 * c2);
        let b22 = self.izz[1] + m2 * lc2 * lc2;
        [b11, b12, b12, b22]
    }
    fn c(&self, q: &[f64], qd: &[f64]) -> [f64; 4] {
        let h = -self.m[1] * self.a[0] * self.lc[1] * q[1].sin();
        [h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0]
    }
    fn g(&self, q: &[f64]) -> [f64; 2] {
        let c1 = q[0].cos();
        let c12 = (q[0] + q[1]).cos();
        let g2 = self.m[1] * self.lc[1] * G * c12;
        [
            (self.m[0] * self.lc[0] + self.m[1] * self.a[0]) * G * c1 + g2,
            g2,
        ]
    }
}

impl RobotDynamics for Planar2 {
    fn name(&self) -> &str {
        "planar2_test"
    }
    fn dof(&self) -> usize {
        2
    }
    fn joint_name(&self, i: usize) -> Option<&str> {
        ["j1", "j2"].get(i).copied()
    }
    fn joint_limits(&self, i: usize) -> Option<JointLimits> {
        self.limits.get(i).copied()
    }
    fn drive(&self, i: usize) -> Option<Drive> {
        self.drives.get(i).copied().flatten()
    }
    fn cabinet(&self) -> Cabinet {
        self.cabinet
    }
    fn gravity_vector(&self) -> [f64; 3] {
        [0.0, -G, 0.0]
    }
    fn tcp(&self) -> [f64; 3] {
        [self.a[1], 0.0, 0.0]
    }
    fn default_payload(&self) -> Payload {
        Payload::NONE
    }
    fn mass_matrix(&self, q: &[f64], _p: &Payload, b: &mut [f64]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 2)?;
        check_len("b", b.len(), 4)?;
        b.copy_from_slice(&self.b(q));
        Ok(())
    }
    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        _p: &Payload,
        c: &mut [f64],
    ) -> Result<(), DimensionError> {
        check_len("q", q.len(), 2)?;
        check_len("qd", qd.len(), 2)?;
        check_len("c", c.len(), 4)?;
        c.copy_from_slice(&self.c(q, qd));
        Ok(())
    }
    fn gravity(&self, q: &[f64], _p: &Payload, g: &mut [f64]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 2)?;
        check_len("g", g.len(), 2)?;
        g.copy_from_slice(&self.g(q));
        Ok(())
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        _p: &Payload,
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        check_len("q", q.len(), 2)?;
        check_len("qd", qd.len(), 2)?;
        check_len("qdd", qdd.len(), 2)?;
        check_len("tau", tau.len(), 2)?;
        let (b, c, g) = (self.b(q), self.c(q, qd), self.g(q));
        for i in 0..2 {
            tau[i] = b[2 * i] * qdd[0]
                + b[2 * i + 1] * qdd[1]
                + c[2 * i] * qd[0]
                + c[2 * i + 1] * qd[1]
                + g[i];
        }
        Ok(())
    }
    fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 2)?;
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        *t = [
            [c12, -s12, 0.0, self.a[0] * c1 + self.a[1] * c12],
            [s12, c12, 0.0, self.a[0] * s1 + self.a[1] * s12],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        Ok(())
    }
    fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> Result<(), DimensionError> {
        check_len("q", q.len(), 2)?;
        check_len("qd", qd.len(), 2)?;
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let w12 = qd[0] + qd[1];
        *v = [
            -self.a[0] * s1 * qd[0] - self.a[1] * s12 * w12,
            self.a[0] * c1 * qd[0] + self.a[1] * c12 * w12,
            0.0,
        ];
        Ok(())
    }
}

/// `int f` by the composite two-point Gauss rule with `samples` points in total, spread over
/// the trajectory's smooth pieces in proportion to their length, so that no breakpoint falls
/// inside a panel. An open rule: the power at a piece's ends is one-sided (a gear at rest is
/// taken as motoring, the joint just after may brake), and a closed rule such as Simpson's
/// would sample that jump with a weight of h/3. Its error is O(h^4) where the power is smooth
/// and O(h^2) times the slope jump at a kink.
pub fn composite_rule(
    pieces: &[(f64, f64)],
    samples: usize,
    mut f: impl FnMut(f64, usize) -> f64,
) -> f64 {
    let total: f64 = pieces.iter().map(|p| p.1 - p.0).sum();
    let r = 0.5 / 3f64.sqrt();
    let mut sum = 0.0;
    for (k, &(a, b)) in pieces.iter().enumerate() {
        let m = (((samples as f64) * (b - a) / total) as usize / 2).max(1);
        let h = (b - a) / m as f64;
        let mut s = 0.0;
        for i in 0..m {
            let c = a + h * (i as f64 + 0.5);
            s += f(c - r * h, k) + f(c + r * h, k);
        }
        sum += s * h * 0.5;
    }
    sum
}
