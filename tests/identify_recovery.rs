//! Identification recovers a robot the project did not write: synthetic logs (noise,
//! quantised positions) of an optimised excitation on the "true" arm of
//! tests/fixtures/recorded/panda_drives_true.yaml (the shipped Panda, links by Gaz et al.
//! 2019, with drives; other masses, friction, resistance and auxiliary power than the nominal
//! panda_drives.yaml). The identified base parameters lie within their reported 3-sigma
//! bounds of the true ones, and the calibrated file predicts the energy of held-out PTP
//! motions within 1 %.

#[path = "common/ident.rs"]
mod ident;
#[path = "common/ident_ur5.rs"]
mod ident_ur5;

use robot_energy::energy::{EnergyOptions, energy};
use robot_energy::identify::{self, IdentifyOptions, Kind};
use robot_energy::recorded::{self, RecordedOptions};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_spec::Robot;
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::base_parameters;

#[test]
fn fixtures_are_what_the_generator_writes_and_load() {
    for (file, text) in [
        ("panda_drives.yaml", ident::nominal_yaml()),
        ("panda_drives_true.yaml", ident::truth_yaml()),
    ] {
        let path = ident::fixture(file);
        if std::env::var("IDENTIFY_FIXTURES").as_deref() == Ok("write") {
            std::fs::write(&path, &text).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            on_disk, text,
            "{file} is stale: rewrite it (tests/common/ident.rs)"
        );
        robot_spec::load(&path).unwrap();
    }
    assert_eq!(
        robot_spec::load(&ident::fixture("panda_drives_true.yaml")).unwrap(),
        ident::truth()
    );
}

