//! From identified base parameters back to physically consistent links
//! (docs/identification.md, section 5).
//!
//! The base parameters `b = K pi` fix only `r` combinations of the `10 n` link parameters,
//! and an unconstrained estimate of `b` need not belong to any physical arm. So the links are
//! searched in a parametrisation that is physical by construction (after Wensing, Kim and
//! Slotine, IEEE RA-L 2018: the density-realisable links are those whose second-moment
//! matrix is positive semi-definite):
//!
//! ```text
//! m = exp(a),   c,   Sigma_c = L L^T (L lower triangular),   I_c = tr(Sigma_c) E - Sigma_c
//! ```
//!
//! (`Sigma_c` positive semi-definite is exactly: `I_c` positive semi-definite and its
//! principal moments satisfying the triangle inequality). Over those, Levenberg-Marquardt
//! minimises
//!
//! ```text
//! |C^-1/2 (K pi(phi) - b)|^2 + mu |D^-1 (pi(phi) - pi0)|^2,   mu = 1e-3
//! ```
//!
//! with `C` the covariance of the identified base parameters: the identified base
//! parameters are reproduced within their uncertainty where a physical arm can, and the
//! directions the data do not see stay nearest to the nominal `pi0` (`D` diagonal: each
//! parameter's nominal magnitude plus a tenth of the largest of its kind in the link, for the
//! first moments at least the mass times a hundredth of the radius of gyration). Base
//! parameters that the data did not determine are not constrained. The result reports how
//! well the consistent links reproduce the identified base parameters (in standard
//! deviations); a large misfit says the data and the model disagree (e.g. the payload is not
//! the one the log was recorded with). A link whose nominal values are themselves not
//! physical by this test (a massless link) is kept as the file gives it.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use robot_spec::numeric::regressor::{BaseParameters, PER_JOINT, inertial_parameters};
use robot_spec::{Inertia, Link};

/// Weight of the distance to nominal against the base-parameter misfit.
const MU: f64 = 1e-3;

/// How one link came out.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkCheck {
    /// 0-based joint.
    pub joint: usize,
    /// Whether the link was adjusted (false: kept as the nominal file gives it).
    pub adjusted: bool,
    /// The link written.
    pub link: Link,
}

/// The consistency step's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct Consistency {
    /// Per link.
    pub links: Vec<LinkCheck>,
    /// The consistent links' standard parameters (`PER_JOINT` layout; friction columns as
    /// given).
    pub pi: Vec<f64>,
    /// RMS over the constrained base parameters of the misfit in standard deviations
    /// (`|C^-1/2 (K pi - b)| / sqrt(r)`).
    pub rms_sigma: f64,
    /// Largest misfit of one base parameter, standard deviations, and its index.
    pub worst_sigma: (f64, usize),
    /// Levenberg-Marquardt iterations.
    pub iterations: usize,
}

/// The 10 parameters about the frame origin from `phi = (a, c, L)`.
fn pi_of(phi: &[f64]) -> [f64; 10] {
    let m = phi[0].exp();
    let c = Vector3::new(phi[1], phi[2], phi[3]);
    let l = Matrix3::new(
        phi[4], 0.0, 0.0, phi[5], phi[6], 0.0, phi[7], phi[8], phi[9],
    );
    let sigma = l * l.transpose();
    let ic = Matrix3::identity() * sigma.trace() - sigma;
    inertial_parameters(m, c, ic)
}

/// `phi` of a nominal link, `None` when it is not physical in the strict sense.
fn phi_of(link: &Link) -> Option<[f64; 10]> {
    if !(link.mass > 0.0) {
        return None;
    }
    let i = &link.inertia;
    let ic = Matrix3::new(i.xx, i.xy, i.xz, i.xy, i.yy, i.yz, i.xz, i.yz, i.zz);
    let tr = ic.trace();
    let mut sigma = Matrix3::identity() * (0.5 * tr) - ic;
    // A link on the boundary (a rod, a flat ring) gets a hair of thickness so the factor
    // exists; the change is far below any value written.
    sigma += Matrix3::identity() * (1e-9 * tr.abs() + 1e-15);
    let l = sigma.cholesky()?.l();
    Some([
        link.mass.ln(),
        link.com[0],
        link.com[1],
        link.com[2],
        l[(0, 0)],
        l[(1, 0)],
        l[(1, 1)],
        l[(2, 0)],
        l[(2, 1)],
        l[(2, 2)],
    ])
}

