//! `robot-energy dynamics | energy | sweep` end to end: JSON against the library, shipped
//! name against YAML path (generated against numeric model), bad arguments.

mod common;

use common::cli::{json_ok as json, run};
use robot_energy::energy::{EnergyOptions, energy};
use robot_energy::sweep::{Motion, Objective, Sweeper, joint_limits};
use robot_energy::trajectory::{Profile, Trajectory};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

const YAML: &str = "generated/robots/kr5_arc.yaml";

fn kr5() -> (&'static dyn robot_energy::RobotDynamics, robot_spec::Robot) {
    let s = robot_generated::find("kr5_arc").unwrap();
    (s.model, robot_spec::load_str(s.yaml, s.file).unwrap())
}

#[test]
fn energy_json_matches_the_library_and_the_numeric_model() {
    let args = [
        "--from",
        "start",
        "--to",
        "goal",
        "--duration",
        "1.5",
        "--json",
    ];
    let g = json(&run(&[&["energy", "kr5_arc"][..], &args].concat()));
    let n = json(&run(&[&["energy", YAML][..], &args].concat()));
    assert_eq!(g["model"], "generated");
    assert_eq!(n["model"], "numeric");
    let (model, robot) = kr5();
    let tr = Trajectory::ptp(
        &robot.pose("start").unwrap().q,
        &robot.pose("goal").unwrap().q,
        1.5,
        Profile::trapezoid(0.25),
        &joint_limits(model),
    )
    .unwrap();
    let lib = energy(model, &tr, &EnergyOptions::default()).unwrap();
    // The same computation; only rounding in the last bits may differ between the two builds.
    assert!(rel(g["energy_j"].as_f64().unwrap(), lib.energy_j) < 1e-13);
    for key in [
        "energy_j",
        "copper_j",
        "friction_j",
        "mechanical_j",
        "regenerated_j",
        "auxiliary_j",
        "total_j",
        "tcp_speed_max_mps",
        "tcp_speed_mean_mps",
    ] {
        let (a, b) = (g[key].as_f64().unwrap(), n[key].as_f64().unwrap());
        // The two models agree to about 1e-12 in the dynamics; the energy inherits that.
        assert!(
            rel(a, b) < 1e-9 || (a - b).abs() < 1e-9,
            "{key}: {a} vs {b}"
        );
    }
    assert_eq!(g["feasible"], true);
    assert_eq!(g["duration_s"], 1.5);
}

