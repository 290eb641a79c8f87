//! The validated robot: what every later phase works from. Built only by
//! [`crate::validate`], so every value here has passed the physics checks.

use robot_core::{Cabinet, Drive, Inertia, JointFriction, JointLimits, Payload};

/// Which Denavit-Hartenberg convention the joint table uses (MODEL.md section 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal): `T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`.
    Standard,
    /// Modified (Craig, proximal): `T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`.
    /// Joint `i`'s `a` and `alpha` fields hold `a_{i-1}` and `alpha_{i-1}` (the row of joint `i`
    /// in Craig's table).
    Modified,
}

/// The rigid body moved by one joint, attached to that joint's frame `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in frame `i`, m.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, frame-`i` axes, kg m^2.
    pub inertia: Inertia,
}

/// One revolute joint with the link it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// DH `a`, m (`a_{i-1}` for modified DH).
    pub a: f64,
    /// DH `alpha`, rad (`alpha_{i-1}` for modified DH).
    pub alpha: f64,
    /// DH `d`, m.
    pub d: f64,
    /// Offset: `theta_i = q_i + theta_offset`, rad.
    pub theta_offset: f64,
    /// Position, speed and acceleration limits.
    pub limits: JointLimits,
    /// The link this joint moves.
    pub link: Link,
    /// The drive, or `None` for an ideal torque source.
    pub drive: Option<Drive>,
    /// Joint-side friction ([`JointFriction::ZERO`] when the description gives none).
    pub friction: JointFriction,
}

/// A named joint configuration, rad.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Pose name.
    pub name: String,
    /// Joint values, one per joint, rad.
    pub q: Vec<f64>,
}

/// A validated robot description.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// Robot name (an identifier: the generated type is named after it).
    pub name: String,
    /// DH convention of the joint table.
    pub convention: DhConvention,
    /// Gravity acceleration in the base frame, m/s^2.
    pub gravity: [f64; 3],
    /// Joints, base to tool (at least one).
    pub joints: Vec<Joint>,
    /// Cabinet data (DC bus, auxiliary power).
    pub cabinet: Cabinet,
    /// Payload declared in the description ([`Payload::NONE`] when absent).
    pub payload: Payload,
    /// Tool centre point in the last frame, m.
    pub tcp: [f64; 3],
    /// Named poses, in file order.
    pub poses: Vec<Pose>,
}

impl Robot {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The named pose, if the description has it.
    pub fn pose(&self, name: &str) -> Option<&Pose> {
        self.poses.iter().find(|p| p.name == name)
    }

    /// Total mass of the moving links, kg (without payload).
    pub fn moving_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.link.mass).sum()
    }
}
