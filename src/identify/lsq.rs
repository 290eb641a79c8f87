//! Linear least squares for identification: a stacked system `A x = b` whose rows fall in
//! groups (one per measured signal, e.g. the torque of joint 2), solved by the normal
//! equations of the column-scaled matrix, with Gautier's weighting (each group's rows divided
//! by the residual standard deviation of a first, unweighted fit), the covariance
//! `sigma^2 (A^T W^2 A)^-1` and the condition number.
//!
//! Columns are scaled to unit norm before anything is decided: the rank test and the
//! condition number are then about the directions the data excite, not about units (a mass
//! in kg beside an inertia in kg m^2).

use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// A stacked system: `rows x cols` row-major `a`, right-hand side `b`, and the group of
/// each row.
#[derive(Clone, Debug, Default)]
pub struct System {
    /// Columns.
    pub cols: usize,
    /// The matrix, row-major.
    pub a: Vec<f64>,
    /// The right-hand side.
    pub b: Vec<f64>,
    /// The group of each row (an index into the caller's list of signals).
    pub group: Vec<usize>,
}

impl System {
    /// An empty system of `cols` columns.
    pub fn new(cols: usize) -> System {
        System {
            cols,
            ..Default::default()
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.b.len()
    }

    /// Appends a row.
    pub fn push(&mut self, row: &[f64], rhs: f64, group: usize) {
        debug_assert_eq!(row.len(), self.cols);
        self.a.extend_from_slice(row);
        self.b.push(rhs);
        self.group.push(group);
    }

    /// Row `r`.
    pub fn row(&self, r: usize) -> &[f64] {
        &self.a[r * self.cols..(r + 1) * self.cols]
    }

    /// `A x`, row `r`.
    pub fn predict(&self, r: usize, x: &[f64]) -> f64 {
        self.row(r).iter().zip(x).map(|(a, x)| a * x).sum()
    }
}

/// The solution of a (weighted) least-squares problem.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The estimate, one value per column (0 for a column that was not identifiable).
    pub x: Vec<f64>,
    /// Standard deviation of each estimate (0 for a column not identified).
    pub std: Vec<f64>,
    /// Covariance of the estimates, `cols x cols` row-major (zero rows and columns for
    /// columns not identified).
    pub cov: Vec<f64>,
    /// Whether each column was identified (others are fixed at 0 in `x`).
    pub identified: Vec<bool>,
    /// The weight of each group (1 / its residual standard deviation in the first fit).
    pub weights: Vec<f64>,
    /// Residual standard deviation of each group in the first, unweighted fit.
    pub group_sigma: Vec<f64>,
    /// Condition number of the weighted, column-normalised matrix of the identified columns.
    pub condition: f64,
    /// Residual variance of the weighted fit (1 when the weights are right).
    pub sigma2: f64,
    /// Unweighted residuals `b - A x`, one per row.
    pub residual: Vec<f64>,
}

/// Columns whose residual, after projection on the columns kept before them, is below this
/// fraction of their norm are not identifiable from the data (relative singular value 1e-4).
pub const RANK_TOLERANCE: f64 = 1e-4;

/// Normal matrix `A^T W A` (row weights `w`) and `A^T W b`, for the columns `keep`.
fn normal(sys: &System, w: &[f64], keep: &[usize]) -> (DMatrix<f64>, DVector<f64>) {
    let p = keep.len();
    let mut g = DMatrix::zeros(p, p);
    let mut h = DVector::zeros(p);
    let mut sub = vec![0.0; p];
    for r in 0..sys.rows() {
        let row = sys.row(r);
        let wr = w[r];
        if wr == 0.0 {
            continue;
        }
        for (k, &c) in keep.iter().enumerate() {
            sub[k] = row[c];
        }
        for i in 0..p {
            let ai = wr * sub[i];
            if ai == 0.0 {
                continue;
            }
            h[i] += ai * sys.b[r];
            for j in i..p {
                g[(i, j)] += ai * sub[j];
            }
        }
    }
    for i in 0..p {
        for j in 0..i {
            g[(i, j)] = g[(j, i)];
        }
    }
    (g, h)
}

