//! A motion too fast for the DC bus or the motor's peak current is reported infeasible.
mod common;

use common::OneLink;
use common::sim::{motor, quintic};
use robot_energy::Drive;
use robot_energy::simulate::{Command, FnReference, SimConfig, SimResult, simulate};

fn robot(dc_bus: f64, i_max: Option<f64>) -> OneLink {
    let mut m = motor();
    m.i_max = i_max;
    OneLink::swinging(
        5.0,
        0.3,
        0.05,
        Drive {
            gear_ratio: 100.0,
            gear_efficiency: 1.0,
            gear_efficiency_backward: 1.0,
            inverter: None,
            motor: m,
        },
        Some(dc_bus),
    )
}

fn run(robot: &OneLink, t_f: f64) -> SimResult {
    let reference = FnReference {
        dof: 1,
        duration: t_f,
        f: move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            (q[0], qd[0], qdd[0]) = quintic(0.0, 1.5, t_f, t);
        },
    };
    simulate(robot, Command::Track(&reference), &SimConfig::default()).unwrap()
}

/// Peak speed of the quintic is 1.875 * 1.5 rad / T; at the motor 100 times that, and the
/// back-EMF alone is `psi_m p w_m` = 0.32 V s/rad times it: about 180 V at T = 0.5 s, above
/// the 173 V a 300 V bus gives, and 45 V at T = 2 s.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_limits`"
)]
fn too_fast_for_the_bus_is_infeasible() {
    let r = robot(300.0, None);
    let slow = run(&r, 2.0);
    assert!(slow.feasible, "{:?}", slow.drives);
    assert!(!slow.drives[0].voltage_limit_hit);
    assert!(slow.drives[0].max_voltage_demand < 300.0 / 3f64.sqrt());

    let fast = run(&r, 0.5);
    assert!(!fast.feasible);
    assert!(fast.drives[0].voltage_limit_hit);
    assert!(fast.drives[0].max_voltage_demand > 300.0 / 3f64.sqrt());
    assert_eq!(fast.violations.len(), 1, "{}", fast.reason());
    let v = fast.violations[0];
    assert_eq!(v.kind, robot_energy::drive::LimitKind::Voltage);
    assert!(v.needed > v.limit && (v.limit - 300.0 / 3f64.sqrt()).abs() < 1e-9);
    assert!(fast.reason().contains("phase voltage"), "{}", fast.reason());
    assert!(!fast.report.feasible);
    // The energy is still a number (of the motion the saturated drive managed), flagged.
    assert!(fast.energy.energy_j.is_finite());
    // With the inverter saturated the drive falls behind the reference.
    assert!(fast.max_tracking_error > slow.max_tracking_error * 10.0);
}

/// Gravity alone needs 5 * 9.81 * 0.3 / 100 / 0.48 = 0.31 A; accelerating in 0.3 s needs more
/// than the 0.5 A the motor may carry.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_limits`"
)]
fn too_much_current_is_infeasible() {
    let r = robot(600.0, Some(0.5));
    let fast = run(&r, 0.3);
    assert!(!fast.feasible);
    assert!(fast.drives[0].current_limit_hit);
    assert!(!fast.drives[0].voltage_limit_hit);
    // The violation reports what the speed loop asked for, above the clamp.
    let v = fast.violations[0];
    assert_eq!(v.kind, robot_energy::drive::LimitKind::Current);
    assert!(v.needed > 0.5 && v.limit == 0.5, "{v:?}");
    // The clamp holds the current at the limit, to integration accuracy.
    assert!(
        fast.drives[0].max_current < 0.5 * 1.001,
        "{}",
        fast.drives[0].max_current
    );
    let slow = run(&r, 3.0);
    assert!(slow.feasible, "{:?}", slow.drives);
}
