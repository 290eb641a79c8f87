//! Allowed but extreme inputs to the runtime: fractions near zero, huge limits, robot files
//! whose values are each valid but overflow together, massless links. Each must give a
//! correct, finite result or an error that names the input, never a motion that stops short
//! of its goal or a non-finite number in a result.

use robot_energy::energy::{EnergyError, EnergyEvaluator, EnergyOptions, energy};
use robot_energy::mass_matrix_check;
use robot_energy::sweep::{Motion, Sweeper, joint_limits};
use robot_energy::trajectory::{
    AccelTime, MAX_DURATION_S, MIN_PHASE_FRACTION, Profile, Trajectory, TrajectoryError,
};
use robot_spec::numeric::NumericModel;

const TWO_LINK: &str = include_str!("../robot-spec/tests/robots/two_link.yaml");

fn model(yaml: &str) -> NumericModel {
    NumericModel::new(robot_spec::load_str(yaml, "test.yaml").expect("valid robot"))
}

/// The two-link arm with `from` replaced by `to` (once, and it must be there).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(TWO_LINK.matches(from).count(), 1, "{from}");
    TWO_LINK.replacen(from, to, 1)
}

fn report_is_finite(r: &robot_energy::energy::EnergyReport) {
    let mut v = vec![
        r.energy_j,
        r.copper_j,
        r.friction_j,
        r.gear_j,
        r.mechanical_j,
        r.rotor_j,
        r.regenerated_j,
        r.recovered_j,
        r.auxiliary_j,
        r.total_j,
        r.error_estimate_j,
        r.tcp_speed_max_mps,
        r.tcp_speed_mean_mps,
    ];
    for d in &r.drives {
        v.extend([
            d.energy_j,
            d.copper_j,
            d.friction_j,
            d.gear_j,
            d.mechanical_j,
            d.peak_current_a,
            d.peak_voltage_v,
            d.peak_torque_nm,
            d.peak_motor_speed,
            d.peak_joint_speed,
        ]);
    }
    for x in &r.violations {
        v.extend([x.needed, x.limit]);
    }
    assert!(v.iter().all(|x| x.is_finite()), "{r:?}");
}

#[test]
fn the_smallest_allowed_fraction_moves_the_arm_to_its_goal() {
    let m = model(TWO_LINK);
    let lim = joint_limits(&m);
    let (a, b) = ([0.0, 0.0], [0.5, -0.5]);
    let mut e = EnergyEvaluator::new(&m, EnergyOptions::default()).unwrap();
    let mut last = 0.0;
    // Shrinking the acceleration time can only raise the energy (larger accelerations,
    // higher cruise speed is nearly unchanged): no cliff where the motion disappears.
    for f in [0.25, 1e-3, 1e-5, MIN_PHASE_FRACTION] {
        let tr = Trajectory::ptp(&a, &b, 1.0, Profile::trapezoid(f), &lim).unwrap();
        let r = e.evaluate(&tr).unwrap();
        report_is_finite(&r);
        assert!(
            r.energy_j > last,
            "f = {f}: {} J after {last} J",
            r.energy_j
        );
        assert!(r.tcp_speed_max_mps > 0.1, "f = {f}: the arm does not move");
        last = r.energy_j;
    }
    let paper = {
        let tr = Trajectory::ptp(&a, &b, 1.0, Profile::trapezoid(0.25), &lim).unwrap();
        e.evaluate(&tr).unwrap().energy_j
    };
    assert!(last > 2.0 * paper, "{last} J against {paper} J at f = 0.25");
    for f in [1e-7, 1e-12] {
        let tr = Trajectory::ptp(&a, &b, 1.0, Profile::trapezoid(f), &lim);
        assert!(
            matches!(tr, Err(TrajectoryError::PhaseTooShort { .. })),
            "{f}: {tr:?}"
        );
        let s = Sweeper::new(
            &m,
            Motion::ptp(&a, &b, Profile::trapezoid(f)),
            EnergyOptions::default(),
        );
        assert!(matches!(s, Err(EnergyError::Trajectory(_))), "{f}");
    }
}

#[test]
fn tiny_jerk_fractions_and_huge_acceleration_limits_are_refused() {
    let m = model(TWO_LINK);
    let lim = joint_limits(&m);
    let p = Profile::SCurve {
        accel: AccelTime::Fraction(0.25),
        jerk_fraction: 1e-12,
    };
    let e = Trajectory::ptp(&[0.0, 0.0], &[0.5, 0.5], 1.5, p, &lim).unwrap_err();
    assert!(e.to_string().contains("jerk fraction"), "{e}");
    let m = model(&edited("qdd_max: 20.0", "qdd_max: 1.0e15"));
    let lim = joint_limits(&m);
    let p = Profile::Trapezoid(AccelTime::FromLimits);
    let e = Trajectory::ptp(&[0.0, 0.0], &[0.5, 0.0], 1.5, p, &lim).unwrap_err();
    assert!(e.to_string().contains("qdd_max"), "{e}");
}

#[test]
fn valid_values_that_overflow_together_are_named() {
    let q = ([0.0, 0.0], [0.5, -0.5]);
    let run = |yaml: &str, t: f64| {
        let m = model(yaml);
        let tr = Trajectory::ptp(&q.0, &q.1, t, Profile::trapezoid(0.25), &joint_limits(&m))?;
        energy(&m, &tr, &EnergyOptions::default())
    };
    let e = run(&edited("rs: 0.6", "rs: 1.0e300"), 1.0).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("joint 1 (shoulder)") && msg.contains("rs 1e300"),
        "{msg}"
    );
    let e = run(
        &edited("auxiliary_power: 50.0", "auxiliary_power: 1.0e308"),
        10.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("auxiliary_power 1e308"), "{e}");
    // The duration bound holds before any product with it.
    let e = run(TWO_LINK, 1e306).unwrap_err();
    assert!(
        matches!(
            e,
            EnergyError::Trajectory(TrajectoryError::DurationTooLong(_))
        ),
        "{e:?}"
    );
    // The longest allowed duration gives finite numbers.
    let r = run(TWO_LINK, MAX_DURATION_S).unwrap();
    report_is_finite(&r);
}

#[test]
fn a_massless_wrist_without_rotor_inertia_is_diagnosed() {
    let yaml = TWO_LINK
        .replacen("mass: 1.5", "mass: 0.0", 1)
        .replacen(
            "inertia: {xx: 0.001, yy: 0.0205, zz: 0.0205, xy: 0.0, xz: 0.0, yz: 0.0}",
            "inertia: {xx: 0.0, yy: 0.0, zz: 0.0, xy: 0.0, xz: 0.0, yz: 0.0}",
            1,
        )
        .replacen("j: 1.0e-5, b: 0.0}", "j: 0.0, b: 0.0}", 1);
    let yaml = yaml.replacen("payload: {mass: 0.5, com: [0.0, 0.0, 0.02]}\n", "", 1);
    let m = model(&yaml);
    let p = robot_energy::Payload::NONE;
    let msg = mass_matrix_check::diagnose(&m, &[0.0, 0.0], &p)
        .unwrap()
        .expect("singular");
    assert!(
        msg.contains("joint 2 (elbow)") && msg.contains("singular"),
        "{msg}"
    );
    assert!(!msg.contains("joint 1"), "{msg}");
    // The shipped arm is fine.
    assert_eq!(
        mass_matrix_check::diagnose(&model(TWO_LINK), &[0.0, 0.0], &p).unwrap(),
        None
    );
}
