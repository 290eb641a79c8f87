//! Bad run-time inputs to every public entry point of the runtime and the models: NaN and
//! infinite joint values, zero / negative / NaN durations, poses outside the joint limits,
//! wrong vector lengths, non-physical payloads, out-of-range options. Each must give an
//! error (or the documented behaviour, checked here), never a panic, a hang, or a NaN in an
//! `Ok` result.

use robot_energy::energy::{
    EnergyError, EnergyEvaluator, EnergyOptions, Regen, energy, sample_motion,
};
use robot_energy::optimize::bisect_threshold;
use robot_energy::simulate::{
    Bandwidths, Command, FnReference, SimConfig, SimError, Simulator, simulate_point,
    simulate_sweep,
};
use robot_energy::sweep::{Motion, Objective, OptimizeError, Sweeper, joint_limits};
use robot_energy::trajectory::{AccelTime, Profile, Trajectory, TrajectoryError};
use robot_energy::{Inertia, Payload, PmsmState, RobotDynamics};
use robot_generated::Kr5Arc;
use robot_spec::numeric::NumericModel;

const BAD_DURATIONS: [f64; 5] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
const BAD_VALUES: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn poses() -> (Vec<f64>, Vec<f64>) {
    let shipped = robot_generated::find("kr5_arc").expect("shipped");
    let robot = robot_spec::load_str(shipped.yaml, shipped.file).expect("loads");
    let p = |n: &str| robot.pose(n).expect("pose").q.clone();
    (p("start"), p("goal"))
}

fn numeric() -> NumericModel {
    let shipped = robot_generated::find("kr5_arc").expect("shipped");
    NumericModel::new(robot_spec::load_str(shipped.yaml, shipped.file).expect("loads"))
}

fn with(q: &[f64], i: usize, v: f64) -> Vec<f64> {
    let mut q = q.to_vec();
    q[i] = v;
    q
}

/// Payloads no physical body has.
fn bad_payloads() -> Vec<(&'static str, Payload)> {
    let p = Payload {
        mass: 2.0,
        com: [0.0, 0.0, 0.05],
        inertia: Inertia {
            xx: 0.01,
            yy: 0.01,
            zz: 0.01,
            ..Inertia::ZERO
        },
    };
    vec![
        ("negative mass", Payload { mass: -1.0, ..p }),
        (
            "NaN mass",
            Payload {
                mass: f64::NAN,
                ..p
            },
        ),
        (
            "infinite mass",
            Payload {
                mass: f64::INFINITY,
                ..p
            },
        ),
        (
            "NaN com",
            Payload {
                com: [0.0, f64::NAN, 0.0],
                ..p
            },
        ),
        (
            "negative inertia",
            Payload {
                inertia: Inertia {
                    xx: -0.01,
                    ..p.inertia
                },
                ..p
            },
        ),
        (
            "infinite inertia",
            Payload {
                inertia: Inertia {
                    xy: f64::INFINITY,
                    ..p.inertia
                },
                ..p
            },
        ),
    ]
}

fn assert_finite_report(r: &robot_energy::energy::EnergyReport) {
    let vals = [
        r.energy_j,
        r.copper_j,
        r.friction_j,
        r.mechanical_j,
        r.total_j,
        r.error_estimate_j,
        r.tcp_speed_max_mps,
    ];
    assert!(vals.iter().all(|v| v.is_finite()), "{r:?}");
}

