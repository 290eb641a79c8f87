//! Dynamics from the chain geometry: B(q) and its exact derivatives from link Jacobians,
//! recursive Newton-Euler, energies.

use nalgebra::{Matrix3, Vector3};

use super::kinematics::{ChainPose, WorldBody};

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Column `j` of the linear Jacobian of the centre of mass `p` of a link moved by joint `j`:
/// `z_j x (p - o_j)`, or `z_j` for a prismatic joint.
fn jv_column(chain: &ChainPose, j: usize, p: &Vector3<f64>) -> Vector3<f64> {
    if chain.prismatic[j] {
        chain.z[j]
    } else {
        chain.z[j].cross(&(p - chain.o[j]))
    }
}

/// Column `j` of the angular Jacobian: `z_j`, or zero for a prismatic joint.
fn jw_column(chain: &ChainPose, j: usize) -> Vector3<f64> {
    if chain.prismatic[j] {
        Vector3::zeros()
    } else {
        chain.z[j]
    }
}

/// `B = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i` (base-frame inertias), row-major into `b`.
pub(crate) fn mass_matrix(chain: &ChainPose, bodies: &[WorldBody], b: &mut [f64]) {
    let n = bodies.len();
    b.fill(0.0);
    let mut u = vec![Vector3::zeros(); n];
    for (i, body) in bodies.iter().enumerate() {
        for (j, uj) in u.iter_mut().enumerate().take(i + 1) {
            *uj = jv_column(chain, j, &body.com);
        }
        for j in 0..=i {
            let iz = body.inertia * jw_column(chain, j);
            for l in 0..=i {
                b[j * n + l] += body.mass * u[j].dot(&u[l]) + jw_column(chain, l).dot(&iz);
            }
        }
    }
}

/// `dB/dq_k`, exactly, by differentiating the terms of [`mass_matrix`]: every vector fixed
/// to a body that a revolute joint `k` moves turns about `z_k`, so `dz/dq_k = z_k x z` for
/// directions, `z_k x (p - o_k)` for points and `[z_k] I - I [z_k]` for base-frame inertia
/// tensors; a prismatic joint `k` moves points by `z_k` and turns nothing.
pub(crate) fn mass_matrix_derivative(
    chain: &ChainPose,
    bodies: &[WorldBody],
    k: usize,
    db: &mut [f64],
) {
    let n = bodies.len();
    db.fill(0.0);
    let zk = chain.z[k];
    let slides = chain.prismatic[k];
    let s = skew(&zk);
    let mut u = vec![Vector3::zeros(); n];
    let mut du = vec![Vector3::zeros(); n];
    let mut dz = vec![Vector3::zeros(); n];
    let w: Vec<Vector3<f64>> = (0..n).map(|j| jw_column(chain, j)).collect();
    // Links before k do not move with q_k.
    for (i, body) in bodies.iter().enumerate().skip(k) {
        let (dp, di) = if slides {
            (zk, Matrix3::zeros())
        } else {
            (
                zk.cross(&(body.com - chain.o[k])),
                s * body.inertia - body.inertia * s,
            )
        };
        for j in 0..=i {
            u[j] = jv_column(chain, j, &body.com);
            if k < j {
                if slides {
                    // Axis j, its point and the centre of mass all move by z_k: nothing turns.
                    dz[j] = Vector3::zeros();
                    du[j] = Vector3::zeros();
                } else {
                    // Axis j, its point and the centre of mass all turn about z_k.
                    dz[j] = zk.cross(&w[j]);
                    du[j] = zk.cross(&u[j]);
                }
            } else {
                // Axis j sits on a body before joint k; only the centre of mass moves.
                dz[j] = Vector3::zeros();
                du[j] = if chain.prismatic[j] {
                    Vector3::zeros()
                } else {
                    chain.z[j].cross(&dp)
                };
            }
        }
        for j in 0..=i {
            let iz = body.inertia * w[j];
            let diz = di * w[j];
            let idz = body.inertia * dz[j];
            for l in 0..=i {
                let zl = w[l];
                db[j * n + l] += body.mass * (du[j].dot(&u[l]) + u[j].dot(&du[l]))
                    + dz[l].dot(&iz)
                    + zl.dot(&diz)
                    + zl.dot(&idz);
            }
        }
    }
}

/// Christoffel-form `C` from all `dB/dq_k` (`db[k * n * n ..]`):
/// `C_ij = 1/2 sum_k (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i) qd_k`.
pub(crate) fn christoffel(n: usize, db: &[f64], qd: &[f64], c: &mut [f64]) {
    let nn = n * n;
    for i in 0..n {
        for j in 0..n {
            let mut sum = 0.0;
            for (k, &qdk) in qd.iter().enumerate() {
                sum += (db[k * nn + i * n + j] + db[j * nn + i * n + k] - db[i * nn + j * n + k])
                    * qdk;
            }
            c[i * n + j] = 0.5 * sum;
        }
    }
}

