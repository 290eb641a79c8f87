//! Gauss-Legendre quadrature, polynomial interpolation through its nodes, and the scalar root
//! finder the energy integral uses at kinks.
//!
//! An `n`-point Gauss-Legendre rule integrates polynomials up to degree `2n - 1` exactly on
//! `[-1, 1]`. The energy runtime evaluates the arm's joint torques at the nodes of one rule per
//! smooth piece of the motion, and reuses those values in two ways: directly (the rule), and
//! through the degree `n - 1` interpolant ([`GaussLegendre::interpolate`], barycentric form),
//! whose last two Legendre coefficients ([`GaussLegendre::tail`]) measure how well `n` nodes
//! resolve the piece.
//!
//! ```
//! # use robot_energy::quadrature::GaussLegendre;
//! // 12 nodes, as the energy integral uses: the degree-11 interpolant of exp on [-1, 1] is
//! // good to about e / 12! * 2^-11 ~ 3e-12.
//! let g = GaussLegendre::new(12);
//! let f: Vec<f64> = g.nodes().iter().map(|x| x.exp()).collect();
//! let i: f64 = g.weights().iter().zip(&f).map(|(w, v)| w * v).sum();
//! assert!((i - (1f64.exp() - (-1f64).exp())).abs() < 1e-14);
//! assert!((g.interpolate(&f, 0.3) - 0.3f64.exp()).abs() < 1e-10);
//! ```

/// An `n`-point Gauss-Legendre rule on `[-1, 1]` with its barycentric interpolation weights
/// and the rows of the discrete Legendre transform for the two highest degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussLegendre {
    x: Vec<f64>,
    w: Vec<f64>,
    bary: Vec<f64>,
    tail: [Vec<f64>; 4],
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

