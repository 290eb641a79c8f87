//! The dynamics as a linear function of the parameters: `tau = Y(q, qd, qdd) pi`, and the
//! base parameters (the combinations of `pi` that the torques determine).
//!
//! Per joint `i` (link `i`, frame `i`), [`PER_JOINT`] parameters, in this order:
//!
//! ```text
//! m, mx, my, mz, XX, XY, XZ, YY, YZ, ZZ,  Ia, Fv, Fc
//! ```
//!
//! `m` the mass; `(mx, my, mz) = m c` the first moment (centre of mass `c` in frame `i`);
//! `XX .. ZZ` the inertia tensor about the origin of frame `i`, in frame-`i` axes
//! (`I_O = I_c + m (|c|^2 E - c c^T)`); `Ia` the rotor inertia referred to the joint
//! (`N^2 Jm`); `Fv`, `Fc` viscous and Coulomb friction referred to the joint. The regressor's
//! columns for the last three are `qdd_i`, `qd_i` and `sign(qd_i)` in row `i`. With
//! [`NumericModel::standard_parameters`] (the file's values: `Fv = viscous + N^2 Bm`,
//! `Fc = coulomb + N tau_c`), `Y pi` is the torque the motor applies, referred to the joint
//! through an ideal gear, `N tau_e`; its first ten columns per joint alone give the
//! rigid-body torque of [`RobotDynamics::inverse_dynamics`].
//!
//! The regressor comes from Newton-Euler equations written about each frame's origin, which are
//! linear in `(m, m c, I_O)`: with the link's angular velocity `w`, angular acceleration `wd`
//! and the acceleration `a_O` of the frame origin `O` (gravity as an upward acceleration of the
//! base), in base coordinates, `f = m a_O + wd x (R h) + w x (w x (R h))` and
//! `n_O = R I_O R^T wd + w x (R I_O R^T w) + (R h) x a_O`; joint `j <= i` carries
//! `z_j . (n_O + (O - o_j) x f)` of it, a prismatic joint `z_j . f` (the force along its
//! axis; its link's kinematics as in the recursive Newton-Euler pass: the joint point slides
//! along `z_j` with the relative and Coriolis accelerations `z_j qdd_j + 2 w x z_j qd_j`).
//! For a prismatic joint the friction columns are in N and N s/m, `Ia` in kg.
//!
//! Base parameters ([`base_parameters`]): the regressor is stacked over random states, its
//! columns scaled to unit norm, and factored by Householder QR with column pivoting. The first
//! `r` pivots (`r` the numerical rank) are the independent columns `Y1`; every other column is
//! `Y2 = Y1 beta` (from `R11 beta = R12`), so `Y pi = Y1 (pi1 + beta pi2)`: base parameter `k`
//! is standard parameter `independent[k]` plus `beta[k][l]` times each dependent parameter `l`
//! (the regrouping), and the base regressor is `Y1`.

use nalgebra::{Matrix3, Vector3};
use robot_core::{DimensionError, Payload, RobotDynamics, check_len};

use super::NumericModel;
use super::kinematics::{self, LocalBody};

/// Parameters per joint: 10 inertial, rotor inertia, viscous and Coulomb friction.
pub const PER_JOINT: usize = 13;

/// The parameter names of one joint, in order, without the joint's suffix.
pub const NAMES: [&str; PER_JOINT] = [
    "m", "mx", "my", "mz", "XX", "XY", "XZ", "YY", "YZ", "ZZ", "Ia", "Fv", "Fc",
];

/// Index of the rotor inertia within a joint's parameters.
pub const IA: usize = 10;
/// Index of the viscous friction within a joint's parameters.
pub const FV: usize = 11;
/// Index of the Coulomb friction within a joint's parameters.
pub const FC: usize = 12;

/// The 10 inertial parameters of a body (mass, first moment and inertia about the frame
/// origin, frame axes).
fn inertial(b: &LocalBody) -> [f64; 10] {
    inertial_parameters(b.mass, b.com, b.inertia)
}

/// The 10 standard inertial parameters `(m, m c, I_o)` (the order of [`NAMES`]'s
/// first ten) of a body of mass `m` with its centre of mass at `c` and inertia `inertia_com`
/// about it, all in the frame: `I_o = I_c + m (|c|^2 1 - c c^T)` (parallel axes).
pub fn inertial_parameters(m: f64, c: Vector3<f64>, inertia_com: Matrix3<f64>) -> [f64; 10] {
    let io = inertia_com + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
    [
        m,
        m * c.x,
        m * c.y,
        m * c.z,
        io[(0, 0)],
        io[(0, 1)],
        io[(0, 2)],
        io[(1, 1)],
        io[(1, 2)],
        io[(2, 2)],
    ]
}

