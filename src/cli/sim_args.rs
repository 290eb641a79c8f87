//! The full simulation's settings, shared by `simulate` and `sweep --method simulate`.

use robot_energy::RobotDynamics;
use robot_energy::energy::EnergyOptions;
use robot_energy::simulate::{
    Bandwidths, DEFAULT_PWM_HZ, PaperConfig, SimConfig, Structure, WithCabinet,
};

use super::CliError;

/// Settings of the full simulation, shared by `simulate` and `sweep --method simulate`.
#[derive(clap::Args, Debug, Clone)]
pub struct SimArgs {
    /// PWM frequency of the inverters, Hz; the current-loop bandwidth defaults to a tenth of
    /// it (2 pi f / 10 rad/s), the speed loop a decade slower, the position loop another.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_PWM_HZ)]
    pub pwm_hz: f64,
    /// Current-loop bandwidth, rad/s (overrides the PWM rule).
    #[arg(long, allow_hyphen_values = true)]
    pub current_bw: Option<f64>,
    /// Speed-loop bandwidth, rad/s (default: current-loop bandwidth / 10).
    #[arg(long, allow_hyphen_values = true)]
    pub speed_bw: Option<f64>,
    /// Position-loop bandwidth, rad/s (default: speed-loop bandwidth / 10).
    #[arg(long, allow_hyphen_values = true)]
    pub position_bw: Option<f64>,
    /// Integration step, s (default: a fifth of the fastest closed-loop electrical time
    /// constant, 1 / (w_c + Rs/L)).
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// Keep every k-th integration step in `trace.csv` and the charts (default: about 2000
    /// samples).
    #[arg(long)]
    pub decimate: Option<usize>,
    /// Switch off the torque feed-forward from the reference's inverse dynamics (the loops
    /// alone then carry the motion).
    #[arg(long)]
    pub no_feed_forward: bool,
    /// Drive structure: `feed-forward` (the cascade above with the torque feed-forward, an
    /// ideal DC bus) or `paper` (the paper's SimPowerSystems drives: sampled speed PI and
    /// current loops without feed-forward, rectifier and DC link with capacitor and brake
    /// chopper; docs/simulation.md). The loop options above apply to `feed-forward` only.
    #[arg(long, value_enum, default_value_t = StructureArg::FeedForward)]
    pub structure: StructureArg,
}

/// The values of `--structure`.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum StructureArg {
    /// Continuous cascade with torque feed-forward, ideal DC bus.
    FeedForward,
    /// The paper's drive structure with its default settings.
    Paper,
}

impl SimArgs {
    /// The simulation settings with the regeneration policy and payload of `opts` (its DC-link
    /// override goes on the model: [`robot_energy::simulate::WithCabinet`]).
    pub fn config(&self, opts: &EnergyOptions) -> Result<SimConfig, CliError> {
        let bandwidths = Bandwidths {
            pwm_hz: self.pwm_hz,
            current: self.current_bw,
            speed: self.speed_bw,
            position: self.position_bw,
        };
        bandwidths
            .resolve()
            .map_err(|e| CliError::Input(format!("error: {e}")))?;
        if let Some(h) = self.step
            && !(h.is_finite() && h > 0.0)
        {
            return Err(CliError::Input(format!(
                "error: --step must be a positive number of seconds, got {h}"
            )));
        }
        if self.decimate == Some(0) {
            return Err(CliError::Input(
                "error: --decimate must be at least 1".to_string(),
            ));
        }
        Ok(SimConfig {
            bandwidths,
            gains: None,
            step: self.step,
            decimation: 0,
            payload: opts.payload,
            regen: opts.regen,
            feed_forward: !self.no_feed_forward,
            structure: match self.structure {
                StructureArg::FeedForward => Structure::FeedForward,
                StructureArg::Paper => Structure::Paper(PaperConfig::default()),
            },
        })
    }
}

/// The model the simulation runs on: `m` with the cabinet's DC-link topology replaced by
/// `--dc-link` when given (the evaluator takes it from `opts` directly).
pub fn sim_model<'a>(
    m: &'a dyn RobotDynamics,
    opts: &EnergyOptions,
) -> WithCabinet<'a, dyn RobotDynamics + 'a> {
    let own = m.cabinet();
    WithCabinet {
        model: m,
        cabinet: robot_energy::Cabinet {
            dc_link: opts.dc_link.unwrap_or(own.dc_link),
            ..own
        },
    }
}
