//! Accuracy of `robot_core::trig::sin_cos` against glibc's `sin` and `cos` (correctly rounded
//! in nearly every case) and the `libm` crate: over the joint range, near every multiple of
//! pi/2 (where sin or cos has a zero and the reduction cancels), across wide arguments, and at
//! the special values.

use robot_core::trig::sin_cos;

/// Distance in units in the last place between two finite doubles of the same sign region.
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 { i64::MIN - i } else { i }
    };
    key(a).abs_diff(key(b))
}

/// SplitMix64 in [lo, hi).
struct Rng(u64);
impl Rng {
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Worst ulp error of sin and cos against glibc over `xs`.
fn worst(xs: impl Iterator<Item = f64>) -> (u64, f64) {
    let mut w = (0, 0.0);
    for x in xs {
        let (s, c) = sin_cos(x);
        let e = ulps(s, x.sin()).max(ulps(c, x.cos()));
        if e > w.0 {
            w = (e, x);
        }
    }
    w
}

#[test]
fn within_one_ulp_over_the_joint_range() {
    let mut r = Rng(1);
    let (e, x) = worst(
        (0..400_000).map(|_| r.range(-4.0 * std::f64::consts::PI, 4.0 * std::f64::consts::PI)),
    );
    assert!(e <= 1, "{e} ulp at x = {x:e}");
}

#[test]
fn within_one_ulp_near_the_zeros_of_sin_and_cos() {
    // x = k pi/2 rounded, and its neighbours a few ulp away, for k up to 2^16.
    let mut xs = Vec::new();
    for k in -(1i64 << 16)..=(1 << 16) {
        let x = k as f64 * std::f64::consts::FRAC_PI_2;
        let mut y = x;
        for _ in 0..4 {
            xs.push(y);
            y = f64::from_bits(y.to_bits() + 1);
        }
    }
    let (e, x) = worst(xs.into_iter());
    assert!(e <= 1, "{e} ulp at x = {x:e}");
}

#[test]
fn within_one_ulp_for_wide_and_tiny_arguments() {
    let mut r = Rng(2);
    let (e, x) = worst((0..200_000).map(|_| r.range(-1e6, 1e6)));
    assert!(e <= 1, "{e} ulp at x = {x:e}");
    // Beyond the three-part reduction the libm crate's full reduction takes over.
    let (e, x) = worst((0..2_000).map(|_| r.range(1e7, 1e300)));
    assert!(e <= 1, "{e} ulp at x = {x:e}");
    let (e, x) = worst((0..2_000).map(|_| r.range(-1e-3, 1e-3).powi(5)));
    assert!(e <= 1, "{e} ulp at x = {x:e}");
}

#[test]
fn agrees_with_the_libm_crate_to_the_bit_where_the_method_is_the_same() {
    // The same reduction and kernels as the libm crate's sincos: bit-identical results.
    let mut r = Rng(3);
    for _ in 0..200_000 {
        let x = r.range(-1e4, 1e4);
        let (s, c) = sin_cos(x);
        let (ls, lc) = libm::sincos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (ls.to_bits(), lc.to_bits()),
            "x = {x:e}"
        );
    }
}

#[test]
fn special_values() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    let (s, c) = sin_cos(-0.0);
    assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "x = {x}");
    }
    let tiny = f64::from_bits(1);
    assert_eq!(sin_cos(tiny), (tiny, 1.0));
}
