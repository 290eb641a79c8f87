//! Sweeps, the optimum, and bad arguments.

mod common;

use common::Planar2;
use robot_energy::energy::{EnergyError, EnergyOptions, energy};
use robot_energy::sweep::{Motion, Objective, OptimizeError, PAPER_DURATIONS, Sweeper};
use robot_energy::trajectory::{AccelTime, Profile, Trajectory, TrajectoryError};
use robot_energy::{Cabinet, JointLimits};

fn arm() -> Planar2 {
    let mut a = Planar2::with_drives(0.9);
    for d in a.drives.iter_mut().flatten() {
        d.motor.i_max = Some(20.0);
    }
    a.cabinet = Cabinet {
        dc_bus: Some(560.0),
        auxiliary_power: 300.0,
        ..Cabinet::default()
    };
    a
}

fn motion() -> Motion {
    Motion::ptp(&[-0.5, 0.3], &[1.3, -0.9], Profile::trapezoid(0.25))
}

#[test]
fn sweep_reports_feasibility_with_reasons() {
    let a = arm();
    let mut s = Sweeper::new(&a, motion(), EnergyOptions::default()).unwrap();
    let pts = s.sweep(&[0.2, 0.5, 1.0, 2.0]).unwrap();
    assert!(!pts[0].feasible);
    assert!(pts[0].reason.contains("current"), "{}", pts[0].reason);
    assert!(pts[3].feasible && pts[3].reason == "feasible");
    for p in &pts {
        let r = p.report.as_ref().unwrap();
        assert!(r.energy_j.is_finite() && r.tcp_speed_max_mps > r.tcp_speed_mean_mps);
        assert!((r.auxiliary_j - 300.0 * p.duration_s).abs() < 1e-9);
    }
    assert_eq!(s.sweep(&PAPER_DURATIONS).unwrap().len(), 6);
}

#[test]
fn optimum_matches_a_dense_scan() {
    let a = arm();
    let mut s = Sweeper::new(&a, motion(), EnergyOptions::default()).unwrap();
    let opt = s
        .optimal_duration(0.1, 5.0, Objective::Total, 1e-6)
        .unwrap();
    let tmin = opt.min_feasible_duration_s.unwrap();
    // The shortest feasible duration: just below it the current limit is hit.
    assert!(!s.point(tmin - 1e-4).unwrap().feasible && s.point(tmin).unwrap().feasible);
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..=4000 {
        let t = tmin + (5.0 - tmin) * k as f64 / 4000.0;
        let p = s.point(t).unwrap();
        if p.feasible && p.report.as_ref().unwrap().total_j < best.0 {
            best = (p.report.unwrap().total_j, t);
        }
    }
    assert!(
        opt.report.total_j <= best.0 + 1e-9 * best.0,
        "{} vs {}",
        opt.report.total_j,
        best.0
    );
    assert!(
        (opt.duration_s - best.1).abs() < 2e-3,
        "{} vs {}",
        opt.duration_s,
        best.1
    );
    assert!(
        opt.duration_s > tmin && opt.duration_s < 5.0,
        "interior optimum"
    );
    assert!(opt.evaluations < 80, "{} evaluations", opt.evaluations);

    // Drive energy alone keeps falling with the duration only until holding costs win.
    let f = s
        .optimal_accel_fraction(1.5, 0.02, 0.5, Objective::Total, 1e-6)
        .unwrap();
    let fa = f.accel_fraction.unwrap();
    let mut best = f64::INFINITY;
    for k in 0..=400 {
        let ff = 0.02 + 0.48 * k as f64 / 400.0;
        let tr =
            Trajectory::ptp(&[-0.5, 0.3], &[1.3, -0.9], 1.5, Profile::trapezoid(ff), &[]).unwrap();
        let r = energy(&a, &tr, &EnergyOptions::default()).unwrap();
        if r.feasible {
            best = best.min(r.total_j);
        }
    }
    assert!(
        f.report.total_j <= best + 1e-9 * best,
        "fraction {fa}: {} vs {best}",
        f.report.total_j
    );
}

