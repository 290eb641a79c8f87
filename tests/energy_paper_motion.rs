//! The paper's motion on the shipped KR 5 arc: `sweep kr5_arc --from paper_start --to
//! paper_goal` at the paper's durations reports mean TCP speeds within 25 % of the "robot
//! velocity" column of its Table 1 (the poses are chosen in kr5_arc.yaml from that column).

mod common;

use common::cli::{json_ok, run};

/// Table 1 of the paper: duration (s) and robot velocity (m/s).
const TABLE_1: [(f64, f64); 6] = [
    (1.3, 0.11430),
    (1.4, 0.09648),
    (1.5, 0.09434),
    (1.6, 0.09045),
    (1.7, 0.08890),
    (2.0, 0.06300),
];

#[test]
fn paper_motion_matches_table_1_velocities() {
    let out = run(&[
        "sweep",
        "kr5_arc",
        "--from",
        "paper_start",
        "--to",
        "paper_goal",
        "--durations",
        "1.3,1.4,1.5,1.6,1.7,2",
        "--json",
    ]);
    let v = json_ok(&out);
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), TABLE_1.len());
    for (p, (t, want)) in points.iter().zip(TABLE_1) {
        assert_eq!(p["duration_s"].as_f64(), Some(t));
        let got = p["tcp_speed_mean_mps"]
            .as_f64()
            .expect("tcp_speed_mean_mps");
        let rel = (got - want) / want;
        assert!(
            rel.abs() <= 0.25,
            "T = {t} s: mean TCP speed {got} m/s, Table 1 {want} m/s ({:+.1} %)",
            100.0 * rel
        );
        assert!(
            p["feasible"].as_bool().unwrap(),
            "T = {t} s: {}",
            p["reason"]
        );
    }
}
