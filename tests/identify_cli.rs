//! `robot-energy identify` and `excite` end to end on the shipped synthetic log
//! (tests/fixtures/recorded/panda_excite.csv, made from panda_drives_true.yaml), and the
//! located errors for bad logs.

mod common;
#[path = "common/ident_ur5.rs"]
mod ident_ur5;

use common::cli;

const NOMINAL: &str = "tests/fixtures/recorded/panda_drives.yaml";
const LOG: &str = "tests/fixtures/recorded/panda_excite.csv";

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("identify_cli_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn identify_writes_a_calibrated_file_that_energy_reads() {
    let dir = scratch("e2e");
    let out = dir.join("calibrated.yaml");
    let o = cli::run(&[
        "identify",
        NOMINAL,
        LOG,
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let doc = cli::json_ok(&o);
    let params = doc["parameters"].as_array().unwrap();
    assert!(
        params
            .iter()
            .any(|p| p["kind"] == "base_inertial" && p["identified"] == true)
    );
    for p in params {
        assert!(p["std"].as_f64().unwrap().is_finite(), "{p}");
    }
    assert!(doc["rigid"]["condition_number"].as_f64().unwrap() >= 1.0);
    let log = &doc["logs"][0];
    let before = log["nominal"]["torque_rmse_nm"].as_f64().unwrap();
    let after = log["calibrated"]["torque_rmse_nm"].as_f64().unwrap();
    assert!(after < before, "{after} vs {before}");
    let pb = log["nominal"]["power_rmse_w"].as_f64().unwrap();
    let pa = log["calibrated"]["power_rmse_w"].as_f64().unwrap();
    assert!(pa < pb, "{pa} vs {pb}");
    // The file loads like any other and says where its values came from.
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("[identified]") && text.contains("panda_excite.csv"));
    robot_spec::load(&out).unwrap();
    let e = cli::run(&[
        "energy",
        out.to_str().unwrap(),
        "--from",
        "start",
        "--to",
        "goal",
        "--duration",
        "2",
        "--json",
    ]);
    let doc = cli::json_ok(&e);
    assert!(doc["total_j"].as_f64().unwrap() > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn excite_writes_a_log_that_energy_reads() {
    let dir = scratch("excite");
    let out = dir.join("excite.csv");
    let o = cli::run(&[
        "excite",
        NOMINAL,
        "--duration",
        "4",
        "--harmonics",
        "3",
        "--iterations",
        "5",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let doc = cli::json_ok(&o);
    let c = doc["condition_number"].as_f64().unwrap();
    assert!(c.is_finite() && c <= doc["initial_condition_number"].as_f64().unwrap());
    // The drives' peaks along the motion, per joint; the file gives no drive limits.
    let drives = doc["drives"].as_array().unwrap();
    assert_eq!(drives.len(), 7);
    for d in drives {
        assert!(d["current_a"].as_f64().unwrap() > 0.0, "{d}");
        assert!(
            d["joint_speed"].as_f64().unwrap()
                <= 0.95 * d["joint_speed_max"].as_f64().unwrap() + 1e-9,
            "{d}"
        );
        assert!(d["i_max_a"].is_null(), "{d}");
    }
    let e = cli::run(&[
        "energy",
        NOMINAL,
        "--trajectory",
        out.to_str().unwrap(),
        "--json",
    ]);
    // Inside the file's speed and acceleration limits: feasible unless a drive limit binds.
    let doc = cli::json(&e);
    assert!(
        doc["total_j"].as_f64().unwrap() > 0.0,
        "{}",
        cli::text(&e.stderr)
    );
    for v in doc["violations"].as_array().into_iter().flatten() {
        let kind = v["kind"].as_str().unwrap_or("");
        assert!(!kind.contains("joint"), "a joint limit is exceeded: {v}");
    }
    // Bad options are located.
    let o = cli::run(&[
        "excite",
        NOMINAL,
        "--duration",
        "4",
        "--harmonics",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(cli::text(&o.stderr).contains("--harmonics"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_logs_are_located() {
    let dir = scratch("bad");
    let out = dir.join("cal.yaml");
    let text = std::fs::read_to_string(LOG).unwrap();
    // No measured column.
    let plain: String = text
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            let keep: Vec<&str> = cells
                .iter()
                .enumerate()
                .filter(|(i, _)| *i == 0 || i % 2 == 1)
                .map(|(_, c)| *c)
                .take(8)
                .collect();
            format!("{}\n", keep.join(","))
        })
        .collect();
    let p = dir.join("positions_only.csv");
    std::fs::write(&p, plain).unwrap();
    let o = cli::run(&[
        "identify",
        NOMINAL,
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = cli::text(&o.stderr);
    assert!(
        e.contains("positions_only.csv") && e.contains("no measured column"),
        "{e}"
    );
    // A NaN torque: file, line and column.
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut cells: Vec<String> = lines[5].split(',').map(str::to_owned).collect();
    cells[2] = "NaN".into();
    lines[5] = cells.join(",");
    let p = dir.join("nan.csv");
    std::fs::write(&p, lines.join("\n")).unwrap();
    let o = cli::run(&[
        "identify",
        NOMINAL,
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = cli::text(&o.stderr);
    assert!(e.contains("nan.csv:6") && e.contains("tau_joint1"), "{e}");
    // Too short for the differentiator: refused, with the way out.
    let p = dir.join("short.csv");
    std::fs::write(&p, text.lines().take(10).collect::<Vec<_>>().join("\n")).unwrap();
    let o = cli::run(&[
        "identify",
        NOMINAL,
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", cli::text(&o.stdout));
    assert!(
        cli::text(&o.stderr).contains("short.csv") && cli::text(&o.stderr).contains("--window")
    );
    // Short enough to be badly conditioned: identified, with a warning.
    let p = dir.join("brief.csv");
    std::fs::write(&p, text.lines().take(30).collect::<Vec<_>>().join("\n")).unwrap();
    let o = cli::run(&[
        "identify",
        NOMINAL,
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(
        cli::text(&o.stderr).contains("poorly conditioned"),
        "{}",
        cli::text(&o.stderr)
    );
    // Text output: the parameter table, the condition number, the consistency check.
    let t = cli::text(&o.stdout);
    assert!(
        t.contains("condition number")
            && t.contains("physical consistency")
            && t.contains("base m_joint"),
        "{t}"
    );
    let _ = std::fs::remove_file(&out);
    // The output is not written over an input.
    let o = cli::run(&["identify", NOMINAL, LOG, "--out", NOMINAL]);
    assert_ne!(o.status.code(), Some(0));
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The writer behind `--out`: every shipped robot (and the fixtures) read back to the same
/// description.
#[test]
fn written_descriptions_read_back_exactly() {
    use robot_energy::identify::yaml;
    let mut robots: Vec<robot_spec::Robot> = robot_generated::ROBOTS
        .iter()
        .map(|s| robot_spec::load_str(s.yaml, s.file).unwrap())
        .collect();
    robots.push(robot_spec::load(std::path::Path::new("tests/robots/all_losses.yaml")).unwrap());
    robots
        .push(robot_spec::load(std::path::Path::new("tests/fixtures/robots/probe3.yaml")).unwrap());
    for r in robots {
        let mut notes = yaml::Notes::default();
        notes.header.push("a test".into());
        notes
            .fields
            .insert("joints[0].link.mass".into(), "a note # with a hash".into());
        let text = yaml::write(&r, &notes).unwrap();
        let back = robot_spec::load_str(&text, "written.yaml")
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", r.name));
        assert_eq!(back, r, "{}", r.name);
    }
}

/// A robot whose arm comes from a URDF the project did not write (the UR5 of
/// example-robot-data, drives added in tests/fixtures/recorded/ur5_drives.yaml): the
/// calibrated arm is written as a URDF beside `--out` and the robot YAML naming it, which
/// `energy` reads; an output whose URDF would overwrite an input is refused before the work.
#[test]
fn identify_writes_a_urdf_arm_as_a_urdf_and_a_yaml() {
    let dir = scratch("urdf");
    let e = ident_ur5::excitation(3, 6.0, 10);
    let log = dir.join("ur5_excite.csv");
    std::fs::write(&log, ident_ur5::log(&e, 100.0, true, false, 5)).unwrap();
    let out = dir.join("calibrated.yaml");
    let o = cli::run(&[
        "identify",
        ident_ur5::NOMINAL,
        log.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let doc = cli::json_ok(&o);
    let urdf = dir.join("calibrated.urdf");
    assert_eq!(doc["out_urdf"], urdf.to_str().unwrap());
    let l = &doc["logs"][0];
    let (before, after) = (
        l["nominal"]["torque_rmse_nm"].as_f64().unwrap(),
        l["calibrated"]["torque_rmse_nm"].as_f64().unwrap(),
    );
    assert!(after < 0.5 * before, "{after} vs {before}");
    let yaml = std::fs::read_to_string(&out).unwrap();
    assert!(yaml.contains("urdf: \"calibrated.urdf\"") && yaml.contains("[identified]"));
    assert!(
        std::fs::read_to_string(&urdf)
            .unwrap()
            .contains("[identified]")
    );
    let r = robot_spec::load(&out).unwrap();
    assert!(r.has_joint_frames() && r.joints.iter().all(|j| j.drive.is_some()));
    let doc = cli::json_ok(&cli::run(&[
        "energy",
        out.to_str().unwrap(),
        "--from",
        "ready",
        "--to",
        "start",
        "--duration",
        "2",
        "--json",
    ]));
    assert!(doc["total_j"].as_f64().unwrap() > 0.0);
    // `--out DIR/ur5.yaml` next to the input DIR/ur5.urdf would write DIR/ur5.urdf over it.
    let input = dir.join("ur5.urdf");
    std::fs::copy("generated/robots/urdf/ur5.urdf", &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let clash = dir.join("ur5.yaml");
    let o = cli::run(&[
        "identify",
        input.to_str().unwrap(),
        log.to_str().unwrap(),
        "--out",
        clash.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", cli::text(&o.stderr));
    assert!(
        cli::text(&o.stderr).contains("is an input of this run"),
        "{}",
        cli::text(&o.stderr)
    );
    assert_eq!(std::fs::read(&input).unwrap(), before);
    assert!(!clash.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
