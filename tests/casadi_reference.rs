//! The Rust models against the independent CasADi derivation.
//!
//! `tools/casadi/reference.py` derives each robot's dynamics in CasADi from the YAML alone (or
//! from a URDF, read by its own parser: `tests/fixtures/<stem>_urdf.casadi.json`) and stores
//! values at 200 seeded states, and energies of reference motions, in
//! `tests/fixtures/<robot>.casadi.json`. Here the numeric reference model, the generated models
//! and the energy evaluator must reproduce them.
//!
//! Tolerances: two correct derivations in double precision differ by rounding only, about
//! 1e-15 of a matrix's norm (the fixtures' own check below holds to 1e-13); 1e-10 leaves room
//! for a few thousand operations' worth of rounding and still catches any wrong term.

use std::collections::BTreeMap;
use std::path::PathBuf;

use robot_core::{Inertia, Payload, RobotDynamics};
use serde::Deserialize;

/// Matrices and vectors: relative to the Frobenius norm of the CasADi value.
const RTOL: f64 = 1e-10;

#[derive(Deserialize)]
struct Fixture {
    robot: String,
    source: String,
    source_fnv1a64: String,
    dof: usize,
    payload: PayloadJson,
    motions: Motions,
    states: Vec<State>,
}

#[derive(Deserialize)]
struct PayloadJson {
    mass: f64,
    com: [f64; 3],
    inertia: InertiaJson,
}

#[derive(Deserialize)]
struct InertiaJson {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    B: Vec<Vec<f64>>,
    C: Vec<Vec<f64>>,
    g: Vec<f64>,
    tau: Vec<f64>,
    fk: [[f64; 4]; 4],
    tcp_position: [f64; 3],
    tcp_velocity: [f64; 3],
}

#[derive(Deserialize)]
struct Motions {
    q_start: Vec<f64>,
    q_goal: Vec<f64>,
    regen_eta: f64,
    runs: Vec<Run>,
}

#[derive(Deserialize)]
struct Run {
    duration: f64,
    accel_fraction: f64,
    energy: Energies,
    parts: Parts,
    auxiliary_energy: f64,
    dc_links: BTreeMap<String, DcLinkRun>,
}

#[derive(Deserialize)]
struct Energies {
    net: f64,
    no_regen: f64,
    regen_efficiency: f64,
}

#[derive(Deserialize)]
struct Parts {
    copper: f64,
    friction: f64,
    mechanical: f64,
    gear_loss: f64,
    rotor: f64,
    braking: f64,
    joint_friction: f64,
    inverter: f64,
}

/// The energies of one DC-link topology (`shared`, `per_drive`) under each policy.
#[derive(Deserialize)]
struct DcLinkRun {
    energy: Energies,
    braking: f64,
    chopper: Energies,
    supply: Energies,
}

