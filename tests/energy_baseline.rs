//! Robot files that use none of the drive-chain loss fields give bit-identical energies: every
//! number of the energy report, for a set of robots, motions and policies, is compared bit for
//! bit with `tests/fixtures/energy_baseline.txt`, written before those fields existed.
//!
//! `kr5_arc_lossless.yaml` is the KR 5 arc as shipped before its drives were re-sourced (ideal
//! gears, no joint friction, no power electronics). Regenerate the fixture only for a change
//! that is meant to move these numbers: `ENERGY_BASELINE_UPDATE=1 cargo test --test
//! energy_baseline`.

mod common;

use common::Planar2;
use robot_energy::RobotDynamics;
use robot_energy::energy::{EnergyOptions, EnergyReport, Regen, energy};
use robot_energy::trajectory::{AccelTime, Profile, Trajectory};
use robot_spec::numeric::NumericModel;
use std::fmt::Write;
use std::path::Path;

fn numeric(path: &str) -> NumericModel {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    NumericModel::new(robot_spec::load(&p).unwrap_or_else(|e| panic!("{e}")))
}

fn push(out: &mut String, key: &str, v: f64) {
    writeln!(out, "{key} {:016x} {v:e}", v.to_bits()).unwrap();
}

fn record(out: &mut String, tag: &str, r: &EnergyReport) {
    let top = [
        ("energy_j", r.energy_j),
        ("copper_j", r.copper_j),
        ("friction_j", r.friction_j),
        ("gear_j", r.gear_j),
        ("mechanical_j", r.mechanical_j),
        ("rotor_j", r.rotor_j),
        ("regenerated_j", r.regenerated_j),
        ("recovered_j", r.recovered_j),
        ("auxiliary_j", r.auxiliary_j),
        ("total_j", r.total_j),
        ("error_estimate_j", r.error_estimate_j),
        ("tcp_speed_max_mps", r.tcp_speed_max_mps),
        ("tcp_speed_mean_mps", r.tcp_speed_mean_mps),
        ("evaluations", r.evaluations as f64),
        ("feasible", r.feasible as u8 as f64),
    ];
    for (k, v) in top {
        push(out, &format!("{tag} {k}"), v);
    }
    for d in &r.drives {
        let per = [
            ("energy_j", d.energy_j),
            ("copper_j", d.copper_j),
            ("friction_j", d.friction_j),
            ("gear_j", d.gear_j),
            ("mechanical_j", d.mechanical_j),
            ("peak_current_a", d.peak_current_a),
            ("peak_voltage_v", d.peak_voltage_v),
            ("peak_torque_nm", d.peak_torque_nm),
            ("peak_motor_speed", d.peak_motor_speed),
            ("peak_joint_speed", d.peak_joint_speed),
        ];
        for (k, v) in per {
            push(out, &format!("{tag} j{} {k}", d.joint + 1), v);
        }
    }
}

fn profiles() -> [(&'static str, Profile); 3] {
    [
        ("trapezoid", Profile::trapezoid(0.25)),
        (
            "scurve",
            Profile::SCurve {
                accel: AccelTime::Fraction(0.4),
                jerk_fraction: 0.3,
            },
        ),
        ("quintic", Profile::Quintic),
    ]
}

fn run(out: &mut String, name: &str, model: &dyn RobotDynamics) {
    let n = model.dof();
    let a: Vec<f64> = (0..n)
        .map(|i| 0.35 * (i as f64 * 1.3).sin() - 0.1)
        .collect();
    let b: Vec<f64> = (0..n).map(|i| -0.5 + 0.27 * i as f64).collect();
    let c: Vec<f64> = (0..n).map(|i| 0.2 * (i as f64 * 0.7).cos()).collect();
    for regen in [Regen::Net, Regen::None, Regen::Efficiency(0.6)] {
        let opts = EnergyOptions {
            regen,
            ..Default::default()
        };
        for (pn, p) in profiles() {
            for t in [0.8, 1.5, 3.0] {
                let tr = Trajectory::ptp(&a, &b, t, p, &[]).unwrap();
                let r = energy(model, &tr, &opts).unwrap();
                record(out, &format!("{name} {} {pn} {t}", regen.label()), &r);
            }
        }
        let w = vec![a.clone(), b.clone(), c.clone()];
        let tr = Trajectory::through(&w, &[0.9, 1.4], Profile::trapezoid(0.3), &[]).unwrap();
        let r = energy(model, &tr, &opts).unwrap();
        record(out, &format!("{name} {} through", regen.label()), &r);
    }
}

#[test]
fn files_without_loss_fields_give_bit_identical_energies() {
    let mut out = String::new();
    for f in [
        "tests/baseline/kr5_arc_lossless.yaml",
        "generated/robots/panda.yaml",
        "generated/robots/planar2.yaml",
        "tests/fixtures/robots/probe3.yaml",
    ] {
        let m = numeric(f);
        let name = Path::new(f)
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .to_owned();
        run(&mut out, &name, &m);
    }
    // A lossy gear and motor Coulomb friction on a hand-made arm.
    run(&mut out, "planar2_eta085", &Planar2::with_drives(0.85));
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/energy_baseline.txt");
    if std::env::var_os("ENERGY_BASELINE_UPDATE").is_some() {
        std::fs::write(&path, &out).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap();
    let mut bad = Vec::new();
    for (g, w) in out.lines().zip(want.lines()) {
        if g != w {
            bad.push(format!("got  {g}\nwant {w}"));
        }
    }
    assert_eq!(
        out.lines().count(),
        want.lines().count(),
        "number of values"
    );
    assert!(
        bad.is_empty(),
        "{} values differ, first ones:\n{}",
        bad.len(),
        bad[..bad.len().min(8)].join("\n")
    );
}
