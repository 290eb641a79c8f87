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

/// Every shipped robot (numeric model of its file, and the generated KR 5 arc) with every
/// loss switched on, both DC-link topologies, every policy: input = every loss + change of
/// potential energy (rest to rest), at 1e-9.
#[test]
fn balance_closes_with_every_loss_on_every_shipped_robot() {
    use common::losses::Lossy;
    use robot_energy::DcLink;
    use robot_spec::numeric::NumericModel;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 3, "{files:?}");
    for f in &files {
        let model = NumericModel::new(robot_spec::load(f).unwrap());
        let n = model.dof();
        let payload = model.default_payload();
        let a: Vec<f64> = (0..n).map(|i| 0.3 * (1.1 * i as f64).sin()).collect();
        let b: Vec<f64> = (0..n).map(|i| -0.4 + 0.21 * i as f64).collect();
        let de = model.potential_energy(&b, &payload).unwrap()
            - model.potential_energy(&a, &payload).unwrap();
        for dc in [DcLink::Shared, DcLink::PerDrive] {
            let lossy = Lossy::all_on(&model, dc);
            for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.6)] {
                for p in [Profile::trapezoid(0.25), Profile::Quintic] {
                    let tr = Trajectory::ptp(&a, &b, 1.2, p, &[]).unwrap();
                    let o = EnergyOptions {
                        regen,
                        ..Default::default()
                    };
                    let r = energy(&lossy, &tr, &o).unwrap();
                    check_balance(&r, de, &format!("{} {dc:?} {regen:?} {p:?}", f.display()));
                }
            }
        }
    }
    // The generated KR 5 arc through the same wrapper.
    let kr5 = robot_generated::Kr5Arc;
    let m = Lossy::all_on(&kr5, DcLink::PerDrive);
    let a = [0.2, -1.4, 1.3, 0.1, 0.4, -0.2];
    let b = [-0.6, -1.0, 0.7, 0.5, -0.3, 0.6];
    let model = robot_spec::numeric::NumericModel::new(
        robot_spec::load(&dir.join("kr5_arc.yaml")).unwrap(),
    );
    let pl = kr5.default_payload();
    let de = model.potential_energy(&b, &pl).unwrap() - model.potential_energy(&a, &pl).unwrap();
    let tr = Trajectory::ptp(&a, &b, 1.4, Profile::trapezoid(0.25), &[]).unwrap();
    for regen in [Regen::Net, Regen::None] {
        let o = EnergyOptions {
            regen,
            ..Default::default()
        };
        check_balance(&energy(&m, &tr, &o).unwrap(), de, "generated kr5_arc");
    }
}

fn check_balance(r: &robot_energy::energy::EnergyReport, de: f64, what: &str) {
    let parts = r.copper_j
        + r.friction_j
        + r.joint_friction_j
        + r.inverter_j
        + r.supply_j
        + r.chopper_j
        + r.mechanical_j
        + r.rotor_j;
    let scale = r.copper_j
        + r.friction_j
        + r.joint_friction_j
        + r.inverter_j
        + r.supply_j
        + r.chopper_j
        + r.mechanical_j.abs()
        + r.regenerated_j;
    assert!(
        (r.energy_j - parts).abs() < 1e-9 * scale,
        "{what}: energy {} vs parts {parts}",
        r.energy_j
    );
    assert!(
        (r.mechanical_j - de).abs() < 1e-9 * scale,
        "{what}: mechanical {} vs Delta E_p {de}",
        r.mechanical_j
    );
    assert!(
        r.rotor_j.abs() < 1e-9 * scale,
        "{what}: rotor {}",
        r.rotor_j
    );
    for v in [
        r.joint_friction_j,
        r.inverter_j,
        r.supply_j,
        r.chopper_j,
        r.gear_j,
    ] {
        assert!(v >= -1e-12 * scale, "{what}: a loss is negative: {v}");
    }
    assert!(
        r.joint_friction_j > 0.0
            && (r.inverter_j > 0.0 || r.drives.iter().all(|d| !d.driven))
            && r.supply_j > 0.0,
        "{what}: joint friction {}, inverter {}, supply {}",
        r.joint_friction_j,
        r.inverter_j,
        r.supply_j
    );
    let per: f64 = r.drives.iter().map(|d| d.joint_friction_j).sum();
    assert!((per - r.joint_friction_j).abs() < 1e-9 * scale, "{what}");
}