impl Fixture {
    fn payload(&self) -> Payload {
        let i = &self.payload.inertia;
        Payload {
            mass: self.payload.mass,
            com: self.payload.com,
            inertia: Inertia {
                xx: i.xx,
                yy: i.yy,
                zz: i.zz,
                xy: i.xy,
                xz: i.xz,
                yz: i.yz,
            },
        }
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fixtures() -> Vec<Fixture> {
    let dir = root().join("tests/fixtures");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".casadi.json"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "no *.casadi.json in {}", dir.display());
    paths
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            let fx: Fixture = serde_json::from_str(&text)
                .unwrap_or_else(|e| panic!("{}: not a CasADi fixture: {e}", p.display()));
            assert!(fx.states.len() >= 200, "{}: too few states", p.display());
            fx
        })
        .collect()
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Mismatches found so far, and the worst relative error per quantity (printed, so the margin
/// to the tolerance is visible with `--nocapture`).
#[derive(Default)]
struct Check {
    failures: Vec<String>,
    worst: BTreeMap<&'static str, f64>,
}

impl Check {
    /// Records a mismatch when `||got - want|| > rtol ||want||`. A quantity that is exactly
    /// zero in CasADi (e.g. gravity of an arm moving in a horizontal plane) must come out below
    /// 1e-14 in absolute terms: rounding noise of unit-size terms, no physics.
    fn close(
        &mut self,
        what: &'static str,
        at: &dyn Fn() -> String,
        got: &[f64],
        want: &[f64],
        rtol: f64,
    ) {
        let diff: Vec<f64> = got.iter().zip(want).map(|(a, b)| a - b).collect();
        let (err, scale) = (norm(&diff), norm(want));
        let rel = if scale > 0.0 { err / scale } else { err };
        let ok = got.len() == want.len()
            && if scale > 0.0 {
                rel <= rtol
            } else {
                err <= 1e-14
            };
        let worst = self.worst.entry(what).or_insert(0.0);
        *worst = worst.max(rel);
        if !ok {
            self.failures.push(format!(
                "{} {what}: relative error {rel:.3e} > {rtol:e} (|diff| {err:.3e}, |casadi| {scale:.3e})\n    got    {got:?}\n    casadi {want:?}",
                at()
            ));
        }
    }

    /// Panics with the first mismatches, or prints the worst errors.
    fn finish(self, label: &str, checked: usize) {
        assert!(checked > 0, "{label}: nothing was checked");
        if !self.failures.is_empty() {
            let shown: Vec<&str> = self.failures.iter().take(12).map(|s| s.as_str()).collect();
            panic!(
                "{label}: {} CasADi reference values not reproduced:\n{}",
                self.failures.len(),
                shown.join("\n")
            );
        }
        println!(
            "{label}: {checked} checked, worst relative errors {:?}",
            self.worst
        );
    }
}

/// Every fixture quantity of every state, from `model` with the fixture's payload.
fn compare_model(label: &str, model: &dyn RobotDynamics, fx: &Fixture, check: &mut Check) {
    let n = fx.dof;
    assert_eq!(model.dof(), n, "{label}: joint count");
    let payload = fx.payload();
    let (mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n]);
    let (mut g, mut tau) = (vec![0.0; n], vec![0.0; n]);
    let mut t = [[0.0; 4]; 4];
    let mut v = [0.0; 3];
    let tcp = model.tcp();
    for (k, s) in fx.states.iter().enumerate() {
        let at = || format!("{label} state {k} (q = {:?}, qd = {:?})", s.q, s.qd);
        model.mass_matrix(&s.q, &payload, &mut b).unwrap();
        model
            .coriolis_matrix(&s.q, &s.qd, &payload, &mut c)
            .unwrap();
        model.gravity(&s.q, &payload, &mut g).unwrap();
        model
            .inverse_dynamics(&s.q, &s.qd, &s.qdd, &payload, &mut tau)
            .unwrap();
        model.forward_kinematics(&s.q, &mut t).unwrap();
        model.tcp_velocity(&s.q, &s.qd, &mut v).unwrap();
        let p: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|j| t[r][j] * tcp[j]).sum::<f64>() + t[r][3])
            .collect();
        check.close("B", &at, &b, &flat(&s.B), RTOL);
        check.close("C", &at, &c, &flat(&s.C), RTOL);
        check.close("g", &at, &g, &s.g, RTOL);
        check.close("tau", &at, &tau, &s.tau, RTOL);
        check.close("T_0n", &at, t.as_flattened(), s.fk.as_flattened(), RTOL);
        check.close("tcp position", &at, &p, &s.tcp_position, RTOL);
        check.close("tcp velocity", &at, &v, &s.tcp_velocity, RTOL);
    }
}

#[test]
fn every_shipped_robot_has_a_fixture() {
    let sources: Vec<String> = fixtures().into_iter().map(|f| f.source).collect();
    let dir = root().join("generated/robots");
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut shipped = 0;
    for e in entries {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "yaml") {
            let rel = format!(
                "generated/robots/{}",
                path.file_name().unwrap().to_string_lossy()
            );
            shipped += 1;
            assert!(
                sources.contains(&rel),
                "{rel} has no CasADi fixture: run `python3 tools/casadi/reference.py --out tests/fixtures`"
            );
        }
    }
    assert!(shipped > 0, "no robot YAML in {}", dir.display());
}

/// 64-bit FNV-1a, as `reference.py` hashes the YAML it read.
fn fnv1a64(data: &[u8]) -> String {
    let h = data.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{h:016x}")
}

/// A robot YAML edited after its fixture was derived shows up here with a clear message,
/// instead of as a model mismatch below.
#[test]
fn fixtures_are_current() {
    for fx in fixtures() {
        let path = root().join(&fx.source);
        let text = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(
            fnv1a64(&text),
            fx.source_fnv1a64,
            "{} changed since tests/fixtures/{}.casadi.json was derived from it: run \
             `python3 tools/casadi/reference.py --out tests/fixtures` and commit the fixture",
            fx.source,
            fx.robot
        );
    }
}