/// The link of `phi`.
fn link_of(phi: &[f64]) -> Link {
    let m = phi[0].exp();
    let l = Matrix3::new(
        phi[4], 0.0, 0.0, phi[5], phi[6], 0.0, phi[7], phi[8], phi[9],
    );
    let sigma = l * l.transpose();
    let ic = Matrix3::identity() * sigma.trace() - sigma;
    Link {
        mass: m,
        com: [phi[1], phi[2], phi[3]],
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

/// Consistent links for the base parameters `b` (those with `constrained[k]`), covariance
/// `cov` (`b.len()` squared, row-major), nominal links `nominal` and their standard
/// parameters `pi0` (module docs).
pub fn recover(
    base: &BaseParameters,
    b: &[f64],
    cov: &[f64],
    constrained: &[bool],
    nominal: &[Link],
    pi0: &[f64],
) -> Consistency {
    let cols = pi0.len();
    let n = nominal.len();
    let r = base.len();
    // K: r x cols.
    let mut k = DMatrix::zeros(r, cols);
    for (row, (&i, beta)) in base.independent.iter().zip(&base.beta).enumerate() {
        k[(row, i)] = 1.0;
        for (bb, &d) in beta.iter().zip(&base.dependent) {
            k[(row, d)] = *bb;
        }
    }
    // Whitening of the constrained base parameters: W = L^-1 with C = L L^T.
    let rows: Vec<usize> = (0..r).filter(|&i| constrained[i]).collect();
    let rc = rows.len();
    let c = DMatrix::from_fn(rc, rc, |i, j| cov[rows[i] * r + rows[j]]);
    let whiten = match c.clone().cholesky() {
        Some(ch) => ch
            .l()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::identity(rc, rc)),
        None => DMatrix::from_fn(rc, rc, |i, j| {
            if i == j {
                1.0 / c[(i, i)].max(1e-300).sqrt()
            } else {
                0.0
            }
        }),
    };
    let kc = DMatrix::from_fn(rc, cols, |i, j| k[(rows[i], j)]);
    let bc = DVector::from_iterator(rc, rows.iter().map(|&i| b[i]));
    let mut dinv = vec![0.0; cols];
    for j in 0..n {
        let o = PER_JOINT * j;
        // A link whose centre of mass is nominally at its frame's origin (many URDFs) has no
        // first moment to take a magnitude from: the mass times a hundredth of the link's
        // radius of gyration about the origin is the floor, so its centre of mass can move.
        let m0 = pi0[o].abs();
        let trace = pi0[o + 4] + pi0[o + 7] + pi0[o + 9];
        let gyration = if m0 > 0.0 {
            (trace.max(0.0) / (2.0 * m0)).sqrt()
        } else {
            0.0
        };
        for (group, floor) in [(0..1, 0.0), (1..4, 0.01 * m0 * gyration), (4..10, 0.0)] {
            let biggest = group
                .clone()
                .map(|c| pi0[o + c].abs())
                .fold(0.0f64, f64::max);
            for c in group {
                dinv[o + c] = 1.0 / ((pi0[o + c].abs() + 0.1 * biggest).max(floor) + 1e-9);
            }
        }
    }
    // Links that take part, and their phi.
    let phis: Vec<Option<[f64; 10]>> = nominal.iter().map(phi_of).collect();
    let active: Vec<usize> = (0..n).filter(|&j| phis[j].is_some()).collect();
    let dim = 10 * active.len();
    let mut phi = DVector::zeros(dim);
    for (a, &j) in active.iter().enumerate() {
        for t in 0..10 {
            phi[10 * a + t] = phis[j].map_or(0.0, |p| p[t]);
        }
    }
    let pi_full = |phi: &DVector<f64>| -> Vec<f64> {
        let mut pi = pi0.to_vec();
        for (a, &j) in active.iter().enumerate() {
            let p = pi_of(&phi.as_slice()[10 * a..10 * a + 10]);
            pi[PER_JOINT * j..PER_JOINT * j + 10].copy_from_slice(&p);
        }
        pi
    };
    let residual = |pi: &[f64], mu: f64| -> DVector<f64> {
        let pv = DVector::from_column_slice(pi);
        let fit = &whiten * (&kc * &pv - &bc);
        let mut out = DVector::zeros(rc + dim);
        for i in 0..rc {
            out[i] = fit[i];
        }
        for (a, &j) in active.iter().enumerate() {
            for t in 0..10 {
                let c = PER_JOINT * j + t;
                out[rc + 10 * a + t] = mu.sqrt() * dinv[c] * (pi[c] - pi0[c]);
            }
        }
        out
    };
    let cost = |v: &DVector<f64>| v.norm_squared();
    let mut pi = pi_full(&phi);
    let mut res = residual(&pi, MU);
    let mut iterations = 0;
    // Continuation in mu: the first stages stay near nominal and bend the links towards the
    // data gradually, which the curved parametrisation needs to converge.
    for mu in [1e2, 1e1, 1.0, 1e-1, 1e-2, MU] {
        res = residual(&pi, mu);
        let mut f = cost(&res);
        let mut lambda = 1e-3;
        for _ in 0..400 {
            iterations += 1;
            let mut jac = DMatrix::zeros(rc + dim, dim);
            for (a, &j) in active.iter().enumerate() {
                for t in 0..10 {
                    let i = 10 * a + t;
                    let h = 1e-6 * (1.0 + phi[i].abs());
                    let mut p = phi.clone();
                    p[i] += h;
                    let up = pi_of(&p.as_slice()[10 * a..10 * a + 10]);
                    p[i] -= 2.0 * h;
                    let dn = pi_of(&p.as_slice()[10 * a..10 * a + 10]);
                    let dpi: Vec<f64> = (0..10).map(|u| (up[u] - dn[u]) / (2.0 * h)).collect();
                    for row in 0..rc {
                        let mut s = 0.0;
                        for u in 0..10 {
                            s += kc[(row, PER_JOINT * j + u)] * dpi[u];
                        }
                        jac[(row, i)] = s;
                    }
                    for u in 0..10 {
                        jac[(rc + 10 * a + u, i)] = mu.sqrt() * dinv[PER_JOINT * j + u] * dpi[u];
                    }
                }
            }
            // The fit rows are whitened after K.
            let wj = &whiten * jac.rows(0, rc);
            jac.rows_mut(0, rc).copy_from(&wj);
            let jt = jac.transpose();
            let g = &jt * &res;
            let h = &jt * &jac;
            let mut improved = false;
            for _ in 0..30 {
                let mut hd = h.clone();
                for i in 0..dim {
                    hd[(i, i)] += lambda * (h[(i, i)] + 1e-12);
                }
                let Some(step) = hd.cholesky().map(|c| c.solve(&(-&g))) else {
                    lambda *= 10.0;
                    continue;
                };
                let cand = &phi + &step;
                let pc = pi_full(&cand);
                let rcand = residual(&pc, mu);
                let fc = cost(&rcand);
                if fc.is_finite() && fc < f {
                    // The cost is in squared standard deviations: a thousandth is nothing.
                    improved = (f - fc) > 1e-3f64.max(1e-9 * f);
                    phi = cand;
                    pi = pc;
                    res = rcand;
                    f = fc;
                    lambda = (lambda / 3.0).max(1e-12);
                    break;
                }
                lambda *= 4.0;
            }
            if !improved {
                break;
            }
        }
    }
    let fit: Vec<f64> = (0..rc).map(|i| res[i]).collect();
    let rms_sigma = if rc > 0 {
        (fit.iter().map(|v| v * v).sum::<f64>() / rc as f64).sqrt()
    } else {
        0.0
    };
    // Per-parameter misfit in its own standard deviation (not whitened, for reading).
    let pv = DVector::from_column_slice(&pi);
    let raw = &kc * &pv - &bc;
    let worst_sigma = (0..rc)
        .map(|i| (raw[i].abs() / c[(i, i)].max(1e-300).sqrt(), rows[i]))
        .fold((0.0, 0), |a, x| if x.0 > a.0 { x } else { a });
    let links = (0..n)
        .map(|j| match active.iter().position(|&a| a == j) {
            Some(a) => LinkCheck {
                joint: j,
                adjusted: true,
                link: link_of(&phi.as_slice()[10 * a..10 * a + 10]),
            },
            None => LinkCheck {
                joint: j,
                adjusted: false,
                link: nominal[j],
            },
        })
        .collect();
    Consistency {
        links,
        pi,
        rms_sigma,
        worst_sigma,
        iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parametrisation_is_physical_and_round_trips() {
        let link = Link {
            mass: 2.0,
            com: [0.1, -0.05, 0.02],
            inertia: Inertia {
                xx: 0.02,
                yy: 0.03,
                zz: 0.025,
                xy: 0.001,
                xz: -0.002,
                yz: 0.0005,
            },
        };
        let phi = phi_of(&link).unwrap();
        let back = link_of(&phi);
        assert!((back.mass - 2.0).abs() < 1e-12);
        assert!((back.inertia.xx - 0.02).abs() < 1e-8 && (back.inertia.yz - 0.0005).abs() < 1e-8);
        // Any phi is a physical link: triangle inequality in the frame's axes.
        let odd = [0.3, 0.0, 0.0, 0.0, 1.0, 5.0, -2.0, 0.1, 3.0, 0.0];
        let l = link_of(&odd).inertia;
        assert!(l.xx + l.yy >= l.zz - 1e-12 && l.xx + l.zz >= l.yy - 1e-12);
        assert!(l.yy + l.zz >= l.xx - 1e-12 && l.xx >= 0.0 && l.yy >= 0.0 && l.zz >= 0.0);
    }
}
