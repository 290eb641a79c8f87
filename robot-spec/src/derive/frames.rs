//! The joint chain in joint frames, and small symbolic vector helpers.
//!
//! Both DH conventions and the joint frames of a URDF robot are brought to one form: joint
//! `i` rotates about (a prismatic joint slides along) the z axis of its own *joint frame*
//! `J_i`, and `J_i = J_{i-1} * P_i * Rz(theta_i)` (or `* Tz(q_i)`) with a constant transform
//! `P_i`:
//! - modified DH: `P_i = Rx(alpha_i) Tx(a_i) Tz(d_i)` (`Tz` commutes with `Rz`), and `J_i` is
//!   DH frame `i` itself;
//! - standard DH: DH frame `i` is `J_i * X_i` with `X_i = Tz(d_i) Tx(a_i) Rx(alpha_i)`, so
//!   `P_1 = I`, `P_i = X_{i-1}`, and the last link, the payload and the tool carry `X_n`;
//! - URDF: `P_i` and the link frame are [`crate::model::JointFrame`]'s `pre` and `link`.
//!
//! Each link's mass properties are moved into its joint frame once, numerically, so that the
//! recursions always rotate about `z`: `omega_i = R^T omega_{i-1} + qd_i z` costs four
//! products and two sums instead of a full 3x3 product.

use crate::model::{DhConvention, JointKind, Robot};
use crate::sym::{Arena, Id};

/// A symbolic 3-vector.
pub type V3 = [Id; 3];

/// `cos` and `sin` of a constant DH angle, exact for multiples of pi/2 (within 1e-12 rad), so
/// that terms multiplied by them vanish from the expressions instead of carrying `6e-17`.
pub fn exact_cos_sin(alpha: f64) -> (f64, f64) {
    let quarter = alpha / std::f64::consts::FRAC_PI_2;
    let k = quarter.round();
    if (alpha - k * std::f64::consts::FRAC_PI_2).abs() < 1e-12 {
        match (k as i64).rem_euclid(4) {
            0 => (1.0, 0.0),
            1 => (0.0, 1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, -1.0),
        }
    } else {
        (alpha.cos(), alpha.sin())
    }
}

pub use crate::model::Pose3;

fn rx(c: f64, s: f64) -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

/// The chain: `pre[i]` is `P_i`, `tail` is `X_n` (identity for modified DH), and
/// `body_frame[i]` maps DH-frame-`i` coordinates to joint-frame-`i` coordinates.
pub struct JointFrames {
    /// `P_i` per joint.
    pub pre: Vec<Pose3>,
    /// DH frame `i` in joint frame `i`, per joint.
    pub body_frame: Vec<Pose3>,
    /// True for a prismatic joint (only a robot with joint frames has one).
    pub prismatic: Vec<bool>,
}

impl JointFrames {
    /// The chain of `robot`.
    pub fn new(robot: &Robot) -> JointFrames {
        let n = robot.joints.len();
        let mut pre = Vec::with_capacity(n);
        let mut body_frame = Vec::with_capacity(n);
        let mut prismatic = vec![false; n];
        if robot.has_joint_frames() {
            for (i, j) in robot.joints.iter().enumerate() {
                let f = j.frame.unwrap_or(crate::model::JointFrame {
                    pre: Pose3::IDENTITY,
                    link: Pose3::IDENTITY,
                    kind: JointKind::Revolute,
                });
                pre.push(f.pre);
                body_frame.push(f.link);
                prismatic[i] = f.kind == JointKind::Prismatic;
            }
            return JointFrames {
                pre,
                body_frame,
                prismatic,
            };
        }
        match robot.convention {
            DhConvention::Modified => {
                for j in &robot.joints {
                    let (c, s) = exact_cos_sin(j.alpha);
                    pre.push(Pose3 {
                        rot: rx(c, s),
                        trans: [j.a, -s * j.d, c * j.d],
                    });
                    body_frame.push(Pose3::IDENTITY);
                }
            }
            DhConvention::Standard => {
                let mut prev = Pose3::IDENTITY;
                for j in &robot.joints {
                    let (c, s) = exact_cos_sin(j.alpha);
                    let x = Pose3 {
                        rot: rx(c, s),
                        trans: [j.a, 0.0, j.d],
                    };
                    pre.push(prev);
                    body_frame.push(x);
                    prev = x;
                }
            }
        }
        JointFrames {
            pre,
            body_frame,
            prismatic,
        }
    }
}

