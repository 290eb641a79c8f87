//! A model with another cabinet: the simulations read the DC-link topology (and the supply
//! efficiency, the bus voltage) from [`RobotDynamics::cabinet`], so an override such as the
//! command line's `--dc-link` wraps the model rather than adding a setting.

use robot_core::{
    Cabinet, DerivativesError, DimensionError, Drive, JointFriction, JointLimits, Payload,
    PmsmDerivatives, PmsmState, RegressorError, RobotDynamics,
};

/// `model` with `cabinet` in place of its own; every other call goes to `model`.
///
/// ```
/// # use robot_energy::{DcLink, RobotDynamics};
/// # use robot_energy::simulate::WithCabinet;
/// # fn demo(model: &dyn RobotDynamics) {
/// let cabinet = robot_energy::Cabinet { dc_link: DcLink::PerDrive, ..model.cabinet() };
/// let per_drive = WithCabinet { model, cabinet };
/// assert_eq!(per_drive.cabinet().dc_link, DcLink::PerDrive);
/// # }
/// ```
pub struct WithCabinet<'a, M: RobotDynamics + ?Sized> {
    /// The model.
    pub model: &'a M,
    /// The cabinet it is simulated with.
    pub cabinet: Cabinet,
}

impl<M: RobotDynamics + ?Sized> RobotDynamics for WithCabinet<'_, M> {
    fn name(&self) -> &str {
        self.model.name()
    }
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn joint_name(&self, i: usize) -> Option<&str> {
        self.model.joint_name(i)
    }
    fn joint_limits(&self, i: usize) -> Option<JointLimits> {
        self.model.joint_limits(i)
    }
    fn drive(&self, i: usize) -> Option<Drive> {
        self.model.drive(i)
    }
    fn joint_friction(&self, i: usize) -> JointFriction {
        self.model.joint_friction(i)
    }
    fn cabinet(&self) -> Cabinet {
        self.cabinet
    }
    fn gravity_vector(&self) -> [f64; 3] {
        self.model.gravity_vector()
    }
    fn tcp(&self) -> [f64; 3] {
        self.model.tcp()
    }
    fn default_payload(&self) -> Payload {
        self.model.default_payload()
    }
    fn mass_matrix(
        &self,
        q: &[f64],
        payload: &Payload,
        b: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.model.mass_matrix(q, payload, b)
    }
    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        payload: &Payload,
        c: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.model.coriolis_matrix(q, qd, payload, c)
    }
    fn gravity(&self, q: &[f64], payload: &Payload, g: &mut [f64]) -> Result<(), DimensionError> {
        self.model.gravity(q, payload, g)
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.model.inverse_dynamics(q, qd, qdd, payload, tau)
    }
    fn inverse_dynamics_and_tcp_velocity(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
        v: &mut [f64; 3],
    ) -> Result<(), DimensionError> {
        self.model
            .inverse_dynamics_and_tcp_velocity(q, qd, qdd, payload, tau, v)
    }
    fn mass_matrix_and_inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        b: &mut [f64],
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.model
            .mass_matrix_and_inverse_dynamics(q, qd, qdd, payload, b, tau)
    }
    fn mass_coriolis_gravity(
        &self,
        q: &[f64],
        qd: &[f64],
        payload: &Payload,
        b: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.model.mass_coriolis_gravity(q, qd, payload, b, c, g)
    }
    fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> Result<(), DimensionError> {
        self.model.forward_kinematics(q, t)
    }
    fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> Result<(), DimensionError> {
        self.model.tcp_velocity(q, qd, v)
    }
    fn pmsm_derivatives(
        &self,
        i: usize,
        state: PmsmState,
        u_d: f64,
        u_q: f64,
        w_m: f64,
    ) -> Option<PmsmDerivatives> {
        self.model.pmsm_derivatives(i, state, u_d, u_q, w_m)
    }
    fn regressor(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64],
    ) -> Result<(), RegressorError> {
        self.model.regressor(q, qd, qdd, y)
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) -> Result<(), DerivativesError> {
        self.model
            .inverse_dynamics_derivatives(q, qd, qdd, payload, tau, dtau_dq, dtau_dqd)
    }
}
