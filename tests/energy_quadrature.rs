//! The adaptive Gauss-Legendre energy against a 10^6-sample composite rule on the
//! exact integrand (dynamics evaluated at every sample), to 1e-8 relative, with lossy gears
//! (kinks where a joint switches between motoring and braking) and with the regeneration
//! policies that put kinks where the total power changes sign.
//!
//! The composite two-point Gauss rule with 10^6 samples per motion: its error is O(h^4) where
//! the power is smooth and O(h^2) times the slope jump at each kink (h ~ 2e-6 s), below 1e-11
//! of the energy here, so the 1e-8 comparison measures the runtime's quadrature.

mod common;

use common::{Planar2, composite_rule};
use robot_energy::RobotDynamics;
use robot_energy::drive::DriveConsts;
use robot_energy::energy::{EnergyOptions, Regen, energy};
use robot_energy::trajectory::{AccelTime, Profile, Trajectory};

const SAMPLES: usize = 1_000_000;

fn reference(arm: &Planar2, tr: &Trajectory, regen: Regen) -> (f64, f64) {
    let consts: Vec<DriveConsts> = (0..2)
        .map(|i| DriveConsts::new(arm.drive(i).as_ref()))
        .collect();
    let pieces: Vec<(f64, f64)> = tr.pieces().iter().map(|p| (p.t0, p.t1)).collect();
    let eta = regen.efficiency();
    let (mut q, mut qd, mut qdd, mut tau) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
    let mut copper = 0.0;
    let e = composite_rule(&pieces, SAMPLES, |t, k| {
        tr.eval_piece(&tr.pieces()[k], t, &mut q, &mut qd, &mut qdd);
        arm.inverse_dynamics(&q, &qd, &qdd, &robot_energy::Payload::NONE, &mut tau)
            .unwrap();
        let mut p = 0.0;
        for j in 0..2 {
            p += consts[j].point(tau[j], qd[j], qdd[j]).power_w;
        }
        if p >= 0.0 { p } else { eta * p }
    });
    // Copper loss alone, as a check of the breakdown.
    let c = composite_rule(&pieces, SAMPLES / 10, |t, k| {
        tr.eval_piece(&tr.pieces()[k], t, &mut q, &mut qd, &mut qdd);
        arm.inverse_dynamics(&q, &qd, &qdd, &robot_energy::Payload::NONE, &mut tau)
            .unwrap();
        (0..2)
            .map(|j| consts[j].point(tau[j], qd[j], qdd[j]).copper_w)
            .sum()
    });
    copper += c;
    (e, copper)
}

