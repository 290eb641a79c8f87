//! The current loop alone: a step in the q-current set-point on a pure inertia.
mod common;

use common::OneLink;
use common::sim::motor;
use robot_energy::Drive;
use robot_energy::simulate::{Command, SimConfig, Simulator};

/// With pole-zero cancellation (`Kp = L w_c`, `Ki = Rs w_c`) and the cross terms and back-EMF
/// fed forward, the q current follows `i_ref (1 - exp(-w_c t))` exactly, while the rotor
/// accelerates (so the decoupling is exercised), and `i_d` stays zero.
#[test]
fn q_current_step_is_first_order() {
    let drive = Drive {
        gear_ratio: 50.0,
        gear_efficiency: 1.0,
        gear_efficiency_backward: 1.0,
        inverter: None,
        motor: motor(),
    };
    let robot = OneLink::pure_inertia(0.5, drive);
    let i_ref = 3.0;
    let setpoint = move |_t: f64, i: &mut [f64]| i[0] = i_ref;
    let config = SimConfig::default();
    let duration = 2e-3;
    let mut sim = Simulator::new(
        &robot,
        Command::Current {
            duration,
            q0: &[0.0],
            i_q_ref: &setpoint,
        },
        &config,
    )
    .unwrap();
    let wc = config.bandwidths.resolve().unwrap().0;
    let mut worst: f64 = 0.0;
    while !sim.done() {
        sim.step().unwrap();
        let t = sim.time();
        let (i_d, i_q) = sim.currents(0);
        let expect = i_ref * (1.0 - (-wc * t).exp());
        worst = worst.max((i_q - expect).abs()).max(i_d.abs());
    }
    // RK4 at w h <= 0.2 reproduces exp(-w t) to (w h)^4 / 120 * w t relative, about 1e-4 over
    // the 12 time constants simulated; 1e-4 of the set-point bounds it.
    assert!(worst < 1e-4 * i_ref, "largest deviation {worst} A");
    let res = sim.finish().unwrap();
    // The rotor did accelerate: the back-EMF decoupling mattered.
    assert!(
        res.drives[0].max_speed > 1.0,
        "rotor speed {}",
        res.drives[0].max_speed
    );
    assert!(res.feasible);
}

/// The same on the bare rotor without a gear, run long enough that the back-EMF `psi_m w_e`
/// grows to many times the resistive drop `Rs i_q`: the response stays first order only
/// because the controller feeds the back-EMF and the cross terms forward.
#[test]
fn q_current_step_is_first_order_at_high_speed() {
    let drive = Drive {
        gear_ratio: 1.0,
        gear_efficiency: 1.0,
        gear_efficiency_backward: 1.0,
        inverter: None,
        motor: motor(),
    };
    let robot = OneLink::pure_inertia(1e-4, drive);
    let i_ref = 2.0;
    let setpoint = move |_t: f64, i: &mut [f64]| i[0] = i_ref;
    let config = SimConfig::default();
    let wc = config.bandwidths.resolve().unwrap().0;
    let mut sim = Simulator::new(
        &robot,
        Command::Current {
            duration: 20e-3,
            q0: &[0.0],
            i_q_ref: &setpoint,
        },
        &config,
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    while !sim.done() {
        sim.step().unwrap();
        let (i_d, i_q) = sim.currents(0);
        let expect = i_ref * (1.0 - (-wc * sim.time()).exp());
        worst = worst.max((i_q - expect).abs()).max(i_d.abs());
    }
    let res = sim.finish().unwrap();
    assert!(
        res.drives[0].max_speed > 50.0,
        "rotor speed {}",
        res.drives[0].max_speed
    );
    assert!(worst < 1e-4 * i_ref, "largest deviation {worst} A");
}
