//! The two-robot pick-and-place cell of `examples/cell/pick_and_place.yaml` through the library:
//! the fastest timing, the energy-optimal timing at the line's cycle time with its optimality
//! certificate, and the Pareto front of cycle time against drive energy.
//!
//! Run: `cargo run --release --example cell` (the same as
//! `robot-energy program examples/cell/pick_and_place.yaml`).

use std::path::Path;

use robot_energy::RobotDynamics;
use robot_energy::program::optimize::Optimizer;
use robot_energy::program::{Cell, load};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/cell/pick_and_place.yaml");
    let program = load(&file)?;
    let handles = program.models();
    let models: Vec<&(dyn RobotDynamics + Sync)> = handles.iter().map(|h| h.get()).collect();
    let mut cell = Cell::new(&program, &models)?;
    let cycle = program.cycle_time.expect("the example has a cycle time");
    let fastest = cell.evaluate(&cell.fastest_timing(Some(cycle))?)?;
    let mut opt = Optimizer::new(&mut cell)?;
    let best = opt.optimize(cycle)?;
    println!(
        "fastest cycle {:.3} s; at the line's {cycle} s: fastest timing {:.1} J, energy-optimal {:.1} J (saving {:.1} J); certificate gap {:.2e} J",
        opt.fastest_cycle(),
        fastest.total_j,
        best.report.total_j,
        fastest.total_j - best.report.total_j,
        best.certificate.gap_j
    );
    for m in &best.report.moves {
        println!(
            "  {}.{:<2} start {:6.3} s  duration {:6.3} s (shortest {:6.3} s)  {:8.3} J",
            m.robot, m.index, m.start_s, m.duration_s, m.min_duration_s, m.energy_j
        );
    }
    for q in opt.pareto(10, 3.0 * opt.fastest_cycle())? {
        println!(
            "  cycle {:6.3} s: drives {:7.2} J, total {:8.1} J",
            q.cycle_time_s, q.energy_j, q.total_j
        );
    }
    Ok(())
}
