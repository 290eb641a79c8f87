//! Robot programs and cell timing (docs/program-format.md): the optimised timing meets the
//! cycle time and the constraints and is no worse than a fine grid search, the Pareto front is
//! monotone, move energies equal `robot-energy energy`, bad files give located errors.

use std::path::Path;
use std::process::Command;

use robot_energy::RobotDynamics;
use robot_energy::program::optimize::Optimizer;
use robot_energy::program::{Cell, Program, load_str};

fn program(text: &str) -> Program {
    match load_str(text, "test.yaml", Path::new(".")) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

fn errors(text: &str) -> String {
    match load_str(text, "bad.yaml", Path::new(".")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn models(p: &Program) -> Vec<robot_energy::program::ModelHandle> {
    p.models()
}

/// One KR 5 arc: out to a pose and back, both moves free.
const OUT_AND_BACK: &str = "
cycle_time: CYCLE
robots:
  arm:
    robot: kr5_arc
    start: home
    moves:
      - to: [40deg, -70deg, 100deg, 0deg, 40deg, 0deg]
        payload_mass: 2.0
      - to: home
        payload_mass: 0.0
";

#[test]
fn optimum_is_no_worse_than_a_fine_grid_search() {
    let p0 = program(&OUT_AND_BACK.replace("CYCLE", "10"));
    let h = models(&p0);
    let ms: Vec<&(dyn RobotDynamics + Sync)> = h.iter().map(|m| m.get()).collect();
    let cell = Cell::new(&p0, &ms).unwrap();
    let fast = cell.fastest_timing(None).unwrap().cycle_time;
    let c = 1.6 * fast;
    let p = program(&OUT_AND_BACK.replace("CYCLE", &format!("{c:?}")));
    let mut cell = Cell::new(&p, &ms).unwrap();
    let t1 = cell.min_duration(0, 0);
    let t2 = cell.min_duration(0, 1);
    let (h0, h1) = (cell.holding_power(0, 0), cell.holding_power(0, 1));
    let mut opt = Optimizer::new(&mut cell).unwrap();
    let o = opt.optimize(c).unwrap();
    // Meets the cycle time and the order, every move at least its shortest duration.
    let d = &o.timing.durations[0];
    let s = &o.timing.starts[0];
    assert!(d[0] >= t1 * (1.0 - 1e-12) && d[1] >= t2 * (1.0 - 1e-12));
    assert!(s[0] >= -1e-9 && s[1] >= s[0] + d[0] - 1e-9 && s[1] + d[1] <= c + 1e-7);
    assert_eq!(o.report.cycle_time_s, c);
    assert!(o.certificate.relative_gap <= 1e-5, "{:?}", o.certificate);
    assert!(o.certificate.nonconvex_moves.is_empty());
    // Brute force: durations on a fine grid, the rest of the cycle spent waiting at the pose
    // with the lower holding power (waits are linear, so that is the best place for them).
    let cell = opt.cell();
    let n = 60;
    let mut e1 = Vec::new();
    let mut e2 = Vec::new();
    let grid = |lo: f64, k: usize| lo + (c - t1 - t2) * k as f64 / (n - 1) as f64;
    for k in 0..n {
        let timing = |a: f64, b: f64| robot_energy::program::Timing {
            cycle_time: c,
            durations: vec![vec![a, b]],
            starts: vec![vec![0.0, a]],
        };
        e1.push(cell.evaluate(&timing(grid(t1, k), t2)).unwrap().moves[0].energy_j);
        e2.push(cell.evaluate(&timing(t1, grid(t2, k))).unwrap().moves[1].energy_j);
    }
    let mut best = f64::INFINITY;
    for i in 0..n {
        for j in 0..n - i {
            let (a, b) = (grid(t1, i), grid(t2, j));
            let wait = (c - a - b).max(0.0);
            best = best.min(e1[i] + e2[j] + h0.min(h1) * wait);
        }
    }
    assert!(
        o.report.energy_j <= best + 1e-9 * best.abs(),
        "optimised {} J, grid {} J",
        o.report.energy_j,
        best
    );
    // And the optimiser is not far below the grid (the grid is fine): a sanity check of both.
    assert!(o.report.energy_j >= best - 0.05 * best.abs());
}

/// Two robots, an interlock, a dwell, a fixed move, an optimised acceleration fraction.
const CELL: &str = "
cycle_time: 7.0
robots:
  a:
    robot: kr5_arc
    start: home
    moves:
      - to: [-50deg, -60deg, 100deg, 0deg, 50deg, 0deg]
        payload_mass: 3
        accel_fraction: optimize
      - dwell: 0.3
      - to: [50deg, -70deg, 95deg, 0deg, 60deg, 0deg]
        profile: scurve
        payload_mass: 0
      - to: home
        duration: 1.2
  b:
    robot: kr5_arc
    start: home
    moves:
      - to: [30deg, -80deg, 110deg, 0deg, 30deg, 0deg]
        accel_fraction: 0.4
      - to: home
        profile: quintic
sync:
  - {after: a.2, before: b.0}
";

/// The moves are evaluated in parallel; every number is the same for any thread count.
#[test]
fn the_timing_and_the_pareto_front_do_not_depend_on_the_thread_count() {
    let p = program(CELL);
    let h = models(&p);
    let ms: Vec<&(dyn RobotDynamics + Sync)> = h.iter().map(|m| m.get()).collect();
    let run = |threads: usize| {
        let mut cell = Cell::with_threads(&p, &ms, threads).unwrap();
        let t_min: Vec<f64> = (0..4).map(|e| cell.min_duration(0, e)).collect();
        let fastest = cell
            .evaluate(&cell.fastest_timing(Some(7.0)).unwrap())
            .unwrap();
        let mut opt = Optimizer::new(&mut cell).unwrap();
        let o = opt.optimize(7.0).unwrap();
        let front = opt.pareto(4, 9.0).unwrap();
        let calls = opt.cell().evaluations();
        (t_min, fastest, o, front, calls)
    };
    let one = run(1);
    for threads in [2, 3] {
        assert!(run(threads) == one, "{threads} threads differ from one");
    }
}

#[test]
fn two_robots_meet_cycle_time_and_interlock_and_pareto_is_monotone() {
    let p = program(CELL);
    let h = models(&p);
    let ms: Vec<&(dyn RobotDynamics + Sync)> = h.iter().map(|m| m.get()).collect();
    let mut cell = Cell::new(&p, &ms).unwrap();
    let fastest = cell
        .evaluate(&cell.fastest_timing(Some(7.0)).unwrap())
        .unwrap();
    let mut opt = Optimizer::new(&mut cell).unwrap();
    let o = opt.optimize(7.0).unwrap();
    let t = &o.timing;
    for r in 0..2 {
        let n = t.durations[r].len();
        for e in 0..n {
            let end = t.starts[r][e] + t.durations[r][e];
            let next = if e + 1 < n { t.starts[r][e + 1] } else { 7.0 };
            assert!(end <= next + 1e-7, "robot {r} entry {e}");
        }
        assert!(t.starts[r][0] >= -1e-12);
    }
    // The interlock: b.0 starts after a.2 ends.
    assert!(t.starts[1][0] >= t.starts[0][2] + t.durations[0][2] - 1e-7);
    // Fixed durations and dwells as given.
    assert_eq!(t.durations[0][3], 1.2);
    assert_eq!(t.durations[0][1], 0.3);
    assert!(o.report.total_j <= fastest.total_j);
    assert!(o.certificate.relative_gap <= 1e-5, "{:?}", o.certificate);
    // Auxiliary energy: both cabinets over the whole cycle.
    assert!((o.report.auxiliary_j - 2.0 * 600.0 * 7.0).abs() < 1e-9);
    let front = opt.pareto(6, 14.0).unwrap();
    assert!(front.len() >= 2);
    for w in front.windows(2) {
        assert!(w[1].cycle_time_s > w[0].cycle_time_s);
        assert!(
            w[1].energy_j <= w[0].energy_j + 1e-6 * w[0].energy_j.abs(),
            "{front:?}"
        );
    }
    assert!((front[0].cycle_time_s - opt.fastest_cycle()).abs() < 1e-12);
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_robot-energy"))
        .args(args)
        .output()
        .expect("run robot-energy");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn angles(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn move_energies_equal_the_energy_command() {
    let dir = std::env::temp_dir().join(format!("program-energy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cell.yaml");
    std::fs::write(&file, CELL).unwrap();
    let (code, out, err) = cli(&[
        "program",
        file.to_str().unwrap(),
        "--json",
        "--pareto-points",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = program(CELL);
    for key in ["fastest", "optimized"] {
        for m in doc[key]["moves"].as_array().unwrap() {
            if m["kind"] == "dwell" {
                continue;
            }
            let r = p
                .robots
                .iter()
                .find(|r| r.name == m["robot"].as_str().unwrap())
                .unwrap();
            let e = m["index"].as_u64().unwrap() as usize;
            let robot_energy::program::Entry::Move(mv) = &r.entries[e] else {
                panic!()
            };
            let t = m["duration_s"].as_f64().unwrap();
            let mut args = vec![
                "energy".to_string(),
                "kr5_arc".into(),
                "--json".into(),
                format!("--from={}", angles(r.pose_before(e))),
                format!("--to={}", angles(&mv.to)),
                format!("--duration={t:?}"),
                format!("--profile={}", mv.profile.name()),
            ];
            if let Some(f) = m["accel_fraction"].as_f64() {
                args.push(format!("--accel-fraction={f:?}"));
            }
            if let Some(mass) = r.payload_during(e) {
                args.push(format!("--payload-mass={mass:?}"));
            }
            let a: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, out, err) = cli(&a);
            assert_eq!(code, 0, "{err}");
            let single: serde_json::Value = serde_json::from_str(&out).unwrap();
            let want = single["energy_j"].as_f64().unwrap();
            let got = m["energy_j"].as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{key} {}.{e}: program {got}, energy {want}",
                r.name
            );
        }
    }
    // The documented keys are there.
    for k in ["saving_j", "saving_percent", "pareto", "min_cycle_time_s"] {
        assert!(!doc[k].is_null(), "{k}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_cycle_time_below_the_fastest_cycle_is_infeasible_with_the_shortfall() {
    let dir = std::env::temp_dir().join(format!("program-short-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("short.yaml");
    std::fs::write(&file, OUT_AND_BACK.replace("CYCLE", "0.5")).unwrap();
    let (code, _, err) = cli(&["program", file.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("shorter than the fastest cycle") && err.contains(" by "),
        "{err}"
    );
    std::fs::write(
        &file,
        "robots:\n  a:\n    robot: kr5_arc\n    start: hom\n    moves: [{dwell: 1}]\n",
    )
    .unwrap();
    let (code, _, err) = cli(&["program", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("short.yaml:4:12"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_programs_give_located_errors() {
    let base = "robots:\n  a:\n    robot: kr5_arc\n    start: home\n    moves:\n";
    // Unknown field, with the nearest valid name.
    let e = errors(&format!("{base}      - too: home\n"));
    assert!(
        e.contains("robots.a.moves[0].too: unknown field `too`"),
        "{e}"
    );
    assert!(
        e.contains("bad.yaml:6:9") && e.contains("did you mean `to`"),
        "{e}"
    );
    // Not back at the start pose.
    let e = errors(&format!("{base}      - to: [0, -1, 1, 0, 0, 0]\n"));
    assert!(
        e.contains("robots.a.moves") && e.contains("must end where it starts"),
        "{e}"
    );
    assert!(e.contains("add a last move `- to: home`"), "{e}");
    // Unknown pose, unknown robot, values out of range, wrong angle count.
    let e = errors(&format!("{base}      - to: hme\n"));
    assert!(
        e.contains("unknown pose `hme`") && e.contains("did you mean `home`"),
        "{e}"
    );
    let e = errors("robots:\n  a:\n    robot: kr6\n    start: home\n    moves: [{dwell: 1}]\n");
    assert!(
        e.contains("robots.a.robot: unknown robot `kr6`") && e.contains("bad.yaml:3:12"),
        "{e}"
    );
    let e = errors(&format!("{base}      - to: home\n        duration: -1\n"));
    assert!(
        e.contains("robots.a.moves[0].duration") && e.contains("out of range"),
        "{e}"
    );
    let e = errors(&format!("{base}      - to: [0, 1]\n"));
    assert!(
        e.contains("2 angles given, but robot `kr5_arc` has 6 joints"),
        "{e}"
    );
    let e = errors(&format!("{base}      - dwell: 1\n        to: home\n"));
    assert!(e.contains("a dwell has no field `to`"), "{e}");
    let e = errors(&format!(
        "{base}      - to: home\n        profile: trapez\n"
    ));
    assert!(
        e.contains("unknown profile") && e.contains("did you mean `trapezoid`"),
        "{e}"
    );
    let e = errors(&format!("cycle_time: 0\n{base}      - dwell: 1\n"));
    assert!(e.contains("cycle_time: 0 is out of range"), "{e}");
    // Sync: unknown robot, index past the end, and a cycle.
    let two = "robots:\n  a:\n    robot: kr5_arc\n    start: home\n    moves: [{dwell: 1}, {dwell: 1}]\n  b:\n    robot: kr5_arc\n    start: home\n    moves: [{dwell: 1}]\n";
    let e = errors(&format!("{two}sync:\n  - {{after: c.0, before: b.0}}\n"));
    assert!(e.contains("sync[0].after: no robot `c`"), "{e}");
    let e = errors(&format!("{two}sync:\n  - {{after: a.2, before: b.0}}\n"));
    assert!(
        e.contains("robot `a` has no entry `2`") && e.contains("0 to 1"),
        "{e}"
    );
    let e = errors(&format!(
        "{two}sync:\n  - {{after: a.1, before: b.0}}\n  - {{after: b.0, before: a.0}}\n"
    ));
    assert!(e.contains("form a cycle: a.0 -> a.1 -> b.0 -> a.0"), "{e}");
    // Several errors at once, in one report.
    let e = errors(&format!(
        "cycle_tim: 3\n{base}      - to: home\n        payload_mass: -2\n"
    ));
    assert!(
        e.contains("unknown field `cycle_tim`") && e.contains("payload_mass"),
        "{e}"
    );
    assert!(e.contains("2 errors"), "{e}");
    // Syntax errors and hostile documents.
    let e = errors("robots: [\n");
    assert!(e.contains("bad.yaml"), "{e}");
    let mut bomb = String::from("a: &a [x, x, x, x, x, x, x, x, x, x]\n");
    for (prev, cur) in ["a", "b", "c", "d", "e", "f", "g"]
        .iter()
        .zip(["b", "c", "d", "e", "f", "g", "h"])
    {
        bomb.push_str(&format!(
            "{cur}: &{cur} [{}]\n",
            vec![format!("*{prev}"); 10].join(", ")
        ));
    }
    let start = std::time::Instant::now();
    let e = errors(&bomb);
    assert!(e.contains("limits"), "{e}");
    // Bounded work, not a hang (generous: debug build on a loaded machine).
    assert!(start.elapsed().as_secs() < 10, "{e}");
}

#[test]
fn payload_and_pose_bookkeeping_wraps_around_the_cycle() {
    let p = program(&OUT_AND_BACK.replace("CYCLE", "10"));
    let r = &p.robots[0];
    // Entry 0 carries what the last move of the previous cycle left: 0 kg.
    assert_eq!(r.payload_during(0), Some(0.0));
    assert_eq!(r.payload_during(1), Some(2.0));
    assert_eq!(r.payload_after(1), Some(0.0));
    assert_eq!(r.pose_before(0), r.start.as_slice());
    assert_eq!(r.pose_before(2), r.start.as_slice());
}

#[test]
fn an_optimised_acceleration_fraction_spends_no_more_than_the_fixed_one() {
    let fixed = program(CELL);
    let free = program(&CELL.replace(
        "        payload_mass: 0\n      - to: home",
        "        payload_mass: 0\n        accel_fraction: optimize\n      - to: home",
    ));
    assert!(
        matches!(&free.robots[0].entries[2], robot_energy::program::Entry::Move(m) if m.optimize_accel)
    );
    let run = |p: &Program| {
        let h = models(p);
        let ms: Vec<&(dyn RobotDynamics + Sync)> = h.iter().map(|m| m.get()).collect();
        let mut cell = Cell::new(p, &ms).unwrap();
        let mut opt = Optimizer::new(&mut cell).unwrap();
        opt.optimize(7.0).unwrap()
    };
    let (a, b) = (run(&fixed), run(&free));
    let f = b.report.moves[2].accel_fraction.unwrap();
    assert!(f > 0.0 && f <= 0.5);
    assert!(
        b.report.energy_j <= a.report.energy_j + 1e-6 * a.report.energy_j.abs(),
        "optimised fraction {} J, fixed {} J",
        b.report.energy_j,
        a.report.energy_j
    );
}
