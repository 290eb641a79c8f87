//! `robot-energy inspect` end to end: the real binary on good and bad descriptions.
//!
//! Set `UPDATE_EXPECT=1` to rewrite `tests/cli/inspect_two_link.expected` (then review it).

mod common;

use common::cli::{run, text};
use std::path::Path;

#[test]
fn a_good_file_prints_its_model() {
    let out = run(&["inspect", "robot-spec/tests/robots/two_link.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out.stderr.is_empty());
    let stdout = text(&out.stdout);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cli/inspect_two_link.expected");
    if std::env::var_os("UPDATE_EXPECT").is_some_and(|v| v == "1") {
        std::fs::write(&golden, &stdout).unwrap();
    }
    assert_eq!(stdout, std::fs::read_to_string(&golden).unwrap());
    // The numbers a reader checks first, independent of the golden file.
    for line in [
        "robot two_link (file: robot-spec/tests/robots/two_link.yaml)",
        "  1 | shoulder |   0.5 |           0 |     0 |            0",
        "  2 | elbow    |       1.5 | [-0.2, 0, 0]  | [0.001, 0.0205, 0.0205] | [0, 0, 0]",
        "  1 | shoulder |        -170 |         170 |              3 |                20",
        "  reach | [0.785398, -0.523599] | [45, -30]",
        "total mass: 4 kg (links 3.5 kg + payload 0.5 kg)",
    ] {
        assert!(
            stdout.lines().any(|l| l == line),
            "missing line {line:?} in\n{stdout}"
        );
    }
}

#[test]
fn a_bad_file_prints_every_error_and_exits_2() {
    let out = run(&["inspect", "robot-spec/tests/bad_robots/many_errors.yaml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error: joints[0].qd_max: must be positive, found -3"),
        "{stderr}"
    );
    assert!(
        stderr.contains(" --> robot-spec/tests/bad_robots/many_errors.yaml:2:7"),
        "{stderr}"
    );
    assert!(
        stderr.ends_with("error: 11 errors in `robot-spec/tests/bad_robots/many_errors.yaml`\n"),
        "{stderr}"
    );
}

#[test]
fn every_bad_corpus_file_gives_its_library_error_through_the_cli() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robot-spec/tests/bad_robots");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let arg = format!("robot-spec/tests/bad_robots/{stem}.yaml");
        let out = run(&["inspect", &arg]);
        assert_eq!(out.status.code(), Some(2), "{stem}");
        let expected = std::fs::read_to_string(path.with_extension("expected"))
            .unwrap()
            .replace("tests/bad_robots/", "robot-spec/tests/bad_robots/");
        assert_eq!(text(&out.stderr), expected, "{stem}");
        n += 1;
    }
    assert!(n >= 20);
}

#[test]
fn a_shipped_robot_is_found_by_name() {
    let out = run(&["inspect", "planar2"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.starts_with("robot planar2 (shipped: generated/robots/planar2.yaml)\n  2 joints"),
        "{stdout}"
    );
}

#[test]
fn an_unknown_name_suggests_a_shipped_robot() {
    let out = run(&["inspect", "planar"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with("error: unknown robot `planar`: not a shipped robot and no such file\n"),
        "{stderr}"
    );
    assert!(stderr.contains("did you mean `planar2`?"), "{stderr}");
}

#[test]
fn a_missing_file_is_named() {
    let out = run(&["inspect", "no/such/robot.yaml"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with("error: cannot read `no/such/robot.yaml`: "),
        "{stderr}"
    );
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(run(&["inspect"]).status.code(), Some(2));
    assert_eq!(run(&["no-such-command"]).status.code(), Some(2));
    assert_eq!(run(&["--help"]).status.code(), Some(0));
}
