//! The identification fixtures of a robot file the project did not write: the UR5 URDF of
//! example-robot-data (generated/robots/urdf/ur5.urdf) with drives added per joint name in
//! tests/fixtures/recorded/ur5_drives.yaml (the nominal file), a "true" arm that differs
//! from it (ur5_drives_true.yaml with the URDF ur5_drives_true.urdf beside it, written by
//! `identify::yaml::write_with_urdf`), and the synthetic logs made from the true one.
//! `IDENTIFY_FIXTURES=write cargo test --test identify_urdf` rewrites the true files.
#![allow(dead_code)]

use robot_energy::energy::EnergyOptions;
use robot_energy::identify::excite::{Excitation, ExciteOptions, excite};
use robot_energy::identify::yaml;
use robot_energy::recorded::synthetic::{SyntheticOptions, synthesize};
use robot_spec::Robot;

pub const NOMINAL: &str = "tests/fixtures/recorded/ur5_drives.yaml";
pub const TRUE_YAML: &str = "ur5_drives_true.yaml";
pub const TRUE_URDF: &str = "ur5_drives_true.urdf";

pub fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/recorded")
        .join(name)
}

/// The nominal file as loaded.
pub fn nominal() -> Robot {
    robot_spec::load(&fixture("ur5_drives.yaml")).unwrap()
}

/// The arm as it "really" is: other masses (x0.9 to x1.12) and centres of mass (3-5 mm),
/// Coulomb friction x1.3, viscous x0.8, winding resistance x1.12, auxiliary power 75 W
/// instead of 60 W.
pub fn truth() -> Robot {
    let mut r = nominal();
    let mass = [1.1, 0.92, 1.08, 0.9, 1.12, 0.95];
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

/// The true arm's files: (YAML, URDF).
pub fn truth_files() -> (String, String) {
    let notes = yaml::Notes {
        header: vec![
            "Identification fixture (tests/common/ident_ur5.rs): the \"true\" arm behind the synthetic UR5".into(),
            "logs: ur5_drives.yaml with masses x0.9..1.12, centres of mass shifted 3-5 mm, Coulomb".into(),
            "friction x1.3, viscous x0.8, winding resistance x1.12, auxiliary power 75 W instead of 60 W.".into(),
        ],
        ..Default::default()
    };
    let (y, u) = yaml::write_with_urdf(&truth(), &notes, TRUE_URDF).unwrap();
    (y, u.unwrap())
}

/// An excitation of the nominal robot.
pub fn excitation(seed: u64, period: f64, iterations: usize) -> Excitation {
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

/// The log of `e` on the true robot: `rate` Hz, positions quantised as a 16-bit encoder
/// behind the 101:1 gear gives them, noisy torques (0.05 N m), currents (0.01 A) and power
/// (1 W) as chosen.
pub fn log(e: &Excitation, rate: f64, torque: bool, current: bool, seed: u64) -> String {
    let model = robot_spec::numeric::NumericModel::new(truth());
    let opts = SyntheticOptions {
        rate_hz: rate,
        q_resolution: 2.0 * std::f64::consts::PI / 65536.0 / 101.0,
        tau_noise: 0.05,
        iq_noise: 0.01,
        power_noise: 1.0,
        torque,
        current,
        power: true,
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
