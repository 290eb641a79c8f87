//! The command line on allowed but extreme values and on valid files the models cannot use
//! (issue 14, points 1, 2 and 5): a motion reaches its goal or is refused, no JSON output
//! holds a `null` where a number belongs or a non-finite number, model-level failures on a
//! valid file are exit 2 with the reason, an infeasible study is exit 1, and strings from
//! the user reach the terminal with their control characters escaped.

mod common;

use std::path::PathBuf;

use common::cli::{run, text_lossy as text};

const TWO_LINK: &str = include_str!("../robot-spec/tests/robots/two_link.yaml");

fn words(s: &str) -> Vec<&str> {
    s.split_whitespace().collect()
}

/// A robot file in the test's temporary directory: the two-link arm with `edits` applied
/// (each `from` must occur once).
fn robot_file(tag: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut y = TWO_LINK.to_string();
    for (from, to) in edits {
        assert_eq!(y.matches(from).count(), 1, "{from}");
        y = y.replacen(from, to, 1);
    }
    let dir = std::env::temp_dir().join(format!("robot-energy-extremes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{tag}.yaml"));
    std::fs::write(&p, y).unwrap();
    p
}

/// Fails when `v` has a `null` outside the keys documented to be `null` when they do not
/// apply (docs/cli-json.md), or any number that is not finite.
fn no_null(v: &serde_json::Value, path: &str, allowed: &[&str]) {
    match v {
        serde_json::Value::Null => {
            let key = path.rsplit('.').next().unwrap_or(path);
            assert!(allowed.contains(&key), "null at {path}");
        }
        serde_json::Value::Number(n) => {
            assert!(n.as_f64().is_some_and(f64::is_finite), "{path} = {n}")
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                no_null(x, &format!("{path}[{i}]"), allowed);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                no_null(x, &format!("{path}.{k}"), allowed);
            }
        }
        _ => {}
    }
}

/// Exit code 2, no panic, and `want` in the one-line error.
fn refused(args: &[&str], want: &str) -> String {
    let out = run(args);
    let err = text(&out.stderr);
    let shown = args.join(" ");
    assert_eq!(out.status.code(), Some(2), "{shown}: {err}");
    assert!(!err.contains("panicked"), "{shown}: {err}");
    assert!(err.starts_with("error: "), "{shown}: {err}");
    assert!(err.contains(want), "{shown}: expected `{want}` in\n{err}");
    assert!(out.stdout.is_empty(), "{shown}: printed a result");
    err
}

#[test]
fn tiny_phases_are_refused_not_dropped() {
    for cmd in [
        "energy planar2 --from 0,0 --to 1,1 --duration 1 --accel-fraction 1e-12",
        "energy kr5_arc --duration 1.5 --accel-fraction 1e-7 --json",
        "sweep kr5_arc --accel-fraction 1e-12",
        "simulate planar2 --from 0,0 --to 1,1 --duration 0.5 --accel-fraction 1e-12",
    ] {
        refused(&words(cmd), "acceleration fraction");
    }
    refused(
        &words("energy kr5_arc --duration 1.5 --profile scurve --jerk-fraction 1e-12"),
        "jerk fraction",
    );
    let f = robot_file("qdd", &[("qdd_max: 20.0", "qdd_max: 1.0e15")]);
    refused(
        &[
            "energy",
            f.to_str().unwrap(),
            "--from",
            "0,0",
            "--to",
            "1,0",
            "--duration",
            "1.5",
            "--accel-fraction",
            "limits",
        ],
        "qdd_max",
    );
    // The smallest allowed fraction moves the arm: more energy than the paper's timing.
    let out = run(&words(
        "energy kr5_arc --duration 1.5 --accel-fraction 1e-6 --json",
    ));
    let v = common::cli::json(&out);
    no_null(&v, "", &[]);
    assert!(v["energy_j"].as_f64().unwrap() > 93.0, "{v}");
    assert!(v["tcp_speed_max_mps"].as_f64().unwrap() > 1.0, "{v}");
    assert_eq!(v["feasible"], false);
}

#[test]
fn overflowing_inputs_are_errors_naming_the_input() {
    refused(
        &words("energy kr5_arc --duration 1e306 --json"),
        "duration must be at most",
    );
    refused(
        &words("dynamics kr5_arc --q home --qd 1e200,0,0,0,0,0 --json"),
        "--qd",
    );
    refused(
        &words("dynamics kr5_arc --q home --qdd 1e307,0,0,0,0,0 --json"),
        "--qdd",
    );
    refused(
        &words("dynamics kr5_arc --q home --payload-mass 1e308 --json"),
        "--payload-mass",
    );
    refused(
        &words("energy kr5_arc --duration 1.5 --payload-mass 1e308 --json"),
        "--payload-mass",
    );
    let rs = robot_file("rs", &[("rs: 0.6", "rs: 1.0e300")]);
    let aux = robot_file(
        "aux",
        &[("auxiliary_power: 50.0", "auxiliary_power: 1.0e308")],
    );
    for (f, want) in [(&rs, "rs 1e300"), (&aux, "auxiliary_power 1e308")] {
        refused(
            &[
                "energy",
                f.to_str().unwrap(),
                "--from",
                "0,0",
                "--to",
                "1,0",
                "--duration",
                "10",
                "--json",
            ],
            want,
        );
    }
}

