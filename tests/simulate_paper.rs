//! The paper's drive structure (docs/simulation.md): sampled speed-controlled drives without
//! feed-forward, fed from a rectifier and DC link with capacitor and brake chopper.
//!
//! Its energy bookkeeping closes from the supply to the arm, on one link.
mod common;

use common::OneLink;
use common::sim::{motor, quintic};
use robot_energy::Drive;
use robot_energy::energy::Regen;
use robot_energy::simulate::{
    Command, FnReference, PaperConfig, SimConfig, SimResult, Structure, simulate,
};

fn config(regen: Regen) -> SimConfig {
    SimConfig {
        regen,
        decimation: 1,
        structure: Structure::Paper(PaperConfig::default()),
        ..SimConfig::default()
    }
}

/// Supply input = source-resistance loss + chopper + capacitor energy change + drives' input
/// (Eq. 14), and the drives' input = copper + friction + work on the arm + rotor + magnetic:
/// the accumulators share RK4 with the state, so both close to its accuracy.
fn check_balance(r: &SimResult) {
    let p = r
        .paper
        .as_ref()
        .expect("the paper structure reports its summary");
    let e = &r.energy;
    let scale = e.drawn_j + e.regenerated_j;
    let link =
        p.rectifier_j - (p.source_resistance_j + p.chopper_j + p.capacitor_j + p.motor_input_j);
    assert!(
        link.abs() < 1e-6 * scale,
        "link balance off by {link} J of {scale} J: {p:?}"
    );
    let drives = e.net_j - (e.copper_j + e.friction_j + e.mechanical_j + e.rotor_j + e.magnetic_j);
    assert!(
        drives.abs() < 1e-6 * scale,
        "drive balance off by {drives} J of {scale} J"
    );
    assert_eq!(e.energy_j, p.supply_input_j);
    assert!(p.source_resistance_j >= 0.0 && p.chopper_j >= 0.0);
}

#[test]
fn one_link_balances_and_tracks() {
    let robot = OneLink::swinging(
        6.0,
        0.3,
        0.05,
        Drive {
            gear_ratio: 80.0,
            gear_efficiency: 1.0,
            gear_efficiency_backward: 1.0,
            motor: motor(),
            inverter: None,
        },
        Some(560.0),
    );
    let t_f = 0.4;
    // Lifting and lowering: the second feeds energy back into the link.
    for (a, b) in [(-0.5, 1.0), (1.0, -0.5)] {
        let reference = FnReference {
            dof: 1,
            duration: t_f,
            f: move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
                (q[0], qd[0], qdd[0]) = quintic(a, b, t_f, t);
            },
        };
        for regen in [Regen::Net, Regen::None] {
            let r = simulate(&robot, Command::Track(&reference), &config(regen)).unwrap();
            check_balance(&r);
            let p = r.paper.as_ref().unwrap();
            assert_eq!(p.regenerative_rectifier, regen == Regen::Net);
            assert!(r.feasible, "{}", r.reason());
            // No position loop: the speed loop's integral keeps the position error small.
            assert!(
                r.max_tracking_error < 0.02,
                "tracking error {}",
                r.max_tracking_error
            );
            // The link voltage stays near the supply's 560 V; a diode bridge cannot take the
            // braking energy back, so the capacitor takes it and the voltage rises.
            assert!(
                p.link_voltage_min_v > 540.0 && p.link_voltage_max_v < 720.0,
                "{p:?}"
            );
            if regen == Regen::None && a > b {
                assert!(p.link_voltage_max_v > 561.0, "{p:?}");
            }
            // The work on the arm is its change of potential energy, up to the final position
            // and speed error of the speed-controlled drive.
            let dep = robot.potential(b) - robot.potential(a);
            assert!(
                (r.energy.mechanical_j - dep).abs() < 0.05 * dep.abs(),
                "work {} J, potential energy change {dep} J",
                r.energy.mechanical_j
            );
        }
    }
}

#[test]
fn paper_structure_needs_a_reference_and_a_dc_bus() {
    let mut robot = OneLink::swinging(
        6.0,
        0.3,
        0.05,
        Drive {
            gear_ratio: 80.0,
            gear_efficiency: 1.0,
            gear_efficiency_backward: 1.0,
            motor: motor(),
            inverter: None,
        },
        None,
    );
    let reference = FnReference {
        dof: 1,
        duration: 0.1,
        f: |_t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            (q[0], qd[0], qdd[0]) = (0.0, 0.0, 0.0);
        },
    };
    let err = simulate(&robot, Command::Track(&reference), &config(Regen::Net)).unwrap_err();
    assert!(err.to_string().contains("dc_bus"), "{err}");
    robot.cabinet.dc_bus = Some(560.0);
    let bad = SimConfig {
        structure: Structure::Paper(PaperConfig {
            speed_rate_hz: 3000.0,
            ..PaperConfig::default()
        }),
        ..SimConfig::default()
    };
    let err = simulate(&robot, Command::Track(&reference), &bad).unwrap_err();
    assert!(err.to_string().contains("whole multiple"), "{err}");
    let current = Command::Current {
        duration: 0.1,
        q0: &[0.0],
        i_q_ref: &|_t, i| i[0] = 0.0,
    };
    assert!(simulate(&robot, current, &config(Regen::Net)).is_err());
}
