//! The paper's drive structure on the shipped KR 5 arc and the paper's motion (`paper_start`
//! -> `paper_goal`, 1.5 s, trapezoid): speed-controlled drives without feed-forward, sampled
//! loops with a computation delay, rectifier and DC link with capacitor and brake chopper, every
//! loss of the file. Prints the tracking error and the energy difference against the algebraic
//! evaluator, part by part (`cargo test --release --test simulate_paper_kr5 -- --nocapture`;
//! docs/simulation.md explains the numbers), and asserts only what the physics guarantees:
//! finite results, closed balances, tracking within the bound the speed loop's bandwidth gives.
//!
//! Long (the numeric model, 60 000 RK4 steps per run): ignored in debug builds, run optimised
//! by `.ci/run`.

mod common;

use common::sim::{POLICIES_AND_LINKS, link_case, paper_balances};
use robot_energy::RobotDynamics;
use robot_energy::drive::DriveConsts;
use robot_energy::energy::energy;
use robot_energy::simulate::{Command, PaperConfig, SimConfig, Structure, compare, simulate};
use robot_energy::sweep::joint_limits;
use robot_energy::trajectory::{Profile, Trajectory};
use robot_spec::numeric::NumericModel;

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_paper_kr5`"
)]
fn paper_structure_on_the_kr5_arc_paper_motion() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots/kr5_arc.yaml");
    let robot = robot_spec::load(&path).expect("kr5_arc.yaml loads");
    let a = robot.pose("paper_start").unwrap().q.clone();
    let b = robot.pose("paper_goal").unwrap().q.clone();
    let model = NumericModel::new(robot);
    let limits = joint_limits(&model);
    let t_f = 1.5;
    let tr = Trajectory::ptp(&a, &b, t_f, Profile::trapezoid(0.25), &limits).unwrap();
    let (tv, n_gear) = torque_variation(&model, &tr);
    let mut lines = Vec::new();
    for (regen, dc_link) in POLICIES_AND_LINKS {
        let case = link_case(&model, regen, dc_link);
        let alg = energy(&model, &tr, &case.opts).unwrap();
        let ff = simulate(&case.model, Command::Track(&tr), &case.config).unwrap();
        let config = SimConfig {
            structure: Structure::Paper(PaperConfig::default()),
            ..case.config
        };
        let r = simulate(&case.model, Command::Track(&tr), &config).unwrap();
        let p = r.paper.as_ref().unwrap();
        let c = compare(&r, &alg);
        let cf = compare(&ff, &alg);
        let e = r.energy;
        let d = &c.parts;
        lines.push(format!(
            "{} {dc_link:?}: paper structure {:.4} J, algebraic {:.4} J, difference {:+.4} J \
                 ({:+.3} %); feed-forward structure {:.4} J ({:+.4} %)\n  parts (paper - \
                 algebraic): copper {:+.4}, motor friction and gear {:+.4}, joint friction \
                 {:+.4}, inverter {:+.4}, supply {:+.4}, chopper {:+.4}, mechanical {:+.4}, \
                 magnetic {:+.4}; source resistance {:.4} J and capacitor {:+.4} J (rest \
                 {:+.4} J)\n  tracking: max {:.3e} rad, at the end {:.3e} rad (feed-forward \
                 {:.1e} rad); link voltage {:.1} .. {:.1} V; {}; peak current {}",
            regen.label(),
            e.energy_j,
            alg.energy_j,
            c.energy.difference_j,
            c.energy_difference_pct,
            ff.energy.energy_j,
            cf.energy_difference_pct,
            d.copper.difference_j,
            d.friction.difference_j,
            d.joint_friction.difference_j,
            d.inverter.difference_j,
            d.supply.difference_j,
            d.chopper.difference_j,
            d.mechanical.difference_j,
            d.magnetic.difference_j,
            p.source_resistance_j,
            p.capacitor_j,
            c.rest_j,
            r.max_tracking_error,
            p.final_tracking_error,
            ff.max_tracking_error,
            p.link_voltage_min_v,
            p.link_voltage_max_v,
            r.reason(),
            c.peak_current
                .iter()
                .map(|k| format!(
                    "A{} {:.3}/{:.3} A",
                    k.joint, k.simulated_peak_current_a, k.algebraic_peak_i_q_a
                ))
                .collect::<Vec<_>>()
                .join(", "),
        ));
        for i in 0..6 {
            let (al, ds) = (&alg.drives[i], &r.drives[i]);
            lines.push(format!(
                "    A{}: copper {:.4} J (algebraic {:.4}), inverter {:.4} J ({:.4}), joint \
                     friction {:.4} J ({:.4})",
                i + 1,
                ds.copper_j,
                al.copper_j,
                ds.inverter_j,
                al.inverter_j,
                ds.joint_friction_j,
                al.joint_friction_j
            ));
        }
        // Finite everywhere.
        let json = serde_json::to_value(e).unwrap();
        assert!(
            json.as_object()
                .unwrap()
                .values()
                .all(|v| v.as_f64().is_some_and(f64::is_finite)),
            "{json}"
        );
        // The balances close (the paper structure's two, as in tests/simulate_paper.rs).
        let scale = e.drawn_j + e.regenerated_j;
        let (link, drives) = paper_balances(&e, p);
        assert!(
            link.abs() < 1e-6 * scale && drives.abs() < 1e-6 * scale,
            "link residual {link:e} J, drives' residual {drives:e} J\n{}",
            lines.join("\n")
        );
        // Tracking: without a position loop, what the speed loop lets through integrates
        // into a position error. The PI loop (Kp = J w_s, Ki = Kp w_s / 4) is critically
        // damped: a step D in the motor torque the motion needs leaves the rotor behind by
        // D / Ki, monotonically, so the joint lags by at most TV(tau_e) / (Ki N), TV the
        // total variation of the needed motor torque (the breakaway from rest included).
        // The bound allows twice that for the sampling and the computation delays.
        for i in 0..6 {
            let bound = 2.0 * tv[i] / (r.gains[i].ki_speed * n_gear[i].abs());
            let got = r.drives[i].max_tracking_error;
            lines.push(format!(
                "    A{}: max tracking error {got:.3e} rad, bound {bound:.3e} rad",
                i + 1
            ));
            assert!(got < bound, "{}", lines.join("\n"));
        }
    }
    println!("{}", lines.join("\n"));
}

/// Per joint, the total variation of the motor torque the motion needs (the evaluator's drive
/// model on the reference, from the holding torque before the start), N m, and the gear ratio.
fn torque_variation(model: &NumericModel, tr: &Trajectory) -> ([f64; 6], [f64; 6]) {
    let payload = model.default_payload();
    let consts: Vec<DriveConsts> = (0..6).map(|i| DriveConsts::of(model, i)).collect();
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut tau = [0.0; 6];
    tr.eval(0.0, &mut q, &mut qd, &mut qdd);
    model
        .inverse_dynamics(&q, &[0.0; 6], &[0.0; 6], &payload, &mut tau)
        .unwrap();
    let mut last: Vec<f64> = (0..6)
        .map(|i| consts[i].point(tau[i], 0.0, 0.0).tau_e)
        .collect();
    let mut tv = [0.0; 6];
    let samples = 6000;
    for k in 0..=samples {
        let t = tr.duration() * k as f64 / samples as f64;
        tr.eval(t, &mut q, &mut qd, &mut qdd);
        model
            .inverse_dynamics(&q, &qd, &qdd, &payload, &mut tau)
            .unwrap();
        for i in 0..6 {
            let e = consts[i].point(tau[i], qd[i], qdd[i]).tau_e;
            tv[i] += (e - last[i]).abs();
            last[i] = e;
        }
    }
    let n_gear = core::array::from_fn(|i| model.drive(i).unwrap().gear_ratio);
    (tv, n_gear)
}