#[test]
fn json_of_extreme_but_valid_runs_is_finite() {
    let big = robot_file(
        "big",
        &[
            ("mass: 2.0", "mass: 1.0e6"),
            ("auxiliary_power: 50.0", "auxiliary_power: 1.0e9"),
        ],
    );
    let f = big.to_str().unwrap();
    let aux = robot_file(
        "bigaux",
        &[("auxiliary_power: 50.0", "auxiliary_power: 1.0e9")],
    );
    let a = aux.to_str().unwrap();
    let runs: Vec<Vec<&str>> = vec![
        words("energy kr5_arc --duration 1000000 --json"),
        words("energy kr5_arc --duration 0.001 --json"),
        words(
            "dynamics kr5_arc --q home --qd 1e5,1e5,1e5,1e5,1e5,1e5 --qdd 1e8,0,0,0,0,1e8 --json",
        ),
        vec![
            "energy",
            f,
            "--from",
            "0,0",
            "--to",
            "1,0",
            "--duration",
            "2",
            "--json",
        ],
        vec![
            "simulate",
            f,
            "--from",
            "0,0",
            "--to",
            "0.1,0",
            "--duration",
            "0.2",
            "--json",
        ],
        words("simulate planar2 --from 0,0 --to 1,1 --duration 0.5 --accel-fraction 0.001 --json"),
        // A gigawatt cabinet alone: totals of 1e9 W over the motion stay finite.
        vec![
            "energy",
            a,
            "--from",
            "0,0",
            "--to",
            "1,0",
            "--duration",
            "1000",
            "--json",
        ],
    ];
    for args in runs {
        let out = run(&args);
        let shown = args.join(" ");
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{shown}: {:?} {}",
            out.status,
            text(&out.stderr)
        );
        let v = common::cli::json(&out);
        // Undriven joints of `dynamics` have null drive quantities (documented).
        no_null(&v, "", &["i_q", "u_d", "u_q", "voltage"]);
    }
}

#[test]
fn a_singular_mass_matrix_is_bad_input_naming_the_joints() {
    let f = robot_file(
        "massless",
        &[
            ("mass: 1.5", "mass: 0.0"),
            (
                "inertia: {xx: 0.001, yy: 0.0205, zz: 0.0205, xy: 0.0, xz: 0.0, yz: 0.0}",
                "inertia: {xx: 0.0, yy: 0.0, zz: 0.0, xy: 0.0, xz: 0.0, yz: 0.0}",
            ),
            ("j: 1.0e-5, b: 0.0}", "j: 0.0, b: 0.0}"),
            ("payload: {mass: 0.5, com: [0.0, 0.0, 0.02]}\n", ""),
        ],
    );
    let f = f.to_str().unwrap();
    let base = ["--from", "0,0", "--to", "0.5,0.5", "--duration", "1"];
    let mut energy = vec!["energy", f];
    energy.extend(base);
    assert!(matches!(run(&energy).status.code(), Some(0 | 1)));
    let mut sim = vec!["simulate", f];
    sim.extend(base);
    let err = refused(&sim, "joint 2 (elbow)");
    assert!(err.contains("singular"), "{err}");
}

#[test]
fn a_study_without_a_feasible_duration_exits_1() {
    let out = run(&words("sweep kr5_arc --durations 0.1,0.2 --json"));
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let v = common::cli::json(&out);
    assert!(
        v["points"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["feasible"] == false)
    );
    assert!(
        text(&out.stderr).contains("no duration is feasible"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn empty_angle_fields_are_refused() {
    for spec in ["0,,0", ",0", "0,", "0, ,0"] {
        refused(
            &[
                "energy",
                "planar2",
                "--from",
                spec,
                "--to",
                "1,1",
                "--duration",
                "1",
            ],
            "--from",
        );
    }
    refused(&words("dynamics planar2 --q 0,0 --qd 1,,0"), "--qd");
}

#[test]
fn control_characters_from_the_user_are_escaped() {
    let f = robot_file(
        "ctl",
        &[("name: shoulder", "name: \"sh\\e[2J\\0\\roulder\"")],
    );
    let f = f.to_str().unwrap();
    for args in [
        vec!["inspect", f],
        vec!["dynamics", f, "--q", "0,0"],
        vec![
            "energy",
            f,
            "--from",
            "0,0",
            "--to",
            "1e-3,0",
            "--duration",
            "1",
        ],
    ] {
        let out = run(&args);
        let all = [out.stdout.clone(), out.stderr.clone()].concat();
        let s = text(&all);
        assert!(
            !s.chars().any(|c| c.is_control() && c != '\n'),
            "{args:?}: raw control characters in\n{s:?}"
        );
    }
    // The robot format refuses names with control characters; the located error quotes the
    // source line with them escaped.
    let out = run(&["inspect", f]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("control character"),
        "{}",
        text(&out.stderr)
    );
    // A file name with control characters, in an error.
    let out = run(&["inspect", "no\u{1b}[31mfile.yaml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        !text(&out.stderr).contains('\u{1b}'),
        "{}",
        text(&out.stderr)
    );
}