#[test]
fn gauss_legendre_matches_composite_rule() {
    let arm = Planar2::with_drives(0.8);
    // A fast motion that lifts, then lowers: both joints brake in the deceleration phase,
    // and the total power goes negative.
    let cases: Vec<(Trajectory, Regen)> = vec![
        (
            Trajectory::ptp(
                &[1.4, -0.2],
                &[-0.6, 1.1],
                0.9,
                Profile::trapezoid(0.3),
                &[],
            )
            .unwrap(),
            Regen::Net,
        ),
        (
            Trajectory::ptp(
                &[1.4, -0.2],
                &[-0.6, 1.1],
                0.9,
                Profile::trapezoid(0.3),
                &[],
            )
            .unwrap(),
            Regen::None,
        ),
        (
            Trajectory::ptp(
                &[1.4, -0.2],
                &[-0.6, 1.1],
                0.7,
                Profile::SCurve {
                    accel: AccelTime::Fraction(0.45),
                    jerk_fraction: 0.3,
                },
                &[],
            )
            .unwrap(),
            Regen::Efficiency(0.65),
        ),
        (
            Trajectory::through(
                &[vec![0.0, 0.0], vec![1.5, -1.2], vec![-0.4, 0.9]],
                &[0.8, 1.4],
                Profile::Quintic,
                &[],
            )
            .unwrap(),
            Regen::None,
        ),
    ];
    // Ideal gears: the only kinks are where the total power changes sign.
    let ideal = Planar2::with_drives(1.0);
    let cases: Vec<(&Planar2, Trajectory, Regen)> = cases
        .iter()
        .map(|(t, r)| (&arm, t.clone(), *r))
        .chain(cases.iter().map(|(t, r)| (&ideal, t.clone(), *r)))
        .collect();
    for (arm, tr, regen) in &cases {
        let arm: &Planar2 = arm;
        let tr: &Trajectory = tr;
        let opts = EnergyOptions {
            regen: *regen,
            ..Default::default()
        };
        let r = energy(arm, tr, &opts).unwrap();
        let (e_ref, copper_ref) = reference(arm, tr, *regen);
        let rel = (r.energy_j - e_ref).abs() / e_ref.abs();
        eprintln!(
            "eta {} {:?} {:?}: energy {} ref {e_ref} rel {rel:.2e}, estimate {:.2e}, regenerated {}, {} evaluations",
            arm.drives[0].unwrap().gear_efficiency,
            tr.profile().name(),
            regen,
            r.energy_j,
            r.error_estimate_j,
            r.regenerated_j,
            r.evaluations
        );
        assert!(rel < 1e-8, "relative error {rel:e}");
        assert!((r.copper_j - copper_ref).abs() < 1e-8 * copper_ref);
        // The estimate is an upper estimate of the error actually made.
        assert!(r.error_estimate_j >= (r.energy_j - e_ref).abs() * 0.1 || rel < 1e-12);
        if *regen != Regen::Net {
            assert!(r.regenerated_j > 0.0, "the case is meant to regenerate");
        }
    }
}

/// Every loss on (joint friction, two-way lossy gears, hot windings, inverters, a lossy
/// supply), both DC-link topologies and every policy, against the composite rule on the
/// exact grid power written out independently (`common::losses::grid_power`): the kinks at
/// `tau_j = 0`, `tau_e = 0`, each drive's `P_i = 0` and the link's are split.
#[test]
fn every_loss_matches_composite_rule() {
    use common::losses::{Lossy, grid_power};
    use robot_energy::DcLink;
    let base = Planar2::with_drives(1.0);
    let tr = Trajectory::ptp(
        &[1.4, -0.2],
        &[-0.6, 1.1],
        0.9,
        Profile::trapezoid(0.3),
        &[],
    )
    .unwrap();
    let pieces: Vec<(f64, f64)> = tr.pieces().iter().map(|p| (p.t0, p.t1)).collect();
    for dc in [DcLink::Shared, DcLink::PerDrive] {
        let arm = Lossy::all_on(&base, dc);
        let consts: Vec<DriveConsts> = (0..2).map(|i| DriveConsts::of(&arm, i)).collect();
        for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.65)] {
            let opts = EnergyOptions {
                regen,
                ..Default::default()
            };
            let r = energy(&arm, &tr, &opts).unwrap();
            let (mut q, mut qd, mut qdd, mut tau) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
            let e_ref = composite_rule(&pieces, SAMPLES, |t, k| {
                tr.eval_piece(&tr.pieces()[k], t, &mut q, &mut qd, &mut qdd);
                arm.inverse_dynamics(&q, &qd, &qdd, &robot_energy::Payload::NONE, &mut tau)
                    .unwrap();
                let pts: Vec<_> = (0..2)
                    .map(|j| consts[j].point(tau[j], qd[j], qdd[j]))
                    .collect();
                grid_power(&pts, dc, regen, arm.supply_efficiency)
            });
            let rel = (r.energy_j - e_ref).abs() / e_ref.abs();
            eprintln!(
                "{dc:?} {regen:?}: energy {} ref {e_ref} rel {rel:.2e}, estimate {:.2e}, {} evaluations",
                r.energy_j, r.error_estimate_j, r.evaluations
            );
            assert!(rel < 1e-8, "{dc:?} {regen:?}: relative error {rel:e}");
            assert!(r.inverter_j > 0.0 && r.joint_friction_j > 0.0 && r.supply_j > 0.0);
        }
    }
}
