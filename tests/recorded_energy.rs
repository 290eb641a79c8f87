//! The energy of a recorded motion: a log sampled from a planned motion gives the planned
//! motion's energy (same drive and loss model, every loss on), with the log's derivatives or
//! with the smoothing differentiator; the comparison with measured columns; located errors
//! for bad logs.

mod common;

use common::cli;
use common::losses::Lossy;
use robot_energy::energy::{EnergyOptions, Regen, energy};
use robot_energy::recorded::synthetic::{SyntheticOptions, synthesize};
use robot_energy::recorded::{self, RecordedOptions};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_energy::{DcLink, RobotDynamics};

fn kr5() -> &'static dyn RobotDynamics {
    robot_generated::find("kr5_arc").unwrap().model
}

fn start_goal() -> (Vec<f64>, Vec<f64>) {
    let robot =
        robot_spec::load_str(robot_generated::find("kr5_arc").unwrap().yaml, "kr5").unwrap();
    (
        robot.pose("start").unwrap().q.clone(),
        robot.pose("goal").unwrap().q.clone(),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Every loss on, under each policy and link: the recorded energy of a 1 kHz log of a quintic
/// PTP equals the evaluator's (trapezoidal rule: O(h^2)).
#[test]
fn sampled_planned_motion_has_the_planned_energy() {
    let (a, b) = start_goal();
    let tr = Trajectory::ptp(&a, &b, 1.5, Profile::Quintic, &[]).unwrap();
    let motion = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| tr.eval(t, q, qd, qdd);
    for dc in [DcLink::Shared, DcLink::PerDrive] {
        let m = Lossy::all_on(kr5(), dc);
        for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.6)] {
            let opts = EnergyOptions {
                regen,
                ..Default::default()
            };
            let planned = energy(&m, &tr, &opts).unwrap();
            let syn = SyntheticOptions {
                derivatives: true,
                ..Default::default()
            };
            let text = synthesize(&m, &motion, 1.5, &opts, &syn).unwrap();
            let names = recorded::joint_names(&m);
            let log =
                recorded::parse_str(&text, "log.csv", &names, &RecordedOptions::default()).unwrap();
            let r = recorded::energy::evaluate(&m, &log, &opts).unwrap().report;
            let what = format!("{dc:?} {regen:?}");
            assert!(
                rel(r.energy_j, planned.energy_j) < 2e-5,
                "{what}: {} vs {}",
                r.energy_j,
                planned.energy_j
            );
            for (x, y, k) in [
                (r.copper_j, planned.copper_j, "copper"),
                (r.friction_j, planned.friction_j, "friction"),
                (
                    r.joint_friction_j,
                    planned.joint_friction_j,
                    "joint friction",
                ),
                (r.inverter_j, planned.inverter_j, "inverter"),
                (r.mechanical_j, planned.mechanical_j, "mechanical"),
                (r.regenerated_j, planned.regenerated_j, "regenerated"),
                (r.total_j, planned.total_j, "total"),
            ] {
                assert!(
                    (x - y).abs() < 2e-5 * planned.energy_j.abs().max(1.0),
                    "{what} {k}: {x} vs {y}"
                );
            }
            assert!(
                r.supply_j > 0.0 && (r.supply_j - planned.supply_j).abs() < 1e-4 * planned.supply_j
            );
            // The error estimate is of the size of the difference.
            assert!(r.error_estimate_j < 1e-3 * planned.energy_j.abs());
        }
    }
}

/// Positions only, rounded to a 20-bit encoder behind a 100:1 gear: the smoothing
/// differentiator recovers the energy within 0.5 %.
#[test]
fn positions_only_through_the_differentiator() {
    let (a, b) = start_goal();
    let tr = Trajectory::ptp(&a, &b, 1.5, Profile::Quintic, &[]).unwrap();
    let motion = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| tr.eval(t, q, qd, qdd);
    let m = Lossy::all_on(kr5(), DcLink::Shared);
    let opts = EnergyOptions::default();
    let planned = energy(&m, &tr, &opts).unwrap();
    let syn = SyntheticOptions {
        q_resolution: 2.0 * std::f64::consts::PI / (1u64 << 20) as f64 / 100.0,
        power: true,
        ..Default::default()
    };
    let text = synthesize(&m, &motion, 1.5, &opts, &syn).unwrap();
    let log = recorded::parse_str(
        &text,
        "log.csv",
        &recorded::joint_names(&m),
        &RecordedOptions::default(),
    )
    .unwrap();
    let r = recorded::energy::evaluate(&m, &log, &opts).unwrap();
    assert!(
        rel(r.report.energy_j, planned.energy_j) < 5e-3,
        "{} vs {}",
        r.report.energy_j,
        planned.energy_j
    );
    let p = r.comparison.power.unwrap();
    // Measured power is the exact model's: the difference is the differentiator's.
    assert!(p.relative_difference.abs() < 5e-3, "{p:?}");
    assert!(p.rmse_w < 0.05 * p.measured_j / 1.5, "{p:?}");
}

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("recorded-energy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn cli_errors_name_file_line_and_column() {
    let header = "t,q1,q2";
    let cases = [
        (
            "twice.csv",
            format!("{header}\n0,0,0\n0.001,0,0\n0.001,0,0\n"),
            ":4: column `t`: time 0.001 s does not increase",
        ),
        (
            "nan.csv",
            format!("{header}\n0,0,0\n0.001,NaN,0\n"),
            ":3: column `q1`: `NaN` is not a finite number",
        ),
        (
            "missing.csv",
            "t,q1,qd_2\n0,0,0\n".to_string(),
            "no position column for joint(s) 2",
        ),
        (
            "few.csv",
            format!("{header}\n0,0,0\n0.001,0,0\n"),
            "2 samples, too few: at least 21",
        ),
        (
            "text.csv",
            format!("{header}\n0,zero,0\n"),
            ":2: column `q1`: `zero` is not a number",
        ),
    ];
    for (name, text, want) in cases {
        let p = write(name, &text);
        let out = cli::run(&["energy", "planar2", "--trajectory", p.to_str().unwrap()]);
        let err = cli::text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(name) && err.contains(want), "{name}: {err}");
    }
    let out = cli::run(&["energy", "kr5_arc", "--trajectory", "/dev/zero"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(cli::text(&out.stderr).contains("character device"));
    let out = cli::run(&[
        "energy",
        "kr5_arc",
        "--trajectory",
        "x.csv",
        "--duration",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
