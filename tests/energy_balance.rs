//! Power balance: with loss-free drives and full regeneration, the drives' energy is the
//! change of the arm's potential energy (it starts and ends at rest).

mod common;

use common::{Planar2, motor};
use robot_energy::energy::{EnergyOptions, Regen, energy};
use robot_energy::trajectory::{AccelTime, Profile, Trajectory};
use robot_energy::{Drive, RobotDynamics};

fn profiles() -> [Profile; 4] {
    [
        Profile::trapezoid(0.3),
        Profile::trapezoid(0.5),
        Profile::SCurve {
            accel: AccelTime::Fraction(0.4),
            jerk_fraction: 0.3,
        },
        Profile::Quintic,
    ]
}

#[test]
fn lossless_drives_deliver_potential_energy() {
    let mut arm = Planar2::with_drives(1.0);
    // No copper, friction or gear loss; the rotor inertia stays (its energy returns to zero).
    let ideal = |n: f64| Drive {
        gear_ratio: n,
        gear_efficiency: 1.0,
        gear_efficiency_backward: 1.0,
        inverter: None,
        motor: motor(0.0, 0.0, 0.0),
    };
    arm.drives = [Some(ideal(100.0)), Some(ideal(-60.0))];
    let a = [-0.3, 0.8];
    let b = [1.2, -0.6];
    for p in profiles() {
        for t in [0.6, 1.5, 4.0] {
            let tr = Trajectory::ptp(&a, &b, t, p, &[]).unwrap();
            let r = energy(&arm, &tr, &EnergyOptions::default()).unwrap();
            let de = arm.potential(&b) - arm.potential(&a);
            // The scale of the integrand: a cancellation between motoring and braking.
            let tol = 1e-9
                * r.drives
                    .iter()
                    .map(|d| d.mechanical_j.abs())
                    .sum::<f64>()
                    .max(de.abs());
            assert!(
                (r.energy_j - de).abs() < tol,
                "{p:?} T={t}: {} vs {de}",
                r.energy_j
            );
            assert!((r.mechanical_j - de).abs() < tol);
            assert!(r.copper_j == 0.0 && r.friction_j.abs() < tol);
        }
    }
}

#[test]
fn ideal_torque_sources_and_via_points() {
    let mut arm = Planar2::with_drives(1.0);
    arm.drives = [None, None];
    let w = vec![vec![0.0, 0.0], vec![1.0, -1.0], vec![-0.5, 0.7]];
    let tr = Trajectory::through(&w, &[1.0, 1.3], Profile::trapezoid(0.25), &[]).unwrap();
    let r = energy(&arm, &tr, &EnergyOptions::default()).unwrap();
    let de = arm.potential(&w[2]) - arm.potential(&w[0]);
    assert!((r.energy_j - de).abs() < 1e-9 * de.abs().max(1.0));
    assert!(r.drives.iter().all(|d| !d.driven && d.copper_j == 0.0));
}

#[test]
fn breakdown_adds_up_with_losses() {
    let arm = Planar2::with_drives(0.85);
    let tr = Trajectory::ptp(
        &[-0.3, 0.8],
        &[1.2, -0.6],
        1.1,
        Profile::trapezoid(0.3),
        &[],
    )
    .unwrap();
    for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.6)] {
        let opts = EnergyOptions {
            regen,
            ..Default::default()
        };
        let r = energy(&arm, &tr, &opts).unwrap();
        let net = r.copper_j + r.friction_j + r.mechanical_j + r.rotor_j;
        let scale = r.copper_j + r.friction_j + r.mechanical_j.abs();
        // energy = int P+ - eta int P-, int P+ - int P- = net.
        let pos = net + r.regenerated_j;
        assert!((r.energy_j - (pos - regen.efficiency() * r.regenerated_j)).abs() < 1e-9 * scale);
        assert!((r.recovered_j - regen.efficiency() * r.regenerated_j).abs() < 1e-12 * scale);
        assert!((r.total_j - r.energy_j - 150.0 * 1.1).abs() < 1e-9 * scale);
        let per: f64 = r.drives.iter().map(|d| d.energy_j).sum();
        assert!((per - net).abs() < 1e-9 * scale);
        assert!(r.gear_j > 0.0 && r.gear_j < r.friction_j);
        assert_eq!(r.drives.len(), arm.dof());
    }
}