#[test]
fn trajectory_constructors_reject_bad_input() {
    let (a, b) = poses();
    let lim = joint_limits(&Kr5Arc);
    let p = Profile::trapezoid(0.25);
    for t in BAD_DURATIONS {
        assert!(matches!(
            Trajectory::ptp(&a, &b, t, p, &lim),
            Err(TrajectoryError::BadDuration(_))
        ));
        assert!(
            Trajectory::through(&[a.clone(), b.clone()], &[t], Profile::Quintic, &lim).is_err()
        );
        assert!(Motion::ptp(&a, &b, p).trajectory(t, &lim).is_err());
    }
    for v in BAD_VALUES {
        for i in [0, 5] {
            let e = Trajectory::ptp(&with(&a, i, v), &b, 1.0, p, &lim).unwrap_err();
            assert!(
                matches!(e, TrajectoryError::NonFinite { joint, .. } if joint == i),
                "{e:?}"
            );
            assert!(Trajectory::ptp(&a, &with(&b, i, v), 1.0, p, &lim).is_err());
        }
    }
    // Outside the limits: A2 goes to -180 .. +65 deg.
    let e = Trajectory::ptp(&a, &with(&b, 1, 2.0), 1.0, p, &lim).unwrap_err();
    assert!(
        matches!(e, TrajectoryError::OutOfLimits { joint: 1, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("joint 2"), "{e}");
    // Wrong lengths, empty poses, too few waypoints, mismatched durations.
    assert!(matches!(
        Trajectory::ptp(&a, &b[..5], 1.0, p, &lim),
        Err(TrajectoryError::WrongLength { .. })
    ));
    assert!(Trajectory::ptp(&[], &[], 1.0, p, &[]).is_err());
    assert!(Trajectory::through(&[a.clone()], &[], p, &lim).is_err());
    assert!(Trajectory::through(&[a.clone(), b.clone()], &[1.0, 1.0], p, &lim).is_err());
    // Fractions outside (0, 0.5], NaN included.
    for f in [0.0, -0.1, 0.6, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Trajectory::ptp(&a, &b, 1.0, Profile::trapezoid(f), &lim),
            Err(TrajectoryError::BadFraction { .. })
        ));
        let s = Profile::SCurve {
            accel: AccelTime::Fraction(0.25),
            jerk_fraction: f,
        };
        assert!(Trajectory::ptp(&a, &b, 1.0, s, &lim).is_err());
    }
    // Rescaling by a bad factor.
    let tr = Trajectory::ptp(&a, &b, 1.5, p, &lim).expect("valid");
    for f in BAD_DURATIONS {
        assert!(tr.rescaled(f, &lim).is_err(), "{f}");
    }
}

#[test]
fn trajectory_evaluation_clamps_time() {
    // Documented: `eval` clamps t to [0, duration], so a time past either end gives the end
    // pose at rest; NaN time gives NaN values (IEEE propagation, no panic).
    let (a, b) = poses();
    let tr = Trajectory::ptp(&a, &b, 1.5, Profile::Quintic, &joint_limits(&Kr5Arc)).unwrap();
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    tr.eval(-1e300, &mut q, &mut qd, &mut qdd);
    assert_eq!(q.to_vec(), a);
    tr.eval(f64::INFINITY, &mut q, &mut qd, &mut qdd);
    assert!(q.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12));
    assert!(qd.iter().all(|v| v.abs() < 1e-12));
    tr.eval(f64::NAN, &mut q, &mut qd, &mut qdd);
    assert!(q.iter().all(|v| v.is_nan()));
}

#[test]
fn extreme_durations_give_an_error_or_finite_numbers() {
    // Durations that are positive and finite but absurd: the energy is either an error
    // (non-finite dynamics) or finite, never NaN in an `Ok`.
    let (a, b) = poses();
    for t in [1e-300, 1e-9, 1e9, 1e300] {
        // Beyond the bounds the trajectory itself is refused, with the reason.
        let tr = match Trajectory::ptp(&a, &b, t, Profile::trapezoid(0.25), &[]) {
            Ok(tr) => tr,
            Err(e) => {
                assert!(
                    matches!(
                        e,
                        TrajectoryError::ProfileOverflow { .. }
                            | TrajectoryError::DurationTooLong(_)
                    ),
                    "{t}: {e:?}"
                );
                continue;
            }
        };
        match energy(&Kr5Arc, &tr, &EnergyOptions::default()) {
            Ok(r) => {
                assert_finite_report(&r);
                if t < 1e-3 {
                    assert!(!r.feasible, "{t} s cannot be feasible");
                }
            }
            Err(e) => assert!(matches!(e, EnergyError::NonFinite(_)), "{t}: {e:?}"),
        }
    }
}

