//! The numeric reference model: kinematics and rigid-body dynamics of any [`Robot`],
//! evaluated at run time with `nalgebra` (MODEL.md sections 1 and 2).
//!
//! [`NumericModel`] implements [`RobotDynamics`], so everything generic over that trait
//! (energy runtime, simulation, command line) can use a robot given as YAML at run time, and
//! the code the `robot!` macro generates can be checked against it. It is written to be
//! obviously right, not fast:
//!
//! - forward kinematics multiplies the DH transforms of either convention;
//! - `B(q)` comes from the link Jacobians, `B = sum_i m_i Jv_i^T Jv_i + Jw_i^T R_0i I_i R_0i^T Jw_i`;
//! - `dB/dq_k` is the exact analytic derivative of that sum (no finite differences), and
//!   `C(q, qd)` is built from it in the Christoffel form;
//! - inverse dynamics is a recursive Newton-Euler pass in base coordinates, and `g(q)` is
//!   that pass with `qd = qdd = 0`: an algorithm independent of the Jacobian route, so
//!   `tau = B qdd + C qd + g` is a real check;
//! - the payload is merged into the last link's rigid body at each call.
//!
//! Each call allocates a few small `Vec`s (of length `n` or `n^3` for the Coriolis matrix):
//! this is the reference, not the hot path, and the trait takes `&self`.
//!
//! ```
//! use robot_core::{Inertia, JointFriction, Payload, RobotDynamics};
//! use robot_spec::numeric::NumericModel;
//! use robot_spec::{Cabinet, DhConvention, Joint, JointLimits, Link, Robot};
//!
//! // A single horizontal link of 2 kg with its centre of mass 0.5 m from the joint axis.
//! let link = Link { mass: 2.0, com: [-0.5, 0.0, 0.0], inertia: Inertia::ZERO };
//! let joint = Joint {
//!     name: "j1".into(), a: 1.0, alpha: 0.0, d: 0.0, theta_offset: 0.0,
//!     limits: JointLimits::default(), link, drive: None, friction: JointFriction::ZERO, frame: None,
//! };
//! let robot = Robot {
//!     name: "pendulum".into(), convention: DhConvention::Standard,
//!     gravity: [0.0, -9.81, 0.0], joints: vec![joint], cabinet: Cabinet::default(),
//!     payload: Payload::NONE, tcp: [0.0; 3], poses: vec![],
//! };
//! let model = NumericModel::new(robot);
//! let mut g = [0.0];
//! model.gravity(&[0.0], &Payload::NONE, &mut g).unwrap();
//! assert!((g[0] - 2.0 * 9.81 * 0.5).abs() < 1e-12); // m g l, N m
//! ```

mod dynamics;
mod kinematics;
pub mod regressor;

use nalgebra::Vector3;
use robot_core::{
    Cabinet, DimensionError, Drive, JointFriction, JointLimits, Payload, RobotDynamics, check_len,
};

use crate::model::Robot;
use kinematics::{ChainPose, WorldBody};

/// An error of [`NumericModel::mass_matrix_derivative`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumericError {
    /// A slice had the wrong length.
    Dimension(DimensionError),
    /// The joint index `k` is not below the joint count `dof`.
    JointIndex {
        /// The index that was passed (0-based).
        k: usize,
        /// The robot's joint count.
        dof: usize,
    },
}

impl From<DimensionError> for NumericError {
    fn from(e: DimensionError) -> Self {
        NumericError::Dimension(e)
    }
}

impl core::fmt::Display for NumericError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            NumericError::Dimension(e) => e.fmt(f),
            NumericError::JointIndex { k, dof } => write!(
                f,
                "joint index {k} is out of range: this robot has {dof} joints (0..{dof})"
            ),
        }
    }
}

impl std::error::Error for NumericError {}

/// The numeric reference model of a [`Robot`] (either DH convention, any number of revolute
/// joints). See the [module documentation](self) for the algorithms.
///
/// Units are SI: rad, rad/s, rad/s^2, N m, kg m^2, J. The payload is a rigid body fixed to the
/// last frame `n` (mass, centre of mass and inertia in frame-`n` axes), merged with the last
/// link for every call; gravity is `robot.gravity` in the base frame.
#[derive(Clone, Debug)]
pub struct NumericModel {
    robot: Robot,
    gravity: Vector3<f64>,
    /// The symbolic derivation, made on the first call that needs it (the inverse-dynamics
    /// derivatives): a few milliseconds, once.
    derived: Derived,
}

