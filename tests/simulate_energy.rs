//! Energy bookkeeping of the simulation on one drive: the electrical input equals the losses
//! plus the stored energies plus the work on the arm.
mod common;

use common::OneLink;
use common::sim::{motor, quintic};
use robot_energy::Drive;
use robot_energy::simulate::{Command, FnReference, Regen, SimConfig, simulate};

fn link(eta: f64, tau_c: f64) -> OneLink {
    let mut m = motor();
    m.tau_c = tau_c;
    OneLink::swinging(
        6.0,
        0.3,
        0.05,
        Drive {
            gear_ratio: 80.0,
            gear_efficiency: eta,
            gear_efficiency_backward: eta,
            inverter: None,
            motor: m,
        },
        Some(560.0),
    )
}

fn run(robot: &OneLink, t_f: f64, regen: Regen) -> robot_energy::simulate::SimResult {
    let reference = FnReference {
        dof: 1,
        duration: t_f,
        f: move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            (q[0], qd[0], qdd[0]) = quintic(-0.5, 1.0, t_f, t);
        },
    };
    let config = SimConfig {
        decimation: 1,
        regen,
        ..SimConfig::default()
    };
    simulate(robot, Command::Track(&reference), &config).unwrap()
}

/// `3/2 integral (u_d i_d + u_q i_q) dt = copper + magnetic change + shaft output`, and the
/// shaft output splits into friction, gear loss, rotor kinetic energy and the work on the arm,
/// which in turn is the arm's change of potential energy (at rest at both ends).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_energy`"
)]
fn electrical_input_balances_losses_and_work() {
    for (eta, tau_c) in [(1.0, 0.0), (0.85, 0.02)] {
        let robot = link(eta, tau_c);
        let r = run(&robot, 1.0, Regen::Net);
        let e = r.energy;
        let shaft = e.friction_j + e.rotor_j + e.mechanical_j;
        let balance = e.net_j - (e.copper_j + e.magnetic_j + shaft);
        let scale = e.drawn_j + e.regenerated_j;
        // The accumulators and the currents are integrated by the same RK4; the stored
        // energies are state functions, so the balance closes to RK4's global error
        // (about 1e-9 of the energy turnover at this step).
        assert!(
            balance.abs() < 1e-7 * scale,
            "eta {eta}: balance off by {balance} J of {scale}"
        );
        let dep = robot.potential(1.0) - robot.potential(-0.5);
        assert!(
            (e.mechanical_j - dep).abs() < 1e-6 * scale,
            "eta {eta}: arm work {} J, potential energy change {dep} J",
            e.mechanical_j
        );
        assert!(e.copper_j > 0.0 && e.friction_j > e.gear_j);
        if eta < 1.0 {
            assert!(e.gear_j > 0.0, "gear loss {}", e.gear_j);
        } else {
            assert!(e.gear_j.abs() < 1e-9 * scale);
        }
        // The input energy again, from the sampled bus power (trapezoid rule on every step):
        // independent of the accumulator, agrees to the trapezoid rule's h^2 error.
        let tr = &r.trace;
        let mut integral = 0.0;
        for k in 1..tr.len() {
            integral += 0.5 * (tr.t[k] - tr.t[k - 1]) * (tr.bus_power[k] + tr.bus_power[k - 1]);
        }
        assert!(
            (integral - e.net_j).abs() < 1e-4 * scale,
            "trapezoid {integral} J, accumulator {} J",
            e.net_j
        );
        assert!(r.feasible, "{:?}", r.drives);
        assert!(
            r.max_tracking_error < 1e-3,
            "tracking error {}",
            r.max_tracking_error
        );
    }
}

/// The regeneration policies split the same bus power differently: `net` counts the energy
/// fed back, `none` does not, an efficiency counts that fraction of it.
#[test]
fn regeneration_policies() {
    // Lowering the link from 1.0 to -0.5 rad: gravity drives the motor, which brakes.
    let robot = link(1.0, 0.0);
    let t_f = 0.6;
    let reference = FnReference {
        dof: 1,
        duration: t_f,
        f: move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            (q[0], qd[0], qdd[0]) = quintic(1.0, -0.5, t_f, t);
        },
    };
    let mut out = Vec::new();
    for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.5)] {
        let config = SimConfig {
            regen,
            ..SimConfig::default()
        };
        out.push(
            simulate(&robot, Command::Track(&reference), &config)
                .unwrap()
                .energy,
        );
    }
    let (net, none, half) = (out[0], out[1], out[2]);
    assert!(net.regenerated_j > 0.1, "fed back {}", net.regenerated_j);
    assert!((net.energy_j - (net.drawn_j - net.regenerated_j)).abs() < 1e-12);
    assert!((none.energy_j - none.drawn_j).abs() < 1e-12);
    assert!((half.energy_j - (half.drawn_j - 0.5 * half.regenerated_j)).abs() < 1e-12);
    assert!(net.energy_j < half.energy_j && half.energy_j < none.energy_j);
}
