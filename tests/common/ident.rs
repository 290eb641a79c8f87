//! The identification fixtures (tests/fixtures/recorded/): a nominal and a "true" robot made
//! from the shipped Panda (links identified on a real arm by Gaz et al. 2019, not written by
//! this project) with drives added, and the synthetic logs made from the true one.
//! `IDENTIFY_FIXTURES=write cargo test --release --test identify_recovery -- --ignored
//! write_fixtures` rewrites them.

#![allow(dead_code)]

use robot_energy::energy::EnergyOptions;
use robot_energy::identify::excite::{ExciteOptions, excite};
use robot_energy::identify::yaml;
use robot_energy::recorded::synthetic::{SyntheticOptions, synthesize};
use robot_spec::{Cabinet, DcLink, Drive, Inverter, JointFriction, Motor, Robot};

pub fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/recorded")
        .join(name)
}

fn motor(big: bool) -> Motor {
    Motor {
        pole_pairs: 4,
        rs: if big { 0.6 } else { 1.5 },
        ld: if big { 1.5e-3 } else { 3.0e-3 },
        lq: if big { 1.5e-3 } else { 3.0e-3 },
        psi_m: if big { 0.045 } else { 0.02 },
        j: if big { 4.0e-5 } else { 1.0e-5 },
        b: 0.0,
        tau_c: 0.0,
        i_max: None,
        speed_max: None,
        winding_temperature: 40.0,
        copper_coefficient: 0.00393,
    }
}

/// The shipped Panda with drives [assumed: Franka publishes none] on every joint: 100:1
/// gears of efficiency 0.9, a larger motor on joints 1-4 (87 N m class) than on 5-7
/// (12 N m), an IGBT-class inverter, joint friction of the size Gaz et al. report.
pub fn nominal() -> Robot {
    let mut r = robot_spec::load_str(
        robot_generated::find("panda").unwrap().yaml,
        "generated/robots/panda.yaml",
    )
    .unwrap();
    let coulomb = [0.5, 0.7, 0.5, 0.8, 0.3, 0.4, 0.2];
    let viscous = [0.3, 0.3, 0.3, 0.3, 0.2, 0.2, 0.1];
    for (i, j) in r.joints.iter_mut().enumerate() {
        j.friction = JointFriction {
            coulomb: coulomb[i],
            viscous: viscous[i],
        };
        j.drive = Some(Drive {
            gear_ratio: 100.0,
            gear_efficiency: 0.9,
            gear_efficiency_backward: 0.9,
            motor: motor(i < 4),
            inverter: Some(Inverter {
                v_threshold: 0.9,
                r_on: 0.05,
                switching_energy: 1.0e-4,
                switching_frequency: 8000.0,
            }),
        });
    }
    r.cabinet = Cabinet {
        dc_bus: None,
        auxiliary_power: 60.0,
        dc_link: DcLink::Shared,
        supply_efficiency: 0.97,
    };
    r
}

/// The arm as it "really" is: other masses and centres of mass, friction, winding
/// resistance and auxiliary power than [`nominal`].
pub fn truth() -> Robot {
    let mut r = nominal();
    let mass = [1.08, 0.93, 1.1, 0.95, 1.12, 0.9, 1.15];
    let shift = [0.004, -0.003, 0.005];
    for (i, j) in r.joints.iter_mut().enumerate() {
        j.link.mass *= mass[i];
        for k in 0..3 {
            j.link.com[k] += shift[k] * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        j.friction.coulomb *= 1.3;
        j.friction.viscous *= 0.8;
        if let Some(d) = &mut j.drive {
            d.motor.rs *= 1.12;
        }
    }
    r.cabinet.auxiliary_power = 75.0;
    r
}

pub fn nominal_yaml() -> String {
    let notes = yaml::Notes {
        header: vec![
            "Identification fixture (tests/common/ident.rs): the shipped Panda (generated/robots/panda.yaml,".into(),
            "links from Gaz et al. 2019 [meas]) with drives, friction and a cabinet [assumed] added.".into(),
        ],
        ..Default::default()
    };
    yaml::write(&nominal(), &notes).unwrap()
}

pub fn truth_yaml() -> String {
    let notes = yaml::Notes {
        header: vec![
            "Identification fixture (tests/common/ident.rs): the \"true\" arm behind the synthetic logs,".into(),
            "panda_drives.yaml with masses x0.9..1.15, centres of mass shifted 3-5 mm, Coulomb friction".into(),
            "x1.3, viscous x0.8, winding resistance x1.12, auxiliary power 75 W instead of 60 W.".into(),
        ],
        ..Default::default()
    };
    yaml::write(&truth(), &notes).unwrap()
}

/// An excitation of the nominal robot.
pub fn excitation(
    seed: u64,
    period: f64,
    iterations: usize,
) -> robot_energy::identify::excite::Excitation {
    excite(
        &nominal(),
        &ExciteOptions {
            period,
            harmonics: 5,
            seed,
            iterations,
            ..Default::default()
        },
    )
    .unwrap()
}

/// The log of `e` on the true robot: `rate` Hz, quantised positions, noisy torques (0.05 N m),
/// currents (0.01 A) and power (1 W) as chosen.
pub fn log(
    e: &robot_energy::identify::excite::Excitation,
    rate: f64,
    torque: bool,
    current: bool,
    seed: u64,
) -> String {
    let model = robot_spec::numeric::NumericModel::new(truth());
    let opts = SyntheticOptions {
        rate_hz: rate,
        // A 16-bit encoder behind the 100:1 gear.
        q_resolution: 2.0 * std::f64::consts::PI / 65536.0 / 100.0,
        tau_noise: 0.05,
        iq_noise: 0.01,
        power_noise: 1.0,
        torque,
        current,
        power: true,
        derivatives: std::env::var("IDENT_EXACT").as_deref() == Ok("1"),
        seed,
        ..Default::default()
    };
    synthesize(
        &model,
        &|t, q, qd, qdd| e.eval(t, q, qd, qdd),
        e.period,
        &EnergyOptions::default(),
        &opts,
    )
    .unwrap()
}

/// The CLI's fixture log: 8 s at 100 Hz, torques and power (a few hundred KB).
pub fn cli_log() -> String {
    let e = excitation(3, 8.0, 100);
    log(&e, 100.0, true, false, 5)
}