#[test]
fn energy_evaluator_rejects_bad_options_and_payloads() {
    let (a, b) = poses();
    let tr = Trajectory::ptp(&a, &b, 1.5, Profile::trapezoid(0.25), &[]).unwrap();
    let base = EnergyOptions::default();
    for rtol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let o = EnergyOptions { rtol, ..base };
        assert!(matches!(
            EnergyEvaluator::new(&Kr5Arc, o),
            Err(EnergyError::BadOption(_))
        ));
    }
    for nodes in [0, 3, 65, usize::MAX] {
        let o = EnergyOptions { nodes, ..base };
        assert!(EnergyEvaluator::new(&Kr5Arc, o).is_err(), "{nodes}");
    }
    for e in [-0.1, 1.5, f64::NAN] {
        let o = EnergyOptions {
            regen: Regen::Efficiency(e),
            ..base
        };
        assert!(EnergyEvaluator::new(&Kr5Arc, o).is_err(), "{e}");
    }
    for s in ["nan", "inf", "-0.5", "2", "12foo", ""] {
        assert!(Regen::parse(s).is_err(), "{s}");
    }
    for (what, p) in bad_payloads() {
        let o = EnergyOptions {
            payload: Some(p),
            ..base
        };
        assert!(
            matches!(energy(&Kr5Arc, &tr, &o), Err(EnergyError::BadOption(_))),
            "{what}: {:?}",
            energy(&Kr5Arc, &tr, &o)
        );
    }
    // A trajectory for another robot.
    let tr3 = Trajectory::ptp(&[0.0; 3], &[1.0; 3], 1.0, Profile::Quintic, &[]).unwrap();
    assert!(matches!(
        energy(&Kr5Arc, &tr3, &base),
        Err(EnergyError::Dimension(_))
    ));
    assert!(sample_motion(&Kr5Arc, &tr3, &Payload::NONE, 10).is_err());
    // A sample count that cannot be allocated: an error, not a capacity-overflow panic.
    assert!(matches!(
        sample_motion(&Kr5Arc, &tr, &Payload::NONE, usize::MAX),
        Err(EnergyError::BadOption(_))
    ));
    // A tolerance no float can meet and the deepest refinement still ends (bounded work).
    let o = EnergyOptions {
        rtol: 1e-300,
        max_depth: u32::MAX,
        ..base
    };
    match EnergyEvaluator::new(&Kr5Arc, o) {
        Err(EnergyError::BadOption(_)) => {}
        Ok(mut ev) => assert_finite_report(&ev.evaluate(&tr).expect("evaluates")),
        Err(e) => panic!("{e:?}"),
    }
}

#[test]
fn sweep_and_optimum_reject_bad_input() {
    let (a, b) = poses();
    let p = Profile::trapezoid(0.25);
    let opts = EnergyOptions::default();
    // Wrong length, NaN pose, out of limits, bad shares.
    assert!(Sweeper::new(&Kr5Arc, Motion::ptp(&a[..5], &b, p), opts).is_err());
    assert!(Sweeper::new(&Kr5Arc, Motion::ptp(&with(&a, 2, f64::NAN), &b, p), opts).is_err());
    assert!(Sweeper::new(&Kr5Arc, Motion::ptp(&a, &with(&b, 1, 2.0), p), opts).is_err());
    let mut m = Motion::through(vec![a.clone(), b.clone(), a.clone()], p);
    m.shares = vec![0.5, f64::NAN];
    assert!(Sweeper::new(&Kr5Arc, m.clone(), opts).is_err());
    m.shares = vec![1.0];
    assert!(Sweeper::new(&Kr5Arc, m, opts).is_err());
    assert!(Sweeper::new(&Kr5Arc, Motion::ptp(&a, &b, Profile::trapezoid(0.7)), opts).is_err());

    let mut s = Sweeper::new(&Kr5Arc, Motion::ptp(&a, &b, p), opts).expect("valid");
    for t in BAD_DURATIONS {
        assert!(s.point(t).is_err(), "{t}");
        assert!(s.sweep(&[1.5, t]).is_err(), "{t}");
        assert!(s.trajectory(t).is_err(), "{t}");
    }
    for (lo, hi) in [
        (0.0, 2.0),
        (-1.0, 2.0),
        (2.0, 1.0),
        (1.0, 1.0),
        (f64::NAN, 2.0),
        (1.0, f64::INFINITY),
    ] {
        assert!(matches!(
            s.optimal_duration(lo, hi, Objective::Total, 1e-3),
            Err(OptimizeError::BadInterval(_))
        ));
        assert!(
            s.optimal_accel_fraction(1.5, lo / 4.0, hi / 4.0, Objective::Total, 1e-3)
                .is_err()
        );
    }
    for t in BAD_DURATIONS {
        assert!(
            s.optimal_accel_fraction(t, 0.1, 0.5, Objective::Total, 1e-3)
                .is_err()
        );
    }
    assert!(
        s.optimal_accel_fraction(1.5, 0.1, 0.6, Objective::Total, 1e-3)
            .is_err()
    );
    // Too short to be feasible anywhere: an error that says so, not a panic.
    let e = s
        .optimal_duration(0.01, 0.02, Objective::Total, 1e-3)
        .unwrap_err();
    assert!(matches!(e, OptimizeError::Infeasible(_)), "{e:?}");
}

