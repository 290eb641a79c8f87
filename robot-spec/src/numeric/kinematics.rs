//! Link frames, joint axes and link bodies in base coordinates at one configuration.

use nalgebra::{Matrix3, Vector3};

use crate::model::{DhConvention, Joint, Robot};
use robot_core::{Inertia, Payload};

/// A rigid transform: rotation `r` and translation `p` (the frame's axes and origin in the
/// parent frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pose3 {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Pose3 {
    pub fn identity() -> Self {
        Pose3 {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }

    /// `self * other`.
    pub fn compose(&self, other: &Pose3) -> Pose3 {
        Pose3 {
            r: self.r * other.r,
            p: self.p + self.r * other.p,
        }
    }
}

fn rot_z(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn rot_x(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// `T_{i-1,i}` of one joint at joint value `q` (MODEL.md section 1).
pub(crate) fn dh_transform(convention: DhConvention, joint: &Joint, q: f64) -> Pose3 {
    let (st, ct) = (q + joint.theta_offset).sin_cos();
    let (sa, ca) = joint.alpha.sin_cos();
    match convention {
        // Rz(theta) Tz(d) Tx(a) Rx(alpha)
        DhConvention::Standard => Pose3 {
            r: rot_z(ct, st) * rot_x(ca, sa),
            p: Vector3::new(joint.a * ct, joint.a * st, joint.d),
        },
        // Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta) Tz(d)
        DhConvention::Modified => Pose3 {
            r: rot_x(ca, sa) * rot_z(ct, st),
            p: Vector3::new(joint.a, -sa * joint.d, ca * joint.d),
        },
    }
}

/// Geometry of the whole chain at one configuration, all in base coordinates.
pub(crate) struct ChainPose {
    /// `T_0i` for i = 1..n (index i-1): the frame link i is attached to.
    pub frames: Vec<Pose3>,
    /// Unit axis of joint i (index i-1).
    pub z: Vec<Vector3<f64>>,
    /// A point on the axis of joint i (index i-1). For a revolute joint it is fixed in link
    /// i-1 and lies on the rotation axis, so it has the same velocity and acceleration seen
    /// from link i-1 or i; for a prismatic joint it is the origin of joint frame i, fixed in
    /// link i.
    pub o: Vec<Vector3<f64>>,
    /// True for a prismatic joint (index i-1).
    pub prismatic: Vec<bool>,
}

impl From<&crate::model::Pose3> for Pose3 {
    fn from(t: &crate::model::Pose3) -> Pose3 {
        let r = &t.rot;
        Pose3 {
            r: Matrix3::new(
                r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
            ),
            p: Vector3::from(t.trans),
        }
    }
}

/// Frames and joint axes of `robot` at `q` (`q.len()` must be the joint count).
pub(crate) fn chain(robot: &Robot, q: &[f64]) -> ChainPose {
    let n = robot.joints.len();
    let mut frames = Vec::with_capacity(n);
    let mut z = Vec::with_capacity(n);
    let mut o = Vec::with_capacity(n);
    if robot.has_joint_frames() {
        // J_i = J_{i-1} P_i Rz(q_i) (or Tz(q_i)): the joint turns about, or slides along, its
        // own frame's z axis; the link hangs at J_i X_i.
        let mut j_prev = Pose3::identity();
        let mut prismatic = Vec::with_capacity(n);
        for (joint, &qi) in robot.joints.iter().zip(q) {
            let (pre, link, slides) =
                joint
                    .frame
                    .map_or((Pose3::identity(), Pose3::identity(), false), |f| {
                        (
                            Pose3::from(&f.pre),
                            Pose3::from(&f.link),
                            f.kind == crate::model::JointKind::Prismatic,
                        )
                    });
            let motion = if slides {
                Pose3 {
                    r: Matrix3::identity(),
                    p: Vector3::new(0.0, 0.0, qi),
                }
            } else {
                let (s, c) = (qi + joint.theta_offset).sin_cos();
                Pose3 {
                    r: rot_z(c, s),
                    p: Vector3::zeros(),
                }
            };
            let j = j_prev.compose(&pre).compose(&motion);
            z.push(j.r.column(2).into_owned());
            o.push(j.p);
            prismatic.push(slides);
            frames.push(j.compose(&link));
            j_prev = j;
        }
        return ChainPose {
            frames,
            z,
            o,
            prismatic,
        };
    }
    let mut t = Pose3::identity();
    for (joint, &qi) in robot.joints.iter().zip(q) {
        let next = t.compose(&dh_transform(robot.convention, joint, qi));
        // Standard DH: joint i turns about z_{i-1} through o_{i-1}; modified DH: about z_i
        // through o_i (rotating frame i about its own z moves neither).
        let axis_frame = match robot.convention {
            DhConvention::Standard => &t,
            DhConvention::Modified => &next,
        };
        z.push(axis_frame.r.column(2).into_owned());
        o.push(axis_frame.p);
        frames.push(next);
        t = next;
    }
    ChainPose {
        frames,
        z,
        o,
        prismatic: vec![false; n],
    }
}

/// A rigid body in the coordinates of the frame it is attached to.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LocalBody {
    pub mass: f64,
    /// Centre of mass, m.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, kg m^2.
    pub inertia: Matrix3<f64>,
}

pub(crate) fn inertia_matrix(i: &Inertia) -> Matrix3<f64> {
    Matrix3::new(i.xx, i.xy, i.xz, i.xy, i.yy, i.yz, i.xz, i.yz, i.zz)
}

/// Inertia of a point mass `m` at offset `d` from the reference point (parallel-axis term).
fn steiner(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
}

impl LocalBody {
    pub fn from_parts(mass: f64, com: [f64; 3], inertia: &Inertia) -> LocalBody {
        LocalBody {
            mass,
            com: Vector3::from(com),
            inertia: inertia_matrix(inertia),
        }
    }

    /// The single rigid body made of `self` and `other` (both in the same frame).
    pub fn merge(&self, other: &LocalBody) -> LocalBody {
        let mass = self.mass + other.mass;
        let com = if mass > 0.0 {
            (self.com * self.mass + other.com * other.mass) / mass
        } else {
            // Massless bodies: the centre of mass is immaterial, only the inertia adds.
            self.com
        };
        let inertia = self.inertia
            + steiner(self.mass, &(self.com - com))
            + other.inertia
            + steiner(other.mass, &(other.com - com));
        LocalBody { mass, com, inertia }
    }
}

/// The link bodies, base to tool, with the payload merged into the last one.
pub(crate) fn bodies(robot: &Robot, payload: &Payload) -> Vec<LocalBody> {
    let mut out: Vec<LocalBody> = robot
        .joints
        .iter()
        .map(|j| LocalBody::from_parts(j.link.mass, j.link.com, &j.link.inertia))
        .collect();
    if let Some(last) = out.last_mut()
        && !payload.is_none()
    {
        *last = last.merge(&LocalBody::from_parts(
            payload.mass,
            payload.com,
            &payload.inertia,
        ));
    }
    out
}

/// A body expressed in base coordinates at one configuration.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WorldBody {
    pub mass: f64,
    /// Centre of mass, base coordinates.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, base axes: `R I R^T`.
    pub inertia: Matrix3<f64>,
}

pub(crate) fn world_bodies(chain: &ChainPose, bodies: &[LocalBody]) -> Vec<WorldBody> {
    chain
        .frames
        .iter()
        .zip(bodies)
        .map(|(f, b)| WorldBody {
            mass: b.mass,
            com: f.p + f.r * b.com,
            inertia: f.r * b.inertia * f.r.transpose(),
        })
        .collect()
}
