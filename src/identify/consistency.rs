//! From identified base parameters back to physically consistent links
//! (docs/identification.md, section 5).
//!
//! The base parameters `b = K pi` fix only `r` combinations of the `10 n` link parameters.
//! Among all `pi` with `K pi = b`, the one nearest to the nominal `pi0` in the scaled norm
//! `|D^-1 (pi - pi0)|` is
//!
//! ```text
//! pi = pi0 + D^2 K^T (K D^2 K^T)^-1 (b - K pi0)
//! ```
//!
//! (`D` diagonal: each parameter's nominal magnitude plus a tenth of the largest of its kind
//! in the same link, so corrections are relative and a zero product of inertia can still
//! move). Each link is then checked: positive mass, and an inertia tensor about the centre
//! of mass whose principal moments are non-negative and satisfy the triangle inequality. A
//! link that fails keeps the largest fraction `t` of its correction, `pi0 + t (pi - pi0)`,
//! that passes (bisection; `t = 0` is the nominal link), and this is reported: its base
//! parameters then differ from the identified ones.

use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen};
use robot_spec::numeric::regressor::{BaseParameters, PER_JOINT};
use robot_spec::{Inertia, Link};

/// How one link came out.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkCheck {
    /// 0-based joint.
    pub joint: usize,
    /// Fraction of the minimum-norm correction kept (1: all, 0: nominal link).
    pub kept: f64,
    /// Why the full correction was not kept, when it was not.
    pub violation: Option<String>,
    /// The link written.
    pub link: Link,
}

/// Mass, centre of mass and inertia about it from the 10 parameters about the frame origin;
/// `Err` says what is not physical.
pub fn link_of(p: &[f64]) -> Result<Link, String> {
    let m = p[0];
    if !(m > 0.0) {
        return Err(format!("mass {m} kg is not positive"));
    }
    let c = [p[1] / m, p[2] / m, p[3] / m];
    let io = Matrix3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9]);
    let cv = nalgebra::Vector3::from(c);
    let ic = io - (Matrix3::identity() * cv.norm_squared() - cv * cv.transpose()) * m;
    let e = SymmetricEigen::new(ic).eigenvalues;
    let mut l = [e[0], e[1], e[2]];
    l.sort_by(f64::total_cmp);
    if l[0] < 0.0 {
        return Err(format!(
            "the inertia about the centre of mass has a negative principal moment ({:.3e} kg m^2)",
            l[0]
        ));
    }
    if l[0] + l[1] < l[2] {
        return Err(format!(
            "the principal moments {:.4e}, {:.4e}, {:.4e} kg m^2 break the triangle inequality",
            l[0], l[1], l[2]
        ));
    }
    let inertia = Inertia {
        xx: ic[(0, 0)],
        yy: ic[(1, 1)],
        zz: ic[(2, 2)],
        xy: ic[(0, 1)],
        xz: ic[(0, 2)],
        yz: ic[(1, 2)],
    };
    // The validator's own checks (axes and principal, with its tolerance) must pass too.
    let t = inertia.xx + inertia.yy + inertia.zz;
    if inertia.xx + inertia.yy < inertia.zz - 1e-9 * t
        || inertia.xx + inertia.zz < inertia.yy - 1e-9 * t
        || inertia.yy + inertia.zz < inertia.xx - 1e-9 * t
    {
        return Err("the moments break the triangle inequality in the frame's axes".into());
    }
    Ok(Link {
        mass: m,
        com: c,
        inertia,
    })
}

/// The link parameters (`PER_JOINT` layout, friction columns untouched) nearest to `pi0`
/// whose base parameters are `b`, and the per-link checks (module docs).
pub fn recover(base: &BaseParameters, b: &[f64], pi0: &[f64]) -> (Vec<f64>, Vec<LinkCheck>) {
    let cols = pi0.len();
    let n = cols / PER_JOINT;
    let r = base.len();
    // K: r x cols.
    let mut k = DMatrix::zeros(r, cols);
    for (row, (&i, beta)) in base.independent.iter().zip(&base.beta).enumerate() {
        k[(row, i)] = 1.0;
        for (bb, &d) in beta.iter().zip(&base.dependent) {
            k[(row, d)] = *bb;
        }
    }
    let mut d2 = vec![0.0; cols];
    for j in 0..n {
        let o = PER_JOINT * j;
        for group in [0..1, 1..4, 4..10] {
            let biggest = group
                .clone()
                .map(|c| pi0[o + c].abs())
                .fold(0.0f64, f64::max);
            for c in group {
                let s = pi0[o + c].abs() + 0.1 * biggest + 1e-9;
                d2[o + c] = s * s;
            }
        }
    }
    let kd = DMatrix::from_fn(r, cols, |i, j| k[(i, j)] * d2[j]);
    let m = &kd * k.transpose();
    let p0 = DVector::from_column_slice(pi0);
    let resid = DVector::from_column_slice(b) - &k * &p0;
    let lambda = m
        .clone()
        .cholesky()
        .map(|c| c.solve(&resid))
        .or_else(|| m.clone().lu().solve(&resid))
        .unwrap_or_else(|| DVector::zeros(r));
    let pi_v = &p0 + kd.transpose() * lambda;
    let mut pi: Vec<f64> = pi_v.iter().copied().collect();
    let mut checks = Vec::with_capacity(n);
    for j in 0..n {
        let o = PER_JOINT * j;
        let full: Vec<f64> = pi[o..o + 10].to_vec();
        let nominal: Vec<f64> = pi0[o..o + 10].to_vec();
        let at = |t: f64| -> Vec<f64> {
            nominal
                .iter()
                .zip(&full)
                .map(|(a, b)| a + t * (b - a))
                .collect()
        };
        let (kept, violation, link) = match link_of(&full) {
            Ok(l) => (1.0, None, l),
            Err(why) => {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..50 {
                    let mid = 0.5 * (lo + hi);
                    if link_of(&at(mid)).is_ok() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                match link_of(&at(lo)) {
                    Ok(l) => (lo, Some(why), l),
                    Err(_) => {
                        // The nominal link itself fails the strict check: keep it as the
                        // file gave it.
                        (0.0, Some(why), link_of_unchecked(&nominal))
                    }
                }
            }
        };
        if kept < 1.0 {
            let p = at(kept);
            pi[o..o + 10].copy_from_slice(&p);
        }
        checks.push(LinkCheck {
            joint: j,
            kept,
            violation,
            link,
        });
    }
    (pi, checks)
}

fn link_of_unchecked(p: &[f64]) -> Link {
    let m = p[0];
    let c = if m > 0.0 {
        [p[1] / m, p[2] / m, p[3] / m]
    } else {
        [0.0; 3]
    };
    let cv = nalgebra::Vector3::from(c);
    let io = Matrix3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9]);
    let ic = io - (Matrix3::identity() * cv.norm_squared() - cv * cv.transpose()) * m;
    Link {
        mass: m,
        com: c,
        inertia: Inertia {
            xx: ic[(0, 0)],
            yy: ic[(1, 1)],
            zz: ic[(2, 2)],
            xy: ic[(0, 1)],
            xz: ic[(0, 2)],
            yz: ic[(1, 2)],
        },
    }
}
