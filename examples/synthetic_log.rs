//! Writes a synthetic log (docs/recorded-format.md) of a robot file's PTP motion through its
//! named poses: what a controller and a power meter on the real arm would record, with
//! sensor noise and encoder quantisation. `tests/fixtures/recorded/` was made with it.
//!
//!     cargo run --example synthetic_log -- ROBOT.yaml OUT.csv [FROM TO DURATION [SEED]]

use robot_energy::energy::EnergyOptions;
use robot_energy::recorded::synthetic::{SyntheticOptions, synthesize};
use robot_energy::trajectory::{Profile, Trajectory};
use robot_spec::numeric::NumericModel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        return Err("usage: synthetic_log ROBOT.yaml OUT.csv [FROM TO DURATION [SEED]]".into());
    }
    let robot = robot_spec::load(std::path::Path::new(&args[0]))?;
    let from = args.get(2).map_or("start", String::as_str);
    let to = args.get(3).map_or("goal", String::as_str);
    let duration: f64 = args.get(4).map_or(Ok(1.5), |s| s.parse())?;
    let seed: u64 = args.get(5).map_or(Ok(1), |s| s.parse())?;
    let pose = |n: &str| {
        robot
            .pose(n)
            .map(|p| p.q.clone())
            .ok_or_else(|| format!("no pose `{n}`"))
    };
    let (a, b) = (pose(from)?, pose(to)?);
    let model = NumericModel::new(robot);
    let tr = Trajectory::ptp(&a, &b, duration, Profile::Quintic, &[])?;
    let opts = SyntheticOptions {
        rate_hz: 500.0,
        // A 20-bit encoder behind a 100:1 gear.
        q_resolution: 2.0 * std::f64::consts::PI / (1u64 << 20) as f64 / 100.0,
        tau_noise: 0.5,
        iq_noise: 0.02,
        power_noise: 2.0,
        torque: true,
        current: true,
        power: true,
        seed,
        ..Default::default()
    };
    let text = synthesize(
        &model,
        &|t, q, qd, qdd| tr.eval(t, q, qd, qdd),
        duration,
        &EnergyOptions::default(),
        &opts,
    )?;
    std::fs::write(&args[1], text)?;
    Ok(())
}
