//! The regressor `Y(q, qd, qdd)` as expressions: `tau = Y pi` with the parameters of
//! [`crate::numeric::regressor`] (per joint `m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ` about the
//! origin of link frame `i`, in its axes, then `Ia, Fv, Fc`), `n x 13 n` row-major.
//!
//! Built from the Newton-Euler equations directly rather than by differentiating `tau`: the
//! outward pass of the Newton-Euler inverse dynamics (`Model::rnea`) gives each link's
//! angular velocity `w`, angular acceleration `wd` and origin acceleration `a` in joint frame
//! `i`; a unit parameter of link `i` (moved into joint frame `i` numerically, by the link
//! frame's constant pose) has the wrench `f = m a + wd x h + w x (w x h)`,
//! `n = I wd + w x (I w) + h x a` about the joint frame's origin, most of whose terms vanish
//! (the unit parameter's other entries are zero constants, folded away). Joint `j <= i`
//! carries `z . n + (z x r) . f` of it, or `z . f` for a prismatic joint, with `z` joint `j`'s
//! axis and `r` the offset from joint `j`'s origin to joint frame `i`'s, both in joint frame
//! `i` axes: one rotation per pair `j <= i` (shared by the ten parameters), then a dot product
//! per entry.
//!
//! The rotor and viscous columns are `qdd_i` and `qd_i`; the Coulomb column `sign(qd_i)` is
//! not an expression of the arena (it has no sign function), so its entries are the constant
//! 0 here and the code generator writes `sign(qd_i)` into them.

use super::Model;
use super::body_wrench;
use super::frames::{V3, add3, cmat_t_vec, cross};
use crate::sym::{Arena, Id};

/// Parameters per joint (as [`crate::numeric::regressor::PER_JOINT`]).
pub const PER_JOINT: usize = 13;

/// Column of the Coulomb friction within a joint's parameters, whose entries the code
/// generator fills with `sign(qd_i)`.
pub const COULOMB: usize = 12;

/// The 10 unit parameters of a link given in frame `X` (`X = J (rot, trans)` in joint frame
/// `J`), as mass properties about `J`'s origin in `J`'s axes: `(m, h, I)` with `I` as
/// `[xx, yy, zz, xy, xz, yz]`. Parallel axes between two points that are not the centre of
/// mass: `I_J = R I_X R^T + m (|t|^2 E - t t^T) + 2 (t . g) E - (t g^T + g t^T)`, `g = R h_X`.
fn unit_bodies(rot: &[[f64; 3]; 3], t: [f64; 3]) -> [(f64, [f64; 3], [f64; 6]); 10] {
    let mut out = [(0.0, [0.0; 3], [0.0; 6]); 10];
    for (k, slot) in out.iter_mut().enumerate() {
        let mut pi = [0.0; 10];
        pi[k] = 1.0;
        let m = pi[0];
        let hx = [pi[1], pi[2], pi[3]];
        let ix = [
            [pi[4], pi[5], pi[6]],
            [pi[5], pi[7], pi[8]],
            [pi[6], pi[8], pi[9]],
        ];
        let g: [f64; 3] = [0, 1, 2].map(|r| (0..3).map(|c| rot[r][c] * hx[c]).sum());
        let h = [0, 1, 2].map(|r| g[r] + m * t[r]);
        let tt: f64 = t.iter().map(|x| x * x).sum();
        let tg: f64 = (0..3).map(|r| t[r] * g[r]).sum();
        let entry = |p: usize, q: usize| {
            let mut s = 0.0;
            for a in 0..3 {
                for b in 0..3 {
                    s += rot[p][a] * ix[a][b] * rot[q][b];
                }
            }
            let delta = if p == q { 1.0 } else { 0.0 };
            s + m * (tt * delta - t[p] * t[q]) + 2.0 * tg * delta - (t[p] * g[q] + g[p] * t[q])
        };
        let i6 = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)].map(|(p, q)| entry(p, q));
        *slot = (m, h, i6);
    }
    out
}

fn dot(a: &mut Arena, u: V3, v: V3) -> Id {
    let t: Vec<Id> = (0..3).map(|k| a.mul(u[k], v[k])).collect();
    a.sum_all(&t)
}

