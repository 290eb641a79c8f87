//! Speeds and accelerations from sampled positions: a Savitzky-Golay differentiator for
//! non-uniform samples.
//!
//! At each sample `k` a cubic is fitted by least squares to the `w` samples around it (`w`
//! odd, the window; `k` in the middle, so the filter is symmetric in the sample index and has
//! no phase lag on uniform samples), in the local time `s = (t - t_k) / h` with `h` the
//! window's largest `|t - t_k|`; the speed is the fit's first derivative at `t_k` and the
//! acceleration its second. The fit is redone at every sample with that sample's own time
//! offsets, so non-uniform sampling is exact for cubics. Within `w / 2` samples of either end
//! the window is the first or last `w` samples (no padding): there the filter is one-sided.
//! A cubic is reproduced exactly, so the differentiator is exact for polynomials up to
//! degree 3 and smooths noise above the window's bandwidth.

/// Polynomial degree of the local fit.
pub const DEGREE: usize = 3;

/// Default window, samples (at 1 kHz: 21 ms).
pub const DEFAULT_WINDOW: usize = 21;

/// Checks a window length: odd, at least `DEGREE + 2` (so the fit smooths), at most 10 001.
pub fn check_window(w: usize) -> Result<(), String> {
    if w % 2 == 0 || w < DEGREE + 2 || w > 10_001 {
        return Err(format!(
            "the smoothing window must be an odd number of samples from {} to 10001, got {w}",
            DEGREE + 2
        ));
    }
    Ok(())
}

/// Weights `(w1, w2)` with `qd_k = sum w1_j q_j`, `qdd_k = sum w2_j q_j` over the window
/// `times` (absolute times), for the sample at `tk`.
fn weights(times: &[f64], tk: f64, w1: &mut [f64], w2: &mut [f64]) {
    const P: usize = DEGREE + 1;
    let h = times
        .iter()
        .map(|t| (t - tk).abs())
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    // Normal equations (A^T A) c = A^T y with A_jm = s_j^m; s in [-1, 1] keeps them well
    // conditioned for a cubic.
    let mut ata = [[0.0f64; P]; P];
    for &t in times {
        let s = (t - tk) / h;
        let mut pw = [1.0f64; 2 * P - 1];
        for m in 1..pw.len() {
            pw[m] = pw[m - 1] * s;
        }
        for (a, row) in ata.iter_mut().enumerate() {
            for (b, v) in row.iter_mut().enumerate() {
                *v += pw[a + b];
            }
        }
    }
    // Rows 1 and 2 of (A^T A)^-1: solve (A^T A) x = e_1, e_2 by Gauss-Jordan with pivoting.
    let mut m = [[0.0f64; 2 * P]; P];
    for a in 0..P {
        m[a][..P].copy_from_slice(&ata[a]);
        m[a][P + a] = 1.0;
    }
    for col in 0..P {
        let piv = (col..P)
            .max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))
            .unwrap_or(col);
        m.swap(col, piv);
        let d = m[col][col];
        for v in m[col].iter_mut() {
            *v /= d;
        }
        for r in 0..P {
            if r != col {
                let f = m[r][col];
                if f != 0.0 {
                    for c in 0..2 * P {
                        m[r][c] -= f * m[col][c];
                    }
                }
            }
        }
    }
    for (j, &t) in times.iter().enumerate() {
        let s = (t - tk) / h;
        let mut pw = [1.0f64; P];
        for k in 1..P {
            pw[k] = pw[k - 1] * s;
        }
        let (mut a1, mut a2) = (0.0, 0.0);
        for k in 0..P {
            a1 += m[1][P + k] * pw[k];
            a2 += m[2][P + k] * pw[k];
        }
        w1[j] = a1 / h;
        w2[j] = 2.0 * a2 / (h * h);
    }
}

/// Speeds and accelerations of every series in `q` (each sampled at `t`, `t.len() >= window`,
/// strictly increasing) with `window` samples.
pub fn differentiate(t: &[f64], q: &[&[f64]], window: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = t.len();
    let w = window.min(n);
    let half = w / 2;
    let mut qd = vec![vec![0.0; n]; q.len()];
    let mut qdd = vec![vec![0.0; n]; q.len()];
    let mut w1 = vec![0.0; w];
    let mut w2 = vec![0.0; w];
    for k in 0..n {
        let start = k.saturating_sub(half).min(n - w);
        let times = &t[start..start + w];
        weights(times, t[k], &mut w1, &mut w2);
        for (j, series) in q.iter().enumerate() {
            let y = &series[start..start + w];
            qd[j][k] = w1.iter().zip(y).map(|(a, b)| a * b).sum();
            qdd[j][k] = w2.iter().zip(y).map(|(a, b)| a * b).sum();
        }
    }
    (qd, qdd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_cubics_on_uneven_samples() {
        // Non-uniform times (a jittered 1 kHz clock).
        let t: Vec<f64> = (0..60)
            .map(|k| k as f64 * 1e-3 + 3e-4 * ((k * 7 % 5) as f64 - 2.0) / 2.0)
            .collect();
        let q: Vec<f64> = t
            .iter()
            .map(|t| 1.0 - 2.0 * t + 30.0 * t * t - 400.0 * t * t * t)
            .collect();
        let (qd, qdd) = differentiate(&t, &[&q], 11);
        for (k, &tk) in t.iter().enumerate() {
            let v = -2.0 + 60.0 * tk - 1200.0 * tk * tk;
            let a = 60.0 - 2400.0 * tk;
            assert!((qd[0][k] - v).abs() < 1e-8, "{k}: {} vs {v}", qd[0][k]);
            assert!((qdd[0][k] - a).abs() < 1e-5, "{k}: {} vs {a}", qdd[0][k]);
        }
    }

    #[test]
    fn windows() {
        assert!(check_window(21).is_ok());
        assert!(check_window(4).is_err() && check_window(22).is_err() && check_window(3).is_err());
    }
}