/// [`NumericModel`]'s cached derivation; its `Debug` does not print the expression graph.
#[derive(Clone, Default)]
struct Derived(std::sync::OnceLock<Box<crate::derive::Dynamics>>);

impl std::fmt::Debug for Derived {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.get().is_some() {
            "Derived(made)"
        } else {
            "Derived(not yet)"
        })
    }
}

impl NumericModel {
    /// The model of `robot`.
    pub fn new(robot: Robot) -> Self {
        let gravity = Vector3::from(robot.gravity);
        NumericModel {
            robot,
            gravity,
            derived: Derived::default(),
        }
    }

    /// The robot this model was built from.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    fn state(
        &self,
        q: &[f64],
        payload: &Payload,
    ) -> Result<(ChainPose, Vec<WorldBody>), DimensionError> {
        check_len("q", q.len(), self.robot.dof())?;
        let chain = kinematics::chain(&self.robot, q);
        let bodies = kinematics::world_bodies(&chain, &kinematics::bodies(&self.robot, payload));
        Ok((chain, bodies))
    }

    /// `dB/dq_k` at `q`, `n x n` row-major into `out`, computed exactly (analytic derivative of
    /// the Jacobian form of `B`), units kg m^2/rad. `k` is 0-based.
    pub fn mass_matrix_derivative(
        &self,
        q: &[f64],
        k: usize,
        payload: &Payload,
        out: &mut [f64],
    ) -> Result<(), NumericError> {
        let n = self.robot.dof();
        check_len("out", out.len(), n * n)?;
        let (chain, bodies) = self.state(q, payload)?;
        if k >= n {
            return Err(NumericError::JointIndex { k, dof: n });
        }
        dynamics::mass_matrix_derivative(&chain, &bodies, k, out);
        Ok(())
    }

    /// Kinetic energy `E_k = sum_i 1/2 m_i |v_ci|^2 + 1/2 w_i^T I_i w_i` of the links (and
    /// payload), J, from the link velocities of a forward velocity recursion (not from `B`:
    /// `E_k = 1/2 qd^T B qd` is a test).
    pub fn kinetic_energy(
        &self,
        q: &[f64],
        qd: &[f64],
        payload: &Payload,
    ) -> Result<f64, DimensionError> {
        check_len("qd", qd.len(), self.robot.dof())?;
        let (chain, bodies) = self.state(q, payload)?;
        Ok(dynamics::kinetic_energy(&chain, &bodies, qd))
    }

    /// Potential energy `E_p = - sum_i m_i g0^T p_ci(q)` of the links (and payload), J, with
    /// `g0` the gravity vector and `p_ci` the centres of mass in the base frame (zero at the
    /// base origin).
    pub fn potential_energy(&self, q: &[f64], payload: &Payload) -> Result<f64, DimensionError> {
        let (_, bodies) = self.state(q, payload)?;
        Ok(dynamics::potential_energy(&bodies, &self.gravity))
    }

    /// Position of the tool centre point in the base frame, m.
    pub fn tcp_position(&self, q: &[f64]) -> Result<[f64; 3], DimensionError> {
        let (chain, _) = self.state(q, &Payload::NONE)?;
        Ok(self.tcp_point(&chain).into())
    }

    fn tcp_point(&self, chain: &ChainPose) -> Vector3<f64> {
        match chain.frames.last() {
            Some(f) => f.p + f.r * Vector3::from(self.robot.tcp),
            None => Vector3::from(self.robot.tcp),
        }
    }
}

impl RobotDynamics for NumericModel {
    fn name(&self) -> &str {
        &self.robot.name
    }

    fn dof(&self) -> usize {
        self.robot.dof()
    }

    fn joint_name(&self, i: usize) -> Option<&str> {
        self.robot.joints.get(i).map(|j| j.name.as_str())
    }

    fn joint_limits(&self, i: usize) -> Option<JointLimits> {
        self.robot.joints.get(i).map(|j| j.limits)
    }

    fn drive(&self, i: usize) -> Option<Drive> {
        self.robot.joints.get(i).and_then(|j| j.drive)
    }

    fn joint_friction(&self, i: usize) -> JointFriction {
        self.robot
            .joints
            .get(i)
            .map_or(JointFriction::ZERO, |j| j.friction)
    }

    fn cabinet(&self) -> Cabinet {
        self.robot.cabinet
    }

    fn gravity_vector(&self) -> [f64; 3] {
        self.robot.gravity
    }

