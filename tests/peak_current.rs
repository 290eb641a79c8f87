//! The evaluator's peak q current is the largest current the motion needs while it moves: the
//! supremum of `|i_q(t)|` over the open interval `(0, T)`, i.e. including the one-sided limits
//! at the ends, not the value at the instants `t = 0` and `t = T` themselves.
//!
//! At those instants the joint speed is exactly zero, where the drive model takes the gear's
//! motoring branch and no Coulomb friction (a joint at rest), while the reference still has the
//! acceleration of the phase that starts or ends there. That combination exists at no instant of
//! the real motion: with a lossy gear or Coulomb friction it is up to `1 / eta^2` (or `tau_c /
//! k_t`) above anything the drive carries, and it made `energy` report a peak 10-25 % above the
//! full simulation's (issue 12).
mod common;

use common::{OneLink, motor};
use robot_energy::drive::DriveConsts;
use robot_energy::energy::{EnergyOptions, energy};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_energy::{Drive, JointLimits, RobotDynamics};

fn link(eta: f64, tau_c: f64) -> OneLink {
    OneLink {
        mass: 6.0,
        l: 0.3,
        izz: 0.05,
        drive: Some(Drive {
            gear_ratio: 80.0,
            gear_efficiency: eta,
            gear_efficiency_backward: eta,
            motor: motor(0.6, 1e-4, tau_c),
            inverter: None,
        }),
        limits: JointLimits::default(),
        cabinet: Default::default(),
    }
}

/// `max |i_q|` of the drive model over `n` points strictly inside `(0, T)`.
fn dense_peak(robot: &OneLink, tr: &Trajectory, n: usize) -> f64 {
    let c = DriveConsts::new(robot.drive(0).as_ref());
    let p = robot.default_payload();
    let (mut q, mut qd, mut qdd, mut tau) = ([0.0], [0.0], [0.0], [0.0]);
    let mut peak: f64 = 0.0;
    for k in 1..n {
        let t = tr.duration() * k as f64 / n as f64;
        tr.eval(t, &mut q, &mut qd, &mut qdd);
        robot.inverse_dynamics(&q, &qd, &qdd, &p, &mut tau).unwrap();
        peak = peak.max(c.point(tau[0], qd[0], qdd[0]).i_q.abs());
    }
    peak
}

#[test]
fn peak_current_is_the_supremum_over_the_motion() {
    // Lifting, lowering (gravity drives the motor: braking through the gear), and a swing
    // through the bottom; each with an ideal gear, a lossy gear, Coulomb friction, and both.
    let motions = [(-0.5, 1.0), (1.0, -0.5), (-1.2, -1.9)];
    let mut worst: f64 = 0.0;
    for (eta, tau_c) in [(1.0, 0.0), (0.8, 0.0), (1.0, 0.05), (0.8, 0.05)] {
        let robot = link(eta, tau_c);
        for (a, b) in motions {
            for profile in [Profile::trapezoid(0.25), Profile::Quintic] {
                let tr =
                    Trajectory::ptp(&[a], &[b], 0.8, profile, &[JointLimits::default()]).unwrap();
                let r = energy(&robot, &tr, &EnergyOptions::default()).unwrap();
                let got = r.drives[0].peak_current_a;
                let want = dense_peak(&robot, &tr, 200_000);
                worst = worst.max((got - want).abs() / want);
                // Dense sampling misses the supremum by O((T/n)^2) at a smooth maximum and by
                // O(T/n) next to a jump. The evaluator takes its peak from the 16 nodes of each
                // piece (with the ends), refined by a parabola through three nodes: measured
                // within 0.25 % of the supremum here (a parabola over nodes a tenth of the
                // motion apart). The value at the resting instants was 20-35 % above it.
                assert!(
                    (got - want).abs() <= 5e-3 * want,
                    "eta {eta}, tau_c {tau_c}, {a} -> {b}, {}: evaluator peak {got} A, \
                     supremum over (0, T) {want} A",
                    profile.name()
                );
            }
        }
    }
    println!("largest relative difference from the supremum: {worst:.2e}");
}