/// The columns of `order` (a priority order) that are identifiable: a Cholesky factorisation
/// of the normalised normal matrix in that order, keeping a column when its pivot (its
/// squared relative residual after the columns kept before it) exceeds `RANK_TOLERANCE^2`.
fn identifiable(sys: &System, w: &[f64], order: &[usize]) -> Vec<usize> {
    let (g, _) = normal(sys, w, order);
    let p = order.len();
    let d: Vec<f64> = (0..p).map(|i| g[(i, i)].sqrt()).collect();
    let mut kept: Vec<usize> = Vec::new();
    // Rows of L for the kept columns, over the kept columns.
    let mut l: Vec<Vec<f64>> = Vec::new();
    for i in 0..p {
        if !(d[i] > 0.0 && d[i].is_finite()) {
            continue;
        }
        let c: Vec<f64> = kept.iter().map(|&k| g[(k, i)] / (d[k] * d[i])).collect();
        // Solve L y = c.
        let mut y = vec![0.0; kept.len()];
        for a in 0..kept.len() {
            let mut s = c[a];
            for b in 0..a {
                s -= l[a][b] * y[b];
            }
            y[a] = s / l[a][a];
        }
        let pivot = 1.0 - y.iter().map(|v| v * v).sum::<f64>();
        if pivot > RANK_TOLERANCE * RANK_TOLERANCE {
            let mut row = y;
            row.push(pivot.sqrt());
            l.push(row);
            kept.push(i);
        }
    }
    let mut cols: Vec<usize> = kept.iter().map(|&k| order[k]).collect();
    cols.sort_unstable();
    cols
}

struct Weighted {
    x: Vec<f64>,
    cov: DMatrix<f64>,
    condition: f64,
}

/// Weighted least squares on the columns `keep` (already known identifiable).
fn weighted(sys: &System, w: &[f64], keep: &[usize]) -> Weighted {
    let (g, h) = normal(sys, w, keep);
    let p = keep.len();
    let d: Vec<f64> = (0..p).map(|i| g[(i, i)].sqrt().max(1e-300)).collect();
    let gs = DMatrix::from_fn(p, p, |i, j| g[(i, j)] / (d[i] * d[j]));
    let eig = SymmetricEigen::new(gs);
    let lmax = eig.eigenvalues.iter().copied().fold(0.0f64, f64::max);
    let lmin = eig
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let condition = if lmin > 0.0 {
        (lmax / lmin).sqrt()
    } else {
        f64::INFINITY
    };
    // Pseudo-inverse of the scaled normal matrix; eigenvalues below the rank tolerance
    // (relative, squared) carry no information.
    let floor = lmax * RANK_TOLERANCE * RANK_TOLERANCE;
    let inv_diag = DVector::from_iterator(
        p,
        eig.eigenvalues
            .iter()
            .map(|&l| if l > floor { 1.0 / l } else { 0.0 }),
    );
    let v = &eig.eigenvectors;
    let inv_s = v * DMatrix::from_diagonal(&inv_diag) * v.transpose();
    let cov = DMatrix::from_fn(p, p, |i, j| inv_s[(i, j)] / (d[i] * d[j]));
    let x = &cov * h;
    Weighted {
        x: x.iter().copied().collect(),
        cov,
        condition,
    }
}