impl GaussLegendre {
    /// The rule with `n >= 4` nodes (ascending), by Newton's method on `P_n`.
    pub fn new(n: usize) -> GaussLegendre {
        assert!(n >= 4, "this Gauss-Legendre rule needs at least four nodes");
        let mut x = vec![0.0; n];
        let mut w = vec![0.0; n];
        for k in 0..n {
            // Tricomi's initial guess, then Newton: converges to machine precision in a few
            // steps for every n used here.
            let mut z = (core::f64::consts::PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(n, z);
                let dz = p / dp;
                z -= dz;
                if dz.abs() < 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre(n, z);
            x[n - 1 - k] = z;
            w[n - 1 - k] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
        // Barycentric weights of the Gauss nodes: (-1)^k sqrt((1 - x_k^2) w_k) up to a common
        // factor (Wang and Xiang 2012), stable for any n.
        let bary = (0..n)
            .map(|k| {
                let s = if k % 2 == 0 { 1.0 } else { -1.0 };
                s * ((1.0 - x[k] * x[k]) * w[k]).sqrt()
            })
            .collect();
        // c_j = (2j + 1)/2 sum_k w_k f_k P_j(x_k) is exact for the interpolant (degree n - 1)
        // because the rule integrates degree 2n - 2 exactly.
        let row = |j: usize| -> Vec<f64> {
            (0..n)
                .map(|k| (2.0 * j as f64 + 1.0) / 2.0 * w[k] * legendre(j, x[k]).0)
                .collect()
        };
        let tail = [row(n - 1), row(n - 2), row(n - 3), row(n - 4)];
        GaussLegendre { x, w, bary, tail }
    }

    /// The rule with `n` nodes (4 to 64), built once per process and shared.
    pub fn cached(n: usize) -> &'static GaussLegendre {
        static RULES: [std::sync::OnceLock<GaussLegendre>; 65] =
            [const { std::sync::OnceLock::new() }; 65];
        assert!((4..=64).contains(&n), "cached rules have 4 to 64 nodes");
        RULES[n].get_or_init(|| GaussLegendre::new(n))
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Always false (a rule has at least four nodes).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Nodes on `[-1, 1]`, ascending.
    pub fn nodes(&self) -> &[f64] {
        &self.x
    }

    /// Weights (they sum to 2).
    pub fn weights(&self) -> &[f64] {
        &self.w
    }

    /// `int_a^b f dt` from the values of `f` at the mapped nodes (see [`map`](Self::map)).
    pub fn integrate(&self, a: f64, b: f64, f: &[f64]) -> f64 {
        debug_assert_eq!(f.len(), self.len());
        0.5 * (b - a) * self.w.iter().zip(f).map(|(w, v)| w * v).sum::<f64>()
    }

    /// Node `k` mapped to `[a, b]`.
    #[inline]
    pub fn map(&self, a: f64, b: f64, k: usize) -> f64 {
        0.5 * (a + b) + 0.5 * (b - a) * self.x[k]
    }

    /// The barycentric factors `l_k(x) / sum_j l_j(x)` of the interpolant at `x` in
    /// `[-1, 1]`, written into `out` (length `n`): the interpolant is `sum_k out[k] f_k`.
    pub fn interpolation_factors(&self, x: f64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.len());
        // The energy evaluator's default rule with the loops unrolled (the same operations).
        if let (Ok(out), Ok(xs), Ok(bary)) = (
            <&mut [f64; 12]>::try_from(&mut *out),
            <&[f64; 12]>::try_from(&self.x[..]),
            <&[f64; 12]>::try_from(&self.bary[..]),
        ) {
            return factors(x, xs, bary, out);
        }
        factors(x, &self.x, &self.bary, out)
    }

    /// The degree `n - 1` interpolant of the node values `f` at `x` in `[-1, 1]`.
    pub fn interpolate(&self, f: &[f64], x: f64) -> f64 {
        let mut l = vec![0.0; self.len()];
        self.interpolation_factors(x, &mut l);
        l.iter().zip(f).map(|(a, b)| a * b).sum()
    }

    /// `max(|c_{n-1}|, |c_{n-2}|)`: the largest of the interpolant's two highest Legendre
    /// coefficients, an estimate of its error when the coefficients decay.
    pub fn tail(&self, f: &[f64]) -> f64 {
        let c1: f64 = self.tail[0].iter().zip(f).map(|(a, b)| a * b).sum();
        let c2: f64 = self.tail[1].iter().zip(f).map(|(a, b)| a * b).sum();
        c1.abs().max(c2.abs())
    }

    /// `(A, r)`: `A = max(|c_{n-1}|, |c_{n-2}|)` of the interpolant's highest Legendre
    /// coefficients and the observed geometric decay rate `r = sqrt(A / B)` (at most 1),
    /// `B = max(|c_{n-3}|, |c_{n-4}|)`.
    fn decay(&self, f: &[f64]) -> (f64, f64) {
        let c = |k: usize| -> f64 { dot(&self.tail[k], f).abs() };
        let big_a = c(0).max(c(1));
        let big_b = c(2).max(c(3));
        let r = if big_b > big_a {
            (big_a / big_b).sqrt()
        } else {
            1.0
        };
        (big_a, r)
    }

    /// An estimate of the rule's error for `int_a^b f` from the node values `f`: the
    /// coefficients are taken to decay geometrically at the observed rate `r` ([`Self::tail`]
    /// and the two below it), and the error of the `n`-point rule, which is driven by the
    /// coefficient of degree `2n`, is estimated as `(b - a) A r^(n + 1)`. When the
    /// coefficients do not decay (`r = 1`) this is the interpolant's own error scale. For
    /// functions whose coefficients fall faster than geometrically (entire functions) it
    /// overestimates.
    pub fn error_estimate(&self, a: f64, b: f64, f: &[f64]) -> f64 {
        let (big_a, r) = self.decay(f);
        (b - a).abs() * big_a * r.powi(self.len() as i32 + 1)
    }

    /// An estimate of the largest error of the interpolant on `[-1, 1]`: the neglected
    /// coefficients summed under the same geometric decay, `A r / (1 - r)`, but never less
    /// pessimistic than `A` once `r >= 1/2`.
    pub fn interpolation_error(&self, f: &[f64]) -> f64 {
        let (big_a, r) = self.decay(f);
        if r >= 0.5 {
            big_a
        } else {
            big_a * r / (1.0 - r)
        }
    }
}

/// [`GaussLegendre::interpolation_factors`] from the nodes `xs` and barycentric weights
/// `bary`, generic so that a fixed-size call is unrolled.
#[inline(always)]
fn factors<X: AsRef<[f64]> + ?Sized, O: AsMut<[f64]> + ?Sized>(
    x: f64,
    xs: &X,
    bary: &X,
    out: &mut O,
) {
    let (xs, bary, out) = (xs.as_ref(), bary.as_ref(), out.as_mut());
    if let Some(k) = xs.iter().position(|&xk| xk == x) {
        out.fill(0.0);
        out[k] = 1.0;
        return;
    }
    let mut sum = 0.0;
    for ((o, &b), &xk) in out.iter_mut().zip(bary).zip(xs) {
        let l = b / (x - xk);
        *o = l;
        sum += l;
    }
    let inv = 1.0 / sum;
    for o in out.iter_mut() {
        *o *= inv;
    }
}

/// `sum_k a[k] b[k]` in the order of `k` (like `Iterator::sum`), unrolled for 12 nodes (the
/// energy evaluator's default rule).
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    if let (Ok(a), Ok(b)) = (<&[f64; 12]>::try_from(a), <&[f64; 12]>::try_from(b)) {
        return a.iter().zip(b).map(|(x, y)| x * y).sum();
    }
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A root of `f` in `[a, b]`, given `fa = f(a)` and `fb = f(b)` of opposite signs, by the
/// Illinois variant of regula falsi with a bisection safeguard, to `tol` in `t`.
pub fn find_root(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    tol: f64,
) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    debug_assert!(fa.signum() != fb.signum());
    let mut side = 0;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        // Keep the step strictly inside and fall back to bisection on slow progress.
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_degree_2n_minus_1() {
        for n in [4, 5, 8, 12, 16, 24] {
            let g = GaussLegendre::new(n);
            assert!((g.weights().iter().sum::<f64>() - 2.0).abs() < 1e-14);
            let d = 2 * n - 1;
            let f: Vec<f64> = g.nodes().iter().map(|x| x.powi(d as i32 - 1)).collect();
            // int_-1^1 x^(d-1) = 2/d for even d-1.
            assert!(
                (g.integrate(-1.0, 1.0, &f) - 2.0 / d as f64).abs() < 1e-13,
                "n={n}"
            );
        }
    }