/// The regressor of `model` (module docs): `n x 13 n` row-major.
pub(super) fn regressor(a: &mut Arena, model: &Model, qd: &[Id], qdd: &[Id]) -> Vec<Id> {
    let n = model.bodies.len();
    let zero = a.constant(0.0);
    let cols = PER_JOINT * n;
    let mut y = vec![zero; n * cols];
    // The outward pass of `Model::rnea`: w, wd and the origin acceleration per joint frame.
    let mut w = [zero; 3];
    let mut wd = [zero; 3];
    let mut acc = model.gravity.map(|g| a.neg(g));
    let mut kin = Vec::with_capacity(n);
    for i in 0..n {
        let (w_i, wd_i, acc_i) = model.outward_step(a, i, (w, wd, acc), qd, qdd);
        kin.push((w_i, wd_i, acc_i));
        w = w_i;
        wd = wd_i;
        acc = acc_i;
    }
    // axes[j]: joint j's axis and the offset from its origin to the current joint frame's,
    // in the current frame's axes; advanced frame by frame as i grows.
    let one = a.constant(1.0);
    let mut axes: Vec<(V3, V3)> = Vec::with_capacity(n);
    for i in 0..n {
        if i > 0 {
            let pre = model.chain.pre[i];
            let pp = model.origin(a, i);
            for (z, r) in axes.iter_mut() {
                let zr = cmat_t_vec(a, &pre.rot, *z);
                *z = model.joint_in(a, i, zr);
                let rp = add3(a, *r, pp);
                let rr = cmat_t_vec(a, &pre.rot, rp);
                *r = model.joint_in(a, i, rr);
            }
        }
        axes.push(([zero, zero, one], [zero; 3]));
        let frame = model.chain.body_frame[i];
        let (w_i, wd_i, acc_i) = kin[i];
        for (k, (m, h, io)) in unit_bodies(&frame.rot, frame.trans).into_iter().enumerate() {
            let m = a.constant(m);
            let h = h.map(|x| a.constant(x));
            let io = io.map(|x| a.constant(x));
            let (f, mo) = body_wrench(a, (m, h, &io), (w_i, wd_i, acc_i));
            for (j, &(z, r)) in axes.iter().enumerate() {
                y[j * cols + PER_JOINT * i + k] = if model.travel[j].is_some() {
                    dot(a, z, f)
                } else {
                    let zn = dot(a, z, mo);
                    let zxr = cross(a, z, r);
                    let v = dot(a, zxr, f);
                    a.sum(zn, v)
                };
            }
        }
        y[i * cols + PER_JOINT * i + 10] = qdd[i];
        y[i * cols + PER_JOINT * i + 11] = qd[i];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::derive::tests_support::{Rng, seven_axis, six_axis};
    use crate::numeric::NumericModel;

    /// The expressions evaluate to the numeric model's regressor (with its `sign(qd)`
    /// columns, which the code generator writes), on DH robots of both conventions and on
    /// URDF robots with general frames and prismatic joints.
    #[test]
    fn expressions_are_the_numeric_regressor() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut robots = vec![six_axis(), seven_axis()];
        for p in [
            "generated/robots/kr5_arc.yaml",
            "generated/robots/panda.yaml",
            "generated/robots/urdf/ur5.urdf",
            "tests/fixtures/urdf/prismatic_arm.urdf",
        ] {
            robots.push(crate::load(&root.join(p)).unwrap());
        }
        let mut rng = Rng::new(3);
        for robot in robots {
            let n = robot.dof();
            let dy = crate::derive::derive(&robot);
            let model = NumericModel::new(robot.clone());
            let mut y = vec![0.0; n * PER_JOINT * n];
            for _ in 0..10 {
                let (q, qd, qdd) = (
                    rng.vec(n, -3.0, 3.0),
                    rng.vec(n, -2.0, 2.0),
                    rng.vec(n, -5.0, 5.0),
                );
                model.regressor(&q, &qd, &qdd, &mut y).unwrap();
                let got = dy.eval(
                    &dy.regressor,
                    &q,
                    &qd,
                    &qdd,
                    &robot_core::Payload::NONE,
                    &[0.0; 7],
                );
                let scale = y.iter().fold(1.0f64, |s, v| s.max(v.abs()));
                for (k, (g, w)) in got.iter().zip(&y).enumerate() {
                    let want = if k % (PER_JOINT * n) % PER_JOINT == COULOMB {
                        0.0
                    } else {
                        *w
                    };
                    assert!(
                        (g - want).abs() < 1e-12 * scale,
                        "{} entry {k}: {g} vs {want}",
                        robot.name
                    );
                }
            }
        }
    }
}
