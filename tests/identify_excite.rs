//! `excite` keeps to the drive limits as well as the joint limits: a motor speed limit below
//! the joint's `qd_max` and a current limit that the unconstrained excitation exceeds hold
//! along the motion, checked by the energy evaluator on the written log (its own feasibility
//! check, sample by sample), not only by the excitation's grid.

#[path = "common/ident.rs"]
mod ident;

use robot_energy::energy::EnergyOptions;
use robot_energy::identify::excite::{DRIVE_MARGIN, Excitation, ExciteOptions, excite};
use robot_energy::recorded::{self, RecordedOptions};
use robot_spec::Robot;
use robot_spec::numeric::NumericModel;

fn opts() -> ExciteOptions {
    ExciteOptions {
        period: 4.0,
        harmonics: 3,
        iterations: 8,
        ..Default::default()
    }
}

/// The written log of `e`, evaluated on `robot` by `energy --trajectory`'s evaluator.
fn evaluate(robot: &Robot, e: &Excitation) -> robot_energy::energy::EnergyReport {
    let names: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
    let csv = e.csv(&names, 500.0, 1);
    let log = recorded::parse_str(&csv, "excite.csv", &names, &RecordedOptions::default()).unwrap();
    robot_energy::recorded::energy::evaluate(
        &NumericModel::new(robot.clone()),
        &log,
        &EnergyOptions::default(),
    )
    .unwrap()
    .report
}

#[test]
fn a_tight_motor_speed_limit_holds_along_the_excitation() {
    let mut robot = ident::nominal();
    // 100:1 gears: 80 rad/s at the motor is 0.8 rad/s at the joint, below qd_max 2.175.
    for j in robot.joints.iter_mut() {
        j.drive.as_mut().unwrap().motor.speed_max = Some(80.0);
    }
    let free = excite(&ident::nominal(), &opts()).unwrap();
    assert!(
        free.peaks.iter().any(|p| p.motor_speed > 80.0),
        "the limit must bind: {:?}",
        free.peaks
    );
    let e = excite(&robot, &opts()).unwrap();
    for (j, p) in e.peaks.iter().enumerate() {
        assert_eq!(p.motor_speed_max, Some(80.0));
        assert!((p.joint_speed_max - 0.8).abs() < 1e-12, "{p:?}");
        assert!(
            p.motor_speed <= DRIVE_MARGIN * 80.0 + 1e-9,
            "joint {j}: {p:?}"
        );
        assert!(
            p.joint_speed <= DRIVE_MARGIN * 0.8 + 1e-9,
            "joint {j}: {p:?}"
        );
    }
    // Bound: some joint uses the whole of its 95 %.
    assert!(
        e.peaks
            .iter()
            .any(|p| p.motor_speed > 0.99 * DRIVE_MARGIN * 80.0)
    );
    let r = evaluate(&robot, &e);
    assert!(r.feasible, "{:?}", r.violations);
}

#[test]
fn a_tight_current_limit_holds_along_the_excitation() {
    let free = excite(&ident::nominal(), &opts()).unwrap();
    // Half the peak current the unconstrained motion needs, on the joint that needs most
    // relative to its gravity load (joint 2 carries the arm).
    let j = 1;
    let limit = 0.5 * free.peaks[j].current;
    let mut robot = ident::nominal();
    robot.joints[j].drive.as_mut().unwrap().motor.i_max = Some(limit);
    let r = evaluate(&robot, &free);
    assert!(
        !r.feasible,
        "the limit must bind on the unconstrained motion"
    );
    let e = excite(&robot, &opts()).unwrap();
    assert_eq!(e.peaks[j].current_max, Some(limit));
    assert!(
        e.peaks[j].current <= DRIVE_MARGIN * limit,
        "{} vs {limit}",
        e.peaks[j].current
    );
    let r = evaluate(&robot, &e);
    assert!(r.feasible, "{:?}", r.violations);
    // The motion still moves (it was scaled, not stopped).
    assert!(
        e.peaks.iter().all(|p| p.joint_speed > 0.05),
        "{:?}",
        e.peaks
    );
}

#[test]
fn a_current_limit_below_the_holding_current_is_an_error() {
    let mut robot = ident::nominal();
    robot.joints[1].drive.as_mut().unwrap().motor.i_max = Some(1e-3);
    let err = excite(&robot, &opts()).unwrap_err();
    assert!(err.contains("current or voltage"), "{err}");
}
