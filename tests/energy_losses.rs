//! Each drive-chain loss against its closed form on one link at rest-to-rest trapezoidal
//! motion (docs/MODEL.md sections 3-4): joint friction, a two-way lossy gear, a hot winding,
//! the inverter at constant torque, the supply, and the policy on per-drive links.

mod common;

use common::losses::{INVERTER, Lossy};
use common::{OneLink, motor};
use robot_energy::energy::{EnergyOptions, EnergyReport, Regen, energy};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_energy::{Cabinet, DcLink, Drive, JointFriction, JointLimits, RobotDynamics};

const DQ: f64 = 1.2;
const T: f64 = 1.5;
const FRAC: f64 = 0.25;
const IZZ: f64 = 2.0;

/// A massless link with inertia `IZZ` about its axis: no gravity torque, `tau = IZZ qdd`.
fn link(drive: Option<Drive>) -> OneLink {
    OneLink {
        mass: 0.0,
        l: 0.5,
        izz: IZZ,
        drive,
        limits: JointLimits::default(),
        cabinet: Cabinet::default(),
    }
}

fn ideal_drive(rs: f64, jm: f64) -> Drive {
    let mut m = motor(rs, 0.0, 0.0);
    m.j = jm;
    Drive {
        gear_ratio: 50.0,
        gear_efficiency: 1.0,
        gear_efficiency_backward: 1.0,
        motor: m,
        inverter: None,
    }
}

/// Cruise speed, acceleration time and acceleration of the motion.
fn trapezoid() -> (f64, f64, f64) {
    let ta = FRAC * T;
    let v = DQ / (T - ta);
    (v, ta, v / ta)
}

fn run(m: &dyn RobotDynamics, regen: Regen) -> EnergyReport {
    let tr = Trajectory::ptp(&[0.1], &[0.1 + DQ], T, Profile::trapezoid(FRAC), &[]).unwrap();
    let opts = EnergyOptions {
        regen,
        ..Default::default()
    };
    energy(m, &tr, &opts).unwrap()
}

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-9 * want.abs().max(1e-3),
        "{what}: got {got}, closed form {want}"
    );
}

#[test]
fn joint_friction_on_an_ideal_torque_source() {
    let (coulomb, viscous) = (3.0, 1.7);
    let base = link(None);
    let mut m = Lossy::plain(&base);
    m.friction = vec![JointFriction { coulomb, viscous }];
    let r = run(&m, Regen::Net);
    // int tau_f qd dt = coulomb dq + viscous int qd^2 dt, int qd^2 dt = v^2 (T - 4 t_a / 3).
    let (v, ta, _) = trapezoid();
    let want = coulomb * DQ + viscous * v * v * (T - 4.0 * ta / 3.0);
    close(r.joint_friction_j, want, "joint friction");
    close(
        r.drives[0].joint_friction_j,
        want,
        "joint friction of joint 1",
    );
    close(r.energy_j, want, "energy (no other loss, rest to rest)");
}

#[test]
fn two_way_gear_efficiency() {
    let (eta_f, eta_b) = (0.85, 0.7);
    let mut d = ideal_drive(0.0, 0.0);
    d.gear_efficiency = eta_f;
    d.gear_efficiency_backward = eta_b;
    let m = link(Some(d));
    let r = run(&m, Regen::Net);
    // Accelerating, the motor supplies E_k / eta_f; braking, it receives eta_b E_k.
    let (v, _, _) = trapezoid();
    let ek = 0.5 * IZZ * v * v;
    close(
        r.gear_j,
        (1.0 / eta_f - 1.0) * ek + (1.0 - eta_b) * ek,
        "gear loss",
    );
    close(r.energy_j, ek / eta_f - eta_b * ek, "energy");
    close(r.regenerated_j, eta_b * ek, "regenerated");
}

