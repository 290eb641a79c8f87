//! `robot-energy simulate` end to end: the real binary on the shipped KR 5 arc.

mod common;

use common::cli::{json, run, text};

const MOTION: [&str; 5] = ["kr5_arc", "--from", "start", "--to", "goal"];

/// `energy_j` of `simulate` and of `energy` on `motion` at `duration`.
fn simulated_and_algebraic(motion: [&str; 5], duration: &str) -> (f64, f64, serde_json::Value) {
    let mut args = vec!["simulate"];
    args.extend(motion);
    args.extend(["--duration", duration, "--json"]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let sim = json(&out);
    let mut args = vec!["energy"];
    args.extend(motion);
    args.extend(["--duration", duration, "--json"]);
    let alg = json(&run(&args));
    let ea = alg["energy_j"].as_f64().unwrap();
    assert_eq!(sim["simulation"]["algebraic_energy_j"].as_f64(), Some(ea));
    (sim["energy_j"].as_f64().unwrap(), ea, sim)
}

#[test]
fn simulate_json_agrees_with_energy_and_writes_the_trace() {
    let dir = std::env::temp_dir().join(format!("robot-energy-sim-{}", std::process::id()));
    let dir_s = dir.to_str().unwrap();
    let mut args = vec!["simulate"];
    args.extend(MOTION);
    args.extend(["--duration", "1.5", "--json", "--out", dir_s]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let sim = json(&out);
    assert_eq!(sim["method"], "simulate");
    assert_eq!(sim["feasible"], true);
    // The library test measures 0.02 % on the KR 5 arc with every loss of its file; the CLI
    // must report the same physics.
    let (es, ea, sim2) = simulated_and_algebraic(MOTION, "1.5");
    assert_eq!(sim2["feasible"], true);
    assert!(
        ((es - ea) / ea).abs() < 0.02,
        "simulate {es} J, energy {ea} J"
    );
    // The comparison splits the difference by part and names both peaks.
    let c = &sim2["simulation"]["comparison"];
    assert_eq!(c["energy"]["algebraic_j"].as_f64(), Some(ea));
    assert_eq!(c["energy"]["simulated_j"].as_f64(), Some(es));
    for part in ["copper", "joint_friction", "inverter", "supply"] {
        let p = &c["parts"][part];
        let (s, a) = (
            p["simulated_j"].as_f64().unwrap(),
            p["algebraic_j"].as_f64().unwrap(),
        );
        assert!(a > 0.0 && ((s - a) / a).abs() < 0.02, "{part}: {p}");
    }
    let peaks = c["peak_current"].as_array().unwrap();
    assert_eq!(peaks.len(), 6);
    for (k, d) in peaks.iter().zip(sim2["drives"].as_array().unwrap()) {
        assert_eq!(k["simulated_peak_current_a"], d["peak_current_a"]);
        assert!(k["algebraic_peak_i_q_a"].as_f64().unwrap() > 0.0, "{k}");
        // Both peaks of the motion, the simulation's starting from inside it as the
        // evaluator's does; the simulation's adds only the current loop's transient.
        let pct = k["difference_pct"].as_f64().unwrap();
        assert!(pct.abs() < 5.0, "{k}");
    }
    for f in [
        "trace.csv",
        "i_q.svg",
        "tau_e.svg",
        "tracking_error.svg",
        "bus_power.svg",
    ] {
        let p = dir.join(f);
        assert!(p.is_file(), "{} missing", p.display());
    }
    let csv = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header
            .starts_with("t_s,bus_power_w,q_ref_a1_rad,q_a1_rad,error_a1_rad,qd_a1_radps,i_d_a1_a"),
        "{header}"
    );
    // About 2000 samples by default, every row as wide as the header.
    let rows = csv.lines().count() - 1;
    assert!((1500..=2600).contains(&rows), "{rows} rows");
    let width = header.split(',').count();
    assert!(csv.lines().all(|l| l.split(',').count() == width));
    // Every column names its unit; no negative zero.
    assert!(header.split(',').all(|h| {
        h.rsplit('_')
            .next()
            .is_some_and(|u| ["s", "w", "rad", "radps", "a", "v", "nm"].contains(&u))
    }));
    assert!(!csv.lines().any(|l| l.split(',').any(|c| c == "-0")));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_reports_infeasible_and_bad_input() {
    // Far too fast for the drives: report printed, exit code 1, the reason on stderr.
    let mut args = vec!["simulate"];
    args.extend(MOTION);
    args.extend(["--duration", "0.4", "--json"]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert_eq!(json(&out)["feasible"], false);
    assert!(
        text(&out.stderr).contains("infeasible"),
        "{}",
        text(&out.stderr)
    );
    // Bad numbers are input errors (exit 2), never a panic.
    for bad in [
        vec!["--duration", "-1"],
        vec!["--duration", "1.5", "--pwm-hz", "0"],
        vec!["--duration", "1.5", "--step", "nan"],
        vec!["--duration", "1.5", "--decimate", "0"],
    ] {
        let mut args = vec!["simulate"];
        args.extend(MOTION);
        args.extend(bad.iter().copied());
        let out = run(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad:?}: {err}");
        assert!(
            err.starts_with("error:") && !err.contains("panicked"),
            "{bad:?}: {err}"
        );
    }
}

#[test]
fn sweep_with_the_simulation_agrees_with_the_algebraic_sweep() {
    let sweep = |method: &str| {
        let mut args = vec!["sweep"];
        args.extend(MOTION);
        args.extend(["--durations", "1.3,2.0", "--json", "--method", method]);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        json(&out)
    };
    let (sim, alg) = (sweep("simulate"), sweep("algebraic"));
    assert_eq!(sim["method"], "simulate");
    assert_eq!(alg["method"], "algebraic");
    let (ps, pa) = (
        sim["points"].as_array().unwrap(),
        alg["points"].as_array().unwrap(),
    );
    assert_eq!(ps.len(), 2);
    for (s, a) in ps.iter().zip(pa) {
        let (es, ea) = (
            s["energy_j"].as_f64().unwrap(),
            a["energy_j"].as_f64().unwrap(),
        );
        assert!(
            ((es - ea) / ea).abs() < 0.02,
            "{}: {es} vs {ea}",
            s["duration_s"]
        );
        // Distinct computations, not the same numbers passed through.
        assert_ne!(es, ea);
        assert_eq!(s["feasible"], true);
    }
}

/// `--structure paper` runs from the command line (it reports its DC link and closes its
/// balance), and `--dc-link` reaches the simulation as it reaches the evaluator.
#[test]
fn paper_structure_and_dc_link_from_the_command_line() {
    let mut args = vec!["simulate"];
    args.extend(["kr5_arc", "--from", "paper_start", "--to", "paper_goal"]);
    args.extend(["--duration", "1.5", "--json", "--structure", "paper"]);
    args.extend(["--dc-link", "per_drive"]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let doc = json(&out);
    let p = &doc["simulation"]["paper"];
    assert_eq!(p["dc_link"], "per_drive");
    assert_eq!(doc["dc_link"], "per_drive");
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    // Supply input through the supply efficiency = rectifier output + supply loss.
    assert!((f(&doc["energy_j"]) - f(&p["rectifier_j"]) - f(&doc["supply_j"])).abs() < 1e-9);
    // No feed-forward: a few percent from the evaluator (docs/simulation.md), not 2x.
    let pct = f(&doc["simulation"]["comparison"]["energy_difference_pct"]);
    assert!(pct.abs() < 10.0, "{pct} %");
    let mut args = vec!["simulate"];
    args.extend(MOTION);
    args.extend(["--duration", "1.5", "--json", "--dc-link", "per_drive"]);
    let doc = json(&run(&args));
    assert_eq!(doc["dc_link"], "per_drive");
    let c = &doc["simulation"]["comparison"];
    assert!(f(&c["energy_difference_pct"]).abs() < 2.0, "{c}");
}