    #[test]
    fn interpolant_and_tail() {
        let g = GaussLegendre::new(12);
        // A degree-7 polynomial is reproduced exactly and has no tail.
        let p = |x: f64| 1.0 + x - 2.0 * x.powi(3) + 0.5 * x.powi(7);
        let f: Vec<f64> = g.nodes().iter().map(|&x| p(x)).collect();
        for x in [-1.0, -0.77, 0.0, 0.31, 1.0] {
            assert!((g.interpolate(&f, x) - p(x)).abs() < 1e-13);
        }
        assert!(g.tail(&f) < 1e-14);
        // P_11 itself has c_11 = 1.
        let f: Vec<f64> = g.nodes().iter().map(|&x| legendre(11, x).0).collect();
        assert!((g.tail(&f) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn error_estimate_bounds_the_error() {
        // exp(3x) on [-1, 1]: the estimate should be above the true error but not absurdly.
        for n in [4, 6, 8, 10] {
            let g = GaussLegendre::new(n);
            let f: Vec<f64> = g.nodes().iter().map(|x| (3.0 * x).exp()).collect();
            let exact = ((3.0f64).exp() - (-3.0f64).exp()) / 3.0;
            let e = (g.integrate(-1.0, 1.0, &f) - exact).abs();
            let est = g.error_estimate(-1.0, 1.0, &f);
            assert!(
                est >= e && est < 1e6 * e.max(1e-15),
                "n={n}: error {e:e}, estimate {est:e}"
            );
        }
    }

    #[test]
    fn root_finder() {
        let r = find_root(|t| t.cos() - t, 0.0, 1.0, 1.0, 1f64.cos() - 1.0, 1e-14);
        assert!((r.cos() - r).abs() < 1e-13);
    }
}
