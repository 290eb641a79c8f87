//! Both simulations model every loss the algebraic evaluator models (joint-side friction, gear
//! efficiency both ways, hot windings, inverter, supply, shared or per-drive DC links), with the
//! same equations: on `tests/robots/all_losses.yaml`, where every one of them is on, the
//! default (feed-forward) simulation agrees with the evaluator on energy and on each drive's
//! peak current, and both simulations' energy balances close.
//!
//! The runs are long (tens of thousands of RK4 steps of the numeric KR 5 arc model): ignored in
//! debug builds, run optimised by `.ci/run`
//! (`cargo test --release --test simulate_all_losses`).

mod common;

use common::sim::{POLICIES_AND_LINKS, link_case, paper_balances};
use robot_energy::RobotDynamics;
use robot_energy::energy::{Regen, energy};
use robot_energy::simulate::{
    Command, PaperConfig, SimConfig, Simulator, Structure, compare, simulate,
};
use robot_energy::sweep::joint_limits;
use robot_energy::trajectory::{Profile, Trajectory};
use robot_spec::numeric::NumericModel;

fn all_losses() -> (NumericModel, Vec<f64>, Vec<f64>) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/robots/all_losses.yaml");
    let robot = robot_spec::load(&path).expect("tests/robots/all_losses.yaml loads");
    let a = robot.pose("start").unwrap().q.clone();
    let b = robot.pose("goal").unwrap().q.clone();
    (NumericModel::new(robot), a, b)
}

/// Every loss is on in the file, so a test on it exercises every term.
fn assert_every_loss_on(m: &NumericModel) {
    for i in 0..m.dof() {
        let d = m.drive(i).unwrap();
        let f = m.joint_friction(i);
        assert!(f.coulomb > 0.0 && f.viscous > 0.0, "joint {i} friction");
        assert!(d.gear_efficiency < 1.0 && d.gear_efficiency_backward < d.gear_efficiency);
        assert!(d.motor.resistance() > d.motor.rs && d.motor.tau_c > 0.0);
        assert!(d.inverter.is_some());
    }
    assert!(m.cabinet().supply_efficiency < 1.0);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_all_losses`"
)]
fn feed_forward_simulation_agrees_with_the_evaluator() {
    let (model, a, b) = all_losses();
    assert_every_loss_on(&model);
    let limits = joint_limits(&model);
    let mut lines = Vec::new();
    let (mut worst_e, mut worst_i): (f64, f64) = (0.0, 0.0);
    for t_f in [1.5, 2.0] {
        let tr = Trajectory::ptp(&a, &b, t_f, Profile::trapezoid(0.25), &limits).unwrap();
        for (regen, dc_link) in POLICIES_AND_LINKS {
            let case = link_case(&model, regen, dc_link);
            let alg = energy(&model, &tr, &case.opts).unwrap();
            let sim = simulate(&case.model, Command::Track(&tr), &case.config).unwrap();
            assert!(
                alg.feasible && sim.feasible,
                "{} / {}",
                alg.reason(),
                sim.reason()
            );
            assert_eq!(sim.report.dc_link, dc_link);
            let c = compare(&sim, &alg);
            let p = &c.parts;
            lines.push(format!(
                "T {t_f} s {} {dc_link:?}: sim {:.4} J, algebraic {:.4} J ({:+.4} %); \
                     differences: copper {:+.4}, friction {:+.4} (gear {:+.4}), joint friction \
                     {:+.4}, inverter {:+.4}, supply {:+.4}, chopper {:+.4}, mechanical {:+.4}, \
                     magnetic {:+.4}, rest {:+.1e} J; tracking {:.1e} rad",
                regen.label(),
                sim.energy.energy_j,
                alg.energy_j,
                c.energy_difference_pct,
                p.copper.difference_j,
                p.friction.difference_j,
                p.gear.difference_j,
                p.joint_friction.difference_j,
                p.inverter.difference_j,
                p.supply.difference_j,
                p.chopper.difference_j,
                p.mechanical.difference_j,
                p.magnetic.difference_j,
                c.rest_j,
                sim.max_tracking_error,
            ));
            for pk in &c.peak_current {
                lines.push(format!(
                    "    A{}: peak current simulated {:.4} A, algebraic |i_q| {:.4} A \
                         ({:+.2} %)",
                    pk.joint,
                    pk.simulated_peak_current_a,
                    pk.algebraic_peak_i_q_a,
                    pk.difference_pct
                ));
                worst_i = worst_i.max(pk.difference_pct.abs());
            }
            worst_e = worst_e.max(c.energy_difference_pct.abs());
            assert!(c.energy_difference_pct.abs() < 2.0, "{}", lines.join("\n"));
            assert!(
                c.peak_current
                    .iter()
                    .all(|pk| pk.difference_pct.abs() < 5.0),
                "{}",
                lines.join("\n")
            );
            // Every loss is there in both, and the split agrees part by part too.
            for (name, d) in [
                ("copper", p.copper),
                ("joint friction", p.joint_friction),
                ("inverter", p.inverter),
                ("gear", p.gear),
                ("supply", p.supply),
            ] {
                assert!(d.algebraic_j > 0.0 && d.simulated_j > 0.0, "{name}: {d:?}");
                assert!(
                    (d.difference_j / d.algebraic_j).abs() < 0.02,
                    "{name}: {d:?}\n{}",
                    lines.join("\n")
                );
            }
            // The parts add up to the energy: both balances close.
            assert!(
                c.rest_j.abs() < 1e-6 * (alg.energy_j.abs() + alg.regenerated_j),
                "rest {}",
                c.rest_j
            );
        }
    }
    println!("{}", lines.join("\n"));
    println!("largest differences: energy {worst_e:.4} %, peak current {worst_i:.2} %");
}

/// Input = every loss + change of the arm's potential and kinetic energy, with every loss on,
/// in the feed-forward structure (`Simulator`, so the final pose can be read).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_all_losses`"
)]
fn feed_forward_balance_closes_with_every_loss() {
    let (model, a, b) = all_losses();
    let limits = joint_limits(&model);
    let tr = Trajectory::ptp(&a, &b, 1.5, Profile::trapezoid(0.25), &limits).unwrap();
    let payload = model.default_payload();
    for regen in [Regen::Net, Regen::None] {
        let config = SimConfig {
            regen,
            ..SimConfig::default()
        };
        let mut sim = Simulator::new(&model, Command::Track(&tr), &config).unwrap();
        let e_p0 = model.potential_energy(sim.q(), &payload).unwrap();
        while !sim.done() {
            sim.step().unwrap();
        }
        let e_p1 = model.potential_energy(sim.q(), &payload).unwrap();
        let r = sim.finish().unwrap();
        let e = r.energy;
        let scale = e.drawn_j + e.regenerated_j;
        let losses = e.copper_j
            + e.friction_j
            + e.joint_friction_j
            + e.inverter_j
            + e.supply_j
            + e.chopper_j;
        let balance = e.energy_j - (losses + e.mechanical_j + e.rotor_j + e.magnetic_j);
        println!(
            "{}: input {:.6} J = losses {:.6} J + mechanical {:.6} J + rotor {:.2e} J + \
             magnetic {:.2e} J, off by {balance:.2e} J; potential energy change {:.6} J",
            regen.label(),
            e.energy_j,
            losses,
            e.mechanical_j,
            e.rotor_j,
            e.magnetic_j,
            e_p1 - e_p0
        );
        assert!(
            balance.abs() < 1e-6 * scale,
            "off by {balance} J of {scale}"
        );
        // The work on the arm is its change of potential energy (at rest at both ends; the
        // kinetic energy left at the end is that of the tracking error, far below this).
        let dep = e_p1 - e_p0;
        assert!(
            (e.mechanical_j - dep).abs() < 1e-6 * scale,
            "work {} J, potential energy change {dep} J",
            e.mechanical_j
        );
        assert!(e.joint_friction_j > 0.0 && e.inverter_j > 0.0 && e.supply_j > 0.0);
    }
}