#[test]
fn sweep_json_and_files() {
    let dir = std::env::temp_dir().join(format!("robot-energy-sweep-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let g = json(&run(&[
        "sweep", "kr5_arc", "--from", "start", "--to", "goal", "--json", "--out", d,
    ]));
    let n = json(&run(&[
        "sweep", YAML, "--from", "start", "--to", "goal", "--json",
    ]));
    let pts = g["points"].as_array().unwrap();
    assert_eq!(pts.len(), 6);
    for (p, q) in pts.iter().zip(n["points"].as_array().unwrap()) {
        assert_eq!(p["duration_s"], q["duration_s"]);
        assert_eq!(p["feasible"], q["feasible"]);
        let (a, b) = (
            p["total_j"].as_f64().unwrap(),
            q["total_j"].as_f64().unwrap(),
        );
        assert!(rel(a, b) < 1e-9, "{a} vs {b}");
    }
    let (model, robot) = kr5();
    let motion = Motion::ptp(
        &robot.pose("start").unwrap().q,
        &robot.pose("goal").unwrap().q,
        Profile::trapezoid(0.25),
    );
    let mut s = Sweeper::new(model, motion, EnergyOptions::default()).unwrap();
    let o = s
        .optimal_duration(1.3, 2.0, Objective::Total, 1e-4)
        .unwrap();
    assert!(rel(g["optimum"]["duration_s"].as_f64().unwrap(), o.duration_s) < 1e-9);
    assert!(rel(g["optimum"]["total_j"].as_f64().unwrap(), o.report.total_j) < 1e-12);
    for f in [
        "sweep.csv",
        "sweep.json",
        "energy_vs_duration.svg",
        "energy_vs_duration.png",
        "breakdown.svg",
        "breakdown.png",
        "joint_positions.png",
        "iq_per_drive.svg",
        "tau_e_per_drive.png",
    ] {
        let m = std::fs::metadata(dir.join(f)).unwrap_or_else(|_| panic!("{f} written"));
        assert!(m.len() > 100, "{f} is not empty");
    }
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(!csv.contains("NaN"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dynamics_json_keys() {
    let d = json(&run(&[
        "dynamics",
        "kr5_arc",
        "--q",
        "home",
        "--qd",
        "0.1,0,0,0,0,0",
        "--qdd",
        "0,10deg,0,0,0,0",
        "--json",
    ]));
    assert_eq!(d["mass_matrix"].as_array().unwrap().len(), 6);
    assert_eq!(d["coriolis_matrix"][0].as_array().unwrap().len(), 6);
    for k in ["gravity", "tau"] {
        assert_eq!(d[k].as_array().unwrap().len(), 6);
    }
    let drv = &d["drives"][1];
    for k in ["tau_e", "i_q", "u_q", "power_w"] {
        assert!(drv[k].as_f64().unwrap().is_finite(), "{k}");
    }
    let n = json(&run(&[
        "dynamics",
        YAML,
        "--q",
        "home",
        "--qd",
        "0.1,0,0,0,0,0",
        "--qdd",
        "0,10deg,0,0,0,0",
        "--json",
    ]));
    for j in 0..6 {
        let (a, b) = (d["tau"][j].as_f64().unwrap(), n["tau"][j].as_f64().unwrap());
        assert!(
            (a - b).abs() < 1e-9 * (1.0 + a.abs()),
            "tau {j}: {a} vs {b}"
        );
    }
}

#[test]
fn dynamics_derivatives_from_both_models() {
    let state = [
        "--q",
        "0.3,-1.2,0.8,0.4,-0.6,1.0",
        "--qd",
        "0.5,-0.3,0.8,-1.0,0.2,0.7",
        "--qdd",
        "1,-2,0.5,3,-1,2",
    ];
    let doc = |robot: &str, extra: &[&str]| {
        let mut a = vec!["dynamics", robot];
        a.extend_from_slice(&state);
        a.extend_from_slice(extra);
        a.push("--json");
        json(&run(&a))
    };
    let plain = doc("kr5_arc", &[]);
    assert!(plain.get("dtau_dq").is_none(), "only with --derivatives");
    let g = doc("kr5_arc", &["--derivatives"]);
    let n = doc(YAML, &["--derivatives"]);
    assert_eq!(n["model"], "numeric");
    let (m, _) = kr5();
    let p = m.default_payload();
    let f = |k: &str| -> Vec<f64> {
        state[2 * ["--q", "--qd", "--qdd"]
            .iter()
            .position(|x| *x == k)
            .unwrap()
            + 1]
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect()
    };
    let (q, qd, qdd) = (f("--q"), f("--qd"), f("--qdd"));
    let (mut t, mut dq, mut dqd) = (vec![0.0; 6], vec![0.0; 36], vec![0.0; 36]);
    m.inverse_dynamics_derivatives(&q, &qd, &qdd, &p, &mut t, &mut dq, &mut dqd)
        .unwrap();
    for (key, lib) in [("dtau_dq", &dq), ("dtau_dqd", &dqd)] {
        for i in 0..6 {
            for j in 0..6 {
                let want = lib[i * 6 + j];
                assert_eq!(g[key][i][j].as_f64().unwrap(), want, "{key}[{i}][{j}]");
                let b = n[key][i][j].as_f64().unwrap();
                assert!(
                    (b - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "{key}[{i}][{j}]"
                );
            }
        }
    }
}

#[test]
fn bad_arguments_fail_cleanly() {
    let base = ["energy", "kr5_arc", "--from", "start", "--to", "goal"];
    for (extra, code, needle) in [
        (&["--duration", "0"][..], 2, "positive"),
        (&["--duration", "-1"][..], 2, "positive"),
        (&["--duration", "abc"][..], 2, "positive"),
        (&["--duration", "0.3"][..], 1, "infeasible"),
        (
            &["--duration", "1.5", "--accel-fraction", "0.7"][..],
            2,
            "accel-fraction",
        ),
        (&["--duration", "1.5", "--regen", "2"][..], 2, "regen"),
        (
            &["--duration", "1.5", "--profile", "cubic"][..],
            2,
            "profile",
        ),
    ] {
        let out = run(&[&base[..], extra].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert!(!err.contains("panicked"));
        assert!(!String::from_utf8_lossy(&out.stdout).contains("NaN"));
    }
    let out = run(&[
        "energy",
        "kr5_arc",
        "--from",
        "nowhere",
        "--to",
        "goal",
        "--duration",
        "1",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("unknown pose `nowhere`") && err.contains("start"),
        "{err}"
    );
    let out = run(&[
        "energy",
        "kr5_arc",
        "--from",
        "0,1,2",
        "--to",
        "goal",
        "--duration",
        "1",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("3 angles given") && err.contains("6 joints"),
        "{err}"
    );
    let out = run(&["dynamics", "kr5_arc", "--q", "0,0,0"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&[
        "sweep",
        "kr5_arc",
        "--from",
        "start",
        "--to",
        "goal",
        "--durations",
        "1,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    // Infeasible points in a sweep are rows, not errors.
    let out = run(&[
        "sweep",
        "kr5_arc",
        "--from",
        "start",
        "--to",
        "goal",
        "--durations",
        "0.3,1.5",
        "--csv",
    ]);
    let csv = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        csv.lines().nth(1).unwrap().starts_with("0.3,false"),
        "{csv}"
    );
    assert!(!csv.contains("NaN"));
}

#[test]
fn option_values_are_named_in_help_and_errors() {
    // A bad value of a choice option: one line naming the option, a help line with the
    // valid values, exit code 2.
    for (args, option, values) in [
        (
            &[
                "energy",
                "kr5_arc",
                "--duration",
                "1.5",
                "--profile",
                "cubic",
            ][..],
            "--profile",
            "trapezoid, scurve, quintic",
        ),
        (
            &["sweep", "kr5_arc", "--objective", "cheapest"][..],
            "--objective",
            "total, drives",
        ),
        (
            &["sweep", "kr5_arc", "--method", "guess"][..],
            "--method",
            "algebraic, simulate",
        ),
    ] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 2, "{args:?}: {err}");
        assert!(lines[0].starts_with(&format!("error: {option}: ")), "{err}");
        assert!(
            lines[1].starts_with("  = help: ") && lines[1].contains(values),
            "{err}"
        );
        let help = run(&[args[0], "--help"]);
        let help = String::from_utf8_lossy(&help.stdout);
        for v in values.split(", ") {
            assert!(
                help.contains(&format!("- {v}:")),
                "{} --help lacks {v}",
                args[0]
            );
        }
    }
    // `--regen` takes a number too: the message says what is valid.
    let out = run(&["energy", "kr5_arc", "--duration", "1.5", "--regen", "fast"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: --regen: ") && err.contains("`net`, `none` or an efficiency"),
        "{err}"
    );
    // The old spellings still work and mean the same.
    let a = json(&run(&[
        "sweep",
        "kr5_arc",
        "--durations",
        "1.5",
        "--objective",
        "energy",
        "--json",
    ]));
    let b = json(&run(&[
        "sweep",
        "kr5_arc",
        "--durations",
        "1.5",
        "--objective",
        "drives",
        "--json",
    ]));
    assert_eq!(a, b);
    assert_eq!(a["optimum"]["objective"], "energy_j");
}