/// Rewrites the CLI's fixture log (slow in debug builds).
#[test]
#[ignore]
fn write_fixtures() {
    if std::env::var("IDENTIFY_FIXTURES").as_deref() == Ok("write") {
        std::fs::write(ident::fixture("panda_excite.csv"), ident::cli_log()).unwrap();
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn recovers_base_parameters_and_ptp_energy() {
    let nominal = ident::nominal();
    let names: Vec<String> = nominal.joints.iter().map(|j| j.name.clone()).collect();
    let ropts = RecordedOptions::default();
    let e = ident::excitation(1, 10.0, 200);
    eprintln!(
        "excitation: condition {:.1} (start {:.1})",
        e.condition, e.initial_condition
    );
    let cur = std::env::var("IDENT_CURRENT").as_deref() != Ok("0");
    let text = ident::log(&e, 500.0, true, cur, 11);
    let fit_log = recorded::parse_str(&text, "excite.csv", &names, &ropts).unwrap();
    let e2 = ident::excitation(2, 10.0, 50);
    let text2 = ident::log(&e2, 500.0, true, true, 12);
    let held = recorded::parse_str(&text2, "holdout.csv", &names, &ropts).unwrap();
    check_recovery(
        &nominal,
        &ident::truth(),
        1.12,
        &fit_log,
        &held,
        &[
            ("ready", "start", 2.0),
            ("start", "goal", 2.5),
            ("goal", "ready", 1.5),
        ],
        "panda_drives.yaml",
    );
}

/// The same on a robot file the project did not write, with general joint frames: the UR5
/// URDF of example-robot-data with drives added per joint name
/// (tests/fixtures/recorded/ur5_drives.yaml; the true arm ur5_drives_true.yaml/.urdf).
#[test]
#[cfg_attr(debug_assertions, ignore)]
fn recovers_a_urdf_robot() {
    let nominal = ident_ur5::nominal();
    let names: Vec<String> = nominal.joints.iter().map(|j| j.name.clone()).collect();
    let ropts = RecordedOptions::default();
    let e = ident_ur5::excitation(1, 10.0, 200);
    eprintln!(
        "excitation: condition {:.1} (start {:.1})",
        e.condition, e.initial_condition
    );
    let text = ident_ur5::log(&e, 500.0, true, true, 21);
    let fit_log = recorded::parse_str(&text, "ur5_excite.csv", &names, &ropts).unwrap();
    let e2 = ident_ur5::excitation(2, 10.0, 50);
    let text2 = ident_ur5::log(&e2, 500.0, true, true, 22);
    let held = recorded::parse_str(&text2, "ur5_holdout.csv", &names, &ropts).unwrap();
    // Motions whose drives do net work: start -> goal lowers the arm and its drive energy
    // is near 0 J under net regeneration (-0.5 J of 187 J in total), where 1 % says nothing.
    check_recovery(
        &nominal,
        &ident_ur5::truth(),
        1.12,
        &fit_log,
        &held,
        &[
            ("ready", "start", 2.0),
            ("goal", "start", 2.5),
            ("goal", "ready", 1.5),
        ],
        "ur5_drives.yaml",
    );
}

/// The calibrated robot as a file would give it: written (a URDF beside the YAML for a URDF
/// arm) into a scratch directory and loaded.
fn calibrated_from_files(id: &identify::Identification, source: &str) -> Robot {
    let dir = std::env::temp_dir().join(format!(
        "identify_recovery_{}_{}",
        std::process::id(),
        id.robot.name
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let (yaml, urdf) =
        identify::yaml::write_with_urdf(&id.robot, &identify::notes(id, source), "calibrated.urdf")
            .unwrap();
    if let Some(u) = urdf {
        std::fs::write(dir.join("calibrated.urdf"), u).unwrap();
    }
    let path = dir.join("calibrated.yaml");
    std::fs::write(&path, yaml).unwrap();
    let r = robot_spec::load(&path).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    r
}

/// Identifies `nominal` from `fit_log` (held out: `held`) and checks every identified
/// parameter within 3 of its standard deviations of `truth`'s (`rs_scale` the true factor on
/// the winding resistances), the calibrated file's energies of the PTP motions `ptp` within
/// 1 % of the true arm's, and the held-out torque residual.
fn check_recovery(
    nominal: &Robot,
    truth: &Robot,
    rs_scale: f64,
    fit_log: &recorded::RecordedMotion,
    held: &recorded::RecordedMotion,
    ptp: &[(&str, &str, f64)],
    source: &str,
) {
    let opts = IdentifyOptions {
        stride: 2,
        ..Default::default()
    };
    let id = identify::identify(
        nominal,
        &[("excite.csv", fit_log)],
        Some(("holdout.csv", held)),
        &opts,
    )
    .unwrap();
    let rigid = id.rigid.as_ref().unwrap();
    eprintln!(
        "rigid: condition {:.1}, rows {}",
        rigid.condition, rigid.rows
    );
    // The true base parameters, from the same base (same seed).
    let model = NumericModel::new(nominal.clone());
    let base = base_parameters(
        &model,
        &identify::rigid::link_columns(nominal.dof()),
        60,
        opts.seed,
    );
    let true_model = NumericModel::new(truth.clone());
    let pi_true = true_model.standard_parameters(&robot_energy::Payload::NONE);
    let b_true = base.values(&pi_true);
    let mut worst = 0.0f64;
    let mut worst_name = String::new();
    let mut zs: Vec<(f64, String)> = Vec::new();
    for p in id.parameters() {
        if !p.identified {
            continue;
        }
        let want = match p.kind {
            Kind::Base(k) => b_true[k],
            Kind::JointViscous(j) => truth.joints[j].friction.viscous,
            Kind::JointCoulomb(j) => truth.joints[j].friction.coulomb,
            Kind::Rotor(j) => {
                let d = truth.joints[j].drive.as_ref().unwrap();
                d.gear_ratio * d.gear_ratio * d.motor.j
            }
            Kind::MotorViscous(_) | Kind::MotorCoulomb(_) => 0.0,
            Kind::ResistanceScale => rs_scale,
            Kind::Auxiliary => truth.cabinet.auxiliary_power,
            Kind::InverterShift => 0.0,
        };
        let z = (p.value - want).abs() / p.std;
        if z > worst {
            worst = z;
            worst_name = p.name.clone();
        }
        zs.push((
            z,
            format!(
                "{}: {} +- {} against the true {want}",
                p.name, p.value, p.std
            ),
        ));
    }
    zs.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (z, s) in zs.iter().take(8) {
        eprintln!("{z:.2} sigma: {s}");
    }
    if let Some(c) = &id.consistency {
        eprintln!(
            "consistency: {} iterations, RMS misfit {:.2} sigma, worst {:.2}",
            c.iterations, c.rms_sigma, c.worst_sigma.0
        );
    }
    eprintln!(
        "worst: {worst_name} at {worst:.2} sigma of {} parameters",
        zs.len()
    );
    assert!(worst < 3.0, "{}", zs[0].1);
    for n in &id.notes {
        eprintln!("note: {n}");
    }
    // The calibrated file loads, and predicts the held-out PTP motions' energy.
    let calibrated = NumericModel::new(calibrated_from_files(&id, source));
    let pose = |n: &str| truth.pose(n).unwrap().q.clone();
    let eopts = EnergyOptions::default();
    for &(a, b, t) in ptp {
        let tr = Trajectory::ptp(&pose(a), &pose(b), t, Profile::Quintic, &[]).unwrap();
        let want = energy(&true_model, &tr, &eopts).unwrap();
        let got = energy(&calibrated, &tr, &eopts).unwrap();
        let was = energy(&model, &tr, &eopts).unwrap();
        eprintln!(
            "{a} -> {b}: drives {:.2} J calibrated, {:.2} J true, {:.2} J nominal; total {:.2} / {:.2} / {:.2} J",
            got.energy_j, want.energy_j, was.energy_j, got.total_j, want.total_j, was.total_j
        );
        for (g, w) in [(got.energy_j, want.energy_j), (got.total_j, want.total_j)] {
            assert!((g - w).abs() < 0.01 * w.abs(), "{a} -> {b}: {g} vs {w}");
        }
    }
    let h = id.checks.iter().find(|c| c.held_out).unwrap();
    eprintln!(
        "held out: torque RMSE {:.4} N m (nominal {:.4}), power RMSE {:.3} W (nominal {:.3})",
        h.calibrated.torque.as_ref().unwrap().rmse,
        h.nominal.torque.as_ref().unwrap().rmse,
        h.calibrated.power.as_ref().unwrap().rmse_w,
        h.nominal.power.as_ref().unwrap().rmse_w
    );
    assert!(h.calibrated.torque.as_ref().unwrap().rmse < 0.1);
}