/// `E v` for the symmetric unit tensor of inertia parameter `k` (0 = XX .. 5 = ZZ).
fn unit_inertia(k: usize, v: &Vector3<f64>) -> Vector3<f64> {
    match k {
        0 => Vector3::new(v.x, 0.0, 0.0),
        1 => Vector3::new(v.y, v.x, 0.0),
        2 => Vector3::new(v.z, 0.0, v.x),
        3 => Vector3::new(0.0, v.y, 0.0),
        4 => Vector3::new(0.0, v.z, v.y),
        _ => Vector3::new(0.0, 0.0, v.z),
    }
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl NumericModel {
    /// The parameter names, `m_<joint>` .. `Fc_<joint>`, joint by joint.
    pub fn parameter_names(&self) -> Vec<String> {
        self.robot()
            .joints
            .iter()
            .flat_map(|j| NAMES.iter().map(move |p| format!("{p}_{}", j.name)))
            .collect()
    }

    /// The standard parameters of the file (module docs), the payload merged into the last
    /// link; `PER_JOINT * n` values.
    pub fn standard_parameters(&self, payload: &Payload) -> Vec<f64> {
        let robot = self.robot();
        let bodies = kinematics::bodies(robot, payload);
        let mut pi = Vec::with_capacity(PER_JOINT * robot.dof());
        for (j, b) in robot.joints.iter().zip(&bodies) {
            pi.extend_from_slice(&inertial(b));
            let (ia, fv, fc) = match &j.drive {
                Some(d) => {
                    let n = d.gear_ratio;
                    (
                        n * n * d.motor.j,
                        j.friction.viscous + n * n * d.motor.b,
                        j.friction.coulomb + n * d.motor.tau_c,
                    )
                }
                None => (0.0, j.friction.viscous, j.friction.coulomb),
            };
            pi.extend_from_slice(&[ia, fv, fc]);
        }
        pi
    }

    /// The regressor `Y(q, qd, qdd)`, `n x PER_JOINT n`, row-major into `y` (module docs).
    pub fn regressor(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64],
    ) -> Result<(), DimensionError> {
        let robot = self.robot();
        let n = robot.dof();
        check_len("q", q.len(), n)?;
        check_len("qd", qd.len(), n)?;
        check_len("qdd", qdd.len(), n)?;
        let cols = PER_JOINT * n;
        check_len("y", y.len(), n * cols)?;
        y.fill(0.0);
        let chain = kinematics::chain(robot, q);
        let gravity = Vector3::from(robot.gravity);
        let mut w = Vector3::zeros();
        let mut wd = Vector3::zeros();
        let mut a_ref = -gravity;
        let mut o_prev = Vector3::zeros();
        for i in 0..n {
            // The kinematic recursion of the recursive Newton-Euler pass (dynamics::rnea).
            let r = chain.o[i] - o_prev;
            let mut a_oi = a_ref + wd.cross(&r) + w.cross(&w.cross(&r));
            let z = chain.z[i];
            if chain.prismatic[i] {
                a_oi += z * qdd[i] + w.cross(&z) * (2.0 * qd[i]);
            } else {
                wd += z * qdd[i] + w.cross(&z) * qd[i];
                w += z * qd[i];
            }
            let frame = &chain.frames[i];
            let ro = frame.p - chain.o[i];
            let a_o = a_oi + wd.cross(&ro) + w.cross(&w.cross(&ro));
            a_ref = a_oi;
            o_prev = chain.o[i];
            // The wrench about O of each unit parameter, base coordinates.
            let rot = frame.r;
            let wl = rot.transpose() * w;
            let wdl = rot.transpose() * wd;
            let mut wrench = [(Vector3::zeros(), Vector3::zeros()); 10];
            wrench[0] = (a_o, Vector3::zeros());
            for k in 0..3 {
                let h = rot.column(k).into_owned();
                wrench[1 + k] = (wd.cross(&h) + w.cross(&w.cross(&h)), h.cross(&a_o));
            }
            for k in 0..6 {
                let nl = unit_inertia(k, &wdl) + wl.cross(&unit_inertia(k, &wl));
                wrench[4 + k] = (Vector3::zeros(), rot * nl);
            }
            for j in 0..=i {
                let arm = frame.p - chain.o[j];
                let zj = chain.z[j];
                let slides = chain.prismatic[j];
                for (k, (f, m)) in wrench.iter().enumerate() {
                    y[j * cols + PER_JOINT * i + k] = if slides {
                        zj.dot(f)
                    } else {
                        zj.dot(&(m + arm.cross(f)))
                    };
                }
            }
            y[i * cols + PER_JOINT * i + IA] = qdd[i];
            y[i * cols + PER_JOINT * i + FV] = qd[i];
            y[i * cols + PER_JOINT * i + FC] = sign(qd[i]);
        }
        Ok(())
    }
}