/// The fixtures themselves: tau = B qdd + C qd + g, B symmetric, and the energy parts add up,
/// so a corrupted or hand-edited file fails here rather than as a model mismatch.
#[test]
fn fixtures_are_consistent() {
    let mut check = Check::default();
    let mut checked = 0;
    for fx in fixtures() {
        let n = fx.dof;
        for (k, s) in fx.states.iter().enumerate() {
            let at = || format!("{} state {k}", fx.robot);
            let sum: Vec<f64> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| s.B[i][j] * s.qdd[j] + s.C[i][j] * s.qd[j])
                        .sum::<f64>()
                        + s.g[i]
                })
                .collect();
            check.close("B qdd + C qd + g = tau", &at, &sum, &s.tau, 1e-13);
            let bt: Vec<f64> = (0..n * n).map(|ij| s.B[ij % n][ij / n]).collect();
            check.close("B^T = B", &at, &bt, &flat(&s.B), 1e-13);
            checked += 1;
        }
        for r in &fx.motions.runs {
            let at = || format!("{} T = {} s", fx.robot, r.duration);
            let p = &r.parts;
            let bus = p.copper
                + p.friction
                + p.mechanical
                + p.gear_loss
                + p.rotor
                + p.joint_friction
                + p.inverter;
            assert_eq!(r.dc_links.len(), 2, "{}: both DC-link topologies", at());
            for (topology, d) in &r.dc_links {
                for (label, e, chopper, supply) in [
                    ("net", d.energy.net, d.chopper.net, d.supply.net),
                    (
                        "no_regen",
                        d.energy.no_regen,
                        d.chopper.no_regen,
                        d.supply.no_regen,
                    ),
                    (
                        "regen_efficiency",
                        d.energy.regen_efficiency,
                        d.chopper.regen_efficiency,
                        d.supply.regen_efficiency,
                    ),
                ] {
                    let at = || format!("{} T = {} s, {topology}, {label}", fx.robot, r.duration);
                    check.close(
                        "bus parts + chopper + supply sum to the energy",
                        &at,
                        &[bus + chopper + supply],
                        &[e],
                        1e-13,
                    );
                    assert!(chopper >= -1e-12 * e.abs() && supply >= -1e-12 * e.abs());
                }
                assert!(d.chopper.net.abs() <= 1e-12 * d.energy.net.abs());
                assert!(d.braking >= 0.0);
                let e = &d.energy;
                assert!(
                    e.no_regen >= e.regen_efficiency && e.regen_efficiency >= e.net,
                    "{}: policies out of order",
                    at()
                );
            }
        }
    }
    check.finish("fixtures", checked);
}

