//! `sin` and `cos` of one angle, as the generated dynamics call them once per joint:
//! robot-core's shared-reduction `trig::sin_cos` against `f64::sin_cos` (glibc's `sin` and `cos`,
//! two calls) and the `libm` crate's `sincos`, over 4096 seeded angles in the joint range
//! `[-2 pi, 2 pi]` and 4096 over `[-1e5, 1e5]`.
//!
//! Run: `cargo bench --bench trig`. Instruction counts: `valgrind --tool=callgrind
//! --callgrind-out-file=/dev/null <bench binary> --instructions WHICH K` runs WHICH (`fast`,
//! `std` or `libm`) over the joint-range angles K times; divide the difference between two K
//! by 4096 per K.
mod common;

use std::hint::black_box;

use criterion::BenchmarkId;

const N: usize = 4096;

fn angles(seed: u64, lo: f64, hi: f64) -> Vec<f64> {
    let mut r = common::Rng::new(seed);
    (0..N).map(|_| r.range(lo, hi)).collect()
}

type SinCos = fn(f64) -> (f64, f64);

const FUNCTIONS: [(&str, SinCos); 3] = [
    ("fast", robot_core::trig::sin_cos),
    ("std", f64::sin_cos),
    ("libm", libm::sincos),
];

fn sum(f: SinCos, xs: &[f64]) -> f64 {
    let mut acc = 0.0;
    for &x in xs {
        let (s, c) = f(black_box(x));
        acc += s + c;
    }
    acc
}

fn main() {
    let two_pi = 2.0 * std::f64::consts::PI;
    let joint = angles(1, -two_pi, two_pi);
    let wide = angles(2, -1e5, 1e5);
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--instructions") {
        let which = args.get(i + 1).map(String::as_str).unwrap_or("fast");
        let k: usize = args.get(i + 2).and_then(|s| s.parse().ok()).unwrap_or(1);
        let f = FUNCTIONS
            .iter()
            .find(|(n, _)| *n == which)
            .expect("fast, std or libm")
            .1;
        for _ in 0..k {
            black_box(sum(f, &joint));
        }
        return;
    }
    let mut c = common::criterion();
    for (range, xs) in [("joint range", &joint), ("|x| < 1e5", &wide)] {
        let mut g = c.benchmark_group(format!("sin_cos x{N}/{range}"));
        for (name, f) in FUNCTIONS {
            g.bench_with_input(BenchmarkId::from_parameter(name), xs, |b, xs| {
                b.iter(|| sum(f, xs))
            });
        }
        g.finish();
    }
    c.final_summary();
}