#[test]
fn hot_winding_and_inverter_at_constant_torque() {
    let (rs, jm) = (0.6, 2e-4);
    let mut d = ideal_drive(rs, jm);
    d.motor.winding_temperature = 95.0;
    d.motor.copper_coefficient = 0.00393;
    d.inverter = Some(INVERTER);
    let n = d.gear_ratio;
    let kt = d.motor.torque_constant();
    let m = link(Some(d));
    let r = run(&m, Regen::Net);
    // |tau_e| = (IZZ / N + Jm N) a while accelerating and braking (2 t_a), 0 while cruising.
    let (_, ta, a) = trapezoid();
    let i0 = (IZZ / n + jm * n) * a / kt;
    let r_hot = rs * (1.0 + 0.00393 * 75.0);
    close(
        r.copper_j,
        2.0 * ta * 1.5 * r_hot * i0 * i0,
        "copper loss at 95 C",
    );
    let lin = 3.0
        * (2.0 / std::f64::consts::PI)
        * (INVERTER.v_threshold + INVERTER.switching_frequency * INVERTER.switching_energy);
    let quad = 3.0 * INVERTER.r_on / 2.0;
    close(
        r.inverter_j,
        2.0 * ta * (lin * i0 + quad * i0 * i0),
        "inverter loss",
    );
    close(
        r.drives[0].inverter_j,
        r.inverter_j,
        "inverter loss of joint 1",
    );
    close(r.energy_j, r.copper_j + r.inverter_j, "energy");
}

#[test]
fn supply_efficiency_both_ways_and_the_chopper() {
    let base = link(Some(ideal_drive(0.0, 0.0)));
    let mut m = Lossy::plain(&base);
    let eta_s = 0.9;
    m.supply_efficiency = eta_s;
    let (v, _, _) = trapezoid();
    let ek = 0.5 * IZZ * v * v;
    // Net: E_k drawn through the supply, E_k fed back through it.
    let r = run(&m, Regen::Net);
    close(r.energy_j, ek / eta_s - eta_s * ek, "energy, net");
    close(r.supply_j, ek / eta_s - eta_s * ek, "supply loss, net");
    assert_eq!(r.chopper_j, 0.0);
    // None: the braking energy is burnt in the chopper and never reaches the supply.
    let r = run(&m, Regen::None);
    close(r.energy_j, ek / eta_s, "energy, none");
    close(r.chopper_j, ek, "chopper, none");
    close(r.supply_j, ek / eta_s - ek, "supply loss, none");
    // One drive: per-drive links change nothing.
    m.dc_link = DcLink::PerDrive;
    let p = run(&m, Regen::None);
    close(p.energy_j, r.energy_j, "per-drive energy, one drive");
}

#[test]
fn per_drive_links_burn_what_a_shared_link_exchanges() {
    // Planar arm: under `none`, per-drive links cannot pass one drive's braking power to the
    // other, so they spend at least as much, and the same under `net`.
    let arm = common::Planar2::with_drives(1.0);
    let tr = Trajectory::ptp(
        &[1.4, -0.2],
        &[-0.6, 1.1],
        0.9,
        Profile::trapezoid(0.3),
        &[],
    )
    .unwrap();
    let mut m = Lossy::plain(&arm);
    let mut e = |dc: DcLink, regen: Regen| {
        m.dc_link = dc;
        let o = EnergyOptions {
            regen,
            ..Default::default()
        };
        energy(&m, &tr, &o).unwrap()
    };
    let (sn, pn) = (
        e(DcLink::Shared, Regen::Net),
        e(DcLink::PerDrive, Regen::Net),
    );
    let (s0, p0) = (
        e(DcLink::Shared, Regen::None),
        e(DcLink::PerDrive, Regen::None),
    );
    close(pn.energy_j, sn.energy_j, "net energy, per-drive vs shared");
    assert!(
        p0.energy_j > s0.energy_j + 1e-6,
        "{} vs {}",
        p0.energy_j,
        s0.energy_j
    );
    assert!(p0.regenerated_j >= s0.regenerated_j);
    // Per drive under `none`: the sum of each drive's positive energy.
    let per: f64 = p0.drives.iter().map(|d| d.energy_j).sum();
    close(
        p0.energy_j,
        per + p0.regenerated_j,
        "per-drive none = int P + regenerated",
    );
    // The override in the options wins over the cabinet.
    m.dc_link = DcLink::Shared;
    let o = EnergyOptions {
        regen: Regen::None,
        dc_link: Some(DcLink::PerDrive),
        ..Default::default()
    };
    let r = energy(&m, &tr, &o).unwrap();
    assert_eq!(r.dc_link, DcLink::PerDrive);
    close(r.energy_j, p0.energy_j, "override");
}