    fn tcp(&self) -> [f64; 3] {
        self.robot.tcp
    }

    fn default_payload(&self) -> Payload {
        self.robot.payload
    }

    fn mass_matrix(
        &self,
        q: &[f64],
        payload: &Payload,
        b: &mut [f64],
    ) -> Result<(), DimensionError> {
        let n = self.robot.dof();
        check_len("b", b.len(), n * n)?;
        let (chain, bodies) = self.state(q, payload)?;
        dynamics::mass_matrix(&chain, &bodies, b);
        Ok(())
    }

    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        payload: &Payload,
        c: &mut [f64],
    ) -> Result<(), DimensionError> {
        let n = self.robot.dof();
        check_len("qd", qd.len(), n)?;
        check_len("c", c.len(), n * n)?;
        let (chain, bodies) = self.state(q, payload)?;
        let nn = n * n;
        let mut db = vec![0.0; n * nn];
        for k in 0..n {
            dynamics::mass_matrix_derivative(&chain, &bodies, k, &mut db[k * nn..(k + 1) * nn]);
        }
        dynamics::christoffel(n, &db, qd, c);
        Ok(())
    }

    fn gravity(&self, q: &[f64], payload: &Payload, g: &mut [f64]) -> Result<(), DimensionError> {
        let n = self.robot.dof();
        check_len("g", g.len(), n)?;
        let (chain, bodies) = self.state(q, payload)?;
        let zero = vec![0.0; n];
        dynamics::rnea(&chain, &bodies, &zero, &zero, &self.gravity, g);
        Ok(())
    }

    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        let n = self.robot.dof();
        check_len("qd", qd.len(), n)?;
        check_len("qdd", qdd.len(), n)?;
        check_len("tau", tau.len(), n)?;
        let (chain, bodies) = self.state(q, payload)?;
        dynamics::rnea(&chain, &bodies, qd, qdd, &self.gravity, tau);
        Ok(())
    }

    fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> Result<(), DimensionError> {
        check_len("q", q.len(), self.robot.dof())?;
        let chain = kinematics::chain(&self.robot, q);
        let last = chain
            .frames
            .last()
            .copied()
            .unwrap_or_else(kinematics::Pose3::identity);
        for (r, row) in t.iter_mut().enumerate().take(3) {
            for (c, v) in row.iter_mut().enumerate().take(3) {
                *v = last.r[(r, c)];
            }
            row[3] = last.p[r];
        }
        t[3] = [0.0, 0.0, 0.0, 1.0];
        Ok(())
    }

    fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> Result<(), DimensionError> {
        let n = self.robot.dof();
        check_len("q", q.len(), n)?;
        check_len("qd", qd.len(), n)?;
        let chain = kinematics::chain(&self.robot, q);
        let p = self.tcp_point(&chain);
        let mut vel = Vector3::zeros();
        for (((z, o), &slides), &qdj) in chain.z.iter().zip(&chain.o).zip(&chain.prismatic).zip(qd)
        {
            vel += if slides { *z } else { z.cross(&(p - o)) } * qdj;
        }
        *v = vel.into();
        Ok(())
    }
    fn regressor(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64],
    ) -> Result<(), robot_core::RegressorError> {
        NumericModel::regressor(self, q, qd, qdd, y).map_err(Into::into)
    }
    /// Interprets the symbolic derivation's exact derivatives ([`crate::derive::derive`], the
    /// expressions `robot!` compiles): tens of microseconds per call, not a hot path.
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) -> Result<(), robot_core::DerivativesError> {
        let n = self.robot.dof();
        check_len("q", q.len(), n)?;
        check_len("qd", qd.len(), n)?;
        check_len("qdd", qdd.len(), n)?;
        check_len("tau", tau.len(), n)?;
        check_len("dtau_dq", dtau_dq.len(), n * n)?;
        check_len("dtau_dqd", dtau_dqd.len(), n * n)?;
        let dy = self
            .derived
            .0
            .get_or_init(|| Box::new(crate::derive::derive(&self.robot)));
        let all = dy.eval(
            &dy.inverse_dynamics_derivatives(),
            q,
            qd,
            qdd,
            payload,
            &[0.0; 7],
        );
        let (t, rest) = all.split_at(n);
        let (dq, dqd) = rest.split_at(n * n);
        tau.copy_from_slice(t);
        dtau_dq.copy_from_slice(dq);
        dtau_dqd.copy_from_slice(dqd);
        Ok(())
    }
}
