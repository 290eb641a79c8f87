//! `sin` and `cos` of one angle together, for the generated code's hot paths.
//!
//! `f64::sin_cos` is two separate libm calls (each reducing the argument again) behind a
//! function-call boundary; the generated dynamics call it once per joint, so it was half the
//! cost of the generated inverse dynamics. This version reduces the argument once, shares it
//! between both kernels and inlines into the caller.
//!
//! Method (the classic fdlibm one, written out here for one shared reduction):
//! - Range reduction `x = n pi/2 + y`, `|y| <= pi/4`, by Cody-Waite with `pi/2` split into
//!   three 33-bit parts and their tails, a second and third round only when the first
//!   cancels (x near a multiple of pi/2): the reduced argument is carried as `y0 + y1`, exact
//!   to about 118-151 bits, so `sin` near its zeros (`x ~ k pi`) keeps its relative accuracy.
//!   This covers `|x| < 2^20 pi/2` (about 1.6 million rad); beyond, and for infinities and
//!   NaN, the `libm` crate's full Payne-Hanek reduction is used.
//! - On `[-pi/4, pi/4]`, fdlibm's minimax polynomials: degree 13 for `sin` and 14 for `cos`,
//!   whose approximation error is below 2^-58 relative, with the tail `y1` folded in to
//!   first order.
//! - The quadrant is applied by a `match` (a jump table) and `|x| < pi/4` skips the
//!   reduction: branches that random angles mispredict, but whose outcome changes rarely along
//!   a trajectory, which is what the runtime evaluates. A branchless variant (bit masks, no
//!   early return) was measured 11-18 % faster on 20 000 random states, up to 30 % slower on a
//!   small repeating set, no different on the energy path, with 20-25 more instructions per
//!   call (BENCHMARKS.md, sin/cos section).
//!
//! Accuracy: within 1 ulp of glibc's `sin` and `cos` (which round correctly in nearly every
//! case): over `[-4 pi, 4 pi]`, 3.1 % of 2 million seeded values differ from glibc's, each by
//! 1 ulp, the rest are equal; bit-identical to the `libm` crate's `sincos`, which uses the same
//! method, except below `pi/4`, where that crate evaluates `sin` without the tail term (1.3 %
//! of such values differ by 1 ulp). `tests/trig.rs` checks the 1 ulp bound over the joint
//! range, near every multiple of `pi/2` up to `2^16 pi/2`, up to `1e6` rad and beyond, and at
//! the special values. No table: the constants below are the whole data.

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    if ix < 0x3fe9_21fb {
        // |x| < pi/4: no reduction.
        return (sin_kernel(x, 0.0), cos_kernel(x, 0.0));
    }
    if ix >= MEDIUM_LIMIT {
        return libm::sincos(x);
    }
    let (n, y0, y1) = reduce(x, ix);
    let (s, c) = (sin_kernel(y0, y1), cos_kernel(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// High word of `2^20 pi/2`: up to here the three-part reduction is exact enough.
const MEDIUM_LIMIT: u32 = 0x4139_21fb;

/// `1.5 / EPSILON`: adding and subtracting it rounds to the nearest integer.
const TO_INT: f64 = 1.5 / f64::EPSILON;
const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
// pi/2 = PIO2_1 + PIO2_2 + PIO2_3 + PIO2_3T, each of the first three with 33 significant bits
// so that n * PIO2_k is exact for |n| < 2^20; PIO2_kT = pi/2 - (PIO2_1 + ... + PIO2_k).
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);

/// `x = n pi/2 + y0 + y1` for `pi/4 <= |x| < 2^20 pi/2`; `ix` is the high word of `|x|`.
#[inline(always)]
fn reduce(x: f64, ix: u32) -> (i32, f64, f64) {
    let f_n = (x * INV_PIO2 + TO_INT) - TO_INT;
    let n = f_n as i32;
    let mut r = x - f_n * PIO2_1;
    let mut w = f_n * PIO2_1T;
    let mut y0 = r - w;
    let ex = (ix >> 20) as i32;
    let exponent = |y: f64| ((y.to_bits() >> 52) & 0x7ff) as i32;
    // The first round loses the bits that cancelled; refine only when many did.
    if ex - exponent(y0) > 16 {
        let t = r;
        w = f_n * PIO2_2;
        r = t - w;
        w = f_n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            let t = r;
            w = f_n * PIO2_3;
            r = t - w;
            w = f_n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    (n, y0, (r - y0) - w)
}

// Minimax coefficients of sin(x)/x - 1 and cos(x) - 1 + x^2/2 on [-pi/4, pi/4] (fdlibm).
const S1: f64 = -1.666_666_666_666_663_2e-1;
const S2: f64 = 8.333_333_333_322_49e-3;
const S3: f64 = -1.984_126_982_985_795e-4;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;
const C1: f64 = 4.166_666_666_666_660_2e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_174_8e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// `sin(x + y)` for `|x| <= pi/4`, `|y|` below half an ulp of `x`.
#[inline(always)]
fn sin_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    // sin(x + y) ~ sin x + y cos x, and cos x ~ 1 - x^2/2 is enough for the tail.
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// `cos(x + y)` for `|x| <= pi/4`, `|y|` below half an ulp of `x`.
#[inline(always)]
fn cos_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    // 1 - hz rounded, plus what the rounding lost, then the polynomial and the tail -x y.
    one_minus + (((1.0 - one_minus) - hz) + (z * r - x * y))
}