/// `m * v` for a constant matrix.
pub fn cmat_vec(a: &mut Arena, m: &[[f64; 3]; 3], v: V3) -> V3 {
    [0, 1, 2].map(|r| {
        let t: Vec<Id> = (0..3)
            .map(|k| {
                let c = a.constant(m[r][k]);
                a.mul(c, v[k])
            })
            .collect();
        a.sum_all(&t)
    })
}

/// `m^T * v` for a constant matrix.
pub fn cmat_t_vec(a: &mut Arena, m: &[[f64; 3]; 3], v: V3) -> V3 {
    let mt = [0, 1, 2].map(|r| [0, 1, 2].map(|k| m[k][r]));
    cmat_vec(a, &mt, v)
}

/// A symbolic 3x3 matrix, row-major.
pub type M3 = [[Id; 3]; 3];

/// `r * m` for a constant matrix `m`.
pub fn mat_cmat(a: &mut Arena, r: &M3, m: &[[f64; 3]; 3]) -> M3 {
    [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            let t: Vec<Id> = (0..3)
                .map(|k| {
                    let c = a.constant(m[k][j]);
                    a.mul(r[i][k], c)
                })
                .collect();
            a.sum_all(&t)
        })
    })
}

/// `r * Rz(theta)`: columns 0 and 1 mix, column 2 stays.
pub fn mat_rz(a: &mut Arena, r: &M3, s: Id, c: Id) -> M3 {
    [0, 1, 2].map(|k| {
        let x0 = a.mul(r[k][0], c);
        let x1 = a.mul(r[k][1], s);
        let y0 = a.mul(r[k][0], s);
        let y1 = a.mul(r[k][1], c);
        [a.sum(x0, x1), a.sub(y1, y0), r[k][2]]
    })
}

/// `Rz(theta)^T v = [c v0 + s v1, -s v0 + c v1, v2]`.
pub fn rz_t(a: &mut Arena, s: Id, c: Id, v: V3) -> V3 {
    let x0 = a.mul(c, v[0]);
    let x1 = a.mul(s, v[1]);
    let y0 = a.mul(s, v[0]);
    let y1 = a.mul(c, v[1]);
    [a.sum(x0, x1), a.sub(y1, y0), v[2]]
}

/// `Rz(theta) v = [c v0 - s v1, s v0 + c v1, v2]`.
pub fn rz(a: &mut Arena, s: Id, c: Id, v: V3) -> V3 {
    let x0 = a.mul(c, v[0]);
    let x1 = a.mul(s, v[1]);
    let y0 = a.mul(s, v[0]);
    let y1 = a.mul(c, v[1]);
    [a.sub(x0, x1), a.sum(y0, y1), v[2]]
}

/// `u x v`.
pub fn cross(a: &mut Arena, u: V3, v: V3) -> V3 {
    [(1, 2), (2, 0), (0, 1)].map(|(i, j)| {
        let p = a.mul(u[i], v[j]);
        let q = a.mul(u[j], v[i]);
        a.sub(p, q)
    })
}

/// `u + v`.
pub fn add3(a: &mut Arena, u: V3, v: V3) -> V3 {
    [0, 1, 2].map(|k| a.sum(u[k], v[k]))
}

/// `s * v`.
pub fn scale3(a: &mut Arena, s: Id, v: V3) -> V3 {
    [0, 1, 2].map(|k| a.mul(s, v[k]))
}

/// A constant vector.
pub fn const3(a: &mut Arena, v: [f64; 3]) -> V3 {
    v.map(|x| a.constant(x))
}
