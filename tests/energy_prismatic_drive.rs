//! A prismatic joint on a ball screw (docs/MODEL.md section 3, `lead`): a vertical lift moved
//! up and down on a trapezoid, against the closed form.
//!
//! The carriage (mass `m`) needs the force `F = m (g + qdd)`, constant on each phase of the
//! trapezoid. With the lead `L` (m per motor turn) the motor turns at `w_m = 2 pi qd / L` and
//! carries `tau_load = F L / (2 pi eta_f)` while lifting (`F qd > 0`), `F L eta_b / (2 pi)`
//! while lowering; `tau_e = tau_load + Jm (2 pi / L) qdd` (no motor friction), `i_q = tau_e /
//! k_t`, and on a phase of duration `t_k` and travel `dq_k` the drive draws
//! `3/2 Rs i_q^2 t_k + tau_e (2 pi / L) dq_k`. Nothing here uses the runtime's quadrature.

use robot_energy::drive::drive_point;
use robot_energy::energy::{EnergyOptions, Regen, energy};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_spec::numeric::NumericModel;
use std::f64::consts::TAU;

const G: f64 = 9.81;

fn lift() -> robot_spec::Robot {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/urdf/lift.yaml");
    robot_spec::load(std::path::Path::new(path)).unwrap()
}

/// Energy of the trapezoid `q0 -> q1` in `t` with acceleration fraction `f`, closed form.
fn closed_form(robot: &robot_spec::Robot, q0: f64, q1: f64, t: f64, f: f64) -> f64 {
    let (lead, eta_f, eta_b) = (0.01, 0.9, 0.8);
    let m = robot.joints[0].link.mass;
    let motor = robot.joints[0].drive.unwrap().motor;
    let kt = 1.5 * motor.pole_pairs as f64 * motor.psi_m;
    let dq = q1 - q0;
    let ta = f * t;
    let v = dq / (t - ta);
    let a = v / ta;
    let phases = [
        (a, ta, 0.5 * a * ta * ta),
        (0.0, t - 2.0 * ta, v * (t - 2.0 * ta)),
        (-a, ta, 0.5 * a * ta * ta),
    ];
    phases
        .iter()
        .map(|&(qdd, tk, dqk)| {
            let force = m * (G + qdd);
            let tau_load = if force * dq > 0.0 {
                force * lead / (TAU * eta_f)
            } else {
                force * lead * eta_b / TAU
            };
            let tau_e = tau_load + motor.j * (TAU / lead) * qdd;
            let iq = tau_e / kt;
            1.5 * motor.rs * iq * iq * tk + tau_e * (TAU / lead) * dqk
        })
        .sum()
}

#[test]
fn a_lead_is_the_ratio_two_pi_per_lead() {
    let robot = lift();
    let d = robot.joints[0].drive.unwrap();
    assert_eq!(d.gear_ratio, TAU / 0.01);
    // One drive point while lifting 100 N at 0.2 m/s: the rotor turns 0.2 / 0.01 turns per
    // second, and the screw needs 100 N * 0.01 m / (2 pi * 0.9) at the motor.
    let p = drive_point(Some(&d), 100.0, 0.2, 0.0);
    assert!((p.w_m - TAU * 0.2 / 0.01).abs() < 1e-12);
    assert!((p.tau_load - 100.0 * 0.01 / (TAU * 0.9)).abs() < 1e-15);
    // Lowering: the load drives the motor through the backward efficiency.
    let p = drive_point(Some(&d), 100.0, -0.2, 0.0);
    assert!((p.tau_load - 100.0 * 0.01 * 0.8 / TAU).abs() < 1e-15);
}

#[test]
fn a_ball_screw_lift_matches_the_closed_form_up_and_down() {
    let robot = lift();
    let model = NumericModel::new(robot.clone());
    for (q0, q1, t, f) in [
        (0.1, 0.7, 1.5, 0.25),
        (0.8, 0.2, 1.2, 0.4),
        (0.0, 0.3, 0.9, 0.5),
    ] {
        let tr = Trajectory::ptp(&[q0], &[q1], t, Profile::trapezoid(f), &[]).unwrap();
        let opts = EnergyOptions {
            regen: Regen::Net,
            rtol: 1e-12,
            ..EnergyOptions::default()
        };
        let r = energy(&model, &tr, &opts).unwrap();
        let want = closed_form(&robot, q0, q1, t, f);
        let rel = (r.energy_j - want).abs() / want.abs();
        assert!(
            rel < 1e-9,
            "{q0} -> {q1}: {} vs {want} ({rel:e})",
            r.energy_j
        );
        eprintln!(
            "{q0} -> {q1} in {t} s: {} J (closed form {want} J)",
            r.energy_j
        );
    }
}

/// A calibrated file written by `identify` (`write_urdf_arm`) gives a prismatic joint's drive
/// as a `lead`, so it reads back with the same ratio.
#[test]
fn a_written_urdf_arm_keeps_the_lead() {
    use robot_energy::identify::yaml::{Notes, write_urdf_arm};
    let robot = lift();
    let text = write_urdf_arm(&robot, &Notes::default(), "lift.urdf").unwrap();
    assert!(text.contains("lead: 0.01"), "{text}");
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/urdf"));
    // The writer names the tip link of the URDF `identify` writes beside it; this one's is
    // `carriage`.
    let tip = format!("tip: \"{}\"", robot_energy::identify::urdf::TIP);
    assert!(text.contains(&tip), "{text}");
    let text = text.replace(&tip, "tip: carriage");
    let back = robot_spec::load_str_in(&text, "written.yaml", dir).unwrap();
    let (a, b) = (
        back.joints[0].drive.unwrap().gear_ratio,
        robot.joints[0].drive.unwrap().gear_ratio,
    );
    assert!((a - b).abs() <= 1e-15 * b, "{a} {b}");
}