/// Solves `sys` for the columns in `order` (a priority order: when columns are collinear in
/// the data, the earlier is kept). With `gautier`, a first unweighted fit gives each group's
/// residual standard deviation and the final fit weights the group by its inverse;
/// otherwise every row has weight 1. `None` when no column is identifiable or there are no
/// more rows than columns.
pub fn solve(sys: &System, groups: usize, order: &[usize], gautier: bool) -> Option<Solution> {
    let rows = sys.rows();
    let ones = vec![1.0; rows];
    let keep = identifiable(sys, &ones, order);
    if keep.is_empty() || rows <= keep.len() {
        return None;
    }
    let expand = |xk: &[f64]| {
        let mut x = vec![0.0; sys.cols];
        for (k, &c) in keep.iter().enumerate() {
            x[c] = xk[k];
        }
        x
    };
    let first = weighted(sys, &ones, &keep);
    let x0 = expand(&first.x);
    let p = keep.len() as f64;
    let mut sq = vec![0.0; groups];
    let mut count = vec![0usize; groups];
    for r in 0..rows {
        let e = sys.b[r] - sys.predict(r, &x0);
        sq[sys.group[r]] += e * e;
        count[sys.group[r]] += 1;
    }
    // Each group's share of the degrees of freedom the fit used.
    let group_sigma: Vec<f64> = (0..groups)
        .map(|g| {
            let n = count[g] as f64;
            let dof = (n - p * n / rows as f64).max(1.0);
            (sq[g] / dof).sqrt()
        })
        .collect();
    let biggest = group_sigma.iter().copied().fold(0.0f64, f64::max);
    let weights: Vec<f64> = group_sigma
        .iter()
        .map(|&s| {
            if !gautier {
                1.0
            } else if s > 1e-12 * biggest && s > 0.0 {
                1.0 / s
            } else if biggest > 0.0 {
                // An exactly fitted signal: weight it like the best of the others.
                1e12 / biggest
            } else {
                1.0
            }
        })
        .collect();
    let w: Vec<f64> = sys.group.iter().map(|&g| weights[g] * weights[g]).collect();
    let fit = if gautier {
        weighted(sys, &w, &keep)
    } else {
        first
    };
    let x = expand(&fit.x);
    let residual: Vec<f64> = (0..rows).map(|r| sys.b[r] - sys.predict(r, &x)).collect();
    let wss: f64 = residual.iter().zip(&w).map(|(e, w)| w * e * e).sum();
    let sigma2 = wss / (rows as f64 - p);
    let mut std = vec![0.0; sys.cols];
    for (k, &c) in keep.iter().enumerate() {
        std[c] = (sigma2 * fit.cov[(k, k)]).max(0.0).sqrt();
    }
    let mut cov = vec![0.0; sys.cols * sys.cols];
    for (a, &ca) in keep.iter().enumerate() {
        for (b, &cb) in keep.iter().enumerate() {
            cov[ca * sys.cols + cb] = sigma2 * fit.cov[(a, b)];
        }
    }
    let mut identified = vec![false; sys.cols];
    for &c in &keep {
        identified[c] = true;
    }
    Some(Solution {
        x,
        std,
        cov,
        identified,
        weights,
        group_sigma,
        condition: fit.condition,
        sigma2,
        residual,
    })
}

/// Condition number of the column-normalised `rows x cols` row-major matrix `a` (infinite
/// when a column vanishes or the columns are dependent).
pub fn condition_number(a: &[f64], rows: usize, cols: usize) -> f64 {
    let sys = System {
        cols,
        a: a.to_vec(),
        b: vec![0.0; rows],
        group: vec![0; rows],
    };
    let all: Vec<usize> = (0..cols).collect();
    let (g, _) = normal(&sys, &vec![1.0; rows], &all);
    let d: Vec<f64> = (0..cols).map(|i| g[(i, i)].sqrt()).collect();
    if d.iter().any(|&x| !(x > 0.0)) {
        return f64::INFINITY;
    }
    let gs = DMatrix::from_fn(cols, cols, |i, j| g[(i, j)] / (d[i] * d[j]));
    let e = SymmetricEigen::new(gs).eigenvalues;
    let lmax = e.iter().copied().fold(0.0f64, f64::max);
    let lmin = e.iter().copied().fold(f64::INFINITY, f64::min);
    if lmin > 0.0 {
        (lmax / lmin).sqrt()
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_line_and_drops_a_copy() {
        // b = 2 + 3 t, with a third column equal to the first.
        let mut sys = System::new(3);
        for k in 0..20 {
            let t = k as f64 / 10.0;
            sys.push(&[1.0, t, 1.0], 2.0 + 3.0 * t, k % 2);
        }
        let s = solve(&sys, 2, &[0, 1, 2], true).unwrap();
        assert_eq!(s.identified, vec![true, true, false]);
        assert!((s.x[0] - 2.0).abs() < 1e-9 && (s.x[1] - 3.0).abs() < 1e-9);
        assert!(s.condition.is_finite());
    }
}