#[test]
fn bisection_ends_for_any_tolerance() {
    // A tolerance below the spacing of floats near the threshold cannot be met; the search
    // must stop when the bracket stops shrinking instead of looping forever.
    for tol in [0.0, 1e-300, -1.0, f64::NAN] {
        let (x, calls) = bisect_threshold(|t| t >= 1.234, 0.0, 5.0, tol);
        assert!((x.expect("found") - 1.234).abs() < 1e-12, "{tol}");
        assert!(calls < 200, "{tol}: {calls} calls");
    }
}

#[test]
fn simulation_rejects_bad_input() {
    let (a, b) = poses();
    let lim = joint_limits(&Kr5Arc);
    let tr = Trajectory::ptp(&a, &b, 1.0, Profile::trapezoid(0.25), &lim).unwrap();
    let base = SimConfig::default();
    let new = |c: Command<'_>, cfg: &SimConfig| Simulator::new(&Kr5Arc, c, cfg).map(|_| ());
    // A reference of the wrong size, or with a bad duration or start.
    let tr3 = Trajectory::ptp(&[0.0; 3], &[1.0; 3], 1.0, Profile::Quintic, &[]).unwrap();
    assert!(matches!(
        new(Command::Track(&tr3), &base),
        Err(SimError::Dimension(_))
    ));
    for d in BAD_DURATIONS {
        let r = FnReference {
            dof: 6,
            duration: d,
            f: |_t: f64, q: &mut [f64], _: &mut [f64], _: &mut [f64]| q.fill(0.0),
        };
        assert!(
            matches!(new(Command::Track(&r), &base), Err(SimError::BadConfig(_))),
            "{d}"
        );
    }
    let nan_start = FnReference {
        dof: 6,
        duration: 1.0,
        f: |_t: f64, q: &mut [f64], _: &mut [f64], _: &mut [f64]| q.fill(f64::NAN),
    };
    assert!(new(Command::Track(&nan_start), &base).is_err());
    // Current command: wrong length and NaN start.
    let iq = |_t: f64, i: &mut [f64]| i.fill(0.0);
    for q0 in [&a[..5], &with(&a, 0, f64::NAN)[..]] {
        let c = Command::Current {
            duration: 0.01,
            q0,
            i_q_ref: &iq,
        };
        assert!(new(c, &base).is_err());
    }
    // Steps, bandwidths, gains, regeneration, payloads.
    for h in BAD_DURATIONS {
        let cfg = SimConfig {
            step: Some(h),
            ..base.clone()
        };
        assert!(
            matches!(new(Command::Track(&tr), &cfg), Err(SimError::BadConfig(_))),
            "{h}"
        );
    }
    // A step so small that the run would never end, or its trace not fit in memory.
    for (h, decimation) in [(1e-15, 0), (1e-12, 1)] {
        let cfg = SimConfig {
            step: Some(h),
            decimation,
            ..base.clone()
        };
        assert!(
            matches!(new(Command::Track(&tr), &cfg), Err(SimError::BadConfig(_))),
            "{h}"
        );
    }
    for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let cfg = SimConfig {
            bandwidths: Bandwidths {
                current: Some(v),
                ..Bandwidths::default()
            },
            ..base.clone()
        };
        assert!(new(Command::Track(&tr), &cfg).is_err(), "{v}");
        let cfg = SimConfig {
            bandwidths: Bandwidths {
                pwm_hz: v,
                ..Bandwidths::default()
            },
            ..base.clone()
        };
        assert!(new(Command::Track(&tr), &cfg).is_err(), "{v}");
    }
    let cfg = SimConfig {
        gains: Some(Vec::new()),
        ..base.clone()
    };
    assert!(matches!(
        new(Command::Track(&tr), &cfg),
        Err(SimError::Dimension(_))
    ));
    let cfg = SimConfig {
        regen: Regen::Efficiency(f64::NAN),
        ..base.clone()
    };
    assert!(new(Command::Track(&tr), &cfg).is_err());
    for (what, p) in bad_payloads() {
        let cfg = SimConfig {
            payload: Some(p),
            ..base.clone()
        };
        assert!(
            matches!(new(Command::Track(&tr), &cfg), Err(SimError::BadConfig(_))),
            "{what}"
        );
    }
    // The study functions take durations from the user.
    let m = Motion::ptp(&a, &b, Profile::trapezoid(0.25));
    for d in BAD_DURATIONS {
        assert!(simulate_point(&Kr5Arc, &m, d, &base).is_err(), "{d}");
        assert!(simulate_sweep(&Kr5Arc, &m, &[d], &base).is_err(), "{d}");
    }
}