/// The base parameters of a set of standard parameters (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Names of all standard parameters.
    pub names: Vec<String>,
    /// The standard parameters (indices) whose columns are the base regressor, one per base
    /// parameter, in increasing order.
    pub independent: Vec<usize>,
    /// The standard parameters whose columns are combinations of the independent ones.
    pub dependent: Vec<usize>,
    /// `beta[k][l]`: base parameter `k` is `pi[independent[k]] + sum_l beta[k][l]
    /// pi[dependent[l]]`.
    pub beta: Vec<Vec<f64>>,
    /// The standard parameters considered whose columns vanish at every state (they affect
    /// no torque); not among `independent` or `dependent`.
    pub unexcited: Vec<usize>,
    /// Numerical rank tolerance used, relative to the largest diagonal of `R`.
    pub tolerance: f64,
}

/// Entries of `beta` below this are shown as zero in [`BaseParameters::regrouping`].
const SHOW_BELOW: f64 = 1e-9;

impl BaseParameters {
    /// Number of base parameters.
    pub fn len(&self) -> usize {
        self.independent.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.independent.is_empty()
    }

    /// The base parameter values of standard parameters `pi`.
    pub fn values(&self, pi: &[f64]) -> Vec<f64> {
        self.independent
            .iter()
            .zip(&self.beta)
            .map(|(&i, row)| {
                pi[i]
                    + row
                        .iter()
                        .zip(&self.dependent)
                        .map(|(b, &d)| b * pi[d])
                        .sum::<f64>()
            })
            .collect()
    }

    /// The base regressor from a full regressor `y` with `rows` rows: its independent
    /// columns, `rows x len()` row-major.
    pub fn base_regressor(&self, y: &[f64], rows: usize) -> Vec<f64> {
        let cols = self.names.len();
        let mut out = Vec::with_capacity(rows * self.len());
        for r in 0..rows {
            for &c in &self.independent {
                out.push(y[r * cols + c]);
            }
        }
        out
    }

    /// Each base parameter as the combination of standard parameters it stands for
    /// (`XX_a2 + 1 ZZ_a3 - 0.18 mx_a3`).
    pub fn regrouping(&self) -> Vec<String> {
        self.independent
            .iter()
            .zip(&self.beta)
            .map(|(&i, row)| {
                let mut s = self.names[i].clone();
                for (b, &d) in row.iter().zip(&self.dependent) {
                    if b.abs() > SHOW_BELOW {
                        let sgn = if *b < 0.0 { '-' } else { '+' };
                        s.push_str(&format!(" {sgn} {} {}", short(b.abs()), self.names[d]));
                    }
                }
                s
            })
            .collect()
    }
}

fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "0" {
        format!("{x:.3e}")
    } else {
        s.to_owned()
    }
}

/// A small seeded generator for the random states (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn symmetric(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next() - 1.0)
    }
}

/// Householder QR with column pivoting of the `rows x cols` row-major matrix `a` (in place):
/// returns the pivot order and `R` (`cols x cols`, upper triangular, row-major, over the
/// pivoted columns).
pub fn qr_column_pivoting(a: &mut [f64], rows: usize, cols: usize) -> (Vec<usize>, Vec<f64>) {
    let mut perm: Vec<usize> = (0..cols).collect();
    let steps = rows.min(cols);
    let mut norms: Vec<f64> = (0..cols)
        .map(|c| (0..rows).map(|r| a[r * cols + c].powi(2)).sum())
        .collect();
    for k in 0..steps {
        // Pivot: the remaining column of largest norm (recomputed, the matrices are small).
        for c in k..cols {
            norms[c] = (k..rows).map(|r| a[r * cols + c].powi(2)).sum();
        }
        let p = (k..cols)
            .max_by(|&x, &y| norms[x].total_cmp(&norms[y]))
            .unwrap_or(k);
        if p != k {
            for r in 0..rows {
                a.swap(r * cols + k, r * cols + p);
            }
            perm.swap(k, p);
            norms.swap(k, p);
        }
        let alpha = norms[k].sqrt();
        if alpha == 0.0 {
            continue;
        }
        let x0 = a[k * cols + k];
        let beta = if x0 >= 0.0 { -alpha } else { alpha };
        // v = x - beta e1, H = I - 2 v v^T / v^T v.
        let mut v: Vec<f64> = (k..rows).map(|r| a[r * cols + k]).collect();
        v[0] -= beta;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        for c in k..cols {
            let dot: f64 = (k..rows).map(|r| v[r - k] * a[r * cols + c]).sum();
            let f = 2.0 * dot / vv;
            for r in k..rows {
                a[r * cols + c] -= f * v[r - k];
            }
        }
    }
    let mut r_mat = vec![0.0; cols * cols];
    for i in 0..steps {
        for j in i..cols {
            r_mat[i * cols + j] = a[i * cols + j];
        }
    }
    (perm, r_mat)
}

