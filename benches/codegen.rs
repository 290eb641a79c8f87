//! Code generation itself, per shipped robot: parsing and validating the YAML, the symbolic
//! derivation of every function (`robot_spec::derive::derive`), and emission of the Rust
//! source (`robot_emit`), i.e. what `robot!` does at compile time. The compile time the
//! generated code adds to a build is measured with cargo, not here (see BENCHMARKS.md).
//!
//! Run: `cargo bench --bench codegen`.
mod common;

use std::hint::black_box;
use std::time::Duration;

const ROBOTS: [&str; 3] = ["planar2", "kr5_arc", "panda"];

fn main() {
    let mut c = common::criterion();
    for name in ROBOTS {
        let s = robot_generated::find(name).expect("shipped robot");
        let robot = robot_spec::load_str(s.yaml, s.file).expect("shipped YAML is valid");
        let mut g = c.benchmark_group(format!("codegen/{name}"));
        g.sample_size(10)
            .warm_up_time(Duration::from_millis(200))
            .measurement_time(Duration::from_secs(2));
        g.bench_function("parse_validate", |b| {
            b.iter(|| black_box(robot_spec::load_str(black_box(s.yaml), s.file).unwrap()))
        });
        g.bench_function("derive", |b| {
            b.iter(|| black_box(robot_spec::derive::derive(black_box(&robot))))
        });
        let dy = robot_spec::derive::derive(&robot);
        g.bench_function("emit", |b| {
            b.iter(|| {
                black_box(
                    robot_emit::robot_tokens_from(black_box(&robot), &dy, None)
                        .to_string()
                        .len(),
                )
            })
        });
        g.bench_function("derive_emit", |b| {
            b.iter(|| {
                black_box(
                    robot_emit::robot_tokens(black_box(&robot), None)
                        .to_string()
                        .len(),
                )
            })
        });
        g.finish();
    }
    c.final_summary();
}