/// The paper structure with every loss on: supply input (before the supply efficiency) =
/// source resistance + chopper + capacitor + drives' input, and the drives' input = every
/// drive loss + the stored energies + the work on the arm.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_all_losses`"
)]
fn paper_structure_balance_closes_with_every_loss() {
    let (model, a, b) = all_losses();
    let limits = joint_limits(&model);
    let tr = Trajectory::ptp(&a, &b, 1.5, Profile::trapezoid(0.25), &limits).unwrap();
    for (regen, dc_link) in [
        (Regen::Net, robot_energy::DcLink::Shared),
        (Regen::None, robot_energy::DcLink::PerDrive),
    ] {
        let case = link_case(&model, regen, dc_link);
        let config = SimConfig {
            structure: Structure::Paper(PaperConfig::default()),
            ..case.config
        };
        let r = simulate(&case.model, Command::Track(&tr), &config).unwrap();
        let p = r.paper.as_ref().unwrap();
        let e = r.energy;
        let scale = e.drawn_j + e.regenerated_j;
        let (link, drives) = paper_balances(&e, p);
        assert!(
            link.abs() < 1e-6 * scale,
            "link: residual {link:e} J of the drives' input {} J",
            p.motor_input_j
        );
        assert!(
            drives.abs() < 1e-6 * scale,
            "drives: residual {drives:e} J of their input {} J",
            p.motor_input_j
        );
        assert!((e.energy_j - (p.rectifier_j + e.supply_j)).abs() < 1e-9 * scale);
        assert!(e.joint_friction_j > 0.0 && e.inverter_j > 0.0 && e.supply_j > 0.0);
        assert_eq!(
            p.dc_link,
            if dc_link == robot_energy::DcLink::Shared {
                "shared"
            } else {
                "per_drive"
            }
        );
        println!(
            "paper {} {dc_link:?}: supply input {:.4} J, joint friction {:.4} J, inverter {:.4} \
             J, max tracking error {:.2e} rad",
            regen.label(),
            e.energy_j,
            e.joint_friction_j,
            e.inverter_j,
            r.max_tracking_error
        );
    }
}
