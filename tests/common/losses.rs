//! Every drive-chain loss switched on over any model: a wrapper that keeps the arm and
//! changes its drives, joints and cabinet, and an independent statement of the grid power
//! (policy, DC link, supply) for reference integrals.

use robot_energy::drive::DrivePoint;
use robot_energy::energy::Regen;
use robot_energy::{
    Cabinet, DcLink, DimensionError, Drive, Inverter, JointFriction, JointLimits, Payload,
    RobotDynamics,
};

/// `inner` with its drives changed by `drive`, joint friction `friction` per joint, and the
/// given DC link and supply efficiency.
pub struct Lossy<'a> {
    pub inner: &'a dyn RobotDynamics,
    pub drive: Box<dyn Fn(Drive) -> Drive + 'a>,
    pub friction: Vec<JointFriction>,
    pub dc_link: DcLink,
    pub supply_efficiency: f64,
}

impl<'a> Lossy<'a> {
    /// Every loss on: joint friction on every joint, two-way lossy gears, a winding at 100 C,
    /// an inverter on every drive, a 94 % supply.
    pub fn all_on(inner: &'a dyn RobotDynamics, dc_link: DcLink) -> Lossy<'a> {
        Lossy {
            inner,
            drive: Box::new(|mut d: Drive| {
                d.gear_efficiency = 0.88;
                d.gear_efficiency_backward = 0.8;
                d.motor.winding_temperature = 100.0;
                d.inverter = Some(INVERTER);
                d
            }),
            friction: (0..inner.dof())
                .map(|i| JointFriction {
                    coulomb: 1.5 / (1.0 + i as f64),
                    viscous: 0.8 / (1.0 + i as f64),
                })
                .collect(),
            dc_link,
            supply_efficiency: 0.94,
        }
    }

    /// `inner` unchanged except for what the caller sets.
    pub fn plain(inner: &'a dyn RobotDynamics) -> Lossy<'a> {
        Lossy {
            inner,
            drive: Box::new(|d| d),
            friction: vec![JointFriction::ZERO; inner.dof()],
            dc_link: DcLink::Shared,
            supply_efficiency: 1.0,
        }
    }
}

/// The inverter every lossy drive gets: an IGBT class of 1.0 V knee, 30 mOhm, 50 uJ/A at
/// 8 kHz.
pub const INVERTER: Inverter = Inverter {
    v_threshold: 1.0,
    r_on: 0.03,
    switching_energy: 5e-5,
    switching_frequency: 8000.0,
};

impl RobotDynamics for Lossy<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn joint_name(&self, i: usize) -> Option<&str> {
        self.inner.joint_name(i)
    }
    fn joint_limits(&self, i: usize) -> Option<JointLimits> {
        self.inner.joint_limits(i)
    }
    fn drive(&self, i: usize) -> Option<Drive> {
        self.inner.drive(i).map(&self.drive)
    }
    fn joint_friction(&self, i: usize) -> JointFriction {
        self.friction.get(i).copied().unwrap_or(JointFriction::ZERO)
    }
    fn cabinet(&self) -> Cabinet {
        Cabinet {
            dc_link: self.dc_link,
            supply_efficiency: self.supply_efficiency,
            ..self.inner.cabinet()
        }
    }
    fn gravity_vector(&self) -> [f64; 3] {
        self.inner.gravity_vector()
    }
    fn tcp(&self) -> [f64; 3] {
        self.inner.tcp()
    }
    fn default_payload(&self) -> Payload {
        self.inner.default_payload()
    }
    fn mass_matrix(&self, q: &[f64], p: &Payload, b: &mut [f64]) -> Result<(), DimensionError> {
        self.inner.mass_matrix(q, p, b)
    }
    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        p: &Payload,
        c: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.inner.coriolis_matrix(q, qd, p, c)
    }
    fn gravity(&self, q: &[f64], p: &Payload, g: &mut [f64]) -> Result<(), DimensionError> {
        self.inner.gravity(q, p, g)
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        p: &Payload,
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.inner.inverse_dynamics(q, qd, qdd, p, tau)
    }
    fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> Result<(), DimensionError> {
        self.inner.forward_kinematics(q, t)
    }
    fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> Result<(), DimensionError> {
        self.inner.tcp_velocity(q, qd, v)
    }
}

/// The power drawn from the grid at one instant (docs/MODEL.md section 4), written out
/// independently of the runtime: the policy on the shared link's or each drive's power, then
/// the supply.
pub fn grid_power(pts: &[DrivePoint], dc_link: DcLink, regen: Regen, eta_s: f64) -> f64 {
    let eta_r = regen.efficiency();
    let policy = |p: f64| if p >= 0.0 { p } else { eta_r * p };
    let after = match dc_link {
        DcLink::Shared => policy(pts.iter().map(|d| d.power_w).sum()),
        DcLink::PerDrive => pts.iter().map(|d| policy(d.power_w)).sum(),
    };
    if after >= 0.0 {
        after / eta_s
    } else {
        after * eta_s
    }
}
