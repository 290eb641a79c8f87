//! The output side of the command line (issue 14, points 3 and 4): files are replaced whole
//! or not at all, inputs are never overwritten, replaced files are named, a write failing
//! midway leaves the earlier run's files intact; every count and size is capped with an error
//! naming the cap; inputs that are not regular files are refused without being opened.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::cli::{run, text_lossy as text};

fn words(s: &str) -> Vec<&str> {
    s.split_whitespace().collect()
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("robot-energy-outputs-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn listing(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn contents(d: &Path) -> Vec<(String, Vec<u8>)> {
    listing(d)
        .into_iter()
        .map(|n| {
            let b = std::fs::read(d.join(&n)).unwrap();
            (n, b)
        })
        .collect()
}

// `ops --dump` writes the generated source, so it needs the binary built with the code
// generator (`--features codegen`; .ci/run runs this test so).
#[test]
#[cfg_attr(
    not(feature = "codegen"),
    ignore = "needs the codegen feature: cargo test --features codegen --test cli_outputs"
)]
fn dump_never_overwrites_its_input_and_names_a_replaced_file() {
    let d = scratch("dump");
    let arm = d.join("arm.yaml");
    std::fs::copy("robot-spec/tests/robots/two_link.yaml", &arm).unwrap();
    let before = std::fs::read(&arm).unwrap();
    let a = arm.to_str().unwrap();
    let out = run(&["ops", a, "--dump", a]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("refusing to write"),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(std::fs::read(&arm).unwrap(), before);
    // The same file by another name.
    let other = format!("{}/./arm.yaml", d.display());
    assert_eq!(run(&["ops", a, "--dump", &other]).status.code(), Some(2));
    assert_eq!(std::fs::read(&arm).unwrap(), before);
    // A new file, then the same again: the second run says it replaced it.
    let rs = d.join("arm.rs");
    let out = run(&["ops", a, "--dump", rs.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        !text(&out.stderr).contains("replaced"),
        "{}",
        text(&out.stderr)
    );
    let out = run(&["ops", a, "--dump", rs.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(text(&out.stderr).contains(&format!("replaced 1 existing file(s): {}", rs.display())));
    assert_eq!(listing(&d), ["arm.rs", "arm.yaml"]);
    std::fs::remove_dir_all(&d).unwrap();
}

#[cfg(not(feature = "codegen"))]
#[test]
fn dump_without_the_code_generator_is_refused_with_the_way_to_get_it() {
    let d = scratch("nodump");
    let rs = d.join("arm.rs");
    let out = run(&["ops", "planar2", "--dump", rs.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("--features codegen"),
        "{}",
        text(&out.stderr)
    );
    assert!(!rs.exists());
    std::fs::remove_dir_all(&d).unwrap();
}

const SWEEP: &str = "sweep planar2 --from 0,0 --to 1,1 --durations 1,1.5,2";

#[test]
fn two_runs_into_one_directory_replace_whole_files() {
    let d = scratch("twice");
    let o = d.to_str().unwrap();
    let mut args = words(SWEEP);
    args.extend(["--out", o]);
    let first = run(&args);
    assert!(first.status.success(), "{}", text(&first.stderr));
    assert!(!text(&first.stderr).contains("replaced"));
    let files = listing(&d);
    assert!(
        files.contains(&"sweep.csv".to_string()) && files.len() > 3,
        "{files:?}"
    );
    let second = run(&args);
    assert!(second.status.success());
    let note = text(&second.stderr);
    assert!(
        note.contains(&format!("replaced {} existing file(s)", files.len())),
        "{note}"
    );
    assert!(note.contains("sweep.csv"), "{note}");
    // No temporary file is left, and the result is the same.
    assert_eq!(listing(&d), files);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Runs `args` under a file-size limit of `kib` KiB with SIGXFSZ ignored, so a write past
/// the limit fails with EFBIG (as on a full disk) instead of killing the process.
#[cfg(unix)]
fn run_limited(args: &[&str], kib: u32) -> std::process::Output {
    let exe = env!("CARGO_BIN_EXE_robot-energy");
    let script = format!("trap '' XFSZ; ulimit -f {kib}; exec \"$0\" \"$@\"");
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(exe)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sh runs")
}

#[cfg(unix)]
#[test]
fn a_write_failing_midway_keeps_the_earlier_run() {
    let d = scratch("xfsz");
    let o = d.to_str().unwrap();
    let mut args = words(SWEEP);
    args.extend(["--out", o]);
    assert!(run(&args).status.success());
    let before = contents(&d);
    // A different study, so a file that changed would show.
    let mut other = words("sweep planar2 --from 0,0 --to 1,0.5 --durations 1,1.5,2");
    other.extend(["--out", o]);
    // ulimit counts 512-byte blocks in some shells and KiB in others; 40 is below every PNG.
    let out = run_limited(&other, 40);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write") && err.contains("no file in"),
        "{err}"
    );
    assert_eq!(contents(&d), before, "the earlier run's files changed");
    std::fs::remove_dir_all(&d).unwrap();
}

#[cfg(unix)]
#[test]
fn a_read_only_directory_is_a_clear_error() {
    use std::os::unix::fs::PermissionsExt as _;
    let d = scratch("ro");
    let ro = d.join("ro");
    std::fs::create_dir_all(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    // Root writes anywhere: the check only means something for other users.
    let probe = ro.join("probe");
    if std::fs::write(&probe, b"x").is_ok() {
        let _ = std::fs::remove_file(&probe);
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
        std::fs::remove_dir_all(&d).unwrap();
        return;
    }
    let mut args = words(SWEEP);
    args.extend(["--out", ro.to_str().unwrap()]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("cannot write"),
        "{}",
        text(&out.stderr)
    );
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir_all(&d).unwrap();
}

fn refused(args: &[&str], want: &[&str]) {
    let out = run(args);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for w in want {
        assert!(err.contains(w), "{args:?}: expected `{w}` in\n{err}");
    }
}

#[test]
fn counts_are_capped_with_the_option_to_raise_them() {
    let many: Vec<String> = (0..10_001)
        .map(|k| format!("{}", 1.0 + k as f64 * 1e-4))
        .collect();
    let many = many.join(",");
    refused(
        &[
            "sweep",
            "planar2",
            "--from",
            "0,0",
            "--to",
            "1,1",
            "--durations",
            &many,
        ],
        &["cap of 10000", "--max-points"],
    );
    refused(
        &words("simulate kr5_arc --duration 1e4"),
        &["cap of", "--max-steps"],
    );
    refused(
        &words("simulate planar2 --from 0,0 --to 1,1 --duration 1 --step 1e-9"),
        &["cap of", "--max-steps"],
    );
    refused(
        &words(
            "simulate planar2 --from 0,0 --to 1,1 --duration 1 --step 1e-7 --decimate 1 \
             --max-steps 20000000",
        ),
        &["trace samples", "--decimate"],
    );
}

#[cfg(unix)]
#[test]
fn inputs_that_are_not_regular_files_are_refused() {
    refused(
        &words("mass-properties /dev/zero --density 1000"),
        &["/dev/zero", "character device"],
    );
    refused(&words("inspect /dev/zero"), &["character device"]);
    let d = scratch("fifo");
    let fifo = d.join("arm.yaml");
    let ok = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        refused(&["inspect", fifo.to_str().unwrap()], &["FIFO"]);
        refused(
            &[
                "mass-properties",
                fifo.to_str().unwrap(),
                "--density",
                "1000",
            ],
            &["FIFO"],
        );
    }
    refused(&["inspect", d.to_str().unwrap()], &["directory"]);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A closed box in millimetres, 200 x 100 x 50 mm, as ASCII STL.
fn box_stl(sx: f64, sy: f64, sz: f64) -> String {
    let v = |i: usize| {
        [
            if i & 1 != 0 { sx } else { 0.0 },
            if i & 2 != 0 { sy } else { 0.0 },
            if i & 4 != 0 { sz } else { 0.0 },
        ]
    };
    // Outward-oriented faces of the unit cube's corner indices.
    let tris = [
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    let mut s = String::from("solid box\n");
    for t in tris {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for i in t {
            let p = v(i);
            s.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s.push_str("endsolid box\n");
    s
}

#[test]
fn a_millimetre_mesh_without_scale_gets_a_warning() {
    let d = scratch("mm");
    let f = d.join("link.stl");
    std::fs::write(&f, box_stl(200.0, 100.0, 50.0)).unwrap();
    let p = f.to_str().unwrap();
    let out = run(&["mass-properties", p, "--density", "2700"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("warning") && err.contains("--scale 0.001"),
        "{err}"
    );
    let out = run(&[
        "mass-properties",
        p,
        "--density",
        "2700",
        "--scale",
        "0.001",
    ]);
    assert!(out.status.success());
    assert!(
        !text(&out.stderr).contains("warning"),
        "{}",
        text(&out.stderr)
    );
    // Over the size cap.
    refused(
        &[
            "mass-properties",
            p,
            "--density",
            "2700",
            "--max-size",
            "0.0001",
        ],
        &["cap of", "--max-size"],
    );
    std::fs::remove_dir_all(&d).unwrap();
}

const SMALL_PROGRAM: &str = "cycle_time: 4
robots:
  arm:
    robot: planar2
    start: [0, 0]
    moves:
      - to: [1, 0.5]
      - dwell: 0.2
      - to: [0, 0]
";

#[cfg(unix)]
#[test]
fn program_plots_are_staged_like_every_other_output() {
    let d = scratch("program");
    let file = d.join("cell.yaml");
    std::fs::write(&file, SMALL_PROGRAM).unwrap();
    let out_dir = d.join("out");
    let (f, o) = (file.to_str().unwrap(), out_dir.to_str().unwrap());
    let first = run(&["program", f, "--pareto-points", "3", "--out", o]);
    assert!(first.status.success(), "{}", text(&first.stderr));
    let files = listing(&out_dir);
    assert_eq!(
        files,
        ["gantt.png", "gantt.svg", "pareto.png", "pareto.svg"],
        "{files:?}"
    );
    let before = contents(&out_dir);
    // A write failing midway leaves the first run's plots as they were, and no temporary file.
    let failed = run_limited(&["program", f, "--pareto-points", "3", "--out", o], 40);
    assert_eq!(failed.status.code(), Some(1), "{}", text(&failed.stderr));
    assert_eq!(
        contents(&out_dir),
        before,
        "the earlier run's plots changed"
    );
    // The program file itself is never an output target.
    let onto = run(&[
        "program",
        f,
        "--pareto-points",
        "3",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(onto.status.success(), "{}", text(&onto.stderr));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), SMALL_PROGRAM);
    let second = run(&["program", f, "--pareto-points", "3", "--out", o]);
    assert!(
        text(&second.stderr).contains("replaced 4 existing file(s)"),
        "{}",
        text(&second.stderr)
    );
    std::fs::remove_dir_all(&d).unwrap();
}