/// The robot a fixture was derived from, parsed and validated by `robot_spec::load`.
fn load(fx: &Fixture) -> robot_spec::Robot {
    let path = root().join(&fx.source);
    robot_spec::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn numeric_model_matches_casadi() {
    let mut check = Check::default();
    let mut checked = 0;
    for fx in fixtures() {
        let model = robot_spec::numeric::NumericModel::new(load(&fx));
        assert_eq!(
            model.default_payload(),
            fx.payload(),
            "{}: payload read differently from the YAML",
            fx.robot
        );
        compare_model(&format!("numeric {}", fx.robot), &model, &fx, &mut check);
        checked += fx.states.len();
    }
    check.finish("numeric model", checked);
}

#[test]
fn generated_models_match_casadi() {
    let mut check = Check::default();
    let mut checked = 0;
    for fx in fixtures() {
        // Test-only robots (tests/fixtures/robots/) and the URDF arms are generated below,
        // not shipped as YAML.
        if !fx.source.starts_with("generated/robots/") || fx.source.ends_with(".urdf") {
            continue;
        }
        let shipped = robot_generated::find(&fx.robot).unwrap_or_else(|| {
            panic!(
                "{} is in generated/robots but not in robot_generated::ROBOTS",
                fx.robot
            )
        });
        assert_eq!(
            shipped.model.default_payload(),
            fx.payload(),
            "{}: generated default payload differs from the YAML's",
            fx.robot
        );
        compare_model(
            &format!("generated {}", fx.robot),
            shipped.model,
            &fx,
            &mut check,
        );
        checked += fx.states.len();
    }
    check.finish("generated models", checked);
}

// The test robot exercises what the shipped ones may not: modified DH with offsets, `deg(..)`
// angles, products of inertia, a payload, off-axis gravity.
dh_macro::robot!("tests/fixtures/robots/probe3.yaml");

#[test]
fn generated_test_robot_matches_casadi() {
    let fx = fixtures()
        .into_iter()
        .find(|f| f.robot == "probe3")
        .expect("tests/fixtures/probe3.casadi.json");
    let mut check = Check::default();
    assert_eq!(Probe3.default_payload(), fx.payload());
    compare_model("generated probe3", &Probe3, &fx, &mut check);
    check.finish("generated probe3", fx.states.len());
}

// URDF arms, derived by the reference from the URDF file itself: the shipped UR5 (revolute
// joints about y and z, the rpy of its joint origins) and a made-up arm with prismatic
// joints (one on a skewed axis) and a skewed revolute axis.
dh_macro::robot!("generated/robots/urdf/ur5.urdf");
dh_macro::robot!("tests/fixtures/urdf/prismatic_arm.urdf");

#[test]
fn generated_urdf_robots_match_casadi() {
    let mut check = Check::default();
    let mut checked = 0;
    for (source, model) in [
        ("generated/robots/urdf/ur5.urdf", &Ur5 as &dyn RobotDynamics),
        ("tests/fixtures/urdf/prismatic_arm.urdf", &PrismaticArm),
    ] {
        let fx = fixtures()
            .into_iter()
            .find(|f| f.source == source)
            .unwrap_or_else(|| panic!("no CasADi fixture derived from {source}"));
        compare_model(&format!("generated {source}"), model, &fx, &mut check);
        checked += fx.states.len();
    }
    check.finish("generated URDF robots", checked);
}

/// Energies: the reference integrates each smooth piece between kinks with composite
/// Gauss-Legendre to about 1e-15 (its stored `rel_error_estimate`); the runtime is asked for
/// 1e-10 of `int sum_i |P_i| dt`, which for these motions is at most about 60 times the
/// smallest stored energy (the KR 5 arc's net energy at 2 s). So 1e-8 relative bounds both
/// quadratures with margin, and is a hundred times stricter than the 1e-6 the issue allows.
const ENERGY_RTOL: f64 = 1e-8;

#[test]
fn energies_match_casadi() {
    use robot_energy::energy::{EnergyOptions, Regen, energy};
    use robot_energy::trajectory::{Profile, Trajectory};
    let mut check = Check::default();
    let mut checked = 0;
    for fx in fixtures() {
        let model = robot_spec::numeric::NumericModel::new(load(&fx));
        let limits: Vec<_> = (0..fx.dof)
            .map(|i| model.joint_limits(i).unwrap())
            .collect();
        let m = &fx.motions;
        for run in &m.runs {
            let traj = Trajectory::ptp(
                &m.q_start,
                &m.q_goal,
                run.duration,
                Profile::trapezoid(run.accel_fraction),
                &limits,
            )
            .unwrap_or_else(|e| panic!("{}: T = {}: {e}", fx.robot, run.duration));
            let e = &run.energy;
            let p = &run.parts;
            for (regen, want) in [
                (Regen::Net, e.net),
                (Regen::None, e.no_regen),
                (Regen::Efficiency(m.regen_eta), e.regen_efficiency),
            ] {
                let at = || format!("{} T = {} s, {}", fx.robot, run.duration, regen.label());
                let opts = EnergyOptions {
                    regen,
                    payload: Some(fx.payload()),
                    rtol: 1e-10,
                    ..EnergyOptions::default()
                };
                let r =
                    energy(&model, &traj, &opts).unwrap_or_else(|err| panic!("{}: {err}", at()));
                check.close("energy", &at, &[r.energy_j], &[want], ENERGY_RTOL);
                // The parts as one vector: a part that vanishes physically (the rotors' energy
                // over a rest-to-rest motion) is compared on the scale of the others.
                check.close(
                    "parts [copper, friction + gear, gear, mechanical, rotor]",
                    &at,
                    &[
                        r.copper_j,
                        r.friction_j,
                        r.gear_j,
                        r.mechanical_j,
                        r.rotor_j,
                    ],
                    &[
                        p.copper,
                        p.friction + p.gear_loss,
                        p.gear_loss,
                        p.mechanical,
                        p.rotor,
                    ],
                    ENERGY_RTOL,
                );
                check.close(
                    "regenerated",
                    &at,
                    &[r.regenerated_j],
                    &[p.braking],
                    ENERGY_RTOL,
                );
                check.close(
                    "auxiliary",
                    &at,
                    &[r.auxiliary_j],
                    &[run.auxiliary_energy],
                    1e-12,
                );
                checked += 1;
                // Both DC-link topologies, with the brake-chopper and supply losses.
                for (topology, link) in [
                    ("shared", robot_core::DcLink::Shared),
                    ("per_drive", robot_core::DcLink::PerDrive),
                ] {
                    let d = &run.dc_links[topology];
                    let pick = |e: &Energies| match regen {
                        Regen::Net => e.net,
                        Regen::None => e.no_regen,
                        _ => e.regen_efficiency,
                    };
                    let opts = EnergyOptions {
                        dc_link: Some(link),
                        ..opts
                    };
                    let r = energy(&model, &traj, &opts)
                        .unwrap_or_else(|err| panic!("{} {topology}: {err}", at()));
                    let at = || format!("{} {topology}", at());
                    check.close(
                        "energy [energy, chopper, supply, regenerated, joint friction, inverter] \
                         per DC link",
                        &at,
                        &[
                            r.energy_j,
                            r.chopper_j,
                            r.supply_j,
                            r.regenerated_j,
                            r.joint_friction_j,
                            r.inverter_j,
                        ],
                        &[
                            pick(&d.energy),
                            pick(&d.chopper),
                            pick(&d.supply),
                            d.braking,
                            p.joint_friction,
                            p.inverter,
                        ],
                        ENERGY_RTOL,
                    );
                    checked += 1;
                }
            }
        }
    }
    check.finish("energy evaluator", checked);
}