/// The slice interface of a model checks every length; non-finite values propagate (the
/// documented behaviour of `RobotDynamics`: NaN in, NaN out, no panic).
fn check_model(m: &dyn RobotDynamics) {
    let n = m.dof();
    let p = Payload::NONE;
    let q = vec![0.1; n];
    let (mut b, mut g, mut t, mut v) = (vec![0.0; n * n], vec![0.0; n], [[0.0; 4]; 4], [0.0; 3]);
    for bad in [n - 1, n + 1, 0] {
        let x = vec![0.1; bad];
        let mut bb = vec![0.0; bad * bad];
        let mut gg = vec![0.0; bad];
        assert!(m.mass_matrix(&x, &p, &mut b).is_err());
        assert!(m.mass_matrix(&q, &p, &mut bb).is_err());
        assert!(m.coriolis_matrix(&q, &x, &p, &mut b).is_err());
        assert!(m.coriolis_matrix(&x, &q, &p, &mut b).is_err());
        assert!(m.coriolis_matrix(&q, &q, &p, &mut bb).is_err());
        assert!(m.gravity(&x, &p, &mut g).is_err());
        assert!(m.gravity(&q, &p, &mut gg).is_err());
        assert!(m.inverse_dynamics(&x, &q, &q, &p, &mut g).is_err());
        assert!(m.inverse_dynamics(&q, &x, &q, &p, &mut g).is_err());
        assert!(m.inverse_dynamics(&q, &q, &x, &p, &mut g).is_err());
        assert!(m.inverse_dynamics(&q, &q, &q, &p, &mut gg).is_err());
        assert!(m.forward_kinematics(&x, &mut t).is_err());
        assert!(m.tcp_velocity(&x, &q, &mut v).is_err());
        assert!(m.tcp_velocity(&q, &x, &mut v).is_err());
    }
    // Index past the last joint: None, not a panic.
    assert!(m.joint_name(n).is_none() && m.joint_limits(n).is_none() && m.drive(n).is_none());
    assert!(
        m.pmsm_derivatives(n, PmsmState::default(), 1.0, 1.0, 1.0)
            .is_none()
    );
    assert!(
        m.pmsm_derivatives(usize::MAX, PmsmState::default(), 1.0, 1.0, 1.0)
            .is_none()
    );
    for bad in BAD_VALUES {
        let x = with(&q, n - 1, bad);
        m.gravity(&x, &p, &mut g).expect("lengths are right");
        assert!(g.iter().any(|v| !v.is_finite()), "{bad}: {g:?}");
        m.inverse_dynamics(&q, &x, &q, &p, &mut g)
            .expect("lengths are right");
        assert!(g.iter().any(|v| !v.is_finite()), "{bad}: {g:?}");
    }
}

#[test]
fn models_check_lengths_and_propagate_non_finite_values() {
    for r in robot_generated::ROBOTS {
        check_model(r.model);
    }
    let num = numeric();
    check_model(&num);
    // NumericModel's own functions.
    let p = Payload::NONE;
    let (q, q5) = (vec![0.1; 6], vec![0.1; 5]);
    let mut out = vec![0.0; 36];
    assert!(num.mass_matrix_derivative(&q5, 0, &p, &mut out).is_err());
    assert!(num.mass_matrix_derivative(&q, 6, &p, &mut out).is_err());
    assert!(
        num.mass_matrix_derivative(&q, 0, &p, &mut out[..35])
            .is_err()
    );
    assert!(num.kinetic_energy(&q, &q5, &p).is_err());
    assert!(num.kinetic_energy(&q5, &q, &p).is_err());
    assert!(num.potential_energy(&q5, &p).is_err());
    assert!(num.tcp_position(&q5).is_err());
    // The generated fixed-size functions take arrays: lengths are checked by the compiler,
    // and NaN propagates.
    let nan = with(&q, 0, f64::NAN);
    let nan: [f64; 6] = nan.try_into().unwrap();
    assert!(Kr5Arc.tcp_position(&nan).iter().any(|v| v.is_nan()));
    assert!(
        Kr5Arc
            .pmsm_voltages(6, PmsmState::default(), 0.0, 0.0, 0.0)
            .is_none()
    );
}