/// The base parameters of `model` among the standard parameters `considered` (indices into
/// [`NumericModel::parameter_names`]; e.g. without the `Ia` columns for torque-sensor data),
/// from the regressor at `states` random states (`q` uniform in `[-pi, pi]`, `qd`, `qdd`
/// uniform in `[-2, 2]`) drawn from `seed`. Rank tolerance `1e-8` of the largest pivot of the
/// unit-norm columns.
pub fn base_parameters(
    model: &NumericModel,
    considered: &[usize],
    states: usize,
    seed: u64,
) -> BaseParameters {
    let n = model.dof();
    let all = PER_JOINT * n;
    let names = model.parameter_names();
    let mut rng = Rng(seed);
    let rows = states * n;
    let mut y = vec![0.0; n * all];
    let m = considered.len();
    let mut w = vec![0.0; rows * m];
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for s in 0..states {
        for j in 0..n {
            q[j] = rng.symmetric(core::f64::consts::PI);
            qd[j] = rng.symmetric(2.0);
            qdd[j] = rng.symmetric(2.0);
        }
        // Lengths are the model's own.
        let _ = model.regressor(&q, &qd, &qdd, &mut y);
        for r in 0..n {
            for (c, &col) in considered.iter().enumerate() {
                w[(s * n + r) * m + c] = y[r * all + col];
            }
        }
    }
    let scale: Vec<f64> = (0..m)
        .map(|c| (0..rows).map(|r| w[r * m + c].powi(2)).sum::<f64>().sqrt())
        .collect();
    let biggest = scale.iter().copied().fold(0.0, f64::max);
    let excited: Vec<usize> = (0..m).filter(|&c| scale[c] > 1e-12 * biggest).collect();
    let unexcited: Vec<usize> = (0..m)
        .filter(|c| !excited.contains(c))
        .map(|c| considered[c])
        .collect();
    let me = excited.len();
    let mut a = vec![0.0; rows * me];
    for r in 0..rows {
        for (k, &c) in excited.iter().enumerate() {
            a[r * me + k] = w[r * m + c] / scale[c];
        }
    }
    let (perm, rm) = qr_column_pivoting(&mut a, rows, me);
    let tolerance = 1e-8;
    let r00 = rm.first().map_or(0.0, |v| v.abs());
    let rank = (0..me.min(rows))
        .take_while(|&k| rm[k * me + k].abs() > tolerance * r00)
        .count();
    // beta_s = R11^-1 R12 (scaled columns), by back substitution.
    let dep = me - rank;
    let mut beta_s = vec![vec![0.0; dep]; rank];
    for l in 0..dep {
        for k in (0..rank).rev() {
            let mut s = rm[k * me + rank + l];
            for i in k + 1..rank {
                s -= rm[k * me + i] * beta_s[i][l];
            }
            beta_s[k][l] = s / rm[k * me + k];
        }
    }
    let col = |k: usize| excited[perm[k]];
    let independent: Vec<usize> = (0..rank).map(|k| considered[col(k)]).collect();
    let dependent: Vec<usize> = (rank..me).map(|k| considered[col(k)]).collect();
    // Unscaled: Y2 = Y1 beta with beta[k][l] = beta_s[k][l] * d2[l] / d1[k].
    let beta = (0..rank)
        .map(|k| {
            (0..dep)
                .map(|l| beta_s[k][l] * scale[col(rank + l)] / scale[col(k)])
                .collect()
        })
        .collect();
    // In the standard parameters' order, for reading.
    let beta: Vec<Vec<f64>> = beta;
    let mut rows: Vec<usize> = (0..rank).collect();
    rows.sort_by_key(|&k| independent[k]);
    let mut colsd: Vec<usize> = (0..dep).collect();
    colsd.sort_by_key(|&l| dependent[l]);
    BaseParameters {
        names,
        independent: rows.iter().map(|&k| independent[k]).collect(),
        dependent: colsd.iter().map(|&l| dependent[l]).collect(),
        beta: rows
            .iter()
            .map(|&k| colsd.iter().map(|&l| beta[k][l]).collect())
            .collect(),
        unexcited,
        tolerance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn qr_reproduces_rank() {
        // Column 2 = column 0 + 2 column 1.
        let mut a = vec![
            1.0, 0.0, 1.0, //
            0.0, 1.0, 2.0, //
            1.0, 1.0, 3.0, //
            2.0, 0.0, 2.0,
        ];
        let (_, r) = qr_column_pivoting(&mut a, 4, 3);
        assert!(r[2 * 3 + 2].abs() < 1e-12 * r[0].abs());
    }
}