#[test]
fn bad_arguments_are_errors_not_panics() {
    let a = arm();
    let mut s = Sweeper::new(&a, motion(), EnergyOptions::default()).unwrap();
    for t in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            s.point(t),
            Err(EnergyError::Trajectory(TrajectoryError::BadDuration(_)))
        ));
    }
    assert!(matches!(
        s.optimal_duration(2.0, 1.0, Objective::Total, 1e-4),
        Err(OptimizeError::BadInterval(_))
    ));
    match s.optimal_duration(0.05, 0.1, Objective::Total, 1e-4) {
        Err(OptimizeError::Infeasible(m)) => assert!(m.contains("no feasible"), "{m}"),
        other => panic!("{other:?}"),
    }
    let wrong = Motion::ptp(&[0.0], &[1.0], Profile::trapezoid(0.25));
    let e = Sweeper::new(&a, wrong, EnergyOptions::default())
        .err()
        .unwrap();
    assert!(e.to_string().contains("joint values"), "{e}");
    // Acceleration from limits that the robot does not give.
    let m = motion().with_profile(Profile::Trapezoid(AccelTime::FromLimits));
    assert!(matches!(
        Sweeper::new(&a, m.clone(), EnergyOptions::default()),
        Err(EnergyError::Trajectory(TrajectoryError::NoAccelLimits))
    ));
    // With limits, a too-short duration is an infeasible point with the reason.
    let mut b = arm();
    b.limits = [JointLimits {
        qdd_max: Some(5.0),
        ..Default::default()
    }; 2];
    let mut s = Sweeper::new(&b, m, EnergyOptions::default()).unwrap();
    let p = s.point(0.5).unwrap();
    assert!(!p.feasible && p.report.is_none() && p.reason.contains("acceleration limits"));
    assert!(s.point(3.0).unwrap().report.is_some());
    assert!(matches!(
        s.optimal_accel_fraction(1.0, 0.1, 0.4, Objective::Total, 1e-4),
        Ok(_) | Err(OptimizeError::Infeasible(_))
    ));
}

#[test]
fn a_parallel_sweep_gives_the_sequential_points_bit_for_bit() {
    // The shipped KR 5 arc with every loss of its file: kinks, splits, infeasible points.
    let kr5 = robot_generated::find("kr5_arc").unwrap();
    let robot = robot_spec::load_str(kr5.yaml, kr5.file).unwrap();
    let (start, goal) = (
        &robot.pose("start").unwrap().q,
        &robot.pose("goal").unwrap().q,
    );
    let motion = Motion::ptp(start, goal, Profile::trapezoid(0.25));
    let durations: Vec<f64> = (0..61).map(|k| 0.4 + 0.05 * k as f64).collect();
    let mut s = Sweeper::new(kr5.model, motion, EnergyOptions::default()).unwrap();
    let sequential = s.sweep(&durations).unwrap();
    assert!(sequential.iter().any(|p| !p.feasible) && sequential.iter().any(|p| p.feasible));
    for threads in [1, 2, 3, 8] {
        let mut seen = Vec::new();
        let parallel = s
            .sweep_parallel(&durations, threads, |k| seen.push(k))
            .unwrap();
        assert_eq!(
            format!("{parallel:?}"),
            format!("{sequential:?}"),
            "{threads} threads"
        );
        assert_eq!(
            seen.last(),
            Some(&durations.len()),
            "{threads} threads: {seen:?}"
        );
    }
    // A bad duration: the error of the first bad one, as the sequential sweep gives.
    let bad = [1.5, 2.0, -1.0, 1.0, f64::NAN, 3.0];
    let want = s.sweep(&bad).unwrap_err();
    for threads in [2, 4] {
        let got = s.sweep_parallel(&bad, threads, |_| {}).unwrap_err();
        assert_eq!(got.to_string(), want.to_string(), "{threads} threads");
    }
}
