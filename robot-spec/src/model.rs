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

/// A constant rigid transform: `p' = rot * p + trans` (a frame's axes, as columns of `rot`,
/// and its origin `trans`, in the coordinates of the frame it is given in).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose3 {
    /// Rotation, row-major.
    pub rot: [[f64; 3]; 3],
    /// Translation, m.
    pub trans: [f64; 3],
}

impl Pose3 {
    /// The identity.
    pub const IDENTITY: Pose3 = Pose3 {
        rot: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        trans: [0.0; 3],
    };

    /// `rot * p + trans`.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.rot;
        [0, 1, 2].map(|k| r[k][0] * p[0] + r[k][1] * p[1] + r[k][2] * p[2] + self.trans[k])
    }

    /// `self * other`: `other` given in `self`'s frame, expressed in the frame `self` is
    /// given in.
    pub fn compose(&self, other: &Pose3) -> Pose3 {
        let (a, b) = (&self.rot, &other.rot);
        let rot = [0, 1, 2].map(|i| [0, 1, 2].map(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()));
        let r = &self.rot;
        let t = other.trans;
        let trans =
            [0, 1, 2].map(|k| r[k][0] * t[0] + r[k][1] * t[1] + r[k][2] * t[2] + self.trans[k]);
        Pose3 { rot, trans }
    }

    /// Roll, pitch, yaw of `rot` in URDF's convention, `rot = Rz(yaw) Ry(pitch) Rx(roll)`,
    /// rad, pitch in `[-pi/2, pi/2]`; at pitch `+-pi/2` (where only `yaw -+ roll` is
    /// defined) roll is 0.
    pub fn rpy(&self) -> [f64; 3] {
        let r = &self.rot;
        let cp = r[0][0].hypot(r[1][0]);
        let pitch = (-r[2][0]).atan2(cp);
        if cp < 1e-12 {
            [0.0, pitch, (-r[0][1]).atan2(r[1][1])]
        } else {
            [r[2][1].atan2(r[2][2]), pitch, r[1][0].atan2(r[0][0])]
        }
    }

    /// The inverse transform (`rot` is a rotation).
    pub fn inverse(&self) -> Pose3 {
        let rot = [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.rot[j][i]));
        let t = self.trans;
        let trans = [0, 1, 2].map(|k| -(rot[k][0] * t[0] + rot[k][1] * t[1] + rot[k][2] * t[2]));
        Pose3 { rot, trans }
    }
}

/// How a joint moves its link, along or about the `z` axis of its joint frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation by `q_i` rad (every DH joint).
    #[default]
    Revolute,
    /// Translation by `q_i` m (a URDF `prismatic` joint): joint torque, speed and limits are
    /// then a force in N, a speed in m/s and positions in m, and a drive's `gear_ratio` is
    /// motor radians per metre of travel (`2 pi / lead`, from the description's `lead`: m
    /// of travel per motor turn).
    Prismatic,
}

/// A joint's frames given directly rather than by a DH row (a robot read from URDF): the
/// joint frame `J_i` turns about (or slides along) its own `z` axis,
/// `J_i = J_{i-1} * pre * Rz(q_i)` (or `Tz(q_i)`), and the link frame (the frame the link's
/// mass properties, and for the last joint the payload and the tool centre point, are given
/// in) is `J_i * link`. `J_0` is the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointFrame {
    /// Joint frame `i` at `q_i = 0` in joint frame `i - 1`.
    pub pre: Pose3,
    /// Link frame `i` in joint frame `i`.
    pub link: Pose3,
    /// Revolute or prismatic.
    pub kind: JointKind,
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
    /// The joint's frames when the description gives them directly (URDF), `None` for a DH
    /// row. With a frame, `a`, `alpha`, `d` and `theta_offset` are 0 and unused, and so is
    /// the robot's [`DhConvention`].
    pub frame: Option<JointFrame>,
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
    /// DH convention of the joint table (unused when the joints carry their frames, see
    /// [`Joint::frame`]).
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

    /// True when some joint is prismatic (only a robot from URDF can have one).
    pub fn has_prismatic_joints(&self) -> bool {
        self.joints
            .iter()
            .any(|j| j.frame.is_some_and(|f| f.kind == JointKind::Prismatic))
    }

    /// True when the joints are given by their frames (a robot read from URDF) rather than by
    /// a DH table.
    pub fn has_joint_frames(&self) -> bool {
        self.joints.iter().any(|j| j.frame.is_some())
    }

    /// Total mass of the moving links, kg (without payload).
    pub fn moving_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.link.mass).sum()
    }
}
