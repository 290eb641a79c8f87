//! With good tracking, the full simulation's energy agrees with the algebraic evaluator's
//! (paper Eq. 18 with `i_d = 0` and `di_q/dt` neglected) on the shipped KR 5 arc's default
//! motion, every loss of its file on, at every duration of the paper's Table 1.
//!
//! The differences are small and explained: the simulation also pays the change of magnetic
//! energy `3/4 Lq (i_q(T)^2 - i_q(0)^2)` of the motors (the algebraic evaluator neglects
//! `Lq di_q/dt`), and the current loop lags the torque feed-forward by about `1/w_c`, which
//! shifts a little copper loss and mechanical work in time (controller transients). The
//! measured differences are a few hundredths of a percent; the test allows 2 % (the issue's
//! bound) and also checks that, with the magnetic energy taken out, the rest is far smaller.

use robot_energy::RobotDynamics;
use robot_energy::energy::{EnergyOptions, Regen, energy};
use robot_energy::simulate::{Command, SimConfig, simulate};
use robot_energy::sweep::{PAPER_DURATIONS, joint_limits};
use robot_energy::trajectory::{Profile, Trajectory};

// Twelve simulations of 45 000-70 000 RK4 steps each: minutes in a debug build, seconds in an
// optimised one. `.ci/run` runs this file with `cargo test --release`.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_vs_algebraic`"
)]
fn simulated_energy_matches_the_algebraic_evaluator_kr5() {
    // The shipped KR 5 arc: joint friction, gear efficiencies, hot windings, inverters and a
    // lossy supply, all of which the simulation models.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots/kr5_arc.yaml");
    let robot = robot_spec::load(&path).expect("the shipped KR 5 arc file loads");
    let a = robot.pose("start").unwrap().q.clone();
    let b = robot.pose("goal").unwrap().q.clone();
    let numeric = robot_spec::numeric::NumericModel::new(robot);
    let model = &numeric;
    let limits = joint_limits(model);
    let mut lines = Vec::new();
    for &t_f in &PAPER_DURATIONS {
        let tr = Trajectory::ptp(&a, &b, t_f, Profile::trapezoid(0.25), &limits).unwrap();
        for regen in [Regen::Net, Regen::None] {
            let opts = EnergyOptions {
                regen,
                ..EnergyOptions::default()
            };
            let alg = energy(model, &tr, &opts).unwrap();
            let config = SimConfig {
                regen,
                ..SimConfig::default()
            };
            let sim = simulate(model, Command::Track(&tr), &config).unwrap();
            assert!(
                alg.feasible && sim.feasible,
                "T {t_f}: {} / {}",
                alg.reason(),
                sim.reason()
            );
            let diff = sim.energy.energy_j - alg.energy_j;
            let rel = diff / alg.energy_j;
            let rest = diff - sim.energy.magnetic_j;
            lines.push(format!(
                "T {t_f:.1} s {}: sim {:.4} J, algebraic {:.4} J, diff {:+.4} J ({:+.4} %), \
                 magnetic {:+.4} J, rest {:+.4} J, tracking {:.1e} rad",
                regen.label(),
                sim.energy.energy_j,
                alg.energy_j,
                diff,
                100.0 * rel,
                sim.energy.magnetic_j,
                rest,
                sim.max_tracking_error
            ));
            assert!(rel.abs() < 0.02, "{}", lines.last().unwrap());
            // The magnetic energy explains most of it (measured: all but 3e-5 of the energy
            // for `net`, 4e-5 for `none`, where the L di/dt power also moves across the sign
            // changes of the bus power).
            assert!(
                rest.abs() < 1e-3 * alg.energy_j,
                "{}",
                lines.last().unwrap()
            );
            // Copper loss and mechanical work separately, too.
            let cu = (sim.energy.copper_j - alg.copper_j) / alg.copper_j;
            assert!(
                cu.abs() < 0.02,
                "T {t_f}: copper {} vs {}",
                sim.energy.copper_j,
                alg.copper_j
            );
            let mech = sim.energy.mechanical_j - alg.mechanical_j;
            assert!(
                mech.abs() < 0.02 * alg.energy_j.abs(),
                "T {t_f}: mechanical off by {mech} J"
            );
        }
    }
    println!("{}", lines.join("\n"));
}

/// With lossy gears and Coulomb friction (the shipped KR 5 arc: gear efficiencies of 80-85 %
/// forward and 75-82 % backward, joint-side Coulomb friction on every joint; motor-side Coulomb
/// friction is in tests/simulate_all_losses.rs), the two agree on energy and on each drive's peak
/// current. The evaluator's peak is the supremum of `|i_q|` over the motion (with ideal
/// tracking); the simulation's is the largest current its drive carried, which includes the
/// current loop's transient at the trapezoid's acceleration steps. Both take the start as the
/// limit from inside the motion: a joint at rest there with the first phase's acceleration on
/// the gear's motoring branch is at no instant of the motion (on A3, which lowers, that start
/// was 49 % above the motion's peak).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "long simulation: run with `cargo test --release --test simulate_vs_algebraic`"
)]
fn lossy_drives_agree_on_energy_and_peak_current() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots/kr5_arc.yaml");
    let robot = robot_spec::load(&path).expect("the shipped KR 5 arc file loads");
    let a = robot.pose("start").unwrap().q.clone();
    let b = robot.pose("goal").unwrap().q.clone();
    let model = robot_spec::numeric::NumericModel::new(robot);
    // The losses this test is about are on in the shipped file.
    assert!((0..6).all(|i| {
        let d = model.drive(i).unwrap();
        d.gear_efficiency < 1.0
            && d.gear_efficiency_backward < d.gear_efficiency
            && model.joint_friction(i).coulomb > 0.0
    }));
    let limits = joint_limits(&model);
    let mut lines = Vec::new();
    for &t_f in &PAPER_DURATIONS {
        let tr = Trajectory::ptp(&a, &b, t_f, Profile::trapezoid(0.25), &limits).unwrap();
        let alg = energy(&model, &tr, &EnergyOptions::default()).unwrap();
        let sim = simulate(&model, Command::Track(&tr), &SimConfig::default()).unwrap();
        let rel = (sim.energy.energy_j - alg.energy_j) / alg.energy_j;
        lines.push(format!(
            "shipped KR 5 arc, {t_f} s: sim {:.4} J, algebraic {:.4} J ({:+.4} %)",
            sim.energy.energy_j,
            alg.energy_j,
            100.0 * rel
        ));
        assert!(rel.abs() < 0.02, "{}", lines.join("\n"));
        for (j, (da, ds)) in alg.drives.iter().zip(&sim.report.drives).enumerate() {
            let r = ds.peak_current_a / da.peak_current_a - 1.0;
            lines.push(format!(
                "  A{}: peak current algebraic {:.5} A, simulated {:.5} A ({:+.3} %)",
                j + 1,
                da.peak_current_a,
                ds.peak_current_a,
                100.0 * r
            ));
            assert!(r.abs() < 0.05, "A{}: {r}\n{}", j + 1, lines.join("\n"));
        }
    }
    println!("{}", lines.join("\n"));
}