/// Angular velocity of each link and linear velocity of its centre of mass, base
/// coordinates, by the forward velocity recursion (independent of the Jacobians above).
pub(crate) fn link_velocities(
    chain: &ChainPose,
    bodies: &[WorldBody],
    qd: &[f64],
) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let mut out = Vec::with_capacity(bodies.len());
    let mut w = Vector3::zeros();
    // Velocity of the previous link's reference point `o_prev`.
    let mut v_ref = Vector3::zeros();
    let mut o_prev = Vector3::zeros();
    for (i, body) in bodies.iter().enumerate() {
        // o_i as a point of link i-1; on a revolute joint's axis it has the same velocity in
        // link i, along a prismatic one it slides.
        let mut v_oi = v_ref + w.cross(&(chain.o[i] - o_prev));
        if chain.prismatic[i] {
            v_oi += chain.z[i] * qd[i];
        } else {
            w += chain.z[i] * qd[i];
        }
        let v_c = v_oi + w.cross(&(body.com - chain.o[i]));
        out.push((w, v_c));
        v_ref = v_oi;
        o_prev = chain.o[i];
    }
    out
}

/// Recursive Newton-Euler in base coordinates. Gravity enters as an upward acceleration
/// `-gravity` of the base. Writes `tau` (length n).
pub(crate) fn rnea(
    chain: &ChainPose,
    bodies: &[WorldBody],
    qd: &[f64],
    qdd: &[f64],
    gravity: &Vector3<f64>,
    tau: &mut [f64],
) {
    let n = bodies.len();
    // Per link: (centre-of-mass acceleration, angular velocity, angular acceleration).
    let mut acc = Vec::with_capacity(n);
    let mut w = Vector3::zeros();
    let mut wd = Vector3::zeros();
    let mut a_ref = -gravity;
    let mut o_prev = Vector3::zeros();
    for (i, body) in bodies.iter().enumerate() {
        let r = chain.o[i] - o_prev;
        // Acceleration of o_i as a point of link i-1; a point on the joint axis has no
        // relative velocity or acceleration, so it is also o_i's acceleration in link i.
        let mut a_oi = a_ref + wd.cross(&r) + w.cross(&w.cross(&r));
        let z = chain.z[i];
        if chain.prismatic[i] {
            // o_i slides along z_i, fixed in link i-1: relative and Coriolis acceleration.
            a_oi += z * qdd[i] + w.cross(&z) * (2.0 * qd[i]);
        } else {
            // z_i is fixed in link i-1, so dz_i/dt = w_{i-1} x z_i.
            wd += z * qdd[i] + w.cross(&z) * qd[i];
            w += z * qd[i];
        }
        let rc = body.com - chain.o[i];
        let a_c = a_oi + wd.cross(&rc) + w.cross(&w.cross(&rc));
        acc.push((a_c, w, wd));
        a_ref = a_oi;
        o_prev = chain.o[i];
    }
    // Force and moment (about o_{i+1}) that link i exerts on link i+1.
    let mut f_next = Vector3::zeros();
    let mut m_next = Vector3::zeros();
    for i in (0..n).rev() {
        let body = &bodies[i];
        let (a_c, w, wd) = acc[i];
        let f = body.mass * a_c + f_next;
        let oi = chain.o[i];
        let mut m = body.inertia * wd
            + w.cross(&(body.inertia * w))
            + (body.com - oi).cross(&(body.mass * a_c))
            + m_next;
        if i + 1 < n {
            m += (chain.o[i + 1] - oi).cross(&f_next);
        }
        // A prismatic joint carries the force along its axis, a revolute one the moment.
        tau[i] = if chain.prismatic[i] {
            chain.z[i].dot(&f)
        } else {
            chain.z[i].dot(&m)
        };
        f_next = f;
        m_next = m;
    }
}

/// `E_k = sum_i 1/2 m_i |v_ci|^2 + 1/2 w_i^T I_i w_i` from the link velocities.
pub(crate) fn kinetic_energy(chain: &ChainPose, bodies: &[WorldBody], qd: &[f64]) -> f64 {
    link_velocities(chain, bodies, qd)
        .iter()
        .zip(bodies)
        .map(|((w, v), b)| 0.5 * (b.mass * v.norm_squared() + w.dot(&(b.inertia * w))))
        .sum()
}

/// `E_p = - sum_i m_i g0^T p_ci`.
pub(crate) fn potential_energy(bodies: &[WorldBody], gravity: &Vector3<f64>) -> f64 {
    -bodies
        .iter()
        .map(|b| b.mass * gravity.dot(&b.com))
        .sum::<f64>()
}
